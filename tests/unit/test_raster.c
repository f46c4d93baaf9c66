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
        ck_assert_status(erdp_mesh_build_spans(m, 0.0), ERD_OK);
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
    /* a budget below the cache's size leaves the mesh without one */
    ck_assert_status(erdp_mesh_build_spans(m, 0.01), ERD_OK);
    ck_assert(m->span_first == NULL);
    ck_assert_status(erdp_mesh_build_spans(m, 0.0), ERD_OK);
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

/* ------------------------------------------ rendering at any resolution */

/* formats/resample.md, literally: the source position of output index i. */
static int64_t ref_position(uint32_t i, uint32_t n_src, uint32_t n_out)
{
    /* round half up of 2^16 ((2i+1) n_src - n_out) / (2 n_out), by floor
     * division of a possibly negative numerator, then clamped */
    int64_t a = ((int64_t)2 * i + 1) * n_src - n_out, b = 2 * (int64_t)n_out;
    int64_t num = 2 * a * 65536 + b, den = 2 * b, q = num / den;
    if (num % den != 0 && num < 0)
        q--;
    if (q < 0)
        q = 0;
    if (q > ((int64_t)n_src - 1) * 65536)
        q = ((int64_t)n_src - 1) * 65536;
    return q;
}

/* raster.md section 3 at the fine point (X, Y) / 2^16, literally. */
static int ref_owns(const erd_mesh *m, uint32_t f, int64_t X, int64_t Y)
{
    int64_t sx = X < ((int64_t)m->width - 1) * 65536 ? 1 : -1;
    int64_t sy = Y < ((int64_t)m->height - 1) * 65536 ? 1 : -1;
    int k;
    for (k = 0; k < 3; k++) {
        const int32_t *u = m->vxy + 2 * (size_t)m->face_v[3 * (size_t)f + k];
        const int32_t *v = m->vxy + 2 * (size_t)m->face_v[3 * (size_t)f + (k + 1) % 3];
        int64_t e = ((int64_t)v[0] - u[0]) * (Y - (int64_t)u[1] * 65536) -
                    ((int64_t)v[1] - u[1]) * (X - (int64_t)u[0] * 65536);
        int64_t gx = (int64_t)u[1] - v[1], gy = (int64_t)v[0] - u[0], side;
        side = e > 0 ? 1 : e < 0 ? -1 : gx != 0 ? (gx * sx > 0 ? 1 : -1) : (gy * sy > 0 ? 1 : -1);
        if (side < 0)
            return 0;
    }
    return 1;
}

/* The value of face f at (X, Y) / 2^16 by raster.md section 4 with those
 * weights (8-bit meshes: everything fits int64 here). */
static int64_t ref_value(const erd_mesh *m, uint32_t f, int64_t X, int64_t Y)
{
    int64_t px[3], py[3], w[3], D, num = 0;
    int k;
    for (k = 0; k < 3; k++) {
        px[k] = m->vxy[2 * (size_t)m->face_v[3 * (size_t)f + k]];
        py[k] = m->vxy[2 * (size_t)m->face_v[3 * (size_t)f + k] + 1];
    }
    D = ((px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0])) * 65536;
    for (k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3; /* w_k = orient(P_a, P_b, p) */
        w[k] = (px[b] - px[a]) * (Y - py[a] * 65536) - (py[b] - py[a]) * (X - px[a] * 65536);
        num += w[k] * m->values[m->face_w[3 * (size_t)f + k]];
    }
    return (2 * num + D) / (2 * D);
}

/* Every output sample of a few random meshes at several sizes has exactly
 * one owner face, and its value is that face's, by the specification. */
