/*
 * point_selection 3 (the codec's default, generate.h): generate the mesh
 * both ways, error diffusion (with its grid, cheap to store) and greedy
 * insertion (better per vertex, but every point costs an occupancy-map
 * symbol), encode both, and keep the one that is better per byte.
 *
 * Both have N vertices, so they are points of two rate-distortion curves at
 * different rates. When one is both smaller and better it wins; otherwise
 * error diffusion is run again at other sizes until its file matches the
 * greedy file's size, and its PSNR there decides (greedy_wins). One rerun
 * at N scaled by the ratio of the sizes extrapolated badly where error
 * diffusion's bytes grow slowly with N (bull 1 %: 10 % more bytes for 61 %
 * more points, extrapolated to 47 dB at the greedy file's size). A fixed
 * slope (2 dB per doubling, the mean of the tuning images' curves) chose
 * wrongly for camera and barbara (BD-PSNR +0.05 / +0.01 dB against
 * +0.28 / +0.16 with a slope of 1) and a smaller one for man and boat
 * (-0.47 / -0.36).
 *
 * The first rerun is at a fixed multiple of N (CHOOSE_FIRST), not at a size
 * derived from the greedy file: error diffusion needs 2.2-3.5 times the
 * points to match the greedy file on the benchmark photographs, and a size
 * that does not wait for greedy insertion lets a second thread make it while
 * greedy insertion runs. With one thread it is made only when needed, so the
 * result and the work are the same for every thread count.
 */
#include <math.h>
#include <string.h>

#include "generate/choose.h"
#include "generate/options.h"
#include "util/threads.h"

/* Generate with point_selection `ps` and `n` points (0: as `use` says);
 * *bytes and *psnr of its file. */
static erd_status one(const erd_image *image, const erd_generate_options *use, int ps,
                      uint32_t n, erd_mesh **mesh, erd_generate_report *rep, size_t *bytes,
                      double *psnr, erd_error *err)
{
    erd_generate_options o = *use;
    erd_buffer b;
    erd_status st = erd_generate_options_set_number(&o, "point_selection", (double)ps, err);
    if (st != ERD_OK)
        return st;
    if (n != 0)
        o.points = n;
    erd_generate_report_init(rep);
    st = erd_generate_with_report(image, &o, mesh, rep, err);
    if (st != ERD_OK)
        return st;
    st = erd_buffer_init(&b, use->alloc);
    if (st == ERD_OK)
        st = erd_encode(*mesh, NULL, &b, err);
    if (st == ERD_OK) {
        *bytes = b.size;
        st = erd_mesh_psnr(*mesh, image, psnr);
    }
    erd_buffer_free(&b);
    if (st != ERD_OK) {
        erd_mesh_destroy(*mesh);
        *mesh = NULL;
    }
    return st;
}

/* 1 when greedy (bg, pg) beats error diffusion (be, pe) per byte: error
 * diffusion is run again, first at CHOOSE_FIRST * N (when the greedy file is
 * the larger), then at sizes chosen by the secant in log N against log
 * bytes, until its file is within CHOOSE_MATCH of the greedy file's size
 * (at most CHOOSE_TRIES runs, none above CHOOSE_MAX * N), and its PSNR
 * there, interpolated in log bytes between the last two runs, decides.
 * `first`: the first rerun when it was made ahead (first->n its size), else
 * first->n is 0. */
#define CHOOSE_TRIES 3
#define CHOOSE_MATCH 0.03
#define CHOOSE_FIRST 2.5
#define CHOOSE_MAX 4.0 /* no rerun above CHOOSE_MAX * N points */

/* An error-diffusion rerun's size and results (st: how it ended). */
typedef struct probe {
    uint32_t n;
    size_t bytes;
    double psnr;
    erd_status st;
    erd_error err;
} probe;

