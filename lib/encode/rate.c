/*
 * erd_encode_image(): an image to an .erd file of a target size or quality
 * (rate control), by a search over the mesh size N.
 *
 * The file's size grows with N about as N^beta (beta near 0.9: the bits a
 * vertex costs fall slowly as the mesh grows), and its PSNR about linearly
 * in ln N. Each trial generates the mesh at one N (the codec preset's value
 * step follows from that mesh's own error, so the step is searched along
 * with N) and encodes it; the next N comes from the secant through the last
 * two trials in those coordinates, kept strictly inside the bracket the
 * trials so far have established (geometric bisection when the secant
 * leaves it), so noise in the sizes cannot make it cycle.
 *
 * Size target: aim at the middle of the window [(1 - tolerance) T, T], stop
 * at the first file inside it; the result is the largest file found that
 * is not above T. PSNR target: the smallest file found whose PSNR reaches
 * it; stop once that file's N is within NEAR_PSNR of a failing one.
 */
#include <math.h>
#include <string.h>

#include "generate/options.h"
#include "util/util.h"

/* Bits a vertex costs, for the first guess of a size target (lena and bull
 * at 1-4 %: 5.1-6.9). */
#define FIRST_BITS_PER_VERTEX 6.0
/* The exponent of size in N before two trials measure it, and its range. */
#define FIRST_BETA 0.9
#define MIN_BETA 0.4
#define MAX_BETA 1.5
/* dB per unit of ln N before two trials measure it (2 dB per doubling), and
 * the range of the measured slope. */
#define FIRST_DB_PER_LN 2.9
#define MIN_DB_PER_LN 0.3
#define MAX_DB_PER_LN 20.0
/* First guess of a PSNR target: this share of the pixels. */
#define FIRST_PSNR_DENSITY 0.01
/* A PSNR search ends when a passing file is within CLOSE_DB of the target,
 * or the smallest passing N is within NEAR_PSNR of the largest failing one
 * (about 2 % of the bytes). */
#define CLOSE_DB 0.05
#define NEAR_PSNR 1.03
/* The value step falls as N^-STEP_EXPONENT (its square is the MSE). */
#define STEP_EXPONENT (1.0 / 3.0)
#define DEFAULT_MAX_TRIALS 8u
/* A size search whose bracket in N is this narrow (relative) without a
 * file in the window makes the value step one finer, once. */
#define NUDGE_GAP 0.01
/* grid_for(): fewest points a grid cell should hold on average. */
#define GRID_MIN_PER_CELL 4.0
#define DEFAULT_MAX_TRIALS_EFFORT 24u
/* effort 1: most trials a neighbour's search may take (a coarser density
 * grid can move the file by 15 %: the first trial measures that, the next
 * ones reach the window). */
#define TRIALS_PER_NEIGHBOUR 5u
#define DEFAULT_TOLERANCE 0.03

void erd_rate_options_init(erd_rate_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->max_bytes = 0;
    o->min_psnr = 0.0;
    o->tolerance = DEFAULT_TOLERANCE;
    o->max_trials = DEFAULT_MAX_TRIALS;
    o->effort = 0;
}

void erd_rate_report_init(erd_rate_report *r)
{
    if (r == NULL)
        return;
    memset(r, 0, sizeof *r);
    r->size = sizeof *r;
}

/* One trial: the mesh at n points and its file. */
typedef struct trial {
    erd_generate_options go; /* what made it (points set) */
    uint32_t n;
    uint64_t bytes;
    double psnr;
    uint32_t step;
    uint32_t selection; /* the point selection that made it (report) */
    erd_mesh *mesh;
    erd_buffer file;
} trial;

typedef struct search {
    const erd_image *image;
    erd_generate_options go;
    const erd_allocator *alloc;
    uint32_t nmin, nmax;  /* corners .. pixels */
    uint32_t trials;
    double beta;          /* the last measured exponent of size in N */
    int auto_step;        /* the caller left the value step to the generator */
    uint32_t grid_base;   /* the preset's grid block (0: none) */
    trial fallback;       /* a fitting first trial whose settings were changed */
    erd_error *err;
} search;

static void trial_free(trial *t)
{
    erd_mesh_destroy(t->mesh);
    erd_buffer_free(&t->file);
    t->mesh = NULL;
}

