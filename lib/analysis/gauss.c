/* Separable Gaussian smoothing and the central-difference gradient
 * (docs/algorithms.md 2.1). Symmetric (half-sample) boundary extension. */
#include <math.h>
#include <string.h>

#include "analysis/edges_impl.h"
#include "image/image_impl.h"

/* Largest kernel radius: sigma above ~170 pixels is not an edge detector. */
#define GAUSS_MAX_RADIUS 512

/* Half-sample symmetric extension: ... 1 0 | 0 1 2 ... n-1 | n-1 n-2 ...
 * Works for any i and n >= 1 (folds repeatedly for tiny images). */
static uint32_t fold(int64_t i, uint32_t n)
{
    int64_t period = 2 * (int64_t)n;
    int64_t m = i % period;
    if (m < 0)
        m += period;
    return (uint32_t)(m < n ? m : period - 1 - m);
}

static uint32_t kernel_radius(double sigma)
{
    double r = ceil(3.0 * sigma);
    if (!(sigma > 0.0))
        return 0;
    return r > GAUSS_MAX_RADIUS ? GAUSS_MAX_RADIUS : (uint32_t)r;
}

/* Normalised Gaussian taps k[0..2r]. */
static void kernel_fill(double sigma, uint32_t r, double *k)
{
    double sum = 0.0;
    uint32_t i;
    if (r == 0) {
        k[0] = 1.0;
        return;
    }
    for (i = 0; i <= 2 * r; i++) {
        double t = (double)i - (double)r;
        k[i] = exp(-t * t / (2.0 * sigma * sigma));
        sum += k[i];
    }
    for (i = 0; i <= 2 * r; i++)
        k[i] /= sum;
}

double erdp_step_response(double sigma)
{
    double k[2 * GAUSS_MAX_RADIUS + 1];
    uint32_t r = kernel_radius(sigma), i;
    double sp = 0.0, sm = 0.0; /* smoothed step at x = +1 and x = -1 */
    kernel_fill(sigma, r, k);
    /* Unit step: 0 for x <= 0, 1 for x >= 1; tap i reads x - (i - r). */
    for (i = 0; i <= 2 * r; i++) {
        int64_t off = (int64_t)i - (int64_t)r;
        if (1 - off >= 1)
            sp += k[i];
        if (-1 - off >= 1)
            sm += k[i];
    }
    return 0.5 * (sp - sm);
}

/* ext[j] = fold(j - r, n) for j in 0 .. n + 2r - 1: the extended index of
 * tap offsets, computed once per axis instead of per tap. */
static uint32_t *ext_table(uint32_t n, uint32_t r, const erd_allocator *a)
{
    size_t len = (size_t)n + 2 * (size_t)r, j;
    uint32_t *t = erdp_malloc_array(a, len, sizeof *t);
    if (t == NULL)
        return NULL;
    for (j = 0; j < len; j++)
        t[j] = fold((int64_t)j - (int64_t)r, n);
    return t;
}

/* Horizontal pass: dst(x, y) = sum_i k[i] * src(ext(x + i), y). */
static void smooth_rows(const float *src, float *dst, uint32_t w, uint32_t h,
                        const double *k, uint32_t r, const uint32_t *ext)
{
    uint32_t x, y, i;
    for (y = 0; y < h; y++) {
        const float *row = src + (size_t)y * w;
        for (x = 0; x < w; x++) {
            /* Symmetric taps: k[r - i] == k[r + i]. */
            double acc = k[r] * row[ext[x + r]];
            for (i = 1; i <= r; i++)
                acc += k[r - i] * (row[ext[x + r - i]] + row[ext[x + r + i]]);
            dst[(size_t)y * w + x] = (float)acc;
        }
    }
}

/* Vertical pass, row by row so that memory is read sequentially. */
static void smooth_cols(const float *src, float *dst, uint32_t w, uint32_t h,
                        const double *k, uint32_t r, const uint32_t *ext)
{
    uint32_t x, y, i;
    for (y = 0; y < h; y++) {
        float *out = dst + (size_t)y * w;
        for (x = 0; x < w; x++) {
            double acc = k[r] * src[(size_t)ext[y + r] * w + x];
            for (i = 1; i <= r; i++)
                acc += k[r - i] * ((double)src[(size_t)ext[y + r - i] * w + x] +
                                   src[(size_t)ext[y + r + i] * w + x]);
            out[x] = (float)acc;
        }
    }
}

