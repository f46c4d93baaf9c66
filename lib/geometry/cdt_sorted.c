/*
 * The canonical triangulation of points given in raster order, built by
 * divide and conquer (Guibas and Stolfi, "Primitives for the manipulation of
 * general subdivisions and the computation of Voronoi diagrams", 1985)
 * instead of incremental insertion: no point location, no flips, no
 * insertion order to compute, since the raster order is the lexicographic
 * order the recursion needs.
 *
 * Frame. The recursion splits the sorted sequence in halves, so the halves
 * are separated by the lexicographic order of the sort key. Raster order
 * sorts by (y, x): in the frame (u, v) = (y, x) it is the usual (u, v)
 * order, and everything below is Guibas and Stolfi's algorithm in that
 * frame. The frame is a reflection of (x, y), so its counter-clockwise test
 * is orient_xy < 0, and a face (a, b, c) counter-clockwise in the frame is
 * the triangle (a, c, b) of the CDT (orient_xy > 0).
 *
 * Incircle. "d inside the circle of the frame-ccw (a, b, c)" is the
 * perturbed predicate of formats/cdt.md on the xy-positive triangle
 * (a, c, b). That predicate is the sign of the lifted determinant with each
 * lifted height raised by an infinitesimal that depends only on the point,
 * so it is one consistent lifting: the recursion computes the lower convex
 * hull of the perturbed lifted points, the unique triangulation all of whose
 * interior edges pass the test, which is cdt.md's T(P, {}). Orientation
 * tests are exact and unperturbed, so collinear points (a whole image row,
 * the border) are handled as Guibas and Stolfi handle them.
 *
 * Edges. Only the primal half of the quad-edge structure is kept: each
 * directed edge e (its reverse is e ^ 1) has its origin and its neighbours
 * in the counter-clockwise ring around that origin (onext, oprev). The left
 * face's next edge is lnext(e) = oprev(e ^ 1) and rprev(e) = onext(e ^ 1);
 * splice swaps two rings' successors. Faces are never stored: at the end
 * every cycle of lnext of length 3 is a triangle (the outer face, bounded
 * by the rectangle, has at least 4 edges).
 */
#include <string.h>

#include "geometry/cdt_impl.h"

#define NOE UINT32_MAX

typedef struct dc_pt {
    int32_t x, y;
} dc_pt;

/* Frames: 0 is (u, v) = (y, x), in which raster order is lexicographic; 1 is
 * (x, y) itself, in which the cuts across columns separate the halves. The rings are stored once: r[0][e] is the next edge
 * counter-clockwise around org(e) in frame 0, r[1][e] the previous one.
 * A reflection reverses every cyclic order, so in frame 1 the two arrays
 * swap roles: frame f's onext is r[f] and its oprev r[f ^ 1]. */
typedef struct dc_ctx {
    const dc_pt *p;        /* the points (dc_arrays.p) */
    uint32_t *org;         /* per directed edge; NOE once deleted */
    uint32_t *r[2];
    uint32_t next_pair, free_pair, cap_pairs;
    int small;             /* coordinates below 2^14: incircle in int64 */
    int fail;
} dc_ctx;

/* orient_xy of the points a, b, c. */
static inline int64_t dc_orient(const dc_pt *p, uint32_t a, uint32_t b, uint32_t c)
{
    return ((int64_t)p[b].x - p[a].x) * ((int64_t)p[c].y - p[a].y) -
           ((int64_t)p[b].y - p[a].y) * ((int64_t)p[c].x - p[a].x);
}

/* Counter-clockwise in frame f. */
static inline int dc_ccw(const dc_ctx *d, int f, uint32_t a, uint32_t b, uint32_t c)
{
    return dc_orient(d->p, a, f ? b : c, f ? c : b) > 0;
}

/* The rare cases out of line: large domains (128-bit determinant) and exact
 * ties (the perturbation). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int incircle_slow(const dc_pt *pa, const dc_pt *pb, const dc_pt *pc, const dc_pt *pd,
                         int small)
{
    int s = small ? 0 : erdp_incircle_xy(pa->x, pa->y, pb->x, pb->y, pc->x, pc->y, pd->x, pd->y);
    if (s != 0)
        return s > 0;
    return erdp_incircle_tiebreak_xy(pa->x, pa->y, pb->x, pb->y, pc->x, pc->y, pd->x, pd->y) > 0;
}

/* q inside the perturbed circle of the frame-f-ccw (a, b, c), four distinct
 * points; the xy-positive triangle is (a, b, c) in frame 1 and (a, c, b) in
 * frame 0. */
