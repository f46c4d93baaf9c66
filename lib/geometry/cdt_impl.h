/*
 * Private layout of erd_cdt, shared by the CDT's files.
 *
 * Triangles live in one array of 6 uint32 per triangle: v[0..2] (vertex ids,
 * orient > 0) then tw[0..2], one word per half-edge 3t+i (edge i runs from
 * v[i] to v[(i+1)%3]): bits 0..30 hold the twin half-edge id (CDTP_HNONE on
 * the hull) and bit 31 the constrained flag (set on both sides). Vertices
 * hold 16-bit coordinates and one outgoing half-edge (3t+i with v[i] == the
 * vertex). A lattice bucket grid maps 2^k x 2^k cells to some vertex inside,
 * to start walks when the caller has no hint. That is 24 bytes per triangle
 * plus 8 per vertex plus at most 2 per vertex of grid: about 58 bytes per
 * vertex for the usual 2 triangles per vertex.
 */
#ifndef ERDP_CDT_IMPL_H
#define ERDP_CDT_IMPL_H

#include "util/util.h"
#include "geometry/predicates.h"

#define CDTP_CFLAG 0x80000000u
#define CDTP_HMASK 0x7FFFFFFFu
#define CDTP_HNONE 0x7FFFFFFFu
/* Half-edge ids must stay below CDTP_HNONE. */
#define CDTP_MAX_TRIANGLES (CDTP_HNONE / 3u - 1u)

typedef struct erdp_cdt_xy {
    uint16_t x, y;
} erdp_cdt_xy;

/* Scratch arrays of uint32, reused between calls (no allocation per call
 * once warm). */
typedef struct erdp_cdt_u32vec {
    uint32_t *a;
    size_t len, cap;
} erdp_cdt_u32vec;

struct erd_cdt {
    erd_allocator alloc;
    uint32_t w, h;
    int degenerate; /* W == 1 or H == 1: vertices only */

    uint32_t nv, vcap;
    erdp_cdt_xy *vxy;
    uint32_t *vedge;

    uint32_t nt, tcap;
    uint32_t *tri; /* 6 per triangle */

    uint32_t ncons;          /* constrained edges (pairs of half-edges) */
    erdp_cdt_u32vec segs;        /* inserted constraints, 2 vertex ids each */

    /* bucket grid */
    uint32_t gshift, gw, gh;
    uint32_t *grid;          /* gw*gh vertex ids or ERD_NONE */

    uint32_t *line;          /* degenerate domain: position -> vertex id */

    uint32_t last_t;         /* triangle of the last insertion (walk start) */
    uint64_t rng;            /* walk PRNG state (deterministic) */

    /* constraint-insertion scratch */
    erdp_cdt_u32vec s_tris, s_left, s_right, s_lbnd, s_rbnd, s_stack, s_flip;

    char err[200];
};

/* ------------------------------------------------------------ accessors */
#define CDTP_V(c, t, i) ((c)->tri[6u * (size_t)(t) + (i)])
/* 6 (h / 3) + h % 3 = h + 3 (h / 3): one division by 3, no remainder. */
#define CDTP_TW(c, h) ((c)->tri[(size_t)(h) + 3u * (size_t)((h) / 3u) + 3u])
#define CDTP_TWI(c, t, i) ((c)->tri[6u * (size_t)(t) + 3u + (i)]) /* word of 3t+i */
#define CDTP_HV(c, h) ((c)->tri[(size_t)(h) + 3u * (size_t)((h) / 3u)]) /* origin of h */
static inline uint32_t erdp_cdt_next(uint32_t h) { return h % 3u == 2u ? h - 2u : h + 1u; }
static inline uint32_t erdp_cdt_prev(uint32_t h) { return h % 3u == 0u ? h + 2u : h - 1u; }

static inline void erdp_cdt_pt(const erd_cdt *c, uint32_t v, int32_t p[2])
{
    p[0] = c->vxy[v].x;
    p[1] = c->vxy[v].y;
}

static inline int64_t erdp_cdt_orient(const erd_cdt *c, uint32_t a, uint32_t b, uint32_t d)
{
    return erdp_orient2d(c->vxy[a].x, c->vxy[a].y, c->vxy[b].x, c->vxy[b].y,
                         c->vxy[d].x, c->vxy[d].y);
}

static inline int64_t erdp_cdt_orient_p(const erd_cdt *c, uint32_t a, uint32_t b,
                                    int32_t x, int32_t y)
{
    return erdp_orient2d(c->vxy[a].x, c->vxy[a].y, c->vxy[b].x, c->vxy[b].y, x, y);
}

/* Write triangle t: vertices (a, b, d) and half-edge words w0..w2. */
static inline void erdp_cdt_put(erd_cdt *c, uint32_t t, uint32_t a, uint32_t b, uint32_t d,
                            uint32_t w0, uint32_t w1, uint32_t w2)
{
    uint32_t *p = c->tri + 6u * (size_t)t;
    p[0] = a;
    p[1] = b;
    p[2] = d;
    p[3] = w0;
    p[4] = w1;
    p[5] = w2;
}

