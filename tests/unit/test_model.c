/* Wedges (counts, canonical numbering), mesh construction and accessors,
 * the three wedge-value methods and their guarantees. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "analysis/mmsodd.h"
#include "fit/fit.h"
#include "fit/fit_sparse.h"
#include "model/raster.h"
#include "model/wedges.h"
#include "model_testmesh.h"

/* ---------------------------------------------------------------- wedges */

START_TEST(direction_order_is_exact_angle_order)
{
    static const int32_t d[][2] = {{1, 0}, {5, 1}, {1, 1}, {1, 7}, {0, 1}, {-1, 3}, {-1, 0},
                                   {-4, -1}, {-1, -1}, {0, -1}, {3, -1}, {65535, -1}};
    size_t i, j, n = sizeof d / sizeof d[0];
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            ck_assert_msg(erdp_dir_less(d[i][0], d[i][1], d[j][0], d[j][1]) == (i < j),
                          "directions %zu and %zu", i, j);
}
END_TEST

/* Interior vertex (2,2) of a 5x5 square with 8 fan triangles to the ring. */
static const int32_t fan_xy[] = {2, 2, 0, 0, 2, 0, 4, 0, 4, 2, 4, 4, 2, 4, 0, 4, 0, 2};
static const uint32_t fan_tri[] = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5,
                                   0, 5, 6, 0, 6, 7, 0, 7, 8, 0, 8, 1};

/* The wedge of vertex v seen by the triangle that has v and the vertices
 * a and b (in any order). */
static uint32_t wedge_at(const erd_mesh *m, uint32_t v, uint32_t a, uint32_t b)
{
    uint32_t t, i, has;
    for (t = 0; t < m->ntris; t++) {
        has = 0;
        for (i = 0; i < 3; i++) {
            uint32_t u = m->tri_v[3 * t + i];
            has |= (u == v) | ((u == a) << 1) | ((u == b) << 2);
        }
        if (has == 7)
            for (i = 0; i < 3; i++)
                if (m->tri_v[3 * t + i] == v) {
                    uint32_t w = UINT32_MAX;
                    ck_assert_status(erd_mesh_corner_wedge(m, t, i, &w), ERD_OK);
                    return w;
                }
    }
    ck_abort_msg("no triangle (%u,%u,%u)", v, a, b);
    return 0;
}

START_TEST(interior_vertex_wedge_counts)
{
    /* constrained spokes from the centre: c = 0..4 gives 1, 1, 2, 3, 4 wedges */
    static const uint32_t spokes[] = {0, 4, 0, 2, 0, 6, 0, 8};
    static const uint32_t expect[] = {1, 1, 2, 3, 4};
    uint32_t c;
    for (c = 0; c <= 4; c++) {
        erd_mesh *m = tm_mesh_from(5, 5, 8, 9, fan_xy, 8, fan_tri, c, spokes);
        uint32_t first = 99, count = 99;
        ck_assert_status(erd_mesh_vertex_wedges(m, 0, &first, &count), ERD_OK);
        ck_assert_uint_eq(first, 0);
        ck_assert_msg(count == expect[c], "c=%u: %u wedges", c, count);
        ck_assert_uint_eq(erd_mesh_constrained_edge_count(m), c);
        erd_mesh_destroy(m);
    }
}
END_TEST

START_TEST(interior_vertex_wedge_numbering)
{
    /* spokes to (4,2) angle 0, (2,0) angle 3pi/2, (2,4) angle pi/2 (y down):
     * wedge 0 begins at the +x spoke and runs CCW (towards +y) */
    static const uint32_t spokes[] = {0, 2, 0, 6, 0, 4};
    erd_mesh *m = tm_mesh_from(5, 5, 8, 9, fan_xy, 8, fan_tri, 3, spokes);
    /* from (4,2)=v4 CCW: faces (4,5),(5,6) are wedge 0; (6,7),(7,8),(8,1),(1,2)
     * wedge 1; (2,3),(3,4) wedge 2 */
    ck_assert_uint_eq(wedge_at(m, 0, 4, 5), 0);
    ck_assert_uint_eq(wedge_at(m, 0, 5, 6), 0);
    ck_assert_uint_eq(wedge_at(m, 0, 6, 7), 1);
    ck_assert_uint_eq(wedge_at(m, 0, 8, 1), 1);
    ck_assert_uint_eq(wedge_at(m, 0, 1, 2), 1);
    ck_assert_uint_eq(wedge_at(m, 0, 2, 3), 2);
    ck_assert_uint_eq(wedge_at(m, 0, 3, 4), 2);
    ck_assert_uint_eq(m->wedge_from[0], 4);
    ck_assert_uint_eq(m->wedge_to[0], 6);
    ck_assert_uint_eq(m->wedge_from[2], 2);
    ck_assert_uint_eq(m->wedge_to[2], 4);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(hull_vertex_wedge_counts_and_numbering)
{
    /* hull vertex h = (4,0) of a 9x5 domain with interior edges to (0,4),
     * (4,4), (8,4): c = 0, 1, 2 constrained gives 1, 2, 3 wedges */
    static const int32_t xy[] = {4, 0, 0, 0, 8, 0, 8, 4, 4, 4, 0, 4};
    static const uint32_t tri[] = {0, 1, 5, 0, 5, 4, 0, 4, 3, 0, 3, 2};
    static const uint32_t cons[] = {0, 4, 0, 5, 0, 3};
    static const uint32_t expect[] = {1, 2, 3, 4};
    uint32_t c, v;
    for (c = 0; c <= 3; c++) {
        erd_mesh *m = tm_mesh_from(9, 5, 8, 6, xy, 4, tri, c, cons);
        uint32_t count = 0;
        ck_assert_status(erd_mesh_vertex_wedges(m, 0, NULL, &count), ERD_OK);
        ck_assert_msg(count == expect[c], "c=%u: %u wedges", c, count);
        if (c == 1) {
            /* hull edges from h: to (8,0) angle 0, to (0,0) angle pi; the fan
             * runs CCW from the +x hull edge: wedge 0 = faces towards (8,4) */
            ck_assert_uint_eq(wedge_at(m, 0, 3, 2), m->vert_wfirst[0]);
            ck_assert_uint_eq(wedge_at(m, 0, 4, 3), m->vert_wfirst[0]);
            ck_assert_uint_eq(wedge_at(m, 0, 5, 4), m->vert_wfirst[0] + 1);
            ck_assert_uint_eq(wedge_at(m, 0, 1, 5), m->vert_wfirst[0] + 1);
            /* (4,4) is a hull vertex with one constrained edge: two wedges */
            ck_assert_status(erd_mesh_vertex_wedges(m, 4, NULL, &count), ERD_OK);
            ck_assert_uint_eq(count, 2);
            ck_assert_uint_eq(erd_mesh_multi_wedge_vertex_count(m), 2);
        }
        /* the global order is by vertex, then CCW number */
        for (v = 0; v < 6; v++) {
            uint32_t first, n, k, vv;
            ck_assert_status(erd_mesh_vertex_wedges(m, v, &first, &n), ERD_OK);
            for (k = first; k < first + n; k++) {
                ck_assert_status(erd_mesh_wedge_vertex(m, k, &vv), ERD_OK);
                ck_assert_uint_eq(vv, v);
            }
        }
        erd_mesh_destroy(m);
    }
}
END_TEST

START_TEST(corner_vertex_with_one_constraint_has_two_wedges)
{
    static const int32_t xy[] = {0, 0, 6, 0, 6, 6, 0, 6};
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3}, cons[] = {0, 2};
    erd_mesh *m = tm_mesh_from(7, 7, 8, 4, xy, 2, tri, 1, cons);
    uint32_t n;
    ck_assert_status(erd_mesh_vertex_wedges(m, 0, NULL, &n), ERD_OK);
    ck_assert_uint_eq(n, 2);
    ck_assert_status(erd_mesh_vertex_wedges(m, 1, NULL, &n), ERD_OK);
    ck_assert_uint_eq(n, 1);
    /* at (0,0) the fan runs from the +x hull edge: face (0,1,2) is wedge 0 */
    ck_assert_uint_eq(wedge_at(m, 0, 1, 2), 0);
    ck_assert_uint_eq(wedge_at(m, 0, 2, 3), 1);
    /* at (6,6) the boundary edges point to (0,6) (angle pi), (0,0) (5pi/4)
     * and (6,0) (3pi/2); wedges begin at the (6,0) hull edge and at the
     * diagonal: the diagonal has the smaller angle, so face (0,2,3) is
     * wedge 0 of vertex 2 */
    ck_assert_uint_eq(wedge_at(m, 2, 0, 3), m->vert_wfirst[2]);
    ck_assert_uint_eq(wedge_at(m, 2, 0, 1), m->vert_wfirst[2] + 1);
    erd_mesh_destroy(m);
}
END_TEST

