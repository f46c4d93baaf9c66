/*
 * Vertex removal (cdt_remove.h).
 *
 * 1. The star of v, counter-clockwise (for a vertex on the border, the fan
 *    from the hull edge leaving v to the one entering it), gives the link
 *    polygon P_0 .. P_(m-1) around v: its edges are the star's outer edges
 *    and, on the border, the new hull edge P_(m-1) -> P_0 through v's place.
 * 2. Ear clipping of that polygon, computed first into scratch (nothing
 *    changes if it fails): an ear is a strictly convex corner whose triangle
 *    holds no other polygon vertex, not even on its boundary.
 * 3. The m - 2 triangles overwrite the first star slots; their outer edges
 *    take the star's outer twins (constrained flags included), the
 *    diagonals pair up.
 * 4. Lawson flips with the CDT's one perturbed incircle criterion on every
 *    edge of the new triangles and of every flip's quadrilateral, never a
 *    constrained or hull edge: they end at the locally Delaunay, hence
 *    canonical, CDT (removal changes nothing outside the polygon).
 * 5. Compaction: the dead slots (two, one on the border) take the last
 *    triangles; the last vertex takes id v.
 */
#include <string.h>

#include "geometry/cdt_impl.h"
#include "geometry/cdt_remove.h"

/* Point an outer half-edge (word w = id | flag) back at `h`. */
static void link_back(erd_cdt *c, uint32_t w, uint32_t h)
{
    uint32_t g = w & CDTP_HMASK;
    if (g != CDTP_HNONE)
        c->tri[(size_t)g + 3u * (size_t)(g / 3u) + 3u] = h | (w & CDTP_CFLAG);
}

static int64_t orient_v(const erd_cdt *c, uint32_t a, uint32_t b, uint32_t d)
{
    return erdp_cdt_orient(c, a, b, d);
}

/* Ear clipping of polygon pv[0..m) (vertex ids, counter-clockwise) into
 * tris (3 * (m - 2) polygon indices). nx, pr: m words of scratch. 0 when no
 * ear is left (a corrupt polygon). */
static int clip_ears(const erd_cdt *c, const uint32_t *pv, uint32_t m, uint32_t *nx,
                     uint32_t *pr, uint32_t *tris)
{
    uint32_t left = m, j, cur = 0, nt = 0, tries;
    for (j = 0; j < m; j++) {
        nx[j] = j + 1 == m ? 0 : j + 1;
        pr[j] = j == 0 ? m - 1 : j - 1;
    }
    while (left > 3) {
        int found = 0;
        for (tries = 0; tries < left && !found; tries++, cur = nx[cur]) {
            uint32_t a = pr[cur], b = cur, d = nx[cur], q;
            int ok;
            if (orient_v(c, pv[a], pv[b], pv[d]) <= 0)
                continue;
            ok = 1;
            for (q = nx[d]; q != a && ok; q = nx[q])
                if (orient_v(c, pv[a], pv[b], pv[q]) >= 0 &&
                    orient_v(c, pv[b], pv[d], pv[q]) >= 0 &&
                    orient_v(c, pv[d], pv[a], pv[q]) >= 0)
                    ok = 0;
            if (!ok)
                continue;
            tris[3 * nt] = a;
            tris[3 * nt + 1] = b;
            tris[3 * nt + 2] = d;
            nt++;
            nx[a] = d;
            pr[d] = a;
            left--;
            cur = d;
            found = 1;
        }
        if (!found)
            return 0;
    }
    if (orient_v(c, pv[pr[cur]], pv[cur], pv[nx[cur]]) <= 0)
        return 0;
    tris[3 * nt] = pr[cur];
    tris[3 * nt + 1] = cur;
    tris[3 * nt + 2] = nx[cur];
    return 1;
}

/* Lawson flips from the half-edges in c->s_stack (len entries). */
static erd_status lawson(erd_cdt *c, size_t len)
{
    uint64_t guard, limit = 64u * (uint64_t)len + 4096u;
    erd_status st;
    for (guard = 0; len > 0; guard++) {
        uint32_t h = c->s_stack.a[--len], t = h / 3u, i = h % 3u, w, u, j, d;
        if (guard > limit)
            return ERD_E_INTERNAL;
        w = CDTP_TWI(c, t, i);
        if (w >= CDTP_HNONE) /* constrained (bit 31) or on the hull */
            continue;
        u = w / 3u;
        j = w % 3u;
        d = CDTP_V(c, u, j == 0 ? 2 : j - 1);
        if (!erdp_cdt_in_circle(c, t, d))
            continue;
        erdp_cdt_flip(c, t, i); /* t = (p, a, d), u = (d, b, p) */
        st = erdp_cdt_u32_reserve(c, &c->s_stack, len + 4);
        if (st == ERD_OK)
            st = erdp_cdt_u32_reserve(c, &c->s_flip, c->s_flip.len + 2);
        if (st != ERD_OK)
            return st;
        c->s_flip.a[c->s_flip.len++] = t;
        c->s_flip.a[c->s_flip.len++] = u;
        c->s_stack.a[len++] = 3u * t;
        c->s_stack.a[len++] = 3u * t + 1u;
        c->s_stack.a[len++] = 3u * u;
        c->s_stack.a[len++] = 3u * u + 1u;
    }
    return ERD_OK;
}