static inline int dc_incircle(const dc_ctx *d, int f, uint32_t a, uint32_t b, uint32_t c,
                              uint32_t q)
{
    const dc_pt *pa = &d->p[a], *pb = &d->p[f ? b : c], *pc = &d->p[f ? c : b], *pd = &d->p[q];
    if (d->small) {
        /* every coordinate below 2^14: the differences below 2^14, the
         * squared lengths and minors below 2^29, the products below 2^58
         * and their sum below 2^60 */
        int64_t adx = pa->x - pd->x, ady = pa->y - pd->y, bdx = pb->x - pd->x;
        int64_t bdy = pb->y - pd->y, cdx = pc->x - pd->x, cdy = pc->y - pd->y;
        int64_t v = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) +
                    (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy) +
                    (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
        if (v != 0)
            return v > 0;
    }
    return incircle_slow(pa, pb, pc, pd, d->small);
}

static inline uint32_t dest(const dc_ctx *d, uint32_t e) { return d->org[e ^ 1u]; }

static uint32_t make_edge(dc_ctx *d, uint32_t a, uint32_t b)
{
    uint32_t q, e;
    if (d->free_pair != NOE) {
        q = d->free_pair;
        d->free_pair = d->r[0][2u * q];
    } else if (d->next_pair < d->cap_pairs) {
        q = d->next_pair++;
    } else {
        d->fail = 1; /* cannot happen: a planar graph has fewer edges */
        q = 0;
    }
    e = 2u * q;
    d->org[e] = a;
    d->org[e + 1] = b;
    d->r[0][e] = d->r[1][e] = e;
    d->r[0][e + 1] = d->r[1][e + 1] = e + 1;
    return e;
}

/* Guibas and Stolfi's splice on the rings of frame f (nx: its onext, pv:
 * its oprev). */
static inline void splice(uint32_t *nx, uint32_t *pv, uint32_t a, uint32_t b)
{
    uint32_t an = nx[a], bn = nx[b];
    nx[a] = bn;
    nx[b] = an;
    pv[bn] = a;
    pv[an] = b;
}

/* A new edge from dest(a) to org(b), after lnext(a) around dest(a) and
 * before b around org(b) (frame f): a, the new edge and b then bound one
 * face. */
static inline uint32_t connect(dc_ctx *d, int f, uint32_t a, uint32_t b)
{
    uint32_t *nx = d->r[f], *pv = d->r[f ^ 1];
    uint32_t e = make_edge(d, dest(d, a), d->org[b]);
    splice(nx, pv, e, pv[a ^ 1u]);
    splice(nx, pv, e ^ 1u, b);
    return e;
}

/* Splicing is frame-independent up to the reflection, so deletion uses
 * frame 0 whatever the caller's. */
static inline void delete_edge(dc_ctx *d, uint32_t e)
{
    uint32_t *nx = d->r[0], *pv = d->r[1], q = e >> 1;
    splice(nx, pv, e, pv[e]);
    splice(nx, pv, e ^ 1u, pv[e ^ 1u]);
    d->org[2u * q] = d->org[2u * q + 1] = NOE;
    d->r[0][2u * q] = d->free_pair;
    d->free_pair = q;
}

/* Merge two triangulations separated in frame f (every point of the left
 * one before every point of the right one in f's lexicographic order).
 * ldo, ldi: the left one's ccw hull edge out of its first point and cw hull
 * edge out of its last; rdi, rdo: the same for the right one. *le, *re:
 * the merged triangulation's. */
