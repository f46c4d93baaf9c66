/*
 * Grid dither (formats/erd.md 5.3.2, points mode 1): error diffusion of a
 * coarse, log-quantised density grid (model/density_grid.h) in exact integer
 * arithmetic.
 *
 * An occupancy map costs about 7 bits per point, close to the entropy of
 * the points of a fine density. When the points instead come from dithering
 * a density that is itself cheap to send (one level per block of B x B
 * pixels), the decoder can repeat the dither and the points cost only the
 * grid. The decoder and the generator's grid search (generate/grid_search.h)
 * both run this code, so the two dithers cannot drift apart: everything in
 * it is normative.
 */
#ifndef ERDP_CODEC_GRID_DITHER_H
#define ERDP_CODEC_GRID_DITHER_H

#include "model/density_grid.h"

/*
 * The dither. Sites with (map[i] & taken) != 0 are vertices already: they
 * are always "on" (their output level feeds the error) and never chosen.
 * Every other chosen site gets map[i] |= mark. *count receives the number
 * chosen. ERD_E_INVALID_ARG (bad grid or lattice), ERD_E_NOMEM.
 */
erd_status erdp_grid_dither(const erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map,
                            uint8_t taken, uint8_t mark, const erd_allocator *a,
                            uint32_t *count);

/* ---- the pieces of the dither, for the encoder's threshold search ---- */

/* Interpolation taps of one axis: site i lies between cells c0 and c1 with
 * weights w0 + w1 = 2B (cell centres at (c + 1/2) B, site centres at
 * i + 1/2; outside the outer centres both taps are the outer cell). */
typedef struct erdp_grid_taps {
    uint32_t c0, c1;
    int64_t w0, w1;
} erdp_grid_taps;

/* Scratch space of a dither of a w-site-wide lattice. */
typedef struct erdp_grid_work {
    erdp_grid_taps *xt; /* w column taps */
    int64_t *rowd;      /* gw: the grid row interpolated vertically */
    int64_t *e0, *e1;   /* w + 2 errors each, index x + 1 */
    int64_t *site;      /* w: the current row's site densities */
} erdp_grid_work;

/* Check the arguments of a dither and allocate its scratch space.
 * ERD_E_INVALID_ARG, ERD_E_NOMEM. */
erd_status erdp_grid_work_begin(const erdp_grid *g, uint32_t w, uint32_t h, const uint8_t *map,
                                uint8_t taken, uint8_t mark, const erd_allocator *a,
                                erdp_grid_work *wk);
erd_status erdp_grid_work_alloc(erdp_grid_work *wk, const erdp_grid *g, uint32_t w,
                                const erd_allocator *a);
void erdp_grid_work_free(erdp_grid_work *wk, const erd_allocator *a);

/* Interpolate grid row y vertically into wk->rowd. */
void erdp_grid_work_row(const erdp_grid *g, uint32_t y, erdp_grid_work *wk);

/* Density of site x of the row last given to erdp_grid_work_row (in units
 * of 4 B^2 times the level density). */
static inline int64_t erdp_grid_work_site(const erdp_grid_work *wk, uint32_t x)
{
    const erdp_grid_taps *t = &wk->xt[x];
    return t->w0 * wk->rowd[t->c0] + t->w1 * wk->rowd[t->c1];
}

/* One dither of the whole lattice at g->threshold, as erdp_grid_dither;
 * returns the number of sites chosen. */
uint32_t erdp_grid_dither_pass(const erdp_grid *g, erdp_grid_work *wk, uint32_t w, uint32_t h,
                               uint8_t *map, uint8_t taken, uint8_t mark);

#endif