/* The perturbation alone, for an exact tie of point (x, y) and triangle t. */
int erdp_cdt_in_circle_tie(const erd_cdt *c, uint32_t t, int32_t x, int32_t y);

/* 1 when the point (x, y), some vertex, is inside the perturbed
 * circumcircle of triangle t (callers that test one vertex many times keep
 * its coordinates in registers). */
static inline int erdp_cdt_in_circle_pt(const erd_cdt *c, uint32_t t, int32_t x, int32_t y)
{
    const erdp_cdt_xy *pa = &c->vxy[CDTP_V(c, t, 0)], *pb = &c->vxy[CDTP_V(c, t, 1)];
    const erdp_cdt_xy *pc = &c->vxy[CDTP_V(c, t, 2)];
    int s = erdp_incircle_xy(pa->x, pa->y, pb->x, pb->y, pc->x, pc->y, x, y);
    return s != 0 ? s > 0 : erdp_cdt_in_circle_tie(c, t, x, y);
}

/* 1 when vertex d is inside the perturbed circumcircle of triangle t: the
 * single flip criterion of the whole CDT. */
static inline int erdp_cdt_in_circle(const erd_cdt *c, uint32_t t, uint32_t d)
{
    return erdp_cdt_in_circle_pt(c, t, c->vxy[d].x, c->vxy[d].y);
}

erd_status erdp_cdt_fail(erd_cdt *c, erd_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Capacity management (growth never shrinks; failure leaves data intact). */
erd_status erdp_cdt_reserve_vertices(erd_cdt *c, uint32_t n);
erd_status erdp_cdt_reserve_triangles(erd_cdt *c, uint32_t n);
erd_status erdp_cdt_u32_reserve(erd_cdt *c, erdp_cdt_u32vec *v, size_t n);
void erdp_cdt_u32_free(erd_cdt *c, erdp_cdt_u32vec *v);

/* Give back the capacity beyond the current vertices and triangles and the
 * constraint-insertion scratch (a triangulation a mesh keeps: greedy
 * insertion reserves for 2.5 N points and thins to N). A failed shrink
 * keeps the larger array; nothing else changes. */
void erdp_cdt_shrink(erd_cdt *c);

/* Bucket grid: resize for the current vertex count if needed (rebuilding
 * from all vertices), register a new vertex, start vertex near (x, y). */
erd_status erdp_cdt_grid_fit(erd_cdt *c, uint32_t nv_target);
void erdp_cdt_grid_add(erd_cdt *c, uint32_t v);
uint32_t erdp_cdt_grid_start(const erd_cdt *c, int32_t x, int32_t y);
erd_status erdp_cdt_grid_rebuild(erd_cdt *c);
/* Walk start: the hint if valid, else the grid, else the last insertion. */
uint32_t erdp_cdt_start_triangle(const erd_cdt *c, int32_t x, int32_t y, uint32_t hint);

/* Locate (x, y) from triangle `start`: *t receives a triangle whose closed
 * region holds the point, *where: 0..2 = on edge i, 3 = inside, 4+i = on
 * vertex v[i]. ERD_E_INTERNAL when the walk exceeds its bound. */
erd_status erdp_cdt_walk(const erd_cdt *c, uint32_t start, int32_t x, int32_t y,
                     uint64_t *rng, uint32_t *t, int *where);

/* Flip the edge i of triangle t (must be flippable). Afterwards t = (p, a, d)
 * and the twin triangle u = (d, b, p) where t was (a, b, p) along edge i. */
void erdp_cdt_flip(erd_cdt *c, uint32_t t, uint32_t i);

/* Insert a new vertex at (x, y) into the located triangle (capacity must be
 * reserved: 1 vertex, 2 triangles). Returns the new vertex id via *v. */
erd_status erdp_cdt_insert_located(erd_cdt *c, int32_t x, int32_t y, uint32_t t, int where,
                               uint32_t *v);

/* Replace the triangulation of c, which must be fresh (its four corners
 * only, 2-D), by the canonical triangulation of the corners and the n
 * points xy[2i], xy[2i+1], given in strictly increasing raster order (y,
 * then x; corners may be among them), built by divide and conquer
 * (cdt_sorted.c). The new vertices are numbered 4, 5, ... in the given
 * order (corners keep 0..3) when ids is NULL; otherwise point i gets
 * ids[i] (a corner its corner id, the others a permutation of 4..). The
 * triangle ids differ from what insertion would give; the triangulation and
 * the vertex ids do not. ERD_E_INVALID_ARG, ERD_E_OUT_OF_DOMAIN, ERD_E_LIMIT,
 * ERD_E_NOMEM; on error c is unchanged. */
erd_status erdp_cdt_build_sorted(erd_cdt *c, uint32_t n, const int32_t *xy, const uint32_t *ids);

/* Order for bulk insertion (BRIO rounds drawn with a deterministic PRNG,
 * Hilbert order inside each round): keys[s] receives, for the s-th point to
 * insert, (x << 48) | (y << 32) | its input index. tmp: n scratch words.
 * span: 1 + the largest coordinate any point can have (max(W, H)). */
void erdp_cdt_brio_order(uint64_t *keys, uint64_t *tmp, size_t n, const int32_t *xy,
                     uint32_t span, uint64_t seed);

#endif
