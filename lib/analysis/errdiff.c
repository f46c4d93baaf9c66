/*
 * Floyd-Steinberg error diffusion with threshold search and exact count.
 *
 * One pass dithers the normalised density d with threshold t: a pixel whose
 * accumulated value f reaches t is chosen and emits output level 2t, and the
 * error f - 2t*b is spread to the unvisited neighbours with the weights 7/16
 * (ahead), 3/16 (behind-below), 5/16 (below) and 1/16 (ahead-below). Weights
 * of targets beside the image are dropped and the rest renormalised; what
 * would go below the last row leaks (see spread). Rows alternate direction
 * (serpentine).
 * Only two rows of error are kept.
 *
 * The count falls as t grows (not strictly: dithering is chaotic), so the
 * threshold is bracketed starting from sum(d)/(2N) and then narrowed by
 * safeguarded interpolation and bisection, keeping the pass closest to the
 * target. The exact-N rule then
 * removes the surplus points of smallest density (ties: last in raster
 * order) or adds the deficit at the free pixels of largest density that have
 * no vertex among their 8 neighbours (ties: first in raster order), falling
 * back to the largest density overall.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/errdiff.h"

/* Relative bracket width at which the threshold search stops: the count
 * then changes by a few points at random with t, and the exact-N rule
 * settles the rest more cheaply than further passes. */
#define ERDP_ED_BRACKET_REL 1e-4

void erdp_ed_params_default(erdp_ed_params *p)
{
    if (p == NULL)
        return;
    p->gamma = 1.0;
    p->serpentine = 1;
    p->max_passes = 60;
    p->tolerance = 0;
    p->taken_feedback = 0;
    p->border_n = 0;
}

typedef struct ed_ctx {
    const float *d; /* normalised density */
    const uint8_t *taken;
    uint32_t w, h;
    int serpentine, feedback;
    double *row0, *row1; /* w+2 each, index x+1 */
    int capped;          /* the border caps apply (cap_border) */
    uint32_t lcount[4], lcap[4]; /* vertices on rows 0, H-1, columns 0, W-1; caps */
} ed_ctx;

/* Bit l set when pixel idx lies on border line l. */
static unsigned lines_of(const ed_ctx *c, size_t idx)
{
    uint32_t x = (uint32_t)(idx % c->w), y = (uint32_t)(idx / c->w);
    return (y == 0 ? 1u : 0u) | (y == c->h - 1 ? 2u : 0u) | (x == 0 ? 4u : 0u) |
           (x == c->w - 1 ? 8u : 0u);
}

/* 1 when a point at pixel idx would put a border line over its cap. */
static int on_full_line(const ed_ctx *c, size_t idx)
{
    unsigned b, l;
    if (!c->capped)
        return 0;
    b = lines_of(c, idx);
    for (l = 0; l < 4; l++)
        if (((b >> l) & 1u) && c->lcount[l] >= c->lcap[l])
            return 1;
    return 0;
}

static void count_lines(ed_ctx *c, size_t idx)
{
    unsigned b = lines_of(c, idx), l;
    for (l = 0; l < 4; l++)
        c->lcount[l] += (b >> l) & 1u;
}

/* Send error e of the pixel at padded index xi to its unvisited neighbours,
 * renormalising the weights of the targets that exist in a row with a row
 * below it. The last row keeps only its share ahead (7/16): the rest would
 * go below the image and leaks, as does all of the last pixel's error.
 * Renormalising there too sent the error every row above had passed down
 * (the positive residue of the dither, about W/4 points' worth) along the
 * last row, which turned it into a row of points: lena at 2 %, 113 of 5243
 * on row 511 with the codec defaults, 115-131 of 200 at N = 200. */
static void spread(double *cur, double *next, size_t xi, int dir, double e, int ahead,
                   int behind, int below)
{
    int wsum = (ahead ? 7 : 0) + (below ? 5 + (behind ? 3 : 0) + (ahead ? 1 : 0) : 0);
    if (!below) {
        if (ahead)
            cur[(ptrdiff_t)xi + dir] += e * (7.0 / 16.0);
        return;
    }
    e /= (double)wsum;
    if (ahead)
        cur[(ptrdiff_t)xi + dir] += 7.0 * e;
    if (below) {
        next[xi] += 5.0 * e;
        if (behind)
            next[(ptrdiff_t)xi - dir] += 3.0 * e;
        if (ahead)
            next[(ptrdiff_t)xi + dir] += 1.0 * e;
    }
}

