/*
 * liberd — mesh generation: from a grey image to a finished ERD mesh of a
 * target number of points.
 *
 * Two ways to choose the points (point_selection):
 *
 * Greedy insertion (the default of ERD_METHOD_JOINT): the four corners and
 * the strongest edge polylines (modified Canny -> chains -> Douglas-Peucker
 * -> a valid planar straight-line graph, at most greedy_edge_share * N
 * vertices, whole chains, strongest first) -> greedy insertion driven by
 * the squared error of the mesh's own least-squares values, updated locally
 * after every insertion, to (1 + greedy_oversample) * N vertices -> thinning
 * back to N, the least significant free vertex first -> wedge values by the
 * chosen method on the result (joint least squares).
 *
 * Error diffusion (the paper's pipeline, the default of the other methods;
 * algorithms.md 5-11): the corners and the polylines (at most edge_budget
 * * N vertices) -> error diffusion on the MMSODD density for the remaining
 * N - N0 points (pixels that are already vertices are skipped; the count is
 * exact) -> the canonical constrained Delaunay triangulation of all of them
 * -> one error-driven refinement of the error-diffusion points
 * (ed_refine_passes: a denser dither where the first mesh fits badly,
 * oversampled and decimated back to N, kept only if its fit is better) ->
 * wedge values by the chosen method on that final mesh. With this
 * selection the methods share every step but the last, except
 * ERD_METHOD_ED, which has no constraints at all.
 *
 * Either way no border row (column) holds more than max(8, 3 N / H) (W)
 * vertices. erd_generate_options_init_codec() chooses per image the one of
 * the two that is better per byte once encoded (point_selection 3).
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

/**
 * Options of erd_generate(). Initialise with erd_generate_options_init()
 * (which sets `size` and every default), then change what you need. The
 * edge and error-diffusion parameters are the same for every method.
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

    /* ---- edge detector and polylines (ignored by ERD_METHOD_ED) ---- */
    double edge_sigma;       /**< Gaussian sigma of the edge detector, pixels; default 1.5 */
    /** High hysteresis threshold as a step height, a fraction of the peak
     *  2^bits - 1 (so the same value serves every bit depth); default 0.05. */
    double edge_high;
    double edge_low_ratio;   /**< low threshold = edge_low_ratio * high, in (0, 1]; 0.4 */
    uint32_t edge_min_length; /**< chains shorter than this many pixels are dropped; 10 */
    double dp_tolerance;     /**< Douglas-Peucker tolerance, pixels; default 1.0 */
    /** At most edge_budget * N polyline vertices (corners included), so
     *  that error diffusion keeps points to place; in (0, 1]; default 0.85. */
    double edge_budget;

    /* ---- density and error diffusion ---- */
    uint32_t mmsodd_taps;    /**< odd binomial smoothing length, default 5 */
    int mmsodd_symmetric;    /**< 0 (default): zero extension; 1: symmetric */
    double ed_gamma;         /**< density exponent, default 1 */
    /** Density multiplier kappa for pixels within about one pixel of a
     *  constrained segment, in [0, 1]; 1 (default) leaves the density alone
     *  (0.25 measured 0.1 dB worse on the tuning images). */
    double edge_density_scale;
    /** 1 (default): vertices already placed (corners, polylines) take part
     *  in the dithering as chosen points, so fewer new points crowd them;
     *  0 (as the paper describes): they are skipped and topped up. */
    int ed_taken_feedback;

    /* ---- wedge values ---- */
    /** ERD_METHOD_JOINT: 1 (default) every wedge value is free; 0 only the
     *  wedges of multi-wedge vertices (the others stay phi(v)). */
    int joint_all_free;

    /* ---- error-driven refinement of the point set (since 0.1) ---- */
    /** Refinement passes, 0..8; default 1 (0: off; ignored by ERD_METHOD_ED).
     *  A pass fits the current point set by joint least squares, adds
     *  ed_refine_weight times its local squared error (normalised to mean 1,
     *  averaged over a box of radius ed_refine_radius) to the MMSODD density
     *  (normalised to mean 1), dithers the error-diffusion points again with
     *  the same fixed points (oversampled and decimated, see
     *  ed_refine_oversample), and keeps the new set only if its joint fit has
     *  a smaller squared error; the first rejected pass ends refinement. The
     *  point set is the same for every method (only the wedge values
     *  differ). */
    uint32_t ed_refine_passes;
    double ed_refine_weight;   /**< in [0, 100]; default 0.5 */
    uint32_t ed_refine_radius; /**< box radius in pixels, 0..64; default 6 */
    /** Wedge values on the grid of this .erd quantiser step (see
     *  erd_fit_options.value_step; erd_encode's automatic step finds it):
     *  1 (default) every integer, up to 2^bits; 0: the step a codec wants,
     *  chosen from the mesh's own error: s = round(sqrt(2.4 * MSE)) of the
     *  step-1 fit (its value noise then costs 0.2-0.4 dB, and the
     *  bytes it saves buy more than that in extra vertices; see generate.c). */
    uint32_t value_step;
    /** Error-diffusion points from a coarse density a file can carry: 0
     *  (default) dithers the density of every pixel; 4, 8, 16, 32 or 64
     *  averages it over blocks of that many pixels, quantises it to the .erd
     *  density grid and dithers the grid exactly as a decoder does
     *  (formats/erd.md 5.3, mode 1), so erd_encode stores these points as the
     *  grid instead of an occupancy map (fewer bytes, a slightly worse point
     *  set). The mesh remembers the grid (see erd_encode). */
    uint32_t ed_grid_block;
    /** Oversampling of the refinement pass, in [0, 4]; default 2 (0: off;
     *  erd_generate_options_init_codec() sets 0). Each refinement pass
     *  dithers (1 + ed_refine_oversample) times as many error-diffusion
     *  points as it keeps, fits their mesh by joint least squares, and drops
     *  the surplus free points whose corner value lies closest to the plane
     *  through their neighbours' (weighted by the area of their faces), so the
     *  points stay where the fitted surface bends: two thirds of the surplus
     *  on that fit, the rest on a refit of the points kept. Costs two more
     *  triangulations and fits per pass. In grid mode (ed_grid_block) every
     *  dropped point is a removal a file must store. */
    double ed_refine_oversample;

    /* ---- point selection (since 0.2) ---- */
    /** How the points are chosen: 0 (default) the method's own, greedy
     *  insertion for ERD_METHOD_JOINT and error diffusion (the paper's
     *  pipeline: edge_budget, the mmsodd_* and ed_* options) for the others;
     *  1: error diffusion for every method; 2: greedy insertion for every
     *  method but ERD_METHOD_ED; 3 (erd_generate_options_init_codec): both,
     *  each encoded, keeping the one better per byte (when neither is both
     *  smaller and better, error diffusion runs again at N scaled by the two
     *  files' size ratio, and its PSNR at the greedy file's size decides),
     *  about three times the work. Greedy insertion puts the strongest
     *  polylines in first, then repeatedly inserts into the face of largest
     *  squared error, under the mesh's own least-squares values (updated
     *  locally), its free pixel whose 3x3 window holds the most error
     *  (pixels on a constrained edge, whose owner no point changes, not
     *  counted), and thins the surplus; it ignores edge_budget, the
     *  mmsodd_*, ed_* and edge_density_scale options. */
    int point_selection;
    /** Greedy insertion: the share of N, in [0, 1], that the strongest edge
     *  polylines may take before the points (whole chains, strongest first,
     *  as edge_budget does for error diffusion); default 0.5. */
    double greedy_edge_share;
    /** Greedy insertion: insert (1 + greedy_oversample) * N points, then
     *  thin the surplus away one at a time, least significant first (the
     *  decimation's significance on the mesh as it is after each removal);
     *  in [0, 4], default 1.5 (0: no thinning). */
    double greedy_oversample;
    /** Greedy insertion: when the chosen pixel lies within this distance in
     *  pixels, in [0, 16], of a segment of a further edge polyline (the
     *  PSLG without a budget), insert that segment and its neighbours
     *  instead, so that polyline vertices compete with points by error; 0
     *  (default): off (measured worse than the share of whole strongest
     *  chains: -0.2 to -0.7 dB at 0.5 %, even at 2-3 %; see greedy.c). */
    double greedy_edge_dist;
    /** Greedy insertion: Gauss-Seidel sweeps of the local value update after
     *  each insertion or removal, 0..8 (0: only the new wedges); default 1. */
    uint32_t greedy_sweeps;
} erd_generate_options;