#if defined(__GNUC__)
#define DC_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define DC_ALWAYS_INLINE inline
#endif
static DC_ALWAYS_INLINE void dc_merge(dc_ctx *d, const int f, uint32_t ldo, uint32_t ldi,
                                      uint32_t rdi, uint32_t rdo, uint32_t n, uint32_t *le,
                                      uint32_t *re)
{
    uint32_t *nx = d->r[f], *pv = d->r[f ^ 1], basel, guard;
    /* the lower common tangent of the two hulls */
    for (guard = 0;; guard++) {
        if (guard > 4u * n + 8u) {
            d->fail = 1;
            return;
        }
        if (dc_ccw(d, f, d->org[rdi], d->org[ldi], dest(d, ldi)))
            ldi = pv[ldi ^ 1u]; /* lnext */
        else if (dc_ccw(d, f, d->org[ldi], dest(d, rdi), d->org[rdi]))
            rdi = nx[rdi ^ 1u]; /* rprev */
        else
            break;
    }
    basel = connect(d, f, rdi ^ 1u, ldi);
    if (d->org[ldi] == d->org[ldo])
        ldo = basel ^ 1u;
    if (d->org[rdi] == d->org[rdo])
        rdo = basel;
    /* upwards: each step adds the cross edge of the next face */
    for (guard = 0;; guard++) {
        uint32_t bo = d->org[basel], bd = dest(d, basel), bs = basel ^ 1u;
        uint32_t lcand = nx[bs], rcand = pv[basel];
        int lv, rv;
        if (guard > 8u * n + 8u || d->fail) {
            d->fail = 1; /* only corruption could get here */
            return;
        }
        lv = dc_ccw(d, f, dest(d, lcand), bd, bo);
        if (lv) {
            /* the ring may wrap back to basel: its far end is no candidate */
            while (nx[lcand] != bs &&
                   dc_incircle(d, f, bd, bo, dest(d, lcand), dest(d, nx[lcand]))) {
                uint32_t t = nx[lcand];
                delete_edge(d, lcand);
                lcand = t;
            }
        }
        rv = dc_ccw(d, f, dest(d, rcand), bd, bo);
        if (rv) {
            while (pv[rcand] != basel &&
                   dc_incircle(d, f, bd, bo, dest(d, rcand), dest(d, pv[rcand]))) {
                uint32_t t = pv[rcand];
                delete_edge(d, rcand);
                rcand = t;
            }
        }
        if (lcand != nx[bs])
            lv = dc_ccw(d, f, dest(d, lcand), bd, bo);
        if (rcand != pv[basel])
            rv = dc_ccw(d, f, dest(d, rcand), bd, bo);
        if (!lv && !rv)
            break;
        if (!lv || (rv && dc_incircle(d, f, dest(d, lcand), d->org[lcand], d->org[rcand],
                                      dest(d, rcand))))
            basel = connect(d, f, rcand, bs);
        else
            basel = connect(d, f, bs, lcand ^ 1u);
    }
    *le = ldo;
    *re = rdo;
}

/* The merge specialised for each frame. */
static void dc_merge0(dc_ctx *d, uint32_t ldo, uint32_t ldi, uint32_t rdi, uint32_t rdo,
                      uint32_t n, uint32_t *le, uint32_t *re)
{
    dc_merge(d, 0, ldo, ldi, rdi, rdo, n, le, re);
}

static void dc_merge1(dc_ctx *d, uint32_t ldo, uint32_t ldi, uint32_t rdi, uint32_t rdo,
                      uint32_t n, uint32_t *le, uint32_t *re)
{
    dc_merge(d, 1, ldo, ldi, rdi, rdo, n, le, re);
}

/* The hull edges of a triangulation in frame g from any edge h0 with the
 * outer face on its frame-0 left (frame 0's cw hull edges, frame 1's ccw
 * ones): walking the outer face (frame-0 lnext) visits them all. *le: the
 * frame-g ccw hull edge out of `first`, *re: the frame-g cw hull edge out
 * of `last` (the subset's first and last points in g's order). */
static void hull_edges(dc_ctx *d, int g, uint32_t h0, uint32_t first, uint32_t last,
                       uint32_t n, uint32_t *le, uint32_t *re)
{
    uint32_t e = h0, guard, found = 0;
    *le = *re = NOE;
    for (guard = 0; guard <= 2u * n + 2u && found != 3u; guard++) {
        /* outer on the frame-0 left: frame 0's cw edge out of org(e) and
         * frame 1's ccw edge out of org(e); the reverse is the other kind
         * out of dest(e) */
        if (g == 0) {
            if (d->org[e] == last) {
                *re = e;
                found |= 2u;
            }
            if (dest(d, e) == first) {
                *le = e ^ 1u;
                found |= 1u;
            }
        } else {
            if (d->org[e] == first) {
                *le = e;
                found |= 1u;
            }
            if (dest(d, e) == last) {
                *re = e ^ 1u;
                found |= 2u;
            }
        }
        e = d->r[1][e ^ 1u]; /* frame-0 lnext */
    }
    if (found != 3u)
        d->fail = 1;
}