/* The pixel at padded index xi (image column x) of a row; returns whether it
 * is a new point. Any pixel: the weights of missing targets renormalised. */
static int ed_pixel(const ed_ctx *c, double *cur, double *next, const float *drow,
                    const uint8_t *trow, uint8_t *orow, uint32_t x, uint32_t i, int dir,
                    int below, double t, double level)
{
    size_t xi = (size_t)x + 1;
    double f = (double)drow[x] + cur[xi];
    int tk = trow != NULL && trow[x];
    int b = f >= t || (c->feedback && tk);
    orow[x] = (uint8_t)(b && !tk);
    spread(cur, next, xi, dir, b ? f - level : f, i + 1 < c->w, i > 0, below);
    return b && !tk;
}

/* One dithering pass; returns the number of chosen pixels that are not taken.
 *
 * Interior pixels of every row but the last use the fixed weights, and the
 * error sent ahead stays in a register (`carry`) instead of a round trip
 * through cur[]: the next pixel adds it to cur[] exactly as the store would
 * have, so the result is bit-identical and the serial dependency chain, which
 * bounds the speed of error diffusion, is shorter. */
static uint32_t ed_pass(const ed_ctx *c, double t, uint8_t *out)
{
    uint32_t y, i, count = 0;
    double *cur = c->row0, *next = c->row1;
    const double level = 2.0 * t;
    memset(cur, 0, (c->w + 2) * sizeof *cur);
    for (y = 0; y < c->h; y++) {
        int dir = (c->serpentine && (y & 1u)) ? -1 : 1;
        int below = y + 1 < c->h;
        const float *drow = c->d + (size_t)y * c->w;
        const uint8_t *trow = c->taken != NULL ? c->taken + (size_t)y * c->w : NULL;
        uint8_t *orow = out + (size_t)y * c->w;
        memset(next, 0, (c->w + 2) * sizeof *next);
        if (!below || c->w < 3) {
            for (i = 0; i < c->w; i++)
                count += (uint32_t)ed_pixel(c, cur, next, drow, trow, orow,
                                            dir > 0 ? i : c->w - 1 - i, i, dir, below, t, level);
        } else {
            uint32_t x = dir > 0 ? 0 : c->w - 1;
            double carry = 0.0;
            const int feedback = c->feedback;
            count += (uint32_t)ed_pixel(c, cur, next, drow, trow, orow, x, 0, dir, 1, t, level);
            for (i = 1; i + 1 < c->w; i++) {
                size_t xi;
                double f, e;
                int tk, b;
                x = (uint32_t)((int32_t)x + dir);
                xi = (size_t)x + 1;
                f = (double)drow[x] + (cur[xi] + carry);
                tk = trow != NULL && trow[x];
                b = f >= t || (feedback && tk);
                orow[x] = (uint8_t)(b && !tk);
                count += (uint32_t)(b && !tk);
                /* k/16 * g in one multiplication: g/16 is exact (a power
                 * of two), so k * (g/16) and g * (k/16) round the same
                 * exact value once; one multiplication less on the chain */
                e = b ? f - level : f;
                carry = e * (7.0 / 16.0);
                next[(ptrdiff_t)xi - dir] += e * (3.0 / 16.0);
                next[xi] += e * (5.0 / 16.0);
                next[(ptrdiff_t)xi + dir] += e * (1.0 / 16.0);
            }
            x = (uint32_t)((int32_t)x + dir);
            cur[(size_t)x + 1] += carry; /* what the last interior pixel sent ahead */
            count += (uint32_t)ed_pixel(c, cur, next, drow, trow, orow, x, c->w - 1, dir, 1, t,
                                        level);
        }
        {
            double *s = cur;
            cur = next;
            next = s;
        }
    }
    return count;
}

/* Max-heap of pixel indices: larger density first, then smaller index. */
typedef struct heap {
    uint32_t *v;
    size_t n;
    const float *d;
} heap;

