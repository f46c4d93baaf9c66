/* The encoder side of the grid dither: levels from a density map, the
 * density the dither diffuses, and the search for the threshold that
 * chooses a given number of sites. */
#include <math.h>

#include "generate/grid_search.h"

/* Mean of density^gamma over cell (cx, cy), the sites with near[i] set
 * scaled (a float, as a scaled copy of the map would hold). */
static double cell_mean(const erdp_grid *g, const float *density, const uint8_t *near,
                        double near_scale, uint32_t w, uint32_t h, double gamma, uint32_t cx,
                        uint32_t cy)
{
    uint32_t b = 1u << g->log2b, x, y, cnt = 0;
    double s = 0.0;
    for (y = cy * b; y < cy * b + b && y < h; y++)
        for (x = cx * b; x < cx * b + b && x < w; x++, cnt++) {
            size_t i = (size_t)y * w + x;
            double v = near != NULL && near[i] ? (double)(float)(density[i] * near_scale)
                                               : (double)density[i];
            s += gamma == 1.0 ? v : pow(v, gamma);
        }
    return s / (double)cnt;
}

erd_status erdp_grid_set_levels(erdp_grid *g, const float *density, const uint8_t *near,
                                double near_scale, uint32_t w, uint32_t h, double gamma,
                                const erd_allocator *a)
{
    size_t n = (size_t)g->gw * g->gh, i;
    double *mean = erdp_malloc_array(a, n, sizeof *mean), mx = 0.0;
    uint32_t cx, cy, q;
    if (mean == NULL)
        return ERD_E_NOMEM;
    for (cy = 0; cy < g->gh; cy++)
        for (cx = 0; cx < g->gw; cx++) {
            double m = cell_mean(g, density, near, near_scale, w, h, gamma, cx, cy);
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
    erdp_grid_work wk;
    uint32_t x, y;
    erd_status st;
    if (!erdp_grid_fits(g, w, h) || out == NULL || a == NULL || w > UINT32_MAX - 2)
        return ERD_E_INVALID_ARG;
    st = erdp_grid_work_alloc(&wk, g, w, a);
    if (st != ERD_OK)
        return st;
    for (y = 0; y < h; y++) {
        erdp_grid_work_row(g, y, &wk);
        for (x = 0; x < w; x++)
            out[(size_t)y * w + x] = (float)erdp_grid_work_site(&wk, x);
    }
    erdp_grid_work_free(&wk, a);
    return ERD_OK;
}

erd_status erdp_grid_search(erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map, uint8_t taken,
                            uint8_t mark, uint32_t target, const erd_allocator *a,
                            uint32_t *count, uint32_t *passes)
{
    erdp_grid_work wk;
    erd_status st;
    double sum = 0.0, t;
    uint32_t y, x, ntaken = 0, pass, npass = 0, best_t = 1, best_c = 0, diff_best = UINT32_MAX;
    uint32_t lo = 0, hi = 0, c_lo = 0, c_hi = 0; /* lo: too many points, hi: too few */
    int last_side = 0;
    g->threshold = 1;
    st = count == NULL ? ERD_E_INVALID_ARG
                        : erdp_grid_work_begin(g, w, h, map, taken, mark, a, &wk);
    if (st != ERD_OK)
        return st;
    for (y = 0; y < h; y++) {
        const uint8_t *row = map + (size_t)y * w;
        erdp_grid_work_row(g, y, &wk);
        for (x = 0; x < w; x++) {
            sum += (double)erdp_grid_work_site(&wk, x);
            ntaken += (row[x] & taken) != 0;
        }
    }
    /* With feedback every "on" site emits 2T, so count + ntaken ~ sum / 2T. */
    t = sum / (2.0 * ((double)target + (double)ntaken));
    for (pass = 0; pass < 48; pass++) {
        uint32_t tt = t < 1.0 ? 1u : t > 4294967295.0 ? UINT32_MAX : (uint32_t)t, c, diff;
        int side;
        g->threshold = tt;
        c = erdp_grid_dither_pass(g, &wk, w, h, map, taken, mark);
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
        *count = erdp_grid_dither_pass(g, &wk, w, h, map, taken, mark);
        npass++;
    }
    if (passes != NULL)
        *passes = npass;
    erdp_grid_work_free(&wk, a);
    return *count == best_c ? ERD_OK : ERD_E_INTERNAL;
}
