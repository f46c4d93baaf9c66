/* erd_generate(): exact size, determinism, PSLG validity, bit depths, tiny
 * and constant images, bad options, and a PSNR floor on the sample image. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "generate/decimate.h"
#include "generate/generate_impl.h"


/* The value of tuning option `name` in o. */
static double get_opt(const erd_generate_options *o, const char *name)
{
    double v = -1.0;
    ck_assert_status(erd_generate_options_get(o, name, &v, NULL), ERD_OK);
    return v;
}

/* Setting tuning option `name` to v is refused, with a message naming it. */
static void bad_opt(erd_generate_options *o, const char *name, double v)
{
    erd_error err;
    uint32_t before = o->tuning_count;
    err.message[0] = '\0';
    ck_assert_msg(erd_generate_options_set_number(o, name, v, &err) == ERD_E_INVALID_ARG,
                  "%s = %g was accepted", name, v);
    ck_assert_msg(strstr(err.message, name) != NULL, "message: %s", err.message);
    ck_assert_uint_eq(o->tuning_count, before);
}

static erd_image *make_image(uint32_t w, uint32_t h, uint32_t bits)
{
    erd_image *img = NULL;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    return img;
}

/* Piecewise smooth: a bright disc and a dark bar on a shaded background. */
static erd_image *synthetic(uint32_t w, uint32_t h, uint32_t bits)
{
    erd_image *img = make_image(w, h, bits);
    uint16_t *d = erd_image_data(img);
    double peak = (double)((1u << bits) - 1u);
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double dx = x - 0.4 * w, dy = y - 0.5 * h, v = 0.25 + 0.2 * x / w;
            if (dx * dx + dy * dy < 0.05 * w * h)
                v += 0.45;
            if (x > 0.7 * w && x < 0.8 * w && y > 0.1 * h)
                v -= 0.2;
            v += 0.05 * sin(0.2 * x) * cos(0.13 * y);
            d[y * w + x] = (uint16_t)(v * peak + 0.5);
        }
    return img;
}

static erd_image *load(const char *path)
{
    erd_image *img = NULL;
    erd_error err;
    erd_status st = erd_image_read_file(path, NULL, &img, &err);
    ck_assert_msg(st == ERD_OK, "%s: %s", path, erd_status_name(st));
    return img;
}

/* erd_generate with the defaults but method, size and point selection. */
static erd_mesh *generate_ps(const erd_image *img, erd_generate_method m, double density,
                             uint32_t points, int point_selection)
{
    erd_generate_options o;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_status st;
    erd_generate_options_init(&o);
    tu_set_option(&o, "point_selection", point_selection);
    o.method = m;
    o.density = density;
    o.points = points;
    err.message[0] = '\0';
    st = erd_generate(img, &o, &mesh, &err);
    ck_assert_msg(st == ERD_OK, "generate (method %d, density %g, points %u): %s: %s", (int)m,
                  density, points, erd_status_name(st), err.message);
    return mesh;
}

static erd_mesh *generate(const erd_image *img, erd_generate_method m, double density, uint32_t points)
{
    return generate_ps(img, m, density, points, 0);
}

START_TEST(generate_hits_exact_size)
{
    static const double dens[] = {0.000625, 0.0025, 0.01, 0.02, 0.05};
    erd_image *img = synthetic(200, 150, 8);
    size_t k;
    erd_generate_method m;
    for (k = 0; k < sizeof dens / sizeof dens[0]; k++)
        for (m = ERD_METHOD_JOINT; m <= ERD_METHOD_ED; m++) {
            erd_mesh *mesh = generate(img, m, dens[k], 0);
            uint32_t n = (uint32_t)floor(dens[k] * 200 * 150 + 0.5);
            if (n < 4)
                n = 4;
            ck_assert_msg(erd_mesh_vertex_count(mesh) == n, "method %d density %g: %u != %u",
                          (int)m, dens[k], erd_mesh_vertex_count(mesh), n);
            if (m == ERD_METHOD_ED)
                ck_assert_uint_eq(erd_mesh_constrained_edge_count(mesh), 0);
            erd_mesh_destroy(mesh);
        }
    {
        erd_mesh *mesh = generate(img, ERD_METHOD_JOINT, 0.5, 777);
        ck_assert_uint_eq(erd_mesh_vertex_count(mesh), 777);
        erd_mesh_destroy(mesh);
    }
    erd_image_destroy(img);
}
END_TEST

static int same_mesh(const erd_mesh *a, const erd_mesh *b)
{
    uint32_t i, nv = erd_mesh_vertex_count(a), nt = erd_mesh_triangle_count(a);
    uint32_t k = erd_mesh_wedge_count(a);
    if (nv != erd_mesh_vertex_count(b) || nt != erd_mesh_triangle_count(b) ||
        k != erd_mesh_wedge_count(b))
        return 0;
    for (i = 0; i < nv; i++) {
        int32_t x0, y0, x1, y1;
        erd_mesh_vertex(a, i, &x0, &y0);
        erd_mesh_vertex(b, i, &x1, &y1);
        if (x0 != x1 || y0 != y1)
            return 0;
    }
    for (i = 0; i < nt; i++) {
        uint32_t va[3], vb[3];
        uint8_t ca, cb;
        erd_mesh_triangle(a, i, va, &ca);
        erd_mesh_triangle(b, i, vb, &cb);
        if (memcmp(va, vb, sizeof va) != 0 || ca != cb)
            return 0;
    }
    return memcmp(erd_mesh_wedge_values(a), erd_mesh_wedge_values(b), k * sizeof(uint16_t)) == 0;
}

START_TEST(generate_is_deterministic)
{
    erd_image *img = synthetic(160, 120, 8);
    erd_generate_method m;
    for (m = ERD_METHOD_JOINT; m <= ERD_METHOD_ED; m++) {
        erd_mesh *a = generate(img, m, 0.02, 0), *b = generate(img, m, 0.02, 0);
        ck_assert_msg(same_mesh(a, b), "method %d: two runs differ", (int)m);
        erd_mesh_destroy(a);
        erd_mesh_destroy(b);
    }
    erd_image_destroy(img);
}
END_TEST

