/* Pixel ownership, exact values and rounding, metrics, 1-D domains, the
 * continuous model and the error image (formats/raster.md). */
#include <math.h>
#include <string.h>

#include "model/raster.h"
#include "model/span.h"
#include "model_testmesh.h"

/* Every pixel owned by exactly one face, and the span iterator agrees with
 * the literal per-pixel rule. */
static void check_partition(const erd_mesh *m)
{
    uint32_t w = m->width, h = m->height, f;
    size_t n = (size_t)w * h, i;
    uint32_t *owner = malloc(sizeof(uint32_t) * n);
    ck_assert(owner != NULL);
    for (i = 0; i < n; i++)
        owner[i] = UINT32_MAX;
    for (f = 0; f < m->nfaces; f++) {
        erdp_face_iter it;
        erdp_span s;
        erdp_face_iter_init(&it, m, f);
        while (erdp_face_iter_next(&it, &s)) {
            uint32_t k;
            ck_assert_uint_ge(s.count, 1);
            ck_assert_uint_le(s.start + s.count, n);
            for (k = 0; k < s.count; k++) {
                size_t p = s.start + k;
                ck_assert_msg(owner[p] == UINT32_MAX, "pixel (%u,%u) owned by faces %u and %u",
                              (unsigned)(p % w), (unsigned)(p / w), owner[p], f);
                owner[p] = f;
            }
        }
    }
    for (i = 0; i < n; i++) {
        uint32_t bf = UINT32_MAX, cnt = tm_owner_count(m, (int32_t)(i % w), (int32_t)(i / w), &bf);
        ck_assert_msg(cnt == 1, "pixel (%u,%u): %u owners by the literal rule", (unsigned)(i % w),
                      (unsigned)(i / w), cnt);
        ck_assert_msg(owner[i] == bf, "pixel (%u,%u): iterator face %u, rule face %u",
                      (unsigned)(i % w), (unsigned)(i / w), owner[i], bf);
    }
    free(owner);
}

START_TEST(every_pixel_has_one_owner)
{
    uint64_t rng = 11 + (uint64_t)_i;
    static const uint32_t dims[][4] = {{2, 2, 2, 2}, {5, 4, 3, 2}, {9, 9, 4, 4},  {37, 23, 9, 6},
                                       {64, 48, 20, 12}, {2, 31, 2, 8}, {31, 2, 9, 2}, {100, 80, 30, 25}};
    uint32_t d;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        erd_mesh *m = tm_trap_mesh(dims[d][0], dims[d][1], 8, dims[d][2], dims[d][3], 30, &rng);
        check_partition(m);
        erd_mesh_destroy(m);
    }
}
END_TEST

START_TEST(every_pixel_of_random_cdts_has_one_owner)
{
    uint64_t rng = 2024 + (uint64_t)_i;
    static const uint32_t dims[][4] = {{3, 3, 2, 0}, {16, 9, 10, 2}, {40, 33, 40, 4},
                                       {64, 40, 120, 6}, {2, 20, 8, 0}, {25, 2, 8, 0}};
    uint32_t d;
    int cons;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        erd_mesh *m = tm_cdt_mesh(dims[d][0], dims[d][1], 8, dims[d][2], dims[d][3], &rng, &cons);
        check_partition(m);
        erd_mesh_destroy(m);
    }
}
END_TEST

/* The rendered value q of pixel p satisfies q - 1/2 <= num/D < q + 1/2
 * (round half up) for the owner's corner values (owner by the literal
 * rule). */