START_TEST(scaled_render_follows_the_specification)
{
    static const uint32_t sizes[][2] = {{58, 38}, {87, 57}, {29, 19}, {10, 40}, {200, 7},
                                        {1, 1},   {67, 44}, {14, 9}};
    uint64_t rng = 900 + (uint64_t)_i;
    erd_mesh *m = _i % 2 ? tm_trap_mesh(29, 19, 8, 6, 5, 40, &rng)
                         : tm_regular_mesh(29, 19, 8, 5, 4, 50, &rng);
    size_t s;
    tm_random_values(m, &rng);
    for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        uint32_t ow = sizes[s][0], oh = sizes[s][1], i, j, f;
        erd_image *img = NULL;
        ck_assert_status(erd_mesh_render_scaled(m, ow, oh, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_width(img), ow);
        ck_assert_uint_eq(erd_image_height(img), oh);
        ck_assert_uint_eq(erd_image_bits(img), 8);
        for (j = 0; j < oh; j++)
            for (i = 0; i < ow; i++) {
                int64_t X = ref_position(i, 29, ow), Y = ref_position(j, 19, oh);
                uint32_t owners = 0, owner = 0;
                for (f = 0; f < m->nfaces; f++)
                    if (ref_owns(m, f, X, Y)) {
                        owners++;
                        owner = f;
                    }
                ck_assert_msg(owners == 1, "%ux%u: sample (%u, %u) has %u owners", ow, oh, i, j,
                              owners);
                ck_assert_msg(erd_image_cdata(img)[(size_t)j * ow + i] ==
                                  ref_value(m, owner, X, Y),
                              "%ux%u: sample (%u, %u) is %u, expected %lld", ow, oh, i, j,
                              erd_image_cdata(img)[(size_t)j * ow + i],
                              (long long)ref_value(m, owner, X, Y));
            }
        erd_image_destroy(img);
    }
    erd_mesh_destroy(m);
}
END_TEST

/* The mesh's own size is erd_mesh_render(), bit for bit, on triangulations
 * of every kind, 16-bit values included. */
START_TEST(scaled_render_at_the_mesh_size_is_the_render)
{
    uint64_t rng = 77 + (uint64_t)_i;
    int constrained;
    erd_mesh *m = _i < 2 ? tm_cdt_mesh(97, 61, _i ? 16 : 8, 150, 6, &rng, &constrained)
                         : tm_trap_mesh(64 + _i, 33, 12, 9, 7, 30, &rng);
    erd_image *a = NULL, *b = NULL;
    tm_random_values(m, &rng);
    ck_assert_status(erd_mesh_render(m, &a), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, erd_mesh_width(m), erd_mesh_height(m), &b),
                     ERD_OK);
    ck_assert_int_eq(memcmp(erd_image_cdata(a), erd_image_cdata(b),
                            (size_t)erd_mesh_width(m) * erd_mesh_height(m) * 2),
                     0);
    erd_image_destroy(a);
    erd_image_destroy(b);
    erd_mesh_destroy(m);
}
END_TEST

/* A step across a constrained edge stays a step at 4x: on every row the
 * samples are the two sides' values and nothing between them, while the
 * same step across an unconstrained edge is a ramp. */
