/*
 * Edge polylines: the edge stage of mesh generation (docs/algorithms.md 2).
 *
 * image -> Gaussian smoothing -> gradient -> non-maximum suppression ->
 * hysteresis -> thinning -> chains (endpoints, junctions, loops) -> pruning ->
 * side placement -> Douglas-Peucker polylines -> a valid planar straight-line
 * graph within a vertex budget.
 *
 * Private to liberd (encoder side). Doubles are used throughout; results are
 * deterministic for a given build (-ffp-contract=off).
 */
#ifndef ERDP_ANALYSIS_POLYLINES_H
#define ERDP_ANALYSIS_POLYLINES_H

#include <stdint.h>

#include "erd.h"

/* Where a polyline sits relative to the two sides of an edge.
 *
 * The edge detector marks the pixel of maximal gradient, which sits on the
 * transition; the true edge lies between two pixels. A pixel lying exactly on
 * a constrained segment (or at a vertex) is owned by one face only, the one
 * that contains p + eps*(sx, eps*sy) (formats/raster.md 3): for interior
 * pixels, the face on the +x side of any non-horizontal segment and the +y
 * side of a horizontal one.
 *   CENTRE       polylines through the NMS pixels (the default). About half
 *                of the on-edge pixels are scored against the other side.
 *   OWNER        Douglas-Peucker on the chains as traced, then every vertex
 *                (and every pixel a repair re-inserts) moved to the pixel just
 *                on the owning side of the sub-pixel edge, so the on-edge
 *                pixel's own value belongs to the face that owns it.
 *   OPPOSITE     as OWNER but always to the wrong side (control experiment).
 *   OWNER_CHAIN  every chain pixel moved before Douglas-Peucker (follows the
 *                owning side more closely; the per-pixel moves jitter, so it
 *                spends about 25-40 % more vertices when unbudgeted).
 * CENTRE measured best on meshes, OWNER and OWNER_CHAIN 0.2-0.8 dB lower
 * (docs/tuning.md 2.5). */
typedef enum erdp_edge_side {
    ERDP_SIDE_CENTRE = 0,
    ERDP_SIDE_OWNER = 1,
    ERDP_SIDE_OPPOSITE = 2,
    ERDP_SIDE_OWNER_CHAIN = 3
} erdp_edge_side;

typedef struct erdp_edge_params {
    uint32_t bits;          /* sample depth the thresholds below are expressed in;
                               images of another depth get them rescaled by
                               (2^img_bits - 1) / (2^bits - 1) */
    double sigma;           /* Gaussian smoothing sigma in pixels; default 1.5
                               (0 disables smoothing; docs/tuning.md 2.2) */
    double high;            /* hysteresis high threshold as a step height in
                               sample units; default ERDP_EDGE_HIGH_DEFAULT *
                               (2^bits - 1), about 15 levels at 8 bits */
    double low_ratio;       /* low threshold = low_ratio * high; default 0.4 */
    uint32_t min_chain;     /* prune chains with a free end (or isolated
                               chains and loops) of fewer pixels; default 10 */
    double dp_eps;          /* Douglas-Peucker tolerance in pixels; default 1.0 */
    double dp_eps_max;      /* largest tolerance the budget rule may use;
                               default 1.0 = dp_eps, i.e. no growth (see
                               below) */
    double dp_eps_growth;   /* budget rule growth factor of the tolerance; 1.5 */
    double budget_fraction; /* the polyline vertices may take at most this
                               fraction of the target mesh size (see
                               erdp_pslg_budget); default 0.8. Over budget,
                               the tolerance grows by dp_eps_growth up to
                               dp_eps_max and is then bisected (5 steps) to
                               use the budget; if dp_eps_max is still over,
                               whole chains go, weakest (length x mean
                               gradient) first: dropping the weakest chains
                               measured better than coarser polylines
                               (docs/algorithms.md 2.9, docs/tuning.md 2.3) */
    erdp_edge_side side;    /* polyline placement; default ERDP_SIDE_CENTRE */
    int colour;             /* 1: the gradient of a geometry plane's colour
                               source (Di Zenzo); default 0 */
} erdp_edge_params;

/* Default high threshold as a fraction of the peak 2^bits - 1: about 15
 * levels at 8 bits, low enough for soft edges (docs/tuning.md 2.1). */