static void check_values(const erd_mesh *m, const erd_image *img)
{
    const uint16_t *d = erd_image_cdata(img);
    uint32_t y, x;
    for (y = 0; y < m->height; y++)
        for (x = 0; x < m->width; x++) {
            uint32_t f = 0, k;
            int64_t num = 0, D, q = d[y * m->width + x];
            const int32_t *P[3];
            int32_t p[2];
            ck_assert_uint_eq(tm_owner_count(m, (int32_t)x, (int32_t)y, &f), 1);
            for (k = 0; k < 3; k++)
                P[k] = m->vxy + 2 * m->face_v[3 * f + k];
            p[0] = (int32_t)x;
            p[1] = (int32_t)y;
            D = ((int64_t)P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) -
                ((int64_t)P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
            for (k = 0; k < 3; k++) {
                const int32_t *a = P[(k + 1) % 3], *b = P[(k + 2) % 3];
                int64_t wk = ((int64_t)b[0] - a[0]) * (p[1] - a[1]) - ((int64_t)b[1] - a[1]) * (p[0] - a[0]);
                ck_assert_int_ge(wk, 0);
                num += wk * m->values[m->face_w[3 * f + k]];
            }
            ck_assert_msg(2 * q * D - D <= 2 * num && 2 * num < 2 * q * D + D,
                          "pixel (%u,%u): q=%lld but num/D = %lld/%lld", x, y, (long long)q,
                          (long long)num, (long long)D);
        }
}

START_TEST(values_are_exact_rounded_half_up)
{
    uint64_t rng = 77 + (uint64_t)_i;
    uint32_t bits = _i % 2 ? 16 : 8;
    int cons;
    erd_mesh *m = _i < 4 ? tm_trap_mesh(41, 29, bits, 8, 7, 40, &rng)
                         : tm_cdt_mesh(41, 29, bits, 60, 5, &rng, &cons);
    erd_image *img = NULL;
    tm_random_values(m, &rng);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    check_values(m, img);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

/* The edge walkers' special cases are on the borders: vertices in the last
 * column (its tie rule is reversed) and the last row (a bottom edge keeps
 * its row), vertical edges on them, flat tops and bottoms. Random CDTs with
 * many border points and constraints: ownership, values, the squared error
 * and the cached runs all against the literal rule. */
START_TEST(border_heavy_meshes_follow_the_literal_rule)
{
    static const uint32_t dims[][2] = {{2, 2}, {3, 7}, {9, 2}, {17, 13}, {40, 31}, {64, 9}, {23, 57}};
    uint64_t rng = 9090 + (uint64_t)_i;
    uint32_t d;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        uint32_t w = dims[d][0], h = dims[d][1], bits = (d + (uint32_t)_i) % 2 ? 16 : 8;
        uint32_t nb = (w + h) / 2 + 2, n, i;
        tm_pslg g;
        int32_t *xy;
        erd_mesh *m = NULL;
        erd_error err;
        erd_image *a = NULL, *b = NULL, *ref = tm_synthetic_image(w, h, bits, &rng);
        uint64_t se = 0, se_ref = 0;
        tm_random_pslg(w, h, (w * h) / 12, 3, 5, (w < h ? w : h) / 3 + 1, &rng, &g);
        n = g.npoints + nb;
        xy = malloc(sizeof(int32_t) * 2 * n);
        ck_assert(xy != NULL);
        memcpy(xy, g.xy, sizeof(int32_t) * 2 * g.npoints);
        for (i = g.npoints; i < n; i++) {
            uint32_t side = tu_rand_below(&rng, 4);
            xy[2 * i] = (int32_t)(side == 0 ? w - 1 : side == 1 ? 0 : tu_rand_below(&rng, w));
            xy[2 * i + 1] = (int32_t)(side == 2 ? h - 1 : side == 3 ? 0 : tu_rand_below(&rng, h));
        }
        memset(&err, 0, sizeof err);
        ck_assert_msg(tu_mesh_create(w, h, bits, n, xy, g.nsegs, g.segs, NULL, &m, &err) == ERD_OK,
                      "erd_mesh_create: %s", err.message);
        tm_random_values(m, &rng);
        check_partition(m);
        ck_assert_status(erd_mesh_render(m, &a), ERD_OK);
        check_values(m, a);
        for (i = 0; i < w * h; i++) {
            int64_t e = (int64_t)erd_image_cdata(a)[i] - erd_image_cdata(ref)[i];
            se_ref += (uint64_t)(e * e);
        }
        ck_assert_status(erd_mesh_squared_error(m, ref, &se), ERD_OK);
        ck_assert_uint_eq(se, se_ref);
        ck_assert_status(erdp_mesh_build_spans(m), ERD_OK);
        ck_assert_status(erd_mesh_render(m, &b), ERD_OK);
        ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), (size_t)w * h * sizeof(uint16_t));
        ck_assert_status(erd_mesh_squared_error(m, ref, &se), ERD_OK);
        ck_assert_uint_eq(se, se_ref);
        erd_image_destroy(a);
        erd_image_destroy(b);
        erd_image_destroy(ref);
        erd_mesh_destroy(m);
        free(xy);
        tm_pslg_free(&g);
    }
}
END_TEST

