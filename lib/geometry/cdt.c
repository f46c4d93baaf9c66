/* CDT handle: creation, copies, capacity, queries. */
#include <stdlib.h>
#include <string.h>

#include "geometry/cdt_impl.h"

erd_status erdp_cdt_fail(erd_cdt *c, erd_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    erdp_vformat(c->err, sizeof c->err, fmt, ap);
    va_end(ap);
    return st;
}

int erdp_cdt_in_circle_tie(const erd_cdt *c, uint32_t t, int32_t x, int32_t y)
{
    const erdp_cdt_xy *pa = &c->vxy[CDTP_V(c, t, 0)], *pb = &c->vxy[CDTP_V(c, t, 1)];
    const erdp_cdt_xy *pc = &c->vxy[CDTP_V(c, t, 2)];
    return erdp_incircle_tiebreak_xy(pa->x, pa->y, pb->x, pb->y, pc->x, pc->y, x, y) > 0;
}

/* Grow by a quarter: large blocks are remapped by realloc, so the copies are
 * cheap, and the slack stays small for the bytes-per-vertex budget. */
static size_t grow_to(size_t cap, size_t need)
{
    size_t n = cap + cap / 4 + 64;
    return n < need ? need : n;
}

erd_status erdp_cdt_reserve_vertices(erd_cdt *c, uint32_t n)
{
    size_t ncap;
    void *p;
    if (n <= c->vcap)
        return ERD_OK;
    ncap = grow_to(c->vcap, n);
    if (ncap > UINT32_MAX - 1u)
        ncap = UINT32_MAX - 1u;
    p = erdp_realloc_array(&c->alloc, c->vxy, ncap, sizeof *c->vxy);
    if (p == NULL)
        return ERD_E_NOMEM;
    c->vxy = p;
    p = erdp_realloc_array(&c->alloc, c->vedge, ncap, sizeof *c->vedge);
    if (p == NULL)
        return ERD_E_NOMEM; /* vxy is merely larger: harmless */
    c->vedge = p;
    c->vcap = (uint32_t)ncap;
    return ERD_OK;
}

/* The constraint-insertion scratch (made again on demand). */
static void free_scratch(erd_cdt *c)
{
    erdp_cdt_u32_free(c, &c->s_tris);
    erdp_cdt_u32_free(c, &c->s_left);
    erdp_cdt_u32_free(c, &c->s_right);
    erdp_cdt_u32_free(c, &c->s_lbnd);
    erdp_cdt_u32_free(c, &c->s_rbnd);
    erdp_cdt_u32_free(c, &c->s_stack);
    erdp_cdt_u32_free(c, &c->s_flip);
}

void erdp_cdt_shrink(erd_cdt *c)
{
    void *p;
    uint32_t nv = c->nv > 4 ? c->nv : 4, nt = c->nt > 2 ? c->nt : 2;
    if (nv < c->vcap) {
        p = erdp_realloc_array(&c->alloc, c->vxy, nv, sizeof *c->vxy);
        if (p != NULL) {
            void *q = erdp_realloc_array(&c->alloc, c->vedge, nv, sizeof *c->vedge);
            c->vxy = p;
            if (q != NULL) {
                c->vedge = q;
                c->vcap = nv;
            }
        }
    }
    if (nt < c->tcap && (p = erdp_realloc_array(&c->alloc, c->tri, nt, 6 * sizeof *c->tri)) != NULL) {
        c->tri = p;
        c->tcap = nt;
    }
    free_scratch(c);
}

erd_status erdp_cdt_reserve_triangles(erd_cdt *c, uint32_t n)
{
    size_t ncap;
    void *p;
    if (n <= c->tcap)
        return ERD_OK;
    if (n > CDTP_MAX_TRIANGLES)
        return ERD_E_LIMIT;
    ncap = grow_to(c->tcap, n);
    if (ncap > CDTP_MAX_TRIANGLES)
        ncap = CDTP_MAX_TRIANGLES;
    p = erdp_realloc_array(&c->alloc, c->tri, ncap, 6 * sizeof *c->tri);
    if (p == NULL)
        return ERD_E_NOMEM;
    c->tri = p;
    c->tcap = (uint32_t)ncap;
    return ERD_OK;
}

erd_status erdp_cdt_u32_reserve(erd_cdt *c, erdp_cdt_u32vec *v, size_t n)
{
    size_t ncap;
    void *p;
    if (n <= v->cap)
        return ERD_OK;
    ncap = grow_to(v->cap, n);
    if (ncap < n)
        ncap = n;
    p = erdp_realloc_array(&c->alloc, v->a, ncap, sizeof *v->a);
    if (p == NULL)
        return ERD_E_NOMEM;
    v->a = p;
    v->cap = ncap;
    return ERD_OK;
}

