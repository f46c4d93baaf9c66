/*
 * MMSODD: separable binomial smoothing and finite-difference Hessian.
 *
 * All filters are 1-D and applied as correlations along x (rows) or y
 * (columns): first derivative [-1/2 0 1/2], second derivative [1 -2 1],
 * smoothing the normalised binomial row of Pascal's triangle. The
 * reproduction default (docs/algorithms.md 3.2) smooths first with zero extension
 * and then differentiates the smoothed image, again with zero extension;
 * the folded variant convolves the smoothing into each derivative kernel and
 * filters the original image once per axis. They agree away from the border.
 */
#include <math.h>
#include <string.h>

#include "analysis/mmsodd.h"

#define MAXK (ERDP_MMSODD_MAX_TAPS + 2u)

typedef struct kernel {
    double c[MAXK];
    uint32_t len; /* odd */
} kernel;

void erdp_mmsodd_params_default(erdp_mmsodd_params *p)
{
    if (p == NULL)
        return;
    p->binomial_taps = 5;
    p->smooth_first = 1;
    p->symmetric_ext = 0;
}

static void binomial(kernel *k, uint32_t taps)
{
    uint32_t i, j;
    double scale = 1.0;
    memset(k, 0, sizeof *k);
    k->len = taps;
    k->c[0] = 1.0;
    for (i = 1; i < taps; i++) { /* Pascal row i, in place from the right */
        for (j = i; j > 0; j--)
            k->c[j] += k->c[j - 1];
        scale *= 2.0;
    }
    for (i = 0; i < taps; i++)
        k->c[i] /= scale;
}

static void small_kernel(kernel *k, double a, double b, double c)
{
    memset(k, 0, sizeof *k);
    k->len = 3;
    k->c[0] = a;
    k->c[1] = b;
    k->c[2] = c;
}

/* Full convolution of two kernels: correlating with the result equals
 * correlating with `x` and then with `y`. */
static void compose(kernel *out, const kernel *x, const kernel *y)
{
    uint32_t i, j;
    memset(out, 0, sizeof *out);
    out->len = x->len + y->len - 1;
    for (i = 0; i < x->len; i++)
        for (j = 0; j < y->len; j++)
            out->c[i + j] += x->c[i] * y->c[j];
}

/* Half-sample symmetric reflection of index i into [0, n), closed form. */
static int64_t reflect(int64_t i, int64_t n)
{
    int64_t period = 2 * n, m = i % period;
    if (m < 0)
        m += period;
    return m < n ? m : period - 1 - m;
}

/* Source index of tap position q on an axis of length n, or -1 when the
 * zero extension makes the tap vanish. */
static int64_t tap_index(int64_t q, int64_t n, int sym)
{
    if (q >= 0 && q < n)
        return q;
    return sym ? reflect(q, n) : -1;
}

/* dst = src correlated with k along x. Interior samples take the unchecked
 * path; only the r samples at each end look up the extension. */
static void rows(const double *src, double *dst, const kernel *k, int sym, uint32_t w,
                 uint32_t h)
{
    int64_t r = (int64_t)(k->len / 2), n = (int64_t)w, x;
    uint32_t y, j;
    for (y = 0; y < h; y++) {
        const double *s = src + (size_t)y * w;
        double *d = dst + (size_t)y * w;
        for (x = 0; x < n; x++) {
            double acc = 0.0;
            if (x >= r && x + r < n) {
                const double *p = s + (x - r);
                for (j = 0; j < k->len; j++)
                    acc += k->c[j] * p[j];
            } else {
                for (j = 0; j < k->len; j++) {
                    int64_t q = tap_index(x + (int64_t)j - r, n, sym);
                    if (q >= 0)
                        acc += k->c[j] * s[q];
                }
            }
            d[x] = acc;
        }
    }
}

/* dst = src correlated with k along y, one whole row at a time so that the
 * memory is walked in order. */
static void cols(const double *src, double *dst, const kernel *k, int sym, uint32_t w,
                 uint32_t h)
{
    int64_t r = (int64_t)(k->len / 2), n = (int64_t)h, y;
    uint32_t x, j;
    for (y = 0; y < n; y++) {
        double *d = dst + (size_t)y * w;
        for (x = 0; x < w; x++)
            d[x] = 0.0;
        for (j = 0; j < k->len; j++) {
            int64_t q = tap_index(y + (int64_t)j - r, n, sym);
            const double *s;
            double c = k->c[j];
            if (q < 0 || c == 0.0)
                continue;
            s = src + (size_t)q * w;
            for (x = 0; x < w; x++)
                d[x] += c * s[x];
        }
    }
}

