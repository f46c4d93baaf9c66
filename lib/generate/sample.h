/*
 * Point selection of the generators: the fixed points (corners, polyline
 * vertices) plus error-diffusion points up to an exact total.
 */
#ifndef ERDP_SAMPLE_H
#define ERDP_SAMPLE_H

#include "analysis/errdiff.h"
#include "generate/grid_search.h"
#include "util/util.h"

typedef struct erdp_sample_params {
    erdp_ed_params ed;
    /* density multiplier near segments, in [0, 1]; 1: off */
    double edge_density_scale;
} erdp_sample_params;

/*
 * All points of the mesh: the distinct `fixed` points (2*nfixed lattice
 * coordinates inside w x h, duplicates allowed) first, in their order, then
 * the error-diffusion points in raster order, exactly `total` points in all.
 * `density` is the w*h MMSODD map; segments (2*nsegs indices into `fixed`)
 * only matter for edge_density_scale < 1. *xy receives 2*total coordinates
 * (allocated with `a`, freed by the caller); *nfixed_distinct the number of
 * distinct fixed points; *passes (optional) the dithering passes.
 * ERD_E_INVALID_ARG when total is below the distinct fixed count or above
 * w*h, or a fixed point lies outside; ERD_E_LIMIT; ERD_E_NOMEM.
 */
erd_status erdp_sample_points(const float *density, uint32_t w, uint32_t h,
                              const erdp_sample_params *p, const int32_t *fixed,
                              uint32_t nfixed, const uint32_t *segs, uint32_t nsegs,
                              uint32_t total, const erd_allocator *a, int32_t **xy,
                              uint32_t *nfixed_distinct, uint32_t *passes);

/*
 * As erdp_sample_points, but the error-diffusion points come from the grid
 * dither (grid_dither.h) of `density` averaged over blocks of 2^log2b
 * pixels, so that a file can carry them as a grid. `grid` receives the
 * levels and threshold (the caller frees it with erdp_grid_free); exact-N
 * corrections, if any, are the points that differ from its dither. The
 * taken-feedback setting of p->ed does not apply: the grid dither always
 * feeds back.
 */
erd_status erdp_sample_points_grid(const float *density, uint32_t w, uint32_t h,
                                   const erdp_sample_params *p, const int32_t *fixed,
                                   uint32_t nfixed, const uint32_t *segs, uint32_t nsegs,
                                   uint32_t total, uint32_t log2b, const erd_allocator *a,
                                   int32_t **xy, uint32_t *nfixed_distinct, uint32_t *passes,
                                   erdp_grid *grid);

#endif