/* With the same point selection (error diffusion, the paper's methods'
 * own) the methods share points and triangulation and differ in values
 * only; and the joint fit is never worse than the others on the same mesh. */
START_TEST(methods_share_the_mesh_and_joint_is_best)
{
    erd_image *img = synthetic(160, 120, 8);
    erd_mesh *j = generate_ps(img, ERD_METHOD_JOINT, 0.03, 0, 1);
    erd_mesh *p = generate_ps(img, ERD_METHOD_PAPER, 0.03, 0, 1);
    erd_mesh *e = generate_ps(img, ERD_METHOD_ERDED, 0.03, 0, 1);
    uint64_t sj, sp, se;
    ck_assert_uint_eq(erd_mesh_triangle_count(j), erd_mesh_triangle_count(p));
    ck_assert_uint_eq(erd_mesh_wedge_count(j), erd_mesh_wedge_count(e));
    ck_assert_uint_gt(erd_mesh_constrained_edge_count(j), 0);
    ck_assert_status(erd_mesh_squared_error(j, img, &sj), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(p, img, &sp), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(e, img, &se), ERD_OK);
    ck_assert_msg(sj <= sp && sj <= se, "SE joint %llu, paper %llu, erded %llu",
                  (unsigned long long)sj, (unsigned long long)sp, (unsigned long long)se);
    erd_mesh_destroy(j);
    erd_mesh_destroy(p);
    erd_mesh_destroy(e);
    erd_image_destroy(img);
}
END_TEST

