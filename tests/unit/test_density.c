/* MMSODD (docs/algorithms.md 3) and error diffusion (docs/algorithms.md 4). */
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "codec/grid_dither.h"
#include "analysis/errdiff.h"
#include "generate/grid_search.h"
#include "analysis/mmsodd.h"
#include "generate/refine.h"
#include "generate/sample.h"

static erd_allocator std_alloc(void)
{
    erd_allocator a;
    erdp_allocator_resolve(NULL, &a);
    return a;
}

static void free_maps(const erd_allocator *a, float *m, double *xx, double *yy, double *xy)
{
    erdp_free(a, m);
    erdp_free(a, xx);
    erdp_free(a, yy);
    erdp_free(a, xy);
}

static erd_image *make_image(uint32_t w, uint32_t h, uint32_t bits)
{
    erd_image *img = NULL;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    return img;
}

/* f = x^2 + x*y + 2*y^2 (shifted to the centre) has fxx = 2, fyy = 4,
 * fxy = 1 everywhere; binomial smoothing keeps a quadratic's second
 * derivatives, so away from the border MMSODD = 3 + sqrt(2). */
START_TEST(mmsodd_of_quadratic_is_exact_inside)
{
    erd_allocator a = std_alloc();
    const uint32_t n = 41;
    erd_image *img = make_image(n, n, 16);
    uint16_t *d = erd_image_data(img);
    float *m = NULL;
    int x, y, c = 20;
    erdp_mmsodd_params p;
    for (y = 0; y < (int)n; y++)
        for (x = 0; x < (int)n; x++) {
            int u = x - c, v = y - c;
            d[y * (int)n + x] = (uint16_t)(u * u + u * v + 2 * v * v + 100);
        }
    erdp_mmsodd_params_default(&p);
    for (p.smooth_first = 0; p.smooth_first <= 1; p.smooth_first++) {
        ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
        for (y = 4; y < (int)n - 4; y++)
            for (x = 4; x < (int)n - 4; x++)
                ck_assert_msg(fabs(m[y * (int)n + x] - (3.0 + sqrt(2.0))) < 1e-4,
                              "smooth_first=%d MMSODD(%d,%d) = %g, expected %g",
                              p.smooth_first, x, y, m[y * (int)n + x], 3.0 + sqrt(2.0));
        erdp_free(&a, m);
    }
    erd_image_destroy(img);
}
END_TEST

/* |alpha| + beta equals the definition: the largest |u^T H u| over unit u. */
START_TEST(mmsodd_equals_max_directional_second_derivative)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 23, h = 17;
    erd_image *img = make_image(w, h, 8);
    uint16_t *d = erd_image_data(img);
    uint64_t seed = 7;
    double *xx, *yy, *xy;
    float *m;
    size_t i;
    for (i = 0; i < (size_t)w * h; i++)
        d[i] = (uint16_t)tu_rand_below(&seed, 256);
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &m), ERD_OK);
    ck_assert_status(erdp_smoothed_hessian(img, NULL, &a, &xx, &yy, &xy), ERD_OK);
    for (i = 0; i < (size_t)w * h; i++) {
        double best = 0.0, lam1, lam2, tr = xx[i] + yy[i];
        double disc = sqrt((xx[i] - yy[i]) * (xx[i] - yy[i]) + 4 * xy[i] * xy[i]);
        int k;
        for (k = 0; k < 3600; k++) {
            double t = k * (3.14159265358979323846 / 3600.0), c = cos(t), s = sin(t);
            double v = fabs(c * c * xx[i] + 2 * c * s * xy[i] + s * s * yy[i]);
            if (v > best)
                best = v;
        }
        lam1 = fabs(0.5 * (tr + disc));
        lam2 = fabs(0.5 * (tr - disc));
        ck_assert_msg(fabs(m[i] - (lam1 > lam2 ? lam1 : lam2)) < 1e-3 * (1 + m[i]),
                      "pixel %zu: MMSODD %g, eigenvalue bound %g", i, m[i],
                      lam1 > lam2 ? lam1 : lam2);
        ck_assert_msg(best <= m[i] * (1 + 1e-5) + 1e-6 && best >= m[i] * (1 - 1e-4) - 1e-6,
                      "pixel %zu: MMSODD %g, sampled max %g", i, m[i], best);
    }
    free_maps(&a, m, xx, yy, xy);
    erd_image_destroy(img);
}
END_TEST

/* The map is computed a few rows at a time, in bands of rows on several
 * threads when asked; it must equal, bit for bit, the same formula on the
 * whole-image smoothed Hessian, at every size (tiny lattices where the
 * extension wraps included), smoothing, extension and thread count (the
 * last two sizes split into 2 and 3 bands). */
START_TEST(mmsodd_by_rows_equals_the_whole_image_path)
{
    static const uint32_t sizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {2, 3}, {5, 4},
                                        {23, 17}, {64, 9}, {3, 40}, {9, 130}, {31, 200}};
    static const uint32_t taps[] = {1, 3, 5, 9, 31};
    erd_allocator a = std_alloc();
    size_t si, ti, i;
    int sym, th, k;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        uint32_t w = sizes[si][0], h = sizes[si][1];
        erd_image *img = make_image(w, h, 12);
        uint16_t *d = erd_image_data(img);
        uint64_t seed = 11 + si;
        for (i = 0; i < (size_t)w * h; i++)
            d[i] = (uint16_t)tu_rand_below(&seed, 4096);
        for (ti = 0; ti < sizeof taps / sizeof taps[0]; ti++)
            for (k = 0; k < 4; k++) { /* extension x thread count */
                erdp_mmsodd_params p;
                double *xx, *yy, *xy;
                float *m;
                sym = k / 2;
                th = k % 2 ? 3 : 1;
                erdp_mmsodd_params_default(&p);
                p.binomial_taps = taps[ti];
                p.symmetric_ext = sym;
                p.threads = (uint32_t)th;
                ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
                ck_assert_status(erdp_smoothed_hessian(img, &p, &a, &xx, &yy, &xy), ERD_OK);
                for (i = 0; i < (size_t)w * h; i++) {
                    double alpha = 0.5 * (xx[i] + yy[i]), half = 0.5 * (xx[i] - yy[i]);
                    float want = (float)(fabs(alpha) + sqrt(half * half + xy[i] * xy[i]));
                    ck_assert_msg(memcmp(&m[i], &want, sizeof want) == 0,
                                  "%ux%u, %u taps, sym %d, %d threads, pixel %zu: %.9g by rows, "
                                  "%.9g whole",
                                  (unsigned)w, (unsigned)h, (unsigned)taps[ti], sym, th, i,
                                  (double)m[i], (double)want);
                }
                free_maps(&a, m, xx, yy, xy);
            }
        erd_image_destroy(img);
    }
}
END_TEST

