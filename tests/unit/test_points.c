/* Point selection (issue 14): the incremental model of greedy insertion and
 * thinning against a full refit, the border caps on real and synthetic
 * images, constant / ramp / two-level images, PSNR growing with N, and
 * determinism of the new defaults. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "generate/greedy.h"
#include "generate/gstate.h"
#include "generate/thin.h"
#include "fit/fit.h"
#include "fit/fit_moments.h"
#include "model/mesh_impl.h"

static erd_image *make_image(uint32_t w, uint32_t h)
{
    erd_image *img = NULL;
    ck_assert_status(erd_image_create(w, h, 1, 8, NULL, &img), ERD_OK);
    return img;
}

/* Smooth shading, a step edge and some noise, all within 40..215 (so that
 * least-squares values stay inside 0..255 and no clamping differs). */
static erd_image *random_image(uint32_t w, uint32_t h, uint64_t seed)
{
    erd_image *img = make_image(w, h);
    uint16_t *d = erd_image_data(img);
    uint64_t s = seed;
    double a = 0.5 + 0.01 * tu_rand_below(&s, 100), b = 0.01 * tu_rand_below(&s, 100);
    uint32_t x, y, ex = w / 3 + tu_rand_below(&s, w / 3);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double v = 80.0 + a * x + b * y + 20.0 * sin(0.3 * x + 0.2 * y);
            if (x + y / 2 > ex)
                v += 50.0;
            v += (double)tu_rand_below(&s, 9) - 4.0;
            d[y * w + x] = (uint16_t)(v < 40 ? 40 : v > 215 ? 215 : v);
        }
    return img;
}

/* The mesh of a copy of g's CDT. */
static erd_mesh *mesh_of(const erdp_gstate *g)
{
    erd_cdt *c = NULL;
    erd_mesh *m = NULL;
    ck_assert_status(erd_cdt_clone(g->cdt, &c), ERD_OK);
    ck_assert_status(erd_mesh_adopt_cdt(c, 8, NULL, &m, NULL), ERD_OK);
    return m;
}

/* Records, moments and (after enough global sweeps) values of the model
 * against a mesh built and fitted from scratch. */
static void check_against_refit(erdp_gstate *g, const erd_image *img)
{
    erd_mesh *m = mesh_of(g);
    erdp_moments mo;
    erd_fit_options fo;
    double *u;
    uint32_t f, i;
    erd_allocator a;
    ck_assert_uint_eq(erdp_gstate_stale(g), 0);
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    ck_assert_status(erdp_moments_compute(m, erd_image_cdata(img), &a, 1, &mo), ERD_OK);
    ck_assert_uint_eq(m->nfaces, erd_cdt_triangle_count(g->cdt));
    for (f = 0; f < m->nfaces; f++) {
        static const int full[6] = {0, 1, 2, 4, 5, 8}; /* 3x3 row-major of the 6 kept */
        const double *rec = g->mo + 10 * (size_t)f;
        double M[9];
        erdp_moments_m(&mo, f, M);
        for (i = 0; i < 3; i++)
            ck_assert_uint_eq(m->face_v[3 * f + i], g->tv[3 * f + i]);
        for (i = 0; i < 6; i++)
            ck_assert_msg(fabs(rec[i] - M[full[i]]) <= 1e-9 * (1.0 + fabs(rec[i])),
                          "face %u moment %u: %g vs %g", f, i, rec[i], M[full[i]]);
        for (i = 0; i < 3; i++)
            ck_assert(fabs(rec[6 + i] - mo.r[3 * f + i]) <= 1e-9 * (1.0 + fabs(rec[6 + i])));
        ck_assert(fabs(rec[9] - mo.s[f]) <= 1e-9 * (1.0 + rec[9]));
    }
    erdp_moments_free(&mo, &a);
    /* Gauss-Seidel on the local model converges to the joint least squares */
    ck_assert_status(erdp_gstate_sweep_all(g, 3000), ERD_OK);
    erd_fit_options_init(&fo);
    fo.method = ERD_WEDGES_JOINT_LS;
    fo.refine = 0;
    fo.cg_tolerance = 1e-13;
    fo.cg_max_iterations = 20000;
    u = malloc((m->nwedges + 1) * sizeof *u);
    ck_assert_status(erdp_mesh_fit_core(m, img, 0, &fo, NULL, u, 0, NULL, NULL), ERD_OK);
    for (f = 0; f < m->nfaces; f++)
        for (i = 0; i < 3; i++) {
            double local = g->cv[3 * f + i], joint = u[m->face_w[3 * f + i]];
            ck_assert_msg(fabs(local - joint) < 1e-3, "face %u corner %u: local %.6f, joint %.6f",
                          f, i, local, joint);
        }
    free(u);
    erd_mesh_destroy(m);
}