START_TEST(scaled_render_keeps_constrained_edges_sharp)
{
    /* 16 x 8: a constrained vertical edge at x = 7 from top to bottom */
    static const int32_t xy[] = {7, 0, 7, 7};
    static const uint32_t seg[] = {0, 1};
    erd_mesh *m = NULL;
    erd_image *img = NULL;
    erd_error err;
    uint32_t k, i, j, ramps = 0;
    uint16_t v[16];
    ck_assert_status(tu_mesh_create(16, 8, 8, 2, xy, 1, seg, NULL, &m, &err), ERD_OK);
    /* the wedges left of the edge 20, right of it 220 */
    for (k = 0; k < erd_mesh_wedge_count(m); k++) {
        uint32_t vert;
        int32_t x, y;
        ck_assert_status(erd_mesh_wedge_vertex(m, k, &vert), ERD_OK);
        ck_assert_status(erd_mesh_vertex(m, vert, &x, &y), ERD_OK);
        v[k] = x < 7 ? 20 : x > 7 ? 220 : 0;
    }
    for (k = 0; k < erd_mesh_wedge_count(m); k++)
        if (v[k] == 0) { /* a vertex on the edge: its wedges take their side */
            uint32_t t, c, w;
            for (t = 0; t < erd_mesh_triangle_count(m); t++)
                for (c = 0; c < 3; c++) {
                    uint32_t tv[3];
                    int32_t x0, y0, x1, y1, x2, y2;
                    ck_assert_status(erd_mesh_corner_wedge(m, t, c, &w), ERD_OK);
                    if (w != k)
                        continue;
                    erd_mesh_triangle(m, t, tv, NULL);
                    erd_mesh_vertex(m, tv[0], &x0, &y0);
                    erd_mesh_vertex(m, tv[1], &x1, &y1);
                    erd_mesh_vertex(m, tv[2], &x2, &y2);
                    v[k] = x0 + x1 + x2 < 21 ? 20 : 220;
                }
        }
    ck_assert_status(erd_mesh_set_wedge_values(m, v, erd_mesh_wedge_count(m)), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, 64, 32, &img), ERD_OK);
    for (j = 0; j < 32; j++)
        for (i = 0; i < 64; i++) {
            uint16_t q = erd_image_cdata(img)[j * 64 + i];
            ck_assert_msg(q == 20 || q == 220, "(%u, %u) is %u", i, j, q);
            ck_assert_uint_eq(q, (i * 16 + 8) < 7 * 64 + 32 ? 20 : 220); /* x < 7: left */
        }
    erd_image_destroy(img);
    /* unconstrained: the same points and values make a ramp */
    erd_mesh_destroy(m);
    m = NULL;
    ck_assert_status(tu_mesh_create(16, 8, 8, 2, xy, 0, NULL, NULL, &m, &err), ERD_OK);
    for (k = 0; k < erd_mesh_wedge_count(m); k++) {
        uint32_t vert;
        int32_t x, y;
        erd_mesh_wedge_vertex(m, k, &vert);
        erd_mesh_vertex(m, vert, &x, &y);
        v[k] = x < 7 ? 20 : 220;
    }
    ck_assert_status(erd_mesh_set_wedge_values(m, v, erd_mesh_wedge_count(m)), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, 64, 32, &img), ERD_OK);
    for (i = 0; i < 64 * 32; i++)
        ramps += erd_image_cdata(img)[i] != 20 && erd_image_cdata(img)[i] != 220;
    ck_assert_uint_gt(ramps, 64);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

/* 1-D domains interpolate along the line at any size; the cross axis
 * repeats; a 1 x 1 domain is its value everywhere. Bad sizes are refused. */
