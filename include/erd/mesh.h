/*
 * liberd — the ERD mesh model: a canonical CDT of lattice points, the wedges
 * of every vertex, one integer value per wedge, and the bit-exact rasteriser.
 *
 * Normative definitions (wedges and their canonical numbering, pixel
 * ownership, exact value and rounding) are in formats/raster.md; every
 * function here that evaluates the model follows them, so any conforming
 * decoder reproduces erd_mesh_render() bit for bit.
 *
 * Wedges: the faces around a vertex split at its boundary edges (constrained
 * edges and hull edges). Interior vertex with c constrained edges: 1 wedge if
 * c <= 1, else c. Hull vertex with c interior constrained edges: c + 1. The
 * wedges of vertex v are numbered 0.. CCW (the positive-orient sense) from the
 * one that begins at v's boundary edge of smallest angle from +x in [0, 2pi).
 * Global wedge ids are ordered by vertex id, then that number, so vertex v
 * owns the contiguous ids first..first+count-1.
 *
 * Degenerate domains (width == 1 or height == 1) are 1-D: the CDT has no
 * triangles, every vertex has exactly one wedge, and the model interpolates
 * linearly between consecutive vertices along the line, rounded the same
 * way. Constraints are rejected there (ERD_E_UNSUPPORTED).
 *
 * Channels: a mesh has 1 to 4 value channels on the one triangulation, so
 * the geometry serves every channel. Their meaning follows the channel count,
 * as for erd_image: 1 grey; 2 grey and alpha; 3 Y, Co, Cg, rendered as RGB;
 * 4 Y, Co, Cg and alpha, rendered as RGBA. Each channel is a grey model of
 * its own (the same wedges, values 0..2^bits - 1); a colour mesh renders
 * its Y, Co and Cg planes and turns every pixel into R, G, B with the
 * integer inverse of formats/raster.md ("Channels"). Alpha is not
 * premultiplied. The values of channel c are one contiguous plane of K
 * wedge values (erd_mesh_channel_values()); the calls that speak of "the
 * wedge values" without a channel mean channel 0 (grey or Y).
 *
 * A mesh is one value-type object: its topology is fixed at creation; its
 * wedge values change through erd_mesh_set_wedge_values(),
 * erd_mesh_set_channel_values(), erd_mesh_set_channels() and erd_mesh_fit().
 */
#ifndef ERD_MESH_H
#define ERD_MESH_H

#include "cdt.h"
#include "common.h"
#include "image.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct erd_mesh erd_mesh;

/* ------------------------------------------------------------ creation */

/**
 * What erd_mesh_create() builds a mesh from. Initialise with
 * erd_mesh_desc_init() (which sets `size`), then fill in the lattice and the
 * arrays; the arrays are read during the call only.
 */
typedef struct erd_mesh_desc {
    size_t size;              /**< sizeof(erd_mesh_desc), set by init */
    uint32_t width, height;   /**< lattice size, 1..65535 each */
    uint32_t bits;            /**< bits per sample of the modelled image, 1..16; init: 8 */
    /** Points: xy holds 2*npoints coordinates (x, y) inside the lattice
     *  (NULL allowed when npoints is 0). The four corners are added
     *  automatically; duplicate points are fine and merge. */
    uint32_t npoints;
    const int32_t *xy;
    /** Constrained segments: 2*nsegments indices into the points. */
    uint32_t nsegments;
    const uint32_t *segments;
    /** Wedge values, or NULL for every channel's neutral value (see
     *  erd_mesh_set_channels): when set, nvalues must equal the mesh's wedge
     *  count K and `values` hold channels * K values, channel by channel
     *  (channel c at values + c * K), each <= 2^bits - 1 (what a decoder
     *  does after reading points, constraints and values). */
    uint32_t nvalues;
    const uint16_t *values;
    /** Value channels, 1..4 (see the top of this header); init: 1. */
    uint32_t channels;
} erd_mesh_desc;

/** Fill `d` with an empty description (size set, bits 8, 1 channel, no
 *  points or values). NULL is a no-op. */
ERD_API void erd_mesh_desc_init(erd_mesh_desc *d);

