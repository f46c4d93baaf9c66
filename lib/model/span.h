/* The one pixel-ownership routine (formats/raster.md, "Pixel ownership"):
 * for one face it yields the pixels the face owns as runs of consecutive
 * pixel indices (one run per image row; one run in all on a 1-D domain).
 *
 * Every pixel loop of the model uses it: the rasteriser, the exact error,
 * the least-squares moments, the line search. The barycentric numerators
 * are affine in the pixel position, e_i(x, y) = e0[i] + de[i]*x + dy[i]*y
 * with e[0] + e[1] + e[2] == d (erdp_span_e), so consumers step whatever
 * they need along a run by constants.
 *
 * Row bounds (scanline edge walkers): sort the corners by row; the rows of
 * the face are bounded on the left by one chain of edges from the top
 * vertex to the bottom one and on the right by the other chain, so every row
 * needs two edges, not three. An edge walker keeps ceil(root) of its edge
 * line on the current row, and whether the root is an integer, stepped from
 * row to row by a precomputed quotient and remainder (no division per row).
 * With those, the rule of formats/raster.md is:
 *   lower bound (left chain):  x >= ceil(root) (x == root == W-1 would be
 *                              excluded, but cannot occur, see below);
 *   upper bound (right chain): x <  root,       or    x == root == W-1;
 * (a pixel on an edge goes to the face on its right, because the
 * perturbation is +x, except in the last column, where it is -x), and a
 * horizontal edge decides its whole row: a top edge keeps it, a bottom edge
 * drops it unless it is the last image row. The rows of a pointed top or
 * bottom vertex are empty by that rule and are not visited. */
#ifndef ERDP_MODEL_SPAN_H
#define ERDP_MODEL_SPAN_H

#include <stdint.h>

#include "model/mesh_impl.h"

/* ceil(root) of an edge line on the current row; root = n / den with n
 * growing by dq*den + dr (0 <= dr < den) per row. t = n - q*den lies in
 * (-den, 0] and is 0 iff the root is an integer. All values fit 32 bits:
 * coordinates are below 2^16. */
typedef struct erdp_edge_walk {
    int32_t q, t, dq, dr, den;
} erdp_edge_walk;

/* Branch-free: the carry of the remainder is data-dependent and would be
 * mispredicted about half the time. */
static inline void erdp_edge_step(erdp_edge_walk *e)
{
    int32_t t = e->t + e->dr, c = -(int32_t)(t > 0);
    e->q += e->dq - c;
    e->t = t - (e->den & c);
}

typedef struct erdp_span {
    size_t start;   /* pixel index y*W + x of the first owned pixel */
    int32_t x, y;   /* its position (1-D: x = position along the line, y = 0) */
    uint32_t count; /* >= 1 */
} erdp_span;

typedef struct erdp_face_iter {
    int64_t d;      /* orient(P0, P1, P2) > 0 (2-D), t1 - t0 (1-D, 1 for one vertex) */
    int64_t e0[3];  /* e_i at (0, 0) */
    int64_t de[3];  /* per-pixel increment of e_i along a run (in x) */
    int64_t dy[3];  /* per-row increment of e_i */
    /* private */
    int32_t w, wm1, y, y_end, y_switch;
    int one_d, side;       /* side: which bound (0 left, 1 right) turns at y_switch */
    erdp_edge_walk b[2];   /* left (lower) and right (upper) bound of the current row */
    erdp_edge_walk next;   /* the edge the `side` chain continues with */
    int32_t t0, t1;        /* 1-D: the owned positions [t0, t1] (empty if t1 < t0) */
} erdp_face_iter;

/* Prepare the iterator for face f of mesh m. */
void erdp_face_iter_init(erdp_face_iter *it, const erd_mesh *m, uint32_t f);

/* The same for a triangle of a width x height lattice (width, height >= 2)
 * given by its corners (x[k], y[k]), orient > 0: what a generator that
 * keeps its own triangulation needs. */
void erdp_tri_iter_init(erdp_face_iter *it, uint32_t width, uint32_t height, const int32_t x[3],
                        const int32_t y[3]);

