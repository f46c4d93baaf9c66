/*
 * erd_generate(): options, target size, and the pipeline of generate.h.
 *
 * Every method builds the same point set and triangulation (ED aside) and
 * differs only in the wedge values, so comparisons between methods measure
 * the wedge values alone (the paper's Fig. 7 makes the same point).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "analysis/mmsodd.h"
#include "analysis/polylines.h"
#include "generate/decimate.h"
#include "generate/border.h"
#include "generate/choose.h"
#include "generate/generate_impl.h"
#include "generate/greedy.h"
#include "generate/refine.h"
#include "generate/sample.h"
#include "model/fit.h"
#include "model/mesh_impl.h"

/* Defaults: one set for every method and image, chosen by the mean PSNR of
 * the erded, paper and joint methods over camera, boat, barbara, man and
 * mandrill at 0.5, 1, 2 and 3 % (never on the Table II images), with the
 * edge stage of the `edges` branch as merged. Mean dB, one change at a time
 * from the final set (joint / erded / paper): edge_high 0.15 instead of
 * 0.05: -0.19 / -0.45 / -0.76; 0.035: -0.02 / +0.03 / +0.04 (noise);
 * edge_sigma 1.0 or 2.0 instead of 1.5: -0.02 to -0.2; edge_budget 0.7
 * instead of 0.85: -0.1 / -0.26 / -0.34; 0.95: -0.1 / -0.03 / 0;
 * edge_density_scale 0.25 instead of 1: -0.09 / -0.06 / -0.10;
 * ed_taken_feedback 0: -0.05 / -0.3 / -0.4 (measured at budget 0.7). The
 * MMSODD and error-diffusion knobs keep the reproduction values (5 taps,
 * zero extension, gamma 1), which reproduce the plain-ED reference of
 * algorithms.md 15.2; gamma 0.8 or 9 taps helped erded and paper by 0.2 dB
 * but cost joint a little and would move the ED reference. */
#define DEF_DENSITY 0.02
/* Symmetric extension: zero extension sees an edge along the image border
 * (the image against zeros), and error diffusion put 100-170 points on each
 * border line of lena at 2 % (no refinement). Tuning images, mean dB of
 * erded / paper / joint (error diffusion) 28.600 / 30.439 / 32.136 with
 * zero extension, 28.527 / 30.473 / 32.188 symmetric; plain ED on lena 2 %
 * 26.54 -> 25.14 dB (the border points helped its interpolating values). */
#define DEF_MMSODD_SYMMETRIC 1
#define DEF_EDGE_SIGMA 1.5
#define DEF_EDGE_HIGH 0.05
#define DEF_EDGE_LOW_RATIO 0.4
#define DEF_EDGE_MIN_LENGTH 10u
/* Douglas-Peucker tolerance. Retried with the two-round decimation (same
 * images, mean dB of erded / paper / joint over all 8, refinement radius
 * 4): 1.0: 28.573 / 30.409 / 32.147; 1.2: 28.657 / 30.422 / 32.147; 1.3:
 * 28.701 / 30.442 / 32.174; 1.5: 28.703 / 30.377 / 32.140 (at radius 6,
 * 0.8: 28.414 / 30.398 / 32.063; 1.3: 28.713 / 30.458 / 32.139; the codec's
 * BD-PSNR at 1.3, tune.sh rd: -0.009 dB). 1.3 gains joint 0.03 dB and
 * erded 0.13, but its fewer polyline vertices leave more error-diffusion
 * points to oversample: lena 2 % joint took 97-98 ms instead of 91-94 (best
 * of 10, same binary), too close to the 100 ms target for that. */
#define DEF_DP_TOLERANCE 1.0
#define DEF_EDGE_BUDGET 0.85
#define DEF_EDGE_DENSITY_SCALE 1.0
#define DEF_TAKEN_FEEDBACK 1
/* Rerun the tuning figures below with tests/edges/tune.sh BUILD mesh
 * [--set NAME=VALUE] (per-vertex defaults) and tests/edges/tune.sh BUILD rd
 * [erd-encode options] (compression defaults).
 *
 * Error-driven refinement (refine.h), chosen on the same tuning images plus
 * three synthetic soft-edge images (tests/edges, synth1-3) at 0.5-3 %, by
 * the mean PSNR of erded, paper and joint over all 8 images (photos /
 * synthetic / all, dB): off 23.790 / 37.692 / 29.003; squared error, box
 * radius 6, weight 0.5, added: 23.806 / 38.811 / 29.433. Radius 2, 3, 4, 8,
 * 12 and weight 0.25, 1, 2: 29.07-29.42; the error's absolute value instead
 * of its square: -0.1 to -0.3 dB for joint; multiplying the MMSODD density
 * by (1 + weight * error) gave joint +0.05 dB more but erded and paper
 * -0.2 dB on the photos; a second pass was rejected (not better) on most
 * images and, forced, lost 0.1-0.4 dB. */
#define DEF_REFINE_PASSES 1u
#define DEF_REFINE_WEIGHT 0.5
/* Retried with the two-round decimation, same measure: radius 4 / 6 / 9
 * 28.573 / 30.409 / 32.147; 28.532 / 30.366 / 32.106; 28.552 / 30.382 /
 * 32.080; weight 0.35 / 0.75 moved the mean of the three by -0.01 / +0.04;
 * edge_budget 0.75 / 0.95 +0.01 / -0.01, edge_high 0.04 / 0.065 +0.04 /
 * +0.02, edge_sigma 1.3 / 1.7 +0.015 / +0.02. All within about the noise of
 * this measure (neighbouring settings differ by 0.03), and radius 4 moved
 * the Table II joint figures by -0.41 to +0.48 dB, -0.005 on their mean, so
 * the defaults stay. */
