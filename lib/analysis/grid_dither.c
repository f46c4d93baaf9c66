/*
 * Grid dither: bilinear density from the grid, serpentine Floyd-Steinberg in
 * 64-bit integers, and the encoder's threshold search.
 *
 * Integers, not floating point, because the decoder must repeat the dither
 * bit for bit on every platform (a fused multiply-add or an x87 register
 * would move a point). The error e of a site is split with the weights
 * 7 (ahead), 3 (behind-below), 5 (below), 1 (ahead-below) over the targets
 * that exist, each share floor(e * w / wsum) except the last existing
 * target's, which takes the remainder: the dither conserves mass exactly but
 * on the last row, whose share below leaks.
 */
#include <math.h>
#include <string.h>

#include "analysis/grid_dither.h"

uint32_t erdp_grid_level_density(uint32_t q)
{
    if (q == 0 || q > ERDP_GRID_MAX_LEVEL)
        return 0;
    return (4u + ((q - 1) & 3u)) << ((q - 1) >> 2);
}

int erdp_grid_fits(const erdp_grid *g, uint32_t w, uint32_t h)
{
    uint32_t b;
    if (g == NULL || g->level == NULL || w == 0 || h == 0 || g->log2b < ERDP_GRID_MIN_LOG2 ||
        g->log2b > ERDP_GRID_MAX_LOG2 || g->threshold == 0)
        return 0;
    b = 1u << g->log2b;
    return g->gw == (w - 1) / b + 1 && g->gh == (h - 1) / b + 1;
}

erd_status erdp_grid_alloc(erdp_grid *g, uint32_t w, uint32_t h, uint32_t log2b,
                           const erd_allocator *a)
{
    uint32_t b;
    if (g == NULL || w == 0 || h == 0 || log2b < ERDP_GRID_MIN_LOG2 ||
        log2b > ERDP_GRID_MAX_LOG2)
        return ERD_E_INVALID_ARG;
    b = 1u << log2b;
    g->log2b = log2b;
    g->gw = (w - 1) / b + 1;
    g->gh = (h - 1) / b + 1;
    g->threshold = 1;
    g->level = erdp_calloc(a, (size_t)g->gw * g->gh, 1);
    return g->level != NULL ? ERD_OK : ERD_E_NOMEM;
}

void erdp_grid_free(erdp_grid *g, const erd_allocator *a)
{
    if (g == NULL)
        return;
    erdp_free(a, g->level);
    g->level = NULL;
}