static erd_status run_trial(search *s, uint32_t n, trial *t)
{
    erd_generate_options go = s->go;
    erd_generate_report rep;
    erd_encode_options eo;
    erd_status st;
    memset(t, 0, sizeof *t);
    t->n = n;
    go.points = n;
    t->go = go;
    erd_generate_report_init(&rep);
    st = erd_buffer_init(&t->file, s->alloc);
    if (st == ERD_OK)
        st = erd_generate_with_report(s->image, &go, &t->mesh, &rep, s->err);
    erd_encode_options_init(&eo); /* the generator's grid, stored exactly */
    if (st == ERD_OK)
        st = erd_encode(t->mesh, &eo, &t->file, s->err);
    if (st == ERD_OK)
        st = erd_mesh_psnr(t->mesh, s->image, &t->psnr);
    s->trials++;
    if (st != ERD_OK) {
        trial_free(t);
        return st;
    }
    t->bytes = t->file.size;
    t->step = rep.value_step;
    t->selection = rep.point_selection;
    return ERD_OK;
}

static uint32_t clamp_n(const search *s, double n)
{
    if (!(n > (double)s->nmin))
        return s->nmin;
    if (n >= (double)s->nmax)
        return s->nmax;
    return (uint32_t)floor(n + 0.5);
}

/* The next N strictly inside (lo, hi) (either 0: open), from the proposal:
 * the proposal when it lies inside, else the geometric mean of the bracket,
 * or a step beyond the one open end. 0 when the bracket has no integer
 * left. */
static uint32_t inside(const search *s, double proposal, uint32_t lo, uint32_t hi)
{
    uint32_t n = clamp_n(s, proposal);
    if (lo != 0 && hi != 0) {
        if (hi - lo <= 1)
            return 0;
        if (n <= lo || n >= hi)
            n = clamp_n(s, sqrt((double)lo * (double)hi));
        if (n <= lo)
            n = lo + 1;
        if (n >= hi)
            n = hi - 1;
        return n;
    }
    if (lo != 0 && n <= lo)
        n = lo >= s->nmax ? 0 : clamp_n(s, (double)lo * 1.5) > lo ? clamp_n(s, (double)lo * 1.5)
                                                                  : lo + 1;
    if (hi != 0 && n >= hi)
        n = hi <= s->nmin ? 0 : clamp_n(s, (double)hi / 1.5) < hi ? clamp_n(s, (double)hi / 1.5)
                                                                  : hi - 1;
    return n;
}

/* The value step the codec preset would choose near n points, from a
 * trial at n0 with step s0: the step follows the square root of the MSE,
 * which falls about as n^(-2/3) (2 dB per doubling of the points). */
static uint32_t step_near(const search *s, uint32_t s0, uint32_t n0, uint32_t n)
{
    double v = floor((double)s0 * pow((double)n / (double)n0, -STEP_EXPONENT) + 0.5);
    double top = (double)(1u << erd_image_bits(s->image));
    return v < 1.0 ? 1u : v > top ? (uint32_t)top : (uint32_t)v;
}

/* The density grid's block for about n points: the preset's block b while
 * its cells hold GRID_MIN_PER_CELL points or more on average, else 2b, or
 * 4b when even the cells of 2b hold less than one point (up to 64). Sparse
 * cells cost more than the points they place. Measured with erd-encode
 * --size on the tuning images (camera, boat, barbara, man, mandrill at 2,
 * 4, 8 and 16 kB): where this changes the block, +0.2 to +2.2 dB; where it
 * keeps it, the other blocks are within 0.15 dB. */
static uint32_t grid_for(const search *s, uint32_t b, uint32_t n)
{
    uint32_t w = erd_image_width(s->image), h = erd_image_height(s->image);
    double cells = (double)((w + b - 1) / b) * (double)((h + b - 1) / b);
    double cells2 = (double)((w + 2 * b - 1) / (2 * b)) * (double)((h + 2 * b - 1) / (2 * b));
    if ((double)n >= GRID_MIN_PER_CELL * cells || 2 * b > 64)
        return b;
    if ((double)n >= cells2 || 4 * b > 64)
        return 2 * b;
    return 4 * b;
}

/* After the first trial, the settings that jump with N are chosen once,
 * for the N the target needs (n): the value step (when automatic) and the
 * density grid's block (when the caller left it to the preset and the
 * preset has a grid). The rest of the search then moves N alone, on a
 * smooth size. 1 when a setting changed (the first trial is then no
 * longer comparable). */