START_TEST(local_updates_match_a_full_refit)
{
    uint64_t seed;
    for (seed = 1; seed <= 3; seed++) {
        erd_image *img = random_image(36 + 5 * (uint32_t)seed, 28, seed);
        erd_allocator a;
        erdp_gstate g;
        erdp_greedy_params gp;
        ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
        ck_assert_status(erdp_gstate_init(&g, img, 0, 90, &a), ERD_OK);
        memset(&gp, 0, sizeof gp);
        gp.n = 90;
        gp.piece_limit = 90;
        gp.sweeps = 1;
        gp.n_final = 60;
        ck_assert_status(erdp_greedy_insert(&g, NULL, &gp, NULL), ERD_OK);
        ck_assert_uint_eq(erd_cdt_vertex_count(g.cdt), 90);
        check_against_refit(&g, img);
        /* thinning: removals, moved ids, the same checks */
        ck_assert_status(erdp_thin_points(&g, 60, 1), ERD_OK);
        ck_assert_uint_eq(erd_cdt_vertex_count(g.cdt), 60);
        ck_assert_status(erd_cdt_validate(g.cdt, NULL), ERD_OK);
        check_against_refit(&g, img);
        erdp_gstate_free(&g);
        erd_image_destroy(img);
    }
}
END_TEST

/* ------------------------------------------------------------ borders */

static double line_diff(const erd_image *img, int row, uint32_t a, uint32_t b)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), i, n = row ? w : h;
    const uint16_t *p = erd_image_cdata(img);
    double s = 0.0;
    for (i = 0; i < n; i++) {
        int va = row ? p[a * w + i] : p[i * w + a], vb = row ? p[b * w + i] : p[i * w + b];
        s += abs(va - vb);
    }
    return s / n;
}

/* Border line l (rows 0, H-1, columns 0, W-1) has an edge along it: the
 * step to the next line in is at least 5 % of the peak and twice the step
 * between the next two. */
static int edge_along(const erd_image *img, int l)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img);
    double t = 0.05 * erd_image_max_value(img), d0, d1;
    int row = l < 2;
    uint32_t n = row ? h : w, e = (l == 0 || l == 2) ? 0 : n - 1;
    uint32_t e1 = e == 0 ? 1 : e - 1, e2 = e == 0 ? 2 : e - 2;
    d0 = line_diff(img, row, e, e1);
    d1 = line_diff(img, row, e1, e2);
    return d0 >= t && d0 >= 2.0 * d1;
}

/* The point selection o asks for. */
static double selection(const erd_generate_options *o)
{
    double v = -1.0;
    ck_assert_status(erd_generate_options_get(o, "point_selection", &v, NULL), ERD_OK);
    return v;
}