/* The refinement density as first written, over whole-image maps: the
 * reference for the library's row-by-row version. */
static void ref_box_line(const double *src, double *dst, uint32_t n, uint32_t r)
{
    double sum = 0.0;
    uint32_t lo = 0, hi = 0, i;
    for (i = 0; i < n; i++) {
        uint32_t want_hi = i + r + 1 < n ? i + r + 1 : n, want_lo = i > r ? i - r : 0;
        while (hi < want_hi)
            sum += src[hi++];
        while (lo < want_lo)
            sum -= src[lo++];
        dst[i] = sum > 0.0 ? sum / (double)(hi - lo) : 0.0;
    }
}

static void ref_refine_density(const uint16_t *orig, const uint16_t *rec, const float *mm,
                               uint32_t w, uint32_t h, double weight, uint32_t r, float *out)
{
    size_t n = (size_t)w * h, i;
    double *e = malloc(n * sizeof *e), *t = malloc(n * sizeof *t), me = 0.0, mmean = 0.0;
    double *colsum = calloc(w, sizeof *colsum);
    uint32_t lo = 0, hi = 0, y, x;
    ck_assert(e != NULL && t != NULL && colsum != NULL);
    for (i = 0; i < n; i++) {
        double d = (double)orig[i] - (double)rec[i];
        e[i] = d * d;
    }
    for (y = 0; y < h; y++)
        ref_box_line(e + (size_t)y * w, t + (size_t)y * w, w, r);
    for (y = 0; y < h; y++) {
        uint32_t want_hi = y + r + 1 < h ? y + r + 1 : h, want_lo = y > r ? y - r : 0;
        for (; hi < want_hi; hi++)
            for (x = 0; x < w; x++)
                colsum[x] += t[(size_t)hi * w + x];
        for (; lo < want_lo; lo++)
            for (x = 0; x < w; x++)
                colsum[x] -= t[(size_t)lo * w + x];
        for (x = 0; x < w; x++)
            e[(size_t)y * w + x] = colsum[x] > 0.0 ? colsum[x] / (double)(hi - lo) : 0.0;
    }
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
    free(e);
    free(t);
    free(colsum);
}

/* The library computes the density a few rows at a time; it must equal the
 * whole-map computation bit for bit, for boxes narrower and wider than the
 * image. */
START_TEST(refine_density_by_rows_equals_the_whole_map)
{
    static const uint32_t sizes[][2] = {{2, 2}, {3, 9}, {9, 3}, {17, 23}, {40, 5}};
    static const uint32_t radii[] = {0, 1, 3, 6, 64};
    erd_allocator a = std_alloc();
    size_t si, ri, i;
    for (si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        uint32_t w = sizes[si][0], h = sizes[si][1];
        int32_t xy[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        erd_image *img = make_image(w, h, 10), *ren = make_image(w, h, 10);
        uint16_t *d = erd_image_data(img);
        float *mm = malloc((size_t)w * h * sizeof *mm), *got = malloc((size_t)w * h * sizeof *got),
              *want = malloc((size_t)w * h * sizeof *want);
        uint64_t seed = 5 + si;
        erd_mesh *m = NULL;
        ck_assert(mm != NULL && got != NULL && want != NULL);
        for (i = 0; i < (size_t)w * h; i++) {
            d[i] = (uint16_t)tu_rand_below(&seed, 1024);
            mm[i] = (float)tu_rand_below(&seed, 1000) / 7.0f;
        }
        xy[2] = (int32_t)w - 1;
        xy[5] = (int32_t)h - 1;
        xy[6] = (int32_t)w - 1;
        xy[7] = (int32_t)h - 1;
        ck_assert_status(tu_mesh_create(w, h, 10, 4, xy, 0, NULL, NULL, &m, NULL), ERD_OK);
        ck_assert_status(erd_mesh_fit(m, img, NULL), ERD_OK);
        ck_assert_status(erd_mesh_render_into(m, ren), ERD_OK);
        for (ri = 0; ri < sizeof radii / sizeof radii[0]; ri++) {
            ck_assert_status(erdp_refine_density(m, img, mm, 1.5, radii[ri], &a, got), ERD_OK);
            ref_refine_density(erd_image_cdata(img), erd_image_cdata(ren), mm, w, h, 1.5,
                               radii[ri], want);
            for (i = 0; i < (size_t)w * h; i++)
                ck_assert_msg(memcmp(&got[i], &want[i], sizeof got[i]) == 0,
                              "%ux%u, radius %u, pixel %zu: %.9g by rows, %.9g whole",
                              (unsigned)w, (unsigned)h, (unsigned)radii[ri], i,
                              (double)got[i], (double)want[i]);
            /* in place: the map becomes the density */
            memcpy(got, mm, (size_t)w * h * sizeof *got);
            ck_assert_status(erdp_refine_density(m, img, got, 1.5, radii[ri], &a, got), ERD_OK);
            ck_assert_msg(memcmp(got, want, (size_t)w * h * sizeof *got) == 0,
                          "%ux%u, radius %u: the density made in place differs",
                          (unsigned)w, (unsigned)h, (unsigned)radii[ri]);
        }
        erd_mesh_destroy(m);
        erd_image_destroy(img);
        erd_image_destroy(ren);
        free(mm);
        free(got);
        free(want);
    }
}
END_TEST

/* A constant image: zero extension sees a step at the border (so the border
 * lights up, as in the reference ED), symmetric extension sees nothing. */
START_TEST(mmsodd_boundary_behaviour)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 20, h = 12;
    erd_image *img = make_image(w, h, 8);
    uint16_t *d = erd_image_data(img);
    erdp_mmsodd_params p;
    float *m;
    uint32_t x, y;
    for (x = 0; x < w * h; x++)
        d[x] = 100;
    erdp_mmsodd_params_default(&p);
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int inner = x >= 3 && y >= 3 && x + 3 < w && y + 3 < h;
            if (inner)
                ck_assert_msg(m[y * w + x] == 0.0f, "interior (%u,%u) = %g", x, y,
                              m[y * w + x]);
            else if (x == 0 || y == 0 || x + 1 == w || y + 1 == h)
                ck_assert_msg(m[y * w + x] > 10.0f, "border (%u,%u) = %g", x, y,
                              m[y * w + x]);
        }
    /* corners see a step in both directions: larger than the edge middles */
    ck_assert_float_gt(m[0], m[w / 2]);
    erdp_free(&a, m);
    p.symmetric_ext = 1;
    for (p.smooth_first = 0; p.smooth_first <= 1; p.smooth_first++) {
        ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
        for (x = 0; x < w * h; x++)
            ck_assert_msg(fabs(m[x]) < 1e-9, "symmetric ext pixel %u = %g", x, m[x]);
        erdp_free(&a, m);
    }
    erd_image_destroy(img);
}
END_TEST