/**
 * Build the canonical CDT of the described points and segments, derive the
 * wedges, and set the wedge values (or 0).
 * @param desc the description (its size must be set by erd_mesh_desc_init)
 * @param alloc optional allocator (NULL: malloc), used for the mesh and CDT
 * @param out receives the new mesh; untouched on error
 * @param err optional detail report
 * @return ERD_OK; ERD_E_INVALID_ARG (bad size, index, zero-length segment,
 *         wrong value count or a value out of range: the message says
 *         which); ERD_E_OUT_OF_DOMAIN (a point outside the lattice);
 *         ERD_E_CROSSING (two segments properly cross); ERD_E_UNSUPPORTED
 *         (segments on a 1-D domain); ERD_E_NOMEM.
 */
ERD_API erd_status erd_mesh_create(const erd_mesh_desc *desc, const erd_allocator *alloc,
                                   erd_mesh **out, erd_error *err);

/**
 * Take ownership of a finished triangulation: derive the wedges (values 0).
 * On success the mesh owns `cdt` (erd_mesh_destroy frees it); on error the
 * caller keeps it. `alloc` serves the mesh's own arrays (NULL: malloc).
 * ERD_OK, ERD_E_INVALID_ARG, ERD_E_NOMEM.
 */
ERD_API erd_status erd_mesh_adopt_cdt(erd_cdt *cdt, uint32_t bits,
                                      const erd_allocator *alloc, erd_mesh **out,
                                      erd_error *err);

/** Deep copy (triangulation, wedges and values). ERD_OK, ERD_E_INVALID_ARG,
 *  ERD_E_NOMEM. */
ERD_API erd_status erd_mesh_clone(const erd_mesh *mesh, erd_mesh **out);

/** Free a mesh and the CDT it owns. NULL is a no-op. */
ERD_API void erd_mesh_destroy(erd_mesh *mesh);

/** Detail message of the last failed call that took this mesh as non-const
 * (creation aside: erd_mesh_set_wedge_values, erd_mesh_fit) ("" if none).
 * Calls that take a const mesh never write it, so threads may share a const
 * mesh for reading, rendering and encoding. */
ERD_API const char *erd_mesh_last_error(const erd_mesh *mesh);

/* ----------------------------------------------------------- accessors */

/** The triangulation (owned by the mesh; valid until it is destroyed). */
ERD_API const erd_cdt *erd_mesh_cdt(const erd_mesh *mesh);
ERD_API uint32_t erd_mesh_width(const erd_mesh *mesh);  /**< 0 if NULL */
ERD_API uint32_t erd_mesh_height(const erd_mesh *mesh); /**< 0 if NULL */
ERD_API uint32_t erd_mesh_bits(const erd_mesh *mesh);   /**< 0 if NULL */
/** Number of vertices (the CDT's, corners included). 0 if NULL. */
ERD_API uint32_t erd_mesh_vertex_count(const erd_mesh *mesh);
/** Number of triangles (0 on a 1-D domain). 0 if NULL. */
ERD_API uint32_t erd_mesh_triangle_count(const erd_mesh *mesh);
/** Number of constrained edges. 0 if NULL. */
ERD_API uint32_t erd_mesh_constrained_edge_count(const erd_mesh *mesh);
/** Total number of wedges K (the length of the wedge-value array). */
ERD_API uint32_t erd_mesh_wedge_count(const erd_mesh *mesh);
/** Number of vertices with two or more wedges. */
ERD_API uint32_t erd_mesh_multi_wedge_vertex_count(const erd_mesh *mesh);

/** Coordinates of vertex v. ERD_OK or ERD_E_INVALID_ARG. */
ERD_API erd_status erd_mesh_vertex(const erd_mesh *mesh, uint32_t v, int32_t *x,
                                   int32_t *y);

/** Vertex ids of triangle t (orient > 0, same ids as the CDT) and the
 *  constrained-edge mask (bit i: edge v[i] -> v[(i+1)%3]). Either output may
 *  be NULL. ERD_OK or ERD_E_INVALID_ARG. */
ERD_API erd_status erd_mesh_triangle(const erd_mesh *mesh, uint32_t t, uint32_t v[3],
                                     uint8_t *constrained);

/**
 * Wedges of vertex v: global ids *first .. *first + *count - 1, numbered CCW
 * per formats/raster.md. Either output may be NULL. ERD_OK or
 * ERD_E_INVALID_ARG.
 */
