/* Point insertion: face and edge splits, Lawson flips around the new vertex
 * with the perturbed incircle, single and bulk insertion. */
#include <string.h>

#include "geometry/cdt_impl.h"

/* Point an outer half-edge (word w = id | flag) back at `h`. */
static inline void link_back(erd_cdt *c, uint32_t w, uint32_t h)
{
    uint32_t g = w & CDTP_HMASK;
    if (g != CDTP_HNONE) /* the word of g: 6 (g / 3) + 3 + g % 3 */
        c->tri[(size_t)g + 3u * (size_t)(g / 3u) + 3u] = h | (w & CDTP_CFLAG);
}

void erdp_cdt_flip(erd_cdt *c, uint32_t t, uint32_t i)
{
    uint32_t i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
    uint32_t a = CDTP_V(c, t, i), b = CDTP_V(c, t, i1), p = CDTP_V(c, t, i2);
    uint32_t g = CDTP_TWI(c, t, i) & CDTP_HMASK, u = g / 3u, j = g - 3u * u;
    uint32_t j1 = j == 2 ? 0 : j + 1, j2 = j == 0 ? 2 : j - 1;
    uint32_t d = CDTP_V(c, u, j2);
    uint32_t x1 = CDTP_TWI(c, t, i2), x2 = CDTP_TWI(c, t, i1);
    uint32_t y1 = CDTP_TWI(c, u, j1), y2 = CDTP_TWI(c, u, j2);
    erdp_cdt_put(c, t, p, a, d, x1, y1, 3u * u + 2u);
    erdp_cdt_put(c, u, d, b, p, y2, x2, 3u * t + 2u);
    link_back(c, x1, 3u * t);
    link_back(c, y1, 3u * t + 1u);
    link_back(c, y2, 3u * u);
    link_back(c, x2, 3u * u + 1u);
    c->vedge[p] = 3u * t;
    c->vedge[a] = 3u * t + 1u;
    c->vedge[d] = 3u * u;
    c->vedge[b] = 3u * u + 1u;
}

/*
 * Restore the Delaunay property around the new vertex p, which is corner k
 * of triangle t, sweeping its star counter-clockwise. Only link edges (those
 * opposite p) can be illegal; a flip replaces the current link edge by two
 * that are checked next, and never touches triangles already passed, so one
 * sweep suffices: for a hull vertex from the first triangle of the fan to
 * the last, otherwise once round until the spoke p->stop comes back (spokes
 * are never flipped). Needs no memory.
 */
static erd_status legalize(erd_cdt *c, uint32_t p, uint32_t t, uint32_t k, int fan)
{
    /* The spoke from p to the first triangle's next corner stays in that
     * triangle through its flips (they keep p->a in t), so coming back to
     * that triangle closes the sweep. */
    uint32_t stop = fan ? ERD_NONE : t;
    int32_t px = c->vxy[p].x, py = c->vxy[p].y;
    uint64_t guard, limit = 4u * (uint64_t)c->nt + 64u;
    for (guard = 0; guard < limit; guard++) {
        uint32_t k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
        uint32_t w = CDTP_TWI(c, t, k1), h;
        /* w < CDTP_HNONE: neither constrained (bit 31) nor on the hull */
        if (w < CDTP_HNONE && erdp_cdt_in_circle_pt(c, w / 3u, px, py)) {
            erdp_cdt_flip(c, t, k1); /* now t = (p, a, d) */
            k = 0;
            continue;
        }
        h = CDTP_TWI(c, t, k2) & CDTP_HMASK;
        if (h == CDTP_HNONE)
            return ERD_OK; /* end of a hull fan */
        t = h / 3u;
        k = h - 3u * t;
        if (t == stop)
            return ERD_OK;
    }
    return ERD_E_INTERNAL;
}