static void check_border(const erd_image *img, const erd_generate_options *o, const char *what)
{
    erd_mesh *m = NULL;
    erd_error err;
    uint32_t w = erd_image_width(img), h = erd_image_height(img), n, v, c[4] = {0, 0, 0, 0};
    int l;
    ck_assert_msg(erd_generate(img, o, &m, &err) == ERD_OK, "%s: %s", what, err.message);
    n = erd_mesh_vertex_count(m);
    for (v = 0; v < n; v++) {
        int32_t x, y;
        erd_mesh_vertex(m, v, &x, &y);
        c[0] += y == 0;
        c[1] += (uint32_t)y == h - 1;
        c[2] += x == 0;
        c[3] += (uint32_t)x == w - 1;
    }
    for (l = 0; l < 4; l++) {
        double lim = 3.0 * n / (double)(l < 2 ? h : w);
        if (lim < 8.0)
            lim = 8.0;
        ck_assert_msg(c[l] <= lim || edge_along(img, l),
                      "%s, method %d, points %u, selection %d: border line %d holds %u > %g",
                      what, (int)o->method, n, (int)selection(o), l, c[l], lim);
    }
    erd_mesh_destroy(m);
}

/* Every method and point selection, small N and densities. */
static void border_sweep(const erd_image *img, const char *what, int quick)
{
    static const uint32_t ns[] = {4, 9, 30, 100, 200, 500};
    static const double dens[] = {0.005, 0.02};
    erd_generate_options o;
    int meth, ps, codec;
    size_t k;
    for (codec = 0; codec < 2; codec++)
        for (meth = ERD_METHOD_JOINT; meth <= ERD_METHOD_ED; meth++)
            for (ps = 0; ps <= 2; ps++) {
                if ((codec && meth != ERD_METHOD_JOINT) || (meth == ERD_METHOD_ED && ps > 0) ||
                    (quick && ps == 1 && meth != ERD_METHOD_JOINT))
                    continue;
                for (k = 0; k < sizeof ns / sizeof ns[0] + sizeof dens / sizeof dens[0]; k++) {
                    if (codec)
                        erd_generate_options_init_codec(&o);
                    else
                        erd_generate_options_init(&o);
                    o.method = (erd_generate_method)meth;
                    if (ps > 0 || !codec)
                        tu_set_option(&o, "point_selection", ps);
                    if (k < sizeof ns / sizeof ns[0])
                        o.points = ns[k];
                    else
                        o.density = dens[k - sizeof ns / sizeof ns[0]];
                    if (o.points > erd_image_width(img) * erd_image_height(img))
                        continue;
                    check_border(img, &o, what);
                }
            }
}

/* Texture right up to the border, a shaded background, no edge along it. */
static erd_image *textured(uint32_t w, uint32_t h)
{
    erd_image *img = make_image(w, h);
    uint16_t *d = erd_image_data(img);
    uint64_t s = 99;
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double v = 90.0 + 0.4 * x + 30.0 * sin(0.5 * x) * cos(0.45 * y) +
                       (double)tu_rand_below(&s, 31) - 15.0;
            if ((x - 0.5 * w) * (x - 0.5 * w) + (y - 0.5 * h) * (y - 0.5 * h) < 0.04 * w * h)
                v += 60.0;
            d[y * w + x] = (uint16_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    return img;
}

START_TEST(border_lines_keep_their_cap_synthetic)
{
    erd_image *img = textured(160, 120);
    border_sweep(img, "textured 160x120", 0);
    erd_image_destroy(img);
    img = random_image(90, 70, 5);
    border_sweep(img, "step 90x70", 0);
    erd_image_destroy(img);
}
END_TEST

START_TEST(border_lines_keep_their_cap_committed)
{
    const char *root = getenv("ERD_SOURCE_ROOT");
    char path[2048];
    erd_image *img = NULL;
    erd_read_options ro;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    ck_assert_ptr_nonnull(root);
    snprintf(path, sizeof path, "%s/tests/data/camera.png", root);
    ck_assert_status(erd_image_read_file(path, &ro, &img, NULL), ERD_OK);
    border_sweep(img, "tests/data/camera.png", 1);
    erd_image_destroy(img);
}
END_TEST

START_TEST(border_lines_keep_their_cap_shared)
{
    static const char *const names[] = {"lena", "peppers", "bull", "camera"};
    const char *dir = tu_shared_images();
    char path[2048];
    size_t i;
    erd_image *img = NULL;
    erd_read_options ro;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        erd_generate_options o;
        static const double dens[] = {0.00125, 0.005, 0.01, 0.03};
        size_t k;
        snprintf(path, sizeof path, "%s/%s.png", dir, names[i]);
        img = NULL;
        if (erd_image_read_file(path, &ro, &img, NULL) != ERD_OK)
            continue;
        for (k = 0; k < sizeof dens / sizeof dens[0]; k++) {
            erd_generate_options_init(&o);
            o.density = dens[k];
            check_border(img, &o, names[i]);
            tu_set_option(&o, "point_selection", 1);
            check_border(img, &o, names[i]);
        }
        erd_image_destroy(img);
    }
}
END_TEST