void erdp_gradient_free(erdp_gradient *g, const erd_allocator *a)
{
    erdp_free(a, g->gx);
    erdp_free(a, g->gy);
    erdp_free(a, g->mag);
    g->gx = g->gy = g->mag = NULL;
    g->w = g->h = 0;
}

/* The smoothed central differences of channel c of `data` (npix pixels of
 * `channels` samples) into dx, dy, and their magnitude into mag unless it
 * is NULL (from the unrounded differences). The row pass goes into t (n
 * floats: mag itself, or scratch), the column pass into dy, and the
 * differences of row y read rows y - 1 .. y + 1 of it, so each row's dy
 * waits in `ring` (2 w floats) until the row below has read the smoothed
 * row above it for the last time: a grey image needs no scratch map. */
static void channel_gradient(const uint16_t *data, uint32_t channels, uint32_t c, uint32_t w,
                             uint32_t h, const double *k, uint32_t r, uint32_t rr,
                             const uint32_t *ext_x, const uint32_t *ext_y, float *t,
                             float *ring, float *dx, float *dy, float *mag)
{
    size_t n = (size_t)w * h, i;
    uint32_t x, y;
    for (i = 0; i < n; i++)
        dx[i] = (float)data[i * channels + c];
    smooth_rows(dx, t, w, h, k, r, ext_x + (rr - r));
    smooth_cols(t, dy, w, h, k, r, ext_y + (rr - r));
    for (y = 0; y < h; y++) {
        const float *row = dy + (size_t)y * w;
        const float *up = dy + (size_t)ext_y[y + rr - 1] * w;
        const float *dn = dy + (size_t)ext_y[y + rr + 1] * w;
        float *held = ring + (size_t)(y & 1u) * w;
        for (x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            double ddx = 0.5 * ((double)row[ext_x[x + rr + 1]] - row[ext_x[x + rr - 1]]);
            double ddy = 0.5 * ((double)dn[x] - up[x]);
            dx[p] = (float)ddx;
            held[x] = (float)ddy;
            if (mag != NULL)
                mag[p] = (float)sqrt(ddx * ddx + ddy * ddy);
        }
        if (y > 0) /* row y - 1 of the smoothed image is read no more */
            memcpy(dy + (size_t)(y - 1) * w, ring + (size_t)((y - 1) & 1u) * w, w * sizeof *dy);
    }
    memcpy(dy + (size_t)(h - 1) * w, ring + (size_t)((h - 1) & 1u) * w, w * sizeof *dy);
}

/* Di Zenzo's colour gradient: the largest eigenvalue lambda of the mean of
 * the channels' structure tensors [dx^2, dx dy; dx dy, dy^2] gives the
 * magnitude sqrt(lambda) (one channel's own gradient when all are equal),
 * its eigenvector the direction, signed to agree with the geometry plane's
 * gradient (gx, gy on entry) so that edges keep their bright and dark side.
 * j11, j22, j12, cx, cy, s: scratch of n floats, then a ring of 2 w. */