#define ERDP_EDGE_HIGH_DEFAULT 0.06

/* Defaults for images of `bits` bits per sample (1..16; out-of-range values
 * are clamped). */
void erdp_edge_params_default(erdp_edge_params *p, uint32_t bits);

/* A planar straight-line graph on the lattice. */
typedef struct erdp_pslg {
    uint32_t npoints; int32_t *xy;    /* 2*npoints lattice coordinates, distinct */
    uint32_t nsegs;   uint32_t *segs; /* 2*nsegs indices into the points */
} erdp_pslg;

/* No limit on the number of PSLG points. */
#define ERDP_PSLG_UNLIMITED UINT32_MAX

/* Diagnostics of one extraction (all counts after the named step). */
typedef struct erdp_edge_stats {
    uint32_t nms_pixels;      /* pixels above the low threshold kept by NMS */
    uint32_t edge_pixels;     /* after hysteresis */
    uint32_t thin_pixels;     /* after thinning */
    uint32_t bridged;         /* one-pixel gaps closed */
    uint32_t chains;          /* traced chains, loops included */
    uint32_t kept_chains;     /* after pruning */
    uint32_t points_unbudgeted; /* PSLG points at dp_eps, before any budget step */
    uint32_t refinements;     /* vertices re-inserted to remove crossings */
    uint32_t dropped_segments;/* segments dropped as unresolvable crossings/overlaps */
    uint32_t dropped_chains;  /* chains dropped by the budget rule */
    double eps_used;          /* final Douglas-Peucker tolerance */
} erdp_edge_stats;

/* The max_points value for a target mesh size of n points: the polyline
 * vertices may use floor(budget_fraction * n) points minus the 4 image
 * corners, which the mesh adds anyway (docs/algorithms.md 2.9); 0 when that is
 * not positive. */
uint32_t erdp_pslg_budget(const erdp_edge_params *p, uint32_t n);

/* Edge detection -> chains -> Douglas-Peucker polylines -> a valid PSLG (no
 * proper crossings, no collinear overlaps, no zero-length or duplicate
 * segments, points distinct and inside the image, every point used by a
 * segment) with at most max_points points (ERDP_PSLG_UNLIMITED: no limit).
 * The image must have one channel; images of width or height 1 give an empty
 * PSLG (a 1-D model has no constrained edges). `a` may be NULL (malloc).
 * Deterministic. On success *out owns its arrays (free with erdp_pslg_free
 * and the same allocator); on failure *out is left empty.
 * Returns ERD_OK, ERD_E_INVALID_ARG (NULL or out-of-range parameters),
 * ERD_E_UNSUPPORTED (more than one channel), ERD_E_LIMIT or ERD_E_NOMEM. */
erd_status erdp_extract_pslg(const erd_image *img, const erdp_edge_params *p,
                             uint32_t max_points, const erd_allocator *a,
                             erdp_pslg *out);

/* As erdp_extract_pslg, also filling *stats when it is not NULL. */
erd_status erdp_extract_pslg_ex(const erd_image *img, const erdp_edge_params *p,
                                uint32_t max_points, const erd_allocator *a,
                                erdp_pslg *out, erdp_edge_stats *stats);

/* As erdp_extract_pslg into *out, and a second PSLG of the same chains
 * with at most max_points2 points into *out2 (the edge stage runs once; a
 * limit of 0 leaves its PSLG empty). On failure both are left empty. */
erd_status erdp_extract_pslg_pair(const erd_image *img, const erdp_edge_params *p,
                                  uint32_t max_points, uint32_t max_points2,
                                  const erd_allocator *a, erdp_pslg *out, erdp_pslg *out2);

/* Release the arrays of g (allocated with `a`, may be NULL) and empty it. */
void erdp_pslg_free(erdp_pslg *g, const erd_allocator *a);

/* Exact validity check of a PSLG inside a width x height image: points in
 * range and distinct, segment indices in range, no zero-length or duplicate
 * segments, no proper crossings and no collinear overlaps (brute force,
 * O(nsegs^2) - for tests and debugging). Returns ERD_OK or ERD_E_CROSSING /
 * ERD_E_INVALID_ARG, with a reason in msg (may be NULL). */
erd_status erdp_pslg_check(const erdp_pslg *g, uint32_t width, uint32_t height,
                           char *msg, size_t msg_cap);

#endif