static int heap_before(const heap *hp, uint32_t a, uint32_t b)
{
    if (hp->d[a] != hp->d[b])
        return hp->d[a] > hp->d[b];
    return a < b;
}

static void heap_down(heap *hp, size_t i)
{
    for (;;) { /* bounded: i at least doubles each step */
        size_t l = 2 * i + 1, r = l + 1, m = i;
        uint32_t s;
        if (l < hp->n && heap_before(hp, hp->v[l], hp->v[m]))
            m = l;
        if (r < hp->n && heap_before(hp, hp->v[r], hp->v[m]))
            m = r;
        if (m == i)
            return;
        s = hp->v[i];
        hp->v[i] = hp->v[m];
        hp->v[m] = s;
        i = m;
    }
}

static void heap_build(heap *hp)
{
    size_t i = hp->n / 2;
    while (i-- > 0)
        heap_down(hp, i);
}

static uint32_t heap_pop(heap *hp)
{
    uint32_t top = hp->v[0];
    hp->v[0] = hp->v[--hp->n];
    heap_down(hp, 0);
    return top;
}

static int has_vertex_neighbour(const ed_ctx *c, const uint8_t *out, uint32_t idx)
{
    uint32_t x = idx % c->w, y = idx / c->w;
    int dx, dy;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            int64_t nx = (int64_t)x + dx, ny = (int64_t)y + dy;
            size_t n;
            if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= c->w || ny >= c->h)
                continue;
            n = (size_t)ny * c->w + (size_t)nx;
            if (out[n] || (c->taken != NULL && c->taken[n]))
                return 1;
        }
    return 0;
}

/* Put x at the root of v[0..m), a heap whose root comes last in heap order
 * (heap_before), and sift it down. */
static void later_sift_down(const heap *hp, uint32_t *v, size_t m, uint32_t x)
{
    size_t k = 0;
    for (;;) { /* bounded: k at least doubles each step */
        size_t l = 2 * k + 1, r = l + 1, j = k;
        uint32_t vj = x;
        if (l < m && heap_before(hp, vj, v[l])) {
            j = l;
            vj = v[l];
        }
        if (r < m && heap_before(hp, vj, v[r]))
            j = r;
        if (j == k)
            break;
        v[k] = v[j];
        k = j;
    }
    v[k] = x;
}

/* The next batch of a top-up phase's candidates in heap order (free pixels,
 * larger density first, then smaller index): the first `cap` of those after
 * pixel `after` in that order (every candidate when after is SIZE_MAX) into
 * v, by a bounded heap whose root is the batch's last; returns how many.
 * A batch at a time, not a heap of every pixel: 4 bytes a pixel at the
 * encoder's peak for the few points a top-up adds. */
static size_t top_up_batch(const ed_ctx *c, const uint8_t *out, size_t after, uint32_t *v,
                           size_t cap)
{
    size_t npix = (size_t)c->w * c->h, i, n = 0;
    heap hp;
    hp.d = c->d;
    hp.v = v;
    for (i = 0; i < npix; i++) {
        size_t k;
        if (out[i] || (c->taken != NULL && c->taken[i]))
            continue;
        if (after != SIZE_MAX && !heap_before(&hp, (uint32_t)after, (uint32_t)i))
            continue;
        if (n < cap) { /* sift up: the later of two goes up */
            k = n++;
            while (k > 0 && heap_before(&hp, v[(k - 1) / 2], (uint32_t)i)) {
                v[k] = v[(k - 1) / 2];
                k = (k - 1) / 2;
            }
            v[k] = (uint32_t)i;
        } else if (heap_before(&hp, (uint32_t)i, v[0])) { /* replace the last */
            later_sift_down(&hp, v, n, (uint32_t)i);
        }
    }
    /* pop the last first into the back: v ends in heap order */
    {
        size_t m = n;
        while (m > 1) {
            uint32_t last = v[0], x = v[--m];
            later_sift_down(&hp, v, m, x);
            v[m] = last;
        }
    }
    return n;
}