#define DEF_REFINE_RADIUS 6u
/* Oversampling with decimation (decimate.h) in the refinement pass, same
 * images and measure (mean dB of erded / paper / joint over all 8 images):
 * off 27.733 / 29.331 / 31.236. With one decimation round,
 * ed_refine_oversample 0.6 / 1.0 / 1.4: 28.226 / 29.943 / 31.731; 28.322 /
 * 30.062 / 31.815; 28.327 / 30.011 / 31.748: larger sets lost, because a
 * point's significance assumes its neighbours stay and one batch then drops
 * too many of the same region. With two rounds (DECIMATE_FIRST_SHARE) the
 * larger sets pay: oversampling 1.0 / 1.25 / 1.5 / 2.0 / 2.5: joint 31.944
 * / 32.039 / 32.062 / 32.105 / 32.130 (erded 28.430 to 28.598, paper 30.207
 * to 30.433); three rounds at 2.0 gave 32.177 and six at 3.0 32.343, for
 * about 50 % and 150 % more generation time (lena 2 %). 2.0 with two rounds
 * (measured with a first share of 0.67: 28.533 / 30.366 / 32.107) costs
 * about 15 ms more than one round at 1.0 on lena 2 %, which stays within
 * the 100 ms target.
 * Earlier variants, same measure: unbounded batches (decimate.c) at 1.0,
 * one round: 28.363 / 30.076 / 31.875, and at 2.0, two rounds, +0.035 over
 * the bound; sparing every point next to a constraint, not only those on
 * one, peaked at 0.6 (28.198 / 29.853 / 31.706); oversampling the first
 * dither as well, +-0.03; the integer refinement in the oversampled fit (now
 * off), -0.005; a significance from the pixels of the star retriangulated
 * without the point (neighbours' values kept, no refit), -0.15 for joint
 * at 1.0: the tent of the fitted surface predicts the refitted loss
 * better. */
#define DEF_REFINE_OVERSAMPLE 2.0
/* value_step 0: s = round(sqrt(RD_STEP_K * MSE)) of the step-1 mesh. Fitted
 * to the rate-distortion fronts of camera, boat, man and two synthetic
 * images over densities 1-5 % and steps 1-24 (erd-encode, the best PSNR
 * for a file size): the front's steps were 8-16 at MSE 80-130 (photos) and
 * 1-4 at MSE 3-6 (synthetic), both about sqrt(1.5 * MSE). With the grid
 * points (DEF_CODEC_GRID_BLOCK) the values are a larger share of a file and
 * a coarser step pays a little: tests/edges/tune.sh BUILD rd (BD-PSNR
 * against the per-vertex defaults), with the codec defaults otherwise, for
 * K = 1.0 / 1.5 / 1.8 / 2.2 / 2.4 / 2.6 / 3.0: +1.353 / +1.415 / +1.417 /
 * +1.428 / +1.433 / +1.440 / +1.419 dB, a flat top whose middle is taken
 * (with the refinement of the per-vertex defaults: K 1.5 +1.279, 2.4
 * +1.307). */
#define RD_STEP_K 2.4
/* Greedy insertion (greedy.h, thin.h), chosen on the tuning images (joint,
 * 0.5-3 %, tests/edges/tune.sh BUILD mesh's images; mean dB over all 8 /
 * the 5 photos): error diffusion as before 32.136 / 25.540; greedy alone,
 * the largest-error pixel 30.20 dB on lena 2 % against 31.21, the 3x3
 * window 31.13; with thinning, greedy_oversample 0.5 / 1: 32.461 / 32.648
 * (edge share 0.5); greedy_edge_share 0.4 / 0.5 / 0.6 at oversample 0.5:
 * 32.430 / 32.461 / 32.466 (photos 25.831 / 25.881 / 25.889; at N = 200
 * and 500 the share pays more: 0.3 / 0.5 / 0.7 on peppers 18.46 / 18.92 /
 * 18.97 dB at 200); one local sweep against none, lena 2 %: 31.69 against
 * 31.44 when thinning. With the final rules (border caps, constrained-edge
 * pixels not counted), oversample 1 / 1.5 / 2: 32.612 / 32.684 / 32.711
 * (Table II joint mean 33.58 / 33.63 / -), lena 2 % in 0.97 / 1.24 / 1.54
 * times the error-diffusion pipeline's time (best of 21 and 9, interleaved);
 * 1.5 keeps within 1.5 times. Two local sweeps instead of one: 32.626, 1.28
 * times. The polyline
 * pieces (greedy_edge_dist 1.5, bias to the worst pixel) lost to the share
 * of whole chains: boat / camera / man 0.5 % 23.99 / 26.43 / 25.02 against
 * 24.51 / 27.27 / 25.57 dB, 2 %: 27.89 / 29.10 against 28.37 / 29.60. */
#define DEF_POINT_SELECTION 0
#define DEF_GREEDY_OVERSAMPLE 1.5
#define DEF_GREEDY_EDGE_SHARE 0.5
#define DEF_GREEDY_EDGE_DIST 0.0
#define DEF_GREEDY_SWEEPS 1u
#define MAX_GREEDY_SWEEPS 8u
#define MAX_GREEDY_OVERSAMPLE 4.0
#define MAX_REFINE_PASSES 8u
#define MAX_REFINE_RADIUS 64u
#define MAX_OVERSAMPLE 4.0
/* Rounds of decimation batches: every batch drops at least the point it
 * ranks first (and in practice far more), so this bound only turns a
 * runaway into a clean error. */
#define MAX_DECIMATE_ROUNDS 64u
/* The first round drops at most this share of the surplus, the next ones
 * the rest, each on a refit of the points the round before kept: the
 * significances of the last points to go are then measured without the
 * first ones (see DEF_REFINE_OVERSAMPLE; a first share of 0.5 measured the
 * same, 0.75 0.02 dB lower, and 2/3 makes the second fit the smaller). */
