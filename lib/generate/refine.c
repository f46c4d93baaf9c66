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

/* The box-averaged squared error E, row by row, in bounded memory: the row
 * boxes of the 2r+2 rows the column window can hold sit in a ring, and the
 * column sums run down the image as one pass does over a whole map (the
 * same additions and subtractions in the same order per column, so the
 * same values). */
typedef struct box_pass {
    const uint16_t *orig, *rec;
    uint32_t w, h, r, nring;
    double *ring;   /* nring rows of row boxes, row y in slot y % nring */
    double *colsum; /* w */
    double *erow;   /* w: one row's squared errors */
    uint32_t lo, hi, y; /* column window [lo, hi) of rows; next output row */
} box_pass;

static void box_pass_begin(box_pass *b)
{
    memset(b->colsum, 0, (size_t)b->w * sizeof *b->colsum);
    b->lo = b->hi = b->y = 0;
}

/* The next row of E into d (w values). */
static void box_pass_row(box_pass *b, double *d)
{
    uint32_t i = b->y++, x, w = b->w, r = b->r;
    uint32_t want_hi = i + r + 1 < b->h ? i + r + 1 : b->h;
    uint32_t want_lo = i > r ? i - r : 0;
    for (; b->hi < want_hi; b->hi++) {
        const uint16_t *o = b->orig + (size_t)b->hi * w, *q = b->rec + (size_t)b->hi * w;
        double *t = b->ring + (size_t)(b->hi % b->nring) * w;
        for (x = 0; x < w; x++) {
            double e = (double)o[x] - (double)q[x];
            b->erow[x] = e * e;
        }
        box_line(b->erow, t, w, r);
        for (x = 0; x < w; x++)
            b->colsum[x] += t[x];
    }
    for (; b->lo < want_lo; b->lo++) {
        const double *t = b->ring + (size_t)(b->lo % b->nring) * w;
        for (x = 0; x < w; x++)
            b->colsum[x] -= t[x];
    }
    for (x = 0; x < w; x++)
        d[x] = b->colsum[x] > 0.0 ? b->colsum[x] / (double)(b->hi - b->lo) : 0.0;
}

erd_status erdp_refine_density(const erd_mesh *mesh, const erd_image *image, const float *mm,
                               double weight, uint32_t radius, const erd_allocator *a,
                               float *out)
{
    uint32_t w = erd_image_width(image), h = erd_image_height(image), y, x;
    size_t n, i, ringn;
    double *d = NULL, me = 0.0, mmean = 0.0;
    erd_image *ren = NULL;
    box_pass b;
    erd_status st;
    memset(&b, 0, sizeof b);
    if (mesh == NULL || image == NULL || mm == NULL || out == NULL || a == NULL ||
        !(weight >= 0.0) || erd_mesh_width(mesh) != w || erd_mesh_height(mesh) != h)
        return ERD_E_INVALID_ARG;
    if (erdp_mul_overflow(w, h, &n))
        return ERD_E_LIMIT;
    b.w = w;
    b.h = h;
    b.r = radius;
    /* rows lo - 1 .. hi - 1 of a window are live while it moves on */
    b.nring = 2 * radius + 2 < h ? 2 * radius + 2 : h;
    if (erdp_mul_overflow(b.nring, w, &ringn))
        return ERD_E_LIMIT;
    b.ring = erdp_malloc_array(a, ringn, sizeof *b.ring);
    b.colsum = erdp_malloc_array(a, w, sizeof *b.colsum);
    b.erow = erdp_malloc_array(a, w, sizeof *b.erow);
    d = erdp_malloc_array(a, w, sizeof *d);
    if (b.ring == NULL || b.colsum == NULL || b.erow == NULL || d == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    st = erd_image_create(w, h, 1, erd_image_bits(image), a, &ren);
    if (st == ERD_OK)
        st = erd_mesh_render_into(mesh, ren);
    if (st != ERD_OK)
        goto done;
    b.orig = erd_image_cdata(image);
    b.rec = erd_image_cdata(ren);
    /* two passes: the mean of E in pixel order, then the density */
    box_pass_begin(&b);
    for (y = 0; y < h; y++) {
        box_pass_row(&b, d);
        for (x = 0; x < w; x++)
            me += d[x];
    }
    for (i = 0; i < n; i++)
        mmean += (double)mm[i];
    me /= (double)n;
    mmean /= (double)n;
    box_pass_begin(&b);
    for (y = 0, i = 0; y < h; y++) {
        box_pass_row(&b, d);
        for (x = 0; x < w; x++, i++) {
            double v = mmean > 0.0 ? (double)mm[i] / mmean : 0.0;
            if (me > 0.0)
                v += weight * d[x] / me;
            out[i] = (float)v;
        }
    }
done:
    erd_image_destroy(ren);
    erdp_free(a, b.ring);
    erdp_free(a, b.colsum);
    erdp_free(a, b.erow);
    erdp_free(a, d);
    return st;
}