static erd_status check_args(const erd_image *img, const erdp_mmsodd_params *p,
                             const erd_allocator *a, erdp_mmsodd_params *use, size_t *npix)
{
    if (img == NULL || a == NULL)
        return ERD_E_INVALID_ARG;
    if (p != NULL)
        *use = *p;
    else
        erdp_mmsodd_params_default(use);
    if (use->binomial_taps == 0 || use->binomial_taps % 2 == 0 ||
        use->binomial_taps > ERDP_MMSODD_MAX_TAPS)
        return ERD_E_INVALID_ARG;
    if (erd_image_channels(img) != 1)
        return ERD_E_UNSUPPORTED;
    if (erdp_mul_overflow(erd_image_width(img), erd_image_height(img), npix) ||
        erdp_mul_overflow(*npix, sizeof(double), &(size_t){0}))
        return ERD_E_LIMIT;
    return ERD_OK;
}

erd_status erdp_smoothed_hessian(const erd_image *img, const erdp_mmsodd_params *p,
                                 const erd_allocator *a, double **fxx, double **fyy,
                                 double **fxy)
{
    erdp_mmsodd_params use;
    kernel b, d1, d2, bd1, bd2;
    size_t npix = 0, i;
    uint32_t w, h;
    int sym;
    double *g, *t, *xx, *yy, *xy;
    const uint16_t *data;
    erd_status st = check_args(img, p, a, &use, &npix);
    if (st != ERD_OK)
        return st;
    if (fxx == NULL || fyy == NULL || fxy == NULL)
        return ERD_E_INVALID_ARG;
    w = erd_image_width(img);
    h = erd_image_height(img);
    sym = use.symmetric_ext != 0;
    g = erdp_malloc_array(a, npix, sizeof(double));
    t = erdp_malloc_array(a, npix, sizeof(double));
    xx = erdp_malloc_array(a, npix, sizeof(double));
    yy = erdp_malloc_array(a, npix, sizeof(double));
    xy = erdp_malloc_array(a, npix, sizeof(double));
    if (g == NULL || t == NULL || xx == NULL || yy == NULL || xy == NULL) {
        erdp_free(a, g);
        erdp_free(a, t);
        erdp_free(a, xx);
        erdp_free(a, yy);
        erdp_free(a, xy);
        return ERD_E_NOMEM;
    }
    data = erd_image_cdata(img);
    for (i = 0; i < npix; i++)
        g[i] = (double)data[i];

    binomial(&b, use.binomial_taps);
    small_kernel(&d1, -0.5, 0.0, 0.5);
    small_kernel(&d2, 1.0, -2.0, 1.0);
    if (use.smooth_first) {
        rows(g, t, &b, sym, w, h);
        cols(t, g, &b, sym, w, h); /* g = smoothed image */
        rows(g, xx, &d2, sym, w, h);
        cols(g, yy, &d2, sym, w, h);
        rows(g, t, &d1, sym, w, h);
        cols(t, xy, &d1, sym, w, h);
    } else {
        compose(&bd1, &b, &d1);
        compose(&bd2, &b, &d2);
        rows(g, t, &bd2, sym, w, h);
        cols(t, xx, &b, sym, w, h);
        rows(g, t, &b, sym, w, h);
        cols(t, yy, &bd2, sym, w, h);
        rows(g, t, &bd1, sym, w, h);
        cols(t, xy, &bd1, sym, w, h);
    }
    erdp_free(a, g);
    erdp_free(a, t);
    *fxx = xx;
    *fyy = yy;
    *fxy = xy;
    return ERD_OK;
}

erd_status erdp_mmsodd(const erd_image *img, const erdp_mmsodd_params *p,
                       const erd_allocator *a, float **out)
{
    erdp_mmsodd_params use;
    double *xx = NULL, *yy = NULL, *xy = NULL;
    size_t npix = 0, i;
    float *m;
    erd_status st = check_args(img, p, a, &use, &npix);
    if (st != ERD_OK)
        return st;
    if (out == NULL)
        return ERD_E_INVALID_ARG;
    m = erdp_malloc_array(a, npix, sizeof(float));
    if (m == NULL)
        return ERD_E_NOMEM;
    st = erdp_smoothed_hessian(img, &use, a, &xx, &yy, &xy);
    if (st != ERD_OK) {
        erdp_free(a, m);
        return st;
    }
    for (i = 0; i < npix; i++) {
        double alpha = 0.5 * (xx[i] + yy[i]);
        double half = 0.5 * (xx[i] - yy[i]);
        double beta = sqrt(half * half + xy[i] * xy[i]);
        m[i] = (float)(fabs(alpha) + beta);
    }
    erdp_free(a, xx);
    erdp_free(a, yy);
    erdp_free(a, xy);
    *out = m;
    return ERD_OK;
}