/* The span cache yields exactly the iterator's runs and numerators. */
START_TEST(span_cache_matches_the_iterator)
{
    uint64_t rng = 4040 + (uint64_t)_i;
    int cons;
    erd_mesh *m = tm_cdt_mesh(70, 45, 8, 80, 6, &rng, &cons);
    erd_image *a = NULL, *b = NULL;
    uint32_t f;
    uint64_t se0, se1;
    tm_random_values(m, &rng);
    ck_assert(m->span_first == NULL);
    ck_assert_status(erd_mesh_render(m, &a), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(m, a, &se0), ERD_OK);
    ck_assert_status(erdp_mesh_build_spans(m), ERD_OK);
    ck_assert(m->span_first != NULL);
    for (f = 0; f < m->nfaces; f++) {
        erdp_face_iter it;
        erdp_face_walk wk;
        erdp_span s1, s2;
        int k;
        erdp_face_iter_init(&it, m, f);
        erdp_face_walk_init(&wk, m, f);
        ck_assert(wk.cached);
        ck_assert_int_eq(wk.it.d, it.d);
        for (;;) {
            int n1 = erdp_face_iter_next(&it, &s1), n2 = erdp_face_walk_next(&wk, &s2);
            ck_assert_int_eq(n1, n2);
            if (!n1)
                break;
            ck_assert_uint_eq(s1.start, s2.start);
            ck_assert_uint_eq(s1.count, s2.count);
            ck_assert_int_eq(s1.x, s2.x);
            ck_assert_int_eq(s1.y, s2.y);
            for (k = 0; k < 3; k++) {
                ck_assert_int_eq(it.e0[k], wk.it.e0[k]);
                ck_assert_int_eq(it.de[k], wk.it.de[k]);
                ck_assert_int_eq(it.dy[k], wk.it.dy[k]);
            }
        }
    }
    ck_assert_status(erd_mesh_render(m, &b), ERD_OK);
    ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), 70 * 45 * sizeof(uint16_t));
    ck_assert_status(erd_mesh_squared_error(m, a, &se1), ERD_OK);
    ck_assert_uint_eq(se0, 0);
    ck_assert_uint_eq(se1, 0);
    erd_image_destroy(a);
    erd_image_destroy(b);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(squared_error_matches_the_raster)
{
    uint64_t rng = 5, se = 0, ref = 0;
    erd_mesh *m = tm_trap_mesh(60, 50, 8, 10, 9, 35, &rng);
    erd_image *img = tm_synthetic_image(60, 50, 8, &rng), *r = NULL;
    size_t i;
    double psnr;
    tm_random_values(m, &rng);
    ck_assert_status(erd_mesh_render(m, &r), ERD_OK);
    for (i = 0; i < 60 * 50; i++) {
        int64_t dd = (int64_t)erd_image_cdata(r)[i] - erd_image_cdata(img)[i];
        ref += (uint64_t)(dd * dd);
    }
    ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
    ck_assert_uint_eq(se, ref);
    ck_assert_status(erd_mesh_psnr(m, img, &psnr), ERD_OK);
    ck_assert(fabs(psnr - 10.0 * log10(255.0 * 255.0 * 3000.0 / (double)ref)) < 1e-9);
    ck_assert_status(erd_mesh_psnr(m, r, &psnr), ERD_OK);
    ck_assert(isinf(psnr) && psnr > 0);
    ck_assert_status(erd_mesh_squared_error(m, NULL, &se), ERD_E_INVALID_ARG);
    erd_image_destroy(r);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

/* Pixels on a constrained diagonal go to the face that p + eps*(sx, eps*sy)
 * enters; the two sides have different values. */
START_TEST(constrained_edge_pixels_follow_the_perturbation)
{
    static const int32_t xy[] = {0, 0, 8, 0, 8, 8, 0, 8};
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3}, cons[] = {0, 2};
    erd_mesh *m = tm_mesh_from(9, 9, 8, 4, xy, 2, tri, 1, cons);
    erd_image *img = NULL;
    uint16_t v[16];
    uint32_t k, f0, i;
    ck_assert_uint_eq(m->nwedges, 6); /* corners 0 and 2 have two wedges */
    for (k = 0; k < m->nwedges; k++)
        v[k] = 0;
    /* face containing (1, 0): the upper-right triangle (0,1,2) */
    ck_assert_uint_eq(tm_owner_count(m, 5, 1, &f0), 1);
    for (k = 0; k < 3; k++)
        v[m->face_w[3 * f0 + k]] = 200;
    ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    for (i = 0; i < 9; i++) {
        /* on the diagonal x == y: p' = p + eps*(sx, eps*sy) has x' > y'
         * unless x == W-1 (then sx = -1: the lower-left side) */
        uint16_t expect = i < 8 ? 200 : 0;
        ck_assert_uint_eq(erd_image_cdata(img)[i * 9 + i], expect);
    }
    ck_assert_uint_eq(erd_image_cdata(img)[1 * 9 + 5], 200);
    ck_assert_uint_eq(erd_image_cdata(img)[5 * 9 + 1], 0);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(one_d_domains_interpolate_along_the_line)
{
    static const uint32_t sizes[][2] = {{17, 1}, {1, 13}, {1, 1}, {2, 1}};
    uint32_t s;
    for (s = 0; s < 4; s++) {
        uint32_t w = sizes[s][0], h = sizes[s][1], len = w > h ? w : h, nv = 0, i;
        int32_t xy[2 * 8];
        int32_t pos[8];
        erd_mesh *m = NULL;
        erd_image *img = NULL;
        erd_error err;
        uint16_t vals[8];
        /* the two ends first (CDT order), then interior points */
        pos[nv++] = 0;
        if (len > 1)
            pos[nv++] = (int32_t)len - 1;
        if (len > 10) {
            pos[nv++] = 7;
            pos[nv++] = 3;
        }
        for (i = 0; i < nv; i++) {
            xy[2 * i] = h == 1 ? pos[i] : 0;
            xy[2 * i + 1] = h == 1 ? 0 : pos[i];
            vals[i] = (uint16_t)(37 * i + 11);
        }
        ck_assert_status(erdp_mesh_build(w, h, 8, nv, xy, 0, NULL, NULL, NULL, NULL, NULL, &m, &err), ERD_OK);
        ck_assert_uint_eq(erd_mesh_wedge_count(m), nv);
        ck_assert_status(erd_mesh_set_wedge_values(m, vals, nv), ERD_OK);
        ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
        for (i = 0; i < len; i++) {
            /* neighbours along the line */
            int32_t lo = -1, hi = -1;
            uint32_t a = 0, b = 0, j;
            int64_t q = erd_image_cdata(img)[i], num, D;
            for (j = 0; j < nv; j++) {
                if (pos[j] <= (int32_t)i && (lo < 0 || pos[j] > lo)) {
                    lo = pos[j];
                    a = j;
                }
                if (pos[j] >= (int32_t)i && (hi < 0 || pos[j] < hi)) {
                    hi = pos[j];
                    b = j;
                }
            }
            if (lo == hi) {
                ck_assert_int_eq(q, vals[a]);
                continue;
            }
            D = hi - lo;
            num = (int64_t)(hi - (int32_t)i) * vals[a] + (int64_t)((int32_t)i - lo) * vals[b];
            ck_assert(2 * q * D - D <= 2 * num && 2 * num < 2 * q * D + D);
        }
        erd_image_destroy(img);
        erd_mesh_destroy(m);
    }
}
END_TEST

START_TEST(one_d_meshes_from_points)
{
    static const int32_t row[] = {5, 0, 11, 0, 5, 0, 29, 0}, col[] = {0, 4, 0, 9};
    static const uint32_t seg[] = {0, 1};
    erd_mesh *m = NULL;
    erd_image *img = NULL;
    erd_error err;
    uint16_t v[8];
    uint32_t k;
    ck_assert_status(tu_mesh_create(30, 1, 8, 4, row, 0, NULL, NULL, &m, &err), ERD_OK);
    /* the ends 0 and 29, then 5 and 11 (5 twice, 29 is an end) */
    ck_assert_uint_eq(erd_mesh_vertex_count(m), 4);
    ck_assert_uint_eq(erd_mesh_wedge_count(m), 4);
    ck_assert_uint_eq(erd_mesh_triangle_count(m), 0);
    for (k = 0; k < 4; k++)
        v[k] = (uint16_t)(50 * k + 7);
    ck_assert_status(erd_mesh_set_wedge_values(m, v, 4), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    for (k = 0; k < 4; k++) {
        int32_t x, y;
        ck_assert_status(erd_mesh_vertex(m, k, &x, &y), ERD_OK);
        ck_assert_uint_eq(erd_image_cdata(img)[x], v[k]);
    }
    erd_image_destroy(img);
    erd_mesh_destroy(m);
    ck_assert_status(tu_mesh_create(1, 12, 8, 2, col, 0, NULL, NULL, &m, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_wedge_count(m), 4);
    erd_mesh_destroy(m);
    ck_assert_status(tu_mesh_create(1, 1, 8, 0, NULL, 0, NULL, NULL, &m, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_wedge_count(m), 1);
    erd_mesh_destroy(m);
    m = NULL;
    ck_assert_status(tu_mesh_create(1, 12, 8, 2, col, 1, seg, NULL, &m, &err), ERD_E_UNSUPPORTED);
    ck_assert(m == NULL);
}
END_TEST

/* Near the coordinate limit the integer arithmetic must not overflow. */
START_TEST(wide_domain_values_are_exact)
{
    static const int32_t xy[] = {20000, 1, 39998, 0, 1, 2, 30000, 2};
    static const uint32_t seg[] = {0, 1, 0, 2};
    erd_mesh *m = NULL;
    erd_image *img = NULL;
    erd_error err;
    uint64_t rng = 55;
    uint32_t x, y;
    ck_assert_status(tu_mesh_create(40000, 3, 16, 4, xy, 2, seg, NULL, &m, &err), ERD_OK);
    tm_random_values(m, &rng);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    for (y = 0; y < 3; y++)
        for (x = 0; x < 40000; x += 7) {
            uint32_t f = 0, k;
            int64_t num = 0, D, q = erd_image_cdata(img)[y * 40000 + x];
            const int32_t *P[3];
            ck_assert_uint_eq(tm_owner_count(m, (int32_t)x, (int32_t)y, &f), 1);
            for (k = 0; k < 3; k++)
                P[k] = m->vxy + 2 * m->face_v[3 * f + k];
            D = ((int64_t)P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) -
                ((int64_t)P[1][1] - P[0][1]) * (P[2][0] - P[0][0]);
            for (k = 0; k < 3; k++) {
                const int32_t *a = P[(k + 1) % 3], *b = P[(k + 2) % 3];
                num += (((int64_t)b[0] - a[0]) * ((int64_t)y - a[1]) -
                        ((int64_t)b[1] - a[1]) * ((int64_t)x - a[0])) * m->values[m->face_w[3 * f + k]];
            }
            ck_assert(2 * q * D - D <= 2 * num && 2 * num < 2 * q * D + D);
        }
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(continuous_model_and_error_image)
{
    uint64_t rng = 99;
    erd_mesh *m = tm_trap_mesh(40, 30, 8, 7, 6, 50, &rng);
    erd_image *a = NULL, *b = NULL, *e = NULL;
    uint16_t *vals = malloc(sizeof(uint16_t) * m->nwedges), *vv = malloc(sizeof(uint16_t) * m->nverts);
    uint32_t v, k;
    size_t i;
    /* every wedge of v set to one value: ERD render == continuous render */
    for (v = 0; v < m->nverts; v++) {
        vv[v] = (uint16_t)tu_rand_below(&rng, 256);
        for (k = m->vert_wfirst[v]; k < m->vert_wfirst[v + 1]; k++)
            vals[k] = vv[v];
    }
    ck_assert_status(erd_mesh_set_wedge_values(m, vals, m->nwedges), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &a), ERD_OK);
    ck_assert_status(erd_mesh_render_continuous(m, vv, &b), ERD_OK);
    ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), 40 * 30 * sizeof(uint16_t));
    erd_image_destroy(b);
    b = NULL;
    ck_assert_status(erd_mesh_render_continuous(m, NULL, &b), ERD_OK);
    ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), 40 * 30 * sizeof(uint16_t));
    /* error image: inverted |a - b|, scaled and clamped */
    erd_image_data(b)[0] = (uint16_t)(erd_image_cdata(a)[0] > 100 ? erd_image_cdata(a)[0] - 100 : erd_image_cdata(a)[0] + 100);
    erd_image_data(b)[1] = (uint16_t)(erd_image_cdata(a)[1] > 3 ? erd_image_cdata(a)[1] - 3 : erd_image_cdata(a)[1] + 3);
    ck_assert_status(erd_image_error_map(a, b, 1.0, &e), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(e)[0], 155);
    ck_assert_uint_eq(erd_image_cdata(e)[1], 252);
    for (i = 2; i < 40 * 30; i++)
        ck_assert_uint_eq(erd_image_cdata(e)[i], 255);
    erd_image_destroy(e);
    ck_assert_status(erd_image_error_map(a, b, 4.0, &e), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(e)[0], 0);
    ck_assert_uint_eq(erd_image_cdata(e)[1], 243);
    erd_image_destroy(e);
    ck_assert_status(erd_image_error_map(a, b, -1.0, &e), ERD_E_INVALID_ARG);
    free(vals);
    free(vv);
    erd_image_destroy(a);
    erd_image_destroy(b);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(render_into_checks_the_image)
{
    uint64_t rng = 3;
    erd_mesh *m = tm_trap_mesh(20, 10, 8, 4, 3, 0, &rng);
    erd_image *bad = NULL;
    ck_assert_status(erd_image_create(20, 10, 1, 12, NULL, &bad), ERD_OK);
    ck_assert_status(erd_mesh_render_into(m, bad), ERD_E_INVALID_ARG);
    erd_image_destroy(bad);
    ck_assert_status(erd_image_create(20, 11, 1, 8, NULL, &bad), ERD_OK);
    ck_assert_status(erd_mesh_render_into(m, bad), ERD_E_INVALID_ARG);
    erd_image_destroy(bad);
    erd_mesh_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("raster");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, every_pixel_has_one_owner, 0, 6);
    tcase_add_loop_test(tc, values_are_exact_rounded_half_up, 0, 8);
    tcase_add_loop_test(tc, every_pixel_of_random_cdts_has_one_owner, 0, 4);
    tcase_add_loop_test(tc, border_heavy_meshes_follow_the_literal_rule, 0, 6);
    tcase_add_test(tc, squared_error_matches_the_raster);
    tcase_add_loop_test(tc, span_cache_matches_the_iterator, 0, 3);
    tcase_add_test(tc, constrained_edge_pixels_follow_the_perturbation);
    tcase_add_test(tc, one_d_domains_interpolate_along_the_line);
    tcase_add_test(tc, continuous_model_and_error_image);
    tcase_add_test(tc, one_d_meshes_from_points);
    tcase_add_test(tc, wide_domain_values_are_exact);
    tcase_add_test(tc, render_into_checks_the_image);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