void erdp_cdt_u32_free(erd_cdt *c, erdp_cdt_u32vec *v)
{
    erdp_free(&c->alloc, v->a);
    v->a = NULL;
    v->len = v->cap = 0;
}

static void free_all(erd_cdt *c)
{
    erdp_free(&c->alloc, c->vxy);
    erdp_free(&c->alloc, c->vedge);
    erdp_free(&c->alloc, c->tri);
    erdp_free(&c->alloc, c->grid);
    erdp_free(&c->alloc, c->line);
    erdp_cdt_u32_free(c, &c->segs);
    free_scratch(c);
}

static void add_vertex_raw(erd_cdt *c, uint32_t x, uint32_t y)
{
    c->vxy[c->nv].x = (uint16_t)x;
    c->vxy[c->nv].y = (uint16_t)y;
    c->vedge[c->nv] = ERD_NONE;
    c->nv++;
}

erd_status erd_cdt_create(uint32_t width, uint32_t height,
                                  const erd_allocator *alloc, erd_cdt **out)
{
    erd_allocator a;
    erd_cdt *c;
    erd_status st;
    if (out == NULL || width < 1 || height < 1 || width > 65535 || height > 65535)
        return ERD_E_INVALID_ARG;
    *out = NULL;
    st = erdp_allocator_resolve(alloc, &a);
    if (st != ERD_OK)
        return st;
    c = erdp_calloc(&a, 1, sizeof *c);
    if (c == NULL)
        return ERD_E_NOMEM;
    c->alloc = a;
    c->w = width;
    c->h = height;
    c->degenerate = (width == 1 || height == 1);
    c->rng = 0x2545F4914F6CDD1Dull;
    c->gshift = 16;
    if (erdp_cdt_reserve_vertices(c, 4) != ERD_OK)
        goto nomem;
    if (c->degenerate) {
        uint32_t len = width > height ? width : height, i;
        c->line = erdp_malloc_array(&c->alloc, len, sizeof *c->line);
        if (c->line == NULL)
            goto nomem;
        for (i = 0; i < len; i++)
            c->line[i] = ERD_NONE;
        add_vertex_raw(c, 0, 0);
        c->line[0] = 0;
        if (len > 1) {
            add_vertex_raw(c, width - 1, height - 1);
            c->line[len - 1] = 1;
        }
        *out = c;
        return ERD_OK;
    }
    if (erdp_cdt_reserve_triangles(c, 2) != ERD_OK)
        goto nomem;
    add_vertex_raw(c, 0, 0);
    add_vertex_raw(c, width - 1, 0);
    add_vertex_raw(c, width - 1, height - 1);
    add_vertex_raw(c, 0, height - 1);
    /* (0,1,2) and (0,2,3), then the perturbed test picks the diagonal. */
    erdp_cdt_put(c, 0, 0, 1, 2, CDTP_HNONE, CDTP_HNONE, 3);
    erdp_cdt_put(c, 1, 0, 2, 3, 2, CDTP_HNONE, CDTP_HNONE);
    c->nt = 2;
    c->vedge[0] = 0;
    c->vedge[1] = 1;
    c->vedge[2] = 2;
    c->vedge[3] = 5;
    if (erdp_cdt_in_circle(c, 1, 1))
        erdp_cdt_flip(c, 0, 2);
    if (erdp_cdt_grid_fit(c, c->nv) != ERD_OK)
        goto nomem;
    *out = c;
    return ERD_OK;
nomem:
    free_all(c);
    erdp_free(&a, c);
    return ERD_E_NOMEM;
}

void erd_cdt_destroy(erd_cdt *cdt)
{
    erd_allocator a;
    if (cdt == NULL)
        return;
    a = cdt->alloc;
    free_all(cdt);
    erdp_free(&a, cdt);
}

static int dup_array(const erd_allocator *a, void **dst, const void *src, size_t n, size_t elem)
{
    *dst = NULL;
    if (src == NULL)
        return 1;
    *dst = erdp_malloc_array(a, n ? n : 1, elem);
    if (*dst == NULL)
        return 0;
    if (n)
        memcpy(*dst, src, n * elem);
    return 1;
}

