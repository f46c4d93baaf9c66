/*
 * Fixed points first, then error diffusion for the rest of the budget.
 *
 * The pixels of the fixed points are marked "taken": error diffusion never
 * chooses them and counts only new pixels, so the total is exact whatever
 * the overlap between the dither and the polylines. The optional density
 * modifier lowers the density next to constrained segments, whose pixels the
 * discontinuity already models.
 */
#include <math.h>
#include <string.h>

#include "generate/sample.h"

/* Mark the pixels within about one pixel of segment a-b: walk it in steps of
 * at most half a pixel and mark the 4-neighbourhood of each rounded sample. */
static void mark_segment(uint8_t *near, uint32_t w, uint32_t h, const int32_t *a,
                         const int32_t *b)
{
    int64_t dx = (int64_t)b[0] - a[0], dy = (int64_t)b[1] - a[1];
    int64_t len = (dx < 0 ? -dx : dx) > (dy < 0 ? -dy : dy) ? (dx < 0 ? -dx : dx)
                                                             : (dy < 0 ? -dy : dy);
    int64_t steps = 2 * len, s;
    static const int off[5][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (s = 0; s <= steps; s++) {
        double t = steps > 0 ? (double)s / (double)steps : 0.0;
        int64_t x = (int64_t)floor(a[0] + t * (double)dx + 0.5);
        int64_t y = (int64_t)floor(a[1] + t * (double)dy + 0.5);
        int k;
        for (k = 0; k < 5; k++) {
            int64_t nx = x + off[k][0], ny = y + off[k][1];
            if (nx >= 0 && ny >= 0 && nx < w && ny < h)
                near[(size_t)ny * w + (size_t)nx] = 1;
        }
    }
}

/* Mark the lattice sites that lie exactly on segment a-b. */
static void mark_lattice(uint8_t *mask, uint32_t w, const int32_t *a, const int32_t *b)
{
    int64_t dx = (int64_t)b[0] - a[0], dy = (int64_t)b[1] - a[1];
    int64_t g = dx < 0 ? -dx : dx, r = dy < 0 ? -dy : dy, k;
    while (r != 0) { /* g = gcd(|dx|, |dy|) */
        int64_t t = g % r;
        g = r;
        r = t;
    }
    if (g == 0)
        g = 1;
    for (k = 0; k <= g; k++)
        mask[(size_t)(a[1] + k * (dy / g)) * w + (size_t)(a[0] + k * (dx / g))] = 1;
}

/* The grid dither of `density` (scaled by near_scale where near is set,
 * when near is not NULL; chosen[] may be near) for `target` new points into
 * chosen[] (1 = chosen), exact count and the border caps of a mesh of
 * border_n vertices included; `taken` marks the fixed sites, the segments
 * are the fixed set's. The density is read only for the levels: *owned, if
 * not NULL, is freed then. */
static erd_status grid_choose(const float *density, const uint8_t *near, double near_scale,
                              float **owned, uint32_t w, uint32_t h, uint8_t *taken,
                              const int32_t *fixed, const uint32_t *segs, uint32_t nsegs,
                              uint32_t target, uint32_t border_n, uint32_t log2b, double gamma,
                              const erd_allocator *a, uint8_t *chosen, uint32_t *passes,
                              erdp_grid *grid)
{
    size_t npix = (size_t)w * h, i;
    float *site = NULL;
    uint8_t *avoid = NULL;
    uint32_t count = 0, k;
    erd_status st = erdp_grid_alloc(grid, w, h, log2b, a);
    if (st != ERD_OK)
        return st;
    grid->leak = 1; /* the last row does not collect the leftover (format 1.1) */
    st = erdp_grid_set_levels(grid, density, near, near_scale, w, h, gamma, a);
    if (owned != NULL) {
        erdp_free(a, *owned);
        *owned = NULL;
    }
    if (st != ERD_OK)
        return st;
    /* taken sites are bit 1 of chosen[], the dither marks bit 2 */
    for (i = 0; i < npix; i++)
        chosen[i] = taken[i] ? 1u : 0u;
    st = erdp_grid_search(grid, w, h, chosen, 1u, 2u, target, a, &count, passes);
    if (st != ERD_OK)
        return st;
    for (i = 0; i < npix; i++)
        chosen[i] = (uint8_t)((chosen[i] >> 1) & 1u);
    /* the exact count, and the border caps (errdiff.h), even when the
     * dither hit the count */
    /* Corrections never add a site that lies on a constrained segment: the
     * segment's split makes it a polyline vertex, which the decoder's dither
     * takes as occupied (always on) where ours had it off, and every site
     * after it would then differ (formats/erd.md 5.3.2). */
    site = erdp_malloc_array(a, npix, sizeof *site);
    avoid = erdp_malloc(a, npix);
    if (site == NULL || avoid == NULL) {
        erdp_free(a, site);
        erdp_free(a, avoid);
        return ERD_E_NOMEM;
    }
    memcpy(avoid, taken, npix);
    for (k = 0; k < nsegs; k++)
        mark_lattice(avoid, w, fixed + 2 * segs[2 * k], fixed + 2 * segs[2 * k + 1]);
    st = erdp_grid_site_density(grid, w, h, a, site);
    if (st == ERD_OK)
        st = erdp_ed_exact_count(site, w, h, avoid, chosen, count, target, border_n, a);
    erdp_free(a, site);
    erdp_free(a, avoid);
    return st;
}

/* erdp_sample_points; `owned` (NULL or the density itself) is freed once
 * read. */
static erd_status sample_points(const float *density, float *owned, uint32_t w, uint32_t h,
                                const erdp_sample_params *p, const erdp_fixed_set *fs,
                                uint32_t total, const erd_allocator *a, erdp_point_set *res)
{
    size_t npix, i;
    uint8_t *taken = NULL, *chosen = NULL;
    float *dens = NULL;
    int32_t *pts = NULL;
    uint32_t ndist = 0, k, out = 0, passes = 0;
    const int32_t *fixed;
    const uint32_t *segs;
    uint32_t nfixed, nsegs;
    erdp_grid grid;
    int scaled = 0;
    erd_status st = ERD_OK;
    grid.level = NULL;
    if (res != NULL) {
        memset(res, 0, sizeof *res);
        res->grid.level = NULL;
    }
    if (density == NULL || p == NULL || fs == NULL || a == NULL || res == NULL || w == 0 ||
        h == 0 || (fs->n > 0 && fs->xy == NULL) || (fs->nsegs > 0 && fs->segs == NULL) ||
        !(p->edge_density_scale >= 0.0 && p->edge_density_scale <= 1.0) ||
        (p->grid_log2 != 0 &&
         (p->grid_log2 < ERDP_GRID_MIN_LOG2 || p->grid_log2 > ERDP_GRID_MAX_LOG2)))
        st = ERD_E_INVALID_ARG;
    if (st != ERD_OK)
        goto fail;
    fixed = fs->xy;
    segs = fs->segs;
    nfixed = fs->n;
    nsegs = fs->nsegs;
    if (erdp_mul_overflow(w, h, &npix) || npix > UINT32_MAX)
        st = ERD_E_LIMIT;
    else if (total > npix)
        st = ERD_E_INVALID_ARG;
    if (st != ERD_OK)
        goto fail;
    for (k = 0; k < nfixed; k++)
        if (fixed[2 * k] < 0 || fixed[2 * k + 1] < 0 || (uint32_t)fixed[2 * k] >= w ||
            (uint32_t)fixed[2 * k + 1] >= h)
            st = ERD_E_INVALID_ARG;
    for (k = 0; k < 2 * nsegs; k++)
        if (segs[k] >= nfixed)
            st = ERD_E_INVALID_ARG;
    if (st != ERD_OK)
        goto fail;

    taken = erdp_calloc(a, npix, 1);
    chosen = erdp_malloc(a, npix);
    pts = erdp_malloc_array(a, total, 2 * sizeof(int32_t));
    if (taken == NULL || chosen == NULL || pts == NULL) {
        st = ERD_E_NOMEM;
        goto fail;
    }
    for (k = 0; k < nfixed; k++) {
        size_t idx = (size_t)fixed[2 * k + 1] * w + (size_t)fixed[2 * k];
        if (taken[idx])
            continue;
        taken[idx] = 1;
        if (ndist >= total) {
            st = ERD_E_INVALID_ARG; /* more fixed points than the budget */
            goto fail;
        }
        pts[2 * ndist] = fixed[2 * k];
        pts[2 * ndist + 1] = fixed[2 * k + 1];
        ndist++;
    }
    out = ndist;
    if (p->edge_density_scale < 1.0 && nsegs > 0) {
        /* the density near the segments scaled: a scaled copy for error
         * diffusion, which reads it pass after pass; the grid's levels
         * scale as they read (chosen[] holds the marks until then) */
        uint8_t *near = chosen; /* reused as scratch before the dither */
        memset(near, 0, npix);
        for (k = 0; k < nsegs; k++)
            mark_segment(near, w, h, fixed + 2 * segs[2 * k], fixed + 2 * segs[2 * k + 1]);
        if (p->grid_log2 == 0) {
            dens = erdp_malloc_array(a, npix, sizeof(float));
            if (dens == NULL) {
                st = ERD_E_NOMEM;
                goto fail;
            }
            for (i = 0; i < npix; i++)
                dens[i] = near[i] ? (float)(density[i] * p->edge_density_scale) : density[i];
        }
        scaled = 1;
    }
    if (p->grid_log2 != 0)
        st = grid_choose(density, scaled ? chosen : NULL, p->edge_density_scale,
                         owned != NULL ? &owned : NULL, w, h, taken, fixed, segs, nsegs,
                         total - ndist, p->ed.border_n != 0 ? p->ed.border_n : total,
                         p->grid_log2, p->ed.gamma, a, chosen, &passes, &grid);
    else
        st = erdp_error_diffusion(dens != NULL ? dens : density, w, h, &p->ed, taken,
                                  total - ndist, a, chosen, &passes);
    if (st != ERD_OK)
        goto fail;
    for (i = 0; i < npix && out < total; i++)
        if (chosen[i]) {
            pts[2 * out] = (int32_t)(i % w);
            pts[2 * out + 1] = (int32_t)(i / w);
            out++;
        }
    if (out != total) {
        st = ERD_E_INTERNAL;
        goto fail;
    }
    erdp_free(a, taken);
    erdp_free(a, chosen);
    erdp_free(a, dens);
    erdp_free(a, owned);
    res->xy = pts;
    res->n = total;
    res->nfixed = ndist;
    res->passes = passes;
    res->grid = grid;
    return ERD_OK;
fail:
    if (a == NULL)
        return st; /* nothing was allocated (and `owned` cannot be freed) */
    erdp_free(a, taken);
    erdp_free(a, chosen);
    erdp_free(a, dens);
    erdp_free(a, owned);
    erdp_free(a, pts);
    erdp_grid_free(&grid, a);
    return st;
}

erd_status erdp_sample_points(const float *density, uint32_t w, uint32_t h,
                              const erdp_sample_params *p, const erdp_fixed_set *fs,
                              uint32_t total, const erd_allocator *a, erdp_point_set *res)
{
    return sample_points(density, NULL, w, h, p, fs, total, a, res);
}

erd_status erdp_sample_points_consume(float *density, uint32_t w, uint32_t h,
                                      const erdp_sample_params *p, const erdp_fixed_set *fs,
                                      uint32_t total, const erd_allocator *a,
                                      erdp_point_set *res)
{
    return sample_points(density, density, w, h, p, fs, total, a, res);
}

void erdp_point_set_free(erdp_point_set *s, const erd_allocator *a)
{
    if (s == NULL)
        return;
    erdp_free(a, s->xy);
    erdp_grid_free(&s->grid, a);
    s->xy = NULL;
    s->n = s->nfixed = 0;
}