/* The first rerun's size: CHOOSE_FIRST * n within 4 .. npix. */
static uint32_t first_size(uint32_t n, uint32_t npix)
{
    double s = floor(CHOOSE_FIRST * (double)n + 0.5);
    return s < 4.0 ? 4u : s > (double)npix ? npix : (uint32_t)s;
}

static void probe_run(const erd_image *image, const erd_generate_options *use, probe *p)
{
    erd_mesh *m = NULL;
    erd_generate_report r;
    p->st = one(image, use, ERDP_POINTS_ED, p->n, &m, &r, &p->bytes, &p->psnr, &p->err);
    erd_mesh_destroy(m);
}

static erd_status greedy_wins(const erd_image *image, const erd_generate_options *use,
                              uint32_t n, size_t be, double pe, size_t bg, double pg,
                              const probe *first, int *wins, erd_error *err)
{
    uint32_t npix = erd_image_width(image) * erd_image_height(image), n0 = n, n1, k;
    double lb0 = log((double)be), p0 = pe, target = log((double)bg), lb1 = 0.0, p1 = 0.0;
    double lbq = lb0, pq = p0; /* the run before (lb0, p0) */
    double slope = 1.0; /* d log N / d log bytes; bytes grow about as N */
    erd_status st;
    if (isinf(pg) || isinf(pe) || pg == pe || bg == be) {
        *wins = isinf(pg) ? !isinf(pe) || bg < be : pg > pe && bg <= be;
        return ERD_OK;
    }
    if ((bg < be) == (pg > pe)) { /* one dominates */
        *wins = pg > pe;
        return ERD_OK;
    }
    for (k = 0; k < CHOOSE_TRIES; k++) {
        /* upwards, the first rerun is at the fixed size; it brackets the
         * greedy size from too far away to interpolate, so only a match
         * ends the search there */
        int fixed = k == 0 && bg > be;
        probe pr;
        size_t b2;
        double p2, scaled = floor((double)n0 * exp(slope * (target - lb0)) + 0.5);
        /* a secant through tiny files can ask for every pixel: a probe
         * moves N by at most a factor of 4, and stays below CHOOSE_MAX * N
         * (its mesh sets the encoder's peak memory); a capped search
         * extrapolates from its last two runs */
        scaled = scaled > 4.0 * n0 ? 4.0 * n0 : scaled < 0.25 * n0 ? 0.25 * n0 : scaled;
        scaled = scaled > CHOOSE_MAX * n ? floor(CHOOSE_MAX * n) : scaled;
        n1 = fixed ? first_size(n0, npix)
                   : scaled < 4.0 ? 4u : scaled > (double)npix ? npix : (uint32_t)scaled;
        if (n1 == n0) {
            if (k == 0) {
                *wins = 0; /* no other size to try: keep the cheap points */
                return ERD_OK;
            }
            break;
        }
        if (fixed && first->n == n1) {
            pr = *first; /* made ahead, while greedy insertion ran */
        } else {
            memset(&pr, 0, sizeof pr);
            pr.n = n1;
            probe_run(image, use, &pr);
        }
        st = pr.st;
        b2 = pr.bytes;
        p2 = pr.psnr;
        if (st != ERD_OK && err != NULL)
            *err = pr.err;
        if (st == ERD_E_INVALID_ARG || st == ERD_E_LIMIT) {
            *wins = 0; /* that size cannot be made: no estimate, keep the cheap points */
            return ERD_OK;
        }
        if (st != ERD_OK)
            return st;
        if (isinf(p2)) {
            *wins = 0;
            return ERD_OK;
        }
        lb1 = log((double)b2);
        p1 = p2;
        if (fabs(lb1 - target) <= CHOOSE_MATCH ||
            (!fixed && (lb1 - target) * (lb0 - target) < 0.0))
            break; /* close enough, or the two runs bracket the size */
        if (lb1 != lb0) {
            double s2 = log((double)n1 / (double)n0) / (lb1 - lb0);
            slope = s2 > 0.2 && s2 < 5.0 ? s2 : slope;
        }
        n0 = n1;
        lbq = lb0;
        pq = p0;
        lb0 = lb1;
        p0 = p1;
    }
    if (lb0 == lb1) { /* at the cap or out of tries: the last two runs */
        lb0 = lbq;
        p0 = pq;
    }
    if (lb1 == lb0) {
        *wins = 0; /* no estimate: keep the cheap points */
        return ERD_OK;
    }
    /* interpolate between the last two runs (extrapolate at most a match,
     * or from the cap or the last try) */
    *wins = pg > p0 + (p1 - p0) * (target - lb0) / (lb1 - lb0);
    return ERD_OK;
}

