/*
 * Error-driven density for a second error-diffusion pass: where the first
 * mesh of a generator still fits the image badly, the next point set should
 * be denser.
 */
#ifndef ERDP_REFINE_H
#define ERDP_REFINE_H

#include "erd.h"
#include "util/util.h"

/*
 * out[p] = mm[p] / mean(mm) + weight * E[p] / mean(E), where E is the squared
 * error of `mesh` against `image` averaged over the (2r+1) x (2r+1) box
 * around p (clipped to the image, averaging only the pixels inside), and mm
 * the w x h MMSODD map. A zero mean leaves that term out. `out` holds w*h
 * floats and may be mm itself (each out[p] is written after the last read
 * of mm[p]: a caller done with the map saves a map); the mesh and image must
 * both be w x h. ERD_E_INVALID_ARG on mismatched sizes or weight < 0,
 * ERD_E_NOMEM.
 */
erd_status erdp_refine_density(const erd_mesh *mesh, const erd_image *image, const float *mm,
                               double weight, uint32_t radius, const erd_allocator *a,
                               float *out);

#endif
