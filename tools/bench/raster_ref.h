/* erd-bench: liberd 0.1.0's rasteriser, the baseline of erd-bench raster
 * (raster_ref.c). */
#ifndef ERD_TOOLS_BENCH_RASTER_REF_H
#define ERD_TOOLS_BENCH_RASTER_REF_H

#include <stdint.h>

#include "erd.h"

/* A 2-D mesh as flat arrays: vertex coordinates, per face its vertices and
 * the wedges its corners see, and the mesh's wedge values. */
typedef struct bench_ref_mesh {
    uint32_t w, h, nfaces, maxval;
    int32_t *vxy;
    uint32_t *fv, *fw;
    const uint16_t *values;
} bench_ref_mesh;

/* Read the mesh (its current wedge values) through the public API; -1 on
 * a 1-D mesh or no memory. */
int bench_ref_load(const erd_mesh *m, bench_ref_mesh *r);
void bench_ref_free(bench_ref_mesh *r);
/* Rasterise into out[0 .. w*h) exactly as liberd 0.1.0 did. */
void bench_ref_render(const bench_ref_mesh *m, uint16_t *out);

#endif