/* The recursion's index lists: the points of a range [lo, hi) in raster
 * order are R[lo..hi), in (x, y) order X[lo..hi) (point indices are raster
 * ranks among the points, so raster order is index order); xr[i] is the
 * (x, y) rank of point i; T is scratch for the partitions. */
typedef struct dc_lists {
    uint32_t *R, *X, *xr, *T;
} dc_lists;

/* The range [lo, hi) (at least 2 points). Each box is cut across its
 * longer side (alternating cuts, as in Shewchuk's Triangle, which keep the
 * boxes from getting thin and so the edges that later merges delete few):
 * across rows the halves are the raster order's (frame 0), across columns
 * the (x, y) order's (frame 1); the other list is split stably, so each
 * half has both orders again (the range's own lists are then out of
 * order). *le, *re: the hull edges in frame `want`. */
static void dc_build(dc_ctx *d, dc_lists *L, uint32_t lo, uint32_t hi, int want, uint32_t *le,
                     uint32_t *re)
{
    uint32_t n = hi - lo;
    const dc_pt *p = d->p;
    if (n <= 3) {
        uint32_t e0, e1, s1 = L->R[lo], s2 = L->R[lo + 1];
        if (n == 2) {
            uint32_t a = make_edge(d, s1, s2);
            e0 = a;
            e1 = a ^ 1u;
        } else {
            uint32_t s3 = L->R[lo + 2];
            uint32_t a = make_edge(d, s1, s2), b = make_edge(d, s2, s3), c;
            splice(d->r[0], d->r[1], a ^ 1u, b);
            if (dc_ccw(d, 0, s1, s2, s3)) {
                (void)connect(d, 0, b, a);
                e0 = a;
                e1 = b ^ 1u;
            } else if (dc_ccw(d, 0, s1, s3, s2)) {
                c = connect(d, 0, b, a);
                e0 = c ^ 1u;
                e1 = c;
            } else {
                e0 = a;
                e1 = b ^ 1u;
            }
        }
        if (want == 0) {
            *le = e0;
            *re = e1;
        } else
            hull_edges(d, 1, e1, L->X[lo], L->X[hi - 1], n, le, re);
        return;
    }
    {
        uint32_t mid = lo + n / 2, ldo, ldi, rdi, rdo, i, nl = 0, nr = 0, *A, key;
        /* the ends in both orders, before a partition disorders a list */
        uint32_t r0 = L->R[lo], r1 = L->R[hi - 1], x0 = L->X[lo], x1 = L->X[hi - 1];
        uint32_t wdt = (uint32_t)(p[x1].x - p[x0].x), hgt = (uint32_t)(p[r1].y - p[r0].y);
        int f = wdt > hgt;
        if (f) { /* R by (x, y) rank below the right half's first */
            A = L->R;
            key = L->xr[L->X[mid]];
            for (i = lo; i < hi; i++) {
                uint32_t v = A[i];
                if (L->xr[v] < key)
                    L->T[lo + nl++] = v;
                else
                    L->T[mid + nr++] = v;
            }
        } else { /* X by raster index below the lower half's first */
            A = L->X;
            key = L->R[mid];
            for (i = lo; i < hi; i++) {
                uint32_t v = A[i];
                if (v < key)
                    L->T[lo + nl++] = v;
                else
                    L->T[mid + nr++] = v;
            }
        }
        memcpy(A + lo, L->T + lo, n * sizeof *A);
        dc_build(d, L, lo, mid, f, &ldo, &ldi);
        dc_build(d, L, mid, hi, f, &rdi, &rdo);
        if (d->fail)
            return;
        if (f)
            dc_merge1(d, ldo, ldi, rdi, rdo, n, le, re);
        else
            dc_merge0(d, ldo, ldi, rdi, rdo, n, le, re);
        if (d->fail || f == want)
            return;
        if (want == 0)
            hull_edges(d, 0, *le, r0, r1, n, le, re);
        else
            hull_edges(d, 1, *re, x0, x1, n, le, re);
    }
}

