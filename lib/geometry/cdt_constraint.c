/*
 * Constraint insertion.
 *
 * 1. Check (read only): walk from v0 to v1 through the triangulation. The
 *    segment is cut at every vertex lying on it; between two such vertices
 *    it either follows an existing edge or crosses edges. Crossing a
 *    constrained edge refuses the whole constraint (ERD_E_CROSSING) before
 *    anything changes; the walk also sizes the scratch arrays, which are
 *    reserved before the first mutation, so ENOMEM cannot strike mid-way.
 * 2. For each piece a-b that crosses edges: flip the crossing edges away
 *    (Sloan's queue: a crossing edge whose quadrilateral is strictly convex
 *    is flipped; if the new diagonal still crosses it goes to the back of
 *    the queue, as does an edge that cannot be flipped yet). Flips handle
 *    every pseudo-polygon shape, including vertices hanging inside the
 *    cavity. Then mark a-b constrained and restore the Delaunay property
 *    with Lawson flips on the perturbed incircle inside the cavity (the
 *    triangles first crossed; the CDT changes nowhere else). The result is
 *    the unique perturbed CDT, the same as any other method reaching local
 *    Delaunayhood, e.g. CGAL's hole retriangulation plus propagating flips.
 */
#include <stdlib.h>

#include "geometry/cdt_impl.h"

enum { LEAVE_EDGE = 0, LEAVE_CROSS = 1 };

/*
 * Visit the half-edges leaving x (one per triangle of its star: h with
 * origin x): counter-clockwise from vedge[x] until the sweep closes, and if
 * it meets the hull, clockwise from vedge[x] for the rest of the fan. The
 * iterator keeps its state in `it`; erdp_cdt_star_next returns ERD_NONE at the
 * end (or after nt steps, which only corruption can cause).
 */
typedef struct star_iter {
    uint32_t start, h, steps;
    int dir; /* 0: counter-clockwise, 1: clockwise, 2: done */
} star_iter;

static void star_begin(const erd_cdt *c, uint32_t x, star_iter *it)
{
    it->start = it->h = c->vedge[x];
    it->steps = 0;
    it->dir = 0;
}

static uint32_t star_next(const erd_cdt *c, star_iter *it)
{
    uint32_t cur = it->h, w;
    if (it->dir == 2 || it->steps++ > c->nt)
        return ERD_NONE;
    if (it->dir == 0) {
        w = CDTP_TW(c, erdp_cdt_prev(cur)) & CDTP_HMASK; /* next triangle CCW */
        if (w == it->start) {
            it->dir = 2;
        } else if (w == CDTP_HNONE) {
            /* continue clockwise from the start, skipping it */
            uint32_t in = CDTP_TW(c, it->start) & CDTP_HMASK;
            if (in == CDTP_HNONE)
                it->dir = 2;
            else {
                it->dir = 1;
                it->h = erdp_cdt_next(in);
            }
        } else
            it->h = w;
    } else {
        uint32_t in = CDTP_TW(c, cur) & CDTP_HMASK;
        if (in == CDTP_HNONE)
            it->dir = 2;
        else
            it->h = erdp_cdt_next(in);
    }
    return cur;
}

/*
 * How the ray a->b leaves vertex a: along an edge to a vertex w on the
 * segment (LEAVE_EDGE, *he = a half-edge of that edge), or through the
 * interior of the edge opposite a in some triangle (LEAVE_CROSS, *he = that
 * edge's half-edge, running from its right to its left end).
 */
