/* Point location: remembering stochastic visibility walk, lattice bucket
 * grid for unhinted starts, and the public locate/find queries. */
#include "geometry/cdt_impl.h"

static uint32_t rng_next(uint64_t *s)
{
    /* xorshift64*: deterministic, no global state */
    uint64_t x = *s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *s = x;
    return (uint32_t)((x * 0x2545F4914F6CDD1Dull) >> 32);
}

/* Where (x, y) lies in a triangle none of whose orients is negative. */
static int classify(int64_t o0, int64_t o1, int64_t o2)
{
    if (o0 != 0 && o1 != 0 && o2 != 0)
        return 3;
    if (o0 == 0 && o1 == 0)
        return 4 + 1;
    if (o1 == 0 && o2 == 0)
        return 4 + 2;
    if (o2 == 0 && o0 == 0)
        return 4 + 0;
    return o0 == 0 ? 0 : o1 == 0 ? 1 : 2;
}

erd_status erdp_cdt_walk(const erd_cdt *c, uint32_t start, int32_t x, int32_t y, uint64_t *rng,
                     uint32_t *t_out, int *where)
{
    uint32_t t = start, from, bits = rng_next(rng), nbits = 15, i0, i, g;
    /* A visibility walk visits each triangle at most a few times in
     * practice; this bound only catches corruption. */
    uint64_t guard, limit = 8u * (uint64_t)c->nt + 1024u;
    const uint32_t *p = c->tri + 6u * (size_t)t;
    int64_t o[3];
    /* The first triangle: all three edges, from a PRNG-chosen one. */
    i0 = (bits & 1u) ? 1u : 2u;
    bits >>= 1;
    for (i = i0, g = 0; g < 3; g++, i = i == 2 ? 0 : i + 1) {
        o[i] = erdp_cdt_orient_p(c, p[i], p[i == 2 ? 0 : i + 1], x, y);
        if (o[i] < 0)
            break;
    }
    if (g == 3) {
        *t_out = t;
        *where = classify(o[0], o[1], o[2]);
        return ERD_OK;
    }
    /* Then two edges per triangle: the entry edge needs no test, since the
     * point lay strictly right of it in the previous triangle, so strictly
     * left of it here. The order of the other two comes from the PRNG,
     * which prevents cycles in non-Delaunay (constrained) meshes. */
    for (guard = 0; guard < limit; guard++) {
        uint32_t j;
        int64_t oi, oj;
        g = p[3 + i] & CDTP_HMASK;
        if (g == CDTP_HNONE)
            return ERD_E_INTERNAL; /* outside the hull: cannot be */
        t = g / 3u;
        from = g - 3u * t;
        p = c->tri + 6u * (size_t)t;
        if (nbits == 0) {
            bits = rng_next(rng);
            nbits = 16;
        }
        i0 = (bits & 1u) ? 1u : 2u;
        bits >>= 1;
        nbits--;
        i = from + i0 >= 3 ? from + i0 - 3 : from + i0;
        j = 3u - from - i;
        oi = erdp_cdt_orient_p(c, p[i], p[i == 2 ? 0 : i + 1], x, y);
        if (oi < 0)
            continue;
        oj = erdp_cdt_orient_p(c, p[j], p[j == 2 ? 0 : j + 1], x, y);
        if (oj < 0) {
            i = j;
            continue;
        }
        o[from] = 1;
        o[i] = oi;
        o[j] = oj;
        *t_out = t;
        *where = classify(o[0], o[1], o[2]);
        return ERD_OK;
    }
    return ERD_E_INTERNAL;
}

/* ------------------------------------------------------------------ grid */

static uint64_t cells_for(const erd_cdt *c, uint32_t k)
{
    uint64_t gw = ((uint64_t)(c->w - 1) >> k) + 1, gh = ((uint64_t)(c->h - 1) >> k) + 1;
    return gw * gh;
}