#define DECIMATE_FIRST_SHARE (2.0 / 3.0)
/* CG tolerance of the oversampled fits: the significances need the values
 * to well under one grey level, not to 1e-10 (tuning mean of joint at
 * 1e-3: 32.068 against 32.062 at the default, oversampling 1.5). */
#define DECIMATE_CG_TOLERANCE 1e-3

void erd_generate_options_init(erd_generate_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->points = 0;
    o->density = DEF_DENSITY;
    o->method = ERD_METHOD_JOINT;
    o->edge_sigma = DEF_EDGE_SIGMA;
    o->edge_high = DEF_EDGE_HIGH;
    o->edge_low_ratio = DEF_EDGE_LOW_RATIO;
    o->edge_min_length = DEF_EDGE_MIN_LENGTH;
    o->dp_tolerance = DEF_DP_TOLERANCE;
    o->edge_budget = DEF_EDGE_BUDGET;
    o->mmsodd_taps = 5;
    o->mmsodd_symmetric = DEF_MMSODD_SYMMETRIC;
    o->ed_gamma = 1.0;
    o->edge_density_scale = DEF_EDGE_DENSITY_SCALE;
    o->ed_taken_feedback = DEF_TAKEN_FEEDBACK;
    o->joint_all_free = 1;
    o->ed_refine_passes = DEF_REFINE_PASSES;
    o->ed_refine_weight = DEF_REFINE_WEIGHT;
    o->ed_refine_radius = DEF_REFINE_RADIUS;
    o->ed_refine_oversample = DEF_REFINE_OVERSAMPLE;
    o->value_step = 1;
    o->point_selection = DEF_POINT_SELECTION;
    o->greedy_oversample = DEF_GREEDY_OVERSAMPLE;
    o->greedy_edge_share = DEF_GREEDY_EDGE_SHARE;
    o->greedy_edge_dist = DEF_GREEDY_EDGE_DIST;
    o->greedy_sweeps = DEF_GREEDY_SWEEPS;
}

/* Compression defaults, chosen by the mean BD-PSNR (PSNR difference at equal
 * file size, 0.7-4 %) of erd-encode over camera, boat, man, barbara and two
 * synthetic images: value_step 0 instead of 1: +0.41 dB; then edge_budget
 * 0.7 / 0.6 / 0.5 / 0.4 / 0.3 / 0.2 instead of 0.85: +0.065 / +0.088 /
 * +0.095 / +0.103 / +0.101 / +0.082 dB (camera +0.18 to +0.43, barbara and
 * the synthetic images, where the budget does not bind, +0.00 to +0.02).
 * 0.4 was the largest of these with the occupancy map; the grid dither
 * below moved the optimum. */
#define DEF_CODEC_EDGE_BUDGET 0.15
/* Grid dither for the error-diffusion points (formats/erd.md 5.3, mode 1),
 * measured the same way, tests/edges/tune.sh BUILD rd, BD-PSNR against the
 * per-vertex defaults (the occupancy-map codec, budget 0.4, K = 1.5:
 * +0.553 dB): blocks of 8 / 16 / 32 pixels +0.633 / +1.009 / +0.919 dB at
 * budget 0.4. The grid makes the error-diffusion points cost about 1 bit
 * each instead of 7, so polyline vertices (about 10 bits) pay less often:
 * with blocks of 16, budget 0.3 / 0.2 / 0.15 / 0.1 gave +1.114 / +1.223 /
 * +1.279 / +1.218 dB (blocks of 32 at 0.2: +1.132). */
#define DEF_CODEC_GRID_BLOCK 16u
/* Refinement for the grid, same measure and K = 2.4 (the per-vertex
 * weight 0.5 and radius 6: +1.307 dB): weight 1 / 2 / 4 / 8 at radius 6:
 * +1.380 / +1.398 / +1.427 / +1.406; weight 4 at radius 1 / 2 / 3 / 9:
 * +1.463 / +1.448 / +1.433 / +1.393; weight 8 at radius 3: +1.429; two
 * passes: +1.435; ed_gamma 0.8 / 1.2: +1.371 / +1.451. Radius 1-3 stayed
 * within 0.03 dB of each other in this and an earlier sweep against another
 * reference (where 3 came first), so 3 stays. A cell of 16 pixels averages
 * the error anyway, so a sharper and stronger error term pays where the
 * per-pixel density could not. */
#define DEF_CODEC_REFINE_WEIGHT 4.0
#define DEF_CODEC_REFINE_RADIUS 3u
/* No oversampling for the grid: every dropped point is a removal the file
 * stores. With the two-round decimation, same measure, oversampling 1 / 1.5
 * / 2 / 2.5 / 3 / 4: +1.381 / +1.477 / +1.551 / +1.540 / +1.465 / +0.987 dB
 * against +1.433 without; but the gain at 2 is rate-dependent (lena, at
 * matched sizes, interpolating the other curve linearly in bytes: -0.09 and
 * -0.06 dB at 2.3 and 3.9 kB, +0.11 at 5.7 kB) and a
 * file of a given density grows by half (lena 2 %: 3691 -> 5741 bytes), so
 * the codec keeps 0 until removals cost less. */
#define DEF_CODEC_REFINE_OVERSAMPLE 0.0

/* Point selection for the codec: the better per byte of the grid's error
 * diffusion and greedy insertion (choose.c), measured with
 * tests/edges/tune.sh BUILD rd's images and rates as BD-PSNR against the
 * codec defaults before greedy insertion (REF_ENCODE: the grid alone):
 * greedy alone, edge share 0.5 / 0.2 / 0.1: +0.30 / +0.35 / +0.32 dB
 * (synthetic images +0.7 and +2.2, photos -0.56 to +0.30: its points cost an
 * occupancy-map symbol, about 7 bits, against the grid's 1); the choice per
 * file, greedy_edge_share / greedy_oversample 0.2 / 1: +0.500, 0.2 / 2:
 * +0.620, 0.35 / 2: +0.581, 0.5 / 2: +0.572, 0.5 / 1.5 (the per-vertex
 * settings): +0.556. The last is kept: at N = 200 and 500 (erd-encode
 * --step 1) the larger share gains 0.5-1.3 dB for 12-15 % more bytes (lena,
 * peppers, camera: 20.77 / 18.95 / 22.43 dB at 200 with 0.2 / 2, 22.01 /
 * 19.57 / 23.17 with 0.5 / 1.5), more than the rate-distortion curves pay
 * for the bytes. */