static erd_status leave_vertex(const erd_cdt *c, uint32_t a, uint32_t b, int *kind,
                               uint32_t *he, uint32_t *w)
{
    star_iter it;
    uint32_t h;
    int64_t dx = (int64_t)c->vxy[b].x - c->vxy[a].x, dy = (int64_t)c->vxy[b].y - c->vxy[a].y;
    star_begin(c, a, &it);
    while ((h = star_next(c, &it)) != ERD_NONE) {
        uint32_t r = CDTP_HV(c, erdp_cdt_next(h)), l = CDTP_HV(c, erdp_cdt_prev(h));
        int64_t o1 = erdp_cdt_orient(c, a, r, b), o2 = erdp_cdt_orient(c, a, l, b);
        if (o1 > 0 && o2 < 0) {
            *kind = LEAVE_CROSS;
            *he = erdp_cdt_next(h);
            *w = ERD_NONE;
            return ERD_OK;
        }
        if (o1 == 0 && ((int64_t)c->vxy[r].x - c->vxy[a].x) * dx +
                               ((int64_t)c->vxy[r].y - c->vxy[a].y) * dy > 0) {
            *kind = LEAVE_EDGE;
            *he = h;
            *w = r;
            return ERD_OK;
        }
        if (o2 == 0 && ((int64_t)c->vxy[l].x - c->vxy[a].x) * dx +
                               ((int64_t)c->vxy[l].y - c->vxy[a].y) * dy > 0) {
            *kind = LEAVE_EDGE;
            *he = erdp_cdt_prev(h);
            *w = l;
            return ERD_OK;
        }
    }
    return ERD_E_INTERNAL;
}

/* Across the crossed half-edge h (right -> left end): either the far vertex
 * lies on the line v0-v1 (*won = it), or *next = the next crossed half-edge
 * (again right -> left, in the far triangle). */
static erd_status cross_step(const erd_cdt *c, uint32_t v0, uint32_t v1, uint32_t h,
                             uint32_t *next, uint32_t *won)
{
    uint32_t g = CDTP_TW(c, h) & CDTP_HMASK, w;
    int64_t o;
    if (g == CDTP_HNONE)
        return ERD_E_INTERNAL;
    w = CDTP_HV(c, erdp_cdt_prev(g));
    o = erdp_cdt_orient(c, v0, v1, w);
    *won = ERD_NONE;
    if (o == 0)
        *won = w;
    else if (o > 0)
        *next = erdp_cdt_next(g); /* w is left: cross (R, w) */
    else
        *next = erdp_cdt_prev(g); /* w is right: cross (w, L) */
    return ERD_OK;
}

static int set_constrained(erd_cdt *c, uint32_t h)
{
    uint32_t g = CDTP_TW(c, h) & CDTP_HMASK;
    if (CDTP_TW(c, h) & CDTP_CFLAG)
        return 0;
    CDTP_TW(c, h) |= CDTP_CFLAG;
    if (g != CDTP_HNONE)
        CDTP_TW(c, g) |= CDTP_CFLAG;
    c->ncons++;
    return 1;
}

