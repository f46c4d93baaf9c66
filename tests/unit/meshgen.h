/* Random valid ERD meshes for the codec tests: random points plus
 * non-crossing polylines (monotone chains with a shared-start branch, and
 * closed diamonds) in disjoint horizontal bands. */
#ifndef ERD_TEST_MESHGEN_H
#define ERD_TEST_MESHGEN_H

#include "erd.h"

typedef struct tu_mesh_recipe {
    uint64_t seed;
    uint32_t width, height, bits;
    uint32_t points;  /* random points (duplicates merge) */
    uint32_t bands;   /* 0: no constraints */
    int smooth;       /* 1: values follow a ramp with jumps, 0: uniform noise */
    /* > 0: the free points come from the grid dither (formats/erd.md 5.3,
     * mode 1) of a random grid of 2^grid_log2-pixel cells, about `points` of
     * them, with every fifth dropped and two random points added, and the
     * mesh remembers the grid, so erd_encode can store it. */
    uint32_t grid_log2;
    int grid_leak;    /* with grid_log2: the leaking dither of format 1.1 */
} tu_mesh_recipe;

erd_status tu_random_mesh(const tu_mesh_recipe *r, erd_mesh **out);

/* Turn `m` into a mesh of `channels` (2..4) and give every channel after
 * the first deterministic values on the grid of its step group (steps[1]
 * chroma, steps[2] alpha): chroma near neutral with a gradient, noise and
 * jumps between the wedges of a vertex; alpha opaque on the left third,
 * else a ramp with transparent wedges. */
erd_status tu_colour_channels(erd_mesh *m, uint32_t channels, uint64_t seed,
                              const uint32_t steps[3]);

/* Compare two meshes as the codec promises: same lattice, same vertex
 * positions, same constrained edges (by coordinates), same wedge values per
 * vertex in every channel, and identical rasters. Returns NULL when equal, else a static
 * description of the first difference. */
const char *tu_mesh_diff(const erd_mesh *a, const erd_mesh *b);

#endif