static int settle_grid(search *s, uint32_t n)
{
    double block = 0;
    uint32_t b;
    if (erdp_generate_option_is_set(&s->go, "ed_grid_block") ||
        erd_generate_options_get(&s->go, "ed_grid_block", &block, NULL) != ERD_OK ||
        block < 4.0)
        return 0;
    b = grid_for(s, s->grid_base, n);
    return (double)b != block &&
           erd_generate_options_set_number(&s->go, "ed_grid_block", (double)b, NULL) == ERD_OK;
}

/* point_selection 3 chooses per mesh between error diffusion and greedy
 * insertion, whose files differ by up to 40 % at equal N: left to choose
 * at every trial it makes the size jump with N. The first trial's choice
 * (made per byte near the target's rate) holds for the rest; the first
 * trial is then still comparable (it is that selection's mesh). */
static void settle_selection(search *s, const trial *first)
{
    double ps = 0;
    if (erd_generate_options_get(&s->go, "point_selection", &ps, NULL) == ERD_OK &&
        ps == (double)ERDP_POINTS_BYTES && first->selection != 0)
        (void)erd_generate_options_set_number(&s->go, "point_selection",
                                              (double)first->selection, NULL);
}

static int settle_after_first(search *s, const trial *first, uint32_t n)
{
    int changed = 0;
    settle_selection(s, first);
    if (s->auto_step) {
        s->go.value_step = step_near(s, first->step, first->n, n);
        changed |= s->go.value_step != first->step;
    }
    return settle_grid(s, n) | changed;
}

/* Keep `cur` as *best when it fits the target and is larger. */
static void keep_if_better_fit(trial *best, trial *cur, uint64_t target)
{
    if (cur->bytes <= target && (best->mesh == NULL || cur->bytes > best->bytes)) {
        trial_free(best);
        *best = *cur;
        cur->mesh = NULL; /* now best's */
        cur->file.data = NULL;
    }
}

/* Largest file not above the size target, stopping inside the window.
 *
 * The codec preset's value step jumps with N (a step of 7 or 8 changes the
 * file by 5 %, more than the window), so with an automatic step only the
 * first trial chooses it: the rest use the step it predicts for the N the
 * target needs, and search N alone on a smooth size. Once the target is
 * bracketed, the next N interpolates between the bracket's ends in log-log
 * coordinates (regula falsi); before, the secant through the last two
 * trials extrapolates. */
static erd_status search_size(search *s, uint64_t target, double tol, uint32_t max_trials,
                              uint32_t n_start, double beta_start, int settle, trial *best,
                              int *met)
{
    double aim = (double)target * (1.0 - tol / 2.0), floor_bytes = (double)target * (1.0 - tol);
    double beta = beta_start, next;
    uint32_t n, lo = 0, hi = 0; /* lo fits, hi does not (same step as now) */
    uint64_t blo = 0, bhi = 0;
    trial prev, cur;
    int have_prev = 0, nudged = 0;
    erd_status st = ERD_OK;
    memset(&prev, 0, sizeof prev);
    n = n_start != 0 ? n_start : clamp_n(s, aim * 8.0 / FIRST_BITS_PER_VERTEX);
    if (settle)
        settle_grid(s, n); /* from the first guess; refined after the first trial */
    while (n != 0 && s->trials < max_trials) {
        st = run_trial(s, n, &cur);
        if (st != ERD_OK)
            break;
        if (cur.bytes <= target && (lo == 0 || n > lo)) {
            lo = n;
            blo = cur.bytes;
        } else if (cur.bytes > target && (hi == 0 || n < hi)) {
            hi = n;
            bhi = cur.bytes;
        }
        if (have_prev && prev.n != cur.n && prev.bytes != cur.bytes) {
            beta = log((double)cur.bytes / (double)prev.bytes) / log((double)cur.n / (double)prev.n);
            beta = !(beta >= MIN_BETA) ? MIN_BETA : beta > MAX_BETA ? MAX_BETA : beta;
        }
        if (lo != 0 && hi != 0 && blo < bhi)
            next = exp(log((double)lo) + log((double)hi / lo) * log(aim / (double)blo) /
                                             log((double)bhi / (double)blo));
        else
            next = (double)cur.n * pow(aim / (double)cur.bytes, 1.0 / beta);
        s->beta = beta;
        if (settle && s->trials == 1 && settle_after_first(s, &cur, clamp_n(s, next))) {
            /* the first trial leaves the bracket: its settings differ; it
             * stays the answer only if nothing else fits */
            if (cur.bytes <= target)
                keep_if_better_fit(&s->fallback, &cur, target);
            lo = hi = 0;
            have_prev = 0;
            trial_free(&cur);
            n = clamp_n(s, next);
            continue;
        }
        keep_if_better_fit(best, &cur, target);
        if (best->mesh != NULL && (double)best->bytes >= floor_bytes) {
            *met = 1;
            trial_free(&cur);
            break;
        }
        if (settle && s->auto_step && !nudged && lo != 0 && hi != 0 &&
            (double)(hi - lo) <= (double)lo * NUDGE_GAP + 1.0 && s->go.value_step > 1) {
            /* The size jumps across the window between neighbouring N (the
             * polyline budget moves in steps too): one value step finer at
             * the N that fits adds a few percent instead. */
            s->go.value_step--;
            nudged = 1;
            n = lo;
            lo = hi = 0;
            have_prev = 0;
            trial_free(&cur);
            continue;
        }
        prev.n = cur.n;
        prev.bytes = cur.bytes;
        have_prev = 1;
        trial_free(&cur);
        if (lo == s->nmax)
            break; /* every pixel fits: nothing larger */
        n = inside(s, next, lo, hi);
    }
    if (st == ERD_OK && best->mesh == NULL && s->fallback.mesh != NULL) {
        *best = s->fallback;
        memset(&s->fallback, 0, sizeof s->fallback);
        *met = (double)best->bytes >= floor_bytes;
    }
    if (st == ERD_OK && best->mesh == NULL)
        st = hi == s->nmin
                 ? erdp_fail(s->err, ERD_E_LIMIT,
                             "no file fits in %llu bytes: the smallest mesh (the corners) "
                             "needs more",
                             (unsigned long long)target)
                 : erdp_fail(s->err, ERD_E_LIMIT,
                             "no file of at most %llu bytes found in %u trials",
                             (unsigned long long)target, (unsigned)s->trials);
    return st;
}

