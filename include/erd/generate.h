/*
 * liberd — mesh generation: from an image to a finished ERD mesh of a
 * target number of points.
 *
 * Pipeline (docs/algorithms.md): the four corners and the vertices and
 * segments of the edge polylines (modified Canny -> chains -> Douglas-Peucker
 * -> a valid planar straight-line graph within a vertex budget), then the
 * other points by one of two selections (the tuning option point_selection):
 *
 * - greedy insertion, the default of ERD_METHOD_JOINT: the strongest
 *   polylines first (greedy_edge_share of N), then points where the mesh's
 *   own least-squares approximation errs most, or pieces of further
 *   polylines beside them (greedy_edge_dist), with values and errors
 *   updated locally; (1 + greedy_oversample) N points, thinned back to N,
 *   the least significant first;
 * - error diffusion, the paper's pipeline and the default of the other
 *   methods: error diffusion on the MMSODD density for the remaining N - N0
 *   points (the count is exact), then one error-driven refinement
 *   (ed_refine_passes: a denser dither where the first mesh fits badly,
 *   oversampled and decimated back to N, kept only if its fit is better).
 *
 * The codec preset's point_selection 3 makes both, encodes them and keeps
 * the better per byte. No border row or column gets more than
 * max(8, 3 N / H) (W) vertices. Then the canonical constrained Delaunay
 * triangulation and the wedge values by the chosen method on that final
 * mesh. On the error-diffusion points the methods share every step but the
 * last, except ERD_METHOD_ED, which has no constraints at all.
 *
 * Deterministic: the same image and options give the same mesh, byte for
 * byte, for a given build.
 */
#ifndef ERD_GENERATE_H
#define ERD_GENERATE_H

#include "common.h"
#include "image.h"
#include "mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How the wedge values of the generated mesh are chosen. */
typedef enum erd_generate_method {
    /** liberd: joint least squares of all wedge values (the default). */
    ERD_METHOD_JOINT = 0,
    /** Mostafavian & Adams, "modified ERDED": per-face least squares of the
     *  multi-wedge corners, averaged per wedge, on the final mesh. */
    ERD_METHOD_PAPER = 1,
    /** Tu & Adams ERDED: line search for the values of multi-wedge vertices. */
    ERD_METHOD_ERDED = 2,
    /** Reference: error diffusion only, a continuous Delaunay mesh without
     *  constraints, vertex values phi(v). */
    ERD_METHOD_ED = 3
} erd_generate_method;

/** What the generator's tuning is chosen for. */
typedef enum erd_generate_preset {
    /** The best mesh for a number of vertices (erd_generate_options_init). */
    ERD_PRESET_MESH = 0,
    /** The best mesh for a number of bytes once encoded: values on the
     *  rate-distortion grid, free points a file stores as a coarse density
     *  grid, fewer polyline vertices, a stronger refinement
     *  (erd_generate_options_init_codec; what erd-encode uses). */
    ERD_PRESET_CODEC = 1
} erd_generate_preset;

/** One tuning override, as erd_generate_options_set() stores it (private:
 *  the key numbers are this library build's own). */
typedef struct erd_generate_tuning {
    uint32_t key;
    uint32_t reserved;
    double value;
} erd_generate_tuning;

/** Overrides an options struct holds at once (each tuning option once). */
#define ERD_GENERATE_MAX_TUNING 32

/**
 * Options of erd_generate(). Initialise with erd_generate_options_init() or
 * erd_generate_options_init_codec() (which set `size` and every default),
 * then change the fields you choose. Every other parameter of the pipeline
 * is a tuning option reached by name (erd_generate_options_set(), listed by
 * erd_generate_option_info()), so that new ones never change this struct.
 * The struct holds no pointer the library keeps: copy it freely; do not
 * store it in files (the tuning keys are private to a library build).
 */
typedef struct erd_generate_options {
    size_t size;          /**< sizeof(erd_generate_options), set by init */
    /** Target mesh size N (vertices, corners included). 0 (default): use
     *  `density`. Must lie in [distinct corners, W*H]. */
    uint32_t points;
    /** Sampling density in (0, 1], used when points == 0: N = round(density
     *  * W * H), raised to the number of distinct corners (so any positive
     *  density works on tiny images). Default 0.02. */
    double density;
    erd_generate_method method;    /**< default ERD_METHOD_JOINT */
    /** The defaults of the tuning options (init: ERD_PRESET_MESH,
     *  init_codec: ERD_PRESET_CODEC); an override set by name wins. */
    erd_generate_preset preset;
    /** Wedge values on the grid of this .erd quantiser step (see
     *  erd_fit_options.value_step; erd_encode's automatic step finds it):
     *  1 (init's default) every integer, up to 2^bits; 0 (init_codec's
     *  default): the step a codec wants, chosen from the mesh's own error,
     *  s = round(sqrt(2.4 * MSE)) of the step-1 fit (its value noise then
     *  costs 0.2-0.4 dB, and the bytes it saves buy more than that in extra
     *  vertices; see docs/tuning.md). */
    uint32_t value_step;
    /** Allocator of the mesh and of all working memory (NULL: malloc); the
     *  library copies it at the start of the call. */
    const erd_allocator *alloc;
    /* Private: the overrides of erd_generate_options_set(). Read them with
     * erd_generate_options_get(); never write them directly. */
    uint32_t tuning_count;
    erd_generate_tuning tuning[ERD_GENERATE_MAX_TUNING];
} erd_generate_options;

/** Fill `o` with the defaults of ERD_PRESET_MESH (and set o->size): the best
 *  mesh for a number of vertices. NULL is a no-op. */
ERD_API void erd_generate_options_init(erd_generate_options *o);

