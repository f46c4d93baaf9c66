/* The canonical CDT: every insertion case, degenerate inputs, constraints,
 * order independence (canonical triangle sets), the validator after every
 * operation in the property tests. */
#include <stdio.h>
#include <string.h>

#include "geometry/cdt_impl.h"
#include "geometry/cdt_remove.h"
#include "testutil.h"

/* ------------------------------------------------------------ helpers */

#define VALID(c)                                                                  \
    do {                                                                          \
        erd_error ve_;                                                            \
        erd_status vs_ = erd_cdt_validate(c, &ve_);                               \
        ck_assert_msg(vs_ == ERD_OK, "validate: %s", ve_.message);                \
    } while (0)

static erd_cdt *make(uint32_t w, uint32_t h)
{
    erd_cdt *c = NULL;
    ck_assert_status(erd_cdt_create(w, h, NULL, &c), ERD_OK);
    ck_assert_ptr_nonnull(c);
    return c;
}

/* Canonical triangle set: each triangle as 6 coordinates, rotated so that
 * its smallest (x, y) vertex comes first, then sorted. Plus the constrained
 * edges as sorted coordinate quadruples. */
typedef struct canon {
    uint32_t nt, ne;
    int32_t *t;  /* 6 per triangle */
    int32_t *e;  /* 4 per constrained edge */
} canon;

static int cmp_ints(const int32_t *a, const int32_t *b, int n)
{
    int i;
    for (i = 0; i < n; i++)
        if (a[i] != b[i])
            return a[i] < b[i] ? -1 : 1;
    return 0;
}
static int cmp_tri(const void *a, const void *b) { return cmp_ints(a, b, 6); }
static int cmp_edge(const void *a, const void *b) { return cmp_ints(a, b, 4); }

static void canon_make(const erd_cdt *c, canon *k)
{
    uint32_t t, i, n;
    k->nt = erd_cdt_triangle_count(c);
    k->t = malloc((k->nt + 1) * 6 * sizeof(int32_t));
    for (t = 0; t < k->nt; t++) {
        uint32_t v[3], r = 0;
        int32_t p[3][2];
        ck_assert_status(erd_cdt_triangle(c, t, v, NULL, NULL), ERD_OK);
        for (i = 0; i < 3; i++)
            ck_assert_status(erd_cdt_vertex(c, v[i], &p[i][0], &p[i][1]), ERD_OK);
        for (i = 1; i < 3; i++)
            if (p[i][0] < p[r][0] || (p[i][0] == p[r][0] && p[i][1] < p[r][1]))
                r = i;
        for (i = 0; i < 3; i++) {
            k->t[6 * t + 2 * i] = p[(r + i) % 3][0];
            k->t[6 * t + 2 * i + 1] = p[(r + i) % 3][1];
        }
    }
    qsort(k->t, k->nt, 6 * sizeof(int32_t), cmp_tri);
    n = erd_cdt_constrained_edge_count(c);
    k->e = malloc((n + 1) * 4 * sizeof(int32_t));
    {
        uint32_t *pairs = malloc((n + 1) * 2 * sizeof(uint32_t)), cnt = 0;
        ck_assert_status(erd_cdt_constrained_edges(c, pairs, n, &cnt), ERD_OK);
        ck_assert_uint_eq(cnt, n);
        for (i = 0; i < n; i++) {
            int32_t *e = k->e + 4 * i;
            erd_cdt_vertex(c, pairs[2 * i], &e[0], &e[1]);
            erd_cdt_vertex(c, pairs[2 * i + 1], &e[2], &e[3]);
            if (e[2] < e[0] || (e[2] == e[0] && e[3] < e[1])) {
                int32_t x = e[0], y = e[1];
                e[0] = e[2]; e[1] = e[3]; e[2] = x; e[3] = y;
            }
        }
        free(pairs);
    }
    k->ne = n;
    qsort(k->e, n, 4 * sizeof(int32_t), cmp_edge);
}

static void canon_free(canon *k)
{
    free(k->t);
    free(k->e);
}

static void canon_eq(const canon *a, const canon *b, const char *what)
{
    ck_assert_msg(a->nt == b->nt, "%s: %u vs %u triangles", what, a->nt, b->nt);
    ck_assert_msg(memcmp(a->t, b->t, a->nt * 6 * sizeof(int32_t)) == 0, "%s: triangles differ", what);
    ck_assert_msg(a->ne == b->ne, "%s: %u vs %u constrained edges", what, a->ne, b->ne);
    ck_assert_msg(memcmp(a->e, b->e, a->ne * 4 * sizeof(int32_t)) == 0,
                  "%s: constrained edges differ", what);
}

static void shuffle_u32(uint32_t *a, uint32_t n, uint64_t *s)
{
    uint32_t i;
    for (i = n; i > 1; i--) {
        uint32_t j = tu_rand_below(s, i), t = a[i - 1];
        a[i - 1] = a[j];
        a[j] = t;
    }
}

static uint32_t ins(erd_cdt *c, int32_t x, int32_t y)
{
    uint32_t v = ERD_NONE;
    erd_status st = erd_cdt_insert_point(c, x, y, ERD_NONE, &v);
    ck_assert_msg(st == ERD_OK || st == ERD_DUPLICATE, "insert (%d,%d): %s", x, y,
                  erd_status_name(st));
    return v;
}

/* ------------------------------------------------------------ creation */

START_TEST(create_has_corners_and_two_triangles)
{
    erd_cdt *c = make(7, 5);
    int32_t x, y;
    uint32_t v[3], nbr[3];
    uint8_t cm;
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 4);
    ck_assert_uint_eq(erd_cdt_triangle_count(c), 2);
    ck_assert_uint_eq(erd_cdt_width(c), 7);
    ck_assert_uint_eq(erd_cdt_height(c), 5);
    erd_cdt_vertex(c, 2, &x, &y);
    ck_assert_int_eq(x, 6);
    ck_assert_int_eq(y, 4);
    ck_assert_status(erd_cdt_triangle(c, 0, v, nbr, &cm), ERD_OK);
    ck_assert_uint_eq(cm, 0);
    ck_assert_status(erd_cdt_triangle(c, 2, v, nbr, &cm), ERD_E_INVALID_ARG);
    ck_assert_status(erd_cdt_vertex(c, 4, &x, &y), ERD_E_INVALID_ARG);
    VALID(c);
    erd_cdt_destroy(c);
    ck_assert_status(erd_cdt_create(0, 5, NULL, &c), ERD_E_INVALID_ARG);
    ck_assert_status(erd_cdt_create(65536, 5, NULL, &c), ERD_E_INVALID_ARG);
    c = make(65535, 65535);
    VALID(c);
    erd_cdt_destroy(c);
    erd_cdt_destroy(NULL);
}
END_TEST

START_TEST(square_diagonal_follows_perturbation)
{
    /* Four co-circular corners: CGAL's rule picks the diagonal (W-1,0)-(0,H-1)
     * for a square (see test_predicates: unit square). */
    erd_cdt *c = make(9, 9);
    uint32_t t, i, found = 0;
    for (t = 0; t < 2; t++) {
        uint32_t v[3];
        erd_cdt_triangle(c, t, v, NULL, NULL);
        for (i = 0; i < 3; i++)
            found |= (v[i] == 1 && v[(i + 1) % 3] == 3) || (v[i] == 3 && v[(i + 1) % 3] == 1);
    }
    ck_assert_msg(found, "the diagonal is not 1-3");
    erd_cdt_destroy(c);
}
END_TEST