/* Smallest file found whose PSNR reaches the target. As for a size
 * target, an automatic value step is chosen once, from the first trial,
 * for the N the target needs; then N alone is searched: the secant in
 * (ln N, PSNR) until the target is bracketed, regula falsi after. The
 * search ends when a passing file is within CLOSE_DB of the target, or the
 * bracket is within NEAR_PSNR: PSNR wobbles by about 0.1 dB between
 * neighbouring N, so a closer search buys nothing reliable. */
static erd_status search_psnr(search *s, double target, uint32_t max_trials, trial *best,
                              int *met)
{
    uint32_t lo = 0, hi = 0, n; /* lo fails, hi passes (same step as now) */
    double plo = 0, phi = 0, prev_ln = 0, prev_psnr = 0, best_fail = -1.0, slope, next;
    int have_prev = 0;
    trial cur;
    erd_status st = ERD_OK;
    n = clamp_n(s, FIRST_PSNR_DENSITY * (double)s->nmax);
    settle_grid(s, n);
    while (n != 0 && s->trials < max_trials) {
        double ln;
        slope = FIRST_DB_PER_LN;
        st = run_trial(s, n, &cur);
        if (st != ERD_OK)
            break;
        ln = log((double)n);
        if (cur.psnr >= target && (hi == 0 || n < hi)) {
            hi = n;
            phi = cur.psnr;
        } else if (cur.psnr < target && (lo == 0 || n > lo)) {
            lo = n;
            plo = cur.psnr;
        }
        if (cur.psnr < target && cur.psnr > best_fail)
            best_fail = cur.psnr;
        if (have_prev && ln != prev_ln && cur.psnr != prev_psnr) {
            slope = (cur.psnr - prev_psnr) / (ln - prev_ln);
            slope = !(slope >= MIN_DB_PER_LN) ? MIN_DB_PER_LN
                    : slope > MAX_DB_PER_LN   ? MAX_DB_PER_LN
                                              : slope;
        }
        if (lo != 0 && hi != 0 && plo < phi)
            next = exp(log((double)lo) + log((double)hi / lo) * (target + CLOSE_DB / 2 - plo) /
                                             (phi - plo));
        else
            next = exp(ln + (target + CLOSE_DB / 2 - cur.psnr) / slope);
        if (s->trials == 1 && settle_after_first(s, &cur, clamp_n(s, next))) {
            /* the first trial leaves the bracket: its settings differ; it
             * stays the answer only if nothing else passes */
            if (cur.psnr >= target) {
                s->fallback = cur;
                cur.mesh = NULL;
                cur.file.data = NULL;
            }
            lo = hi = 0;
            have_prev = 0;
            trial_free(&cur);
            n = clamp_n(s, next);
            continue;
        }
        if (cur.psnr >= target && (best->mesh == NULL || cur.bytes < best->bytes)) {
            trial_free(best);
            *best = cur;
            cur.mesh = NULL; /* now best's */
            cur.file.data = NULL;
        }
        if (best->mesh != NULL &&
            (best->psnr <= target + CLOSE_DB ||
             (lo != 0 && hi != 0 && (double)hi <= (double)lo * NEAR_PSNR))) {
            trial_free(&cur);
            break;
        }
        prev_ln = ln;
        prev_psnr = cur.psnr;
        have_prev = 1;
        trial_free(&cur);
        if (hi == s->nmin || lo == s->nmax)
            break; /* the corners alone pass, or every pixel fails */
        n = inside(s, next, lo, hi);
    }
    if (st == ERD_OK && best->mesh == NULL && s->fallback.mesh != NULL) {
        *best = s->fallback;
        memset(&s->fallback, 0, sizeof s->fallback);
    }
    if (st == ERD_OK) {
        *met = best->mesh != NULL;
        if (best->mesh == NULL)
            st = erdp_fail(s->err, ERD_E_LIMIT,
                           "PSNR %.2f dB not reached in %u trials (best %.2f dB)", target,
                           (unsigned)s->trials, best_fail);
    }
    return st;
}