/* A vertical step: the curvature peaks beside the step, symmetric about it. */
START_TEST(mmsodd_of_step_peaks_beside_edge)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 32, h = 16;
    erd_image *img = make_image(w, h, 8);
    uint16_t *d = erd_image_data(img);
    erdp_mmsodd_params p;
    float *m;
    uint32_t x, y, y0 = h / 2, best = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            d[y * w + x] = x < 16 ? 50 : 150;
    erdp_mmsodd_params_default(&p);
    p.symmetric_ext = 1;
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
    for (x = 1; x < w; x++)
        if (m[y0 * w + x] > m[y0 * w + best])
            best = x;
    ck_assert_msg(best == 14 || best == 17, "peak at x=%u", best);
    ck_assert_msg(fabs(m[y0 * w + 14] - m[y0 * w + 17]) < 1e-4, "asymmetric: %g vs %g",
                  m[y0 * w + 14], m[y0 * w + 17]);
    ck_assert_float_eq_tol(m[y0 * w + 4], 0.0f, 1e-6f);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST

START_TEST(mmsodd_rejects_bad_arguments_and_handles_tiny)
{
    erd_allocator a = std_alloc();
    erd_image *img = make_image(1, 1, 8), *rgb = NULL;
    erdp_mmsodd_params p;
    float *m = NULL;
    erd_image_data(img)[0] = 200;
    erdp_mmsodd_params_default(&p);
    p.binomial_taps = 4;
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_E_INVALID_ARG);
    p.binomial_taps = 0;
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_E_INVALID_ARG);
    p.binomial_taps = ERDP_MMSODD_MAX_TAPS + 2;
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_mmsodd(NULL, NULL, &a, &m), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_mmsodd(img, NULL, &a, NULL), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(m);
    ck_assert_status(erd_image_create(3, 3, 3, 8, NULL, &rgb), ERD_OK);
    ck_assert_status(erdp_mmsodd(rgb, NULL, &a, &m), ERD_E_UNSUPPORTED);
    erd_image_destroy(rgb);
    /* 1x1 with a long kernel and symmetric extension: reflection stays in range */
    p.binomial_taps = ERDP_MMSODD_MAX_TAPS;
    p.symmetric_ext = 1;
    ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
    ck_assert_float_eq_tol(m[0], 0.0f, 1e-6f);
    erdp_free(&a, m);
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &m), ERD_OK);
    ck_assert_float_gt(m[0], 0.0f);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST


/* A synthetic piecewise-smooth picture: a disc, a ramp and a few ripples. */
static erd_image *synthetic(uint32_t w, uint32_t h)
{
    erd_image *img = make_image(w, h, 8);
    uint16_t *d = erd_image_data(img);
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double dx = x - 0.4 * w, dy = y - 0.55 * h;
            double v = 60.0 + 0.3 * x + 40.0 * sin(x * 0.15) * cos(y * 0.07);
            if (dx * dx + dy * dy < 0.06 * w * h)
                v += 90.0;
            d[y * w + x] = (uint16_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    return img;
}

static uint32_t count_mask(const uint8_t *m, size_t n)
{
    size_t i;
    uint32_t c = 0;
    for (i = 0; i < n; i++)
        c += m[i] != 0;
    return c;
}

START_TEST(ed_hits_exact_count_at_many_densities)
{
    static const double dens[] = {0.000625, 0.00125, 0.005, 0.01, 0.02, 0.03, 0.2, 0.9};
    erd_allocator a = std_alloc();
    const uint32_t w = 160, h = 120;
    erd_image *img = synthetic(w, h);
    float *m;
    uint8_t *out = malloc((size_t)w * h);
    size_t k;
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &m), ERD_OK);
    for (k = 0; k < sizeof dens / sizeof dens[0]; k++) {
        uint32_t n = (uint32_t)(dens[k] * w * h + 0.5), passes = 0;
        ck_assert_status(erdp_error_diffusion(m, w, h, NULL, NULL, n, &a, out, &passes),
                         ERD_OK);
        ck_assert_msg(count_mask(out, (size_t)w * h) == n, "density %g: %u points, want %u",
                      dens[k], count_mask(out, (size_t)w * h), n);
        ck_assert_uint_le(passes, 60);
    }
    free(out);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST

START_TEST(ed_is_deterministic_and_skips_taken_pixels)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 97, h = 61;
    const size_t npix = (size_t)w * h;
    erd_image *img = synthetic(w, h);
    float *m;
    uint8_t *o1 = malloc(npix), *o2 = malloc(npix), *taken = calloc(npix, 1);
    size_t i;
    int fb;
    erdp_ed_params p;
    uint64_t seed = 3;
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &m), ERD_OK);
    ck_assert_status(erdp_error_diffusion(m, w, h, NULL, NULL, 300, &a, o1, NULL), ERD_OK);
    ck_assert_status(erdp_error_diffusion(m, w, h, NULL, NULL, 300, &a, o2, NULL), ERD_OK);
    ck_assert_msg(memcmp(o1, o2, npix) == 0, "two runs differ");
    /* taken: the selected pixels of the first run plus random ones */
    for (i = 0; i < npix; i++)
        taken[i] = o1[i] || tu_rand_below(&seed, 50) == 0;
    erdp_ed_params_default(&p);
    for (fb = 0; fb <= 1; fb++) {
        p.taken_feedback = fb;
        ck_assert_status(erdp_error_diffusion(m, w, h, &p, taken, 250, &a, o2, NULL), ERD_OK);
        ck_assert_uint_eq(count_mask(o2, npix), 250);
        for (i = 0; i < npix; i++)
            ck_assert_msg(!(o2[i] && taken[i]), "feedback %d: taken pixel %zu chosen", fb, i);
    }
    free(o1);
    free(o2);
    free(taken);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST

/* Points per 16x16 block follow the density. */
START_TEST(ed_point_density_follows_mmsodd)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 256, h = 192, B = 16, bw = w / B, bh = h / B;
    const size_t npix = (size_t)w * h;
    erd_image *img = synthetic(w, h);
    float *m;
    uint8_t *out = malloc(npix);
    double cnt[16 * 12], den[16 * 12], maxv = 0, sc = 0, sd = 0, scc = 0, sdd = 0, scd = 0, r;
    uint32_t x, y, nb = bw * bh, k;
    erdp_mmsodd_params mp;
    /* symmetric extension: zero extension's artificial edge along the
     * border is a density no dither should follow into the last row (with
     * the error of the last row leaking, r = 0.990; renormalised onto the
     * row, 0.986) */
    erdp_mmsodd_params_default(&mp);
    mp.symmetric_ext = 1;
    ck_assert_status(erdp_mmsodd(img, &mp, &a, &m), ERD_OK);
    ck_assert_status(erdp_error_diffusion(m, w, h, NULL, NULL, (uint32_t)(0.03 * npix), &a,
                                          out, NULL), ERD_OK);
    memset(cnt, 0, sizeof cnt);
    memset(den, 0, sizeof den);
    for (y = 0; y < npix; y++)
        if (m[y] > maxv)
            maxv = m[y];
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            k = (y / B) * bw + x / B;
            cnt[k] += out[y * w + x];
            den[k] += m[y * w + x] / maxv;
        }
    for (k = 0; k < nb; k++) {
        sc += cnt[k];
        sd += den[k];
        scc += cnt[k] * cnt[k];
        sdd += den[k] * den[k];
        scd += cnt[k] * den[k];
    }
    r = (scd - sc * sd / nb) / sqrt((scc - sc * sc / nb) * (sdd - sd * sd / nb));
    ck_assert_msg(r > 0.985, "block correlation %g", r);
    free(out);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST

START_TEST(ed_tiny_constant_and_invalid)
{
    erd_allocator a = std_alloc();
    float z[6 * 5], one = 1.0f, bad[2] = {1.0f, -1.0f};
    uint8_t out[6 * 5], taken[6 * 5];
    erdp_ed_params p;
    uint32_t n, x;
    memset(z, 0, sizeof z);
    /* all-zero density counts as uniform; every count is reachable */
    for (n = 0; n <= 30; n++) {
        ck_assert_status(erdp_error_diffusion(z, 6, 5, NULL, NULL, n, &a, out, NULL), ERD_OK);
        ck_assert_uint_eq(count_mask(out, 30), n);
    }
    ck_assert_status(erdp_error_diffusion(&one, 1, 1, NULL, NULL, 1, &a, out, NULL), ERD_OK);
    ck_assert_uint_eq(out[0], 1);
    ck_assert_status(erdp_error_diffusion(&one, 1, 1, NULL, NULL, 2, &a, out, NULL),
                     ERD_E_INVALID_ARG);
    memset(taken, 0, sizeof taken);
    for (x = 0; x < 30; x += 2)
        taken[x] = 1;
    ck_assert_status(erdp_error_diffusion(z, 6, 5, NULL, taken, 15, &a, out, NULL), ERD_OK);
    ck_assert_uint_eq(count_mask(out, 30), 15);
    ck_assert_status(erdp_error_diffusion(z, 6, 5, NULL, taken, 16, &a, out, NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erdp_error_diffusion(bad, 2, 1, NULL, NULL, 1, &a, out, NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erdp_error_diffusion(z, 0, 5, NULL, NULL, 0, &a, out, NULL),
                     ERD_E_INVALID_ARG);
    erdp_ed_params_default(&p);
    p.gamma = 0.0;
    ck_assert_status(erdp_error_diffusion(z, 6, 5, &p, NULL, 3, &a, out, NULL),
                     ERD_E_INVALID_ARG);
}
END_TEST


/* The generator's sampler: fixed points first (deduplicated), exact total,
 * no ED point on a fixed pixel; the near-segment density modifier thins the
 * points beside a segment. */
START_TEST(sampler_keeps_fixed_points_and_exact_total)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 120, h = 90;
    erd_image *img = synthetic(w, h);
    float *m;
    int32_t fixed[] = {0, 0, 119, 0, 119, 89, 0, 89, 10, 45, 110, 45, 10, 45};
    uint32_t segs[] = {4, 5};
    int32_t *xy;
    uint32_t i, j, near_full = 0, near_thin = 0;
    erdp_sample_params sp;
    erdp_fixed_set fs = {fixed, 7, segs, 1};
    erdp_point_set ps;
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &m), ERD_OK);
    erdp_ed_params_default(&sp.ed);
    sp.edge_density_scale = 1.0;
    sp.grid_log2 = 0;
    ck_assert_status(erdp_sample_points(m, w, h, &sp, &fs, 400, &a, &ps), ERD_OK);
    ck_assert_uint_eq(ps.nfixed, 6);
    ck_assert_uint_eq(ps.n, 400);
    xy = ps.xy;
    for (i = 0; i < 6; i++) {
        ck_assert_int_eq(xy[2 * i], fixed[2 * i]);
        ck_assert_int_eq(xy[2 * i + 1], fixed[2 * i + 1]);
    }
    for (i = 0; i < 400; i++) {
        for (j = 0; j < i; j++)
            ck_assert_msg(xy[2 * i] != xy[2 * j] || xy[2 * i + 1] != xy[2 * j + 1],
                          "point %u repeats point %u", i, j);
        near_full += i >= 6 && xy[2 * i + 1] >= 44 && xy[2 * i + 1] <= 46 &&
                     xy[2 * i] > 12 && xy[2 * i] < 108;
    }
    erdp_point_set_free(&ps, &a);
    sp.edge_density_scale = 0.0;
    ck_assert_status(erdp_sample_points(m, w, h, &sp, &fs, 400, &a, &ps), ERD_OK);
    xy = ps.xy;
    for (i = 6; i < 400; i++)
        near_thin += xy[2 * i + 1] >= 44 && xy[2 * i + 1] <= 46 && xy[2 * i] > 12 &&
                     xy[2 * i] < 108;
    ck_assert_msg(near_full > 0 && near_thin == 0, "near segment: %u without, %u with kappa 0",
                  near_full, near_thin);
    erdp_point_set_free(&ps, &a);
    ck_assert_status(erdp_sample_points(m, w, h, &sp, &fs, 5, &a, &ps), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(ps.xy);
    fixed[0] = -1;
    ck_assert_status(erdp_sample_points(m, w, h, &sp, &fs, 50, &a, &ps), ERD_E_INVALID_ARG);
    erdp_free(&a, m);
    erd_image_destroy(img);
}
END_TEST