/* ------------------------------------------------------------ insertion */

START_TEST(insert_cases)
{
    erd_cdt *c = make(101, 61);
    uint32_t v, v2, t;
    /* inside a face */
    ck_assert_status(erd_cdt_insert_point(c, 30, 20, ERD_NONE, &v), ERD_OK);
    ck_assert_uint_eq(v, 4);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_triangle_count(c), 4);
    /* on an interior edge: (30,20)-(0,0) passes (15,10) */
    ck_assert_status(erd_cdt_insert_point(c, 15, 10, ERD_NONE, &v), ERD_OK);
    VALID(c);
    /* on border edges */
    ck_assert_status(erd_cdt_insert_point(c, 50, 0, ERD_NONE, &v), ERD_OK);
    VALID(c);
    ck_assert_status(erd_cdt_insert_point(c, 0, 33, 0, &v), ERD_OK);
    VALID(c);
    ck_assert_status(erd_cdt_insert_point(c, 100, 60 - 1, 1, &v), ERD_OK);
    VALID(c);
    ck_assert_status(erd_cdt_insert_point(c, 7, 60, ERD_NONE, &v), ERD_OK);
    VALID(c);
    /* duplicates, including corners, report the existing id */
    ck_assert_status(erd_cdt_insert_point(c, 15, 10, ERD_NONE, &v2), ERD_DUPLICATE);
    ck_assert_uint_eq(v2, 5);
    ck_assert_status(erd_cdt_insert_point(c, 100, 60, 3, &v2), ERD_DUPLICATE);
    ck_assert_uint_eq(v2, 2);
    ck_assert_uint_eq(erd_cdt_find_vertex(c, 50, 0), 6);
    ck_assert_uint_eq(erd_cdt_find_vertex(c, 51, 0), ERD_NONE);
    ck_assert_uint_eq(erd_cdt_find_vertex(c, -1, 0), ERD_NONE);
    /* out of the domain: unchanged */
    ck_assert_status(erd_cdt_insert_point(c, 101, 3, ERD_NONE, &v2), ERD_E_OUT_OF_DOMAIN);
    ck_assert_status(erd_cdt_insert_point(c, 3, -1, ERD_NONE, &v2), ERD_E_OUT_OF_DOMAIN);
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 10);
    ck_assert_status(erd_cdt_locate(c, 101, 0, ERD_NONE, &t), ERD_E_OUT_OF_DOMAIN);
    ck_assert_status(erd_cdt_locate(c, 40, 40, ERD_NONE, &t), ERD_OK);
    ck_assert_uint_lt(t, erd_cdt_triangle_count(c));
    /* a bad hint is ignored */
    ck_assert_status(erd_cdt_insert_point(c, 60, 40, 999999, &v), ERD_OK);
    VALID(c);
    ck_assert(strlen(erd_cdt_last_error(c)) > 0);
    erd_cdt_destroy(c);
}
END_TEST

/* Locate random points (with and without hints) and check containment. */
static void check_locate(const erd_cdt *c, uint64_t *s, int count)
{
    int k;
    uint32_t w = erd_cdt_width(c), h = erd_cdt_height(c);
    for (k = 0; k < count; k++) {
        int32_t x = (int32_t)tu_rand_below(s, w), y = (int32_t)tu_rand_below(s, h), p[3][2];
        uint32_t t, v[3], i, hint = k % 2 ? ERD_NONE : tu_rand_below(s, erd_cdt_triangle_count(c));
        ck_assert_status(erd_cdt_locate(c, x, y, hint, &t), ERD_OK);
        erd_cdt_triangle(c, t, v, NULL, NULL);
        for (i = 0; i < 3; i++)
            erd_cdt_vertex(c, v[i], &p[i][0], &p[i][1]);
        for (i = 0; i < 3; i++) {
            int64_t o = ((int64_t)p[(i + 1) % 3][0] - p[i][0]) * ((int64_t)y - p[i][1]) -
                        ((int64_t)p[(i + 1) % 3][1] - p[i][1]) * ((int64_t)x - p[i][0]);
            ck_assert_msg(o >= 0, "(%d,%d) not in located triangle %u", x, y, t);
        }
    }
}