/* Move triangle `from` into the free slot `to`. */
static void move_triangle(erd_cdt *c, uint32_t from, uint32_t to)
{
    uint32_t i;
    memcpy(c->tri + 6u * (size_t)to, c->tri + 6u * (size_t)from, 6 * sizeof *c->tri);
    for (i = 0; i < 3; i++) {
        uint32_t v = CDTP_V(c, to, i);
        link_back(c, CDTP_TWI(c, to, i), 3u * to + i);
        if (c->vedge[v] / 3u == from)
            c->vedge[v] = 3u * to + c->vedge[v] % 3u;
    }
}

/* Give the last vertex id v (v's own data is gone). */
static void move_vertex(erd_cdt *c, uint32_t last, uint32_t v)
{
    uint32_t h, start, guard;
    size_t k;
    c->vxy[v] = c->vxy[last];
    c->vedge[v] = c->vedge[last];
    /* rename in every triangle of its star: counter-clockwise, then (on
     * the hull) clockwise from the start */
    start = h = c->vedge[v];
    for (guard = 0; guard <= c->nt; guard++) {
        uint32_t w;
        CDTP_HV(c, h) = v;
        w = CDTP_TW(c, erdp_cdt_prev(h)) & CDTP_HMASK;
        if (w == start || w == CDTP_HNONE) {
            if (w == CDTP_HNONE) {
                uint32_t in = CDTP_TW(c, start) & CDTP_HMASK;
                while (in != CDTP_HNONE && guard++ <= c->nt) {
                    h = erdp_cdt_next(in);
                    CDTP_HV(c, h) = v;
                    in = CDTP_TW(c, h) & CDTP_HMASK;
                }
            }
            break;
        }
        h = w;
    }
    for (k = 0; k < c->segs.len; k++)
        if (c->segs.a[k] == last)
            c->segs.a[k] = v;
    if (c->grid != NULL) {
        size_t cell = (size_t)(c->vxy[v].y >> c->gshift) * c->gw + (c->vxy[v].x >> c->gshift);
        if (c->grid[cell] == last)
            c->grid[cell] = v;
    }
}