erd_status erd_cdt_clone(const erd_cdt *cdt, erd_cdt **out)
{
    erd_cdt *c;
    int ok = 1;
    if (cdt == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    *out = NULL;
    c = erdp_calloc(&cdt->alloc, 1, sizeof *c);
    if (c == NULL)
        return ERD_E_NOMEM;
    c->alloc = cdt->alloc;
    c->w = cdt->w;
    c->h = cdt->h;
    c->degenerate = cdt->degenerate;
    c->nv = c->vcap = cdt->nv;
    c->nt = c->tcap = cdt->nt;
    c->ncons = cdt->ncons;
    c->gshift = cdt->gshift;
    c->gw = cdt->gw;
    c->gh = cdt->gh;
    c->last_t = cdt->last_t;
    c->rng = cdt->rng;
    ok &= dup_array(&c->alloc, (void **)&c->vxy, cdt->vxy, cdt->nv, sizeof *c->vxy);
    ok &= dup_array(&c->alloc, (void **)&c->vedge, cdt->vedge, cdt->nv, sizeof *c->vedge);
    ok &= dup_array(&c->alloc, (void **)&c->tri, cdt->tri, 6u * (size_t)cdt->nt, sizeof *c->tri);
    ok &= dup_array(&c->alloc, (void **)&c->grid, cdt->grid, (size_t)cdt->gw * cdt->gh,
                    sizeof *c->grid);
    if (cdt->line != NULL)
        ok &= dup_array(&c->alloc, (void **)&c->line, cdt->line,
                        cdt->w > cdt->h ? cdt->w : cdt->h, sizeof *c->line);
    if (cdt->segs.len) {
        ok &= dup_array(&c->alloc, (void **)&c->segs.a, cdt->segs.a, cdt->segs.len,
                        sizeof *c->segs.a);
        c->segs.len = c->segs.cap = cdt->segs.len;
    }
    if (!ok) {
        erd_cdt_destroy(c);
        return ERD_E_NOMEM;
    }
    *out = c;
    return ERD_OK;
}

const char *erd_cdt_last_error(const erd_cdt *cdt)
{
    return cdt == NULL ? "" : cdt->err;
}

erd_status erd_cdt_reserve(erd_cdt *cdt, uint32_t vertices)
{
    erd_status st;
    if (cdt == NULL)
        return ERD_E_INVALID_ARG;
    if (vertices > UINT32_MAX - 2u)
        return erdp_cdt_fail(cdt, ERD_E_LIMIT, "cannot reserve %u vertices", (unsigned)vertices);
    st = erdp_cdt_reserve_vertices(cdt, vertices);
    if (st == ERD_OK && !cdt->degenerate) {
        uint64_t tris = 2u * (uint64_t)vertices;
        if (tris > CDTP_MAX_TRIANGLES)
            return erdp_cdt_fail(cdt, ERD_E_LIMIT, "%u vertices exceed the triangle limit",
                             (unsigned)vertices);
        st = erdp_cdt_reserve_triangles(cdt, (uint32_t)tris);
    }
    if (st != ERD_OK)
        return erdp_cdt_fail(cdt, st, "cannot reserve room for %u vertices", (unsigned)vertices);
    return ERD_OK;
}

uint32_t erd_cdt_width(const erd_cdt *cdt) { return cdt ? cdt->w : 0; }
uint32_t erd_cdt_height(const erd_cdt *cdt) { return cdt ? cdt->h : 0; }
uint32_t erd_cdt_vertex_count(const erd_cdt *cdt) { return cdt ? cdt->nv : 0; }
uint32_t erd_cdt_triangle_count(const erd_cdt *cdt) { return cdt ? cdt->nt : 0; }
uint32_t erd_cdt_constrained_edge_count(const erd_cdt *cdt)
{
    return cdt ? cdt->ncons : 0;
}

size_t erd_cdt_memory_bytes(const erd_cdt *cdt)
{
    size_t b;
    if (cdt == NULL)
        return 0;
    b = sizeof *cdt;
    b += (size_t)cdt->vcap * (sizeof *cdt->vxy + sizeof *cdt->vedge);
    b += (size_t)cdt->tcap * 6u * sizeof *cdt->tri;
    b += (size_t)cdt->gw * cdt->gh * sizeof *cdt->grid;
    if (cdt->line != NULL)
        b += (size_t)(cdt->w > cdt->h ? cdt->w : cdt->h) * sizeof *cdt->line;
    b += (cdt->segs.cap + cdt->s_tris.cap + cdt->s_left.cap + cdt->s_right.cap +
          cdt->s_lbnd.cap + cdt->s_rbnd.cap + cdt->s_stack.cap + cdt->s_flip.cap) *
         sizeof(uint32_t);
    return b;
}

erd_status erd_cdt_vertex(const erd_cdt *cdt, uint32_t v, int32_t *x, int32_t *y)
{
    if (cdt == NULL || v >= cdt->nv)
        return ERD_E_INVALID_ARG;
    if (x)
        *x = cdt->vxy[v].x;
    if (y)
        *y = cdt->vxy[v].y;
    return ERD_OK;
}

uint32_t erd_cdt_vertex_triangle(const erd_cdt *cdt, uint32_t v)
{
    if (cdt == NULL || v >= cdt->nv || cdt->degenerate)
        return ERD_NONE;
    return cdt->vedge[v] / 3u;
}

erd_status erd_cdt_triangle(const erd_cdt *cdt, uint32_t t, uint32_t v[3],
                                    uint32_t nbr[3], uint8_t *constrained)
{
    uint32_t i;
    uint8_t m = 0;
    if (cdt == NULL || t >= cdt->nt)
        return ERD_E_INVALID_ARG;
    for (i = 0; i < 3; i++) {
        uint32_t w = CDTP_TW(cdt, 3u * t + i);
        if (v)
            v[i] = CDTP_V(cdt, t, i);
        if (nbr)
            nbr[i] = (w & CDTP_HMASK) == CDTP_HNONE ? ERD_NONE : (w & CDTP_HMASK) / 3u;
        if (w & CDTP_CFLAG)
            m = (uint8_t)(m | (1u << i));
    }
    if (constrained)
        *constrained = m;
    return ERD_OK;
}

erd_status erd_cdt_vertex_star(const erd_cdt *cdt, uint32_t v, uint32_t *halfedges,
                                       uint32_t cap, uint32_t *count)
{
    uint32_t h, start, n, guard;
    int pass;
    if (cdt == NULL || v >= cdt->nv || (halfedges == NULL && cap > 0))
        return ERD_E_INVALID_ARG;
    if (cdt->degenerate) {
        if (count)
            *count = 0;
        return ERD_OK;
    }
    /* Pass 0 sweeps counter-clockwise from vedge[v]: enough for an interior
     * vertex (the sweep closes). If it meets the hull, the vertex lies on
     * the border: pass 1 first rotates clockwise to the start of the fan. */
    start = cdt->vedge[v];
    for (pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            h = start;
            for (guard = 0; guard <= cdt->nt; guard++) {
                uint32_t in = CDTP_TW(cdt, h) & CDTP_HMASK; /* twin of the edge leaving v */
                if (in == CDTP_HNONE)
                    break;
                h = erdp_cdt_next(in);
            }
            if (guard > cdt->nt)
                return ERD_E_INTERNAL;
            start = h;
        }
        h = start;
        n = 0;
        for (guard = 0; guard <= cdt->nt; guard++) {
            uint32_t w;
            if (n < cap)
                halfedges[n] = h;
            n++;
            w = CDTP_TW(cdt, erdp_cdt_prev(h)) & CDTP_HMASK; /* across (v[i+2], v) */
            if (w == start) {
                if (count)
                    *count = n;
                return n > cap ? ERD_E_BUFFER_TOO_SMALL : ERD_OK;
            }
            if (w == CDTP_HNONE)
                break;
            h = w;
        }
        if (guard > cdt->nt)
            return ERD_E_INTERNAL;
        if (pass == 1) {
            if (count)
                *count = n;
            return n > cap ? ERD_E_BUFFER_TOO_SMALL : ERD_OK;
        }
    }
    return ERD_E_INTERNAL;
}

