/*
 * The incremental model that greedy insertion (greedy.c) and thinning
 * (thin.c) share: a CDT followed through its public API, and per triangle
 * the least-squares moments of its pixels and the value of each corner's
 * wedge, kept up to date after every change at the cost of the changed
 * triangles only.
 *
 * Per triangle slot (CDT triangle id) it keeps the corners and constrained
 * mask as last seen (tv, tc: so the triangles an operation changed can be
 * told from the others), the moments of the pixels the triangle owns
 * (formats/raster.md ownership; the moments of lib/model/fit_moments.c:
 * SE(z) = z'Mz - 2r'z + s) and one value per corner (cv). All corners of a
 * wedge (a vertex's fan between two boundary edges, formats/raster.md 2)
 * hold the same value.
 *
 * Colour (a geometry plane with a colour source, and greedy_colour): the
 * model keeps one value per corner and channel of the source's Y, Co, Cg
 * (and alpha) planes, and a triangle's error is the sum of the channels'
 * errors weighted by what they cost in R, G, B (formats/raster.md 6), so
 * points go where the colour is worst approximated, not luma alone. The
 * moments' matrix part is the geometry's and shared; each channel has its
 * own linear and constant terms.
 *
 * After a change the caller lists the changed triangles in `chg` and calls
 * erdp_gstate_commit: their records and moments are renewed (one pass over
 * their pixels), each corner of theirs takes the value its wedge has in an
 * unchanged triangle, a wedge with none (a new vertex) starts at its pixel's
 * value and is solved by least squares over its faces with the other
 * corners fixed, and `sweeps` Gauss-Seidel sweeps then re-solve every wedge
 * of every vertex of the changed triangles. The faces whose corners moved
 * get their error again from their moments, in O(1).
 */
#ifndef ERDP_GENERATE_GSTATE_H
#define ERDP_GENERATE_GSTATE_H

#include "generate/iheap.h"
#include "util/util.h"

#define ERDP_GS_NONE UINT32_MAX

typedef struct erdp_gstate {
    const erd_allocator *a;
    const uint16_t *img;   /* channel 0's samples */
    uint32_t w, h, maxv;
    /* channels: nch planes imgs[c] (a colour source's are the geometry
     * plane's colour_planes), the weight of each one's squared error, and
     * the moments per slot */
    uint32_t nch, ms;
    const uint16_t *imgs[4];
    double wch[4];
    erd_cdt *cdt;
    /* per vertex id, room for nmax */
    uint32_t nmax;
    int32_t *vx, *vy;
    uint32_t *vmark;
    uint8_t *vnew;
    uint32_t epoch;
    /* per triangle slot */
    uint32_t tcap;
    uint32_t *tv;    /* 3 per slot: corners as last seen, ERDP_GS_NONE: none */
    uint8_t *tc;     /* constrained mask as last seen */
    double *mo;      /* ms per slot: M00 M01 M02 M11 M12 M22, then r0 r1 r2 s per channel */
    double *cv;      /* 3 nch per slot: the value of each corner's wedge, channel by
                        channel: corner (half-edge) he, channel c at he * nch + c */
    uint32_t *tmark; /* epoch marks */
    /* per pixel: a vertex sits there */
    uint8_t *occ;
    /* faces by squared error (track_faces 1) or pixel count (2), largest
     * first, updated by commit (0: not) */
    erdp_iheap faces;
    int track_faces;
    /* scratch: one star, the changed triangles, the dirty ones, the
     * vertices touched and their stars (sbuf: half-edge, wedge pairs from
     * soff[i]) */
    uint32_t *star, *swid, starcap;
    erdp_vec chg, dirty, verts, sbuf, soff;
} erdp_gstate;

/* The state of the two-triangle CDT of `image`'s lattice (width and height
 * >= 2), with room for nmax vertices; colour: the channels of its colour
 * source, if it has one whose channels differ (else image alone). */
erd_status erdp_gstate_init(erdp_gstate *g, const erd_image *image, int colour, uint32_t nmax,
                            const erd_allocator *a);
void erdp_gstate_free(erdp_gstate *g);

/* Room for nt triangle slots (new slots have no record). */
erd_status erdp_gstate_slots(erdp_gstate *g, uint32_t nt);

/* g->vx, vy of a vertex id the CDT just gave out. */
static inline void erdp_gstate_vertex(erdp_gstate *g, uint32_t v, int32_t x, int32_t y)
{
    g->vx[v] = x;
    g->vy[v] = y;
}

/* The star of u into g->star (counter-clockwise half-edges 3t + i, from the
 * hull edge leaving u on the border) and each entry's wedge into g->swid:
 * *k entries, *nw wedges. The records of its triangles must be current. */
erd_status erdp_gstate_star(erdp_gstate *g, uint32_t u, uint32_t *k, uint32_t *nw);

/* Bring the state up to date after the triangles in g->chg changed (see
 * the file comment); g->verts receives the vertices of those triangles. */
erd_status erdp_gstate_commit(erdp_gstate *g, uint32_t sweeps);

/* Squared error of triangle t with its corner values, from its moments. */
double erdp_gstate_tri_se(const erdp_gstate *g, uint32_t t);

/* The number of pixels triangle t owns, from its moments. */
double erdp_gstate_tri_pixels(const erdp_gstate *g, uint32_t t);

/* Add t to g->chg unless it is there already (this epoch's tmark). */
erd_status erdp_gstate_mark_changed(erdp_gstate *g, uint32_t t);

/* Append the triangles among those of the stars of vertices[0..n) whose
 * corners or flags differ from their records to g->chg (and t's marked);
 * call g->epoch++ before the first. */
erd_status erdp_gstate_find_changed(erdp_gstate *g, const uint32_t *vertices, uint32_t n);

/* Gauss-Seidel sweeps over every wedge of every vertex (tests: enough of
 * them reach the joint least-squares values). */
erd_status erdp_gstate_sweep_all(erdp_gstate *g, uint32_t sweeps);

/* Triangles whose record differs from the CDT (tests: always 0). */
uint32_t erdp_gstate_stale(const erdp_gstate *g);

#endif
