/*
 * The encoder side of points mode 1 (formats/erd.md 5.3.2): a density grid
 * from the generator's density map, and the dither threshold that places a
 * given number of points. Not normative: the dither it runs is
 * codec/grid_dither.h, the one the decoder repeats.
 */
#ifndef ERDP_GENERATE_GRID_SEARCH_H
#define ERDP_GENERATE_GRID_SEARCH_H

#include "codec/grid_dither.h"

/* Levels from a w x h density map (any scale, non-negative): block means
 * of density^gamma, normalised to the largest, to the nearest level in the
 * log domain; where near (optional) is set, the density is taken as the
 * float density * near_scale. An all-zero map becomes uniform. ERD_OK or
 * ERD_E_NOMEM. */
erd_status erdp_grid_set_levels(erdp_grid *g, const float *density, const uint8_t *near,
                                double near_scale, uint32_t w, uint32_t h, double gamma,
                                const erd_allocator *a);

/* The interpolated density of every site (what the dither diffuses), as
 * floats for the exact-count rules of errdiff.h. ERD_E_INVALID_ARG,
 * ERD_E_NOMEM. */
erd_status erdp_grid_site_density(const erdp_grid *g, uint32_t w, uint32_t h,
                                  const erd_allocator *a, float *out);

/*
 * Search the threshold whose dither chooses closest to `target` sites (ties:
 * the larger count), set g->threshold to it and leave its choice in map as
 * for erdp_grid_dither (mark bits cleared first). *count receives the count,
 * *passes (optional) the number of dithering passes run.
 */
erd_status erdp_grid_search(erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map, uint8_t taken,
                            uint8_t mark, uint32_t target, const erd_allocator *a,
                            uint32_t *count, uint32_t *passes);

#endif
