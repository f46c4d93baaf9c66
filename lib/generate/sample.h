/*
 * Point selection of the generators: the fixed points (corners, polyline
 * vertices) plus error-diffusion points up to an exact total.
 */
#ifndef ERDP_SAMPLE_H
#define ERDP_SAMPLE_H

#include "analysis/errdiff.h"
#include "generate/grid_search.h"
#include "util/util.h"

/* The fixed part of a point set: lattice points xy[2*n] inside the image
 * (duplicates allowed) and the constrained segments between them, pairs of
 * indices segs[2*nsegs] into xy. */
typedef struct erdp_fixed_set {
    const int32_t *xy;
    uint32_t n;
    const uint32_t *segs;
    uint32_t nsegs;
} erdp_fixed_set;

typedef struct erdp_sample_params {
    erdp_ed_params ed;
    /* density multiplier near segments, in [0, 1]; 1: off */
    double edge_density_scale;
    /* 0: dither every pixel's density; 2..6: dither the density averaged
     * over blocks of 2^grid_log2 pixels as the .erd grid dither does, so
     * that a file can carry the points as that grid (grid_search.h) */
    uint32_t grid_log2;
} erdp_sample_params;

/* A chosen point set: the distinct fixed points first, in their order, then
 * the error-diffusion points in raster order. */
typedef struct erdp_point_set {
    int32_t *xy;      /* 2*n coordinates, owned */
    uint32_t n;
    uint32_t nfixed;  /* distinct fixed points */
    uint32_t passes;  /* dithering passes run */
    erdp_grid grid;   /* grid_log2 > 0: the levels and threshold; else level NULL */
} erdp_point_set;

/*
 * Choose exactly `total` points: the distinct fixed points, then
 * error-diffusion points on the w*h `density` map. Segments only matter for
 * edge_density_scale < 1. With grid_log2 > 0 the exact-N corrections, if
 * any, are the points that differ from the grid's dither, and the
 * taken-feedback setting of p->ed does not apply (the grid dither always
 * feeds back). `out` is filled on success (free it with
 * erdp_point_set_free) and left empty on error. ERD_E_INVALID_ARG when
 * total is below the distinct fixed count or above w*h, or a fixed point
 * lies outside; ERD_E_LIMIT; ERD_E_NOMEM.
 */
erd_status erdp_sample_points(const float *density, uint32_t w, uint32_t h,
                              const erdp_sample_params *p, const erdp_fixed_set *fixed,
                              uint32_t total, const erd_allocator *a, erdp_point_set *out);

/* erdp_sample_points on a density the call takes over: freed with `a` as
 * soon as it is read (grid_log2 > 0: once the levels are set, before the
 * dither's own per-site maps), and on every return. */
erd_status erdp_sample_points_consume(float *density, uint32_t w, uint32_t h,
                                      const erdp_sample_params *p, const erdp_fixed_set *fixed,
                                      uint32_t total, const erd_allocator *a,
                                      erdp_point_set *out);

void erdp_point_set_free(erdp_point_set *s, const erd_allocator *a);

#endif