static int proper_cross(const int32_t *a, const int32_t *b, const int32_t *c, const int32_t *d)
{
    int64_t d1 = (int64_t)(b[0] - a[0]) * (c[1] - a[1]) - (int64_t)(b[1] - a[1]) * (c[0] - a[0]);
    int64_t d2 = (int64_t)(b[0] - a[0]) * (d[1] - a[1]) - (int64_t)(b[1] - a[1]) * (d[0] - a[0]);
    int64_t d3 = (int64_t)(d[0] - c[0]) * (a[1] - c[1]) - (int64_t)(d[1] - c[1]) * (a[0] - c[0]);
    int64_t d4 = (int64_t)(d[0] - c[0]) * (b[1] - c[1]) - (int64_t)(d[1] - c[1]) * (b[0] - c[0]);
    return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/* The generator's PSLG on the named images of `dir`: valid, within budget,
 * and a triangulation accepts it. */
static void check_pslgs(const char *dir, const char *const *names, size_t count)
{
    erd_allocator a;
    size_t k;
    int seen = 0;
    erdp_allocator_resolve(NULL, &a);
    for (k = 0; k < count; k++) {
        char path[1024];
        erd_image *img;
        erd_generate_options o;
        erdp_edge_params ep;
        erdp_gen_config cfg;
        erdp_pslg g;
        erd_mesh *mesh = NULL;
        erd_error err;
        uint32_t i, j, w, h, budget;
        FILE *f;
        snprintf(path, sizeof path, "%s/%s.png", dir, names[k]);
        f = fopen(path, "rb");
        if (f == NULL)
            continue;
        fclose(f);
        seen++;
        img = load(path);
        w = erd_image_width(img);
        h = erd_image_height(img);
        erd_generate_options_init(&o);
        ck_assert_status(erdp_gen_config_resolve(&o, &cfg, NULL), ERD_OK);
        erdp_generate_edge_params(&cfg, erd_image_bits(img), &ep);
        budget = (uint32_t)(0.01 * w * h * cfg.edge_budget);
        memset(&g, 0, sizeof g);
        ck_assert_status(erdp_extract_pslg(img, &ep, budget, &a, &g), ERD_OK);
        ck_assert_msg(g.npoints <= budget, "%s: %u points over budget %u", names[k], g.npoints,
                      budget);
        ck_assert_msg(g.nsegs > 0, "%s: no polylines", names[k]);
        for (i = 0; i < g.npoints; i++) {
            ck_assert_msg(g.xy[2 * i] >= 0 && g.xy[2 * i] < (int32_t)w && g.xy[2 * i + 1] >= 0 &&
                              g.xy[2 * i + 1] < (int32_t)h,
                          "%s: point %u outside", names[k], i);
        }
        for (i = 0; i < g.nsegs; i++) {
            uint32_t s0 = g.segs[2 * i], s1 = g.segs[2 * i + 1];
            ck_assert_msg(s0 < g.npoints && s1 < g.npoints && s0 != s1, "%s: bad segment %u",
                          names[k], i);
            for (j = 0; j < i; j++) {
                uint32_t t0 = g.segs[2 * j], t1 = g.segs[2 * j + 1];
                ck_assert_msg(!((s0 == t0 && s1 == t1) || (s0 == t1 && s1 == t0)),
                              "%s: segment %u repeats %u", names[k], i, j);
                ck_assert_msg(!proper_cross(g.xy + 2 * s0, g.xy + 2 * s1, g.xy + 2 * t0,
                                            g.xy + 2 * t1),
                              "%s: segments %u and %u cross", names[k], i, j);
            }
        }
        err.message[0] = '\0';
        ck_assert_msg(tu_mesh_create(w, h, erd_image_bits(img), g.npoints, g.xy, g.nsegs, g.segs,
                                      NULL, &mesh, &err) == ERD_OK,
                      "%s: mesh rejects the PSLG: %s", names[k], err.message);
        erd_mesh_destroy(mesh);
        erdp_pslg_free(&g, &a);
        erd_image_destroy(img);
    }
    ck_assert_int_gt(seen, 0);
}

/* The tuning options: listed with unique names, each default valid under
 * both presets, settable by text and by number, readable back; numbers
 * parse in the C locale's syntax, exactly for short decimals. */
START_TEST(tuning_options_are_listed_and_round_trip)
{
    uint32_t i, j, n = erd_generate_option_count();
    erd_generate_options o;
    erd_option_info info, old;
    double v;
    ck_assert_uint_ge(n, 17);
    erd_generate_options_init(&o);
    for (i = 0; i < n; i++) {
        erd_option_info other;
        info.size = sizeof info;
        ck_assert_status(erd_generate_option_info(i, &info), ERD_OK);
        ck_assert(info.name != NULL && info.description != NULL && info.constraint != NULL);
        for (j = 0; j < i; j++) {
            other.size = sizeof other;
            ck_assert_status(erd_generate_option_info(j, &other), ERD_OK);
            ck_assert_str_ne(info.name, other.name);
        }
        ck_assert(get_opt(&o, info.name) == info.default_mesh);
        tu_set_option(&o, info.name, info.default_mesh);  /* every default is valid */
        tu_set_option(&o, info.name, info.default_codec);
        ck_assert(get_opt(&o, info.name) == info.default_codec);
    }
    ck_assert_uint_eq(o.tuning_count, n);
    info.size = sizeof info;
    ck_assert_status(erd_generate_option_info(n, &info), ERD_E_INVALID_ARG);
    old.size = sizeof(size_t) + sizeof(const char *); /* an older, shorter layout */
    ck_assert_status(erd_generate_option_info(0, &old), ERD_E_INVALID_ARG);
    /* text: decimals, exponents, booleans by name; replaced, not added */
    erd_generate_options_init(&o);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", "0.06", NULL), ERD_OK);
    ck_assert(get_opt(&o, "edge_high") == 0.06);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", "6e-2", NULL), ERD_OK);
    ck_assert(get_opt(&o, "edge_high") == 0.06);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", ".125", NULL), ERD_OK);
    ck_assert(get_opt(&o, "edge_high") == 0.125);
    ck_assert_uint_eq(o.tuning_count, 1);
    ck_assert_status(erd_generate_options_set(&o, "joint_all_free", "false", NULL), ERD_OK);
    ck_assert(get_opt(&o, "joint_all_free") == 0.0);
    for (i = 0; i < 6; i++) {
        static const char *const bad[] = {"", "1.", "1e", "0x10", "1 ", "inf"};
        ck_assert_msg(erd_generate_options_set(&o, "edge_high", bad[i], NULL) ==
                          ERD_E_INVALID_ARG || strcmp(bad[i], "1.") == 0,
                      "'%s' accepted", bad[i]);
    }
    ck_assert(erdp_parse_number("1.", &v) == 0 && v == 1.0);
    ck_assert(erdp_parse_number("-2.5e3", &v) == 0 && v == -2500.0);
    ck_assert(erdp_parse_number("0.1", &v) == 0 && v == 0.1);
    ck_assert(erdp_parse_number("123456789012345678901234", &v) == 0 &&
              fabs(v / 1.23456789012345678901234e23 - 1.0) < 1e-15);
    ck_assert(erdp_parse_number("1e999", &v) != 0);
    ck_assert(erdp_parse_number("-", &v) != 0);
    /* not initialised */
    memset(&o, 0, sizeof o);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", "0.1", NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erd_generate_options_get(&o, "edge_high", &v, NULL), ERD_E_INVALID_ARG);
}
END_TEST

START_TEST(pslg_is_valid_on_committed_images)
{
    static const char *const names[] = {"camera"};
    char dir[1024];
    ck_assert_ptr_nonnull(tu_source_file("tests/data", dir, sizeof dir));
    check_pslgs(dir, names, 1);
}
END_TEST

START_TEST(pslg_is_valid_on_shared_images)
{
    static const char *const names[] = {"lena", "peppers", "bull", "cthead12", "wheel256",
                                        "camera", "boat", "barbara", "man", "mandrill"};
    check_pslgs(tu_shared_images(), names, sizeof names / sizeof names[0]);
}
END_TEST

/* 12-bit input keeps its depth, so the PSNR peak is 4095. */
START_TEST(twelve_bit_uses_peak_4095)
{
    const char *dir = tu_shared_images();
    erd_image *img;
    erd_mesh *mesh;
    uint64_t se;
    double psnr, expect;
    char path[1024];
    FILE *f = NULL;
    if (dir != NULL) {
        snprintf(path, sizeof path, "%s/cthead12.png", dir);
        f = fopen(path, "rb");
    }
    if (f != NULL) {
        fclose(f);
        img = load(path);
    } else {
        img = synthetic(128, 128, 12);
    }
    ck_assert_uint_eq(erd_image_bits(img), 12);
    mesh = generate(img, ERD_METHOD_JOINT, 0.005, 0);
    ck_assert_uint_eq(erd_mesh_bits(mesh), 12);
    ck_assert_uint_gt(erd_mesh_constrained_edge_count(mesh), 0);
    ck_assert_status(erd_mesh_squared_error(mesh, img, &se), ERD_OK);
    ck_assert_status(erd_mesh_psnr(mesh, img, &psnr), ERD_OK);
    expect = 10.0 * log10(4095.0 * 4095.0 * erd_image_width(img) * erd_image_height(img) /
                          (double)se);
    ck_assert_msg(fabs(psnr - expect) < 1e-9, "psnr %g, with peak 4095 %g", psnr, expect);
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
}
END_TEST

START_TEST(tiny_and_constant_images)
{
    static const uint32_t sizes[][2] = {{1, 1}, {2, 2}, {3, 500}, {500, 3}, {1, 40}, {7, 1}};
    size_t k;
    erd_generate_method m;
    for (k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        uint32_t w = sizes[k][0], h = sizes[k][1];
        erd_image *img = make_image(w, h, 8);
        uint16_t *d = erd_image_data(img);
        uint32_t i;
        uint64_t seed = k + 1;
        for (i = 0; i < w * h; i++)
            d[i] = (uint16_t)tu_rand_below(&seed, 256);
        for (m = ERD_METHOD_JOINT; m <= ERD_METHOD_ED; m++) {
            erd_mesh *mesh = generate(img, m, 0.02, 0);
            uint32_t nc = (w == 1 && h == 1) ? 1 : (w == 1 || h == 1) ? 2 : 4;
            uint32_t n = (uint32_t)floor(0.02 * w * h + 0.5);
            ck_assert_uint_eq(erd_mesh_vertex_count(mesh), n < nc ? nc : n);
            erd_mesh_destroy(mesh);
            if (m != ERD_METHOD_JOINT && m != ERD_METHOD_ED)
                continue; /* the line search and face means need not interpolate */
            mesh = generate(img, m, 0.02, w * h); /* every pixel a vertex: exact */
            {
                uint64_t se = 1;
                ck_assert_status(erd_mesh_squared_error(mesh, img, &se), ERD_OK);
                ck_assert_msg(se == 0, "%ux%u method %d, all pixels: SE %llu", w, h, (int)m,
                              (unsigned long long)se);
            }
            erd_mesh_destroy(mesh);
        }
        erd_image_destroy(img);
    }
    /* constant images: any method models them exactly */
    {
        erd_image *img = make_image(64, 48, 8);
        uint16_t *d = erd_image_data(img);
        uint32_t i;
        for (i = 0; i < 64 * 48; i++)
            d[i] = 77;
        for (m = ERD_METHOD_JOINT; m <= ERD_METHOD_ED; m++) {
            erd_mesh *mesh = generate(img, m, 0.01, 0);
            uint64_t se = 1;
            ck_assert_uint_eq(erd_mesh_vertex_count(mesh), 31);
            ck_assert_status(erd_mesh_squared_error(mesh, img, &se), ERD_OK);
            ck_assert_uint_eq(se, 0);
            erd_mesh_destroy(mesh);
        }
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(invalid_options_and_images)
{
    erd_image *img = synthetic(40, 30, 8), *rgb = NULL;
    erd_generate_options o;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_generate_options_init(&o);
    ck_assert_status(erd_generate(NULL, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_status(erd_generate(img, &o, NULL, &err), ERD_E_INVALID_ARG);
    o.density = 0.0;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "density") != NULL, "message: %s", err.message);
    o.density = 1.5;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    erd_generate_options_init(&o);
    o.points = 40 * 30 + 1;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    o.points = 3;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    erd_generate_options_init(&o);
    o.method = (erd_generate_method)9;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "method") != NULL, "message: %s", err.message);
    erd_generate_options_init(&o);
    bad_opt(&o, "mmsodd_taps", 4);
    bad_opt(&o, "edge_sigma", -1.0);
    bad_opt(&o, "edge_density_scale", 2.0);
    bad_opt(&o, "ed_refine_passes", 9);
    bad_opt(&o, "ed_refine_passes", 1.5);
    bad_opt(&o, "ed_refine_weight", -0.5);
    bad_opt(&o, "ed_refine_radius", 65);
    bad_opt(&o, "ed_refine_oversample", 4.5);
    bad_opt(&o, "ed_refine_oversample", -0.1);
    bad_opt(&o, "ed_refine_oversample", NAN);
    bad_opt(&o, "joint_all_free", 2);
    ck_assert_status(erd_generate_options_set(&o, "no_such_option", "1", &err),
                     ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "no_such_option") != NULL, "message: %s", err.message);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", "0,06", &err), ERD_E_INVALID_ARG);
    ck_assert_status(erd_generate_options_set(&o, "edge_high", "", &err), ERD_E_INVALID_ARG);
    ck_assert_uint_eq(o.tuning_count, 0);
    erd_generate_options_init(&o);
    o.value_step = 257; /* the image has 8 bits */
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "value_step") != NULL, "message: %s", err.message);
    /* damaged private data is refused, not used */
    erd_generate_options_init(&o);
    tu_set_option(&o, "edge_high", 0.1);
    o.tuning[0].key = 1000;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    erd_generate_options_init(&o);
    tu_set_option(&o, "edge_high", 0.1);
    o.tuning[0].value = 7.0;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "edge_high") != NULL, "message: %s", err.message);
    erd_generate_options_init(&o);
    o.preset = (erd_generate_preset)7;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    erd_generate_options_init(&o);
    o.size = 4;
    ck_assert_status(erd_generate(img, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(mesh);
    /* colour is modelled (test_colour.c); bad options still fail first */
    ck_assert_status(erd_image_create(8, 8, 3, 8, NULL, &rgb), ERD_OK);
    o.size = 4;
    ck_assert_status(erd_generate(rgb, &o, &mesh, &err), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(mesh);
    ck_assert_status(erd_generate(rgb, NULL, &mesh, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(mesh), 3);
    erd_mesh_destroy(mesh);
    mesh = NULL;
    /* NULL options: the defaults */
    ck_assert_status(erd_generate(img, NULL, &mesh, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_vertex_count(mesh), 24); /* round(0.02 * 1200) */
    erd_mesh_destroy(mesh);
    erd_image_destroy(rgb);
    erd_image_destroy(img);
}
END_TEST

/* decimate.h: a planar image with one narrow bump, sampled on a coarse
 * lattice plus one point on the bump, listed last (so the tie rule, which
 * drops later points first, would drop it if it did not matter). */
#define DEC_W 64u
#define DEC_BUMP_X 37
#define DEC_BUMP_Y 29
static erd_image *bump_image(int with_bump)
{
    erd_image *img = make_image(DEC_W, DEC_W, 8);
    uint16_t *d = erd_image_data(img);
    uint32_t x, y;
    for (y = 0; y < DEC_W; y++)
        for (x = 0; x < DEC_W; x++) {
            double dx = (double)x - DEC_BUMP_X, dy = (double)y - DEC_BUMP_Y;
            double r = sqrt(dx * dx + dy * dy), v = 20.0 + x + 2.0 * y;
            if (with_bump && r < 3.0)
                v += 60.0 * (1.0 - r / 3.0);
            d[y * DEC_W + x] = (uint16_t)v;
        }
    return img;
}

/* corners, an 8 x 8 lattice at 4 + 8i, then the bump point: 69 points */
static uint32_t bump_points(int32_t *xy)
{
    uint32_t n = 0, i, j;
    const int32_t c[8] = {0, 0, DEC_W - 1, 0, DEC_W - 1, DEC_W - 1, 0, DEC_W - 1};
    for (i = 0; i < 8; i++)
        xy[n++] = c[i];
    for (j = 0; j < 8; j++)
        for (i = 0; i < 8; i++) {
            xy[n++] = (int32_t)(4 + 8 * i);
            xy[n++] = (int32_t)(4 + 8 * j);
        }
    xy[n++] = DEC_BUMP_X;
    xy[n++] = DEC_BUMP_Y;
    return n / 2;
}

static erd_mesh *fitted_mesh(const erd_image *img, const int32_t *xy, uint32_t n,
                             uint32_t nsegs, const uint32_t *segs)
{
    erd_mesh *m = NULL;
    erd_fit_options fo;
    ck_assert_status(tu_mesh_create(DEC_W, DEC_W, 8, n, xy, nsegs, segs, NULL, &m, NULL), ERD_OK);
    erd_fit_options_init(&fo);
    fo.method = ERD_WEDGES_JOINT_LS;
    ck_assert_status(erd_mesh_fit(m, img, &fo), ERD_OK);
    return m;
}

/* out must be xy without `k` points, in order, the first `nfixed` kept */
static void check_subsequence(const int32_t *xy, uint32_t n, const int32_t *out, uint32_t k,
                              uint32_t nfixed)
{
    uint32_t i, o = 0;
    for (i = 0; i < n && o < n - k; i++)
        if (xy[2 * i] == out[2 * o] && xy[2 * i + 1] == out[2 * o + 1])
            o++;
        else
            ck_assert_msg(i >= nfixed, "fixed point %u (%d, %d) was dropped", i, xy[2 * i],
                          xy[2 * i + 1]);
    ck_assert_msg(o == n - k, "output is not the input without %u points (matched %u of %u)", k,
                  o, n - k);
}

/* Rounds of erdp_decimate_points, each on the fitted mesh of what the round
 * before kept, until k points are gone (as the generator does); returns the
 * rounds. out must hold 2*n coordinates. */
static uint32_t decimate_rounds(const erd_image *img, const int32_t *xy, uint32_t n,
                                uint32_t nfixed, uint32_t k, uint32_t nsegs,
                                const uint32_t *segs, int32_t *out)
{
    erd_allocator al;
    int32_t *cur = malloc((size_t)n * 2 * sizeof *cur);
    uint32_t rounds = 0;
    ck_assert_ptr_nonnull(cur);
    ck_assert_status(erdp_allocator_resolve(NULL, &al), ERD_OK);
    memcpy(cur, xy, (size_t)n * 2 * sizeof *cur);
    while (k > 0) {
        erd_mesh *m = fitted_mesh(img, cur, n, nsegs, segs);
        uint32_t removed = 0;
        ck_assert_status(erdp_decimate_points(m, cur, n, nfixed, k, &al, out, &removed), ERD_OK);
        ck_assert_msg(removed > 0 && removed <= k, "round %u removed %u of %u", rounds, removed,
                      k);
        erd_mesh_destroy(m);
        n -= removed;
        k -= removed;
        memcpy(cur, out, (size_t)n * 2 * sizeof *cur);
        rounds++;
        ck_assert_uint_lt(rounds, 64);
    }
    free(cur);
    return rounds;
}

START_TEST(decimation_keeps_the_points_where_the_surface_bends)
{
    erd_allocator al;
    erd_image *img = bump_image(1), *flat = bump_image(0);
    int32_t xy[2 * 69], out[2 * 69], out2[2 * 69];
    uint32_t n = bump_points(xy), i, found = 0, removed = 0;
    erd_mesh *m;
    ck_assert_uint_eq(n, 69);
    ck_assert_status(erdp_allocator_resolve(NULL, &al), ERD_OK);
    decimate_rounds(img, xy, n, 4, 20, 0, NULL, out);
    check_subsequence(xy, n, out, 20, 4);
    for (i = 0; i < n - 20; i++)
        found += out[2 * i] == DEC_BUMP_X && out[2 * i + 1] == DEC_BUMP_Y;
    ck_assert_msg(found == 1, "the point on the bump was dropped");
    /* deterministic */
    decimate_rounds(img, xy, n, 4, 20, 0, NULL, out2);
    ck_assert_mem_eq(out, out2, (size_t)(n - 20) * 2 * sizeof *out);
    /* one call never drops a whole neighbourhood: on a plane every point is
     * insignificant, yet asking for all of them leaves some for later */
    m = fitted_mesh(flat, xy, n, 0, NULL);
    ck_assert_status(erdp_decimate_points(m, xy, n, 4, n - 4, &al, out2, &removed), ERD_OK);
    ck_assert_msg(removed > 0 && removed < n - 4, "one call removed %u of %u", removed, n - 4);
    erd_mesh_destroy(m);
    ck_assert_uint_gt(decimate_rounds(flat, xy, n, 4, n - 4, 0, NULL, out2), 1);
    ck_assert_mem_eq(out2, xy, 4 * 2 * sizeof *out2); /* the corners stay */
    /* k = 0 copies; too many or a foreign mesh are refused */
    m = fitted_mesh(img, xy, n, 0, NULL);
    ck_assert_status(erdp_decimate_points(m, xy, n, 4, 0, &al, out2, &removed), ERD_OK);
    ck_assert_uint_eq(removed, 0);
    ck_assert_mem_eq(xy, out2, (size_t)n * 2 * sizeof *out);
    ck_assert_status(erdp_decimate_points(m, xy, n, 4, n - 3, &al, out2, &removed),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erdp_decimate_points(m, xy, n - 1, 4, 1, &al, out2, &removed),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erdp_decimate_points(m, xy, n, 4, 1, &al, out2, NULL), ERD_E_INVALID_ARG);
    xy[2 * 10] += 1; /* vertex 10 no longer matches */
    ck_assert_status(erdp_decimate_points(m, xy, n, 4, 1, &al, out2, &removed),
                     ERD_E_INVALID_ARG);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
    erd_image_destroy(flat);
}
END_TEST

/* A free point on a constraint (it splits a segment, so it has two wedges)
 * is never dropped while a point off the constraints remains; a point that
 * only sees a constrained edge across its star is an ordinary candidate. */
START_TEST(decimation_spares_points_on_constraints)
{
    erd_allocator al;
    erd_image *img = bump_image(0);
    int32_t xy[2 * 69], out[2 * 69];
    /* a constraint along the diagonal, from corner 0 to corner 2, through
     * the lattice points (4, 4) .. (60, 60) (the segments index fixed points,
     * which keep their numbers, as in the generator) */
    uint32_t n = bump_points(xy), segs[2] = {0, 2}, t, nt, i, non = 0, nnear = 0;
    uint32_t ndrop;
    uint8_t on[69] = {0}, near[69] = {0}, kept[69] = {0};
    erd_mesh *m;
    ck_assert_int_eq(xy[2 * segs[1]], 63);
    ck_assert_int_eq(xy[2 * segs[1] + 1], 63);
    ck_assert_status(erdp_allocator_resolve(NULL, &al), ERD_OK);
    m = fitted_mesh(img, xy, n, 1, segs);
    nt = erd_mesh_triangle_count(m);
    for (t = 0; t < nt; t++) {
        uint32_t v[3], c;
        uint8_t cons;
        ck_assert_status(erd_mesh_triangle(m, t, v, &cons), ERD_OK);
        for (c = 0; c < 3; c++) {
            /* edge c: v[c] -> v[c+1] */
            if (cons >> c & 1u)
                on[v[c]] = on[v[(c + 1) % 3]] = 1;
            if (cons)
                near[v[c]] = 1;
        }
    }
    for (i = 4; i < n; i++) {
        non += on[i];
        nnear += near[i] && !on[i];
    }
    ck_assert_uint_eq(non, 8); /* (4, 4) .. (60, 60) */
    ck_assert_uint_gt(nnear, 0);
    ndrop = n - 4 - non; /* every free point off the constraint */
    decimate_rounds(img, xy, n, 4, ndrop, 1, segs, out);
    check_subsequence(xy, n, out, ndrop, 4);
    for (i = 0; i < n - ndrop; i++) {
        uint32_t j;
        for (j = 0; j < n; j++)
            if (xy[2 * j] == out[2 * i] && xy[2 * j + 1] == out[2 * i + 1])
                kept[j] = 1;
    }
    for (i = 4; i < n; i++)
        ck_assert_msg(kept[i] == on[i], "point %u (%d, %d): %s", i, xy[2 * i], xy[2 * i + 1],
                      on[i] ? "on the constraint, dropped" : "off the constraint, kept");
    erd_mesh_destroy(m);
    erd_image_destroy(img);
}
END_TEST

/* A guard against regressions, not a tuning target: a few tenths of a dB
 * below what the defaults measured on the committed sample image. */
#define CAMERA_FLOOR_JOINT_2PCT 28.7 /* measured 29.05 dB */
#define CAMERA_FLOOR_PAPER_2PCT 27.2 /* measured 27.65 dB */
START_TEST(report_counts_the_pipeline)
{
    erd_image *img = synthetic(96, 80, 8);
    erd_generate_options o;
    erd_generate_report r;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_generate_options_init(&o);
    o.points = 300;
    erd_generate_report_init(&r);
    ck_assert_status(erd_generate_with_report(img, &o, &mesh, &r, &err), ERD_OK);
    ck_assert_uint_eq(r.points, 300);
    ck_assert_msg(r.initial_points > 4 && r.segments > 0,
                  "N0 %u and %u segments: the synthetic image has edges", r.initial_points,
                  r.segments);
    ck_assert_uint_eq(r.ed_points, r.points - r.initial_points);
    erd_mesh_destroy(mesh);
    mesh = NULL;
    r.size = 0; /* never initialised: refused, nothing made */
    ck_assert_status(erd_generate_with_report(img, &o, &mesh, &r, &err), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(mesh);
    erd_image_destroy(img);
}
END_TEST

START_TEST(camera_psnr_floor)
{
    char path[1024];
    const char *root = getenv("ERD_SOURCE_ROOT");
    erd_image *img;
    erd_mesh *mesh;
    double pj, pp;
    snprintf(path, sizeof path, "%s/tests/data/camera.png", root != NULL ? root : ".");
    img = load(path);
    mesh = generate(img, ERD_METHOD_JOINT, 0.02, 0);
    ck_assert_status(erd_mesh_psnr(mesh, img, &pj), ERD_OK);
    erd_mesh_destroy(mesh);
    mesh = generate(img, ERD_METHOD_PAPER, 0.02, 0);
    ck_assert_status(erd_mesh_psnr(mesh, img, &pp), ERD_OK);
    erd_mesh_destroy(mesh);
    ck_assert_msg(pj >= CAMERA_FLOOR_JOINT_2PCT, "camera 2%% joint: %.3f dB < floor %.2f", pj,
                  CAMERA_FLOOR_JOINT_2PCT);
    ck_assert_msg(pp >= CAMERA_FLOOR_PAPER_2PCT, "camera 2%% paper: %.3f dB < floor %.2f", pp,
                  CAMERA_FLOOR_PAPER_2PCT);
    erd_image_destroy(img);
}
END_TEST

/* Refinement keeps a new point set only when its joint fit is better, so
 * the refined joint mesh can never be worse than the unrefined one; the
 * point count stays exact and every method shares the refined points. */
START_TEST(refinement_never_loses)
{
    erd_image *img = synthetic(128, 96, 8);
    erd_generate_options o;
    erd_generate_report r;
    erd_mesh *plain = NULL, *refined = NULL, *paper = NULL;
    erd_error err;
    uint64_t se0, se1;
    uint32_t i;
    erd_generate_options_init(&o);
    ck_assert(get_opt(&o, "ed_refine_passes") == 1.0);
    tu_set_option(&o, "point_selection", 1); /* the refinement belongs to error diffusion */
    o.points = 400;
    tu_set_option(&o, "ed_refine_passes", 0);
    erd_generate_report_init(&r);
    ck_assert_status(erd_generate_with_report(img, &o, &plain, &r, &err), ERD_OK);
    ck_assert_uint_eq(r.refine_passes, 0);
    tu_set_option(&o, "ed_refine_passes", 3);
    erd_generate_report_init(&r);
    ck_assert_status(erd_generate_with_report(img, &o, &refined, &r, &err), ERD_OK);
    ck_assert_uint_le(r.refine_passes, 3);
    ck_assert_uint_eq(erd_mesh_vertex_count(refined), 400);
    ck_assert_status(erd_mesh_squared_error(plain, img, &se0), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(refined, img, &se1), ERD_OK);
    ck_assert_msg(se1 <= se0, "refined joint SE %llu > unrefined %llu (%u passes kept)",
                  (unsigned long long)se1, (unsigned long long)se0, r.refine_passes);
    o.method = ERD_METHOD_PAPER;
    ck_assert_status(erd_generate(img, &o, &paper, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_vertex_count(paper), erd_mesh_vertex_count(refined));
    for (i = 0; i < erd_mesh_vertex_count(paper); i++) {
        int32_t xa, ya, xb, yb;
        ck_assert_status(erd_mesh_vertex(paper, i, &xa, &ya), ERD_OK);
        ck_assert_status(erd_mesh_vertex(refined, i, &xb, &yb), ERD_OK);
        ck_assert_msg(xa == xb && ya == yb,
                      "paper and joint must share the refined point set: vertex %u at "
                      "(%d,%d) and (%d,%d)", i, (int)xa, (int)ya, (int)xb, (int)yb);
    }
    erd_mesh_destroy(plain);
    erd_mesh_destroy(refined);
    erd_mesh_destroy(paper);
    erd_image_destroy(img);
}
END_TEST

/* Flat regions that the first mesh fits exactly give an error of zero over
 * large areas; its box average must stay a valid (non-negative) density. */
START_TEST(refinement_on_exactly_fitted_regions)
{
    erd_image *img = make_image(160, 120, 8);
    uint16_t *d = erd_image_data(img);
    uint64_t s = 7;
    uint32_t x, y, k;
    erd_mesh *mesh;
    for (y = 0; y < 120; y++)
        for (x = 0; x < 160; x++)
            d[y * 160 + x] = x < 70 ? 40 : 210;
    for (k = 0; k < 400; k++) { /* a noisy patch the mesh cannot fit */
        uint64_t r = tu_rand(&s);
        d[(40 + r % 15) * 160 + 100 + (r >> 8) % 30] = (uint16_t)(r >> 20) % 256;
    }
    for (k = 0; k < 3; k++) {
        mesh = generate(img, (erd_generate_method)k, 0.03, 0);
        ck_assert_uint_eq(erd_mesh_vertex_count(mesh), 576);
        erd_mesh_destroy(mesh);
    }
    erd_image_destroy(img);
}
END_TEST

/* value_step 0: the generator picks a grid from the mesh's error (a coarser
 * one for a noisier fit), fits on it, and the encoder's automatic step
 * stores that mesh exactly. */
START_TEST(rate_distortion_value_step)
{
    erd_image *img = synthetic(128, 96, 8);
    uint16_t *d = erd_image_data(img);
    uint64_t seed = 5;
    erd_generate_options o;
    erd_generate_report r;
    erd_mesh *mesh = NULL, *back = NULL;
    erd_buffer b;
    uint32_t i, k, K, s, clean_step;
    const uint16_t *v;
    erd_generate_options_init_codec(NULL); /* no-op */
    erd_generate_options_init_codec(&o);
    ck_assert_uint_eq(o.size, sizeof o);
    ck_assert_uint_eq(o.value_step, 0);
    ck_assert_int_eq(o.preset, ERD_PRESET_CODEC);
    ck_assert(get_opt(&o, "edge_budget") == 0.15);
    ck_assert(get_opt(&o, "ed_grid_block") == 16.0);
    ck_assert(get_opt(&o, "ed_refine_weight") == 4.0);
    ck_assert(get_opt(&o, "ed_refine_radius") == 3.0);
    ck_assert(get_opt(&o, "ed_refine_oversample") == 0.0);
    erd_generate_options_init(&o);
    ck_assert_int_eq(o.preset, ERD_PRESET_MESH);
    ck_assert_uint_eq(o.value_step, 1);
    ck_assert(get_opt(&o, "ed_refine_oversample") == 2.0);
    o.points = 500;
    o.value_step = 0;
    erd_generate_report_init(&r);
    ck_assert_status(erd_generate_with_report(img, &o, &mesh, &r, NULL), ERD_OK);
    clean_step = r.value_step;
    ck_assert_uint_ge(clean_step, 1);
    erd_mesh_destroy(mesh);
    mesh = NULL;
    for (i = 0; i < 128 * 96; i++) { /* +-24 levels of noise: a worse fit */
        int x = (int)d[i] + (int)tu_rand_below(&seed, 49) - 24;
        d[i] = (uint16_t)(x < 0 ? 0 : x > 255 ? 255 : x);
    }
    erd_generate_report_init(&r);
    ck_assert_status(erd_generate_with_report(img, &o, &mesh, &r, NULL), ERD_OK);
    s = r.value_step;
    ck_assert_msg(s > clean_step && s > 1, "step %u on the noisy image, %u on the clean one", s,
                  clean_step);
    K = erd_mesh_wedge_count(mesh);
    v = erd_mesh_wedge_values(mesh);
    for (k = 0; k < K; k++)
        ck_assert_msg(v[k] == 255 || v[k] % s == 0, "value %u is off the step-%u grid", v[k], s);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erd_encode(mesh, NULL, &b, NULL), ERD_OK);
    ck_assert_status(erd_decode(b.data, b.size, NULL, NULL, &back, NULL), ERD_OK);
    {
        uint64_t se_a, se_b;
        ck_assert_status(erd_mesh_squared_error(mesh, img, &se_a), ERD_OK);
        ck_assert_status(erd_mesh_squared_error(back, img, &se_b), ERD_OK);
        ck_assert_msg(se_a == se_b, "the file must store the grid values exactly (SE %llu vs %llu)",
                      (unsigned long long)se_a, (unsigned long long)se_b);
    }
    erd_buffer_free(&b);
    erd_mesh_destroy(back);
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
}
END_TEST


static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* Sorted raster ranks of the vertices (caller frees). */
static uint32_t *sorted_ranks(const erd_mesh *m)
{
    uint32_t n = erd_mesh_vertex_count(m), v;
    uint32_t *r = malloc((size_t)n * sizeof *r + 4);
    for (v = 0; v < n; v++) {
        int32_t x, y;
        ck_assert_status(erd_mesh_vertex(m, v, &x, &y), ERD_OK);
        r[v] = (uint32_t)y * erd_mesh_width(m) + (uint32_t)x;
    }
    qsort(r, n, sizeof *r, cmp_u32);
    return r;
}

/* ed_grid_block: the error-diffusion points are the decoder's grid dither
 * (plus exact-count corrections, and the decimated points when oversampling),
 * so the file stores them as the grid and the decoded mesh is the generated
 * one. */
static void check_grid_round_trip(erd_image *img, double oversample)
{
    erd_generate_options o;
    erd_mesh *m = NULL, *m2 = NULL, *back = NULL;
    erd_buffer b;
    erd_file_info fi;
    uint32_t *ra, *rb;
    uint64_t se_a, se_b;
    erd_generate_options_init_codec(&o);
    tu_set_option(&o, "point_selection", 1); /* the grid's error diffusion */
    o.points = 700;
    tu_set_option(&o, "ed_grid_block", 8);
    tu_set_option(&o, "ed_refine_oversample", oversample);
    ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
    ck_assert_uint_eq(erd_mesh_vertex_count(m), 700);
    ck_assert_status(erd_generate(img, &o, &m2, NULL), ERD_OK);
    ra = sorted_ranks(m);
    rb = sorted_ranks(m2);
    ck_assert_msg(memcmp(ra, rb, 700 * sizeof *ra) == 0, "grid points are not deterministic");
    free(rb);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erd_encode(m, NULL, &b, NULL), ERD_OK);
    memset(&fi, 0, sizeof fi);
    fi.size = sizeof fi;
    ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &fi, &back, NULL), ERD_OK);
    ck_assert_uint_eq(fi.points_mode, 1);
    ck_assert_uint_eq(fi.grid_block, 8);
    if (oversample == 0.0)
        ck_assert_msg(fi.grid_removed + fi.grid_added <= 7, "%u removed, %u added",
                      fi.grid_removed, fi.grid_added);
    else /* the surplus of the oversampled dither, about oversample * 600 */
        ck_assert_msg(fi.grid_removed >= 300, "%u removed with oversampling %g",
                      fi.grid_removed, oversample);
    rb = sorted_ranks(back);
    ck_assert_msg(memcmp(ra, rb, 700 * sizeof *ra) == 0, "decoded points differ");
    ck_assert_status(erd_mesh_squared_error(m, img, &se_a), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(back, img, &se_b), ERD_OK);
    ck_assert_uint_eq(se_a, se_b);
    free(ra);
    free(rb);
    erd_buffer_free(&b);
    erd_mesh_destroy(back);
    erd_mesh_destroy(m2);
    erd_mesh_destroy(m);
}

START_TEST(grid_points_are_what_the_decoder_dithers)
{
    static const uint32_t bad[] = {1, 2, 3, 12, 128, 256};
    erd_image *img = synthetic(160, 120, 8);
    erd_generate_options o;
    uint32_t i;
    check_grid_round_trip(img, 0.0); /* the codec defaults */
    check_grid_round_trip(img, 2.0); /* decimated grid points: stored removals */
    erd_generate_options_init_codec(&o);
    o.points = 700;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
        bad_opt(&o, "ed_grid_block", bad[i]);
    erd_image_destroy(img);
}
END_TEST

static Suite *generate_suite(void)
{
    Suite *s = suite_create("generate");
    TCase *tc = tcase_create("generate");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, generate_hits_exact_size);
    tcase_add_test(tc, generate_is_deterministic);
    tcase_add_test(tc, methods_share_the_mesh_and_joint_is_best);
    tcase_add_test(tc, tuning_options_are_listed_and_round_trip);
    tcase_add_test(tc, pslg_is_valid_on_committed_images);
    tcase_add_test(tc, twelve_bit_uses_peak_4095);
    tcase_add_test(tc, tiny_and_constant_images);
    tcase_add_test(tc, invalid_options_and_images);
    tcase_add_test(tc, report_counts_the_pipeline);
    tcase_add_test(tc, camera_psnr_floor);
    tcase_add_test(tc, refinement_never_loses);
    tcase_add_test(tc, refinement_on_exactly_fitted_regions);
    tcase_add_test(tc, rate_distortion_value_step);
    tcase_add_test(tc, grid_points_are_what_the_decoder_dithers);
    tcase_add_test(tc, decimation_keeps_the_points_where_the_surface_bends);
    tcase_add_test(tc, decimation_spares_points_on_constraints);
    suite_add_tcase(s, tc);
    tu_add_image_test(tu_images_case(s), pslg_is_valid_on_shared_images);
    return s;
}

int main(void)
{
    return tu_run_suite(generate_suite());
}
