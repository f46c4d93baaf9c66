/*
 * Thinning of an over-complete point set (greedy_oversample in generate.h):
 * remove the least significant free vertex, one at a time, until n are left.
 *
 * The significance of a free vertex (no corner, no constrained edge) is the
 * one of the decimation (decimate.h), on the current local values: the
 * squared error its removal would add if the mesh there became the
 * least-squares plane through its neighbours' corner values,
 * (z_v - plane(v))^2 * area(star) / 6. A removal retriangulates the star
 * (erdp_cdt_remove_vertex), measures the new faces, re-solves the wedges of
 * the neighbours locally (gstate.h: the moments of the untouched faces
 * kept) and re-ranks the vertices whose star or values changed. Unlike the
 * decimation's two batch rounds, every significance is measured on the
 * mesh as it is after the removals before it.
 */
#ifndef ERDP_GENERATE_THIN_H
#define ERDP_GENERATE_THIN_H

#include "generate/gstate.h"

/* Thin g down to n vertices with `sweeps` local sweeps after each removal.
 * ERD_E_LIMIT when fewer free vertices than the surplus exist (g is then
 * unusable), ERD_E_NOMEM, ERD_E_INTERNAL. */
erd_status erdp_thin_points(erdp_gstate *g, uint32_t n, uint32_t sweeps);

#endif