/* Add `deficit` points (two phases, see the file comment). */
static erd_status top_up(ed_ctx *c, uint8_t *out, uint32_t deficit,
                         const erd_allocator *a)
{
    size_t npix = (size_t)c->w * c->h, cap0 = 4 * (size_t)deficit + 4096;
    uint32_t *v;
    int phase;
    if (cap0 > npix)
        cap0 = npix;
    v = erdp_malloc_array(a, cap0 > 0 ? cap0 : 1, sizeof *v);
    if (v == NULL)
        return ERD_E_NOMEM;
    /* with the border caps, a last phase without them (tiny lattices) */
    for (phase = 0; phase < (c->capped ? 3 : 2) && deficit > 0; phase++) {
        size_t after = SIZE_MAX, cap = cap0, n, k;
        int full;
        do {
            n = top_up_batch(c, out, after, v, cap);
            full = n == cap;
            for (k = 0; k < n && deficit > 0; k++) {
                uint32_t idx = v[k];
                if ((phase == 0 && has_vertex_neighbour(c, out, idx)) ||
                    (phase < 2 && on_full_line(c, idx)))
                    continue;
                out[idx] = 1;
                if (c->capped)
                    count_lines(c, idx);
                deficit--;
            }
            if (n > 0)
                after = v[n - 1];
            if (deficit > 0 && full && cap < npix) { /* a larger batch next */
                size_t ncap = 2 * cap > npix ? npix : 2 * cap;
                uint32_t *nv = erdp_realloc_array(a, v, ncap, sizeof *v);
                if (nv == NULL) {
                    erdp_free(a, v);
                    return ERD_E_NOMEM;
                }
                v = nv;
                cap = ncap;
            }
        } while (deficit > 0 && full);
    }
    erdp_free(a, v);
    return deficit == 0 ? ERD_OK : ERD_E_INTERNAL;
}

/* Remove `surplus` points: smallest density first, ties last in raster order,
 * i.e. the reverse of the heap order over the chosen points. */
static erd_status trim(const ed_ctx *c, uint8_t *out, uint32_t surplus,
                       const erd_allocator *a)
{
    size_t npix = (size_t)c->w * c->h, i, nchosen = 0;
    heap hp;
    hp.d = c->d;
    for (i = 0; i < npix; i++) /* a heap of the chosen points, not of every pixel */
        nchosen += out[i] != 0;
    hp.v = erdp_malloc_array(a, nchosen > 0 ? nchosen : 1, sizeof(uint32_t));
    if (hp.v == NULL)
        return ERD_E_NOMEM;
    hp.n = 0;
    for (i = 0; i < npix; i++)
        if (out[i])
            hp.v[hp.n++] = (uint32_t)i;
    heap_build(&hp);
    /* pop everything in heap order; the last `surplus` popped go */
    {
        size_t keep = hp.n - surplus, k = 0;
        while (hp.n > 0) {
            uint32_t idx = heap_pop(&hp);
            if (k++ >= keep)
                out[idx] = 0;
        }
    }
    erdp_free(a, hp.v);
    return ERD_OK;
}

/* No border line (row 0 or H-1, column 0 or W-1) may hold more than
 * max(8, 3 N / H) vertices (W for a column), N the vertices in all (taken
 * pixels included): a line over its cap gives up its chosen points of
 * smallest density, and the same number is added elsewhere by the top-up
 * rule, off the lines at their cap. Error diffusion runs along the border
 * with one-sided neighbourhoods, and the refinement's error density is
 * largest there (border pixels lie on hull edges, interpolated from two
 * vertices), which left up to 48 of 5243 vertices on lena's row 511. */