/* ------------------------------------------------------- grid dither */

START_TEST(grid_levels_are_four_per_octave)
{
    uint32_t q;
    ck_assert_uint_eq(erdp_grid_level_density(0), 0);
    ck_assert_uint_eq(erdp_grid_level_density(1), 4);
    ck_assert_uint_eq(erdp_grid_level_density(4), 7);
    ck_assert_uint_eq(erdp_grid_level_density(5), 8);
    ck_assert_uint_eq(erdp_grid_level_density(48), 14336);
    ck_assert_uint_eq(erdp_grid_level_density(49), 0);
    for (q = 1; q < 48; q++) {
        double r = (double)erdp_grid_level_density(q + 1) / erdp_grid_level_density(q);
        ck_assert_msg(r > 1.13 && r < 1.26, "level %u -> %u ratio %g", q, q + 1, r);
    }
}
END_TEST

/* The interpolated density: 4 B^2 D on a uniform grid; along a ramp of
 * two cells it is linear between the cell centres and flat outside. */
START_TEST(grid_site_density_is_bilinear)
{
    erd_allocator a = std_alloc();
    erdp_grid g;
    float *d = malloc(40 * 9 * sizeof *d);
    uint32_t x, y;
    ck_assert_status(erdp_grid_alloc(&g, 40, 9, 4, &a), ERD_OK); /* B = 16: 3 x 1 cells */
    ck_assert_uint_eq(g.gw, 3);
    ck_assert_uint_eq(g.gh, 1);
    g.level[0] = g.level[1] = g.level[2] = 9; /* D = 16 */
    ck_assert_status(erdp_grid_site_density(&g, 40, 9, &a, d), ERD_OK);
    for (y = 0; y < 9; y++)
        for (x = 0; x < 40; x++)
            ck_assert_float_eq(d[y * 40 + x], 4.0f * 256.0f * 16.0f);
    g.level[1] = 13; /* D = 32 */
    ck_assert_status(erdp_grid_site_density(&g, 40, 9, &a, d), ERD_OK);
    ck_assert_float_eq(d[0], 4.0f * 256.0f * 16.0f);  /* left of the first centre */
    ck_assert_float_eq(d[7], 4.0f * 256.0f * 16.0f);  /* x + 1/2 = 7.5 < 8 */
    /* between the centres 8 and 24: linear, short of cell 1's value */
    ck_assert(d[8] < d[12] && d[12] < d[16] && d[16] < d[23]);
    ck_assert_float_eq(d[23], 32.0f * (1.0f * 16.0f + 31.0f * 32.0f));
    ck_assert_float_eq(d[12] - d[8], d[16] - d[12]);
    erdp_grid_free(&g, &a);
    free(d);
}
END_TEST

/* Mass conservation: every site's density ends up in an output level or in
 * the error still in flight, so count * 2T stays within a row of sum(d). */
START_TEST(grid_dither_conserves_mass_and_skips_taken)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 97, h = 61;
    erdp_grid g;
    uint8_t *map = calloc(w * h, 1);
    float *d = malloc(w * h * sizeof *d);
    uint32_t c, i, ntaken = 0;
    uint64_t seed = 9;
    double sum = 0.0;
    ck_assert_status(erdp_grid_alloc(&g, w, h, 3, &a), ERD_OK);
    for (i = 0; i < g.gw * g.gh; i++)
        g.level[i] = (uint8_t)tu_rand_below(&seed, 49);
    for (i = 0; i < w * h; i += 37) {
        map[i] = 1;
        ntaken++;
    }
    ck_assert_status(erdp_grid_site_density(&g, w, h, &a, d), ERD_OK);
    for (i = 0; i < w * h; i++)
        sum += d[i];
    g.threshold = (uint32_t)(sum / (2.0 * 400.0));
    ck_assert_status(erdp_grid_dither(&g, w, h, map, 1, 2, &a, &c), ERD_OK);
    {
        double emitted = 2.0 * g.threshold * (double)(c + ntaken);
        double slack = 2.0 * g.threshold * (double)w;
        ck_assert_msg(fabs(emitted - sum) < slack, "emitted %g, density %g", emitted, sum);
    }
    for (i = 0; i < w * h; i++) {
        ck_assert_msg(!((map[i] & 1) && (map[i] & 2)), "taken site %u chosen", i);
        if (i % 37 != 0)
            ck_assert_uint_eq(map[i] & 1, 0);
    }
    /* the same input gives the same choice; marks from before are cleared */
    {
        uint8_t *again = malloc(w * h);
        uint32_t c2;
        for (i = 0; i < w * h; i++)
            again[i] = (uint8_t)((map[i] & 1) | 2); /* stale marks everywhere */
        ck_assert_status(erdp_grid_dither(&g, w, h, again, 1, 2, &a, &c2), ERD_OK);
        ck_assert_uint_eq(c2, c);
        ck_assert(memcmp(again, map, w * h) == 0);
        free(again);
    }
    erdp_grid_free(&g, &a);
    free(map);
    free(d);
}
END_TEST

/* ------------------------------------- the grid dither, as specified */

static int64_t spec_floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return q * b > a ? q - 1 : q;
}

static int64_t spec_level_density(uint32_t q)
{
    return q == 0 ? 0 : (int64_t)(4 + (q - 1) % 4) << ((q - 1) / 4);
}

/* The taps of coordinate i on an axis of n cells of b sites. */
static void spec_taps(int64_t i, int64_t b, int64_t n, int64_t c[2], int64_t wt[2])
{
    int64_t t = 2 * i + 1 - b, cc = spec_floor_div(t, 2 * b), f = t - 2 * b * cc;
    c[0] = cc < 0 ? 0 : cc > n - 1 ? n - 1 : cc;
    c[1] = cc + 1 < 0 ? 0 : cc + 1 > n - 1 ? n - 1 : cc + 1;
    wt[0] = 2 * b - f;
    wt[1] = f;
}

