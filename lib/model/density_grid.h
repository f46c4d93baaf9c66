/*
 * The density grid of points mode 1 (formats/erd.md 5.3.2): one log-quantised
 * level per block of B x B pixels and a dither threshold. A mesh whose free
 * vertices were dithered from such a grid remembers it (the generator's
 * ed_grid_block, or a decoded file), so that the encoder can store the grid
 * instead of the points. The dither itself is codec/grid_dither.h.
 */
#ifndef ERDP_MODEL_DENSITY_GRID_H
#define ERDP_MODEL_DENSITY_GRID_H

#include "util/util.h"

#define ERDP_GRID_MAX_LEVEL 48u /* levels 0..48; level(0) = 0 */
#define ERDP_GRID_MIN_LOG2 2u   /* blocks of 4..64 pixels */
#define ERDP_GRID_MAX_LOG2 6u

typedef struct erdp_grid {
    uint32_t log2b;     /* block side B = 2^log2b */
    uint32_t gw, gh;    /* ceil(W / B) x ceil(H / B) cells */
    uint32_t threshold; /* T >= 1 */
    /* 1: the last row's error share meant for the row below leaks (format
     * 1.1, formats/erd.md 5.3.2; what the generator dithers), 0: it is
     * renormalised onto the row (format 1.0's dither) */
    uint32_t leak;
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

#endif