erd_status erdp_cdt_grid_rebuild(erd_cdt *c)
{
    uint32_t v;
    size_t i, n = (size_t)c->gw * c->gh;
    for (i = 0; i < n; i++)
        c->grid[i] = ERD_NONE;
    for (v = 0; v < c->nv; v++)
        erdp_cdt_grid_add(c, v);
    return ERD_OK;
}

erd_status erdp_cdt_grid_fit(erd_cdt *c, uint32_t nv_target)
{
    /* Finest 2^k cells with at least 2 vertices per cell on average. */
    uint32_t k = 16;
    uint32_t *g;
    while (k > 0 && cells_for(c, k - 1) * 2u <= nv_target)
        k--;
    if (c->grid != NULL && k == c->gshift)
        return ERD_OK;
    g = erdp_malloc_array(&c->alloc, (size_t)cells_for(c, k), sizeof *g);
    if (g == NULL)
        return ERD_E_NOMEM; /* keep the old grid: only walks get longer */
    erdp_free(&c->alloc, c->grid);
    c->grid = g;
    c->gshift = k;
    c->gw = ((c->w - 1) >> k) + 1;
    c->gh = ((c->h - 1) >> k) + 1;
    return erdp_cdt_grid_rebuild(c);
}

void erdp_cdt_grid_add(erd_cdt *c, uint32_t v)
{
    size_t cell;
    if (c->grid == NULL)
        return;
    cell = (size_t)(c->vxy[v].y >> c->gshift) * c->gw + (c->vxy[v].x >> c->gshift);
    c->grid[cell] = v; /* the latest: nearest for coherent (raster) orders */
}

uint32_t erdp_cdt_grid_start(const erd_cdt *c, int32_t x, int32_t y)
{
    int32_t cx, cy, r, gw, gh;
    if (c->grid == NULL)
        return ERD_NONE;
    cx = x >> c->gshift;
    cy = y >> c->gshift;
    gw = (int32_t)c->gw;
    gh = (int32_t)c->gh;
    /* The point's cell, else the nearest rings (bounded). */
    for (r = 0; r <= 3; r++) {
        int32_t i, j;
        for (j = cy - r; j <= cy + r; j++) {
            if (j < 0 || j >= gh)
                continue;
            for (i = cx - r; i <= cx + r; i++) {
                uint32_t v;
                if (i < 0 || i >= gw || (j != cy - r && j != cy + r && i != cx - r && i != cx + r))
                    continue;
                v = c->grid[(size_t)j * c->gw + (size_t)i];
                if (v != ERD_NONE)
                    return v;
            }
        }
    }
    return ERD_NONE;
}

/* Start triangle for a walk to (x, y): the hint, else the grid, else the
 * last insertion. */
static uint64_t dist2(const erd_cdt *c, uint32_t v, int32_t x, int32_t y)
{
    int64_t dx = (int64_t)c->vxy[v].x - x, dy = (int64_t)c->vxy[v].y - y;
    return (uint64_t)(dx * dx + dy * dy);
}

/* The triangle of v's star whose corner at v holds the direction to
 * (x, y), found by turning around v (usually two or three steps), so that
 * the walk starts facing the point. Any triangle is a correct walk start:
 * the turn stops at the hull or after a bounded number of steps. */
static uint32_t face_toward(const erd_cdt *c, uint32_t v, int32_t x, int32_t y)
{
    uint32_t h = c->vedge[v], steps;
    for (steps = 0; steps < 32; steps++) {
        uint32_t t = h / 3u, i = h - 3u * t, g;
        uint32_t r = CDTP_V(c, t, i == 2 ? 0 : i + 1), l = CDTP_V(c, t, i == 0 ? 2 : i - 1);
        if (erdp_cdt_orient_p(c, v, r, x, y) < 0)
            g = CDTP_TWI(c, t, i) & CDTP_HMASK; /* clockwise: across v-r */
        else if (erdp_cdt_orient_p(c, v, l, x, y) > 0)
            g = CDTP_TWI(c, t, i == 0 ? 2 : i - 1) & CDTP_HMASK; /* counter-clockwise */
        else
            return t;
        if (g == CDTP_HNONE)
            return t;
        h = g; /* g runs r -> v or v <- l: its triangle holds v too */
        t = g / 3u;
        i = g - 3u * t;
        if (CDTP_V(c, t, i) != v)
            h = erdp_cdt_next(g); /* the half-edge leaving v */
    }
    return h / 3u;
}

