/*
 * The border lines (rows 0 and H-1, columns 0 and W-1) hold at most
 * max(8, 3 N / H) vertices (W for a column): what error diffusion
 * (errdiff.c) and greedy insertion (greedy.c) keep to for their points, and
 * what the edge polylines are trimmed to here.
 */
#ifndef ERDP_GENERATE_BORDER_H
#define ERDP_GENERATE_BORDER_H

#include "analysis/polylines.h"
#include "util/util.h"

/* The cap of a border line of `len` pixels across a lattice whose other
 * side has `across` pixels, for a mesh of n vertices: max(8, 3 n / across). */
uint32_t erdp_border_cap(uint32_t n, uint32_t across);

/*
 * Drop polyline ends from border lines over their cap (the two corners
 * counted in): a point on such a line with one segment goes with its
 * segment, the last such point first, until the line is within its cap or
 * has no such point left; a point left without a segment goes too. The
 * chain then ends one vertex inside. n: the mesh size. ERD_OK, ERD_E_NOMEM
 * (g unchanged).
 */
erd_status erdp_pslg_trim_border(erdp_pslg *g, uint32_t w, uint32_t h, uint32_t n,
                                 const erd_allocator *a);

#endif