ERD_API erd_status erd_mesh_vertex_wedges(const erd_mesh *mesh, uint32_t v,
                                          uint32_t *first, uint32_t *count);

/** The vertex that wedge k belongs to. ERD_OK or ERD_E_INVALID_ARG. */
ERD_API erd_status erd_mesh_wedge_vertex(const erd_mesh *mesh, uint32_t wedge,
                                         uint32_t *vertex);

/** Global wedge id seen by corner `corner` (0..2) of triangle t.
 *  ERD_OK or ERD_E_INVALID_ARG (also on a 1-D domain: no triangles). */
ERD_API erd_status erd_mesh_corner_wedge(const erd_mesh *mesh, uint32_t triangle,
                                         uint32_t corner, uint32_t *wedge);

/** Copy the K wedge values of channel 0 into values[0..K).
 *  ERD_E_BUFFER_TOO_SMALL when cap < K (nothing written). */
ERD_API erd_status erd_mesh_get_wedge_values(const erd_mesh *mesh, uint16_t *values,
                                             uint32_t cap);

/** Read-only view of the K wedge values of channel 0 (valid until the next
 *  mutating call). */
ERD_API const uint16_t *erd_mesh_wedge_values(const erd_mesh *mesh);

/** Replace the wedge values of channel 0. count must equal K and every
 *  value be <= 2^bits - 1; otherwise ERD_E_INVALID_ARG and nothing changes. */
ERD_API erd_status erd_mesh_set_wedge_values(erd_mesh *mesh, const uint16_t *values,
                                             uint32_t count);

/** Number of value channels, 1..4 (0 if NULL). */
ERD_API uint32_t erd_mesh_channels(const erd_mesh *mesh);

/** Read-only view of the K wedge values of channel `channel` (NULL when the
 *  mesh has no such channel; valid until the next mutating call). */
ERD_API const uint16_t *erd_mesh_channel_values(const erd_mesh *mesh, uint32_t channel);

/** Replace the wedge values of one channel, as erd_mesh_set_wedge_values().
 *  ERD_E_INVALID_ARG (no such channel, wrong count, a value out of range:
 *  nothing changes). */
ERD_API erd_status erd_mesh_set_channel_values(erd_mesh *mesh, uint32_t channel,
                                               const uint16_t *values, uint32_t count);

/**
 * Change the number of value channels to `channels` (1..4). The channels
 * both counts have keep their values; a new channel starts at its neutral
 * value: 2^(bits-1) for Co and Cg (no colour), 2^bits - 1 for alpha
 * (opaque), 0 for the others. So 1 -> 3 turns a grey mesh into the colour
 * mesh that renders the same grey in R, G and B, and 3 -> 1 keeps luma
 * alone. ERD_E_INVALID_ARG, ERD_E_NOMEM (nothing changes).
 */
ERD_API erd_status erd_mesh_set_channels(erd_mesh *mesh, uint32_t channels);

/* ------------------------------------------------------ wedge values */

/** How erd_mesh_fit() chooses the wedge values (docs/algorithms.md 8). */
typedef enum erd_wedge_method {
    /** ERDED (Tu & Adams): phi(v) at single-wedge vertices; at multi-wedge
     *  vertices phi at the largest-MMSODD lattice point on the wedge's
     *  bisector ray at distance 1..1.5. */
    ERD_WEDGES_LINE_SEARCH = 1,
    /** Mostafavian & Adams: per-face least squares of the multi-wedge corners
     *  over the pixels each face owns (other corners fixed at phi(v)),
     *  averaged per wedge, rounded. */
    ERD_WEDGES_FACE_LS = 2,
    /** liberd: all (or only the multi-wedge) wedge values solved jointly for
     *  the least total squared error, rounded, then refined on integers
     *  without ever increasing the exact error. The default. */
    ERD_WEDGES_JOINT_LS = 3
} erd_wedge_method;