START_TEST(locate_contains_point)
{
    erd_cdt *c = make(300, 200);
    uint64_t s = 5;
    int k;
    for (k = 0; k < 300; k++)
        erd_cdt_insert_point(c, (int32_t)tu_rand_below(&s, 300), (int32_t)tu_rand_below(&s, 200),
                             ERD_NONE, NULL);
    check_locate(c, &s, 2000);
    /* in a constrained (non-Delaunay) mesh too: many long constraints */
    for (k = 0; k < 60; k++) {
        uint32_t a = tu_rand_below(&s, erd_cdt_vertex_count(c));
        uint32_t b = tu_rand_below(&s, erd_cdt_vertex_count(c));
        erd_status st = erd_cdt_insert_constraint(c, a, b);
        ck_assert(st == ERD_OK || st == ERD_E_CROSSING || st == ERD_E_INVALID_ARG);
    }
    ck_assert_uint_gt(erd_cdt_constrained_edge_count(c), 10);
    VALID(c);
    check_locate(c, &s, 2000);
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(collinear_points_on_border)
{
    erd_cdt *c = make(200, 50);
    int32_t x;
    for (x = 1; x < 199; x += 3) {
        ck_assert_status(erd_cdt_insert_point(c, x, 0, ERD_NONE, NULL), ERD_OK);
        VALID(c);
    }
    for (x = 197; x > 0; x -= 5) {
        erd_status st = erd_cdt_insert_point(c, x, 49, ERD_NONE, NULL);
        ck_assert(st == ERD_OK);
        VALID(c);
    }
    for (x = 2; x < 49; x += 2) {
        ck_assert_status(erd_cdt_insert_point(c, 0, x, ERD_NONE, NULL), ERD_OK);
        ck_assert_status(erd_cdt_insert_point(c, 199, x, ERD_NONE, NULL), ERD_OK);
        VALID(c);
    }
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(full_grid_is_canonical)
{
    /* 200 x 200: every unit square is co-circular. The perturbation makes
     * every square's diagonal go from (x+1, y) to (x, y+1). */
    enum { G = 200 };
    erd_cdt *c = make(G, G), *d = make(G, G);
    int32_t *xy = malloc(2 * G * G * sizeof *xy);
    uint32_t i, t, *ord = malloc(G * G * sizeof *ord);
    uint64_t s = 11;
    canon k1, k2;
    for (i = 0; i < G * G; i++) {
        xy[2 * i] = (int32_t)(i % G);
        xy[2 * i + 1] = (int32_t)(i / G);
        ord[i] = i;
    }
    ck_assert_status(erd_cdt_insert_points(c, G * G, xy, NULL), ERD_OK);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_vertex_count(c), G * G);
    ck_assert_uint_eq(erd_cdt_triangle_count(c), 2 * (G - 1) * (G - 1));
    for (t = 0; t < erd_cdt_triangle_count(c); t++) {
        uint32_t v[3], j;
        int32_t p[3][2], minx = 1 << 30, miny = 1 << 30;
        erd_cdt_triangle(c, t, v, NULL, NULL);
        for (j = 0; j < 3; j++) {
            erd_cdt_vertex(c, v[j], &p[j][0], &p[j][1]);
            minx = p[j][0] < minx ? p[j][0] : minx;
            miny = p[j][1] < miny ? p[j][1] : miny;
        }
        {
            /* the triangle's two axis-parallel legs meet at (minx,miny) or
             * at (minx+1, miny+1) only for the other diagonal */
            int has00 = 0, has11 = 0;
            for (j = 0; j < 3; j++) {
                has00 |= p[j][0] == minx && p[j][1] == miny;
                has11 |= p[j][0] == minx + 1 && p[j][1] == miny + 1;
            }
            ck_assert_msg(!(has00 && has11), "triangle %u uses a (x,y)-(x+1,y+1) diagonal", t);
        }
    }
    /* one by one in a random order (no hint) gives the same set */
    shuffle_u32(ord, G * G, &s);
    for (i = 0; i < G * G; i++)
        erd_cdt_insert_point(d, xy[2 * ord[i]], xy[2 * ord[i] + 1], ERD_NONE, NULL);
    VALID(d);
    canon_make(c, &k1);
    canon_make(d, &k2);
    canon_eq(&k1, &k2, "grid bulk vs shuffled");
    canon_free(&k1);
    canon_free(&k2);
    free(xy);
    free(ord);
    erd_cdt_destroy(c);
    erd_cdt_destroy(d);
}
END_TEST

START_TEST(bulk_ids_match_one_by_one)
{
    enum { N = 3000 };
    erd_cdt *a = make(500, 400), *b = make(500, 400);
    int32_t *xy = malloc(2 * N * sizeof *xy);
    uint32_t ids[N], i, v;
    uint64_t s = 3;
    canon k1, k2;
    for (i = 0; i < N; i++) {
        xy[2 * i] = (int32_t)tu_rand_below(&s, i % 3 ? 500 : 40);
        xy[2 * i + 1] = (int32_t)tu_rand_below(&s, i % 3 ? 400 : 30);
    }
    ck_assert_status(erd_cdt_insert_points(a, N, xy, ids), ERD_OK);
    VALID(a);
    for (i = 0; i < N; i++) {
        erd_status st = erd_cdt_insert_point(b, xy[2 * i], xy[2 * i + 1], ERD_NONE, &v);
        ck_assert(st == ERD_OK || st == ERD_DUPLICATE);
        ck_assert_uint_eq(v, ids[i]);
    }
    ck_assert_uint_eq(erd_cdt_vertex_count(a), erd_cdt_vertex_count(b));
    for (i = 0; i < erd_cdt_vertex_count(a); i++) {
        int32_t x1, y1, x2, y2;
        erd_cdt_vertex(a, i, &x1, &y1);
        erd_cdt_vertex(b, i, &x2, &y2);
        ck_assert(x1 == x2 && y1 == y2);
    }
    canon_make(a, &k1);
    canon_make(b, &k2);
    canon_eq(&k1, &k2, "bulk vs one by one");
    canon_free(&k1);
    /* again in bulk without ids: all duplicates, nothing changes */
    ck_assert_status(erd_cdt_insert_points(a, N, xy, NULL), ERD_OK);
    ck_assert_uint_eq(erd_cdt_vertex_count(a), erd_cdt_vertex_count(b));
    canon_make(a, &k1);
    canon_eq(&k1, &k2, "bulk of duplicates");
    canon_free(&k1);
    /* atomic: one bad point, nothing inserted */
    xy[2 * 17] = 500;
    ck_assert_status(erd_cdt_insert_points(b, N, xy, NULL), ERD_E_OUT_OF_DOMAIN);
    ck_assert_uint_eq(erd_cdt_vertex_count(b), erd_cdt_vertex_count(a));
    canon_free(&k2);
    free(xy);
    erd_cdt_destroy(a);
    erd_cdt_destroy(b);
}
END_TEST

START_TEST(random_orders_give_one_triangulation)
{
    /* Dense lattice subsets are full of co-circular quadruples. */
    enum { N = 400 };
    int32_t xy[2 * N];
    uint32_t ord[N], i, r;
    uint64_t s = 77;
    canon ref;
    for (i = 0; i < N; i++) {
        xy[2 * i] = (int32_t)tu_rand_below(&s, 30);
        xy[2 * i + 1] = (int32_t)tu_rand_below(&s, 25);
        ord[i] = i;
    }
    for (r = 0; r < 6; r++) {
        erd_cdt *c = make(30, 25);
        canon k;
        shuffle_u32(ord, N, &s);
        for (i = 0; i < N; i++) {
            erd_status st = erd_cdt_insert_point(c, xy[2 * ord[i]], xy[2 * ord[i] + 1],
                                                 r % 2 ? ERD_NONE : i % 7, NULL);
            ck_assert(st == ERD_OK || st == ERD_DUPLICATE);
            VALID(c);
        }
        canon_make(c, &k);
        if (r == 0)
            ref = k;
        else {
            canon_eq(&ref, &k, "shuffled point order");
            canon_free(&k);
        }
        erd_cdt_destroy(c);
    }
    canon_free(&ref);
}
END_TEST

START_TEST(degenerate_domains)
{
    erd_cdt *c = make(1, 1);
    uint32_t v, n;
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 1);
    ck_assert_uint_eq(erd_cdt_triangle_count(c), 0);
    ck_assert_status(erd_cdt_insert_point(c, 0, 0, ERD_NONE, &v), ERD_DUPLICATE);
    ck_assert_uint_eq(v, 0);
    ck_assert_status(erd_cdt_insert_point(c, 1, 0, ERD_NONE, &v), ERD_E_OUT_OF_DOMAIN);
    VALID(c);
    erd_cdt_destroy(c);
    c = make(1, 50);
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 2);
    ck_assert_status(erd_cdt_insert_point(c, 0, 20, ERD_NONE, &v), ERD_OK);
    ck_assert_uint_eq(v, 2);
    ck_assert_status(erd_cdt_insert_point(c, 0, 49, ERD_NONE, &v), ERD_DUPLICATE);
    ck_assert_uint_eq(v, 1);
    ck_assert_uint_eq(erd_cdt_find_vertex(c, 0, 20), 2);
    ck_assert_status(erd_cdt_insert_constraint(c, 0, 2), ERD_E_UNSUPPORTED);
    ck_assert_status(erd_cdt_vertex_star(c, 0, NULL, 0, &n), ERD_OK);
    ck_assert_uint_eq(n, 0);
    VALID(c);
    erd_cdt_destroy(c);
    c = make(40, 1);
    {
        int32_t xy[8] = {5, 0, 7, 0, 5, 0, 39, 0};
        uint32_t ids[4];
        ck_assert_status(erd_cdt_insert_points(c, 4, xy, ids), ERD_OK);
        ck_assert_uint_eq(ids[0], 2);
        ck_assert_uint_eq(ids[1], 3);
        ck_assert_uint_eq(ids[2], 2);
        ck_assert_uint_eq(ids[3], 1);
    }
    VALID(c);
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(star_is_ccw_and_complete)
{
    erd_cdt *c = make(64, 64);
    uint64_t s = 9;
    uint32_t v, k, buf[64], n, total = 0;
    for (k = 0; k < 200; k++)
        erd_cdt_insert_point(c, (int32_t)tu_rand_below(&s, 64), (int32_t)tu_rand_below(&s, 64),
                             ERD_NONE, NULL);
    for (v = 0; v < erd_cdt_vertex_count(c); v++) {
        ck_assert_status(erd_cdt_vertex_star(c, v, buf, 64, &n), ERD_OK);
        total += n;
        for (k = 0; k < n; k++) {
            uint32_t t = buf[k] / 3, i = buf[k] % 3, tv[3], nb[3];
            erd_cdt_triangle(c, t, tv, nb, NULL);
            ck_assert_uint_eq(tv[i], v);
            if (k + 1 < n) /* next is across edge (v, v[i+2]) */
                ck_assert_uint_eq(nb[(i + 2) % 3], buf[k + 1] / 3);
        }
        {
            uint32_t tv[3], t = erd_cdt_vertex_triangle(c, v);
            ck_assert_uint_lt(t, erd_cdt_triangle_count(c));
            erd_cdt_triangle(c, t, tv, NULL, NULL);
            ck_assert(tv[0] == v || tv[1] == v || tv[2] == v);
        }
        if (v < 4) { /* corners: fans of the hull */
            uint32_t nb[3];
            erd_cdt_triangle(c, buf[0] / 3, NULL, nb, NULL);
            ck_assert_uint_eq(nb[buf[0] % 3], ERD_NONE);
        }
    }
    ck_assert_uint_eq(total, 3 * erd_cdt_triangle_count(c));
    ck_assert_status(erd_cdt_vertex_star(c, 0, buf, 0, &n), ERD_E_BUFFER_TOO_SMALL);
    ck_assert_uint_eq(erd_cdt_vertex_triangle(c, erd_cdt_vertex_count(c)), ERD_NONE);
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(clone_and_reserve)
{
    erd_cdt *c = make(100, 100), *d = NULL;
    canon a, b;
    int k;
    uint64_t s = 1;
    ck_assert_status(erd_cdt_reserve(c, 1000), ERD_OK);
    for (k = 0; k < 100; k++)
        erd_cdt_insert_point(c, (int32_t)tu_rand_below(&s, 100), (int32_t)tu_rand_below(&s, 100),
                             ERD_NONE, NULL);
    ck_assert(erd_cdt_memory_bytes(c) > 1000 * 50);
    ck_assert_status(erd_cdt_clone(c, &d), ERD_OK);
    VALID(d);
    canon_make(c, &a);
    canon_make(d, &b);
    canon_eq(&a, &b, "clone");
    canon_free(&a);
    canon_free(&b);
    ck_assert_status(erd_cdt_insert_point(d, 50, 51, ERD_NONE, NULL), ERD_OK);
    VALID(d);
    erd_cdt_destroy(c);
    erd_cdt_destroy(d);
}
END_TEST

/* Allocation failures leave the triangulation as it was. */
START_TEST(nomem_leaves_mesh_unchanged)
{
    tu_alloc_counter f;
    erd_allocator al = tu_allocator(&f);
    erd_cdt *c = NULL;
    int32_t xy[2 * 500];
    uint64_t s = 4;
    int i, fails = 0;
    canon before, after;
    tu_alloc_counter_init(&f);
    ck_assert_status(erd_cdt_create(300, 300, &al, &c), ERD_OK);
    for (i = 0; i < 500; i++) {
        xy[2 * i] = (int32_t)tu_rand_below(&s, 300);
        xy[2 * i + 1] = (int32_t)tu_rand_below(&s, 300);
    }
    for (i = 0; i < 400; i++) {
        erd_status st;
        uint32_t nv = erd_cdt_vertex_count(c);
        canon_make(c, &before);
        tu_alloc_fail_after(&f, (long)(tu_rand(&s) % 3), 1);
        st = erd_cdt_insert_point(c, xy[2 * i], xy[2 * i + 1], ERD_NONE, NULL);
        f.fail_at = -1;
        if (st == ERD_E_NOMEM) {
            fails++;
            ck_assert_uint_eq(erd_cdt_vertex_count(c), nv);
            canon_make(c, &after);
            canon_eq(&before, &after, "after ENOMEM");
            canon_free(&after);
        } else
            ck_assert(st == ERD_OK || st == ERD_DUPLICATE);
        canon_free(&before);
        VALID(c);
    }
    ck_assert_int_gt(fails, 0);
    /* constraints: a long one crossing many edges needs scratch memory */
    {
        uint32_t a = ins(c, 1, 1), b = ins(c, 298, 297);
        canon_make(c, &before);
        tu_alloc_fail_after(&f, 0, 1);
        ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_E_NOMEM);
        f.fail_at = -1;
        canon_make(c, &after);
        canon_eq(&before, &after, "constraint after ENOMEM");
        canon_free(&after);
        canon_free(&before);
        VALID(c);
        ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_OK);
        VALID(c);
    }
    tu_alloc_fail_after(&f, 0, 1);
    ck_assert_status(erd_cdt_insert_points(c, 500, xy, NULL), ERD_E_NOMEM);
    f.fail_at = -1;
    VALID(c);
    erd_cdt_destroy(c);
    ck_assert_msg(f.live == 0, "%ld blocks leaked", f.live);
}
END_TEST