#define DEF_CODEC_POINT_SELECTION 3

void erd_generate_options_init_codec(erd_generate_options *o)
{
    if (o == NULL)
        return;
    erd_generate_options_init(o);
    o->value_step = 0;
    o->edge_budget = DEF_CODEC_EDGE_BUDGET;
    o->ed_grid_block = DEF_CODEC_GRID_BLOCK;
    o->ed_refine_weight = DEF_CODEC_REFINE_WEIGHT;
    o->ed_refine_radius = DEF_CODEC_REFINE_RADIUS;
    o->ed_refine_oversample = DEF_CODEC_REFINE_OVERSAMPLE;
    o->point_selection = DEF_CODEC_POINT_SELECTION;
}

void erd_generate_report_init(erd_generate_report *r)
{
    if (r == NULL)
        return;
    memset(r, 0, sizeof *r);
    r->size = sizeof *r;
}

/* log2 of a valid ed_grid_block, 0 for any other value. */
static uint32_t grid_log2(uint32_t block)
{
    uint32_t k;
    for (k = ERDP_GRID_MIN_LOG2; k <= ERDP_GRID_MAX_LOG2; k++)
        if (block == 1u << k)
            return k;
    return 0;
}

/* Copy the caller's options over the defaults, honouring an older, shorter
 * struct (its `size`), then validate every field. */