/* formats/erd.md 5.3.2 DITHER, line by line (leak: format 1.1's last row). */
static uint32_t spec_dither(const erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map,
                            uint8_t taken, uint8_t mark)
{
    int64_t b = (int64_t)1 << g->log2b, T = g->threshold;
    int64_t *e = calloc((size_t)w * (h + 1), sizeof *e);
    uint32_t x, y, count = 0;
    ck_assert(e != NULL);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            map[(size_t)y * w + x] &= (uint8_t)~mark;
    for (y = 0; y < h; y++) {
        int dir = y % 2 ? -1 : 1;
        uint32_t i;
        for (i = 0; i < w; i++) {
            int64_t X = dir > 0 ? i : w - 1 - i, cx[2], wx[2], cy[2], wy[2], d = 0, f, err;
            int64_t tx[4], ty[4], tw[4], S = 0, given = 0;
            int on, n = 0, k, j;
            uint8_t *site = &map[(size_t)y * w + (size_t)X];
            spec_taps(X, b, g->gw, cx, wx);
            spec_taps(y, b, g->gh, cy, wy);
            for (k = 0; k < 2; k++)
                for (j = 0; j < 2; j++)
                    d += wx[k] * wy[j] * spec_level_density(g->level[cy[j] * g->gw + cx[k]]);
            f = d + e[(size_t)y * w + (size_t)X];
            on = (*site & taken) != 0 || f >= T;
            if (on && !(*site & taken)) {
                *site |= mark;
                count++;
            }
            err = on ? f - 2 * T : f;
            if (X + dir >= 0 && X + dir < (int64_t)w) {
                tx[n] = X + dir; ty[n] = y; tw[n++] = 7;
            }
            if (y + 1 < h) {
                if (X - dir >= 0 && X - dir < (int64_t)w) {
                    tx[n] = X - dir; ty[n] = y + 1; tw[n++] = 3;
                }
                tx[n] = X; ty[n] = y + 1; tw[n++] = 5;
                if (X + dir >= 0 && X + dir < (int64_t)w) {
                    tx[n] = X + dir; ty[n] = y + 1; tw[n++] = 1;
                }
            }
            if (g->leak && y == h - 1) {
                if (n > 0)
                    e[(size_t)y * w + (size_t)tx[0]] += spec_floor_div(err * 7, 16);
                continue;
            }
            for (k = 0; k < n; k++)
                S += tw[k];
            for (k = 0; k < n; k++) {
                int64_t share = k + 1 < n ? spec_floor_div(err * tw[k], S) : err - given;
                e[(size_t)ty[k] * w + (size_t)tx[k]] += share;
                given += share;
            }
        }
    }
    free(e);
    return count;
}

/* erdp_grid_dither (the decoder's, with its row fast path) against the
 * specification's text on lattices of 1 to 70 sites a side, all block
 * sizes, both variants, extreme levels and thresholds, taken sites. */
START_TEST(grid_dither_is_the_specified_dither)
{
    static const uint32_t dims[][2] = {{1, 1}, {1, 7}, {9, 1}, {2, 2}, {2, 9}, {3, 3}, {3, 8},
                                       {4, 5}, {7, 2}, {8, 8}, {9, 4}, {17, 3}, {31, 29},
                                       {52, 37}, {64, 6}, {70, 41}};
    erd_allocator a = std_alloc();
    uint64_t rng = 515 + (uint64_t)_i, total = 0, sites = 0;
    uint32_t d;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        uint32_t w = dims[d][0], h = dims[d][1], log2b, i;
        for (log2b = 2; log2b <= 6; log2b++) {
            erdp_grid g;
            uint8_t *m1 = malloc((size_t)w * h), *m2 = malloc((size_t)w * h);
            uint32_t c1 = 0, c2, ntaken = _i % 2 ? 0 : w * h / 13, small;
            ck_assert(m1 != NULL && m2 != NULL);
            ck_assert_status(erdp_grid_alloc(&g, w, h, log2b, &a), ERD_OK);
            g.leak = (uint32_t)(_i / 2) % 2;
            /* a third of the grids with levels 0 and 1 and thresholds below
             * 200: errors of a few units, where a share rounded the other
             * way changes the choice */
            small = tu_rand_below(&rng, 3) == 0;
            for (i = 0; i < g.gw * g.gh; i++) {
                uint32_t r = tu_rand_below(&rng, 8);
                g.level[i] = (uint8_t)(small ? tu_rand_below(&rng, 2)
                                       : r == 0 ? 0 : r == 1 ? 48 : tu_rand_below(&rng, 49));
            }
            /* from every site (T = 1) to one site in 300: a site's density
             * is about 4 B^2 D(level), a point takes 2 T of it */
            {
                uint64_t sumd = 0, t;
                for (i = 0; i < g.gw * g.gh; i++)
                    sumd += (uint64_t)spec_level_density(g.level[i]);
                t = tu_rand_below(&rng, 4) == 0
                        ? 1u
                        : 2 * ((uint64_t)1 << (2 * log2b)) * (sumd / (g.gw * g.gh) + 1) *
                              (1 + tu_rand_below(&rng, 300)) / 2;
                if (small)
                    t = 1 + tu_rand_below(&rng, 200);
                g.threshold = (uint32_t)(t < UINT32_MAX - 1 ? t : UINT32_MAX - 1);
            }
            memset(m1, 0, (size_t)w * h);
            for (i = 0; i < ntaken; i++)
                m1[tu_rand_below(&rng, w * h)] = 1;
            for (i = 0; i < w * h; i++)
                m1[i] |= (uint8_t)(tu_rand_below(&rng, 5) == 0 ? 4 : 0); /* stale marks */
            memcpy(m2, m1, (size_t)w * h);
            ck_assert_status(erdp_grid_dither(&g, w, h, m1, 1, 4, &a, &c1), ERD_OK);
            c2 = spec_dither(&g, w, h, m2, 1, 4);
            total += c1;
            ck_assert_msg(c1 == c2 && memcmp(m1, m2, (size_t)w * h) == 0,
                          "%ux%u, B = %u, T = %u, leak %u: %u and %u sites", w, h, 1u << log2b,
                          g.threshold, g.leak, c1, c2);
            sites += (uint64_t)w * h;
            erdp_grid_free(&g, &a);
            free(m1);
            free(m2);
        }
    }
    /* neither empty nor full: the diffusion decided */
    ck_assert_msg(total > sites / 50 && total < sites / 10 * 9, "%llu sites of %llu chosen",
                  (unsigned long long)total, (unsigned long long)sites);
}
END_TEST