/* ------------------------------------------------------------ constraints */


/* Is the segment between vertices a and b constrained (as one edge)? */
static int is_constrained(const erd_cdt *c, uint32_t a, uint32_t b)
{
    uint32_t n = erd_cdt_constrained_edge_count(c), cnt, i;
    uint32_t *pairs = malloc((n + 1) * 2 * sizeof *pairs);
    int found = 0;
    erd_cdt_constrained_edges(c, pairs, n, &cnt);
    for (i = 0; i < cnt; i++)
        found |= pairs[2 * i] == (a < b ? a : b) && pairs[2 * i + 1] == (a < b ? b : a);
    free(pairs);
    return found;
}

START_TEST(constraint_basic_cases)
{
    erd_cdt *c = make(100, 80);
    uint32_t a, b, m, e, f;
    uint64_t s = 21;
    int k;
    for (k = 0; k < 150; k++)
        ins(c, (int32_t)tu_rand_below(&s, 100), (int32_t)tu_rand_below(&s, 80));
    a = ins(c, 5, 7);
    b = ins(c, 93, 61);
    ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_OK);
    VALID(c);
    ck_assert_uint_ge(erd_cdt_constrained_edge_count(c), 1);
    /* again, and reversed: nothing changes */
    k = (int)erd_cdt_constrained_edge_count(c);
    ck_assert_status(erd_cdt_insert_constraint(c, b, a), ERD_OK);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), (uint32_t)k);
    VALID(c);
    /* bad arguments */
    ck_assert_status(erd_cdt_insert_constraint(c, a, a), ERD_E_INVALID_ARG);
    ck_assert_status(erd_cdt_insert_constraint(c, a, 100000), ERD_E_INVALID_ARG);
    ck_assert_status(erd_cdt_insert_constraint(NULL, a, b), ERD_E_INVALID_ARG);
    /* along the border */
    e = ins(c, 50, 0);
    ck_assert_status(erd_cdt_insert_constraint(c, 0, e), ERD_OK);
    VALID(c);
    k = (int)erd_cdt_constrained_edge_count(c);
    /* a point on that constrained border edge splits it: both halves kept */
    m = ins(c, 20, 0);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), (uint32_t)k + 1);
    {
        uint32_t n = erd_cdt_constrained_edge_count(c), cnt, i, at_m = 0;
        uint32_t *pairs = malloc(2 * n * sizeof *pairs);
        erd_cdt_constrained_edges(c, pairs, n, &cnt);
        for (i = 0; i < cnt; i++)
            if (pairs[2 * i] == m || pairs[2 * i + 1] == m) {
                int32_t x, y;
                erd_cdt_vertex(c, pairs[2 * i] == m ? pairs[2 * i + 1] : pairs[2 * i], &x, &y);
                ck_assert_int_eq(y, 0);
                at_m++;
            }
        ck_assert_uint_eq(at_m, 2);
        free(pairs);
    }
    /* a T-junction at a vertex on the first constraint: (5,7)+(44,27)*1 */
    m = ins(c, 49, 34);
    f = ins(c, 60, 5);
    ck_assert_status(erd_cdt_insert_constraint(c, f, m), ERD_OK);
    VALID(c);
    ck_assert(is_constrained(c, f, m));
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(point_on_constraint_splits_it)
{
    /* artem-ogre/CDT #204: a point inserted later exactly on a constrained
     * edge must split it, both halves constrained. */
    erd_cdt *c = make(40, 40);
    uint32_t a, b, p, n0, i;
    int32_t x, y;
    for (y = 0; y < 40; y += 3)
        for (x = 0; x < 40; x += 3)
            ins(c, x, y);
    a = ins(c, 4, 4);
    b = ins(c, 31, 13);
    ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_OK);
    VALID(c);
    n0 = erd_cdt_constrained_edge_count(c);
    ck_assert_uint_eq(n0, 1); /* (4,4)+(27,9): lattice points at multiples of (3,1), none present */
    p = ins(c, 13, 7);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), 2);
    ck_assert(is_constrained(c, a, p));
    ck_assert(is_constrained(c, p, b));
    for (i = 1; i < 9; i++)
        if (i != 3)
            ins(c, 4 + 3 * (int32_t)i, 4 + (int32_t)i);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), 9);
    /* its wedge count at p: 2 constrained edges in the star */
    {
        uint32_t buf[32], cnt, k, nc = 0;
        ck_assert_status(erd_cdt_vertex_star(c, p, buf, 32, &cnt), ERD_OK);
        for (k = 0; k < cnt; k++) {
            uint8_t cm;
            erd_cdt_triangle(c, buf[k] / 3, NULL, NULL, &cm);
            nc += (cm >> (buf[k] % 3)) & 1u; /* edge leaving p */
        }
        ck_assert_uint_eq(nc, 2);
    }
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(constraint_through_collinear_vertices)
{
    erd_cdt *c = make(200, 200);
    uint32_t i, first, last;
    uint64_t s = 8;
    for (i = 0; i < 300; i++)
        ins(c, (int32_t)tu_rand_below(&s, 200), (int32_t)tu_rand_below(&s, 200));
    for (i = 1; i < 60; i++)
        ins(c, 10 + 3 * (int32_t)i, 20 + 2 * (int32_t)i);
    first = ins(c, 10, 20);
    last = ins(c, 190, 140);
    ck_assert_status(erd_cdt_insert_constraint(c, first, last), ERD_OK);
    VALID(c);
    /* 60 pieces between the 61 vertices on the line (plus any random point
     * that happened to land on a lattice point of it: none at step (3,2)
     * other than those) */
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), 60);
    /* overlapping constraints along the same line are fine */
    ck_assert_status(erd_cdt_insert_constraint(c, erd_cdt_find_vertex(c, 40, 40),
                                               erd_cdt_find_vertex(c, 100, 80)), ERD_OK);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), 60);
    VALID(c);
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(crossing_constraint_is_refused_unchanged)
{
    erd_cdt *c = make(120, 120);
    uint32_t a, b, p, q;
    uint64_t s = 31;
    canon before, after;
    int k;
    for (k = 0; k < 200; k++)
        ins(c, (int32_t)tu_rand_below(&s, 120), (int32_t)tu_rand_below(&s, 120));
    a = ins(c, 10, 10);
    b = ins(c, 110, 100);
    ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_OK);
    p = ins(c, 10, 100);
    q = ins(c, 111, 12);
    canon_make(c, &before);
    ck_assert_status(erd_cdt_insert_constraint(c, p, q), ERD_E_CROSSING);
    ck_assert(strstr(erd_cdt_last_error(c), "crosses") != NULL);
    canon_make(c, &after);
    canon_eq(&before, &after, "refused crossing");
    canon_free(&after);
    VALID(c);
    /* a chain through the vertex (60,60): its first piece (20,80)-(60,60)
     * is fine, its second (60,60)-(100,40) crosses (10,10)-(110,100) (at
     * x = 60 the latter has y = 55, at x = 100 y = 91): refused as a whole */
    {
        uint32_t u = ins(c, 20, 80), w = ins(c, 100, 40);
        ins(c, 60, 60);
        canon_free(&before);
        canon_make(c, &before);
        ck_assert_status(erd_cdt_insert_constraint(c, u, w), ERD_E_CROSSING);
        canon_make(c, &after);
        canon_eq(&before, &after, "refused chain");
        canon_free(&after);
    }
    canon_free(&before);
    VALID(c);
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(crossing_at_a_vertex_is_fine)
{
    erd_cdt *c = make(50, 50);
    uint32_t a = ins(c, 5, 5), b = ins(c, 45, 45), d = ins(c, 5, 45), e = ins(c, 45, 5);
    uint32_t m = ins(c, 25, 25);
    ck_assert_status(erd_cdt_insert_constraint(c, a, b), ERD_OK);
    ck_assert_status(erd_cdt_insert_constraint(c, d, e), ERD_OK);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_constrained_edge_count(c), 4);
    ck_assert(is_constrained(c, a, m) && is_constrained(c, m, b));
    ck_assert(is_constrained(c, d, m) && is_constrained(c, m, e));
    erd_cdt_destroy(c);
}
END_TEST

