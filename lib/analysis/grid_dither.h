/*
 * Grid dither (formats/erd.md 5.3, mode 1): error diffusion of a coarse,
 * log-quantised density grid in exact integer arithmetic.
 *
 * An occupancy map costs about 7 bits per point, close to the entropy of
 * the points of a fine density. When the points instead come from dithering
 * a density that is itself cheap to send (one level per block of B x B
 * pixels), the decoder can repeat the dither and the points cost only the
 * grid. The generator (ed_grid_block) and the codec share this file, so the
 * two dithers cannot drift apart: everything in it is normative.
 */
#ifndef ERDP_GRID_DITHER_H
#define ERDP_GRID_DITHER_H

#include "util/util.h"

#define ERDP_GRID_MAX_LEVEL 48u /* levels 0..48; level(0) = 0 */
#define ERDP_GRID_MIN_LOG2 2u   /* blocks of 4..64 pixels */
#define ERDP_GRID_MAX_LOG2 6u

typedef struct erdp_grid {
    uint32_t log2b;     /* block side B = 2^log2b */
    uint32_t gw, gh;    /* ceil(W / B) x ceil(H / B) cells */
    uint32_t threshold; /* T >= 1 */
    uint8_t *level;     /* gw * gh levels, row-major, each 0..ERDP_GRID_MAX_LEVEL */
} erdp_grid;

/* Density of a level: 0 for 0, else (4 + (q-1) mod 4) * 2^((q-1) div 4),
 * i.e. four steps per octave from 4 to 14336. */
uint32_t erdp_grid_level_density(uint32_t q);

/* 1 when g is a usable grid for a w x h lattice (size, cells, threshold). */
int erdp_grid_fits(const erdp_grid *g, uint32_t w, uint32_t h);

/* Allocate the (zeroed) levels for a w x h lattice; threshold 1. */
erd_status erdp_grid_alloc(erdp_grid *g, uint32_t w, uint32_t h, uint32_t log2b,
                           const erd_allocator *a);
void erdp_grid_free(erdp_grid *g, const erd_allocator *a);
erd_status erdp_grid_copy(erdp_grid *dst, const erdp_grid *src, const erd_allocator *a);

/*
 * The dither. Sites with (map[i] & taken) != 0 are vertices already: they
 * are always "on" (their output level feeds the error) and never chosen.
 * Every other chosen site gets map[i] |= mark. *count receives the number
 * chosen. ERD_E_INVALID_ARG (bad grid or lattice), ERD_E_NOMEM.
 */
erd_status erdp_grid_dither(const erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map,
                            uint8_t taken, uint8_t mark, const erd_allocator *a,
                            uint32_t *count);

/* Encoder side (not normative). */

/* Levels from a w x h density map (any scale, non-negative): block means
 * of density^gamma, normalised to the largest, to the nearest level in the
 * log domain. An all-zero map becomes uniform. ERD_OK or ERD_E_NOMEM. */
erd_status erdp_grid_set_levels(erdp_grid *g, const float *density, uint32_t w, uint32_t h,
                                double gamma, const erd_allocator *a);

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
