/*
 * Internal interfaces between the files of the edge stage (polylines.h is the
 * stage's interface to the rest of liberd). One job per file:
 *   gauss.c     separable Gaussian smoothing and the gradient
 *   canny.c     non-maximum suppression and hysteresis
 *   thinning.c  thinning to one-pixel 8-connected curves
 *   chains.c    crossing-number classification, chain tracing, pruning
 *   side.c      placement of the chains on one side of the edge
 *   polyline.c  Douglas-Peucker
 *   pslg.c      polylines -> valid PSLG, vertex budget
 *   pslg_check.c brute-force exact PSLG validity check (tests, debugging)
 *   edges.c     parameters and the driver (erdp_extract_pslg)
 */
#ifndef ERDP_ANALYSIS_EDGES_IMPL_H
#define ERDP_ANALYSIS_EDGES_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "analysis/polylines.h"
#include "util/util.h"

/* ------------------------------------------------------------ gauss.c */

/* Smoothed gradient of a one-channel image: gx, gy (central differences of
 * the smoothed image) and mag = hypot(gx, gy), each w*h row-major. Stored as
 * float (computed in double): half the memory, and fresh memory costs page
 * faults on every call. */
typedef struct erdp_gradient {
    uint32_t w, h;
    float *gx, *gy, *mag;
} erdp_gradient;

/* colour: take the colour gradient of img's colour source when it has one
 * (gauss.c, colour_gradient). */
erd_status erdp_gradient_compute(const erd_image *img, double sigma, int colour,
                                 const erd_allocator *a, erdp_gradient *g);
void erdp_gradient_free(erdp_gradient *g, const erd_allocator *a);

/* Peak gradient magnitude that erdp_gradient_compute reports for an
 * axis-aligned unit step (measured on the discrete kernel), so that a
 * threshold given as a step height h becomes h * erdp_step_response(sigma). */
double erdp_step_response(double sigma);

/* ------------------------------------------------------------ canny.c */

/* Non-maximum suppression and hysteresis. map (w*h) receives 1 for edge
 * pixels, 0 elsewhere. lo/hi are gradient-magnitude thresholds. */
erd_status erdp_canny(const erdp_gradient *g, double lo, double hi,
                      const erd_allocator *a, uint8_t *map,
                      uint32_t *nms_count, uint32_t *edge_count);

/* Bilinear sample of the gradient magnitude at (fx, fy), clamped to the
 * image. */
double erdp_mag_at(const erdp_gradient *g, double fx, double fy);

/* ---------------------------------------------------------- thinning.c */

/* Thin the 0/1 map in place to one-pixel-wide 8-connected curves by
 * repeatedly deleting simple, non-end pixels (topology preserved).
 * *count receives the remaining pixel count. */
erd_status erdp_thin(uint8_t *map, uint32_t w, uint32_t h,
                     const erd_allocator *a, uint32_t *count);

/* Close one-pixel gaps: an endpoint with another endpoint at Chebyshev
 * distance 2 that is not on its own curve gets the lattice point between
 * them (of the candidates adjacent to both, the one of larger gradient
 * magnitude). Raster order, one pass; returns the number of bridges. Why:
 * NMS breaks ties on a step's two-pixel plateau with interpolated
 * neighbours, and occasionally suppresses both pixels of one column. */
uint32_t erdp_bridge_gaps(uint8_t *map, uint32_t w, uint32_t h, const float *mag);

/* Crossing number A(p): 0->1 transitions in the cyclic 8-neighbourhood
 * (N, NE, E, SE, S, SW, W, NW). Outside pixels count as 0. */
unsigned erdp_crossing_number(const uint8_t *map, uint32_t w, uint32_t h,
                              uint32_t x, uint32_t y);

/* ------------------------------------------------------------ chains.c */

/* Chains of pixels. Chain i is pix[start[i] .. start[i+1]-1] (pixel indices
 * y*w+x, as uint32_t); a closed loop repeats its first pixel at the end.
 * strength[i] (double) is the mean gradient magnitude along chain i. */
typedef struct erdp_chains {
    uint32_t n;
    erdp_vec start;    /* uint32_t, n + 1 offsets */
    erdp_vec pix;      /* uint32_t */
    erdp_vec strength; /* double */
    erdp_vec placed;   /* uint32_t, empty or one per pix: the pixel moved to
                          the requested side (erdp_chains_place) */
} erdp_chains;

#define ERDP_CHAIN_START(c) ((uint32_t *)(c)->start.data)
#define ERDP_CHAIN_PIX(c) ((uint32_t *)(c)->pix.data)
#define ERDP_CHAIN_STRENGTH(c) ((double *)(c)->strength.data)
#define ERDP_CHAIN_PLACED(c) ((uint32_t *)(c)->placed.data)

/* Classify (endpoint A=1, junction A>=3), trace chains between endpoints and
 * junctions, then the remaining closed loops. c must be empty (zeroed). The
 * classes are kept in map itself, whose 0/1 pixels are lost. */
erd_status erdp_chains_trace(uint8_t *map, const erdp_gradient *g, const erd_allocator *a,
                             erdp_chains *c);
/* Drop chains of fewer than min_len pixels that have a free end (an end not
 * shared with another kept chain), repeatedly (bounded), and short loops. */
erd_status erdp_chains_prune(erdp_chains *c, uint32_t w, uint32_t h,
                             uint32_t min_len, const erd_allocator *a);
void erdp_chains_free(erdp_chains *c, const erd_allocator *a);

/* ------------------------------------------------------------- side.c */

/* Fill c->placed: every chain pixel moved to the lattice point on the
 * requested side of the sub-pixel edge position (see erdp_edge_side; CENTRE
 * leaves c->placed empty). The polylines' vertices are chosen on the
 * chains as traced (smooth curves, fewer vertices) and placed afterwards. */
erd_status erdp_chains_place(erdp_chains *c, const erdp_gradient *g, erdp_edge_side side,
                             const erd_allocator *a);

/* --------------------------------------------------------- polyline.c */

/* Douglas-Peucker on the n >= 2 points xy (2*n coordinates): sets keep[i] to
 * 1 for the points kept (both ends always; for a closed chain, whose last
 * point equals its first, the point farthest from the first too) and 0 for
 * the others. stack: caller-provided room for 2*n uint32_t. */
void erdp_douglas_peucker(const int32_t *xy, uint32_t n, double eps,
                          uint8_t *keep, uint32_t *stack);

/* Index of the point of xy[lo+1 .. hi-1] farthest from the chord lo-hi
 * (distance to the segment), or lo when there is none. */
uint32_t erdp_farthest_from_chord(const int32_t *xy, uint32_t lo, uint32_t hi);

/* ------------------------------------------------------------- pslg.c */

/* Polylines of the chains at tolerance eps -> valid PSLG with at most
 * max_points points. */
erd_status erdp_pslg_build(const erdp_chains *c, uint32_t w, uint32_t h,
                           const erdp_edge_params *p, uint32_t max_points,
                           const erd_allocator *a, erdp_pslg *out,
                           erdp_edge_stats *stats);

/* 1 if the closed segments ab and cd (2 coordinates each) properly cross
 * or overlap collinearly in more than one point. Exact integer arithmetic. */
int erdp_segments_conflict(const int32_t *a, const int32_t *b, const int32_t *c,
                           const int32_t *d);

#endif