START_TEST(grid_with_constraints)
{
    /* Maximal co-circularity plus constraints across it. */
    enum { G = 60 };
    erd_cdt *c = make(G, G);
    int32_t *xy = malloc(2 * G * G * sizeof *xy);
    uint32_t i;
    for (i = 0; i < G * G; i++) {
        xy[2 * i] = (int32_t)(i % G);
        xy[2 * i + 1] = (int32_t)(i / G);
    }
    ck_assert_status(erd_cdt_insert_points(c, G * G, xy, NULL), ERD_OK);
    ck_assert_status(erd_cdt_insert_constraint(c, erd_cdt_find_vertex(c, 1, 2),
                                               erd_cdt_find_vertex(c, 58, 40)), ERD_OK);
    VALID(c);
    ck_assert_status(erd_cdt_insert_constraint(c, erd_cdt_find_vertex(c, 3, 50),
                                               erd_cdt_find_vertex(c, 57, 1)), ERD_E_CROSSING);
    ck_assert_status(erd_cdt_insert_constraint(c, erd_cdt_find_vertex(c, 0, 59),
                                               erd_cdt_find_vertex(c, 40, 45)), ERD_OK);
    VALID(c);
    free(xy);
    erd_cdt_destroy(c);
}
END_TEST

/* Proper crossing of segments pq and rs (interiors meet at one point that
 * is interior to both). */
static int proper_cross(const int32_t *p, const int32_t *q, const int32_t *r, const int32_t *t)
{
#define OR(a, b, c) (((int64_t)(b)[0] - (a)[0]) * ((int64_t)(c)[1] - (a)[1]) - \
                     ((int64_t)(b)[1] - (a)[1]) * ((int64_t)(c)[0] - (a)[0]))
    int64_t o1 = OR(p, q, r), o2 = OR(p, q, t), o3 = OR(r, t, p), o4 = OR(r, t, q);