/* On CDT meshes: the wedge count of every vertex follows from its
 * constrained edges (interior: c <= 1 -> 1, else c; hull: interior c + 1),
 * every corner sees a wedge of its own vertex, and corners of one vertex
 * that share an unconstrained edge see the same wedge. */
START_TEST(wedge_counts_follow_the_constraints_on_cdts)
{
    uint64_t rng = 606 + (uint64_t)_i;
    int cons;
    erd_mesh *m = tm_cdt_mesh(50, 40, 8, 40, 6, &rng, &cons);
    uint32_t *c_int = calloc(m->nverts, sizeof(uint32_t)), v, t, i, total = 0;
    for (t = 0; t < m->ntris; t++)
        for (i = 0; i < 3; i++) {
            uint32_t a = m->tri_v[3 * t + i], b = m->tri_v[3 * t + (i + 1) % 3], w;
            const int32_t *pa = m->vxy + 2 * a, *pb = m->vxy + 2 * b;
            int border = (pa[0] == pb[0] && (pa[0] == 0 || pa[0] == 49)) ||
                         (pa[1] == pb[1] && (pa[1] == 0 || pa[1] == 39));
            /* an interior edge {a,b} is the half-edge a->b in one
             * triangle and b->a in the other: one count at each end */
            if (((m->tri_cons[t] >> i) & 1u) && !border)
                c_int[a]++;
            ck_assert_status(erd_mesh_corner_wedge(m, t, i, &w), ERD_OK);
            ck_assert_uint_eq(m->wedge_vert[w], a);
        }
    for (v = 0; v < m->nverts; v++) {
        const int32_t *p = m->vxy + 2 * v;
        int hull = p[0] == 0 || p[1] == 0 || p[0] == 49 || p[1] == 39;
        uint32_t n, expect;
        ck_assert_status(erd_mesh_vertex_wedges(m, v, NULL, &n), ERD_OK);
        expect = hull ? c_int[v] + 1 : (c_int[v] <= 1 ? 1 : c_int[v]);
        ck_assert_msg(n == expect, "vertex %u (%d,%d): %u wedges, expected %u", v, p[0], p[1], n, expect);
        total += n;
    }
    ck_assert_uint_eq(total, erd_mesh_wedge_count(m));
    free(c_int);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(create_with_values_and_clone)
{
    static const int32_t xy[] = {3, 3, 20, 4, 12, 15, 5, 14, 12, 2};
    static const uint32_t segs[] = {0, 2, 2, 1};
    erd_mesh *m = NULL, *d = NULL, *c = NULL;
    erd_image *a = NULL, *b = NULL;
    erd_error err;
    erd_status st;
    uint16_t *vals;
    uint32_t k, ns = 2;
    uint64_t rng = 9;
    st = tu_mesh_create(24, 18, 8, 5, xy, ns, segs, NULL, &m, &err);
    ck_assert_msg(st == ERD_OK, "%s", err.message);
    ck_assert_uint_eq(erd_mesh_constrained_edge_count(m), 2);
    ck_assert_uint_ge(erd_mesh_multi_wedge_vertex_count(m), 1);
    ck_assert_uint_eq(erd_mesh_vertex_count(m), 9);
    tm_random_values(m, &rng);
    vals = malloc(sizeof(uint16_t) * erd_mesh_wedge_count(m));
    ck_assert_status(erd_mesh_get_wedge_values(m, vals, erd_mesh_wedge_count(m)), ERD_OK);
    ck_assert_status(tu_mesh_create_with_values(24, 18, 8, 5, xy, ns, segs, vals,
                                                 erd_mesh_wedge_count(m), NULL, &d, &err), ERD_OK);
    ck_assert_status(tu_mesh_create_with_values(24, 18, 8, 5, xy, ns, segs, vals,
                                                 erd_mesh_wedge_count(m) - 1, NULL, &c, &err),
                     ERD_E_INVALID_ARG);
    ck_assert(c == NULL);
    ck_assert_status(erd_mesh_render(m, &a), ERD_OK);
    ck_assert_status(erd_mesh_render(d, &b), ERD_OK);
    ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), 24 * 18 * sizeof(uint16_t));
    erd_image_destroy(b);
    ck_assert_status(erd_mesh_clone(d, &c), ERD_OK);
    erd_mesh_destroy(d);
    ck_assert_status(erd_mesh_render(c, &b), ERD_OK);
    ck_assert_mem_eq(erd_image_cdata(a), erd_image_cdata(b), 24 * 18 * sizeof(uint16_t));
    ck_assert(erd_mesh_cdt(c) != NULL);
    ck_assert_uint_eq(erd_cdt_vertex_count(erd_mesh_cdt(c)), 9);
    for (k = 0; k < erd_mesh_wedge_count(c); k++)
        ck_assert_uint_eq(erd_mesh_wedge_values(c)[k], vals[k]);
    ck_assert_status(tu_mesh_create(24, 18, 8, 1, xy, 0, NULL, NULL, NULL, &err), ERD_E_INVALID_ARG);
    {
        static const int32_t out_xy[] = {30, 3};
        ck_assert_status(tu_mesh_create(24, 18, 8, 1, out_xy, 0, NULL, NULL, &d, &err),
                         ERD_E_OUT_OF_DOMAIN);
    }
    free(vals);
    erd_image_destroy(a);
    erd_image_destroy(b);
    erd_mesh_destroy(c);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(wedge_values_are_checked)
{
    uint64_t rng = 1;
    erd_mesh *m = tm_trap_mesh(20, 20, 8, 4, 4, 30, &rng);
    uint16_t *v = calloc(m->nwedges + 1, sizeof(uint16_t));
    uint16_t small[1];
    ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges + 1), ERD_E_INVALID_ARG);
    v[1] = 256;
    ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges), ERD_E_INVALID_ARG);
    ck_assert(strstr(erd_mesh_last_error(m), "exceeds") != NULL);
    v[1] = 255;
    ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges), ERD_OK);
    ck_assert_status(erd_mesh_get_wedge_values(m, small, 1), ERD_E_BUFFER_TOO_SMALL);
    memset(v, 0, sizeof(uint16_t) * m->nwedges);
    ck_assert_status(erd_mesh_get_wedge_values(m, v, m->nwedges), ERD_OK);
    ck_assert_uint_eq(v[1], 255);
    ck_assert_status(erd_mesh_corner_wedge(m, m->ntris, 0, &m->nwedges), ERD_E_INVALID_ARG);
    free(v);
    erd_mesh_destroy(m);
}
END_TEST