START_TEST(scaled_render_of_one_d_domains)
{
    static const int32_t row[] = {5, 0, 11, 0};
    static const int32_t col[] = {0, 3, 0, 9};
    erd_mesh *m = NULL;
    erd_image *img = NULL, *one = NULL;
    erd_error err;
    uint16_t v[4] = {10, 200, 40, 90};
    uint32_t i, j, n;
    ck_assert_status(tu_mesh_create(30, 1, 8, 2, row, 0, NULL, NULL, &m, &err), ERD_OK);
    ck_assert_status(erd_mesh_set_wedge_values(m, v, 4), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &one), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, 30, 3, &img), ERD_OK);
    for (j = 0; j < 3; j++)
        ck_assert_int_eq(memcmp(erd_image_cdata(img) + 30 * j, erd_image_cdata(one), 60), 0);
    erd_image_destroy(img);
    ck_assert_status(erd_mesh_render_scaled(m, 120, 2, &img), ERD_OK);
    for (i = 0; i < 120; i++) { /* between the neighbours' values along the line */
        int64_t t = ref_position(i, 30, 120);
        uint16_t q = erd_image_cdata(img)[i], lo = 255, hi = 0;
        for (n = 0; n < 30; n++)
            if ((int64_t)n * 65536 >= t - 65536 && (int64_t)n * 65536 <= t + 65536) {
                uint16_t s = erd_image_cdata(one)[n];
                lo = s < lo ? s : lo;
                hi = s > hi ? s : hi;
            }
        ck_assert_msg(q >= lo && q <= hi, "%u: %u not in [%u, %u]", i, q, lo, hi);
        ck_assert_uint_eq(erd_image_cdata(img)[120 + i], q);
    }
    erd_image_destroy(img);
    erd_image_destroy(one);
    erd_mesh_destroy(m);
    ck_assert_status(tu_mesh_create(1, 12, 8, 2, col, 0, NULL, NULL, &m, &err), ERD_OK);
    ck_assert_status(erd_mesh_set_wedge_values(m, v, 4), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &one), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, 5, 12, &img), ERD_OK);
    for (j = 0; j < 12; j++)
        for (i = 0; i < 5; i++)
            ck_assert_uint_eq(erd_image_cdata(img)[j * 5 + i], erd_image_cdata(one)[j]);
    erd_image_destroy(img);
    erd_image_destroy(one);
    erd_mesh_destroy(m);
    ck_assert_status(tu_mesh_create(1, 1, 8, 0, NULL, 0, NULL, NULL, &m, &err), ERD_OK);
    v[0] = 77;
    ck_assert_status(erd_mesh_set_wedge_values(m, v, 1), ERD_OK);
    ck_assert_status(erd_mesh_render_scaled(m, 4, 3, &img), ERD_OK);
    for (i = 0; i < 12; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], 77);
    erd_image_destroy(img);
    img = NULL;
    ck_assert_status(erd_mesh_render_scaled(m, 0, 3, &img), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_render_scaled(m, 3, 65536, &img), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_render_scaled(NULL, 3, 3, &img), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_render_scaled(m, 3, 3, NULL), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(img);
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

/* The renderer's fast path (2-D meshes without a span cache: faces set up
 * a block at a time, runs written in chunks of 8 samples and then 4/2/1
 * stores) writes every pixel, once, with its exact value, and nothing
 * else: render_into images full of 0 and of 0xFFFF give the same image,
 * which follows the literal rule and equals the span path's. Widths on both
 * sides of multiples of 8, two rows or columns, runs of hundreds of pixels
 * (a lattice of corners alone), random and extreme (0 or maxval, 16-bit:
 * the ends of the chunks' biased pack) values, constrained edges. */
START_TEST(fast_render_writes_each_pixel_exactly)
{
    static const uint32_t dims[][2] = {{2, 2}, {3, 2}, {2, 5}, {7, 4},  {8, 3},   {9, 6},
                                       {15, 9}, {16, 2}, {17, 11}, {23, 8}, {24, 24}, {25, 3},
                                       {31, 2}, {33, 17}, {65, 9}, {250, 5}, {5, 250}, {513, 3}};
    uint64_t rng = 4242 + (uint64_t)_i;
    uint32_t d;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        uint32_t w = dims[d][0], h = dims[d][1], bits = (_i + d) % 2 ? 16 : 8, n, i;
        size_t np = (size_t)w * h;
        erd_mesh *m;
        erd_image *a = NULL, *b = NULL, *c = NULL;
        uint16_t *px;
        int cons;
        if (_i % 3 == 0) /* the corners alone: two faces, runs of the whole width */
            m = tm_cdt_mesh(w, h, bits, 0, 0, &rng, &cons);
        else
            m = tm_cdt_mesh(w, h, bits, (uint32_t)(np / (_i % 3 == 1 ? 40 : 6)) + 1,
                            w > 3 && h > 3 ? 3 : 0, &rng, &cons);
        tm_random_values(m, &rng);
        if (_i >= 3) {
            /* every value 0 or maxval */
            uint16_t *v = malloc(sizeof *v * m->nwedges);
            ck_assert(v != NULL);
            for (i = 0; i < m->nwedges; i++)
                v[i] = (uint16_t)(tu_rand_below(&rng, 2) ? m->maxval : 0);
            ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges), ERD_OK);
            free(v);
        }
        ck_assert_ptr_null(m->span_first);
        ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &a), ERD_OK);
        ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &b), ERD_OK);
        px = erd_image_data(a);
        for (i = 0; i < np; i++)
            px[i] = 0;
        px = erd_image_data(b);
        for (i = 0; i < np; i++)
            px[i] = 0xFFFF;
        ck_assert_status(erd_mesh_render_into(m, a), ERD_OK);
        ck_assert_status(erd_mesh_render_into(m, b), ERD_OK);
        ck_assert_msg(memcmp(erd_image_cdata(a), erd_image_cdata(b), np * sizeof(uint16_t)) == 0,
                      "%ux%u: a pixel not written (or written from the image)", w, h);
        check_values(m, a);
        ck_assert_status(erdp_mesh_build_spans(m, 0.0), ERD_OK);
        ck_assert_status(erd_mesh_render(m, &c), ERD_OK);
        ck_assert_msg(memcmp(erd_image_cdata(a), erd_image_cdata(c), np * sizeof(uint16_t)) == 0,
                      "%ux%u: the fast path and the span path differ", w, h);
        n = 0;
        for (i = 0; i < np; i++)
            n += erd_image_cdata(a)[i] > m->maxval;
        ck_assert_uint_eq(n, 0);
        erd_image_destroy(a);
        erd_image_destroy(b);
        erd_image_destroy(c);
        erd_mesh_destroy(m);
    }
}
END_TEST