erd_status erdp_cdt_remove_vertex(erd_cdt *c, uint32_t v, uint32_t *moved, uint32_t tmoves[4],
                                  uint32_t *ntmoves, const uint32_t **touched,
                                  uint32_t *ntouched)
{
    uint32_t h, start, k = 0, m, j, guard, nnew, ndead, dead[2];
    uint32_t *hs, *pv, *ow, *nx, *pr, *tris, *slot;
    int32_t x, y;
    int hull;
    size_t need;
    erd_status st;
    if (c == NULL || moved == NULL || tmoves == NULL || ntmoves == NULL ||
        (touched == NULL) != (ntouched == NULL))
        return ERD_E_INVALID_ARG;
    *ntmoves = 0;
    if (c->degenerate)
        return ERD_E_UNSUPPORTED;
    if (v < 4 || v >= c->nv)
        return ERD_E_INVALID_ARG;
    x = c->vxy[v].x;
    y = c->vxy[v].y;
    hull = x == 0 || y == 0 || (uint32_t)x == c->w - 1 || (uint32_t)y == c->h - 1;
    /* 1. the star, from the start of the fan on the hull */
    h = c->vedge[v];
    if (hull)
        for (guard = 0; guard <= c->nt; guard++) {
            uint32_t in = CDTP_TW(c, h) & CDTP_HMASK;
            if (in == CDTP_HNONE)
                break;
            h = erdp_cdt_next(in);
        }
    start = h;
    for (guard = 0; guard <= c->nt; guard++) {
        uint32_t w;
        st = erdp_cdt_u32_reserve(c, &c->s_tris, (size_t)k + 1);
        if (st != ERD_OK)
            return ERD_E_NOMEM;
        c->s_tris.a[k++] = h;
        w = CDTP_TW(c, erdp_cdt_prev(h)) & CDTP_HMASK;
        if (w == start || w == CDTP_HNONE)
            break;
        h = w;
    }
    if (guard > c->nt || k < (hull ? 2u : 3u))
        return ERD_E_INTERNAL;
    m = hull ? k + 1 : k;
    /* scratch: link vertices, outer words (m each), next/prev (m each),
     * triangles 3 (m - 2), in s_left (pv, ow, nx, pr) and s_right (tris) */
    need = 4 * (size_t)m;
    if (erdp_cdt_u32_reserve(c, &c->s_left, need) != ERD_OK ||
        erdp_cdt_u32_reserve(c, &c->s_right, 3 * (size_t)m) != ERD_OK ||
        erdp_cdt_u32_reserve(c, &c->s_stack, 3 * (size_t)m + 4) != ERD_OK ||
        erdp_cdt_u32_reserve(c, &c->s_flip, (size_t)m) != ERD_OK)
        return ERD_E_NOMEM;
    hs = c->s_tris.a;
    pv = c->s_left.a;
    ow = pv + m;
    nx = ow + m;
    pr = nx + m;
    tris = c->s_right.a;
    for (j = 0; j < k; j++) {
        uint32_t hj = hs[j], out = erdp_cdt_next(hj);
        /* no constrained edge at v: the edge leaving v and the one entering */
        if ((CDTP_TW(c, hj) & CDTP_CFLAG) || (CDTP_TW(c, erdp_cdt_prev(hj)) & CDTP_CFLAG))
            return ERD_E_INVALID_ARG;
        pv[j] = CDTP_HV(c, out);
        ow[j] = CDTP_TW(c, out);
    }
    if (hull) {
        pv[k] = CDTP_HV(c, erdp_cdt_prev(hs[k - 1]));
        ow[k] = CDTP_HNONE;
    }
    /* 2. ear clipping into scratch; nothing has changed yet */
    if (!clip_ears(c, pv, m, nx, pr, tris))
        return ERD_E_INTERNAL;
    /* 3. the new triangles in the first star slots; a polygon edge's outer
     * word is ow[] of its start, which a diagonal replaces by the half-edge
     * of the triangle cut off (link_back then closes the pair) */
    nnew = m - 2;
    slot = hs; /* hs[j] / 3 are the star's triangles */
    for (j = 0; j < nnew; j++) {
        uint32_t a = tris[3 * j], b = tris[3 * j + 1], d = tris[3 * j + 2];
        uint32_t t = slot[j] / 3u, wa = ow[a], wb = ow[b];
        uint32_t wd = j + 1 == nnew ? ow[d] : CDTP_HNONE;
        erdp_cdt_put(c, t, pv[a], pv[b], pv[d], wa, wb, wd);
        link_back(c, wa, 3u * t);
        link_back(c, wb, 3u * t + 1u);
        if (j + 1 == nnew)
            link_back(c, wd, 3u * t + 2u);
        else
            ow[a] = 3u * t + 2u; /* edge a -> d of what is left */
        c->vedge[pv[a]] = 3u * t;
        c->vedge[pv[b]] = 3u * t + 1u;
        c->vedge[pv[d]] = 3u * t + 2u;
        c->s_flip.a[j] = t;
        c->s_stack.a[3 * j] = 3u * t;
        c->s_stack.a[3 * j + 1] = 3u * t + 1u;
        c->s_stack.a[3 * j + 2] = 3u * t + 2u;
    }
    c->s_flip.len = nnew;
    ndead = k - nnew;
    for (j = 0; j < ndead; j++)
        dead[j] = slot[nnew + j] / 3u;
    /* the dead slots must not be reached: the new triangles link only to
     * each other and to the outside */
    st = lawson(c, 3 * (size_t)nnew);
    if (st != ERD_OK)
        return st;
    /* 5. compaction, the higher dead slot first */
    if (ndead == 2 && dead[0] < dead[1]) {
        uint32_t s = dead[0];
        dead[0] = dead[1];
        dead[1] = s;
    }
    for (j = 0; j < ndead; j++) {
        uint32_t last = c->nt - 1;
        size_t q;
        if (dead[j] != last) {
            move_triangle(c, last, dead[j]);
            tmoves[2 * *ntmoves] = last;
            tmoves[2 * *ntmoves + 1] = dead[j];
            ++*ntmoves;
            for (q = 0; q < c->s_flip.len; q++)
                if (c->s_flip.a[q] == last)
                    c->s_flip.a[q] = dead[j];
        }
        c->nt--;
    }
    /* the slots written, each once (a dead slot is never written) */
    {
        size_t q, r, nw = 0;
        for (q = 0; q < c->s_flip.len; q++) {
            int dup = 0;
            for (r = 0; r < nw && !dup; r++)
                dup = c->s_flip.a[r] == c->s_flip.a[q];
            if (!dup)
                c->s_flip.a[nw++] = c->s_flip.a[q];
        }
        c->s_flip.len = nw;
        if (touched != NULL) {
            *touched = c->s_flip.a;
            *ntouched = (uint32_t)nw;
        }
    }
    if (c->grid != NULL) {
        size_t cell = (size_t)(y >> c->gshift) * c->gw + (size_t)(x >> c->gshift);
        if (c->grid[cell] == v) {
            c->grid[cell] = ERD_NONE;
            for (j = 0; j < m; j++) /* a neighbour in the same cell, if any */
                if ((size_t)(c->vxy[pv[j]].y >> c->gshift) * c->gw +
                        (c->vxy[pv[j]].x >> c->gshift) == cell)
                    c->grid[cell] = pv[j];
        }
    }
    {
        uint32_t last = c->nv - 1;
        /* a neighbour that is the last vertex is renamed below: fix the cell
         * it may have just been given */
        if (v != last) {
            move_vertex(c, last, v);
            *moved = last;
        } else {
            *moved = ERD_NONE;
        }
        c->nv--;
    }
    c->last_t = c->vedge[pv[0] == c->nv ? v : pv[0]] / 3u;
    return ERD_OK;
}