/* effort >= 1: the neighbours of the size search's result in the other
 * parameters that trade bytes for quality differently on different images,
 * each searched to the window from the result's N (at most
 * TRIALS_PER_NEIGHBOUR trials each): the value step one up and one down, a
 * density grid of twice the block (cheaper points), and half the share of
 * points the edge polylines may take. Greedy: a neighbour that wins becomes
 * the base of the next, and its direction is followed once more. The best
 * PSNR inside the window wins; the file is never above the target. */
static erd_status explore_size(search *s, uint64_t target, double tol, uint32_t max_trials,
                               trial *best)
{
    static const struct {
        const char *name; /* NULL: the value step */
        double factor, delta;
    } alts[] = {{NULL, 1.0, 1.0}, {NULL, 1.0, -1.0}, {"ed_grid_block", 2.0, 0.0},
                {"edge_budget", 0.5, 0.0}};
    uint32_t base_step = best->step;
    size_t a;
    int again = 0;
    erd_status st = ERD_OK;
    for (a = 0; a < sizeof alts / sizeof alts[0] && st == ERD_OK; a += !again) {
        search sub = *s;
        trial cand;
        memset(&sub.fallback, 0, sizeof sub.fallback); /* never shared */
        int met = 0;
        double v;
        memset(&cand, 0, sizeof cand);
        if (alts[a].name == NULL) {
            /* from the base step: one up, one down, never a step tried */
            v = (double)(again ? best->step : base_step) + alts[a].delta;
            again = 0;
            if (v < 1.0 || v > (double)(1u << erd_image_bits(s->image)) ||
                (uint32_t)v == best->step)
                continue;
            sub.go.value_step = (uint32_t)v;
        } else {
            again = 0;
            if (erd_generate_options_get(&sub.go, alts[a].name, &v, NULL) != ERD_OK || v == 0.0)
                continue;
            if (erd_generate_options_set_number(&sub.go, alts[a].name, v * alts[a].factor,
                                                NULL) != ERD_OK)
                continue; /* out of the option's range */
            sub.go.value_step = best->step;
        }
        if (sub.trials + 2 > max_trials)
            break;
        sub.err = NULL; /* a failed neighbour is no error of the call */
        st = search_size(&sub, target, tol,
                         sub.trials + TRIALS_PER_NEIGHBOUR > max_trials
                             ? max_trials
                             : sub.trials + TRIALS_PER_NEIGHBOUR,
                         best->n, s->beta, 0, &cand, &met);
        s->trials = sub.trials;
        if (st == ERD_E_LIMIT) {
            st = ERD_OK;
            continue;
        }
        if (st == ERD_OK && met && cand.psnr > best->psnr) {
            trial_free(best);
            *best = cand;
            s->go = sub.go;
            again = 1;
        } else {
            trial_free(&cand);
        }
    }
    return st;
}