/* ----------------------------------------- constant, ramp, two levels */

static uint64_t se_of(const erd_image *img, uint32_t n, int ps, erd_mesh **keep)
{
    erd_generate_options o;
    erd_mesh *m = NULL;
    erd_error err;
    uint64_t se = 0;
    erd_generate_options_init(&o);
    o.points = n;
    tu_set_option(&o, "point_selection", ps);
    ck_assert_msg(erd_generate(img, &o, &m, &err) == ERD_OK, "%s", err.message);
    ck_assert_uint_eq(erd_mesh_vertex_count(m), n);
    ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
    if (keep != NULL)
        *keep = m;
    else
        erd_mesh_destroy(m);
    return se;
}

START_TEST(constant_and_ramp_are_exact)
{
    static const uint32_t ns[] = {4, 5, 12, 60, 300};
    erd_image *c = make_image(64, 48), *r = make_image(64, 48);
    uint16_t *dc = erd_image_data(c), *dr = erd_image_data(r);
    uint32_t x, y;
    size_t k;
    int ps;
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++) {
            dc[y * 64 + x] = 100;
            dr[y * 64 + x] = (uint16_t)(10 + x + 2 * y); /* integer corner values */
        }
    for (ps = 1; ps <= 2; ps++)
        for (k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            ck_assert_msg(se_of(c, ns[k], ps, NULL) == 0, "constant, N %u", ns[k]);
            ck_assert_msg(se_of(r, ns[k], ps, NULL) == 0, "ramp, N %u", ns[k]);
        }
    erd_image_destroy(c);
    erd_image_destroy(r);
}
END_TEST

/* Two flat halves split by a vertical step: exact with a few vertices, and
 * in an image half flat, half textured, the flat half gets no points away
 * from the texture beyond what N forces. */
START_TEST(flat_regions_get_no_points)
{
    erd_image *img = make_image(96, 64), *half = make_image(128, 96);
    uint16_t *d = erd_image_data(img), *dh = erd_image_data(half);
    uint64_t s = 7;
    uint32_t x, y, v, inside = 0;
    erd_mesh *m = NULL;
    for (y = 0; y < 64; y++)
        for (x = 0; x < 96; x++)
            d[y * 96 + x] = x < 40 ? 50 : 200;
    ck_assert_uint_eq(se_of(img, 24, 0, NULL), 0);
    ck_assert_uint_eq(se_of(img, 60, 0, NULL), 0);
    for (y = 0; y < 96; y++)
        for (x = 0; x < 128; x++)
            dh[y * 128 + x] = x < 64 ? 120
                                     : (uint16_t)(90 + 40 * sin(0.4 * x) * cos(0.3 * y) +
                                                  tu_rand_below(&s, 21));
    (void)se_of(half, 300, 0, &m);
    for (v = 0; v < erd_mesh_vertex_count(m); v++) {
        int32_t px, py;
        erd_mesh_vertex(m, v, &px, &py);
        /* the flat half, 3 pixels from the texture and off the border */
        inside += px < 61 && px > 0 && py > 0 && py < 95;
    }
    ck_assert_msg(inside <= 2, "%u of 300 points inside the flat half", inside);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
    erd_image_destroy(half);
}
END_TEST

/* --------------------------------------------- more N, no worse mesh */

/* PSNR does not drop when N doubles, from 125 to 8000, on the named
 * images of `dir`. */