erd_status erdp_cdt_build_sorted(erd_cdt *c, uint32_t n, const int32_t *xy, const uint32_t *ids)
{
    const erd_allocator *a;
    erdp_cdt_xy *pts = NULL;
    uint32_t *vid = NULL, *hid = NULL, m = 0, i, k, nt, nnew = 0, le, re, *xcount = NULL;
    dc_pt *dp = NULL;
    dc_lists lists;
    uint8_t *seen = NULL;
    uint32_t cx[4], cy[4];
    static const uint8_t raster_corner[4] = {0, 1, 3, 2}; /* corner ids in raster order */
    dc_ctx d;
    erd_status st = ERD_OK;
    size_t ne;

    memset(&lists, 0, sizeof lists);
    if (c == NULL || (n > 0 && xy == NULL))
        return ERD_E_INVALID_ARG;
    a = &c->alloc;
    if (c->degenerate || c->nv != 4 || c->nt != 2 || c->ncons != 0 || c->segs.len != 0)
        return erdp_cdt_fail(c, ERD_E_INVALID_ARG, "sorted build needs a fresh 2-D triangulation");
    if (n > CDTP_MAX_TRIANGLES / 2u - 8u)
        return erdp_cdt_fail(c, ERD_E_LIMIT, "the triangulation would exceed its size limit");
    cx[0] = 0;        cy[0] = 0;
    cx[1] = c->w - 1; cy[1] = 0;
    cx[2] = c->w - 1; cy[2] = c->h - 1;
    cx[3] = 0;        cy[3] = c->h - 1;
    for (i = 0; i < n; i++) {
        int32_t x = xy[2 * (size_t)i], y = xy[2 * (size_t)i + 1];
        if (x < 0 || y < 0 || (uint32_t)x >= c->w || (uint32_t)y >= c->h)
            return erdp_cdt_fail(c, ERD_E_OUT_OF_DOMAIN,
                                 "point %u (%ld, %ld) is outside the %ux%u domain", (unsigned)i,
                                 (long)x, (long)y, (unsigned)c->w, (unsigned)c->h);
        if (i > 0 && (y < xy[2 * (size_t)i - 1] ||
                      (y == xy[2 * (size_t)i - 1] && x <= xy[2 * (size_t)i - 2])))
            return erdp_cdt_fail(c, ERD_E_INVALID_ARG,
                                 "points not in strictly increasing raster order");
    }
    /* The points with the corners merged in, in raster order, and their
     * vertex ids. */
    pts = erdp_malloc_array(a, (size_t)n + 4, sizeof *pts);
    vid = erdp_malloc_array(a, (size_t)n + 4, sizeof *vid);
    if (pts == NULL || vid == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    for (i = 0, k = 0; i < n || k < 4;) {
        uint32_t ck = k < 4 ? raster_corner[k] : 0;
        uint64_t rc = k < 4 ? (uint64_t)cy[ck] * c->w + cx[ck] : UINT64_MAX;
        uint64_t rp = i < n ? (uint64_t)xy[2 * (size_t)i + 1] * c->w + (uint64_t)xy[2 * (size_t)i]
                            : UINT64_MAX;
        if (rc <= rp) {
            pts[m].x = (uint16_t)cx[ck];
            pts[m].y = (uint16_t)cy[ck];
            vid[m++] = ck;
            if (rc == rp) { /* the point is this corner */
                if (ids != NULL && ids[i] != ck) {
                    st = ERD_E_INVALID_ARG;
                    goto done;
                }
                i++;
            }
            k++;
        } else {
            pts[m].x = (uint16_t)xy[2 * (size_t)i];
            pts[m].y = (uint16_t)xy[2 * (size_t)i + 1];
            vid[m++] = ids != NULL ? ids[i] : 4u + nnew;
            nnew++;
            i++;
        }
    }
    if (ids != NULL) { /* the other ids: a permutation of 4 .. 4 + nnew - 1 */
        seen = erdp_calloc(a, (size_t)nnew + 4, 1);
        if (seen == NULL) {
            st = ERD_E_NOMEM;
            goto done;
        }
        for (i = 0; i < m; i++) {
            uint32_t v = vid[i];
            int corner = (pts[i].x == 0 || pts[i].x == c->w - 1) &&
                         (pts[i].y == 0 || pts[i].y == c->h - 1);
            if (v >= 4u + nnew || (v < 4u) != corner || seen[v]) {
                st = ERD_E_INVALID_ARG;
                goto done;
            }
            seen[v] = 1;
        }
    }
    if ((st = erdp_cdt_reserve_vertices(c, m)) != ERD_OK ||
        (st = erdp_cdt_reserve_triangles(c, 2u * m)) != ERD_OK)
        goto done;

    /* The recursion's lists (the (x, y) order by a counting sort of the
     * raster order by x, which is stable). */
    dp = erdp_malloc_array(a, m, sizeof *dp);
    lists.R = erdp_malloc_array(a, m, 4 * sizeof *lists.R);
    xcount = erdp_calloc(a, (size_t)c->w + 1, sizeof *xcount);
    if (dp == NULL || lists.R == NULL || xcount == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    lists.X = lists.R + m;
    lists.xr = lists.X + m;
    lists.T = lists.xr + m;
    for (i = 0; i < m; i++) {
        dp[i].x = pts[i].x;
        dp[i].y = pts[i].y;
        lists.R[i] = i;
        xcount[pts[i].x + 1]++;
    }
    for (i = 0; i < c->w; i++)
        xcount[i + 1] += xcount[i];
    for (i = 0; i < m; i++) {
        uint32_t r = xcount[pts[i].x]++;
        lists.xr[i] = r;
        lists.X[r] = i;
    }

    memset(&d, 0, sizeof d);
    d.p = dp;
    d.cap_pairs = 3u * m + 8u;
    d.free_pair = NOE;
    d.small = c->w <= 16384 && c->h <= 16384;
    ne = 2u * (size_t)d.cap_pairs;
    d.org = erdp_malloc_array(a, ne, sizeof *d.org);
    d.r[0] = erdp_malloc_array(a, ne, sizeof *d.r[0]);
    d.r[1] = erdp_malloc_array(a, ne, sizeof *d.r[1]);
    hid = erdp_malloc_array(a, ne, sizeof *hid);
    if (d.org == NULL || d.r[0] == NULL || d.r[1] == NULL || hid == NULL) {
        st = ERD_E_NOMEM;
        goto dc_done;
    }
    dc_build(&d, &lists, 0, m, 0, &le, &re);
    (void)le;
    (void)re;
    if (d.fail) {
        st = ERD_E_INTERNAL;
        goto dc_done;
    }
    /* The faces: every lnext cycle of length 3 is a triangle. hid[e]
     * receives the CDT half-edge that runs along the directed edge e: one of
     * the triangle on the frame-right of e. */
    ne = 2u * (size_t)d.next_pair;
    for (i = 0; i < ne; i++)
        hid[i] = CDTP_HNONE;
    nt = 0;
    for (i = 0; i < ne; i++) {
        uint32_t e = (uint32_t)i, f, g, t;
        if (d.org[e] == NOE || hid[e ^ 1u] != CDTP_HNONE)
            continue; /* deleted, or its left face already read */
        f = d.r[1][e ^ 1u]; /* frame-0 lnext */
        g = d.r[1][f ^ 1u];
        if (d.r[1][g ^ 1u] != e)
            continue; /* the outer face */
        if (nt >= 2u * m) {
            st = ERD_E_INTERNAL;
            goto dc_done;
        }
        t = nt++;
        /* frame-ccw (a, b, c) along e, f, g: the CDT triangle (a, c, b),
         * whose edges a->c, c->b, b->a run along the reverses of g, f, e */
        hid[g ^ 1u] = 3u * t;
        hid[f ^ 1u] = 3u * t + 1u;
        hid[e ^ 1u] = 3u * t + 2u;
    }
    /* Nothing of the triangulation has changed until here. */
    for (i = 0; i < ne; i++) {
        uint32_t h = hid[i];
        if (h != CDTP_HNONE) {
            uint32_t v = vid[d.org[i]];
            c->tri[(size_t)h + 3u * (size_t)(h / 3u)] = v;
            c->tri[(size_t)h + 3u * (size_t)(h / 3u) + 3u] = hid[i ^ 1u];
            c->vedge[v] = h;
        }
    }
    for (i = 0; i < m; i++)
        c->vxy[vid[i]] = pts[i];
    c->nv = m;
    c->nt = nt;
    c->last_t = 0;
    if (erdp_cdt_grid_fit(c, c->nv) == ERD_OK)
        erdp_cdt_grid_rebuild(c);
dc_done:
    erdp_free(a, d.org);
    erdp_free(a, d.r[0]);
    erdp_free(a, d.r[1]);
    erdp_free(a, hid);
done:
    erdp_free(a, dp);
    erdp_free(a, lists.R);
    erdp_free(a, xcount);
    erdp_free(a, pts);
    erdp_free(a, vid);
    erdp_free(a, seen);
    if (st != ERD_OK)
        return erdp_cdt_fail(c, st, "sorted build failed");
    return ERD_OK;
}