erd_status erdp_grid_copy(erdp_grid *dst, const erdp_grid *src, const erd_allocator *a)
{
    size_t n = (size_t)src->gw * src->gh;
    *dst = *src;
    dst->level = erdp_malloc(a, n);
    if (dst->level == NULL)
        return ERD_E_NOMEM;
    memcpy(dst->level, src->level, n);
    return ERD_OK;
}

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* floor(a / 16) without a division (the interior sites' common case). */
static int64_t floor_div16(int64_t a)
{
    return a >= 0 ? a / 16 : -((15 - a) / 16);
}

/* Interpolation taps of one axis: site i lies between cells c0 and c1 with
 * weights w0 + w1 = 2B (cell centres at (c + 1/2) B, site centres at
 * i + 1/2; outside the outer centres both taps are the outer cell). */
typedef struct taps {
    uint32_t c0, c1;
    int64_t w0, w1;
} taps;

static taps axis_taps(uint32_t i, uint32_t log2b, uint32_t cells)
{
    int64_t b2 = (int64_t)2 << log2b, num = 2 * (int64_t)i + 1 - ((int64_t)1 << log2b);
    int64_t c = floor_div(num, b2), r = num - c * b2;
    taps t;
    t.c0 = c < 0 ? 0 : (uint32_t)c;
    t.c1 = c + 1 >= (int64_t)cells ? cells - 1 : (uint32_t)(c + 1);
    if (c < 0)
        t.c1 = 0;
    t.w0 = b2 - r;
    t.w1 = r;
    return t;
}

typedef struct dither_work {
    taps *xt;        /* w column taps */
    int64_t *rowd;   /* gw: the grid row interpolated vertically */
    int64_t *e0, *e1; /* w + 2 errors each, index x + 1 */
} dither_work;

static void work_free(dither_work *wk, const erd_allocator *a)
{
    erdp_free(a, wk->xt);
    erdp_free(a, wk->rowd);
    erdp_free(a, wk->e0);
    erdp_free(a, wk->e1);
}

static erd_status work_alloc(dither_work *wk, const erdp_grid *g, uint32_t w,
                             const erd_allocator *a)
{
    uint32_t x;
    wk->xt = erdp_malloc_array(a, w, sizeof *wk->xt);
    wk->rowd = erdp_malloc_array(a, g->gw, sizeof *wk->rowd);
    wk->e0 = erdp_malloc_array(a, (size_t)w + 2, sizeof *wk->e0);
    wk->e1 = erdp_malloc_array(a, (size_t)w + 2, sizeof *wk->e1);
    if (wk->xt == NULL || wk->rowd == NULL || wk->e0 == NULL || wk->e1 == NULL) {
        work_free(wk, a);
        return ERD_E_NOMEM;
    }
    for (x = 0; x < w; x++)
        wk->xt[x] = axis_taps(x, g->log2b, g->gw);
    return ERD_OK;
}

static void grid_row(const erdp_grid *g, uint32_t y, int64_t *rowd)
{
    taps t = axis_taps(y, g->log2b, g->gh);
    const uint8_t *l0 = g->level + (size_t)t.c0 * g->gw, *l1 = g->level + (size_t)t.c1 * g->gw;
    uint32_t c;
    for (c = 0; c < g->gw; c++)
        rowd[c] = t.w0 * erdp_grid_level_density(l0[c]) + t.w1 * erdp_grid_level_density(l1[c]);
}

static int64_t site_density(const dither_work *wk, uint32_t x)
{
    const taps *t = &wk->xt[x];
    return t->w0 * wk->rowd[t->c0] + t->w1 * wk->rowd[t->c1];
}

/* The error e of a border site: only the targets that exist, in the order
 * ahead, behind-below, below, ahead-below; each but the last gets
 * floor(e * weight / S), the last the rest. On the last row the site sends
 * floor(e * 7 / 16) ahead and the rest leaks (formats/erd.md 5.3.2: the
 * residue every row passed down would otherwise all turn into points along
 * the last row). */
static void spread_border(int64_t *cur, int64_t *next, ptrdiff_t xi, int dir, int64_t e,
                          int ahead, int behind, int below)
{
    int64_t *dst[4], wt[4], wsum = 0, given = 0;
    int n = 0, k;
    if (!below) {
        if (ahead)
            cur[xi + dir] += floor_div16(e * 7);
        return;
    }
    if (ahead) {
        dst[n] = &cur[xi + dir];
        wt[n++] = 7;
    }
    if (below) {
        if (behind) {
            dst[n] = &next[xi - dir];
            wt[n++] = 3;
        }
        dst[n] = &next[xi];
        wt[n++] = 5;
        if (ahead) {
            dst[n] = &next[xi + dir];
            wt[n++] = 1;
        }
    }
    for (k = 0; k < n; k++)
        wsum += wt[k];
    for (k = 0; k + 1 < n; k++) {
        int64_t s = floor_div(e * wt[k], wsum);
        *dst[k] += s;
        given += s;
    }
    if (n > 0)
        *dst[n - 1] += e - given;
}

static uint32_t dither_pass(const erdp_grid *g, const dither_work *wk, uint32_t w, uint32_t h,
                            uint8_t *map, uint8_t taken, uint8_t mark)
{
    int64_t *cur = wk->e0, *next = wk->e1, level = 2 * (int64_t)g->threshold;
    uint32_t y, i, count = 0;
    memset(cur, 0, ((size_t)w + 2) * sizeof *cur);
    for (y = 0; y < h; y++) {
        int dir = (y & 1u) ? -1 : 1, below = y + 1 < h;
        uint8_t *row = map + (size_t)y * w;
        memset(next, 0, ((size_t)w + 2) * sizeof *next);
        grid_row(g, y, wk->rowd);
        for (i = 0; i < w; i++) {
            uint32_t x = dir > 0 ? i : w - 1 - i;
            ptrdiff_t xi = (ptrdiff_t)x + 1;
            int64_t f = site_density(wk, x) + cur[xi], e = f;
            int tk = (row[x] & taken) != 0, ahead = i + 1 < w, behind = i > 0;
            row[x] &= (uint8_t)~mark;
            if (tk || f >= (int64_t)g->threshold) {
                if (!tk) {
                    row[x] |= mark;
                    count++;
                }
                e = f - level;
            }
            if (ahead && behind && below) { /* interior: S = 16, the same split */
                int64_t s7 = floor_div16(e * 7), s3 = floor_div16(e * 3);
                int64_t s5 = floor_div16(e * 5);
                cur[xi + dir] += s7;
                next[xi - dir] += s3;
                next[xi] += s5;
                next[xi + dir] += e - s7 - s3 - s5;
            } else {
                spread_border(cur, next, xi, dir, e, ahead, behind, below);
            }
        }
        {
            int64_t *s = cur;
            cur = next;
            next = s;
        }
    }
    return count;
}

/* The checks and scratch space shared by the dither and the search. */
static erd_status begin(const erdp_grid *g, uint32_t w, uint32_t h, const uint8_t *map,
                        uint8_t taken, uint8_t mark, const erd_allocator *a,
                        const uint32_t *count, dither_work *wk)
{
    if (!erdp_grid_fits(g, w, h) || map == NULL || a == NULL || count == NULL || mark == 0 ||
        (taken & mark) != 0 || w > UINT32_MAX - 2)
        return ERD_E_INVALID_ARG;
    return work_alloc(wk, g, w, a);
}

erd_status erdp_grid_dither(const erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map,
                            uint8_t taken, uint8_t mark, const erd_allocator *a,
                            uint32_t *count)
{
    dither_work wk;
    erd_status st = begin(g, w, h, map, taken, mark, a, count, &wk);
    if (st != ERD_OK)
        return st;
    *count = dither_pass(g, &wk, w, h, map, taken, mark);
    work_free(&wk, a);
    return ERD_OK;
}

/* Mean of density^gamma over cell (cx, cy). */
static double cell_mean(const erdp_grid *g, const float *density, uint32_t w, uint32_t h,
                        double gamma, uint32_t cx, uint32_t cy)
{
    uint32_t b = 1u << g->log2b, x, y, cnt = 0;
    double s = 0.0;
    for (y = cy * b; y < cy * b + b && y < h; y++)
        for (x = cx * b; x < cx * b + b && x < w; x++, cnt++) {
            double v = (double)density[(size_t)y * w + x];
            s += gamma == 1.0 ? v : pow(v, gamma);
        }
    return s / (double)cnt;
}

erd_status erdp_grid_set_levels(erdp_grid *g, const float *density, uint32_t w, uint32_t h,
                                double gamma, const erd_allocator *a)
{
    size_t n = (size_t)g->gw * g->gh, i;
    double *mean = erdp_malloc_array(a, n, sizeof *mean), mx = 0.0;
    uint32_t cx, cy, q;
    if (mean == NULL)
        return ERD_E_NOMEM;
    for (cy = 0; cy < g->gh; cy++)
        for (cx = 0; cx < g->gw; cx++) {
            double m = cell_mean(g, density, w, h, gamma, cx, cy);
            mean[(size_t)cy * g->gw + cx] = m;
            if (m > mx)
                mx = m;
        }
    for (i = 0; i < n; i++) {
        const double top = (double)erdp_grid_level_density(ERDP_GRID_MAX_LEVEL);
        double v = mx > 0.0 ? mean[i] / mx * top : top; /* all zero: uniform */
        uint32_t best = 0;
        /* nearest level by ratio; below half the smallest level: 0 */
        if (v >= 2.0) {
            double bestr = 0.0;
            for (q = 1; q <= ERDP_GRID_MAX_LEVEL; q++) {
                double d = (double)erdp_grid_level_density(q);
                double r = d > v ? d / v : v / d;
                if (best == 0 || r < bestr) {
                    best = q;
                    bestr = r;
                }
            }
        }
        g->level[i] = (uint8_t)best;
    }
    erdp_free(a, mean);
    return ERD_OK;
}

erd_status erdp_grid_site_density(const erdp_grid *g, uint32_t w, uint32_t h,
                                 const erd_allocator *a, float *out)
{
    dither_work wk;
    uint32_t x, y;
    erd_status st;
    if (!erdp_grid_fits(g, w, h) || out == NULL || a == NULL || w > UINT32_MAX - 2)
        return ERD_E_INVALID_ARG;
    st = work_alloc(&wk, g, w, a);
    if (st != ERD_OK)
        return st;
    for (y = 0; y < h; y++) {
        grid_row(g, y, wk.rowd);
        for (x = 0; x < w; x++)
            out[(size_t)y * w + x] = (float)site_density(&wk, x);
    }
    work_free(&wk, a);
    return ERD_OK;
}

erd_status erdp_grid_search(erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map, uint8_t taken,
                            uint8_t mark, uint32_t target, const erd_allocator *a,
                            uint32_t *count, uint32_t *passes)
{
    dither_work wk;
    erd_status st;
    double sum = 0.0, t;
    uint32_t y, x, ntaken = 0, pass, npass = 0, best_t = 1, best_c = 0, diff_best = UINT32_MAX;
    uint32_t lo = 0, hi = 0, c_lo = 0, c_hi = 0; /* lo: too many points, hi: too few */
    int last_side = 0;
    g->threshold = 1;
    st = begin(g, w, h, map, taken, mark, a, count, &wk);
    if (st != ERD_OK)
        return st;
    for (y = 0; y < h; y++) {
        const uint8_t *row = map + (size_t)y * w;
        grid_row(g, y, wk.rowd);
        for (x = 0; x < w; x++) {
            sum += (double)site_density(&wk, x);
            ntaken += (row[x] & taken) != 0;
        }
    }
    /* With feedback every "on" site emits 2T, so count + ntaken ~ sum / 2T. */
    t = sum / (2.0 * ((double)target + (double)ntaken));
    for (pass = 0; pass < 48; pass++) {
        uint32_t tt = t < 1.0 ? 1u : t > 4294967295.0 ? UINT32_MAX : (uint32_t)t, c, diff;
        int side;
        g->threshold = tt;
        c = dither_pass(g, &wk, w, h, map, taken, mark);
        npass++;
        diff = c > target ? c - target : target - c;
        if (diff < diff_best || (diff == diff_best && c > best_c)) {
            diff_best = diff;
            best_c = c;
            best_t = tt;
        }
        if (diff == 0)
            break;
        side = c > target ? 1 : 2;
        if (side == 1) {
            if (tt == UINT32_MAX)
                break;
            lo = tt;
            c_lo = c;
        } else {
            if (tt == 1)
                break;
            hi = tt;
            c_hi = c;
        }
        if (lo == 0 || hi == 0) {
            double r = (double)c / (double)target;
            t = (double)tt * (r < 0.5 ? 0.5 : r > 2.0 ? 2.0 : r);
            if (floor(t) == (double)tt) /* t <= 2 * UINT32_MAX here */
                t = side == 1 ? (double)tt + 1.0 : (double)tt - 1.0;
        } else {
            if (hi <= lo + 1)
                break; /* adjacent thresholds: nothing in between */
            /* interpolate in 1/T; bisect when the same end moved twice */
            t = 1.0 / (1.0 / hi + ((double)target - c_hi) * (1.0 / lo - 1.0 / hi) /
                                      ((double)c_lo - (double)c_hi));
            if (side == last_side || !(t > lo && t < hi))
                t = 0.5 * ((double)lo + (double)hi);
            if ((uint32_t)t <= lo || (uint32_t)t >= hi)
                t = (double)lo + (double)((hi - lo) / 2);
        }
        last_side = side;
    }
    *count = best_c;
    if (g->threshold != best_t) { /* the map holds the last pass: redo the best one */
        g->threshold = best_t;
        *count = dither_pass(g, &wk, w, h, map, taken, mark);
        npass++;
    }
    if (passes != NULL)
        *passes = npass;
    work_free(&wk, a);
    return *count == best_c ? ERD_OK : ERD_E_INTERNAL;
}