erd_status erd_encode_image(const erd_image *image, const erd_generate_options *go,
                            const erd_rate_options *ro, erd_buffer *out, erd_mesh **mesh_out,
                            erd_rate_report *report, erd_error *err)
{
    erd_rate_options r;
    search s;
    trial best;
    uint32_t w, h, max_trials;
    int met = 0;
    erd_status st;
    if (image == NULL || out == NULL || out->alloc.alloc == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL image or uninitialised output buffer");
    if (report != NULL && report->size < sizeof *report)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "report not initialised (call erd_rate_report_init)");
    erd_rate_options_init(&r);
    if (ro != NULL && erdp_options_read(&r, sizeof r, ro, sizeof r) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "erd_rate_options not initialised (call erd_rate_options_init)");
    if (r.max_bytes != 0 && r.min_psnr != 0.0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "a size target and a PSNR target are exclusive");
    if (!(r.min_psnr >= 0.0) || !(r.tolerance > 0.0 && r.tolerance < 1.0) || r.max_trials == 0)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "min_psnr must be >= 0, tolerance in (0, 1), max_trials >= 1");
    memset(&s, 0, sizeof s);
    memset(&best, 0, sizeof best);
    s.image = image;
    s.err = err;
    s.alloc = &out->alloc;
    if (go != NULL) {
        s.go = *go;
        if (go->size != sizeof *go)
            return erdp_fail(err, ERD_E_INVALID_ARG,
                             "erd_generate_options not initialised (call its init)");
    } else {
        erd_generate_options_init_codec(&s.go);
    }
    w = erd_image_width(image);
    h = erd_image_height(image);
    if ((uint64_t)w * h > UINT32_MAX)
        return erdp_fail(err, ERD_E_LIMIT, "image of %ux%u pixels is too large", w, h);
    s.auto_step = s.go.value_step == 0;
    {
        double block = 0;
        if (erd_generate_options_get(&s.go, "ed_grid_block", &block, NULL) == ERD_OK)
            s.grid_base = (uint32_t)block;
    }
    s.nmin = w > 1 && h > 1 ? 4 : (uint64_t)w * h > 1 ? 2 : 1;
    s.nmax = w * h;
    max_trials = r.max_trials;
    if (r.effort >= 1 && ro != NULL && ro->max_trials == DEFAULT_MAX_TRIALS)
        max_trials = DEFAULT_MAX_TRIALS_EFFORT; /* room for the neighbours */
    if (r.max_bytes == 0 && r.min_psnr == 0.0) {
        /* no target: the options' own mesh size */
        erd_generate_options g = s.go;
        erd_generate_report rep;
        erd_encode_options eo;
        erd_generate_report_init(&rep);
        st = erd_buffer_init(&best.file, s.alloc);
        if (st == ERD_OK)
            st = erd_generate_with_report(image, &g, &best.mesh, &rep, err);
        erd_encode_options_init(&eo);
        if (st == ERD_OK)
            st = erd_encode(best.mesh, &eo, &best.file, err);
        if (st == ERD_OK)
            st = erd_mesh_psnr(best.mesh, image, &best.psnr);
        best.go = g;
        best.n = rep.points;
        best.step = rep.value_step;
        best.bytes = best.file.size;
        s.trials = 1;
        met = 1;
    } else if (r.max_bytes != 0) {
        s.beta = FIRST_BETA;
        st = search_size(&s, r.max_bytes, r.tolerance, max_trials, 0, FIRST_BETA, 1, &best,
                         &met);
        trial_free(&s.fallback);
        if (st == ERD_OK && met && r.effort >= 1)
            st = explore_size(&s, r.max_bytes, r.tolerance, max_trials, &best);
    } else {
        st = search_psnr(&s, r.min_psnr, max_trials, &best, &met);
    }
    trial_free(&s.fallback);
    if (st != ERD_OK) {
        trial_free(&best);
        return st;
    }
    best.go.points = best.n;
    if (report != NULL) {
        erd_rate_report rr;
        erd_rate_report_init(&rr);
        rr.trials = s.trials;
        rr.points = best.n;
        rr.value_step = best.step;
        rr.bytes = best.bytes;
        rr.psnr = best.psnr;
        rr.target_met = met;
        rr.value_step = best.step;
        rr.options = best.go;
        (void)erdp_output_write(report, &rr, sizeof rr, sizeof rr);
    }
    erd_buffer_free(out);
    *out = best.file;
    if (mesh_out != NULL)
        *mesh_out = best.mesh;
    else
        erd_mesh_destroy(best.mesh);
    return ERD_OK;
}