static erd_status cap_border(ed_ctx *c, uint8_t *out, uint32_t target, uint32_t border_n,
                             const erd_allocator *a)
{
    size_t npix = (size_t)c->w * c->h, i;
    uint32_t ntaken = 0, line, moved = 0;
    if (c->w < 3 || c->h < 3)
        return ERD_OK;
    for (i = 0; c->taken != NULL && i < npix; i++)
        ntaken += c->taken[i] != 0;
    memset(c->lcount, 0, sizeof c->lcount);
    for (line = 0; line < 4; line++) {
        double lim = 3.0 * (double)(border_n != 0 ? border_n : target + ntaken) /
                     (double)(line < 2 ? c->h : c->w);
        c->lcap[line] = (uint32_t)floor(lim > 8.0 ? lim : 8.0);
    }
    for (line = 0; line < 4; line++) {
        int row = line < 2;
        uint32_t len = row ? c->w : c->h, k;
        for (k = 0; k < len; k++) {
            size_t idx = row ? (size_t)(line == 0 ? 0 : c->h - 1) * c->w + k
                             : (size_t)k * c->w + (line == 2 ? 0 : c->w - 1);
            c->lcount[line] += out[idx] || (c->taken != NULL && c->taken[idx]);
        }
    }
    for (line = 0; line < 4; line++) {
        int row = line < 2;
        uint32_t len = row ? c->w : c->h, k;
        while (c->lcount[line] > c->lcap[line]) {
            /* the chosen point of smallest density on the line (the last on ties) */
            size_t at = SIZE_MAX;
            unsigned b, l;
            for (k = 0; k < len; k++) {
                size_t idx = row ? (size_t)(line == 0 ? 0 : c->h - 1) * c->w + k
                                 : (size_t)k * c->w + (line == 2 ? 0 : c->w - 1);
                if (out[idx] && (at == SIZE_MAX || c->d[idx] <= c->d[at]))
                    at = idx;
            }
            if (at == SIZE_MAX)
                break; /* only taken pixels left there */
            out[at] = 0;
            b = lines_of(c, at);
            for (l = 0; l < 4; l++)
                c->lcount[l] -= (b >> l) & 1u;
            moved++;
        }
    }
    c->capped = 1;
    return moved > 0 ? top_up(c, out, moved, a) : ERD_OK;
}

erd_status erdp_ed_exact_count(const float *density, uint32_t w, uint32_t h,
                               const uint8_t *taken, uint8_t *out, uint32_t have,
                               uint32_t target, uint32_t border_n, const erd_allocator *a)
{
    ed_ctx ctx;
    size_t npix, i, free_px = 0;
    erd_status st = ERD_OK;
    if (density == NULL || out == NULL || a == NULL || erdp_mul_overflow(w, h, &npix))
        return ERD_E_INVALID_ARG;
    for (i = 0; i < npix; i++)
        free_px += !(taken != NULL && taken[i]);
    if (target > free_px)
        return ERD_E_INVALID_ARG;
    memset(&ctx, 0, sizeof ctx);
    ctx.d = density;
    ctx.taken = taken;
    ctx.w = w;
    ctx.h = h;
    if (have > target)
        st = trim(&ctx, out, have - target, a);
    else if (have < target)
        st = top_up(&ctx, out, target - have, a);
    return st == ERD_OK ? cap_border(&ctx, out, target, border_n, a) : st;
}

static erd_status check(const float *density, uint32_t w, uint32_t h,
                        const erdp_ed_params *p, const uint8_t *taken, uint32_t target,
                        const erd_allocator *a, const uint8_t *out, size_t *npix)
{
    size_t i, free_px = 0;
    if (density == NULL || a == NULL || out == NULL || p == NULL || w == 0 || h == 0)
        return ERD_E_INVALID_ARG;
    if (!(p->gamma > 0.0) || !isfinite(p->gamma) || p->max_passes == 0)
        return ERD_E_INVALID_ARG;
    if (erdp_mul_overflow(w, h, npix) || *npix > UINT32_MAX ||
        erdp_mul_overflow(*npix, sizeof(double), &i) || w > UINT32_MAX - 2)
        return ERD_E_LIMIT;
    for (i = 0; i < *npix; i++) {
        if (!(density[i] >= 0.0f) || !isfinite(density[i]))
            return ERD_E_INVALID_ARG;
        free_px += !(taken != NULL && taken[i]);
    }
    if (target > free_px)
        return ERD_E_INVALID_ARG;
    return ERD_OK;
}