#undef OR
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

static void canonical_with_constraints(uint32_t w, uint32_t h, uint32_t np, uint32_t ns,
                                       uint64_t seed, int grid_like)
{
    int32_t *pt = malloc(2 * np * sizeof *pt);
    uint32_t *seg = malloc(2 * ns * sizeof *seg), nseg = 0, i, j, r, tries;
    uint64_t s = seed;
    canon ref;
    for (i = 0; i < np; i++) {
        pt[2 * i] = (int32_t)tu_rand_below(&s, grid_like ? w / 2 : w) * (grid_like ? 2 : 1);
        pt[2 * i + 1] = (int32_t)tu_rand_below(&s, grid_like ? h / 2 : h) * (grid_like ? 2 : 1);
    }
    for (tries = 0; tries < 20 * ns && nseg < ns; tries++) {
        uint32_t a = tu_rand_below(&s, np), b = tu_rand_below(&s, np);
        int ok = !(pt[2 * a] == pt[2 * b] && pt[2 * a + 1] == pt[2 * b + 1]);
        if (ok && tu_rand_below(&s, 3) != 0) { /* keep most segments short */
            int64_t dx = pt[2 * a] - pt[2 * b], dy = pt[2 * a + 1] - pt[2 * b + 1];
            ok = dx * dx + dy * dy < (int64_t)(w * w + h * h) / 16;
        }
        for (j = 0; ok && j < nseg; j++)
            ok = !proper_cross(pt + 2 * a, pt + 2 * b, pt + 2 * seg[2 * j], pt + 2 * seg[2 * j + 1]);
        if (ok) {
            seg[2 * nseg] = a;
            seg[2 * nseg + 1] = b;
            nseg++;
        }
    }
    for (r = 0; r < 5; r++) {
        erd_cdt *c = make(w, h);
        uint32_t *ord = malloc(np * sizeof *ord), *id = malloc(np * sizeof *id);
        uint32_t *sord = malloc((nseg + 1) * sizeof *sord), si = 0, pi = 0;
        int *have = calloc(np, sizeof *have);
        canon k;
        for (i = 0; i < np; i++)
            ord[i] = i;
        for (i = 0; i < nseg; i++)
            sord[i] = i;
        shuffle_u32(ord, np, &s);
        shuffle_u32(sord, nseg, &s);
        if (r == 1) { /* bulk first */
            ck_assert_status(erd_cdt_insert_points(c, np, pt, id), ERD_OK);
            for (i = 0; i < np; i++)
                have[i] = 1;
            pi = np;
        }
        /* Interleave: at each step insert a point or (when both ends are
         * present) the next constraint, by a coin biased per order. */
        while (pi < np || si < nseg) {
            int want_seg = si < nseg && (pi == np || (r == 0 ? 0 : r == 2 ? 1 : tu_rand_below(&s, 2)));
            if (want_seg) {
                uint32_t a = seg[2 * sord[si]], b = seg[2 * sord[si] + 1];
                if (have[a] && have[b]) {
                    erd_status st = erd_cdt_insert_constraint(c, id[a], id[b]);
                    ck_assert_msg(st == ERD_OK, "order %u: constraint (%d,%d)-(%d,%d): %s %s", r,
                                  pt[2 * a], pt[2 * a + 1], pt[2 * b], pt[2 * b + 1],
                                  erd_status_name(st), erd_cdt_last_error(c));
                    VALID(c);
                    si++;
                    continue;
                }
                if (pi == np) { /* cannot happen: all points are in */
                    ck_abort_msg("segment endpoints missing");
                }
            }
            {
                uint32_t q = ord[pi++];
                id[q] = ins(c, pt[2 * q], pt[2 * q + 1]);
                have[q] = 1;
                VALID(c);
            }
        }
        canon_make(c, &k);
        if (r == 0)
            ref = k;
        else {
            canon_eq(&ref, &k, "points and constraints in another order");
            canon_free(&k);
        }
        free(ord);
        free(id);
        free(sord);
        free(have);
        erd_cdt_destroy(c);
    }
    canon_free(&ref);
    free(pt);
    free(seg);
}

START_TEST(constraints_in_any_order_random)
{
    int k;
    for (k = 0; k < 4; k++)
        canonical_with_constraints(200, 150, 150, 40, 1000u + (uint64_t)k, 0);
}
END_TEST

START_TEST(constraints_in_any_order_lattice)
{
    int k;
    for (k = 0; k < 4; k++)
        canonical_with_constraints(24, 20, 120, 30, 2000u + (uint64_t)k, k % 2);
}
END_TEST

/* ------------------------------------------------ sorted construction */

static int cmp_raster(const void *pa, const void *pb)
{
    const int32_t *a = pa, *b = pb;
    if (a[1] != b[1])
        return a[1] < b[1] ? -1 : 1;
    return (a[0] > b[0]) - (a[0] < b[0]);
}

/* Sort the points into raster order and drop duplicates; returns the count. */
static uint32_t raster_unique(int32_t *xy, uint32_t n)
{
    uint32_t i, m = 0;
    qsort(xy, n, 2 * sizeof *xy, cmp_raster);
    for (i = 0; i < n; i++)
        if (m == 0 || xy[2 * m - 2] != xy[2 * i] || xy[2 * m - 1] != xy[2 * i + 1]) {
            xy[2 * m] = xy[2 * i];
            xy[2 * m + 1] = xy[2 * i + 1];
            m++;
        }
    return m;
}

/* The sorted build against bulk insertion of the same raster-ordered points:
 * the same triangles, the same vertex ids (corners 0..3, then the others in
 * the given order), valid; then the same constraints give the same CDT. */
static void sorted_vs_insertion(uint32_t w, uint32_t h, int32_t *xy, uint32_t n,
                                const uint32_t *seg, uint32_t nseg, const char *what)
{
    erd_cdt *a = make(w, h), *b = make(w, h);
    uint32_t *ida = malloc((n + 1) * sizeof *ida), v, i;
    canon ka, kb;
    n = raster_unique(xy, n);
    ck_assert_status(erd_cdt_insert_points(a, n, xy, ida), ERD_OK);
    {
        erd_status st = erdp_cdt_build_sorted(b, n, xy, NULL);
        ck_assert_msg(st == ERD_OK, "%s: sorted build: %s (%s)", what, erd_status_name(st),
                      erd_cdt_last_error(b));
    }
    VALID(b);
    ck_assert_uint_eq(erd_cdt_vertex_count(a), erd_cdt_vertex_count(b));
    for (v = 0; v < erd_cdt_vertex_count(a); v++) {
        int32_t xa, ya, xb, yb;
        erd_cdt_vertex(a, v, &xa, &ya);
        erd_cdt_vertex(b, v, &xb, &yb);
        ck_assert_msg(xa == xb && ya == yb, "%s: vertex %u at (%d,%d) vs (%d,%d)", what, v, xa,
                      ya, xb, yb);
    }
    canon_make(a, &ka);
    canon_make(b, &kb);
    canon_eq(&ka, &kb, what);
    canon_free(&ka);
    canon_free(&kb);
    for (i = 0; i < nseg; i++) {
        uint32_t p = ida[seg[2 * i]], q = ida[seg[2 * i + 1]];
        erd_status sa, sb;
        if (p == q)
            continue;
        sa = erd_cdt_insert_constraint(a, p, q);
        sb = erd_cdt_insert_constraint(b, p, q);
        ck_assert_msg(sa == sb, "%s: constraint %u: %s vs %s", what, i, erd_status_name(sa),
                      erd_status_name(sb));
    }
    if (nseg > 0) {
        VALID(b);
        canon_make(a, &ka);
        canon_make(b, &kb);
        canon_eq(&ka, &kb, what);
        canon_free(&ka);
        canon_free(&kb);
    }
    free(ida);
    erd_cdt_destroy(a);
    erd_cdt_destroy(b);
}

