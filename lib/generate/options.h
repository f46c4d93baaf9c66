/*
 * The generator's options resolved for one call: the user's choices from
 * erd_generate_options and every tuning option, from the preset's defaults
 * and the overrides set by name. The table of tuning options (names, ranges,
 * defaults) is options.c; it is the one place that knows them.
 */
#ifndef ERDP_GENERATE_OPTIONS_H
#define ERDP_GENERATE_OPTIONS_H

#include "util/util.h"

typedef struct erdp_gen_config {
    /* the stable fields */
    uint32_t points;
    double density;
    erd_generate_method method;
    erd_generate_preset preset;
    uint32_t value_step;
    erd_allocator alloc; /* resolved: never NULL functions */

    /* edge detector and polylines (ignored by ERD_METHOD_ED) */
    double edge_sigma;
    double edge_high;       /* fraction of the peak 2^bits - 1 */
    double edge_low_ratio;
    uint32_t edge_min_length;
    double dp_tolerance;
    double edge_budget;

    /* density and error diffusion */
    uint32_t mmsodd_taps;
    int mmsodd_symmetric;
    double ed_gamma;
    double edge_density_scale;
    int ed_taken_feedback;

    /* wedge values */
    int joint_all_free;
    double chroma_step_ratio;  /* colour: Co, Cg grid step over the luma step */
    int colour_edges;          /* colour: edges from every channel (Di Zenzo) */
    int colour_density;        /* colour: MMSODD of every channel (error diffusion) */
    int greedy_colour;         /* colour: greedy insertion on every channel's error */
    double chroma_rdo;         /* colour: lambda of the chroma values' RD rounding */

    /* error-driven refinement of the point set */
    uint32_t ed_refine_passes;
    double ed_refine_weight;
    uint32_t ed_refine_radius;
    uint32_t ed_grid_block;
    double ed_refine_oversample;

    /* point selection: ERDP_POINTS_*, and greedy insertion's parameters */
    uint32_t point_selection;
    double greedy_edge_share;
    double greedy_oversample;
    double greedy_edge_dist;
    uint32_t greedy_sweeps;

    /* threads for the parts that run in parallel (0: every core) */
    uint32_t threads;
} erdp_gen_config;

/* point_selection values. */
#define ERDP_POINTS_AUTO 0   /* greedy for ERD_METHOD_JOINT, error diffusion otherwise */
#define ERDP_POINTS_ED 1     /* error diffusion (the paper's pipeline) */
#define ERDP_POINTS_GREEDY 2 /* greedy insertion and thinning */
#define ERDP_POINTS_BYTES 3  /* both, each encoded; the better per byte */

/* Validate `o` (NULL: the defaults) and resolve it into `c`. ERD_OK, or
 * ERD_E_INVALID_ARG with the reason in err. */
erd_status erdp_gen_config_resolve(const erd_generate_options *o, erdp_gen_config *c,
                                   erd_error *err);

/* 1 when tuning option `name` has an override in `o` (set by name), 0 when
 * it takes the preset's default (or `o` or the name is bad). */
int erdp_generate_option_is_set(const erd_generate_options *o, const char *name);

/* Parse a decimal number in the C locale's syntax whatever the current
 * locale: [+-] digits [. digits] [(e|E) [+-] digits], or ". digits". The
 * result is the correctly rounded double when the significand has at most
 * 15 digits and the decimal exponent lies in -22..22 (every value a tuning
 * option takes), else the nearest double within a few units in the last
 * place. 0 on success, -1 for malformed text or an infinite result. */
int erdp_parse_number(const char *s, double *out);

#endif