/* ------------------------------------------------------------- fitting */

/* Brute-force gradient of SE at real wedge values u: g_k = sum over pixels
 * of (model - phi) * lambda_k, with the literal ownership rule. */
static void brute_gradient(const erd_mesh *m, const erd_image *img, const double *u, double *g)
{
    uint32_t x, y, k;
    for (k = 0; k < m->nwedges; k++)
        g[k] = 0.0;
    for (y = 0; y < m->height; y++)
        for (x = 0; x < m->width; x++) {
            uint32_t f = 0;
            double lam[3], val = 0.0, D;
            const int32_t *P[3];
            ck_assert_uint_eq(tm_owner_count(m, (int32_t)x, (int32_t)y, &f), 1);
            for (k = 0; k < 3; k++)
                P[k] = m->vxy + 2 * m->face_v[3 * f + k];
            D = (double)((P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[1][1] - P[0][1]) * (P[2][0] - P[0][0]));
            for (k = 0; k < 3; k++) {
                const int32_t *a = P[(k + 1) % 3], *b = P[(k + 2) % 3];
                lam[k] = (double)((b[0] - a[0]) * ((int32_t)y - a[1]) - (b[1] - a[1]) * ((int32_t)x - a[0])) / D;
                val += lam[k] * u[m->face_w[3 * f + k]];
            }
            val -= erd_image_cdata(img)[y * m->width + x];
            for (k = 0; k < 3; k++)
                g[m->face_w[3 * f + k]] += val * lam[k];
        }
}

/* A fit that needs no se_unrounded streams the moments a block of faces
 * at a time into the normal equations (and the paper's prior): the values
 * and the exact errors are those of the fit that holds every face's
 * moments. A mesh of several blocks (more than 16384 faces), constrained
 * edges (multi-wedge vertices) included, 1 and 2 threads. */
