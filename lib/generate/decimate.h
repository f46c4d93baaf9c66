/*
 * Decimation of an over-complete point set: error diffusion places more
 * points than wanted, the mesh of all of them is fitted, and the free points
 * that matter least are dropped.
 */
#ifndef ERDP_DECIMATE_H
#define ERDP_DECIMATE_H

#include "erd.h"
#include "util/util.h"

/*
 * `mesh` is the fitted mesh of the n distinct points xy (vertex i at xy[2i],
 * xy[2i+1], as erd_mesh_create numbers them); the first nfixed are fixed.
 * Drops up to k free points, least significant first, a point only while
 * at most two of its interior neighbours have gone in the same call (see
 * DECIMATE_NEIGHBOURS in decimate.c; a point's significance
 * assumes its neighbours stay, so a batch of neighbours could empty a region
 * that each alone would not), and writes the n - *removed others to out
 * (2*n coordinates of room, may not alias xy), in their order. Call it again
 * on the new mesh for the rest.
 *
 * Significance of a free vertex v: the squared error its removal would add
 * if the mesh there were the least-squares plane through its neighbours'
 * corner values, (z_v - plane(v))^2 * area(star of v) / 6 (the integral of
 * the squared tent of height z_v - plane(v) over the star; with
 * least-squares values the first-order term vanishes). A vertex on a
 * constraint (a constrained edge ends at it: it has two wedges, and its
 * neighbours' values describe two sides, not one surface) or with fewer
 * than three neighbours counts as infinitely significant (and goes only
 * in a call that had to skip no finite one). A constrained
 * edge across the star does not matter: every face of the star lies on the
 * vertex's side of it. Ties drop the later point first.
 * ERD_E_INVALID_ARG when k > n - nfixed or the mesh does not match xy;
 * ERD_E_LIMIT; ERD_E_NOMEM.
 */
erd_status erdp_decimate_points(const erd_mesh *mesh, const int32_t *xy, uint32_t n,
                                uint32_t nfixed, uint32_t k, const erd_allocator *a,
                                int32_t *out, uint32_t *removed);

#endif