/** Options of erd_mesh_fit(). Initialise with erd_fit_options_init(). */
typedef struct erd_fit_options {
    size_t size;                  /**< sizeof(erd_fit_options), set by init */
    erd_wedge_method method;      /**< default ERD_WEDGES_JOINT_LS */
    /** JOINT_LS: 1 = every wedge is free (default); 0 = only the wedges of
     *  multi-wedge vertices, the others fixed at phi(v) (paper-compatible). */
    int all_free;
    /** JOINT_LS: integer coordinate-descent refinement after rounding,
     *  accepted only if the exact squared error does not rise (default 1). */
    int refine;
    uint32_t refine_sweeps;       /**< default 3 */
    uint32_t cg_max_iterations;   /**< default 500 */
    double cg_tolerance;          /**< relative residual, default 1e-10 */
    /** FACE_LS: weight each face's corner value by its pixel count when
     *  averaging (default 0: plain mean, as the paper). */
    int weighted_mean;
    /** Treat hull vertices with exactly one constrained edge as single-valued
     *  (fixed at phi(v)) in LINE_SEARCH, FACE_LS and JOINT_LS with
     *  all_free = 0, as the paper's wording says (default 0). */
    int paper_literal_wedge_rule;
    /** Optional MMSODD map (width*height floats, row-major, sample units).
     *  LINE_SEARCH uses it, or computes one when NULL (5-tap binomial, smooth
     *  first, zero extension). FACE_LS (and JOINT_LS's prior) fall back to
     *  the line-search value for a multi-wedge wedge no face could fit only
     *  when a map is given here, else to phi(v). Not copied. */
    const float *mmsodd;
    /** Values on the grid of the .erd quantiser (erd_encode_options'
     *  value_step): every stored value is min(q * value_step, 2^bits - 1)
     *  for an integer q >= 0, so encoding with the same step is exact.
     *  JOINT_LS rounds to the nearest grid value and refines on the grid.
     *  1 (default): every integer; at most 2^bits. */
    uint32_t value_step;
    /** The grid step of the chroma channels (Co, Cg) of a colour mesh; 0
     *  (default): value_step. Luma and alpha use value_step. */
    uint32_t chroma_value_step;
    /** Threads for the pixel loops of FACE_LS and JOINT_LS (every face's
     *  moments, the exact error of every face): 1 (default), 0 for every
     *  core, at most 64 used. The values are the same for every count. */
    uint32_t threads;
} erd_fit_options;

/** Fill `o` with the defaults above. */
ERD_API void erd_fit_options_init(erd_fit_options *o);

/** What erd_mesh_fit_report() measured. */
typedef struct erd_fit_report {
    size_t size;             /**< sizeof(erd_fit_report), set by init */
    /** Squared error of the real-valued solution before rounding, from the
     *  per-face quadratic model (FACE_LS: the unrounded wedge means; JOINT_LS:
     *  the CG solution); -1 for LINE_SEARCH. */
    double se_unrounded;
    uint64_t se_rounded;     /**< exact SE right after rounding */
    uint64_t se_final;       /**< exact SE of the stored values */
    uint32_t iterations;     /**< CG iterations (JOINT_LS), else 0 */
    uint32_t empty_wedges;   /**< wedges whose faces own no pixel */
    uint32_t refined;        /**< wedges changed by the integer refinement */
} erd_fit_report;

/** Zero `r` and set its size. */
ERD_API void erd_fit_report_init(erd_fit_report *r);

/**
 * Compute and store every wedge value for `image` (same width, height,
 * channel count and bit depth as the mesh). A colour image (RGB, RGBA) is
 * taken to Y, Co, Cg first (formats/raster.md, "Channels", the forward
 * transform), and every channel is fitted on its own plane: the
 * least-squares problem has one matrix for all channels, so the real
 * solution is the same as fitting R, G and B and transforming it. The
 * report sums the channels' squared errors (each in its own plane) and
 * their counts. @param o options, NULL for defaults. On error the wedge
 * values are unchanged. ERD_OK, ERD_E_INVALID_ARG, ERD_E_NOMEM.
 */
ERD_API erd_status erd_mesh_fit(erd_mesh *mesh, const erd_image *image,
                                const erd_fit_options *o);

/** erd_mesh_fit() that also fills `report` (may be NULL; otherwise set up by
 *  erd_fit_report_init(), else ERD_E_INVALID_ARG). */
ERD_API erd_status erd_mesh_fit_report(erd_mesh *mesh, const erd_image *image,
                                       const erd_fit_options *o,
                                       erd_fit_report *report);

/* --------------------------------------------------------- rendering */

