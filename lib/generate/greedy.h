/*
 * Error-driven point selection by greedy insertion (point_selection 2 in
 * generate.h): the points and constrained segments of a mesh of exactly N
 * vertices, chosen by the squared error of the mesh's own fitted values.
 *
 * From the four corners, repeat until N vertices: take the face of largest
 * squared error, find its worst-approximated free pixel, and insert either
 * that pixel or, when the pixel lies within `edge_dist` of a candidate
 * polyline segment (the edge stage's PSLG), a piece of that polyline (the
 * segment and its neighbours along the polyline). Polyline vertices thus
 * compete with points for the budget by the error they remove, instead of
 * taking a fixed share. After each insertion only the changed faces are
 * re-measured (per-face least-squares moments, one pixel pass per new face)
 * and the wedge values of the new vertices and their neighbours are re-solved
 * locally (Gauss-Seidel on the faces around them, the moments of untouched
 * faces kept); the caller fits the final mesh jointly.
 */
#ifndef ERDP_GENERATE_GREEDY_H
#define ERDP_GENERATE_GREEDY_H

#include "analysis/polylines.h"
#include "util/util.h"

typedef struct erdp_greedy_params {
    uint32_t n;        /* vertices of the result, corners included: 4 .. W*H */
    double edge_dist;  /* a worst pixel this close (pixels) to a candidate
                        * segment inserts a polyline piece; 0: no polylines */
    uint32_t sweeps;   /* local Gauss-Seidel sweeps after each insertion */
    uint32_t window;   /* 0: the worst pixel; r: the pixel whose (2r+1)^2 window
                        * holds the most squared error */
    double edge_bias;  /* window > 0: a polyline piece wins when the window
                        * error beside it is at least this share of the
                        * face's worst */
    uint32_t reach;    /* a piece: the segments within this many hops of the
                        * chosen one along the polylines */
    const erdp_pslg *seed; /* polylines inserted first (may be NULL), fewer
                            * than n - 4 points */
    uint32_t piece_limit;  /* no pieces once the mesh has this many vertices
                            * (0: n) */
} erdp_greedy_params;

/* Diagnostics. */
typedef struct erdp_greedy_stats {
    uint32_t pieces;       /* polyline pieces inserted */
    uint32_t poly_points;  /* vertices on a constrained edge at the end */
    uint32_t segments;     /* candidate segments inserted */
} erdp_greedy_stats;

/*
 * The triangulation of the chosen points and segments of `image` (one
 * channel, width and height >= 2). `cand` holds the candidate polylines
 * (may be empty or NULL). *out receives a CDT with exactly p->n vertices
 * (allocated with `a`; the caller destroys it or hands it to
 * erd_mesh_adopt_cdt). `stats` may be NULL. Deterministic.
 * ERD_OK, ERD_E_INVALID_ARG, ERD_E_LIMIT, ERD_E_NOMEM, ERD_E_INTERNAL.
 */
erd_status erdp_greedy_select(const erd_image *image, const erdp_pslg *cand,
                              const erdp_greedy_params *p, const erd_allocator *a,
                              erd_cdt **out, erdp_greedy_stats *stats);

/*
 * The generator's use (erd_generate, point_selection 2): the candidate
 * polylines of the edge stage with `use`'s parameters and no budget, the
 * greedy selection with `use`'s greedy_* options, and the mesh of the result
 * (values 0: the caller fits them). *npoly receives the corners plus the
 * vertices on a constrained edge, *nsegs the candidate segments inserted.
 */
erd_status erdp_greedy_mesh(const erd_image *image, const erd_generate_options *use,
                            uint32_t n, uint32_t piece_limit, const erd_allocator *a,
                            erd_mesh **out,
                            uint32_t *npoly, uint32_t *nsegs, erd_error *err);

#endif
