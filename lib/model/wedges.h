/* Wedge derivation (formats/raster.md, "Wedges"): from triangles with
 * neighbour links and constrained-edge masks to the canonical wedge numbering
 * and the corner -> wedge map. */
#ifndef ERDP_MODEL_WEDGES_H
#define ERDP_MODEL_WEDGES_H

#include "util/util.h"

typedef struct erdp_wedges {
    uint32_t nwedges;
    uint32_t nmulti;
    uint32_t *vert_wfirst; /* nverts + 1 */
    uint32_t *wedge_vert;  /* nwedges */
    uint32_t *wedge_from;  /* nwedges: other end of the starting boundary edge, or ERD_NONE */
    uint32_t *wedge_to;    /* nwedges: other end of the ending boundary edge, or ERD_NONE */
    uint32_t *corner_w;    /* 3*ntris: global wedge of each corner */
} erdp_wedges;

/* Exact angular order of lattice directions: 1 if the angle of (ax, ay) from
 * +x towards +y, in [0, 2pi), is smaller than that of (bx, by). Both
 * directions must be non-zero. */
int erdp_dir_less(int64_t ax, int64_t ay, int64_t bx, int64_t by);

/* Fill neighbour links nbr[3*t+i] (the triangle across edge v[i]->v[i+1],
 * ERD_NONE on the hull) by matching edges. ERD_E_INVALID_ARG when an edge
 * is shared by more than two triangles or used twice in one direction. */
erd_status erdp_match_neighbours(uint32_t nverts, uint32_t ntris, const uint32_t *tri_v,
                                 const erd_allocator *a, uint32_t *nbr);

/* Derive the wedges. tri_cons may be NULL (no constraints). On success the
 * arrays of `w` are allocated with `a` (free with erdp_wedges_free). */
erd_status erdp_wedges_build(uint32_t nverts, const int32_t *xy, uint32_t ntris,
                             const uint32_t *tri_v, const uint32_t *nbr,
                             const uint8_t *tri_cons, const erd_allocator *a,
                             erdp_wedges *w);

/* The same wedges derived directly from a triangulation's half-edges (its
 * vertex coordinates as xy[2*nverts]); corner_w follows its triangle ids.
 * ERD_E_NOMEM, ERD_E_INTERNAL (inconsistent links). */
erd_status erdp_wedges_from_cdt(const erd_cdt *c, const int32_t *xy, const erd_allocator *a,
                                erdp_wedges *w);

void erdp_wedges_free(erdp_wedges *w, const erd_allocator *a);

#endif