START_TEST(grid_search_finds_the_target)
{
    erd_allocator a = std_alloc();
    static const uint32_t targets[] = {0, 1, 7, 100, 1000, 5000};
    const uint32_t w = 128, h = 100;
    erdp_grid g;
    uint8_t *map = calloc(w * h, 1), *again = malloc(w * h);
    uint32_t i, t;
    ck_assert_status(erdp_grid_alloc(&g, w, h, 4, &a), ERD_OK);
    for (i = 0; i < g.gw * g.gh; i++)
        g.level[i] = (uint8_t)(10 + (i * 7) % 38);
    map[0] = map[w * h - 1] = 1;
    for (t = 0; t < sizeof targets / sizeof targets[0]; t++) {
        uint32_t c, c2, k;
        uint32_t np = 0;
        ck_assert_status(erdp_grid_search(&g, w, h, map, 1, 4, targets[t], &a, &c, &np),
                         ERD_OK);
        ck_assert_msg(np >= 1 && np <= 49, "%u passes", np);
        ck_assert_msg(c + 2 >= targets[t] && c <= targets[t] + 2 + targets[t] / 500,
                      "target %u, got %u", targets[t], c);
        for (i = 0, k = 0; i < w * h; i++)
            k += (map[i] & 4) != 0;
        ck_assert_uint_eq(k, c);
        /* the decoder's single dither at the found threshold repeats it */
        memcpy(again, map, w * h);
        ck_assert_status(erdp_grid_dither(&g, w, h, again, 1, 4, &a, &c2), ERD_OK);
        ck_assert_uint_eq(c2, c);
        ck_assert(memcmp(again, map, w * h) == 0);
    }
    /* bad arguments */
    ck_assert_status(erdp_grid_dither(&g, w + 16, h, map, 1, 4, &a, &t), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_grid_dither(&g, w, h, map, 1, 1, &a, &t), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_grid_dither(&g, w, h, map, 1, 0, &a, &t), ERD_E_INVALID_ARG);
    g.threshold = 0;
    ck_assert_status(erdp_grid_dither(&g, w, h, map, 1, 4, &a, &t), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_grid_alloc(&g, w, h, 7, &a), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_grid_alloc(&g, 0, h, 4, &a), ERD_E_INVALID_ARG);
    erdp_grid_free(&g, &a);
    free(map);
    free(again);
}
END_TEST

/* An all-zero density map becomes a uniform grid; otherwise the densest
 * block gets the top level and the rest follow by ratio. */
START_TEST(grid_levels_from_density)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 20, h = 12;
    erdp_grid g;
    float d[20 * 12];
    uint32_t i;
    ck_assert_status(erdp_grid_alloc(&g, w, h, 3, &a), ERD_OK); /* 3 x 2 cells */
    memset(d, 0, sizeof d);
    ck_assert_status(erdp_grid_set_levels(&g, d, NULL, 1.0, w, h, 1.0, &a), ERD_OK);
    for (i = 0; i < 6; i++)
        ck_assert_uint_eq(g.level[i], 48);
    for (i = 0; i < w * h; i++)
        d[i] = (i % w) < 8 ? 8.0f : (i % w) < 16 ? 1.0f : 0.0f;
    ck_assert_status(erdp_grid_set_levels(&g, d, NULL, 1.0, w, h, 1.0, &a), ERD_OK);
    ck_assert_uint_eq(g.level[0], 48);
    ck_assert_uint_eq(g.level[1], 36); /* 1/8 of the top: three octaves down */
    ck_assert_uint_eq(g.level[2], 0);
    ck_assert_uint_eq(g.level[3], 48);
    erdp_grid_free(&g, &a);
}
END_TEST

/* A pixel of the map made alone is the map's pixel, bit for bit: every
 * pixel (borders and corners included), both extensions, three kernel
 * lengths. */
START_TEST(mmsodd_at_is_the_maps_value)
{
    static const uint32_t taps[] = {1, 5, 9};
    erd_allocator a = std_alloc();
    const uint32_t w = 23, h = 19;
    erd_image *img = synthetic(w, h);
    size_t t;
    int sym;
    for (t = 0; t < sizeof taps / sizeof taps[0]; t++)
        for (sym = 0; sym < 2; sym++) {
            erdp_mmsodd_params p;
            float *m = NULL;
            uint32_t x, y;
            erdp_mmsodd_params_default(&p);
            p.binomial_taps = taps[t];
            p.symmetric_ext = sym;
            ck_assert_status(erdp_mmsodd(img, &p, &a, &m), ERD_OK);
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    float v = -1.0f;
                    ck_assert_status(erdp_mmsodd_at(erd_image_cdata(img), w, h, &p, x, y, &v),
                                     ERD_OK);
                    ck_assert_msg(memcmp(&v, &m[(size_t)y * w + x], sizeof v) == 0,
                                  "taps %u, symmetric %d, (%u, %u): %.9g alone, %.9g in the map",
                                  taps[t], sym, x, y, (double)v, (double)m[(size_t)y * w + x]);
                }
            erdp_free(&a, m);
        }
    {
        erdp_mmsodd_params p;
        float v;
        erdp_mmsodd_params_default(&p);
        ck_assert_status(erdp_mmsodd_at(erd_image_cdata(img), w, h, &p, w, 0, &v),
                         ERD_E_INVALID_ARG);
        p.smooth_first = 0;
        ck_assert_status(erdp_mmsodd_at(erd_image_cdata(img), w, h, &p, 0, 0, &v),
                         ERD_E_UNSUPPORTED);
    }
    erd_image_destroy(img);
}
END_TEST

/* The exact-count top-up in its specified order (docs/algorithms.md 4):
 * every free pixel by larger density, then smaller index; first those with
 * no vertex among their 8 neighbours, then any. A whole sort of the
 * lattice here, against the library's batches. */
static const float *ref_d;
static int ref_cmp(const void *pa, const void *pb)
{
    uint32_t a = *(const uint32_t *)pa, b = *(const uint32_t *)pb;
    if (ref_d[a] != ref_d[b])
        return ref_d[a] > ref_d[b] ? -1 : 1;
    return (a > b) - (a < b);
}

