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
#include "util/threads.h"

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
    p->threads = 1;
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

/* |alpha| + beta of one pixel's smoothed Hessian. */
static float mmsodd_of(double xx, double yy, double xy)
{
    double alpha = 0.5 * (xx + yy);
    double half = 0.5 * (xx - yy);
    double beta = sqrt(half * half + xy * xy);
    return (float)(fabs(alpha) + beta);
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

/* Whole-image MMSODD from the Hessian arrays (the folded variant). */
static erd_status mmsodd_whole(const erd_image *img, const erdp_mmsodd_params *use,
                               const erd_allocator *a, size_t npix, float *m)
{
    double *xx = NULL, *yy = NULL, *xy = NULL;
    size_t i;
    erd_status st = erdp_smoothed_hessian(img, use, a, &xx, &yy, &xy);
    if (st != ERD_OK)
        return st;
    for (i = 0; i < npix; i++)
        m[i] = mmsodd_of(xx[i], yy[i], xy[i]);
    erdp_free(a, xx);
    erdp_free(a, yy);
    erdp_free(a, xy);
    return ERD_OK;
}

/* Rows of one stage, kept in a ring keyed by row index: row q lives in slot
 * q mod n while it is needed. */
typedef struct ring {
    double *rows;
    int64_t *held; /* the row each slot holds, -1: none */
    uint32_t n, w;
} ring;

static double *ring_slot(ring *r, int64_t q)
{
    return r->rows + (size_t)(q % r->n) * r->w;
}

/* The smooth-first MMSODD one row at a time, with the same operations in
 * the same order as the whole-image path (rows() and cols() above), so the
 * map is bit-identical to it; memory is a few rows instead of five doubles
 * per pixel. Row q of the smoothed image g needs rows q - r .. q + r of the
 * row-smoothed image t (the binomial's radius r; the extension folds every
 * tap into that window), and row y of the map needs rows y - 1 .. y + 1 of
 * g and of its row derivative. */
typedef struct stream {
    const uint16_t *data;
    uint32_t w, h;
    int sym;
    kernel b, d1, d2;
    double *in;   /* one image row as doubles */
    ring t, g, gx; /* row-smoothed image; smoothed image; its d1 along x */
} stream;

static const double *t_row(stream *s, int64_t q)
{
    double *d = ring_slot(&s->t, q);
    uint32_t x;
    if (s->t.held[q % s->t.n] != q) {
        const uint16_t *src = s->data + (size_t)q * s->w;
        for (x = 0; x < s->w; x++)
            s->in[x] = (double)src[x];
        rows(s->in, d, &s->b, s->sym, s->w, 1);
        s->t.held[q % s->t.n] = q;
    }
    return d;
}

/* dst = column correlation of rows fetched by `get` with k at row y (cols()
 * for one output row). */
static void col_row(stream *s, const double *(*get)(stream *, int64_t), const kernel *k,
                    int64_t y, double *dst)
{
    int64_t r = (int64_t)(k->len / 2);
    uint32_t x, j;
    for (x = 0; x < s->w; x++)
        dst[x] = 0.0;
    for (j = 0; j < k->len; j++) {
        int64_t q = tap_index(y + (int64_t)j - r, (int64_t)s->h, s->sym);
        const double *src;
        double c = k->c[j];
        if (q < 0 || c == 0.0)
            continue;
        src = get(s, q);
        for (x = 0; x < s->w; x++)
            dst[x] += c * src[x];
    }
}

static const double *g_row(stream *s, int64_t q)
{
    double *d = ring_slot(&s->g, q);
    if (s->g.held[q % s->g.n] != q) {
        col_row(s, t_row, &s->b, q, d);
        rows(d, ring_slot(&s->gx, q), &s->d1, s->sym, s->w, 1);
        s->g.held[q % s->g.n] = q;
    }
    return d;
}

static const double *gx_row(stream *s, int64_t q)
{
    (void)g_row(s, q); /* makes its d1 row too */
    return ring_slot(&s->gx, q);
}

/* Rows y0 .. y1-1 of the map of the w x h samples `data` into out (row y0
 * first), with their own rings (each row is computed from the image alone,
 * so a band gives the rows the whole pass gives). */
static erd_status mmsodd_band(const uint16_t *data, uint32_t w, uint32_t h,
                              const erdp_mmsodd_params *use, const erd_allocator *a, float *out0,
                              uint32_t y0, uint32_t y1)
{
    stream s;
    uint32_t x, k;
    double *xx, *yy, *xy;
    size_t nt, nrows;
    int64_t y;
    memset(&s, 0, sizeof s);
    s.data = data;
    s.w = w;
    s.h = h;
    s.sym = use->symmetric_ext != 0;
    binomial(&s.b, use->binomial_taps);
    small_kernel(&s.d1, -0.5, 0.0, 0.5);
    small_kernel(&s.d2, 1.0, -2.0, 1.0);
    s.t.n = s.b.len; /* 2r + 1 */
    s.g.n = s.gx.n = 3;
    s.t.w = s.g.w = s.gx.w = w;
    nt = (size_t)s.t.n;
    nrows = nt + 3 + 3 + 4; /* t, g, gx, then in, xx, yy, xy */
    s.t.rows = erdp_malloc_array(a, nrows * w, sizeof(double));
    s.t.held = erdp_malloc_array(a, nt + 6, sizeof(int64_t));
    if (s.t.rows == NULL || s.t.held == NULL) {
        erdp_free(a, s.t.rows);
        erdp_free(a, s.t.held);
        return ERD_E_NOMEM;
    }
    s.g.rows = s.t.rows + nt * w;
    s.gx.rows = s.g.rows + 3 * (size_t)w;
    s.in = s.gx.rows + 3 * (size_t)w;
    xx = s.in + w;
    yy = xx + w;
    xy = yy + w;
    s.g.held = s.t.held + nt;
    s.gx.held = s.g.held + 3;
    for (k = 0; k < nt + 6; k++)
        s.t.held[k] = -1;
    for (y = y0; y < (int64_t)y1; y++) {
        float *out = out0 + (size_t)(y - y0) * w;
        rows(g_row(&s, y), xx, &s.d2, s.sym, w, 1);
        col_row(&s, g_row, &s.d2, y, yy);
        col_row(&s, gx_row, &s.d1, y, xy);
        for (x = 0; x < w; x++)
            out[x] = mmsodd_of(xx[x], yy[x], xy[x]);
    }
    erdp_free(a, s.t.rows);
    erdp_free(a, s.t.held);
    return ERD_OK;
}

typedef struct band_job {
    const erd_image *img;
    const erdp_mmsodd_params *use;
    const erd_allocator *a;
    float *m;
    erd_status st[ERDP_MAX_THREADS];
} band_job;

static void band_range(void *ctx, uint32_t t, uint32_t begin, uint32_t end)
{
    band_job *j = ctx;
    j->st[t] = mmsodd_band(erd_image_cdata(j->img), erd_image_width(j->img),
                           erd_image_height(j->img), j->use, j->a,
                           j->m + (size_t)begin * erd_image_width(j->img), begin, end);
}

/* The smooth-first map in bands of at least 64 rows: a band recomputes the
 * 2r + 3 rows its rings start with, so thinner ones waste the work. */
static erd_status mmsodd_stream(const erd_image *img, const erdp_mmsodd_params *use,
                                const erd_allocator *a, float *m)
{
    band_job j;
    uint32_t n, t;
    memset(&j, 0, sizeof j);
    j.img = img;
    j.use = use;
    j.a = a;
    j.m = m;
    n = erdp_parallel_ranges(use->threads, erd_image_height(img), 64, band_range, &j);
    for (t = 0; t < n; t++)
        if (j.st[t] != ERD_OK)
            return j.st[t];
    return ERD_OK;
}

erd_status erdp_mmsodd(const erd_image *img, const erdp_mmsodd_params *p,
                       const erd_allocator *a, float **out)
{
    erdp_mmsodd_params use;
    size_t npix = 0;
    float *m;
    erd_status st = check_args(img, p, a, &use, &npix);
    if (st != ERD_OK)
        return st;
    if (out == NULL)
        return ERD_E_INVALID_ARG;
    m = erdp_malloc_array(a, npix, sizeof(float));
    if (m == NULL)
        return ERD_E_NOMEM;
    st = use.smooth_first ? mmsodd_stream(img, &use, a, m) : mmsodd_whole(img, &use, a, npix, m);
    if (st != ERD_OK) {
        erdp_free(a, m);
        return st;
    }
    *out = m;
    return ERD_OK;
}

/* One pixel of the smooth-first map, from the image alone: the stream's
 * operations (t_row, g_row, gx_row, the output row) for just the values it
 * needs, in the same order, so the same doubles. */
typedef struct point_ctx {
    const uint16_t *data;
    int64_t w, h;
    int sym;
    kernel b, d1, d2;
} point_ctx;

/* t(q, x): row q correlated with the binomial along x (rows()). */
static double pt_t(const point_ctx *c, int64_t q, int64_t x)
{
    const uint16_t *row = c->data + (size_t)q * (size_t)c->w;
    int64_t r = (int64_t)(c->b.len / 2);
    double acc = 0.0;
    uint32_t j;
    if (x >= r && x + r < c->w) {
        for (j = 0; j < c->b.len; j++)
            acc += c->b.c[j] * (double)row[x - r + (int64_t)j];
    } else {
        for (j = 0; j < c->b.len; j++) {
            int64_t p = tap_index(x + (int64_t)j - r, c->w, c->sym);
            if (p >= 0)
                acc += c->b.c[j] * (double)row[p];
        }
    }
    return acc;
}

/* g(q, x): t correlated with the binomial along y (col_row()). */
static double pt_g(const point_ctx *c, int64_t q, int64_t x)
{
    int64_t r = (int64_t)(c->b.len / 2);
    double d = 0.0;
    uint32_t j;
    for (j = 0; j < c->b.len; j++) {
        int64_t p = tap_index(q + (int64_t)j - r, c->h, c->sym);
        double k = c->b.c[j];
        if (p < 0 || k == 0.0)
            continue;
        d += k * pt_t(c, p, x);
    }
    return d;
}

/* A three-tap kernel along x over row q of g (rows()). */
static double pt_g_row3(const point_ctx *c, const kernel *k, int64_t q, int64_t x)
{
    double acc = 0.0;
    uint32_t j;
    if (x >= 1 && x + 1 < c->w) {
        for (j = 0; j < 3; j++)
            acc += k->c[j] * pt_g(c, q, x - 1 + (int64_t)j);
    } else {
        for (j = 0; j < 3; j++) {
            int64_t p = tap_index(x + (int64_t)j - 1, c->w, c->sym);
            if (p >= 0)
                acc += k->c[j] * pt_g(c, q, p);
        }
    }
    return acc;
}

erd_status erdp_mmsodd_at(const uint16_t *data, uint32_t w, uint32_t h,
                          const erdp_mmsodd_params *p, uint32_t x, uint32_t y, float *out)
{
    erdp_mmsodd_params use;
    point_ctx c;
    double xx, yy = 0.0, xy = 0.0;
    uint32_t j;
    if (p == NULL)
        erdp_mmsodd_params_default(&use);
    else
        use = *p;
    if (data == NULL || out == NULL || x >= w || y >= h || use.binomial_taps % 2 == 0 ||
        use.binomial_taps > ERDP_MMSODD_MAX_TAPS)
        return ERD_E_INVALID_ARG;
    if (!use.smooth_first)
        return ERD_E_UNSUPPORTED;
    memset(&c, 0, sizeof c);
    c.data = data;
    c.w = w;
    c.h = h;
    c.sym = use.symmetric_ext != 0;
    binomial(&c.b, use.binomial_taps);
    small_kernel(&c.d1, -0.5, 0.0, 0.5);
    small_kernel(&c.d2, 1.0, -2.0, 1.0);
    xx = pt_g_row3(&c, &c.d2, y, x);
    for (j = 0; j < 3; j++) {
        int64_t q = tap_index((int64_t)y + (int64_t)j - 1, c.h, c.sym);
        if (q < 0)
            continue;
        if (c.d2.c[j] != 0.0)
            yy += c.d2.c[j] * pt_g(&c, q, x);
        if (c.d1.c[j] != 0.0)
            xy += c.d1.c[j] * pt_g_row3(&c, &c.d1, q, x);
    }
    *out = mmsodd_of(xx, yy, xy);
    return ERD_OK;
}