erd_status erdp_error_diffusion(const float *density, uint32_t w, uint32_t h,
                                const erdp_ed_params *p, const uint8_t *taken,
                                uint32_t target, const erd_allocator *a, uint8_t *out,
                                uint32_t *passes)
{
    erdp_ed_params def;
    size_t npix = 0, i;
    float *d = NULL;
    uint8_t *best = NULL;
    double sum = 0.0, maxv = 0.0, t, lo, hi;
    uint32_t npass = 0, c, best_count = 0, diff_best = UINT32_MAX;
    ed_ctx ctx;
    erd_status st;
    int have_lo = 0, have_hi = 0;
    if (p == NULL) {
        erdp_ed_params_default(&def);
        p = &def;
    }
    st = check(density, w, h, p, taken, target, a, out, &npix);
    if (st != ERD_OK)
        return st;
    if (passes != NULL)
        *passes = 0;
    memset(out, 0, npix);
    if (target == 0)
        return ERD_OK;

    memset(&ctx, 0, sizeof ctx);
    d = erdp_malloc_array(a, npix, sizeof(float));
    best = erdp_malloc(a, npix);
    ctx.row0 = erdp_malloc_array(a, (size_t)w + 2, sizeof(double));
    ctx.row1 = erdp_malloc_array(a, (size_t)w + 2, sizeof(double));
    if (d == NULL || best == NULL || ctx.row0 == NULL || ctx.row1 == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    for (i = 0; i < npix; i++)
        if (density[i] > maxv)
            maxv = density[i];
    for (i = 0; i < npix; i++) {
        double v = maxv > 0.0 ? (double)density[i] / maxv : 1.0;
        if (p->gamma != 1.0)
            v = pow(v, p->gamma);
        d[i] = (float)v;
        sum += (double)d[i];
    }
    ctx.d = d;
    ctx.taken = taken;
    ctx.w = w;
    ctx.h = h;
    ctx.serpentine = p->serpentine != 0;
    ctx.feedback = p->taken_feedback != 0;

    /* Threshold search. The dither conserves mass but for the last row, so
     * count(t) is close to sum(d)/(2t): step by that model until the target
     * is bracketed (lo: too many points, hi: too few), then interpolate in
     * 1/t inside the bracket, bisecting whenever the same end moved twice in
     * a row (the dither is chaotic, so the model is only a guide). The best
     * pass so far is kept in `best`. */
    t = sum > 0.0 ? sum / (2.0 * target) : 1.0;
    lo = hi = t;
    {
        uint32_t c_lo = 0, c_hi = 0;
        int last_side = 0, same = 0;
        while (npass < p->max_passes) {
            uint32_t diff;
            int side;
            c = ed_pass(&ctx, t, out);
            npass++;
            diff = c > target ? c - target : target - c;
            if (diff < diff_best || (diff == diff_best && c > best_count)) {
                diff_best = diff;
                best_count = c;
                memcpy(best, out, npix);
            }
            if (diff <= p->tolerance)
                break;
            side = c > target ? 1 : 2;
            same = side == last_side;
            last_side = side;
            if (side == 1) {
                lo = t;
                c_lo = c;
                have_lo = 1;
            } else {
                hi = t;
                c_hi = c;
                have_hi = 1;
            }
            if (!(have_lo && have_hi)) {
                double ratio = c > 0 ? (double)c / (double)target : 0.5;
                t *= ratio < 0.5 ? 0.5 : ratio > 2.0 ? 2.0 : ratio;
            } else {
                double u_lo = 1.0 / lo, u_hi = 1.0 / hi;
                double u = u_hi + ((double)target - c_hi) * (u_lo - u_hi) / ((double)c_lo - c_hi);
                t = 1.0 / u;
                if (same || !(lo < t && t < hi))
                    t = 0.5 * (lo + hi);
            }
            if (!(t > 0.0) || !isfinite(t) || (have_lo && have_hi && !(lo < t && t < hi)))
                break; /* the bracket can shrink no further */
            if (have_lo && have_hi && hi - lo <= ERDP_ED_BRACKET_REL * hi)
                break; /* below this the count only flickers (the dither is chaotic) */
        }
    }
    memcpy(out, best, npix);
    if (best_count > target)
        st = trim(&ctx, out, best_count - target, a);
    else if (best_count < target)
        st = top_up(&ctx, out, target - best_count, a);
    if (st == ERD_OK)
        st = cap_border(&ctx, out, target, p->border_n, a);
    if (passes != NULL)
        *passes = npass;
done:
    erdp_free(a, d);
    erdp_free(a, best);
    erdp_free(a, ctx.row0);
    erdp_free(a, ctx.row1);
    return st;
}