static void ref_top_up(const float *d, uint32_t w, uint32_t h, uint8_t *out, uint32_t deficit)
{
    size_t npix = (size_t)w * h, i, n = 0;
    uint32_t *v = malloc(npix * sizeof *v);
    int phase;
    ck_assert_ptr_nonnull(v);
    for (phase = 0; phase < 2 && deficit > 0; phase++) {
        n = 0;
        for (i = 0; i < npix; i++)
            if (!out[i])
                v[n++] = (uint32_t)i;
        ref_d = d;
        qsort(v, n, sizeof *v, ref_cmp);
        for (i = 0; i < n && deficit > 0; i++) {
            uint32_t x = v[i] % w, y = v[i] / w;
            int dx, dy, near = 0;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int64_t nx = (int64_t)x + dx, ny = (int64_t)y + dy;
                    if ((dx || dy) && nx >= 0 && ny >= 0 && nx < w && ny < h)
                        near |= out[(size_t)ny * w + (size_t)nx];
                }
            if (phase == 0 && near)
                continue;
            out[v[i]] = 1;
            deficit--;
        }
    }
    free(v);
}

START_TEST(exact_count_top_up_is_the_specified_order)
{
    /* lattices where the first phase skips far more candidates than one
     * batch holds (every pixel next to a vertex, or half of them), densities
     * with many ties; border caps out of the way (border_n huge) */
    erd_allocator a = std_alloc();
    const uint32_t w = 300, h = 200;
    size_t npix = (size_t)w * h, i;
    float *d = malloc(npix * sizeof *d);
    uint8_t *got = malloc(npix), *want = malloc(npix);
    uint32_t seed = 12345, have, c, deficits[] = {1, 7, 300, 5000};
    int pattern;
    ck_assert_ptr_nonnull(d);
    ck_assert_ptr_nonnull(got);
    ck_assert_ptr_nonnull(want);
    for (i = 0; i < npix; i++) {
        seed = seed * 1103515245u + 12345u;
        /* nine values, ties everywhere; the half that pattern 1 covers
         * first in the order, so its skipped candidates fill batches */
        d[i] = (float)((seed >> 16) % 9) + ((i % w) < w / 2 ? 10.0f : 0.0f);
    }
    for (pattern = 0; pattern < 2; pattern++)
        for (c = 0; c < sizeof deficits / sizeof deficits[0]; c++) {
            have = 0;
            for (i = 0; i < npix; i++) {
                uint32_t x = (uint32_t)(i % w), y = (uint32_t)(i / w);
                int on = x % 2 == 0 && y % 2 == 0 && (pattern == 0 || x < w / 2);
                want[i] = got[i] = (uint8_t)on;
                have += (uint32_t)on;
            }
            ck_assert_status(erdp_ed_exact_count(d, w, h, NULL, got, have, have + deficits[c],
                                                 UINT32_MAX / 8u, &a),
                             ERD_OK);
            ref_top_up(d, w, h, want, deficits[c]);
            ck_assert_msg(memcmp(got, want, npix) == 0,
                          "pattern %d, deficit %u: the top-up chose other pixels", pattern,
                          deficits[c]);
        }
    free(d);
    free(got);
    free(want);
}
END_TEST

/* The levels of a density scaled near the segments, read on the fly, are
 * those of the scaled copy. */
START_TEST(grid_levels_scale_near_sites_as_a_copy_would)
{
    erd_allocator a = std_alloc();
    const uint32_t w = 70, h = 45;
    erdp_grid g1, g2;
    float d[70 * 45], sc[70 * 45];
    uint8_t near[70 * 45];
    uint32_t i, seed = 7;
    const double scale = 0.37;
    for (i = 0; i < w * h; i++) {
        seed = seed * 1103515245u + 12345u;
        d[i] = (float)((seed >> 12) % 1000) * 0.013f;
        near[i] = (uint8_t)((i % w) % 5 == 0 || (i / w) == 20);
        sc[i] = near[i] ? (float)(d[i] * scale) : d[i];
    }
    ck_assert_status(erdp_grid_alloc(&g1, w, h, 3, &a), ERD_OK);
    ck_assert_status(erdp_grid_alloc(&g2, w, h, 3, &a), ERD_OK);
    ck_assert_status(erdp_grid_set_levels(&g1, d, near, scale, w, h, 0.8, &a), ERD_OK);
    ck_assert_status(erdp_grid_set_levels(&g2, sc, NULL, 1.0, w, h, 0.8, &a), ERD_OK);
    ck_assert_mem_eq(g1.level, g2.level, (size_t)g1.gw * g1.gh);
    ck_assert_status(erdp_grid_set_levels(&g1, d, NULL, scale, w, h, 0.8, &a), ERD_OK);
    ck_assert_msg(memcmp(g1.level, g2.level, (size_t)g1.gw * g1.gh) != 0,
                  "the scaling changes nothing here: the test would not see it missing");
    erdp_grid_free(&g1, &a);
    erdp_grid_free(&g2, &a);
}
END_TEST

static Suite *density_suite(void)
{
    Suite *s = suite_create("density");
    TCase *tc = tcase_create("mmsodd");
    tcase_add_test(tc, mmsodd_of_quadratic_is_exact_inside);
    tcase_add_test(tc, mmsodd_equals_max_directional_second_derivative);
    tcase_add_test(tc, mmsodd_by_rows_equals_the_whole_image_path);
    tcase_add_test(tc, mmsodd_boundary_behaviour);
    tcase_add_test(tc, mmsodd_of_step_peaks_beside_edge);
    tcase_add_test(tc, mmsodd_rejects_bad_arguments_and_handles_tiny);
    tcase_add_test(tc, mmsodd_at_is_the_maps_value);
    suite_add_tcase(s, tc);
    tc = tcase_create("error_diffusion");
    tcase_add_test(tc, ed_hits_exact_count_at_many_densities);
    tcase_add_test(tc, ed_is_deterministic_and_skips_taken_pixels);
    tcase_add_test(tc, ed_point_density_follows_mmsodd);
    tcase_add_test(tc, ed_tiny_constant_and_invalid);
    tcase_add_test(tc, sampler_keeps_fixed_points_and_exact_total);
    tcase_add_test(tc, grid_levels_are_four_per_octave);
    tcase_add_test(tc, grid_site_density_is_bilinear);
    tcase_add_test(tc, grid_dither_conserves_mass_and_skips_taken);
    tcase_add_loop_test(tc, grid_dither_is_the_specified_dither, 0, 4);
    tcase_add_test(tc, grid_search_finds_the_target);
    tcase_add_test(tc, grid_levels_from_density);
    tcase_add_test(tc, grid_levels_scale_near_sites_as_a_copy_would);
    tcase_add_test(tc, exact_count_top_up_is_the_specified_order);
    tcase_add_test(tc, refine_density_by_rows_equals_the_whole_map);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return tu_run_suite(density_suite());
}