/* The two selections' meshes, made as tasks 0 (error diffusion, then the
 * first rerun when another thread is there to make it) and 1 (greedy
 * insertion), each with its own results and error report. */
typedef struct both_task {
    const erd_image *image;
    const erd_generate_options *use; /* with its share of the threads */
    uint32_t n;  /* the points of both */
    int ahead;   /* make the first rerun in task 0 */
    probe first; /* first.n 0: not made */
    erd_mesh *mesh[2];
    erd_generate_report rep[2];
    size_t bytes[2];
    double psnr[2];
    erd_status st[2];
    erd_error err[2];
} both_task;

static void both_run(void *ctx, uint32_t i)
{
    both_task *b = ctx;
    b->st[i] = one(b->image, b->use, i == 0 ? ERDP_POINTS_ED : ERDP_POINTS_GREEDY, 0,
                   &b->mesh[i], &b->rep[i], &b->bytes[i], &b->psnr[i], &b->err[i]);
    if (i == 0 && b->ahead && b->st[0] == ERD_OK) {
        uint32_t npix = erd_image_width(b->image) * erd_image_height(b->image);
        b->first.n = first_size(b->n, npix);
        probe_run(b->image, b->use, &b->first);
    }
}

erd_status erdp_generate_by_bytes(const erd_image *image, const erd_generate_options *use,
                                  uint32_t n, uint32_t threads, erd_mesh **out,
                                  erd_generate_report *report, erd_error *err)
{
    erd_mesh *me, *mg;
    erd_generate_report re, rg;
    erd_generate_options half = *use;
    size_t be, bg;
    double pe, pg;
    int wins = 0, i;
    both_task b;
    uint32_t t = erdp_thread_count(threads);
    erd_status st = ERD_OK;
    memset(&b, 0, sizeof b);
    /* the two tasks share the threads; the fits inside each get the rest */
    st = erd_generate_options_set_number(&half, "threads", t / 2 > 1 ? (double)(t / 2) : 1.0,
                                         err);
    if (st != ERD_OK)
        return st;
    b.image = image;
    b.use = &half;
    b.n = n;
    b.ahead = t > 1;
    erdp_parallel_for(threads, 2, both_run, &b);
    for (i = 0; i < 2 && st == ERD_OK; i++)
        if ((st = b.st[i]) != ERD_OK && err != NULL)
            *err = b.err[i]; /* the first failure in task order, whatever the threads */
    me = b.mesh[0];
    mg = b.mesh[1];
    re = b.rep[0];
    rg = b.rep[1];
    be = b.bytes[0];
    bg = b.bytes[1];
    pe = b.psnr[0];
    pg = b.psnr[1];
    if (st == ERD_OK)
        st = greedy_wins(image, use, n, be, pe, bg, pg, &b.first, &wins, err);
    if (st != ERD_OK) {
        erd_mesh_destroy(me);
        erd_mesh_destroy(mg);
        return st;
    }
    if (wins) {
        erd_mesh_destroy(me);
        *out = mg;
        *report = rg;
    } else {
        erd_mesh_destroy(mg);
        *out = me;
        *report = re;
    }
    return ERD_OK;
}
