/*
 * Encoder side: split the constrained edges of a mesh into polylines.
 * Chains start at vertices whose constrained degree is not 2 and end at
 * degree-1 vertices or where no unused edge is left: at a junction a chain
 * goes on along the unused edge that turns least (the one whose ring offset
 * is cheapest), which saves the start of another chain. What remains are
 * closed loops of degree-2 vertices. Chains are sorted by the raster rank of
 * their first vertex (stable), so the coded start deltas are >= 0. This is an
 * encoder choice: the decoder accepts any decomposition.
 */
#ifndef ERDP_ENCODE_POLYLINE_SPLIT_H
#define ERDP_ENCODE_POLYLINE_SPLIT_H

#include "erd.h"

typedef struct erdp_codec_chains {
    uint32_t n;        /* number of chains */
    uint32_t *offset;  /* n + 1 offsets into verts */
    uint32_t *verts;   /* vertex ids; a closed chain does not repeat its start */
    uint8_t *closed;   /* n flags */
    uint32_t nverts;
} erdp_codec_chains;

/* rank[v]: raster rank of every vertex; order: vertex ids by rank. */
erd_status erdp_codec_chains_build(const erd_mesh *mesh, const uint32_t *rank,
                             const uint32_t *order, const erd_allocator *a,
                             erdp_codec_chains *out);
void erdp_codec_chains_free(erdp_codec_chains *c, const erd_allocator *a);

#endif