/* Half-edge from x to y, or ERD_NONE. */
static uint32_t find_edge(const erd_cdt *c, uint32_t x, uint32_t y)
{
    star_iter it;
    uint32_t h;
    star_begin(c, x, &it);
    while ((h = star_next(c, &it)) != ERD_NONE)
        if (CDTP_HV(c, erdp_cdt_next(h)) == y)
            return h;
    return ERD_NONE;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

static int in_cavity(const erdp_cdt_u32vec *cav, uint32_t t)
{
    size_t lo = 0, hi = cav->len;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (cav->a[mid] == t)
            return 1;
        if (cav->a[mid] < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return 0;
}

static int crosses(const erd_cdt *c, uint32_t a, uint32_t b, uint32_t x, uint32_t y)
{
    int64_t ox = erdp_cdt_orient(c, a, b, x), oy = erdp_cdt_orient(c, a, b, y);
    return (ox > 0 && oy < 0) || (ox < 0 && oy > 0);
}

/*
 * Piece a-b crossing k edges, the first being h. Scratch was reserved:
 * s_tris k+1 triangles, s_stack 3k words (the queue ring: the edge's two
 * vertices and the half-edge where it was last seen).
 */
static erd_status insert_piece(erd_cdt *c, uint32_t v0, uint32_t v1, uint32_t a, uint32_t b,
                               uint32_t h, uint32_t k)
{
    erdp_cdt_u32vec *cav = &c->s_tris;
    uint32_t *q = c->s_stack.a, qhead = 0, qlen = 0, won = ERD_NONE, i, he;
    uint64_t guard, limit;
    int changed;
    /* Collect the cavity and the crossed edges (as vertex pairs). */
    cav->len = 0;
    cav->a[cav->len++] = h / 3u;
    for (i = 0; i < k; i++) {
        uint32_t next = ERD_NONE;
        q[3 * qlen] = CDTP_HV(c, h);
        q[3 * qlen + 1] = CDTP_HV(c, erdp_cdt_next(h));
        q[3 * qlen + 2] = h;
        qlen++;
        cav->a[cav->len++] = (CDTP_TW(c, h) & CDTP_HMASK) / 3u;
        if (cross_step(c, v0, v1, h, &next, &won) != ERD_OK)
            return ERD_E_INTERNAL;
        if (won != ERD_NONE)
            break;
        h = next;
    }
    if (won != b || qlen != k)
        return ERD_E_INTERNAL;
    if (cav->len <= 32) { /* usually a handful: insertion sort */
        size_t x, y;
        for (x = 1; x < cav->len; x++) {
            uint32_t v = cav->a[x];
            for (y = x; y > 0 && cav->a[y - 1] > v; y--)
                cav->a[y] = cav->a[y - 1];
            cav->a[y] = v;
        }
    } else
        qsort(cav->a, cav->len, sizeof *cav->a, cmp_u32);
    /* Sloan's flips until no edge crosses a-b. */
    limit = 8u * (uint64_t)(k + 1) * (k + 1) + 64u;
    for (guard = 0; qlen > 0 && guard < limit; guard++) {
        uint32_t x = q[3 * qhead], y = q[3 * qhead + 1], t, j, p, d, g;
        he = q[3 * qhead + 2]; /* where it was; flips may have moved it */
        qhead = qhead + 1 == k ? 0 : qhead + 1;
        qlen--;
        if (CDTP_HV(c, he) != x || CDTP_HV(c, erdp_cdt_next(he)) != y)
            he = find_edge(c, x, y);
        if (he == ERD_NONE)
            return ERD_E_INTERNAL;
        g = CDTP_TW(c, he) & CDTP_HMASK;
        if (g == CDTP_HNONE)
            return ERD_E_INTERNAL;
        t = he / 3u;
        j = he % 3u;
        p = CDTP_HV(c, erdp_cdt_prev(he));
        d = CDTP_HV(c, erdp_cdt_prev(g));
        if (erdp_cdt_orient(c, p, x, d) > 0 && erdp_cdt_orient(c, d, y, p) > 0) {
            erdp_cdt_flip(c, t, j); /* now t = (p, x, d): its edge 2 runs d -> p */
            if (!crosses(c, a, b, p, d))
                continue;
            he = 3u * t + 2u;
            x = d;
            y = p;
        }
        /* still crossing: to the back of the queue */
        {
            uint32_t tail = (qhead + qlen) % k;
            q[3 * tail] = x;
            q[3 * tail + 1] = y;
            q[3 * tail + 2] = he;
            qlen++;
        }
    }
    if (qlen > 0)
        return ERD_E_INTERNAL;
    he = find_edge(c, a, b);
    if (he == ERD_NONE)
        return ERD_E_INTERNAL;
    set_constrained(c, he);
    /* Lawson flips inside the cavity until every interior edge is legal. */
    changed = 1;
    for (guard = 0; changed && guard < limit; guard++) {
        size_t s;
        changed = 0;
        for (s = 0; s < cav->len; s++) {
            uint32_t t = cav->a[s];
            for (i = 0; i < 3; i++) {
                uint32_t e = 3u * t + i, w = CDTP_TW(c, e), g = w & CDTP_HMASK;
                if ((w & CDTP_CFLAG) || g == CDTP_HNONE || g < e || !in_cavity(cav, g / 3u))
                    continue;
                if (erdp_cdt_in_circle(c, g / 3u, CDTP_HV(c, erdp_cdt_prev(e)))) {
                    erdp_cdt_flip(c, t, i);
                    changed = 1;
                }
            }
        }
    }
    return changed ? ERD_E_INTERNAL : ERD_OK;
}

erd_status erd_cdt_insert_constraint(erd_cdt *cdt, uint32_t v0, uint32_t v1)
{
    erd_cdt *c = cdt;
    uint32_t cur, kmax = 0, guard, added = 0, pieces = 0;
    erd_status st;
    if (c == NULL)
        return ERD_E_INVALID_ARG;
    if (c->degenerate)
        return erdp_cdt_fail(c, ERD_E_UNSUPPORTED, "a 1-D domain has no constraints");
    if (v0 >= c->nv || v1 >= c->nv)
        return erdp_cdt_fail(c, ERD_E_INVALID_ARG, "constraint %u-%u: no such vertex",
                         (unsigned)v0, (unsigned)v1);
    if (v0 == v1)
        return erdp_cdt_fail(c, ERD_E_INVALID_ARG, "constraint %u-%u has zero length", (unsigned)v0,
                         (unsigned)v1);
    /* 1. Check the whole chain without changing anything, and record its
     * pieces (start vertex, kind, first half-edge, crossings, end vertex)
     * in s_left. Later pieces' half-edges stay valid while earlier pieces
     * are inserted: a triangle meets the line in one segment, so the
     * cavities of different pieces are disjoint. */
    cur = v0;
    c->s_left.len = 0;
    for (guard = 0; cur != v1 && guard < c->nv; guard++) {
        int kind;
        uint32_t he, w, k = 0, g2, h0;
        uint32_t *rec;
        st = leave_vertex(c, cur, v1, &kind, &he, &w);
        if (st != ERD_OK)
            return erdp_cdt_fail(c, st, "constraint walk failed at vertex %u", (unsigned)cur);
        h0 = he;
        if (kind == LEAVE_CROSS) {
            for (g2 = 0; g2 <= c->nt; g2++) {
                uint32_t next = ERD_NONE;
                if (CDTP_TW(c, he) & CDTP_CFLAG) {
                    uint32_t x = CDTP_HV(c, he), y = CDTP_HV(c, erdp_cdt_next(he));
                    return erdp_cdt_fail(c, ERD_E_CROSSING,
                                     "constraint %u-%u crosses the constrained edge %u-%u",
                                     (unsigned)v0, (unsigned)v1, (unsigned)x, (unsigned)y);
                }
                k++;
                if (cross_step(c, v0, v1, he, &next, &w) != ERD_OK)
                    return erdp_cdt_fail(c, ERD_E_INTERNAL, "constraint walk left the domain");
                if (w != ERD_NONE)
                    break;
                he = next;
            }
            if (w == ERD_NONE)
                return erdp_cdt_fail(c, ERD_E_INTERNAL, "constraint walk did not end");
        }
        if (erdp_cdt_u32_reserve(c, &c->s_left, c->s_left.len + 5) != ERD_OK)
            return erdp_cdt_fail(c, ERD_E_NOMEM, "out of memory inserting a constraint");
        rec = c->s_left.a + c->s_left.len;
        rec[0] = cur;
        rec[1] = (uint32_t)kind;
        rec[2] = h0;
        rec[3] = k;
        rec[4] = w;
        c->s_left.len += 5;
        if (k > kmax)
            kmax = k;
        cur = w;
    }
    if (cur != v1)
        return erdp_cdt_fail(c, ERD_E_INTERNAL, "constraint walk did not reach its end");
    if (erdp_cdt_u32_reserve(c, &c->s_tris, (size_t)kmax + 1) != ERD_OK ||
        erdp_cdt_u32_reserve(c, &c->s_stack, 3 * (size_t)kmax + 3) != ERD_OK ||
        erdp_cdt_u32_reserve(c, &c->segs, c->segs.len + 2) != ERD_OK)
        return erdp_cdt_fail(c, ERD_E_NOMEM, "out of memory inserting a constraint");
    /* 2. Insert piece by piece. */
    for (pieces = 0; 5u * (size_t)pieces < c->s_left.len; pieces++) {
        const uint32_t *rec = c->s_left.a + 5u * (size_t)pieces;
        if (rec[1] == LEAVE_EDGE) {
            added += (uint32_t)set_constrained(c, rec[2]);
            continue;
        }
        st = insert_piece(c, v0, v1, rec[0], rec[4], rec[2], rec[3]);
        if (st != ERD_OK)
            return erdp_cdt_fail(c, st, "constraint %u-%u: cavity retriangulation failed",
                             (unsigned)v0, (unsigned)v1);
        added++;
    }
    /* Remember constraints made of several edges for the validator's
     * coverage check; a one-edge constraint is covered by its own flags,
     * which the flag and count checks guard (and point insertion splits). */
    if (added && pieces > 1) {
        c->segs.a[c->segs.len++] = v0;
        c->segs.a[c->segs.len++] = v1;
    }
    c->last_t = c->vedge[v1] / 3u;
    return ERD_OK;
}