START_TEST(sorted_build_matches_insertion)
{
    uint64_t s = 4242;
    uint32_t round;
    for (round = 0; round < 400; round++) {
        uint32_t w = 2 + tu_rand_below(&s, round < 200 ? 12 : 70);
        uint32_t h = 2 + tu_rand_below(&s, round < 200 ? 12 : 70);
        uint32_t kind = round % 8, n = 0, cap = w * h + 8, i, nseg = 0;
        int32_t *xy = malloc(2 * cap * sizeof *xy);
        uint32_t *seg = malloc(2 * 64 * sizeof *seg);
        char what[96];
        if (kind == 0) { /* the full lattice: every quadruple of a square co-circular */
            for (i = 0; i < w * h; i++) {
                xy[2 * n] = (int32_t)(i % w);
                xy[2 * n + 1] = (int32_t)(i / w);
                n++;
            }
        } else if (kind == 1) { /* whole rows: long collinear runs */
            uint32_t y;
            for (y = 0; y < h; y++)
                if (tu_rand_below(&s, 3) == 0)
                    for (i = 0; i < w; i++) {
                        xy[2 * n] = (int32_t)i;
                        xy[2 * n + 1] = (int32_t)y;
                        n++;
                    }
        } else if (kind == 2) { /* whole columns */
            uint32_t x, y;
            for (x = 0; x < w; x++)
                if (tu_rand_below(&s, 3) == 0)
                    for (y = 0; y < h; y++) {
                        xy[2 * n] = (int32_t)x;
                        xy[2 * n + 1] = (int32_t)y;
                        n++;
                    }
        } else if (kind == 3) { /* the border only */
            for (i = 0; i < w; i++)
                if (tu_rand_below(&s, 2)) {
                    xy[2 * n] = (int32_t)i;
                    xy[2 * n + 1] = (int32_t)(tu_rand_below(&s, 2) ? 0 : h - 1);
                    n++;
                }
            for (i = 0; i < h; i++)
                if (tu_rand_below(&s, 2)) {
                    xy[2 * n] = (int32_t)(tu_rand_below(&s, 2) ? 0 : w - 1);
                    xy[2 * n + 1] = (int32_t)i;
                    n++;
                }
        } else if (kind == 4) { /* a coarse sublattice: co-circular and collinear */
            uint32_t st = 1 + tu_rand_below(&s, 3);
            for (i = 0; i < w * h; i++)
                if ((i % w) % st == 0 && (i / w) % st == 0 && tu_rand_below(&s, 4) != 0) {
                    xy[2 * n] = (int32_t)(i % w);
                    xy[2 * n + 1] = (int32_t)(i / w);
                    n++;
                }
        } else if (kind == 5) { /* nothing but the corners */
            n = 0;
        } else { /* random subsets of several densities, duplicates included */
            uint32_t m = tu_rand_below(&s, (kind == 6 ? 4 : 1) * w * h / 2 + 2);
            for (i = 0; i < m && n < cap; i++) {
                xy[2 * n] = (int32_t)tu_rand_below(&s, w);
                xy[2 * n + 1] = (int32_t)tu_rand_below(&s, h);
                n++;
            }
        }
        /* constraints between random points (crossings refused on both) */
        if (n >= 2 && round % 3 == 0) {
            uint32_t k, m = raster_unique(xy, n);
            n = m;
            for (k = 0; k < 20; k++) {
                seg[2 * nseg] = tu_rand_below(&s, m);
                seg[2 * nseg + 1] = tu_rand_below(&s, m);
                nseg++;
            }
        }
        snprintf(what, sizeof what, "round %u (%ux%u, kind %u, %u points)", round, w, h, kind, n);
        sorted_vs_insertion(w, h, xy, n, seg, nseg, what);
        free(xy);
        free(seg);
    }
}
END_TEST

START_TEST(sorted_build_large_and_wide)
{
    /* a decoder-sized case, and domains above 2^14 (the exact 128-bit
     * incircle path) */
    static const uint32_t dims[4][3] = {{512, 512, 5000}, {20000, 300, 3000},
                                        {300, 40000, 3000}, {65535, 65535, 4000}};
    uint64_t s = 99;
    uint32_t k;
    for (k = 0; k < 4; k++) {
        uint32_t w = dims[k][0], h = dims[k][1], n = dims[k][2], i;
        int32_t *xy = malloc(2 * n * sizeof *xy);
        uint32_t seg[2 * 40];
        for (i = 0; i < n; i++) {
            /* clustered on a coarse lattice, so that ties occur */
            xy[2 * i] = (int32_t)(tu_rand_below(&s, w / 4 + 1) * 4 % w);
            xy[2 * i + 1] = (int32_t)(tu_rand_below(&s, h / 4 + 1) * 4 % h);
        }
        for (i = 0; i < 40; i++)
            seg[i] = tu_rand_below(&s, 50);
        sorted_vs_insertion(w, h, xy, n, seg, 20, "large");
        free(xy);
    }
}
END_TEST

START_TEST(sorted_build_ids_and_errors)
{
    erd_cdt *c = make(10, 8), *d;
    int32_t xy[] = {0, 0, 3, 0, 9, 0, 2, 4, 5, 4, 0, 7, 9, 7};
    uint32_t ids[] = {0, 5, 1, 4, 6, 3, 2}, bad[] = {0, 5, 1, 4, 4, 3, 2};
    int32_t unsorted[] = {3, 1, 2, 1};
    int32_t x, y;
    ck_assert_status(erdp_cdt_build_sorted(c, 2, unsorted, NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_cdt_build_sorted(c, 7, xy, bad), ERD_E_INVALID_ARG);
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 4);
    ck_assert_uint_eq(erd_cdt_triangle_count(c), 2);
    VALID(c);
    ck_assert_status(erdp_cdt_build_sorted(c, 7, xy, ids), ERD_OK);
    VALID(c);
    ck_assert_uint_eq(erd_cdt_vertex_count(c), 7);
    erd_cdt_vertex(c, 4, &x, &y);
    ck_assert(x == 2 && y == 4);
    erd_cdt_vertex(c, 5, &x, &y);
    ck_assert(x == 3 && y == 0);
    /* not fresh any more */
    ck_assert_status(erdp_cdt_build_sorted(c, 7, xy, ids), ERD_E_INVALID_ARG);
    d = make(1, 9);
    ck_assert_status(erdp_cdt_build_sorted(d, 0, NULL, NULL), ERD_E_INVALID_ARG);
    erd_cdt_destroy(c);
    erd_cdt_destroy(d);
}
END_TEST

/* ------------------------------------------------------------ removal */

