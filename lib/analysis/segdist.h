/*
 * Distance from every pixel to the nearest constrained segment, within a
 * radius, and a density mask built from it: error diffusion can then put
 * fewer points right beside the polylines (docs/algorithms.md 4.5, the
 * kappa option; no setting helped every method, docs/tuning.md 3.3).
 */
#ifndef ERDP_SEGDIST_H
#define ERDP_SEGDIST_H

#include "util/util.h"

/* Largest radius accepted (pixels). */
#define ERDP_SEGDIST_MAX_RADIUS 64.0

/*
 * dist[0..w*h) receives, for each pixel centre (x, y), the Euclidean
 * distance to the nearest of the nsegs closed segments (segs: 2*nsegs
 * indices into the 2*npoints lattice coordinates xy) when it is <= radius,
 * else a value > radius (radius + 1). Pixels on a segment get 0. Cost: the
 * bounding boxes of the segments grown by the radius. Deterministic (double
 * arithmetic, fixed order). ERD_E_INVALID_ARG for NULL pointers, a zero
 * size, an index out of range or a radius outside [0, ERDP_SEGDIST_MAX_RADIUS];
 * ERD_E_LIMIT when w*h overflows.
 */
erd_status erdp_segment_distance(uint32_t w, uint32_t h, const int32_t *xy, uint32_t npoints,
                                 const uint32_t *segs, uint32_t nsegs, double radius,
                                 float *dist);

/*
 * out[i] = density[i] * (dist[i] <= radius ? kappa : 1) for w*h pixels:
 * the ED density with the band of half-width `radius` around the segments
 * scaled by kappa in [0, 1]. `out` may alias `density`. ERD_E_INVALID_ARG
 * for NULL pointers or kappa outside [0, 1].
 */
erd_status erdp_density_near_segments(const float *density, const float *dist, size_t npix,
                                      double radius, double kappa, float *out);

#endif