/* Threads draw disjoint sets of faces, each writing only the pixels it
 * owns: every thread count gives the single-threaded image, grey and
 * colour, with and without the span cache, on the path this build runs.
 * About 14000 faces: every count here splits them. */
START_TEST(threaded_render_is_the_render)
{
    static const uint32_t counts[] = {2, 3, 0};
    uint64_t rng = 77;
    uint32_t ch, k, pass;
    int cons;
    erd_mesh *m = tm_cdt_mesh(300, 200, 8, 7000, 40, &rng, &cons);
    ck_assert_uint_ge(m->nfaces, 3 * 4096);
    for (ch = 1; ch <= 3; ch += 2) {
        erd_image *one = NULL;
        uint32_t c;
        if (ch == 3)
            ck_assert_status(erd_mesh_set_channels(m, 3), ERD_OK);
        for (c = 0; c < ch; c++) {
            uint16_t *v = malloc(sizeof *v * m->nwedges);
            uint32_t i;
            ck_assert(v != NULL);
            for (i = 0; i < m->nwedges; i++)
                v[i] = (uint16_t)tu_rand_below(&rng, 256);
            ck_assert_status(erd_mesh_set_channel_values(m, c, v, m->nwedges), ERD_OK);
            free(v);
        }
        for (pass = 0; pass < 2; pass++) { /* without, then with the span cache */
            if (pass == 1)
                ck_assert_status(erdp_mesh_build_spans(m, 0.0), ERD_OK);
            ck_assert_status(erd_mesh_render(m, &one), ERD_OK);
            for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
                erd_render_options o;
                erd_image *more = NULL;
                size_t n = (size_t)300 * 200 * erd_image_channels(one);
                ck_assert_status(erd_image_create(300, 200, erd_image_channels(one), 8, NULL,
                                                  &more),
                                 ERD_OK);
                erd_render_options_init(&o);
                ck_assert_uint_eq(o.threads, 1);
                o.threads = counts[k];
                ck_assert_status(erd_mesh_render_with(m, more, &o), ERD_OK);
                ck_assert_msg(memcmp(erd_image_cdata(one), erd_image_cdata(more),
                                     n * sizeof(uint16_t)) == 0,
                              "%u channels, span cache %u: %u threads differ from 1", ch, pass,
                              (unsigned)counts[k]);
                erd_image_destroy(more);
            }
            erd_image_destroy(one);
            one = NULL;
            erdp_mesh_drop_spans(m);
        }
    }
    {
        erd_render_options o;
        erd_image *img = NULL;
        ck_assert_status(erd_image_create(300, 200, 3, 8, NULL, &img), ERD_OK);
        memset(&o, 0, sizeof o); /* not initialised: refused */
        ck_assert_status(erd_mesh_render_with(m, img, &o), ERD_E_INVALID_ARG);
        ck_assert_status(erd_mesh_render_with(m, img, NULL), ERD_OK);
        erd_image_destroy(img);
    }
    erd_mesh_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("raster");
    TCase *tc = tcase_create("core");
    tcase_add_loop_test(tc, every_pixel_has_one_owner, 0, 6);
    tcase_add_test(tc, threaded_render_is_the_render);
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
    tcase_add_loop_test(tc, fast_render_writes_each_pixel_exactly, 0, 6);
    tcase_add_loop_test(tc, scaled_render_follows_the_specification, 0, 4);
    tcase_add_loop_test(tc, scaled_render_at_the_mesh_size_is_the_render, 0, 4);
    tcase_add_test(tc, scaled_render_keeps_constrained_edges_sharp);
    tcase_add_test(tc, scaled_render_of_one_d_domains);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