static void colour_gradient(const erd_image *src, uint32_t w, uint32_t h, const double *k,
                            uint32_t r, uint32_t rr, const uint32_t *ext_x,
                            const uint32_t *ext_y, float *scratch, erdp_gradient *g)
{
    size_t n = (size_t)w * h, i;
    float *j11 = scratch, *j22 = scratch + n, *j12 = scratch + 2 * n, *cx = scratch + 3 * n;
    float *cy = scratch + 4 * n, *s = scratch + 5 * n, *ring = scratch + 6 * n;
    double inv = 1.0 / (double)src->channels;
    uint32_t c;
    for (i = 0; i < n; i++)
        j11[i] = j22[i] = j12[i] = 0.0f;
    for (c = 0; c < src->channels; c++) {
        channel_gradient(src->data, src->channels, c, w, h, k, r, rr, ext_x, ext_y, s, ring, cx,
                         cy, NULL);
        for (i = 0; i < n; i++) {
            j11[i] += cx[i] * cx[i];
            j22[i] += cy[i] * cy[i];
            j12[i] += cx[i] * cy[i];
        }
    }
    for (i = 0; i < n; i++) {
        double a = j11[i] * inv, b = j22[i] * inv, cc = j12[i] * inv;
        double half = 0.5 * (a - b), root = sqrt(half * half + cc * cc);
        double lambda = 0.5 * (a + b) + root, ex, ey, len, mag;
        /* the eigenvector from the larger of the two equivalent forms */
        if (a >= b) {
            ex = lambda - b;
            ey = cc;
        } else {
            ex = cc;
            ey = lambda - a;
        }
        len = sqrt(ex * ex + ey * ey);
        mag = sqrt(lambda > 0.0 ? lambda : 0.0);
        if (!(len > 0.0) || !(mag > 0.0)) {
            g->gx[i] = g->gy[i] = g->mag[i] = 0.0f;
            continue;
        }
        if (ex * g->gx[i] + ey * g->gy[i] < 0.0) {
            ex = -ex;
            ey = -ey;
        }
        g->gx[i] = (float)(mag * ex / len);
        g->gy[i] = (float)(mag * ey / len);
        g->mag[i] = (float)mag;
    }
}

erd_status erdp_gradient_compute(const erd_image *img, double sigma, int colour,
                                 const erd_allocator *a, erdp_gradient *g)
{
    double k[2 * GAUSS_MAX_RADIUS + 1];
    uint32_t w = erd_image_width(img), h = erd_image_height(img), r, rr;
    const uint16_t *data = erd_image_cdata(img);
    const erd_image *src = colour ? img->colour_source : NULL;
    size_t n = (size_t)w * h, nscratch;
    float *s = NULL;
    uint32_t *ext_x = NULL, *ext_y = NULL;

    memset(g, 0, sizeof *g);
    if (data == NULL || w == 0 || h == 0 || !(sigma >= 0.0))
        return ERD_E_INVALID_ARG;
    colour = src != NULL && src->width == w && src->height == h && src->channels > 1 &&
             !erdp_image_channels_equal(src);
    r = kernel_radius(sigma);
    kernel_fill(sigma, r, k);
    /* The index tables are built for radius max(r, 1): the difference step
     * needs offsets of +-1 too, read at ext[x + rr +- 1]. */
    rr = r > 1 ? r : 1;

    /* colour: six maps and a ring of two rows; grey: the ring */
    nscratch = colour ? 6 : 0;
    s = n > (SIZE_MAX - 2 * (size_t)w) / (nscratch ? nscratch : 1)
            ? NULL
            : erdp_malloc_array(a, nscratch * n + 2 * (size_t)w, sizeof *s);
    g->gx = erdp_malloc_array(a, n, sizeof *g->gx);
    g->gy = erdp_malloc_array(a, n, sizeof *g->gy);
    g->mag = erdp_malloc_array(a, n, sizeof *g->mag);
    ext_x = ext_table(w, rr, a);
    ext_y = ext_table(h, rr, a);
    if (s == NULL || g->gx == NULL || g->gy == NULL || g->mag == NULL || ext_x == NULL ||
        ext_y == NULL) {
        erdp_free(a, s);
        erdp_free(a, ext_x);
        erdp_free(a, ext_y);
        erdp_gradient_free(g, a);
        return ERD_E_NOMEM;
    }
    g->w = w;
    g->h = h;

    /* the geometry plane's own gradient: the result for one channel, the
     * sign reference for colour */
    channel_gradient(data, 1, 0, w, h, k, r, rr, ext_x, ext_y, g->mag, s + nscratch * n, g->gx,
                     g->gy, g->mag);
    if (colour)
        colour_gradient(src, w, h, k, r, rr, ext_x, ext_y, s, g);
    erdp_free(a, s);
    erdp_free(a, ext_x);
    erdp_free(a, ext_y);
    return ERD_OK;
}
