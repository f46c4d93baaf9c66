/*
 * Error-driven point selection (point_selection 2 in generate.h): greedy
 * insertion driven by the squared error of the mesh's own least-squares
 * values, then thinning of the surplus (thin.h).
 *
 * The strongest edge polylines (the edge stage's PSLG within a share of N,
 * whole chains, strongest first) go in first. Then, from the corners and
 * those, repeat: take the face of largest squared error and insert its free
 * pixel whose 3x3 window (clipped to the face) holds the most error; with
 * edge_dist > 0, a piece of a further polyline (a segment and its neighbours
 * along the PSLG without a budget) goes in instead when that pixel lies
 * within edge_dist of it, so that polyline vertices compete with points by
 * error. Only the changed faces are re-measured after an insertion
 * (gstate.h).
 */
#ifndef ERDP_GENERATE_GREEDY_H
#define ERDP_GENERATE_GREEDY_H

#include "analysis/polylines.h"
#include "generate/gstate.h"
#include "generate/options.h"
#include "util/util.h"

typedef struct erdp_greedy_params {
    uint32_t n;            /* insert until the mesh has this many vertices */
    uint32_t piece_limit;  /* no polyline pieces from this many vertices on */
    double edge_dist;      /* pieces within this distance, pixels; 0: none */
    uint32_t sweeps;       /* Gauss-Seidel sweeps after each insertion */
    uint32_t n_final;      /* the size after thinning (the border caps) */
    const erdp_pslg *seed; /* polylines inserted first (NULL: none); at most
                            * n - 4 points */
} erdp_greedy_params;

typedef struct erdp_greedy_stats {
    uint32_t pieces;   /* polyline pieces inserted */
    uint32_t segments; /* seed and candidate segments inserted */
} erdp_greedy_stats;

/*
 * Insert into g (fresh from erdp_gstate_init, with room for p->n vertices)
 * until it has p->n vertices. `cand` (may be NULL) holds the candidate
 * polylines of the pieces. `stats` may be NULL. Deterministic. ERD_OK,
 * ERD_E_INVALID_ARG, ERD_E_NOMEM, ERD_E_INTERNAL.
 */
erd_status erdp_greedy_insert(erdp_gstate *g, const erdp_pslg *cand,
                              const erdp_greedy_params *p, erdp_greedy_stats *stats);

/*
 * The generator's use (erd_generate, point_selection 2): the polylines of
 * the edge stage with `use`'s parameters, greedy insertion of
 * n * (1 + greedy_oversample) vertices (pieces only below n), thinning back
 * to n, and the mesh of the result (values 0: the caller fits them).
 * *npoly receives the corners plus the vertices on a constrained edge,
 * *nsegs the polyline segments inserted.
 */
erd_status erdp_greedy_mesh(const erd_image *image, const erdp_gen_config *use,
                            uint32_t n, const erd_allocator *a, erd_mesh **out,
                            uint32_t *npoly, uint32_t *nsegs, erd_error *err);

#endif