erd_status erdp_cdt_insert_located(erd_cdt *c, int32_t x, int32_t y, uint32_t t, int where,
                               uint32_t *vout)
{
    uint32_t p = c->nv;
    c->vxy[p].x = (uint16_t)x;
    c->vxy[p].y = (uint16_t)y;
    c->nv++;
    if (where == 3) {
        uint32_t v0 = CDTP_V(c, t, 0), v1 = CDTP_V(c, t, 1), v2 = CDTP_V(c, t, 2);
        uint32_t w0 = CDTP_TWI(c, t, 0), w1 = CDTP_TWI(c, t, 1), w2 = CDTP_TWI(c, t, 2);
        uint32_t t1 = c->nt, t2 = c->nt + 1;
        c->nt += 2;
        erdp_cdt_put(c, t, v0, v1, p, w0, 3u * t1 + 2u, 3u * t2 + 1u);
        erdp_cdt_put(c, t1, v1, v2, p, w1, 3u * t2 + 2u, 3u * t + 1u);
        erdp_cdt_put(c, t2, v2, v0, p, w2, 3u * t + 2u, 3u * t1 + 1u);
        link_back(c, w1, 3u * t1);
        link_back(c, w2, 3u * t2);
        c->vedge[v0] = 3u * t;
        c->vedge[v1] = 3u * t1;
        c->vedge[v2] = 3u * t2;
        c->vedge[p] = 3u * t + 2u;
        *vout = p;
        return legalize(c, p, t, 2, 0);
    } else {
        uint32_t i = (uint32_t)where, i1 = i == 2 ? 0 : i + 1, i2 = i == 0 ? 2 : i - 1;
        uint32_t a = CDTP_V(c, t, i), b = CDTP_V(c, t, i1), cc = CDTP_V(c, t, i2);
        uint32_t we = CDTP_TWI(c, t, i), g = we & CDTP_HMASK, flag = we & CDTP_CFLAG;
        uint32_t t_bc = CDTP_TWI(c, t, i1), t_ca = CDTP_TWI(c, t, i2);
        uint32_t t2 = c->nt;
        if (flag)
            c->ncons++; /* the constrained edge becomes two */
        if (g == CDTP_HNONE) {
            c->nt += 1;
            erdp_cdt_put(c, t, cc, a, p, t_ca, CDTP_HNONE | flag, 3u * t2);
            erdp_cdt_put(c, t2, cc, p, b, 3u * t + 2u, CDTP_HNONE | flag, t_bc);
            link_back(c, t_ca, 3u * t);
            link_back(c, t_bc, 3u * t2 + 2u);
            c->vedge[cc] = 3u * t;
            c->vedge[a] = 3u * t + 1u;
            c->vedge[p] = 3u * t + 2u;
            c->vedge[b] = 3u * t2 + 2u;
            *vout = p;
            return legalize(c, p, t2, 1, 1);
        } else {
            uint32_t u = g / 3u, j = g % 3u, j1 = j == 2 ? 0 : j + 1, j2 = j == 0 ? 2 : j - 1;
            uint32_t d = CDTP_V(c, u, j2);
            uint32_t u_ad = CDTP_TWI(c, u, j1), u_db = CDTP_TWI(c, u, j2);
            uint32_t u2 = c->nt + 1;
            c->nt += 2;
            erdp_cdt_put(c, t, cc, a, p, t_ca, (3u * u2 + 1u) | flag, 3u * t2);
            erdp_cdt_put(c, t2, cc, p, b, 3u * t + 2u, (3u * u + 1u) | flag, t_bc);
            erdp_cdt_put(c, u, d, b, p, u_db, (3u * t2 + 1u) | flag, 3u * u2);
            erdp_cdt_put(c, u2, d, p, a, 3u * u + 2u, (3u * t + 1u) | flag, u_ad);
            link_back(c, t_ca, 3u * t);
            link_back(c, t_bc, 3u * t2 + 2u);
            link_back(c, u_db, 3u * u);
            link_back(c, u_ad, 3u * u2 + 2u);
            c->vedge[cc] = 3u * t;
            c->vedge[a] = 3u * t + 1u;
            c->vedge[p] = 3u * t + 2u;
            c->vedge[b] = 3u * t2 + 2u;
            c->vedge[d] = 3u * u;
            *vout = p;
            return legalize(c, p, t, 2, 0);
        }
    }
}

static int in_domain(const erd_cdt *c, int32_t x, int32_t y)
{
    return x >= 0 && y >= 0 && (uint32_t)x < c->w && (uint32_t)y < c->h;
}

/* Degenerate (1-D) domain: vertices only, indexed by position on the line. */
static erd_status insert_line(erd_cdt *c, int32_t x, int32_t y, uint32_t *vertex)
{
    uint32_t pos = c->h == 1 ? (uint32_t)x : (uint32_t)y, v = c->line[pos];
    if (v != ERD_NONE) {
        if (vertex)
            *vertex = v;
        return ERD_DUPLICATE;
    }
    if (erdp_cdt_reserve_vertices(c, c->nv + 1) != ERD_OK)
        return erdp_cdt_fail(c, ERD_E_NOMEM, "out of memory growing the vertex array");
    v = c->nv++;
    c->vxy[v].x = (uint16_t)x;
    c->vxy[v].y = (uint16_t)y;
    c->vedge[v] = ERD_NONE;
    c->line[pos] = v;
    if (vertex)
        *vertex = v;
    return ERD_OK;
}