START_TEST(streamed_moments_give_the_same_joint_fit)
{
    uint64_t rng = 77;
    int constrained = 0;
    erd_mesh *m = tm_cdt_mesh(500, 400, 8, 90000, 40, &rng, &constrained);
    erd_image *img = tm_synthetic_image(500, 400, 8, &rng);
    uint32_t nw, t;
    uint16_t *want;
    double *uw, *us;
    ck_assert_ptr_nonnull(m);
    ck_assert(constrained);
    ck_assert_uint_gt(erd_mesh_triangle_count(m), 2 * 16384);
    nw = erd_mesh_wedge_count(m);
    want = malloc((size_t)nw * sizeof *want);
    uw = malloc((size_t)nw * sizeof *uw);
    us = malloc((size_t)nw * sizeof *us);
    ck_assert_ptr_nonnull(want);
    ck_assert_ptr_nonnull(uw);
    ck_assert_ptr_nonnull(us);
    for (t = 1; t <= 2; t++) {
        erd_fit_options o;
        erd_fit_report whole, streamed;
        erd_fit_options_init(&o);
        o.threads = t;
        o.value_step = 2;
        erd_fit_report_init(&whole);
        erd_fit_report_init(&streamed);
        ck_assert_status(erdp_mesh_fit_core(m, img, 0, &o, &whole, uw, 0, NULL, NULL), ERD_OK);
        memcpy(want, erd_mesh_wedge_values(m), (size_t)nw * sizeof *want);
        ck_assert_status(erdp_mesh_fit_core(m, img, 0, &o, &streamed, us,
                                            ERDP_FIT_NO_UNROUNDED, NULL, NULL),
                         ERD_OK);
        /* the real solution too, bit for bit: the ridge pulls it towards
         * the prior, so a prior summed from fewer faces would show */
        ck_assert_msg(memcmp(uw, us, (size_t)nw * sizeof *uw) == 0,
                      "%u threads: the streamed moments give another solution", (unsigned)t);
        ck_assert_msg(memcmp(want, erd_mesh_wedge_values(m), (size_t)nw * sizeof *want) == 0,
                      "%u threads: the streamed moments give other values", (unsigned)t);
        ck_assert_msg(streamed.se_final == whole.se_final &&
                          streamed.se_rounded == whole.se_rounded &&
                          streamed.iterations == whole.iterations &&
                          streamed.refined == whole.refined &&
                          streamed.empty_wedges == whole.empty_wedges,
                      "%u threads: se %llu streamed, %llu whole", (unsigned)t,
                      (unsigned long long)streamed.se_final,
                      (unsigned long long)whole.se_final);
        ck_assert(whole.se_unrounded >= 0.0);
        ck_assert(streamed.se_unrounded == -1.0); /* not wanted, not computed */
    }
    free(want);
    free(uw);
    free(us);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

/* values of the default MMSODD map of an image, made on demand */
typedef struct value_src {
    const erd_image *img;
    uint32_t calls;
} value_src;

static erd_status make_value(const void *ctx, uint32_t x, uint32_t y, float *v)
{
    value_src *r = (value_src *)(uintptr_t)ctx;
    r->calls++;
    return erdp_mmsodd_at(erd_image_cdata(r->img), erd_image_width(r->img),
                          erd_image_height(r->img), NULL, x, y, v);
}

/* A fit without the MMSODD map but with its values on demand gives the fit
 * with the map: the paper's prior of wedges no face gives a value (the
 * line-search fallback of JOINT_LS and FACE_LS) and the whole line search. */
START_TEST(fits_read_mmsodd_values_on_demand_as_the_map)
{
    static const erd_wedge_method methods[] = {ERD_WEDGES_JOINT_LS, ERD_WEDGES_FACE_LS,
                                               ERD_WEDGES_LINE_SEARCH};
    uint64_t rng = 4242;
    int constrained = 0;
    erd_mesh *m = tm_cdt_mesh(120, 90, 8, 4000, 60, &rng, &constrained);
    erd_image *img = tm_synthetic_image(120, 90, 8, &rng);
    erd_allocator a;
    float *map = NULL;
    value_src src;
    erdp_mm_source source;
    uint32_t nw, k;
    uint16_t *want;
    erdp_allocator_resolve(NULL, &a);
    ck_assert_ptr_nonnull(m);
    ck_assert_status(erdp_mmsodd(img, NULL, &a, &map), ERD_OK);
    nw = erd_mesh_wedge_count(m);
    want = malloc((size_t)nw * sizeof *want);
    ck_assert_ptr_nonnull(want);
    src.img = img;
    source.at = make_value;
    source.ctx = &src;
    for (k = 0; k < sizeof methods / sizeof methods[0]; k++) {
        erd_fit_options o;
        erd_fit_report r1, r2;
        erd_fit_options_init(&o);
        o.method = methods[k];
        o.all_free = 0; /* the paper's rule: its prior fixes more wedges */
        o.mmsodd = map;
        erd_fit_report_init(&r1);
        erd_fit_report_init(&r2);
        ck_assert_status(erdp_mesh_fit_core(m, img, 0, &o, &r1, NULL, 0, NULL, NULL), ERD_OK);
        memcpy(want, erd_mesh_wedge_values(m), (size_t)nw * sizeof *want);
        if (methods[k] != ERD_WEDGES_LINE_SEARCH)
            ck_assert_msg(r1.empty_wedges > 0, "method %d: no wedge reads the map here",
                          (int)methods[k]);
        o.mmsodd = NULL;
        src.calls = 0;
        ck_assert_status(erdp_mesh_fit_core(m, img, 0, &o, &r2, NULL, 0, NULL, &source), ERD_OK);
        ck_assert_uint_gt(src.calls, 0);
        ck_assert_msg(memcmp(want, erd_mesh_wedge_values(m), (size_t)nw * sizeof *want) == 0,
                      "method %d: the values on demand give other values than the map", (int)methods[k]);
        ck_assert(r2.se_final == r1.se_final && r2.empty_wedges == r1.empty_wedges);
    }
    free(want);
    erdp_free(&a, map);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(joint_ls_gradient_vanishes)
{
    uint64_t rng = 1234 + (uint64_t)_i;
    erd_mesh *m = tm_trap_mesh(64, 48, 8, 9, 8, 30, &rng);
    erd_image *img = tm_synthetic_image(64, 48, 8, &rng);
    double *u = malloc(sizeof(double) * m->nwedges), *g = malloc(sizeof(double) * m->nwedges);
    double gmax = 0.0;
    erd_fit_options o;
    erd_fit_report r;
    uint32_t k;
    erd_fit_options_init(&o);
    erd_fit_report_init(&r);
    ck_assert_status(erdp_mesh_fit_core(m, img, 0, &o, &r, u, 0, NULL, NULL), ERD_OK);
    brute_gradient(m, img, u, g);
    /* N_kk from the moments: wedges with N_kk < 0.25 carry the ridge
     * (docs/algorithms.md 8.6) by design and are left out */
    {
        erdp_moments mo;
        double *nkk = calloc(m->nwedges, sizeof(double));
        uint32_t f, i;
        ck_assert_status(erdp_moments_compute(m, erd_image_cdata(img), &m->alloc, 1, &mo), ERD_OK);
        for (f = 0; f < m->nfaces; f++) {
            double M[9];
            erdp_moments_m(&mo, f, M);
            for (i = 0; i < 3; i++)
                nkk[m->face_w[3 * f + i]] += M[4 * i];
        }
        for (k = 0; k < m->nwedges; k++)
            if (nkk[k] >= 0.25 && fabs(g[k]) > gmax)
                gmax = fabs(g[k]);
        erdp_moments_free(&mo, &m->alloc);
        free(nkk);
    }
    ck_assert_msg(gmax < 1e-3 * 255.0, "max |gradient| = %g after %u CG iterations", gmax, r.iterations);
    ck_assert_uint_lt(r.iterations, 500);
    free(u);
    free(g);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(joint_ls_beats_face_ls_and_refinement_never_hurts)
{
    uint64_t rng = 4321 + (uint64_t)_i;
    uint32_t w = 80 + 7 * (uint32_t)_i, h = 60;
    int cons;
    erd_mesh *m = _i < 2 ? tm_trap_mesh(w, h, 8, 11, 9, 35, &rng)
                         : tm_cdt_mesh(w, h, 8, 90, 8, &rng, &cons);
    erd_image *img = tm_synthetic_image(w, h, 8, &rng);
    erd_fit_options o;
    erd_fit_report face, multi, all, noref;
    uint64_t se;
    erd_fit_options_init(&o);
    o.method = ERD_WEDGES_FACE_LS;
    erd_fit_report_init(&face);
    ck_assert_status(erd_mesh_fit_report(m, img, &o, &face), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
    ck_assert_uint_eq(se, face.se_final);

    o.method = ERD_WEDGES_JOINT_LS;
    o.all_free = 0;
    erd_fit_report_init(&multi);
    ck_assert_status(erd_mesh_fit_report(m, img, &o, &multi), ERD_OK);
    o.all_free = 1;
    erd_fit_report_init(&all);
    ck_assert_status(erd_mesh_fit_report(m, img, &o, &all), ERD_OK);
    ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
    ck_assert_uint_eq(se, all.se_final);
    o.refine = 0;
    erd_fit_report_init(&noref);
    ck_assert_status(erd_mesh_fit_report(m, img, &o, &noref), ERD_OK);

    ck_assert_msg(multi.se_unrounded <= face.se_unrounded * (1 + 1e-12),
                  "joint (multi) %.6f > face LS %.6f", multi.se_unrounded, face.se_unrounded);
    ck_assert_msg(all.se_unrounded <= multi.se_unrounded * (1 + 1e-12),
                  "joint (all) %.6f > joint (multi) %.6f", all.se_unrounded, multi.se_unrounded);
    ck_assert_uint_le(all.se_final, all.se_rounded);
    ck_assert_uint_le(multi.se_final, multi.se_rounded);
    ck_assert_uint_eq(noref.se_final, noref.se_rounded);
    ck_assert_uint_eq(noref.se_rounded, all.se_rounded);
    ck_assert_uint_le(all.se_final, noref.se_final);
    /* the rounded values cost little compared with the real optimum */
    ck_assert((double)all.se_final >= all.se_unrounded * (1 - 1e-9) - 1e-6);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(joint_ls_recovers_rendered_values)
{
    uint64_t rng = 777 + (uint64_t)_i;
    uint32_t bits = _i % 2 ? 12 : 8, f, k;
    /* cells of about 19 x 14 pixels: every face owns >= ~20 pixels */
    erd_mesh *m = tm_regular_mesh(96, 72, bits, 6, 6, 40, &rng);
    erd_image *img = NULL;
    uint16_t *truth = malloc(sizeof(uint16_t) * m->nwedges);
    erdp_moments mo;
    erd_fit_report r;
    double psnr;
    tm_random_values(m, &rng);
    memcpy(truth, m->values, sizeof(uint16_t) * m->nwedges);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    ck_assert_status(erdp_moments_compute(m, erd_image_cdata(img), &m->alloc, 1, &mo), ERD_OK);
    for (f = 0; f < m->nfaces; f++)
        if (mo.n[f] < 20)
            break;
    ck_assert_msg(f == m->nfaces, "premise: face %u owns only %u pixels", f, f < m->nfaces ? mo.n[f] : 0);
    erdp_moments_free(&mo, &m->alloc);
    memset(m->values, 0, sizeof(uint16_t) * m->nwedges);
    erd_fit_report_init(&r);
    ck_assert_status(erd_mesh_fit_report(m, img, NULL, &r), ERD_OK);
    for (k = 0; k < m->nwedges; k++)
        ck_assert_msg(m->values[k] == truth[k], "wedge %u: %u, truth %u", k, m->values[k], truth[k]);
    ck_assert_status(erd_mesh_psnr(m, img, &psnr), ERD_OK);
    ck_assert(isinf(psnr));
    ck_assert_uint_eq(r.se_final, 0);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
    free(truth);
}
END_TEST

START_TEST(face_ls_recovers_rendered_values)
{
    uint64_t rng = 31337 + (uint64_t)_i;
    erd_mesh *m = tm_regular_mesh(96, 72, 8, 6, 6, 40, &rng);
    erd_image *img = NULL;
    uint16_t *truth = malloc(sizeof(uint16_t) * m->nwedges);
    erd_fit_options o;
    uint32_t k, bad = 0;
    uint64_t se;
    tm_random_values(m, &rng);
    memcpy(truth, m->values, sizeof(uint16_t) * m->nwedges);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    erd_fit_options_init(&o);
    o.method = ERD_WEDGES_FACE_LS;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_OK);
    for (k = 0; k < m->nwedges; k++)
        bad += m->values[k] != truth[k];
    ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
    /* single-wedge vertices are exact (phi(v)); fitted corners round back */
    ck_assert_msg(bad == 0, "%u of %u wedges differ", bad, m->nwedges);
    ck_assert_uint_eq(se, 0);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
    free(truth);
}
END_TEST

START_TEST(line_search_picks_the_largest_mmsodd)
{
    /* one constrained spoke pair through the centre of the 5x5 fan: the
     * centre has 2 wedges; the bisector of the wedge from (4,2) (angle 0) to
     * (0,2) (angle pi) points to +y: candidates (2,3) and (2,4) */
    static const uint32_t spokes[] = {0, 4, 0, 8};
    erd_mesh *m = tm_mesh_from(5, 5, 8, 9, fan_xy, 8, fan_tri, 2, spokes);
    erd_image *img = NULL;
    float map[25];
    erd_fit_options o;
    uint16_t *d;
    uint32_t i, w0;
    ck_assert_status(erd_image_create(5, 5, 1, 8, NULL, &img), ERD_OK);
    d = erd_image_data(img);
    for (i = 0; i < 25; i++) {
        d[i] = (uint16_t)(10 * i);
        map[i] = 0.0f;
    }
    map[4 * 5 + 2] = 5.0f; /* (2,4) */
    map[3 * 5 + 2] = 1.0f; /* (2,3) */
    map[1 * 5 + 2] = 9.0f; /* (2,1): the other wedge's best */
    erd_fit_options_init(&o);
    o.method = ERD_WEDGES_LINE_SEARCH;
    o.mmsodd = map;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_OK);
    w0 = wedge_at(m, 0, 5, 6);
    ck_assert_uint_eq(m->values[w0], d[4 * 5 + 2]);
    ck_assert_uint_eq(m->values[wedge_at(m, 0, 1, 2)], d[1 * 5 + 2]);
    /* single-wedge vertices take phi(v) */
    ck_assert_uint_eq(m->values[m->vert_wfirst[1]], d[0]);
    ck_assert_uint_eq(m->values[m->vert_wfirst[5]], d[24]);
    /* the computed MMSODD map works too */
    o.mmsodd = NULL;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_OK);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(fit_on_one_d_domain)
{
    static const int32_t xy[] = {0, 0, 30, 0, 9, 0, 20, 0};
    erd_mesh *m = NULL;
    erd_image *img = NULL;
    erd_error err;
    uint16_t vals[4] = {10, 200, 90, 30}, truth[4];
    double psnr;
    ck_assert_status(erdp_mesh_build(31, 1, 8, 4, xy, 0, NULL, NULL, NULL, NULL, NULL, &m, &err), ERD_OK);
    ck_assert_status(erd_mesh_set_wedge_values(m, vals, 4), ERD_OK);
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    memcpy(truth, vals, sizeof vals);
    memset(m->values, 0, sizeof vals);
    ck_assert_status(erd_mesh_fit(m, img, NULL), ERD_OK);
    ck_assert_mem_eq(m->values, truth, sizeof truth);
    ck_assert_status(erd_mesh_psnr(m, img, &psnr), ERD_OK);
    ck_assert(isinf(psnr));
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(paper_literal_rule_fixes_border_vertices_with_one_constraint)
{
    /* corner (0,0) with the constrained diagonal: two wedges; the literal
     * rule treats it as single-valued, so FACE_LS gives both phi(v) */
    static const int32_t xy[] = {0, 0, 12, 0, 12, 12, 0, 12};
    static const uint32_t tri[] = {0, 1, 2, 0, 2, 3}, cons[] = {0, 2};
    erd_mesh *m = tm_mesh_from(13, 13, 8, 4, xy, 2, tri, 1, cons);
    uint64_t rng = 12;
    erd_image *img = tm_synthetic_image(13, 13, 8, &rng);
    erd_fit_options o;
    uint16_t phi0 = erd_image_cdata(img)[0];
    erd_fit_options_init(&o);
    o.method = ERD_WEDGES_FACE_LS;
    o.paper_literal_wedge_rule = 1;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_OK);
    ck_assert_uint_eq(m->values[0], phi0);
    ck_assert_uint_eq(m->values[1], phi0);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(inconsistent_triangles_are_rejected)
{
    static const int32_t xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 2, 2};
    /* two triangles overlapping along the same directed edge */
    static const uint32_t bad[] = {0, 1, 2, 0, 1, 4, 0, 2, 3};
    static const uint32_t flat[] = {0, 1, 1};
    erd_mesh *m = NULL;
    erd_error err;
    ck_assert_status(erdp_mesh_build(5, 5, 8, 5, xy, 3, bad, NULL, NULL, NULL, NULL, &m, &err),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erdp_mesh_build(5, 5, 8, 5, xy, 1, flat, NULL, NULL, NULL, NULL, &m, &err),
                     ERD_E_INVALID_ARG);
    ck_assert(m == NULL);
}
END_TEST

/* Allocation failures anywhere give ERD_E_NOMEM (or, inside the CDT, its
 * status), leave nothing allocated, and leave the wedge values as they were. */
START_TEST(allocation_failures_are_clean)
{
    static const int32_t xy[] = {3, 3, 20, 4, 12, 15, 5, 14, 12, 2, 17, 11};
    static const uint32_t segs[] = {0, 2, 2, 1, 3, 2};
    long k, created = 0, fitted = 0;
    int untouched = 0; /* a run in which the failing call was never reached */
    uint64_t rng = 3;
    erd_image *img = tm_synthetic_image(24, 18, 8, &rng);
    /* Fail call k of create + fit for every k, until k is past the last call
     * (some failures are recovered from, so a success does not end it). */
    for (k = 0; k < 2000 && !untouched; k++) {
        tu_alloc_counter f;
        erd_allocator a = tu_allocator(&f);
        erd_mesh *m = NULL;
        erd_error err;
        erd_status st;
        tu_alloc_counter_init(&f);
        f.fail_at = k; /* only call k fails */
        st = tu_mesh_create(24, 18, 8, 6, xy, 3, segs, &a, &m, &err);
        if (st != ERD_OK) {
            ck_assert_msg(st == ERD_E_NOMEM, "failure %ld: %s: %s", k, erd_status_name(st), err.message);
            ck_assert(m == NULL);
            ck_assert_int_eq(f.live, 0);
            continue;
        }
        created++;
        {
            uint16_t before[64];
            uint32_t n = erd_mesh_wedge_count(m);
            erd_fit_options o;
            ck_assert_uint_le(n, 64);
            tm_random_values(m, &rng);
            memcpy(before, erd_mesh_wedge_values(m), n * sizeof(uint16_t));
            erd_fit_options_init(&o);
            st = erd_mesh_fit(m, img, &o);
            if (st == ERD_OK)
                fitted++;
            else {
                ck_assert_msg(st == ERD_E_NOMEM, "fit failure: %s", erd_status_name(st));
                ck_assert_mem_eq(before, erd_mesh_wedge_values(m), n * sizeof(uint16_t));
            }
        }
        erd_mesh_destroy(m);
        ck_assert_int_eq(f.live, 0);
        untouched = f.calls <= k;
    }
    ck_assert_msg(untouched, "still failing after %ld allocations", k);
    ck_assert(created > 0 && fitted > 0);
    erd_image_destroy(img);
}
END_TEST

/* value_step s: every method stores grid values min(q*s, maxv); the joint
 * fit on the grid is no worse than rounding its step-1 values to the grid
 * (the grid refinement starts there and only accepts exact improvements). */
START_TEST(fit_on_a_value_grid)
{
    static const uint32_t steps[] = {2, 7, 10, 64};
    uint64_t rng = 77 + (uint64_t)_i;
    int cons;
    erd_mesh *m = tm_cdt_mesh(90, 70, 8, 120, 8, &rng, &cons);
    erd_image *img = tm_synthetic_image(90, 70, 8, &rng);
    erd_fit_options o;
    erd_fit_report rep;
    uint32_t s = steps[_i], K = erd_mesh_wedge_count(m), k, qmax = (255 + s / 2) / s;
    erd_wedge_method methods[3] = {ERD_WEDGES_LINE_SEARCH, ERD_WEDGES_FACE_LS,
                                   ERD_WEDGES_JOINT_LS};
    int mi;
    for (mi = 0; mi < 3; mi++) {
        const uint16_t *v;
        erd_fit_options_init(&o);
        o.method = methods[mi];
        o.value_step = s;
        erd_fit_report_init(&rep);
        ck_assert_status(erd_mesh_fit_report(m, img, &o, &rep), ERD_OK);
        v = erd_mesh_wedge_values(m);
        for (k = 0; k < K; k++) {
            uint32_t q = (v[k] + s / 2) / s, z;
            if (q > qmax)
                q = qmax;
            z = q * s > 255 ? 255 : q * s;
            ck_assert_msg(z == v[k], "method %d step %u: value %u of wedge %u is off the grid",
                          mi, s, v[k], k);
        }
        if (methods[mi] == ERD_WEDGES_JOINT_LS)
            ck_assert_uint_le(rep.se_final, rep.se_rounded);
    }
    o.value_step = 0;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_E_INVALID_ARG);
    o.value_step = 257;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_E_INVALID_ARG);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(fit_rejects_bad_input)
{
    uint64_t rng = 8;
    erd_mesh *m = tm_trap_mesh(20, 20, 8, 4, 4, 30, &rng);
    erd_image *img = tm_synthetic_image(20, 20, 12, &rng);
    erd_fit_options o;
    ck_assert_status(erd_mesh_fit(m, img, NULL), ERD_E_INVALID_ARG);
    erd_image_destroy(img);
    img = tm_synthetic_image(20, 20, 8, &rng);
    erd_fit_options_init(&o);
    o.method = (erd_wedge_method)7;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_E_INVALID_ARG);
    o.method = ERD_WEDGES_FACE_LS;
    ck_assert_status(erd_mesh_fit(m, img, &o), ERD_OK);
    erd_image_destroy(img);
    erd_mesh_destroy(m);
}
END_TEST

/* ------------------------------------------------ sorted construction */

/* A triangle as a key independent of the triangle's id and of which corner
 * is listed first: the corner with the smallest vertex id first, then the
 * others in order, with the constrained flags and the wedges of the same
 * corners. */
typedef struct tri_key {
    uint32_t v[3], w[3], cons;
} tri_key;

static int cmp_tri_key(const void *pa, const void *pb)
{
    const tri_key *a = pa, *b = pb;
    int k;
    for (k = 0; k < 3; k++)
        if (a->v[k] != b->v[k])
            return a->v[k] < b->v[k] ? -1 : 1;
    return 0;
}

static tri_key *tri_keys(const erd_mesh *m)
{
    tri_key *k = malloc(sizeof *k * (m->ntris ? m->ntris : 1));
    uint32_t t, i;
    ck_assert(k != NULL);
    for (t = 0; t < m->ntris; t++) {
        const uint32_t *v = m->tri_v + 3 * (size_t)t;
        uint32_t r = v[1] < v[0] ? (v[2] < v[1] ? 2 : 1) : (v[2] < v[0] ? 2 : 0);
        k[t].cons = 0;
        for (i = 0; i < 3; i++) {
            uint32_t c = (r + i) % 3;
            k[t].v[i] = v[c];
            ck_assert_status(erd_mesh_corner_wedge(m, t, c, &k[t].w[i]), ERD_OK);
            k[t].cons |= ((m->tri_cons[t] >> c) & 1u) << i;
        }
    }
    qsort(k, m->ntris, sizeof *k, cmp_tri_key);
    return k;
}

/* The two meshes are the same but for the triangles' ids: vertex ids and
 * positions, triangles with their constrained edges, the wedges (their
 * numbering, vertices and bounding edges, what each corner sees) and the
 * render. */
static void check_same_mesh(erd_mesh *a, erd_mesh *b, const char *what)
{
    uint32_t i;
    erd_image *ia = NULL, *ib = NULL;
    ck_assert_msg(a->width == b->width && a->height == b->height && a->bits == b->bits, "%s", what);
    ck_assert_msg(a->nverts == b->nverts, "%s: %u and %u vertices", what, a->nverts, b->nverts);
    ck_assert_msg(memcmp(a->vxy, b->vxy, 2 * sizeof *a->vxy * a->nverts) == 0,
                  "%s: vertex ids differ", what);
    ck_assert_msg(a->ntris == b->ntris && a->ncons == b->ncons && a->nfaces == b->nfaces,
                  "%s: %u/%u triangles, %u/%u constrained edges", what, a->ntris, b->ntris,
                  a->ncons, b->ncons);
    ck_assert_msg(a->nwedges == b->nwedges, "%s: %u and %u wedges", what, a->nwedges, b->nwedges);
    ck_assert_msg(memcmp(a->vert_wfirst, b->vert_wfirst, sizeof *a->vert_wfirst * (a->nverts + 1)) == 0 &&
                      memcmp(a->wedge_vert, b->wedge_vert, sizeof *a->wedge_vert * a->nwedges) == 0,
                  "%s: wedge numbering differs", what);
    if (!a->one_d) {
        tri_key *ka = tri_keys(a), *kb = tri_keys(b);
        ck_assert_msg(memcmp(a->wedge_from, b->wedge_from, sizeof *a->wedge_from * a->nwedges) == 0 &&
                          memcmp(a->wedge_to, b->wedge_to, sizeof *a->wedge_to * a->nwedges) == 0,
                      "%s: wedge bounds differ", what);
        for (i = 0; i < a->ntris; i++)
            ck_assert_msg(memcmp(&ka[i], &kb[i], sizeof ka[i]) == 0, "%s: triangle (%u,%u,%u) differs",
                          what, ka[i].v[0], ka[i].v[1], ka[i].v[2]);
        free(ka);
        free(kb);
    }
    {
        uint64_t rng = 5;
        tm_random_values(a, &rng);
        ck_assert_status(erd_mesh_set_wedge_values(b, erd_mesh_wedge_values(a), a->nwedges), ERD_OK);
    }
    ck_assert_status(erd_mesh_render(a, &ia), ERD_OK);
    ck_assert_status(erd_mesh_render(b, &ib), ERD_OK);
    ck_assert_msg(memcmp(erd_image_cdata(ia), erd_image_cdata(ib),
                         sizeof(uint16_t) * a->width * a->height) == 0,
                  "%s: renders differ", what);
    erd_image_destroy(ia);
    erd_image_destroy(ib);
}

typedef struct site_idx {
    int32_t x, y;
    uint32_t i;
} site_idx;

static int cmp_raster_idx(const void *pa, const void *pb)
{
    const site_idx *a = pa, *b = pb;
    if (a->y != b->y)
        return a->y < b->y ? -1 : 1;
    return (a->x > b->x) - (a->x < b->x);
}

/* The points of g sorted into raster order without duplicates (what the
 * decoder gives erdp_mesh_create_sorted), the segments renumbered, those of
 * length 0 after merging dropped. */
static void sort_pslg(tm_pslg *g)
{
    site_idx *ord = malloc(sizeof *ord * (g->npoints ? g->npoints : 1));
    uint32_t *map = malloc(sizeof *map * (g->npoints ? g->npoints : 1));
    int32_t *xy = malloc(2 * sizeof *xy * (g->npoints ? g->npoints : 1));
    uint32_t i, n = 0, ns = 0;
    ck_assert(ord != NULL && map != NULL && xy != NULL);
    for (i = 0; i < g->npoints; i++) {
        ord[i].x = g->xy[2 * i];
        ord[i].y = g->xy[2 * i + 1];
        ord[i].i = i;
    }
    qsort(ord, g->npoints, sizeof *ord, cmp_raster_idx);
    for (i = 0; i < g->npoints; i++) {
        if (n == 0 || ord[i].x != xy[2 * (n - 1)] || ord[i].y != xy[2 * (n - 1) + 1]) {
            xy[2 * n] = ord[i].x;
            xy[2 * n + 1] = ord[i].y;
            n++;
        }
        map[ord[i].i] = n - 1;
    }
    for (i = 0; i < g->nsegs; i++) {
        uint32_t a = map[g->segs[2 * i]], b = map[g->segs[2 * i + 1]];
        if (a != b) {
            g->segs[2 * ns] = a;
            g->segs[2 * ns + 1] = b;
            ns++;
        }
    }
    free(g->xy);
    g->xy = xy;
    g->npoints = n;
    g->nsegs = ns;
    free(ord);
    free(map);
}

/* erdp_mesh_create_sorted (the decoder's construction) against
 * erd_mesh_create on lattices of many shapes: 1x1, rows and columns, two
 * rows or columns, widths on both sides of multiples of 8, points on the
 * borders and corners, every site, polylines. */
START_TEST(sorted_construction_is_erd_mesh_create)
{
    static const uint32_t dims[][2] = {{1, 1}, {9, 1}, {1, 13}, {2, 2}, {3, 2}, {2, 3},
                                       {3, 7}, {7, 3}, {8, 8}, {9, 9}, {15, 2}, {2, 17},
                                       {17, 13}, {33, 20}, {64, 48}, {100, 7}, {7, 100}};
    uint64_t rng = 31337 + 1000 * (uint64_t)_i;
    uint32_t d;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        uint32_t w = dims[d][0], h = dims[d][1], area = w * h, bits = 1 + tu_rand_below(&rng, 16);
        uint32_t nrand = _i == 0 ? area : 1 + tu_rand_below(&rng, area / 3 + 1), extra, i;
        uint32_t nchains = w > 2 && h > 2 ? tu_rand_below(&rng, 5) : 0;
        tm_pslg g;
        erd_mesh *a = NULL, *b = NULL;
        erd_error e1, e2;
        erd_status s1, s2;
        char what[96];
        tm_random_pslg(w, h, _i == 0 ? 0 : nrand, nchains, 6, (w < h ? w : h) / 3 + 1, &rng, &g);
        if (_i == 0) { /* every site */
            int32_t *xy = realloc(g.xy, 2 * sizeof *xy * (g.npoints + area));
            ck_assert(xy != NULL);
            g.xy = xy;
            for (i = 0; i < area; i++) {
                g.xy[2 * (g.npoints + i)] = (int32_t)(i % w);
                g.xy[2 * (g.npoints + i) + 1] = (int32_t)(i / w);
            }
            g.npoints += area;
        } else if (_i % 2 == 1) { /* points on the borders, corners among them */
            extra = (w + h) / 2 + 2;
            g.xy = realloc(g.xy, 2 * sizeof *g.xy * (g.npoints + extra));
            ck_assert(g.xy != NULL);
            for (i = 0; i < extra; i++) {
                uint32_t side = tu_rand_below(&rng, 4);
                g.xy[2 * (g.npoints + i)] =
                    (int32_t)(side == 0 ? w - 1 : side == 1 ? 0 : tu_rand_below(&rng, w));
                g.xy[2 * (g.npoints + i) + 1] =
                    (int32_t)(side == 2 ? h - 1 : side == 3 ? 0 : tu_rand_below(&rng, h));
            }
            g.npoints += extra;
        }
        sort_pslg(&g);
        snprintf(what, sizeof what, "%ux%u, %u bits, %u points, %u segments, case %d", w, h, bits,
                 g.npoints, g.nsegs, _i);
        s1 = tu_mesh_create(w, h, bits, g.npoints, g.xy, g.nsegs, g.segs, NULL, &a, &e1);
        s2 = erdp_mesh_create_sorted(w, h, bits, g.npoints, g.xy, g.nsegs, g.segs, NULL, &b, &e2);
        ck_assert_msg(s1 == ERD_OK, "%s: erd_mesh_create: %s", what, e1.message);
        ck_assert_msg(s2 == ERD_OK, "%s: sorted: %s", what, e2.message);
        check_same_mesh(a, b, what);
        erd_mesh_destroy(a);
        erd_mesh_destroy(b);
        tm_pslg_free(&g);
    }
}
END_TEST

