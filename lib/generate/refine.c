/*
 * Error-driven density (refine.h).
 *
 * Why the squared error, a box and a sum: the squared error is what the mesh
 * is scored by; the box spreads it over about one point spacing, so error
 * diffusion sees a smooth demand rather than single bad pixels; adding it to
 * the MMSODD density (instead of multiplying) keeps points where the first
 * mesh happened to fit well, which the interpolating methods need. Measured
 * on the tuning images (docs/tuning.md 4).
 */
#include <string.h>

#include "generate/refine.h"

/* Box mean of src[0..n) over [i - r, i + r], with a running sum. */
static void box_line(const double *src, double *dst, uint32_t n, uint32_t r)
{
    double sum = 0.0;
    uint32_t lo = 0, hi = 0, i; /* window [lo, hi) */
    for (i = 0; i < n; i++) {
        uint32_t want_hi = i + r + 1 < n ? i + r + 1 : n;
        uint32_t want_lo = i > r ? i - r : 0;
        while (hi < want_hi)
            sum += src[hi++];
        while (lo < want_lo)
            sum -= src[lo++];
        /* The running sum of non-negative values can drift a hair below
         * zero by cancellation; the density must not. */
        dst[i] = sum > 0.0 ? sum / (double)(hi - lo) : 0.0;
    }
}

/* box_line down every column at once, row by row (a column walk would
 * touch one cache line per pixel): the same additions and subtractions in
 * the same order per column, so the same values. colsum: w doubles. */
static void box_columns(const double *src, double *dst, uint32_t w, uint32_t h, uint32_t r,
                        double *colsum)
{
    uint32_t lo = 0, hi = 0, i, x; /* window [lo, hi) of rows */
    memset(colsum, 0, (size_t)w * sizeof *colsum);
    for (i = 0; i < h; i++) {
        uint32_t want_hi = i + r + 1 < h ? i + r + 1 : h;
        uint32_t want_lo = i > r ? i - r : 0;
        double *d = dst + (size_t)i * w;
        for (; hi < want_hi; hi++) {
            const double *s = src + (size_t)hi * w;
            for (x = 0; x < w; x++)
                colsum[x] += s[x];
        }
        for (; lo < want_lo; lo++) {
            const double *s = src + (size_t)lo * w;
            for (x = 0; x < w; x++)
                colsum[x] -= s[x];
        }
        for (x = 0; x < w; x++)
            d[x] = colsum[x] > 0.0 ? colsum[x] / (double)(hi - lo) : 0.0;
    }
}

erd_status erdp_refine_density(const erd_mesh *mesh, const erd_image *image, const float *mm,
                               double weight, uint32_t radius, const erd_allocator *a,
                               float *out)
{
    uint32_t w = erd_image_width(image), h = erd_image_height(image), y;
    size_t n, i;
    double *e = NULL, *t = NULL, *colsum = NULL, me = 0.0, mmean = 0.0;
    const uint16_t *orig, *rec;
    erd_image *ren = NULL;
    erd_status st;
    if (mesh == NULL || image == NULL || mm == NULL || out == NULL || a == NULL ||
        !(weight >= 0.0) || erd_mesh_width(mesh) != w || erd_mesh_height(mesh) != h)
        return ERD_E_INVALID_ARG;
    if (erdp_mul_overflow(w, h, &n))
        return ERD_E_LIMIT;
    e = erdp_malloc_array(a, n, sizeof *e);
    t = erdp_malloc_array(a, n, sizeof *t);
    colsum = erdp_malloc_array(a, w, sizeof *colsum);
    if (e == NULL || t == NULL || colsum == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    st = erd_image_create(w, h, 1, erd_image_bits(image), a, &ren);
    if (st == ERD_OK)
        st = erd_mesh_render_into(mesh, ren);
    if (st != ERD_OK)
        goto done;
    orig = erd_image_cdata(image);
    rec = erd_image_cdata(ren);
    for (i = 0; i < n; i++) {
        double d = (double)orig[i] - (double)rec[i];
        e[i] = d * d;
    }
    for (y = 0; y < h; y++)
        box_line(e + (size_t)y * w, t + (size_t)y * w, w, radius);
    box_columns(t, e, w, h, radius, colsum);
    for (i = 0; i < n; i++) {
        me += e[i];
        mmean += (double)mm[i];
    }
    me /= (double)n;
    mmean /= (double)n;
    for (i = 0; i < n; i++) {
        double v = mmean > 0.0 ? (double)mm[i] / mmean : 0.0;
        if (me > 0.0)
            v += weight * e[i] / me;
        out[i] = (float)v;
    }
done:
    erd_image_destroy(ren);
    erdp_free(a, e);
    erdp_free(a, t);
    erdp_free(a, colsum);
    return st;
}