static void psnr_grows_in(const char *dir, const char *const *names, size_t count)
{
    char path[2048];
    size_t i;
    for (i = 0; i < count; i++) {
        erd_image *img = NULL;
        erd_read_options ro;
        double prev = 0.0;
        uint32_t n;
        erd_read_options_init(&ro);
        ro.flags = ERD_READ_TO_GREY;
        snprintf(path, sizeof path, "%s/%s.png", dir, names[i]);
        ck_assert_msg(erd_image_read_file(path, &ro, &img, NULL) == ERD_OK, "cannot read %s",
                      path);
        for (n = 125; n <= 8000; n *= 2) {
            erd_generate_options o;
            erd_mesh *m = NULL;
            double p;
            erd_generate_options_init(&o);
            o.points = n;
            ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
            ck_assert_status(erd_mesh_psnr(m, img, &p), ERD_OK);
            ck_assert_msg(p >= prev, "%s: N %u gives %.3f dB, N %u gave %.3f", names[i], n, p,
                          n / 2, prev);
            prev = p;
            erd_mesh_destroy(m);
        }
        erd_image_destroy(img);
    }
}

START_TEST(psnr_grows_with_n_committed)
{
    static const char *const names[] = {"camera"};
    char dir[1024];
    ck_assert_ptr_nonnull(tu_source_file("tests/data", dir, sizeof dir));
    psnr_grows_in(dir, names, 1);
}
END_TEST

START_TEST(psnr_grows_with_n_shared)
{
    static const char *const names[] = {"boat", "man"};
    psnr_grows_in(tu_shared_images(), names, 2);
}
END_TEST

/* The codec's choice and greedy insertion for the paper's methods: exact
 * N, the same mesh twice. */
START_TEST(new_selections_are_exact_and_deterministic)
{
    erd_image *img = random_image(120, 90, 11);
    int pass;
    for (pass = 0; pass < 3; pass++) {
        erd_generate_options o;
        erd_mesh *a = NULL, *b = NULL;
        erd_buffer ba, bb;
        if (pass == 0)
            erd_generate_options_init_codec(&o);
        else
            erd_generate_options_init(&o);
        o.points = 333;
        if (pass == 1) {
            o.method = ERD_METHOD_PAPER;
            tu_set_option(&o, "point_selection", 2);
        }
        if (pass == 2)
            tu_set_option(&o, "greedy_edge_dist", 1.5); /* the polyline pieces */
        ck_assert_status(erd_generate(img, &o, &a, NULL), ERD_OK);
        ck_assert_status(erd_generate(img, &o, &b, NULL), ERD_OK);
        ck_assert_uint_eq(erd_mesh_vertex_count(a), 333);
        ck_assert_status(erd_buffer_init(&ba, NULL), ERD_OK);
        ck_assert_status(erd_buffer_init(&bb, NULL), ERD_OK);
        ck_assert_status(erd_encode(a, NULL, &ba, NULL), ERD_OK);
        ck_assert_status(erd_encode(b, NULL, &bb, NULL), ERD_OK);
        ck_assert_msg(ba.size == bb.size && memcmp(ba.data, bb.data, ba.size) == 0,
                      "pass %d: two runs differ", pass);
        erd_buffer_free(&ba);
        erd_buffer_free(&bb);
        erd_mesh_destroy(a);
        erd_mesh_destroy(b);
    }
    erd_image_destroy(img);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("points");
    TCase *tc = tcase_create("points"), *images;
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, local_updates_match_a_full_refit);
    tcase_add_test(tc, constant_and_ramp_are_exact);
    tcase_add_test(tc, flat_regions_get_no_points);
    tcase_add_test(tc, new_selections_are_exact_and_deterministic);
    tcase_add_test(tc, border_lines_keep_their_cap_synthetic);
    tcase_add_test(tc, border_lines_keep_their_cap_committed);
    tcase_add_test(tc, psnr_grows_with_n_committed);
    suite_add_tcase(s, tc);
    images = tu_images_case(s);
    tu_add_image_test(images, border_lines_keep_their_cap_shared);
    tu_add_image_test(images, psnr_grows_with_n_shared);
    return tu_run_suite(s);
}
