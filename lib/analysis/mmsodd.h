/*
 * Smoothed second derivatives and the MMSODD map (docs/algorithms.md 3).
 *
 * MMSODD(p) = max over unit directions u of |d^2 phi / du^2| at p, i.e. the
 * largest eigenvalue magnitude of the smoothed Hessian, computed as |alpha| +
 * beta with alpha = (fxx + fyy)/2 and beta = sqrt(((fxx - fyy)/2)^2 + fxy^2).
 * Values are in sample units (not normalised): a 12-bit image gives values
 * 16 times those of the same picture at 8 bits.
 */
#ifndef ERDP_MMSODD_H
#define ERDP_MMSODD_H

#include "util/util.h"

typedef struct erdp_mmsodd_params {
    uint32_t binomial_taps; /* odd smoothing length, default 5 ([1 4 6 4 1]/16); 1 = none */
    int smooth_first;       /* 1: smooth, then differentiate (default); 0: folded kernel */
    int symmetric_ext;      /* 0: zero extension (default), 1: symmetric extension */
    uint32_t threads;       /* smooth_first: bands of rows on up to this many threads
                             * (erdp_thread_count's rules; default 1); the map is
                             * the same for every count */
} erdp_mmsodd_params;

/* Largest accepted binomial_taps (the kernel stays exact in double). */
#define ERDP_MMSODD_MAX_TAPS 31u

/* The reproduction defaults: 5 taps, smooth first, zero extension. */
void erdp_mmsodd_params_default(erdp_mmsodd_params *p);

/* MMSODD = |alpha| + beta of the smoothed Hessian, per pixel, in sample units (not
 * normalised). `img` must have one channel. `p` NULL means the defaults.
 * *out: width*height floats row-major, allocated with `a`; the caller frees it
 * with erdp_free(a, *out). ERD_OK, ERD_E_INVALID_ARG (NULL, even or too many
 * taps), ERD_E_UNSUPPORTED (more than one channel), ERD_E_LIMIT or ERD_E_NOMEM. */
erd_status erdp_mmsodd(const erd_image *img, const erdp_mmsodd_params *p,
                       const erd_allocator *a, float **out);

/* Pixel (x, y) of erdp_mmsodd's map of the w x h samples `data` (one
 * channel), bit for bit, from a window of the image: for a caller that
 * needs a few of the map's values and does not hold the map. Smooth-first
 * parameters only (ERD_E_UNSUPPORTED otherwise); ERD_E_INVALID_ARG. */
erd_status erdp_mmsodd_at(const uint16_t *data, uint32_t w, uint32_t h,
                          const erdp_mmsodd_params *p, uint32_t x, uint32_t y, float *out);

/* The smoothed Hessian components the MMSODD is made of, each width*height
 * doubles row-major (allocated with `a`, freed by the caller with erdp_free).
 * Same arguments and statuses as erdp_mmsodd. Exposed for tests and for
 * analyses that need the direction of curvature. */
erd_status erdp_smoothed_hessian(const erd_image *img, const erdp_mmsodd_params *p,
                                 const erd_allocator *a, double **fxx, double **fyy,
                                 double **fxy);

#endif