static erd_status resolve_options(const erd_generate_options *o, erd_generate_options *use,
                                  erd_error *err)
{
    erd_generate_options_init(use);
    if (o != NULL && erdp_options_read(use, sizeof *use, o,
                                       offsetof(erd_generate_options, edge_sigma)) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "options size %zu is too small or unknown fields are set (use "
                         "erd_generate_options_init)", o->size);
    if (use->points == 0 && !(use->density > 0.0 && use->density <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "density %g is not in (0, 1]", use->density);
    if ((int)use->method < ERD_METHOD_JOINT || (int)use->method > ERD_METHOD_ED)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown method %d", (int)use->method);
    if (!(use->edge_sigma > 0.0 && use->edge_sigma <= 20.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "edge_sigma %g is not in (0, 20]",
                         use->edge_sigma);
    if (!(use->edge_high > 0.0 && use->edge_high <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "edge_high %g is not in (0, 1]",
                         use->edge_high);
    if (!(use->edge_low_ratio > 0.0 && use->edge_low_ratio <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "edge_low_ratio %g is not in (0, 1]",
                         use->edge_low_ratio);
    if (!(use->dp_tolerance >= 0.0 && use->dp_tolerance <= 100.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "dp_tolerance %g is not in [0, 100]",
                         use->dp_tolerance);
    if (!(use->edge_budget > 0.0 && use->edge_budget <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "edge_budget %g is not in (0, 1]",
                         use->edge_budget);
    if (use->mmsodd_taps == 0 || use->mmsodd_taps % 2 == 0 ||
        use->mmsodd_taps > ERDP_MMSODD_MAX_TAPS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mmsodd_taps %u is not odd in 1..%u",
                         use->mmsodd_taps, ERDP_MMSODD_MAX_TAPS);
    if (!(use->ed_gamma > 0.0 && use->ed_gamma <= 10.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "ed_gamma %g is not in (0, 10]",
                         use->ed_gamma);
    if (!(use->edge_density_scale >= 0.0 && use->edge_density_scale <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "edge_density_scale %g is not in [0, 1]",
                         use->edge_density_scale);
    if (use->ed_refine_passes > MAX_REFINE_PASSES)
        return erdp_fail(err, ERD_E_INVALID_ARG, "ed_refine_passes %u is not in 0..%u",
                         use->ed_refine_passes, MAX_REFINE_PASSES);
    if (!(use->ed_refine_weight >= 0.0 && use->ed_refine_weight <= 100.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "ed_refine_weight %g is not in [0, 100]",
                         use->ed_refine_weight);
    if (use->ed_refine_radius > MAX_REFINE_RADIUS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "ed_refine_radius %u is not in 0..%u",
                         use->ed_refine_radius, MAX_REFINE_RADIUS);
    if (!(use->ed_refine_oversample >= 0.0 && use->ed_refine_oversample <= MAX_OVERSAMPLE))
        return erdp_fail(err, ERD_E_INVALID_ARG, "ed_refine_oversample %g is not in [0, %g]",
                         use->ed_refine_oversample, MAX_OVERSAMPLE);
    if (use->point_selection < 0 || use->point_selection > 3)
        return erdp_fail(err, ERD_E_INVALID_ARG, "point_selection %d is not 0, 1, 2 or 3",
                         use->point_selection);
    if (!(use->greedy_oversample >= 0.0 && use->greedy_oversample <= MAX_GREEDY_OVERSAMPLE))
        return erdp_fail(err, ERD_E_INVALID_ARG, "greedy_oversample %g is not in [0, %g]",
                         use->greedy_oversample, MAX_GREEDY_OVERSAMPLE);
    if (!(use->greedy_edge_share >= 0.0 && use->greedy_edge_share <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "greedy_edge_share %g is not in [0, 1]",
                         use->greedy_edge_share);
    if (!(use->greedy_edge_dist >= 0.0 && use->greedy_edge_dist <= 16.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "greedy_edge_dist %g is not in [0, 16]",
                         use->greedy_edge_dist);
    if (use->greedy_sweeps > MAX_GREEDY_SWEEPS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "greedy_sweeps %u is not in 0..%u",
                         use->greedy_sweeps, MAX_GREEDY_SWEEPS);
    if (use->ed_grid_block != 0 && grid_log2(use->ed_grid_block) == 0)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "ed_grid_block %u is not 0, 4, 8, 16, 32 or 64", use->ed_grid_block);
    return ERD_OK;
}

/* The error-diffusion points: the dither of every pixel's density, or of
 * the grid (ed_grid_block), whose levels then go to *grid. */
static erd_status sample_set(const float *dens, uint32_t w, uint32_t h,
                             const erd_generate_options *use, const erdp_sample_params *sp,
                             const int32_t *fixed, uint32_t nfixed, const uint32_t *segs,
                             uint32_t nsegs, uint32_t n, const erd_allocator *a, int32_t **xy,
                             uint32_t *nd, uint32_t *np, erdp_grid *grid)
{
    if (use->ed_grid_block == 0)
        return erdp_sample_points(dens, w, h, sp, fixed, nfixed, segs, nsegs, n, a, xy, nd, np);
    return erdp_sample_points_grid(dens, w, h, sp, fixed, nfixed, segs, nsegs, n,
                                   grid_log2(use->ed_grid_block), a, xy, nd, np, grid);
}

/* The distinct corners of the w x h lattice, in CDT order. */
static uint32_t corners(uint32_t w, uint32_t h, int32_t xy[8])
{
    int32_t X = (int32_t)w - 1, Y = (int32_t)h - 1;
    if (w == 1 && h == 1) {
        xy[0] = xy[1] = 0;
        return 1;
    }
    if (w == 1 || h == 1) {
        xy[0] = xy[1] = 0;
        xy[2] = X;
        xy[3] = Y;
        return 2;
    }
    xy[0] = 0; xy[1] = 0;
    xy[2] = X; xy[3] = 0;
    xy[4] = X; xy[5] = Y;
    xy[6] = 0; xy[7] = Y;
    return 4;
}

static erd_status target_size(const erd_generate_options *o, uint32_t npix, uint32_t ncorner,
                              uint32_t *n, erd_error *err)
{
    if (o->points != 0) {
        if (o->points < ncorner || o->points > npix)
            return erdp_fail(err, ERD_E_INVALID_ARG,
                             "points %u is not in [%u, %u] (corners .. all pixels)", o->points,
                             ncorner, npix);
        *n = o->points;
        return ERD_OK;
    }
    {
        double v = floor(o->density * (double)npix + 0.5);
        *n = v < (double)ncorner ? ncorner : v > (double)npix ? npix : (uint32_t)v;
    }
    return ERD_OK;
}

void erdp_generate_edge_params(const erd_generate_options *o, uint32_t bits,
                               erdp_edge_params *ep)
{
    erdp_edge_params_default(ep, bits);
    ep->bits = bits;
    ep->sigma = o->edge_sigma;
    ep->high = o->edge_high * (double)((1u << bits) - 1u);
    ep->low_ratio = o->edge_low_ratio;
    ep->min_chain = o->edge_min_length;
    ep->dp_eps = o->dp_tolerance;
    if (ep->dp_eps_max < ep->dp_eps)
        ep->dp_eps_max = ep->dp_eps;
    ep->budget_fraction = o->edge_budget;
}

static erd_wedge_method wedge_method(erd_generate_method m)
{
    switch (m) {
    case ERD_METHOD_PAPER:
        return ERD_WEDGES_FACE_LS;
    case ERD_METHOD_JOINT:
        return ERD_WEDGES_JOINT_LS;
    case ERD_METHOD_ERDED:
    case ERD_METHOD_ED:
    default:
        return ERD_WEDGES_LINE_SEARCH; /* phi(v) at every single-wedge vertex */
    }
}

/* fixed = the corners, then the polyline points that are not corners;
 * segs = the polyline segments renumbered accordingly. The polyline points
 * are distinct among themselves, so only a corner can repeat one. */
static erd_status merge_fixed(const int32_t *cxy, uint32_t ncorner, const erdp_pslg *g,
                              const erd_allocator *a, int32_t *fixed, uint32_t *segs,
                              uint32_t *nfixed)
{
    uint32_t *map = erdp_malloc_array(a, g->npoints, sizeof(uint32_t));
    uint32_t i, c, n = ncorner;
    if (map == NULL)
        return ERD_E_NOMEM;
    memcpy(fixed, cxy, (size_t)ncorner * 2 * sizeof(int32_t));
    for (i = 0; i < g->npoints; i++) {
        map[i] = UINT32_MAX;
        for (c = 0; c < ncorner; c++)
            if (g->xy[2 * i] == cxy[2 * c] && g->xy[2 * i + 1] == cxy[2 * c + 1])
                map[i] = c;
        if (map[i] == UINT32_MAX) {
            fixed[2 * n] = g->xy[2 * i];
            fixed[2 * n + 1] = g->xy[2 * i + 1];
            map[i] = n++;
        }
    }
    for (i = 0; i < 2 * g->nsegs; i++)
        segs[i] = map[g->segs[i]];
    erdp_free(a, map);
    *nfixed = n;
    return ERD_OK;
}

/* erd_mesh_fit() with `fo`; *se receives the exact squared error of the
 * stored values (the fit measures it anyway). */
static erd_status fit_se(erd_mesh *mesh, const erd_image *image, const erd_fit_options *fo,
                         uint64_t *se)
{
    erd_fit_report rep;
    erd_status st;
    erd_fit_report_init(&rep);
    st = erd_mesh_fit_report(mesh, image, fo, &rep);
    *se = rep.se_final;
    return st;
}

/* The triangulation of the fixed points and the segments, which every
 * decimation round shares: built once, each round copies it and inserts its
 * free points (the same CDT as erd_mesh_create builds, vertex ids
 * included). */
static erd_status skeleton_create(const erd_image *image, const int32_t *xy, uint32_t nfixed,
                                  uint32_t nsegs, const uint32_t *segs, erd_cdt **out,
                                  erd_error *err)
{
    erd_cdt *c = NULL;
    uint32_t s;
    erd_status st = erd_cdt_create(erd_image_width(image), erd_image_height(image), NULL, &c);
    if (st == ERD_OK) /* distinct points: ids 0..nfixed-1 in order */
        st = erd_cdt_insert_points(c, nfixed, xy, NULL);
    if (st == ERD_DUPLICATE || (st == ERD_OK && erd_cdt_vertex_count(c) != nfixed))
        st = ERD_E_INTERNAL;
    for (s = 0; st == ERD_OK && s < nsegs; s++)
        st = erd_cdt_insert_constraint(c, segs[2 * s], segs[2 * s + 1]);
    if (st != ERD_OK) {
        erd_cdt_destroy(c);
        return erdp_fail(err, st, "decimation: the fixed triangulation failed");
    }
    *out = c;
    return ERD_OK;
}

/* The mesh of the skeleton plus the free points xy[nfixed..n), numbered as
 * erd_mesh_create numbers them. */
static erd_status round_mesh(const erd_cdt *skel, const erd_image *image, const int32_t *xy,
                             uint32_t n, uint32_t nfixed, erd_mesh **out, erd_error *err)
{
    erd_cdt *c = NULL;
    erd_status st = erd_cdt_clone(skel, &c);
    if (st == ERD_OK)
        st = erd_cdt_insert_points(c, n - nfixed, xy + 2 * (size_t)nfixed, NULL);
    if (st == ERD_DUPLICATE || (st == ERD_OK && erd_cdt_vertex_count(c) != n))
        st = ERD_E_INTERNAL; /* the points are distinct */
    if (st == ERD_OK && (st = erd_mesh_adopt_cdt(c, erd_image_bits(image), NULL, out, err)) == ERD_OK)
        return ERD_OK;
    erd_cdt_destroy(c);
    return erdp_fail(err, st, "decimation: the round's triangulation failed");
}

/* *xy holds the n distinct points of an over-complete set, the first nfixed
 * fixed: replace it by the n - drop points that rounds of
 * erdp_decimate_points keep, each round on the fitted mesh of the points the
 * round before kept, the first dropping at most DECIMATE_FIRST_SHARE of the
 * drop (on failure *xy is freed and NULL). */
static erd_status oversampled_set(const erd_image *image, const erd_fit_options *fo,
                                  uint32_t n, uint32_t nfixed, uint32_t drop, uint32_t nsegs,
                                  const uint32_t *segs, const erd_allocator *a, int32_t **xy,
                                  erd_error *err)
{
    erd_fit_options f = *fo;
    int32_t *kept = erdp_malloc_array(a, n, 2 * sizeof *kept);
    erd_status st = kept == NULL ? ERD_E_NOMEM : ERD_OK;
    erd_cdt *skel = NULL;
    uint32_t round;
    /* first round: at most the first share, and at least one point */
    uint32_t cap = (uint32_t)ceil(DECIMATE_FIRST_SHARE * (double)drop);
    f.refine = 0; /* the significance needs the fitted surface, not its best rounding */
    f.cg_tolerance = DECIMATE_CG_TOLERANCE;
    if (st == ERD_OK)
        st = skeleton_create(image, *xy, nfixed, nsegs, segs, &skel, err);
    for (round = 0; st == ERD_OK && drop > 0 && round < MAX_DECIMATE_ROUNDS; round++) {
        erd_mesh *m = NULL;
        uint32_t removed = 0, batch = round == 0 && cap < drop ? cap : drop;
        int32_t *swap;
        st = round_mesh(skel, image, *xy, n, nfixed, &m, err);
        if (st == ERD_OK &&
            (st = erdp_mesh_fit_core(m, image, &f, NULL, NULL, ERDP_FIT_VALUES_ONLY)) != ERD_OK)
            erdp_fail(err, st, "oversampled fit: %s", erd_mesh_last_error(m));
        if (st == ERD_OK &&
            (st = erdp_decimate_points(m, *xy, n, nfixed, batch, a, kept, &removed)) != ERD_OK)
            erdp_fail(err, st, "decimation failed");
        erd_mesh_destroy(m);
        if (st == ERD_OK && removed == 0)
            st = erdp_fail(err, ERD_E_INTERNAL, "decimation made no progress");
        swap = *xy;
        *xy = kept;
        kept = swap;
        n -= removed;
        drop -= removed;
    }
    if (st == ERD_OK && drop > 0)
        st = erdp_fail(err, ERD_E_INTERNAL, "decimation left %u points", drop);
    erd_cdt_destroy(skel);
    erdp_free(a, kept);
    if (st != ERD_OK) {
        erdp_free(a, *xy);
        *xy = NULL;
    }
    return st;
}

/* Error-driven refinement of the error-diffusion points (ed_refine_passes in
 * generate.h). On return *mesh holds the best point set found; when
 * *joint_fitted is set it has joint least-squares values of squared error
 * *se. */
static erd_status refine_points(const erd_image *image, const erd_generate_options *use,
                                const float *mm, const erdp_sample_params *sp,
                                const int32_t *fixed, uint32_t nfixed, const uint32_t *segs,
                                uint32_t nsegs, uint32_t n, const erd_allocator *a,
                                erd_mesh **mesh, erdp_grid *grid, uint32_t *kept,
                                uint32_t *passes, int *joint_fitted, uint64_t *se,
                                erd_error *err)
{
    uint32_t w = erd_image_width(image), h = erd_image_height(image), pass, np = 0, nd = 0;
    uint32_t extra;
    erd_fit_options fo;
    uint64_t se2;
    float *dens = NULL;
    erd_status st;
    *kept = 0;
    *joint_fitted = 0;
    if (use->ed_refine_passes == 0)
        return ERD_OK;
    erd_fit_options_init(&fo);
    fo.method = ERD_WEDGES_JOINT_LS;
    fo.all_free = use->joint_all_free != 0;
    fo.mmsodd = mm;
    st = fit_se(*mesh, image, &fo, se);
    if (st != ERD_OK)
        return erdp_fail(err, st, "refinement fit: %s", erd_mesh_last_error(*mesh));
    *joint_fitted = 1;
    dens = erdp_malloc_array(a, (size_t)w * h, sizeof *dens);
    if (dens == NULL)
        return erdp_fail(err, ERD_E_NOMEM, "out of memory");
    {
        /* extra = round(oversample * error-diffusion points), within the image */
        double e = floor(use->ed_refine_oversample * (double)(n - nfixed) + 0.5);
        double room = (double)w * (double)h - (double)n;
        extra = e > room ? (uint32_t)room : (uint32_t)e;
    }
    for (pass = 0; pass < use->ed_refine_passes; pass++) {
        erd_mesh *next = NULL;
        int32_t *xy = NULL;
        erdp_grid g2;
        g2.level = NULL;
        st = erdp_refine_density(*mesh, image, mm, use->ed_refine_weight,
                                 use->ed_refine_radius, a, dens);
        if (st == ERD_OK)
            st = sample_set(dens, w, h, use, sp, fixed, nfixed, segs, nsegs, n + extra, a, &xy,
                            &nd, &np, &g2);
        if (st != ERD_OK) {
            erdp_fail(err, st, "refinement: error diffusion failed");
            break;
        }
        *passes += np;
        if (extra > 0) {
            st = oversampled_set(image, &fo, n + extra, nd, extra, nsegs, segs, a, &xy, err);
            if (st != ERD_OK) {
                erdp_grid_free(&g2, a);
                break;
            }
        }
        st = erd_mesh_create(w, h, erd_image_bits(image), n, xy, nsegs, segs, NULL, &next, err);
        erdp_free(a, xy);
        if (st == ERD_OK) {
            st = fit_se(next, image, &fo, &se2);
            if (st != ERD_OK)
                erdp_fail(err, st, "refinement fit: %s", erd_mesh_last_error(next));
        }
        if (st != ERD_OK) {
            erd_mesh_destroy(next);
            erdp_grid_free(&g2, a);
            break;
        }
        if (se2 >= *se) { /* no better: keep the current set and stop */
            erd_mesh_destroy(next);
            erdp_grid_free(&g2, a);
            break;
        }
        erd_mesh_destroy(*mesh);
        *mesh = next;
        *se = se2;
        erdp_grid_free(grid, a);
        *grid = g2;
        (*kept)++;
    }
    erdp_free(a, dens);
    return st;
}

erd_status erd_generate_with_report(const erd_image *image, const erd_generate_options *o,
                                    erd_mesh **out, erd_generate_report *report,
                                    erd_error *err)
{
    erd_generate_options use;
    erd_allocator a;
    erdp_mmsodd_params mp;
    erdp_sample_params sp;
    erdp_pslg g;
    erd_fit_options fo;
    erd_mesh *mesh = NULL;
    float *mm = NULL;
    int32_t cxy[8], *fixed = NULL, *xy = NULL;
    uint32_t *segs = NULL, ncorner, npix, n = 0, nfixed, nsegs = 0, ndist = 0, passes = 0;
    uint32_t w, h, bits, kept = 0;
    uint64_t se = 0;
    int joint_fitted = 0;
    size_t np;
    erdp_grid grid;
    erd_status st;

    memset(&g, 0, sizeof g);
    grid.level = NULL;
    if (image == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "image and out must not be NULL");
    if (report != NULL && report->size < sizeof *report) /* 0.1 is the smallest layout */
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "report not initialised (call erd_generate_report_init)");
    if (erd_image_channels(image) != 1)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "image has %u channels; only grey is modelled",
                         erd_image_channels(image));
    st = resolve_options(o, &use, err);
    if (st != ERD_OK)
        return st;
    w = erd_image_width(image);
    h = erd_image_height(image);
    bits = erd_image_bits(image);
    if (use.value_step > (1u << bits))
        return erdp_fail(err, ERD_E_INVALID_ARG, "value_step %u exceeds 2^%u", use.value_step,
                         bits);
    if (erdp_mul_overflow(w, h, &np) || np > UINT32_MAX)
        return erdp_fail(err, ERD_E_LIMIT, "image of %ux%u pixels is too large", w, h);
    npix = (uint32_t)np;
    ncorner = corners(w, h, cxy);
    st = target_size(&use, npix, ncorner, &n, err);
    if (st != ERD_OK)
        return st;
    erdp_allocator_resolve(NULL, &a);

    if (use.point_selection == 3 && use.method != ERD_METHOD_ED && w >= 2 && h >= 2) {
        erd_generate_report r;
        st = erdp_generate_by_bytes(image, &use, n, out, &r, err);
        if (st == ERD_OK && report != NULL)
            (void)erdp_output_write(report, &r, sizeof r, sizeof r); /* size checked above */
        return st;
    }
    if (use.method != ERD_METHOD_ED && w >= 2 && h >= 2 &&
        (use.point_selection == 2 ||
         (use.point_selection == 0 && use.method == ERD_METHOD_JOINT))) {
        st = erdp_greedy_mesh(image, &use, n, &a, &mesh, &nfixed, &nsegs, err);
        if (st != ERD_OK)
            goto done;
        goto values;
    }

    erdp_mmsodd_params_default(&mp);
    mp.binomial_taps = use.mmsodd_taps;
    mp.symmetric_ext = use.mmsodd_symmetric != 0;
    st = erdp_mmsodd(image, &mp, &a, &mm);
    if (st != ERD_OK) {
        erdp_fail(err, st, "MMSODD map failed");
        goto done;
    }

    /* Fixed points: the corners, then the polyline vertices. Constraints
     * need a 2-D domain and a method that uses them. */
    nfixed = ncorner;
    if (use.method != ERD_METHOD_ED && w >= 2 && h >= 2) {
        erdp_edge_params ep;
        uint32_t maxp;
        erdp_generate_edge_params(&use, bits, &ep);
        maxp = erdp_pslg_budget(&ep, n);
        if (maxp > 0) {
            st = erdp_extract_pslg(image, &ep, maxp, &a, &g);
            if (st == ERD_OK)
                st = erdp_pslg_trim_border(&g, w, h, n, &a);
            if (st != ERD_OK) {
                erdp_fail(err, st, "edge polylines failed");
                goto done;
            }
        }
        nfixed += g.npoints;
        nsegs = g.nsegs;
    }
    fixed = erdp_malloc_array(&a, nfixed, 2 * sizeof(int32_t));
    segs = erdp_malloc_array(&a, nsegs, 2 * sizeof(uint32_t));
    if (fixed == NULL || segs == NULL) {
        st = erdp_fail(err, ERD_E_NOMEM, "out of memory");
        goto done;
    }
    st = merge_fixed(cxy, ncorner, &g, &a, fixed, segs, &nfixed);
    if (st != ERD_OK) {
        erdp_fail(err, st, "out of memory");
        goto done;
    }

    erdp_ed_params_default(&sp.ed);
    sp.ed.gamma = use.ed_gamma;
    sp.ed.taken_feedback = use.ed_taken_feedback != 0;
    sp.ed.border_n = n; /* the refinement dithers more than n: the cap is n's */
    sp.edge_density_scale = use.edge_density_scale;
    if (nfixed > n) { /* only if the edge stage broke its budget */
        st = erdp_fail(err, ERD_E_INTERNAL, "%u polyline points exceed the budget of %u",
                       nfixed, n);
        goto done;
    }
    st = sample_set(mm, w, h, &use, &sp, fixed, nfixed, segs, nsegs, n, &a, &xy, &ndist,
                    &passes, &grid);
    if (st != ERD_OK) {
        erdp_fail(err, st, "error diffusion failed");
        goto done;
    }
    if (ndist != nfixed) { /* merge_fixed made them distinct */
        st = erdp_fail(err, ERD_E_INTERNAL, "polyline points are not distinct");
        goto done;
    }
    st = erd_mesh_create(w, h, bits, n, xy, nsegs, segs, NULL, &mesh, err);
    if (st != ERD_OK)
        goto done;
    if (erd_mesh_vertex_count(mesh) != n) {
        st = erdp_fail(err, ERD_E_INTERNAL, "mesh has %u vertices, expected %u",
                       erd_mesh_vertex_count(mesh), n);
        goto done;
    }
    if (use.method != ERD_METHOD_ED) {
        st = refine_points(image, &use, mm, &sp, fixed, nfixed, segs, nsegs, n, &a, &mesh,
                           &grid, &kept, &passes, &joint_fitted, &se, err);
        if (st != ERD_OK)
            goto done;
    }
values:
    erd_fit_options_init(&fo);
    fo.method = wedge_method(use.method);
    fo.all_free = use.joint_all_free != 0;
    fo.mmsodd = mm;
    fo.value_step = use.value_step == 0 ? 1 : use.value_step;
    /* the refinement's joint values are final unless a grid is wanted; the
     * squared error only serves the choice of a step (value_step 0) */
    if (!(joint_fitted && use.method == ERD_METHOD_JOINT && fo.value_step == 1))
        st = use.value_step == 0
                 ? fit_se(mesh, image, &fo, &se)
                 : erdp_mesh_fit_core(mesh, image, &fo, NULL, NULL, ERDP_FIT_VALUES_ONLY);
    if (st == ERD_OK && use.value_step == 0) {
        double s = floor(sqrt(RD_STEP_K * (double)se / (double)npix) + 0.5);
        double top = (double)(1u << bits);
        fo.value_step = s < 1.0 ? 1u : s > top ? (uint32_t)top : (uint32_t)s;
        if (fo.value_step > 1)
            st = erd_mesh_fit(mesh, image, &fo);
    }
    if (st != ERD_OK) {
        erdp_fail(err, st, "wedge values: %s", erd_mesh_last_error(mesh));
        goto done;
    }
    if (grid.level != NULL && erdp_mesh_set_grid(mesh, &grid) != ERD_OK) {
        st = erdp_fail(err, ERD_E_NOMEM, "out of memory");
        goto done;
    }
    if (report != NULL) {
        /* Write no more than the caller's struct holds (it may be older). */
        erd_generate_report r;
        erd_generate_report_init(&r);
        r.points = n;
        r.initial_points = nfixed;
        r.segments = nsegs;
        r.ed_points = n - nfixed;
        r.ed_passes = passes;
        r.refine_passes = kept;
        r.value_step = fo.value_step;
        (void)erdp_output_write(report, &r, sizeof r, sizeof r); /* size checked above */
    }
    *out = mesh;
    mesh = NULL;
done:
    erd_mesh_destroy(mesh);
    erdp_grid_free(&grid, &a);
    erdp_free(&a, mm);
    erdp_free(&a, fixed);
    erdp_free(&a, segs);
    erdp_free(&a, xy);
    erdp_pslg_free(&g, &a);
    return st;
}

erd_status erd_generate(const erd_image *image, const erd_generate_options *o,
                        erd_mesh **out, erd_error *err)
{
    return erd_generate_with_report(image, o, out, NULL, err);
}
