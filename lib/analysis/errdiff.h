/*
 * Error-diffusion point selection (docs/algorithms.md 4): Floyd-Steinberg
 * dithering of a density map with an adjustable threshold, bisection on the
 * threshold toward a target count, and the deterministic exact-N rule.
 */
#ifndef ERDP_ERRDIFF_H
#define ERDP_ERRDIFF_H

#include "util/util.h"

typedef struct erdp_ed_params {
    double gamma;            /* density exponent d <- d^gamma, default 1 */
    int serpentine;          /* 1 (default): odd rows run right to left */
    uint32_t max_passes;     /* dithering passes of the threshold search, default 60 */
    uint32_t tolerance;      /* stop the search within this many points, default 0;
                              * the exact-N rule then trims or tops up */
    int taken_feedback;      /* 0 (default, the paper): taken pixels are dithered like
                              * any other and skipped if chosen; 1: they are forced on,
                              * so their output level feeds the error (fewer new
                              * points right beside existing vertices) */
    uint32_t border_n;       /* the border lines hold at most max(8, 3 N / H)
                              * vertices (W for a column) with N this, or
                              * target plus taken pixels when 0 (default) */
} erdp_ed_params;

void erdp_ed_params_default(erdp_ed_params *p);

/*
 * Choose exactly `target` new points. `density` is w*h non-negative finite
 * values row-major (any scale: it is divided by its maximum, then raised to
 * gamma; an all-zero map counts as uniform). `taken` (optional, w*h bytes,
 * non-zero = pixel already a vertex) marks pixels that are never chosen and
 * never counted. `out` (w*h bytes, caller-owned) receives 1 for each chosen
 * pixel and 0 elsewhere. Deterministic for a given build. `passes` (optional)
 * receives the number of dithering passes run.
 * ERD_OK; ERD_E_INVALID_ARG for NULL pointers, a zero size, bad parameters,
 * negative or non-finite density, or more targets than free pixels;
 * ERD_E_LIMIT, ERD_E_NOMEM. On error `out` is unspecified.
 */
erd_status erdp_error_diffusion(const float *density, uint32_t w, uint32_t h,
                                const erdp_ed_params *p, const uint8_t *taken,
                                uint32_t target, const erd_allocator *a, uint8_t *out,
                                uint32_t *passes);

/*
 * The exact-N rule alone, for a choice made by another dither (grid_dither.h):
 * `out` (w*h bytes, 1 = chosen) holds `have` chosen sites, none of them
 * taken; remove the surplus or add the deficit by the rules of
 * erdp_error_diffusion, ranking sites by `density`, and keep its border
 * caps for a mesh of border_n vertices (0: target plus the taken sites).
 * Sites that are taken are never added. ERD_E_INVALID_ARG when
 * fewer than `target` sites are free, ERD_E_NOMEM.
 */
erd_status erdp_ed_exact_count(const float *density, uint32_t w, uint32_t h,
                               const uint8_t *taken, uint8_t *out, uint32_t have,
                               uint32_t target, uint32_t border_n, const erd_allocator *a);

#endif