/* What the sorted construction refuses, it refuses as erd_mesh_create does
 * (the decoder turns these into its own errors). */
START_TEST(sorted_construction_refuses_what_create_refuses)
{
    /* two segments that properly cross; a segment with an index out of
     * range; one of length 0 */
    static const int32_t xy[] = {2, 1, 5, 1, 2, 4, 5, 4};
    static const uint32_t cross[] = {0, 3, 1, 2}, out[] = {0, 4}, zero[] = {1, 1};
    const uint32_t *segs[] = {cross, out, zero};
    uint32_t k;
    for (k = 0; k < 3; k++) {
        erd_mesh *a = NULL, *b = NULL;
        erd_status s1 = tu_mesh_create(8, 6, 8, 4, xy, k == 0 ? 2 : 1, segs[k], NULL, &a, NULL);
        erd_status s2 = erdp_mesh_create_sorted(8, 6, 8, 4, xy, k == 0 ? 2 : 1, segs[k], NULL, &b,
                                                NULL);
        ck_assert_msg(s1 != ERD_OK && s1 == s2, "case %u: %s and %s", k, erd_status_name(s1),
                      erd_status_name(s2));
        ck_assert_ptr_null(b);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("model");
    TCase *tc = tcase_create("wedges");
    TCase *tf = tcase_create("fit");
    tcase_add_test(tc, direction_order_is_exact_angle_order);
    tcase_add_test(tc, interior_vertex_wedge_counts);
    tcase_add_test(tc, interior_vertex_wedge_numbering);
    tcase_add_test(tc, hull_vertex_wedge_counts_and_numbering);
    tcase_add_test(tc, corner_vertex_with_one_constraint_has_two_wedges);
    tcase_add_test(tc, wedge_values_are_checked);
    tcase_add_loop_test(tc, wedge_counts_follow_the_constraints_on_cdts, 0, 4);
    tcase_add_test(tc, create_with_values_and_clone);
    tcase_add_loop_test(tf, joint_ls_gradient_vanishes, 0, 3);
    tcase_add_test(tf, streamed_moments_give_the_same_joint_fit);
    tcase_add_test(tf, fits_read_mmsodd_values_on_demand_as_the_map);
    tcase_add_loop_test(tf, joint_ls_beats_face_ls_and_refinement_never_hurts, 0, 6);
    tcase_add_loop_test(tf, joint_ls_recovers_rendered_values, 0, 6);
    tcase_add_loop_test(tf, face_ls_recovers_rendered_values, 0, 4);
    tcase_add_test(tf, line_search_picks_the_largest_mmsodd);
    tcase_add_test(tf, fit_on_one_d_domain);
    tcase_add_test(tf, fit_rejects_bad_input);
    tcase_add_loop_test(tf, fit_on_a_value_grid, 0, 4);
    tcase_add_test(tf, allocation_failures_are_clean);
    tcase_add_test(tf, paper_literal_rule_fixes_border_vertices_with_one_constraint);
    tcase_add_test(tc, inconsistent_triangles_are_rejected);
    tcase_add_loop_test(tc, sorted_construction_is_erd_mesh_create, 0, 6);
    tcase_add_test(tc, sorted_construction_refuses_what_create_refuses);
    suite_add_tcase(s, tc);
    suite_add_tcase(s, tf);
    return tu_run_suite(s);
}