static int cmp_pair(const void *pa, const void *pb)
{
    const uint32_t *a = pa, *b = pb;
    if (a[0] != b[0])
        return a[0] < b[0] ? -1 : 1;
    if (a[1] != b[1])
        return a[1] < b[1] ? -1 : 1;
    return 0;
}

erd_status erd_cdt_constrained_edges(const erd_cdt *cdt, uint32_t *pairs, uint32_t cap,
                                             uint32_t *count)
{
    uint32_t n = 0;
    size_t h, nh;
    if (cdt == NULL || (pairs == NULL && cap > 0))
        return ERD_E_INVALID_ARG;
    nh = 3u * (size_t)cdt->nt;
    for (h = 0; h < nh; h++) {
        uint32_t w = CDTP_TW(cdt, h), tw = w & CDTP_HMASK;
        uint32_t a, b;
        if (!(w & CDTP_CFLAG) || (tw != CDTP_HNONE && tw < h))
            continue; /* count each edge once: at its lower half-edge id */
        a = CDTP_HV(cdt, h);
        b = CDTP_HV(cdt, erdp_cdt_next((uint32_t)h));
        if (n < cap) {
            pairs[2u * n] = a < b ? a : b;
            pairs[2u * n + 1] = a < b ? b : a;
        }
        n++;
    }
    if (count)
        *count = n;
    if (n > cap)
        return ERD_E_BUFFER_TOO_SMALL;
    if (n > 0)
        qsort(pairs, n, 2 * sizeof *pairs, cmp_pair);
    return ERD_OK;
}