/** Fill `o` with the defaults for compression, ERD_PRESET_CODEC: the best
 *  mesh for a number of bytes once encoded (what erd-encode uses): as
 *  erd_generate_options_init() but preset ERD_PRESET_CODEC and value_step 0.
 *  NULL is a no-op. */
ERD_API void erd_generate_options_init_codec(erd_generate_options *o);

/**
 * Set tuning option `name` (see erd_generate_option_info()) to `value`, a
 * decimal number in the C locale's syntax whatever the current locale
 * ("0.06", "1e-3", "16"; booleans also "true" and "false"). The value must
 * be of the option's kind and in its range. Setting an option again
 * replaces its value.
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL argument, options not
 *         initialised, unknown name, malformed or out-of-range value; the
 *         message says which); ERD_E_LIMIT (ERD_GENERATE_MAX_TUNING options
 *         set already). `o` is unchanged on error.
 */
ERD_API erd_status erd_generate_options_set(erd_generate_options *o, const char *name,
                                            const char *value, erd_error *err);

/** erd_generate_options_set() with a number instead of text. */
ERD_API erd_status erd_generate_options_set_number(erd_generate_options *o,
                                                   const char *name, double value,
                                                   erd_error *err);

/** The value tuning option `name` has in `o`: its override, else the default
 *  of o->preset. ERD_OK, or ERD_E_INVALID_ARG (NULL, not initialised,
 *  unknown name). */
ERD_API erd_status erd_generate_options_get(const erd_generate_options *o, const char *name,
                                            double *value, erd_error *err);

/** Kinds of tuning option values (all are passed as numbers). */
typedef enum erd_option_kind {
    ERD_OPTION_REAL = 0,    /**< any number in the range */
    ERD_OPTION_INTEGER = 1, /**< an integer in the range */
    ERD_OPTION_BOOLEAN = 2  /**< 0 or 1 */
} erd_option_kind;

/** erd_option_info.flags: the range excludes its lower / upper end. */
#define ERD_OPTION_MIN_EXCLUSIVE 1u
#define ERD_OPTION_MAX_EXCLUSIVE 2u

/** Description of one tuning option (all strings static, English). */
typedef struct erd_option_info {
    size_t size;              /**< sizeof(erd_option_info), set by the caller */
    const char *name;         /**< e.g. "edge_high" */
    const char *description;  /**< one sentence */
    erd_option_kind kind;
    double min, max;          /**< the range (see flags) */
    uint32_t flags;           /**< ERD_OPTION_* */
    /** The range as text when it is more than [min, max], e.g. "odd" or
     *  "0, 4, 8, 16, 32 or 64"; "" otherwise. */
    const char *constraint;
    double default_mesh;      /**< default under ERD_PRESET_MESH */
    double default_codec;     /**< default under ERD_PRESET_CODEC */
} erd_option_info;

/** Number of tuning options; their indices are 0..count-1, in a stable
 *  order within a library version. */
ERD_API uint32_t erd_generate_option_count(void);

/** Describe tuning option `index` into `info` (whose size must be set; an
 *  older, shorter struct is filled up to its size). ERD_OK, or
 *  ERD_E_INVALID_ARG (NULL, index out of range, size too small). */
ERD_API erd_status erd_generate_option_info(uint32_t index, erd_option_info *info);

/** Diagnostics of one erd_generate_with_report() call. */
typedef struct erd_generate_report {
    size_t size;            /**< sizeof(erd_generate_report), set by init */
    uint32_t points;        /**< N, the vertices of the mesh */
    uint32_t initial_points; /**< N0: corners plus polyline vertices */
    uint32_t segments;      /**< polyline segments given to the CDT */
    uint32_t ed_points;     /**< points placed by error diffusion (N - N0) */
    uint32_t ed_passes;     /**< dithering passes of the threshold search (all passes) */
    uint32_t refine_passes; /**< refinement passes kept (see ed_refine_passes) */
    uint32_t value_step;    /**< the value grid step used (see value_step) */
    uint32_t point_selection; /**< the selection that made the points: 1 error
                                   diffusion, 2 greedy insertion (the option
                                   point_selection's 0 and 3 resolve to one) */
} erd_generate_report;

/** Zero `r` and set its size. NULL is a no-op. */
ERD_API void erd_generate_report_init(erd_generate_report *r);

/**
 * Generate the ERD mesh of `image`.
 * @param image 1..16 bits, any size from 1 x 1; grey, grey+alpha, RGB or
 *        RGBA: a colour or alpha image gets a mesh of its channels
 *        (mesh.h) on one triangulation, its edges from every channel (Di
 *        Zenzo's colour gradient), its points where the error of every
 *        channel is largest, each channel then fitted on it
 *        (docs/algorithms.md 14; tuning options colour_edges, greedy_colour,
 *        colour_density, chroma_step_ratio, chroma_rdo)
 * @param o options (NULL: defaults)
 * @param out receives the new mesh (free with erd_mesh_destroy); it uses the
 *        image's bit depth; untouched on error
 * @param err optional detail report
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL image or out, bad option: the
 *         message names it);
 *         ERD_E_LIMIT; ERD_E_NOMEM.
 */
ERD_API erd_status erd_generate(const erd_image *image, const erd_generate_options *o,
                                erd_mesh **out, erd_error *err);

/** erd_generate() that also fills `report` (may be NULL; otherwise set up by
 *  erd_generate_report_init(), else ERD_E_INVALID_ARG). */
ERD_API erd_status erd_generate_with_report(const erd_image *image,
                                            const erd_generate_options *o,
                                            erd_mesh **out, erd_generate_report *report,
                                            erd_error *err);

#ifdef __cplusplus
}
#endif

#endif /* ERD_GENERATE_H */