/**
 * Rasterise the model bit-exactly (formats/raster.md): a new width x height
 * image of the mesh's bit depth and channel count (grey, grey+alpha, RGB
 * or RGBA), allocated with the mesh's allocator. ERD_OK,
 * ERD_E_INVALID_ARG, ERD_E_NOMEM.
 */
ERD_API erd_status erd_mesh_render(const erd_mesh *mesh, erd_image **out);

/** Rasterise into an existing image of the mesh's width, height, bit
 *  depth and channel count (else ERD_E_INVALID_ARG). Every sample is
 *  written. */
ERD_API erd_status erd_mesh_render_into(const erd_mesh *mesh, erd_image *dst);

/** How erd_mesh_render_with() draws. */
typedef struct erd_render_options {
    size_t size;      /**< sizeof(erd_render_options), set by init */
    /** Threads that draw the faces: 1 (default), 0 for every core, at most
     *  64 used. Every pixel belongs to one face, so the image is the same
     *  for every count. */
    uint32_t threads;
} erd_render_options;

/** Fill `o` with the defaults above. */
ERD_API void erd_render_options_init(erd_render_options *o);

/** erd_mesh_render_into() with options (NULL: the defaults; otherwise set
 *  up by erd_render_options_init(), else ERD_E_INVALID_ARG). ERD_OK,
 *  ERD_E_INVALID_ARG, ERD_E_NOMEM. */
ERD_API erd_status erd_mesh_render_with(const erd_mesh *mesh, erd_image *dst,
                                        const erd_render_options *o);

/**
 * Rasterise the model at another resolution, bit-exactly
 * (formats/resample.md): a new width x height image of the mesh's bit
 * depth and channels (each channel resampled, then colour converted as by
 * erd_mesh_render()), allocated with the mesh's allocator. Output sample
 * (i, j) takes the model's value at the source position
 * ((i + 1/2) W / width - 1/2, (j + 1/2) H / height - 1/2) (pixel centres
 * aligned, as image scalers do), rounded to 1/65536 of a pixel and clamped
 * into the lattice; the face that owns that position, by the ownership rule
 * of formats/raster.md, gives the value, so constrained edges stay sharp at
 * any size. width == W and height == H give exactly erd_mesh_render().
 * @param width, height 1..ERD_MAX_DIMENSION each
 * @return ERD_OK, ERD_E_INVALID_ARG (NULL, a size out of range),
 *         ERD_E_LIMIT, ERD_E_NOMEM.
 */
ERD_API erd_status erd_mesh_render_scaled(const erd_mesh *mesh, uint32_t width,
                                          uint32_t height, erd_image **out);

/**
 * Rasterise the plain continuous model on the mesh's triangulation: one value
 * per vertex, linear on every face, no discontinuity at constrained edges;
 * same ownership and rounding. @param vertex_values vertex_count values
 * (each <= 2^bits - 1), or NULL for the value of each vertex's wedge 0.
 * (For the continuous Delaunay model of the points alone, create a mesh
 * without segments: every vertex then has one wedge.)
 */
ERD_API erd_status erd_mesh_render_continuous(const erd_mesh *mesh,
                                              const uint16_t *vertex_values,
                                              erd_image **out);

/* ----------------------------------------------------------- metrics */

/**
 * Exact squared error sum over every sample (render - image)^2, over all
 * channels (RGB after the colour conversion, alpha included); 1-channel
 * meshes without materialising the raster. image: the mesh's width, height
 * and channel count (any bit depth). ERD_OK, ERD_E_INVALID_ARG,
 * ERD_E_NOMEM (colour: the raster is made).
 */
ERD_API erd_status erd_mesh_squared_error(const erd_mesh *mesh, const erd_image *image,
                                          uint64_t *se);

/** PSNR in dB = 10 log10(peak^2 * W*H*channels / SE), peak = 2^bits - 1 of
 *  the mesh (for RGB the mean of the three channels' MSE, as the Kodak
 *  benchmarks; erd_image_compare() gives the per-channel figures);
 *  +infinity when SE == 0. ERD_OK, ERD_E_INVALID_ARG, ERD_E_NOMEM. */
ERD_API erd_status erd_mesh_psnr(const erd_mesh *mesh, const erd_image *image,
                                 double *psnr);

#ifdef __cplusplus
}
#endif

#endif /* ERD_MESH_H */