static erd_status reserve_for(erd_cdt *c, size_t n)
{
    if ((uint64_t)c->nv + n > (uint64_t)UINT32_MAX - 2u ||
        (uint64_t)c->nt + 2u * (uint64_t)n > CDTP_MAX_TRIANGLES)
        return erdp_cdt_fail(c, ERD_E_LIMIT, "the triangulation would exceed its size limit");
    if (erdp_cdt_reserve_vertices(c, c->nv + (uint32_t)n) != ERD_OK ||
        erdp_cdt_reserve_triangles(c, c->nt + 2u * (uint32_t)n) != ERD_OK)
        return erdp_cdt_fail(c, ERD_E_NOMEM, "out of memory growing the triangulation");
    return ERD_OK;
}

/* Insert one in-domain point, capacity reserved, walking from `start`. */
static erd_status insert_one(erd_cdt *c, int32_t x, int32_t y, uint32_t start, uint32_t *v)
{
    uint32_t t;
    int where;
    erd_status st = erdp_cdt_walk(c, start, x, y, &c->rng, &t, &where);
    if (st != ERD_OK)
        return erdp_cdt_fail(c, st, "point location failed (corrupt triangulation)");
    if (where >= 4) {
        *v = CDTP_V(c, t, (uint32_t)(where - 4));
        c->last_t = t;
        return ERD_DUPLICATE;
    }
    st = erdp_cdt_insert_located(c, x, y, t, where, v);
    if (st != ERD_OK)
        return erdp_cdt_fail(c, st, "Delaunay restoration exceeded its bound");
    c->last_t = c->vedge[*v] / 3u;
    return ERD_OK;
}

erd_status erd_cdt_insert_point(erd_cdt *cdt, int32_t x, int32_t y, uint32_t hint,
                                        uint32_t *vertex)
{
    uint32_t v;
    erd_status st;
    if (cdt == NULL)
        return ERD_E_INVALID_ARG;
    if (!in_domain(cdt, x, y))
        return erdp_cdt_fail(cdt, ERD_E_OUT_OF_DOMAIN, "point (%ld, %ld) is outside the %ux%u domain",
                         (long)x, (long)y, (unsigned)cdt->w, (unsigned)cdt->h);
    if (cdt->degenerate)
        return insert_line(cdt, x, y, vertex);
    st = reserve_for(cdt, 1);
    if (st != ERD_OK)
        return st;
    st = insert_one(cdt, x, y, erdp_cdt_start_triangle(cdt, x, y, hint), &v);
    if (st < 0)
        return st;
    if (st == ERD_OK) {
        erdp_cdt_grid_add(cdt, v);
        if ((uint64_t)cdt->gw * cdt->gh * 8u < cdt->nv && cdt->gshift > 0)
            (void)erdp_cdt_grid_fit(cdt, cdt->nv); /* failure only slows walks */
    }
    if (vertex)
        *vertex = v;
    return st;
}

static unsigned popcount64(uint64_t x)
{
#if defined(__GNUC__) && defined(__POPCNT__) /* else a libgcc call */
    return (unsigned)__builtin_popcountll(x);
#else
    x = x - ((x >> 1) & 0x5555555555555555ull);
    x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
    return (unsigned)((x * 0x0101010101010101ull) >> 56);
#endif
}

/*
 * Give the vertices nv0.. (created in spatial order) the ids that one-by-one
 * insertion in input order would give: by the smallest input index that
 * maps to each (first[j]). Uses first[] in place as the new-id table, a bit
 * set over input indices and its prefix counts; permutes the vertex arrays
 * in place by following cycles.
 */
static void renumber(erd_cdt *c, uint32_t nv0, uint32_t *first, uint64_t *bits, uint32_t *pre,
                     size_t n, uint32_t *ids)
{
    uint32_t nnew = c->nv - nv0, j, sum = 0;
    size_t i, nw = (n + 63) / 64, nt6 = 6u * (size_t)c->nt;
    for (i = 0; i < nw; i++)
        bits[i] = 0;
    for (j = 0; j < nnew; j++)
        bits[first[j] / 64] |= 1ull << (first[j] % 64);
    for (i = 0; i < nw; i++) {
        pre[i] = sum;
        sum += popcount64(bits[i]);
    }
    for (j = 0; j < nnew; j++) {
        uint32_t m = first[j];
        first[j] = nv0 + pre[m / 64] + popcount64(bits[m / 64] & ((1ull << (m % 64)) - 1u));
    }
    if (ids != NULL)
        for (i = 0; i < n; i++)
            if (ids[i] >= nv0)
                ids[i] = first[ids[i] - nv0];
    for (i = 0; i < nt6; i += 6) {
        uint32_t *p = c->tri + i;
        if (p[0] >= nv0) p[0] = first[p[0] - nv0];
        if (p[1] >= nv0) p[1] = first[p[1] - nv0];
        if (p[2] >= nv0) p[2] = first[p[2] - nv0];
    }
    /* Move vertex j to first[j]; bit 31 of first[] marks done (ids stay
     * below 2^31 since triangles are capped at CDTP_MAX_TRIANGLES). */
    for (j = 0; j < nnew; j++) {
        uint32_t cur = j, guard;
        erdp_cdt_xy cxy = c->vxy[nv0 + j];
        uint32_t ce = c->vedge[nv0 + j];
        if (first[j] & 0x80000000u)
            continue;
        for (guard = 0; guard <= nnew; guard++) {
            uint32_t dst = first[cur] - nv0;
            erdp_cdt_xy txy = c->vxy[nv0 + dst];
            uint32_t te = c->vedge[nv0 + dst];
            first[cur] |= 0x80000000u;
            c->vxy[nv0 + dst] = cxy;
            c->vedge[nv0 + dst] = ce;
            cxy = txy;
            ce = te;
            cur = dst;
            if (cur == j)
                break;
        }
    }
}