/* 1 when vertex v has a constrained edge. */
static int has_constrained_edge(const erd_cdt *c, uint32_t v)
{
    uint32_t he[256], n, i;
    ck_assert_status(erd_cdt_vertex_star(c, v, he, 256, &n), ERD_OK);
    for (i = 0; i < n; i++) {
        uint8_t cm;
        uint32_t t = he[i] / 3, k = he[i] % 3;
        ck_assert_status(erd_cdt_triangle(c, t, NULL, NULL, &cm), ERD_OK);
        if ((cm >> k) & 1u || (cm >> ((k + 2) % 3)) & 1u)
            return 1;
    }
    return 0;
}

/* Insert points and constraints, remove vertices one by one (validating
 * after each) and compare with the triangulation built from what is left. */
static void removal_matches_rebuild(uint32_t w, uint32_t h, uint32_t npts, uint32_t ncons,
                                    uint64_t seed)
{
    erd_cdt *c = make(w, h), *r;
    uint64_t s = seed;
    uint32_t i, k, removed = 0, tries = 0, *cons = malloc(2 * (ncons + 1) * sizeof(uint32_t));
    int32_t *cxy = malloc(4 * (ncons + 1) * sizeof(int32_t));
    canon a, b;
    for (i = 0; i < npts; i++)
        ins(c, (int32_t)tu_rand_below(&s, w), (int32_t)tu_rand_below(&s, h));
    for (i = 0, k = 0; i < ncons; i++) {
        uint32_t v0 = tu_rand_below(&s, erd_cdt_vertex_count(c));
        uint32_t v1 = tu_rand_below(&s, erd_cdt_vertex_count(c));
        if (v0 == v1 || erd_cdt_insert_constraint(c, v0, v1) != ERD_OK)
            continue;
        erd_cdt_vertex(c, v0, &cxy[4 * k], &cxy[4 * k + 1]);
        erd_cdt_vertex(c, v1, &cxy[4 * k + 2], &cxy[4 * k + 3]);
        k++;
    }
    ncons = k;
    VALID(c);
    while (erd_cdt_vertex_count(c) > 4 && tries < 4 * npts) {
        uint32_t v = 4 + tu_rand_below(&s, erd_cdt_vertex_count(c) - 4), moved, tm[4], ntm;
        uint32_t nv = erd_cdt_vertex_count(c), nt = erd_cdt_triangle_count(c);
        int32_t lx, ly;
        tries++;
        erd_cdt_vertex(c, nv - 1, &lx, &ly);
        if (has_constrained_edge(c, v)) {
            ck_assert_status(erdp_cdt_remove_vertex(c, v, &moved, tm, &ntm, NULL, NULL), ERD_E_INVALID_ARG);
            continue;
        }
        ck_assert_status(erdp_cdt_remove_vertex(c, v, &moved, tm, &ntm, NULL, NULL), ERD_OK);
        removed++;
        VALID(c);
        ck_assert_uint_eq(erd_cdt_vertex_count(c), nv - 1);
        ck_assert_uint_lt(erd_cdt_triangle_count(c), nt);
        if (v != nv - 1) {
            int32_t x, y;
            ck_assert_uint_eq(moved, nv - 1);
            erd_cdt_vertex(c, v, &x, &y);
            ck_assert(x == lx && y == ly);
        } else {
            ck_assert_uint_eq(moved, ERD_NONE);
        }
    }
    ck_assert_uint_gt(removed, npts / 4);
    /* the same points and constraints, built anew */
    r = make(w, h);
    for (i = 4; i < erd_cdt_vertex_count(c); i++) {
        int32_t x, y;
        erd_cdt_vertex(c, i, &x, &y);
        ins(r, x, y);
    }
    for (i = 0; i < ncons; i++) {
        uint32_t v0 = erd_cdt_find_vertex(r, cxy[4 * i], cxy[4 * i + 1]);
        uint32_t v1 = erd_cdt_find_vertex(r, cxy[4 * i + 2], cxy[4 * i + 3]);
        ck_assert_status(erd_cdt_insert_constraint(r, v0, v1), ERD_OK);
    }
    canon_make(c, &a);
    canon_make(r, &b);
    canon_eq(&a, &b, "after removals");
    canon_free(&a);
    canon_free(&b);
    /* a corner, a bad id */
    {
        uint32_t moved, tm[4], ntm;
        ck_assert_status(erdp_cdt_remove_vertex(c, 2, &moved, tm, &ntm, NULL, NULL), ERD_E_INVALID_ARG);
        ck_assert_status(erdp_cdt_remove_vertex(c, erd_cdt_vertex_count(c), &moved, tm, &ntm, NULL, NULL),
                         ERD_E_INVALID_ARG);
    }
    erd_cdt_destroy(c);
    erd_cdt_destroy(r);
    free(cons);
    free(cxy);
}

START_TEST(removal_gives_the_canonical_cdt)
{
    int k;
    /* a dense small lattice: border vertices, co-circular ties everywhere */
    for (k = 0; k < 4; k++)
        removal_matches_rebuild(12, 9, 80, 4, 3000u + (uint64_t)k);
    for (k = 0; k < 3; k++)
        removal_matches_rebuild(200, 150, 300, 20, 4000u + (uint64_t)k);
    /* every vertex of a full lattice but the corners */
    {
        erd_cdt *c = make(7, 6);
        int32_t x, y;
        uint32_t moved, tm[4], ntm;
        for (y = 0; y < 6; y++)
            for (x = 0; x < 7; x++)
                ins(c, x, y);
        while (erd_cdt_vertex_count(c) > 4) {
            ck_assert_status(erdp_cdt_remove_vertex(c, 4 + (erd_cdt_vertex_count(c) - 4) / 2, &moved, tm, &ntm, NULL, NULL),
                             ERD_OK);
            VALID(c);
        }
        ck_assert_uint_eq(erd_cdt_triangle_count(c), 2);
        erd_cdt_destroy(c);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cdt");
    TCase *tc = tcase_create("points");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, create_has_corners_and_two_triangles);
    tcase_add_test(tc, square_diagonal_follows_perturbation);
    tcase_add_test(tc, insert_cases);
    tcase_add_test(tc, locate_contains_point);
    tcase_add_test(tc, collinear_points_on_border);
    tcase_add_test(tc, full_grid_is_canonical);
    tcase_add_test(tc, bulk_ids_match_one_by_one);
    tcase_add_test(tc, random_orders_give_one_triangulation);
    tcase_add_test(tc, degenerate_domains);
    tcase_add_test(tc, star_is_ccw_and_complete);
    tcase_add_test(tc, clone_and_reserve);
    tcase_add_test(tc, nomem_leaves_mesh_unchanged);
    suite_add_tcase(s, tc);
    tc = tcase_create("constraints");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, constraint_basic_cases);
    tcase_add_test(tc, point_on_constraint_splits_it);
    tcase_add_test(tc, constraint_through_collinear_vertices);
    tcase_add_test(tc, crossing_constraint_is_refused_unchanged);
    tcase_add_test(tc, crossing_at_a_vertex_is_fine);
    tcase_add_test(tc, grid_with_constraints);
    tcase_add_test(tc, constraints_in_any_order_random);
    tcase_add_test(tc, constraints_in_any_order_lattice);
    tcase_add_test(tc, sorted_build_matches_insertion);
    tcase_add_test(tc, sorted_build_large_and_wide);
    tcase_add_test(tc, sorted_build_ids_and_errors);
    tcase_add_test(tc, removal_gives_the_canonical_cdt);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