/** Fill `o` with the defaults (and set o->size). NULL is a no-op. They give
 *  the best mesh for a number of vertices. */
ERD_API void erd_generate_options_init(erd_generate_options *o);

/** Fill `o` with the defaults for compression: the best mesh for a number of
 *  bytes once encoded (what erd-encode uses). As erd_generate_options_init()
 *  but point_selection 3 (greedy insertion or error diffusion, whichever is
 *  better per byte),
 *  value_step 0 (values on the rate-distortion grid), ed_grid_block 16
 *  (error-diffusion points a file stores as a density grid, about 1 bit each
 *  instead of 7) and edge_budget 0.15 (polyline vertices cost about 10 bits
 *  each, so few of them pay), with a stronger, sharper refinement
 *  (ed_refine_weight 4, ed_refine_radius 3) and no oversampling
 *  (ed_refine_oversample 0). NULL is a no-op. */
ERD_API void erd_generate_options_init_codec(erd_generate_options *o);

/** Diagnostics of one erd_generate_with_report() call. */
typedef struct erd_generate_report {
    size_t size;            /**< sizeof(erd_generate_report), set by init */
    uint32_t points;        /**< N, the vertices of the mesh */
    uint32_t initial_points; /**< N0: corners plus polyline vertices */
    uint32_t segments;      /**< polyline segments given to the CDT */
    uint32_t ed_points;     /**< points placed by error diffusion or greedy insertion (N - N0) */
    uint32_t ed_passes;     /**< dithering passes of the threshold search (all passes) */
    uint32_t refine_passes; /**< refinement passes kept (see ed_refine_passes) */
    uint32_t value_step;    /**< the value grid step used (see value_step) */
} erd_generate_report;

/** Zero `r` and set its size. NULL is a no-op. */
ERD_API void erd_generate_report_init(erd_generate_report *r);

/**
 * Generate the ERD mesh of `image`.
 * @param image 1 channel, 1..16 bits, any size from 1 x 1
 * @param o options (NULL: defaults)
 * @param out receives the new mesh (free with erd_mesh_destroy); it uses the
 *        image's bit depth; untouched on error
 * @param err optional detail report
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL image or out, bad option: the
 *         message names it); ERD_E_UNSUPPORTED (more than one channel);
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