erd_status erd_cdt_insert_points(erd_cdt *cdt, size_t n, const int32_t *xy,
                                         uint32_t *ids)
{
    size_t i, s, nw;
    uint64_t *keys, *sorttmp, *bits;
    uint32_t *first, *pre, nv0;
    erd_status st = ERD_OK;
    if (cdt == NULL || (n > 0 && xy == NULL))
        return ERD_E_INVALID_ARG;
    for (i = 0; i < n; i++)
        if (!in_domain(cdt, xy[2 * i], xy[2 * i + 1]))
            return erdp_cdt_fail(cdt, ERD_E_OUT_OF_DOMAIN,
                             "point %lu (%ld, %ld) is outside the %ux%u domain",
                             (unsigned long)i, (long)xy[2 * i], (long)xy[2 * i + 1],
                             (unsigned)cdt->w, (unsigned)cdt->h);
    if (n == 0)
        return ERD_OK;
    if (n > UINT32_MAX / 4u)
        return erdp_cdt_fail(cdt, ERD_E_LIMIT, "too many points");
    if (cdt->degenerate) {
        if (erdp_cdt_reserve_vertices(cdt, cdt->nv + (uint32_t)n) != ERD_OK)
            return erdp_cdt_fail(cdt, ERD_E_NOMEM, "out of memory growing the vertex array");
        for (i = 0; i < n; i++) {
            uint32_t v = ERD_NONE;
            (void)insert_line(cdt, xy[2 * i], xy[2 * i + 1], &v);
            if (ids)
                ids[i] = v;
        }
        return ERD_OK;
    }
    st = reserve_for(cdt, n);
    if (st != ERD_OK)
        return st;
    nw = (n + 63) / 64;
    first = erdp_malloc_array(&cdt->alloc, n, sizeof *first);
    bits = erdp_malloc_array(&cdt->alloc, nw, sizeof *bits);
    pre = erdp_malloc_array(&cdt->alloc, nw, sizeof *pre);
    if (first == NULL || bits == NULL || pre == NULL) {
        erdp_free(&cdt->alloc, first);
        erdp_free(&cdt->alloc, bits);
        erdp_free(&cdt->alloc, pre);
        return erdp_cdt_fail(cdt, ERD_E_NOMEM, "out of memory ordering %lu points", (unsigned long)n);
    }
    /* The sort keys live in the reserved, still unused tail of the triangle
     * array (at least 48n bytes): radix scratch in its first 8n bytes, the
     * keys in its last 8n. Insertion step s writes at most 48(s+1) bytes of
     * new triangles there, below key s+1 at 40n + 8(s+1): no overlap. */
    sorttmp = (uint64_t *)(void *)(cdt->tri + 6u * (size_t)cdt->nt);
    keys = sorttmp + 5u * n;
    erdp_cdt_brio_order(keys, sorttmp, n, xy, cdt->w > cdt->h ? cdt->w : cdt->h,
                    0x243F6A8885A308D3ull);
    nv0 = cdt->nv;
    for (s = 0; s < n; s++) {
        uint64_t key = keys[s];
        uint32_t k = (uint32_t)key, v;
        st = insert_one(cdt, (int32_t)(key >> 48), (int32_t)((key >> 32) & 0xFFFFu), cdt->last_t,
                        &v);
        if (st < 0)
            break;
        if (st == ERD_OK)
            first[v - nv0] = k;
        else if (v >= nv0 && k < first[v - nv0])
            first[v - nv0] = k;
        if (ids)
            ids[k] = v;
    }
    if (st >= 0) {
        renumber(cdt, nv0, first, bits, pre, n, ids);
        st = ERD_OK;
    }
    erdp_free(&cdt->alloc, first);
    erdp_free(&cdt->alloc, bits);
    erdp_free(&cdt->alloc, pre);
    if (st != ERD_OK)
        return st;
    if (erdp_cdt_grid_fit(cdt, cdt->nv) == ERD_OK)
        erdp_cdt_grid_rebuild(cdt); /* fit rebuilds only when it resizes */
    return ERD_OK;
}