/* Start triangle for a walk to (x, y): the hint or the bucket grid's
 * vertex, whichever is nearer, else the last insertion. A far hint (raster
 * order with sparse rows) would otherwise cost a long walk. From the
 * nearest vertex of the hint, the walk starts in its star facing (x, y). */
static uint32_t start_triangle(const erd_cdt *c, int32_t x, int32_t y, uint32_t hint)
{
    uint32_t v;
    if (hint < c->nt) {
        uint32_t vh = CDTP_V(c, hint, 0), v1 = CDTP_V(c, hint, 1), v2 = CDTP_V(c, hint, 2);
        uint64_t dh = dist2(c, vh, x, y), d1 = dist2(c, v1, x, y), d2 = dist2(c, v2, x, y);
        if (d1 < dh) {
            dh = d1;
            vh = v1;
        }
        if (d2 < dh) {
            dh = d2;
            vh = v2;
        }
        /* A hint vertex within one grid cell is as good as the grid's. */
        if (dh <= (uint64_t)1 << (2u * c->gshift))
            return face_toward(c, vh, x, y);
        v = erdp_cdt_grid_start(c, x, y);
        if (v == ERD_NONE || dh <= dist2(c, v, x, y))
            v = vh;
        return face_toward(c, v, x, y);
    }
    v = erdp_cdt_grid_start(c, x, y);
    if (v != ERD_NONE)
        return face_toward(c, v, x, y);
    return c->last_t < c->nt ? c->last_t : 0;
}

uint32_t erdp_cdt_start_triangle(const erd_cdt *c, int32_t x, int32_t y, uint32_t hint)
{
    return start_triangle(c, x, y, hint);
}

erd_status erd_cdt_locate(const erd_cdt *cdt, int32_t x, int32_t y, uint32_t hint,
                                  uint32_t *triangle)
{
    uint64_t rng;
    uint32_t t;
    int where;
    erd_status st;
    if (cdt == NULL || triangle == NULL)
        return ERD_E_INVALID_ARG;
    if (x < 0 || y < 0 || (uint32_t)x >= cdt->w || (uint32_t)y >= cdt->h)
        return ERD_E_OUT_OF_DOMAIN;
    if (cdt->degenerate)
        return ERD_E_UNSUPPORTED;
    rng = cdt->rng ^ ((uint64_t)(uint32_t)x << 32 | (uint32_t)y) ^ 0x9E3779B97F4A7C15ull;
    if (rng == 0)
        rng = 1;
    st = erdp_cdt_walk(cdt, start_triangle(cdt, x, y, hint), x, y, &rng, &t, &where);
    if (st != ERD_OK)
        return st;
    *triangle = t;
    return ERD_OK;
}

uint32_t erd_cdt_find_vertex(const erd_cdt *cdt, int32_t x, int32_t y)
{
    uint64_t rng;
    uint32_t t;
    int where;
    if (cdt == NULL || x < 0 || y < 0 || (uint32_t)x >= cdt->w || (uint32_t)y >= cdt->h)
        return ERD_NONE;
    if (cdt->degenerate)
        return cdt->line[cdt->h == 1 ? x : y];
    rng = cdt->rng ^ 0x5851F42D4C957F2Dull ^ ((uint64_t)(uint32_t)x << 20) ^ (uint32_t)y;
    if (rng == 0)
        rng = 1;
    if (erdp_cdt_walk(cdt, start_triangle(cdt, x, y, ERD_NONE), x, y, &rng, &t, &where) != ERD_OK ||
        where < 4)
        return ERD_NONE;
    return CDTP_V(cdt, t, (uint32_t)(where - 4));
}
