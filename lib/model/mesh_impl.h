/* Private layout of erd_mesh, shared by the model module's files.
 *
 * Everything the pixel loops need is extracted once from the CDT into flat
 * arrays: per face its three vertex ids (face_v) and the wedge each corner
 * sees (face_w). On a 1-D domain the "faces" are the segments between
 * consecutive vertices along the line (corner 2 repeats corner 1 and has
 * weight 0), so every consumer runs the same face/span loops. */
#ifndef ERDP_MODEL_MESH_IMPL_H
#define ERDP_MODEL_MESH_IMPL_H

#include "model/density_grid.h"
#include "util/util.h"

struct erd_mesh {
    erd_allocator alloc;
    erd_cdt *cdt;          /* owned; NULL for meshes built from raw triangles */
    uint32_t width, height, bits, maxval;
    int one_d;             /* 1: width == 1 or height == 1 */

    uint32_t nverts;
    int32_t *vxy;          /* 2*nverts */

    uint32_t ntris;        /* CDT triangles (0 when one_d) */
    uint32_t *tri_v;       /* 3*ntris vertex ids */
    uint8_t *tri_cons;     /* ntris masks, bit i: edge v[i]->v[i+1] constrained */
    uint32_t ncons;        /* constrained edges, each once */

    /* Faces for the pixel loops: the triangles, or the 1-D segments. */
    uint32_t nfaces;
    uint32_t *face_v;      /* 3*nfaces */
    uint32_t *face_w;      /* 3*nfaces global wedge ids */
    /* 1-D only: pixel index range [t0, t1) owned by each segment face and the
     * line positions of its corners (face_t[2f], face_t[2f+1]). */
    int32_t *face_t;

    uint32_t nwedges;
    uint32_t *vert_wfirst; /* nverts+1: wedges of v are [vert_wfirst[v], vert_wfirst[v+1]) */
    uint32_t *wedge_vert;  /* nwedges */
    /* Bounding edges of each wedge: the other endpoints of the boundary edge
     * it begins at and of the one it ends at (CCW); ERD_NONE for a wedge that
     * has no boundary (a lone wedge of an interior vertex). */
    uint32_t *wedge_from, *wedge_to;
    uint32_t nmulti;       /* vertices with >= 2 wedges */

    uint32_t channels;     /* value channels, 1..4 (mesh.h) */
    uint16_t *values;      /* channels * nwedges: channel c at values + c * nwedges */

    /* Span cache (span.h), built lazily by the fits: runs of face f are
     * spans[span_first[f] .. span_first[f+1]). NULL when absent. */
    uint32_t *span_first;
    uint64_t *spans;
    /* The grid whose dither made the free vertices (grid.level NULL: none),
     * from the generator or a decoded file: erd_encode stores it instead of
     * an occupancy map. */
    erdp_grid grid;
    char last_error[200];
};

/* Build a mesh from raw triangles (no CDT): vertices xy[2*nverts], triangles
 * tri_v[3*ntris] (orient > 0) with constrained masks tri_cons (NULL: none).
 * Neighbours tri_nbr[3*ntris] (NULL: found by matching edges). Used by erd_mesh_create* after
 * extraction from the CDT, and directly by tests with hand-built fans.
 * `cdt` (may be NULL) is adopted on success. When width or height is 1,
 * ntris must be 0 and the vertices lie on the line. */
erd_status erdp_mesh_build(uint32_t width, uint32_t height, uint32_t bits,
                           uint32_t nverts, const int32_t *xy, uint32_t ntris,
                           const uint32_t *tri_v, const uint32_t *tri_nbr,
                           const uint8_t *tri_cons, erd_cdt *cdt,
                           const erd_allocator *alloc, erd_mesh **out, erd_error *err);

/* erd_mesh_create for n distinct points xy[2i], xy[2i+1] given in strictly
 * increasing raster order (corners among them or not), built by the
 * sorted construction (erdp_cdt_build_sorted) instead of insertion: the
 * same mesh, vertex ids included (corners 0..3, then the others in the
 * given order), with other triangle ids. Segments as in erd_mesh_desc. */
erd_status erdp_mesh_create_sorted(uint32_t width, uint32_t height, uint32_t bits, uint32_t n,
                                   const int32_t *xy, uint32_t nsegments, const uint32_t *segments,
                                   const erd_allocator *alloc, erd_mesh **out, erd_error *err);

/* The wedge of every triangle corner, face_w[3t + corner] (3 * triangle
 * count entries, NULL when the mesh has no triangles): the codec's predictor
 * reads whole stars through it instead of one erd_mesh_corner_wedge call per
 * corner. */
const uint32_t *erdp_mesh_corner_wedges(const erd_mesh *m);

/* Copy `g` into the mesh (its own allocator), replacing any grid it had.
 * ERD_OK or ERD_E_NOMEM (the mesh then has none). */
erd_status erdp_mesh_set_grid(erd_mesh *m, const erdp_grid *g);
/* The mesh's grid, or NULL. */
const erdp_grid *erdp_mesh_grid(const erd_mesh *m);

/* Check that `image` matches the mesh's lattice and channel count. */
int erdp_mesh_image_ok(const erd_mesh *m, const erd_image *image);
/* Check that `image` is one plane of the mesh's lattice (1 channel). */
int erdp_mesh_plane_ok(const erd_mesh *m, const erd_image *image);
/* The values of channel c (c < m->channels). */
static inline uint16_t *erdp_mesh_plane(const erd_mesh *m, uint32_t c)
{
    return m->values + (size_t)c * m->nwedges;
}

/* Set the last-error message; returns st. Only calls that take a non-const
 * mesh report this way: a const mesh may be shared between threads. */
erd_status erdp_mesh_fail(erd_mesh *m, erd_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