/* Next owned run of the face; 0 when there is none left. */
static inline int erdp_face_iter_next(erdp_face_iter *restrict it, erdp_span *restrict s)
{
    if (it->one_d) {
        if (it->y > it->y_end)
            return 0;
        it->y++;
        s->start = (size_t)it->t0;
        s->x = it->t0;
        s->y = 0;
        s->count = (uint32_t)(it->t1 - it->t0 + 1);
        return 1;
    }
    while (it->y <= it->y_end) {
        int32_t y = it->y++, lo, hi;
        if (y == it->y_switch)
            it->b[it->side] = it->next;
        lo = it->b[0].q;
        hi = it->b[1].q - 1;
        /* the last column's tie rule, rare: a right bound exactly at W-1 (a
         * vertical edge there, or a vertex). A left bound exactly at W-1
         * cannot occur on a visited row: the face would have no interior
         * there, so the vertex would be a pointed top or bottom (rows not
         * visited) or the triangle degenerate. */
        if (hi == it->wm1 - 1)
            hi += (int32_t)(it->b[1].t == 0);
        erdp_edge_step(&it->b[0]);
        erdp_edge_step(&it->b[1]);
        if (lo <= hi) {
            s->start = (size_t)y * (size_t)it->w + (size_t)lo;
            s->x = lo;
            s->y = y;
            s->count = (uint32_t)(hi - lo + 1);
            return 1;
        }
    }
    return 0;
}

/* Barycentric numerators of the corners at the first pixel of run s. */
static inline void erdp_span_e(const erdp_face_iter *it, const erdp_span *s, int64_t e[3])
{
    int k;
    for (k = 0; k < 3; k++)
        e[k] = it->e0[k] + it->de[k] * s->x + it->dy[k] * s->y;
}

/* ---------------------------------------------------------- span cache
 *
 * The owned runs depend only on the geometry, so a mesh that is evaluated
 * many times (fits, errors) keeps them: per face a range of packed runs
 * x | y << 16 | count << 32, produced once by the iterator above. A walk
 * reads the cache when the mesh has one and runs the iterator otherwise;
 * both yield identical runs. */

/* Barycentric numerators as affine functions of (x, y): sets it->d,
 * it->e0, it->de and it->dy (1-D meshes included), and it->w. */
void erdp_face_coeffs(erdp_face_iter *it, const erd_mesh *m, uint32_t f);

/* Build m's span cache (no-op when present or 1-D, and when it could take
 * more than max_bytes_per_pixel, if that is > 0: a run for every row each
 * face spans). ERD_OK; ERD_E_NOMEM or
 * ERD_E_LIMIT leave the mesh without a cache (walks still work). */
erd_status erdp_mesh_build_spans(erd_mesh *m, double max_bytes_per_pixel);

/* What a fit lets the cache take: it saves about 40 % of an exact-error
 * pass (erd-bench raster: squared_error against squared_error_cold), a few
 * per cent of a fit, and a dense mesh's runs (3-4 bytes a pixel at 4 % of
 * the pixels) would set an encoder's peak memory. */
#define ERDP_FIT_SPAN_BYTES_PER_PIXEL 2.0

/* Free m's span cache (walks then run the iterator; results are the same):
 * up to 2 bytes a pixel a generator hands back or holds while it makes
 * others. */
void erdp_mesh_drop_spans(erd_mesh *m);

typedef struct erdp_face_walk {
    erdp_face_iter it;
    const uint64_t *sp, *end;
    int cached;
} erdp_face_walk;

static inline void erdp_face_walk_init(erdp_face_walk *w, const erd_mesh *m, uint32_t f)
{
    if (m->span_first != NULL) {
        erdp_face_coeffs(&w->it, m, f);
        w->sp = m->spans + m->span_first[f];
        w->end = m->spans + m->span_first[f + 1];
        w->cached = 1;
    } else {
        erdp_face_iter_init(&w->it, m, f);
        w->cached = 0;
    }
}

static inline int erdp_face_walk_next(erdp_face_walk *w, erdp_span *s)
{
    uint64_t v;
    if (!w->cached)
        return erdp_face_iter_next(&w->it, s);
    if (w->sp == w->end)
        return 0;
    v = *w->sp++;
    s->x = (int32_t)(v & 0xffffu);
    s->y = (int32_t)((v >> 16) & 0xffffu);
    s->start = (size_t)s->y * (size_t)w->it.w + (size_t)s->x;
    s->count = (uint32_t)(v >> 32);
    return 1;
}

#endif
