#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char *cli_tool_name = "erd";

void cli_error(const char *what, const char *reason)
{
    if (what != NULL)
        fprintf(stderr, "%s: %s: %s\n", cli_tool_name, what, reason);
    else
        fprintf(stderr, "%s: %s\n", cli_tool_name, reason);
}

int cli_status_error(const char *what, erd_status st, const erd_error *err)
{
    const char *reason = erd_status_string(st);
    if (err != NULL && err->status == st && err->message[0] != '\0') {
        if (what != NULL)
            fprintf(stderr, "%s: %s: %s: %s\n", cli_tool_name, what, reason, err->message);
        else
            fprintf(stderr, "%s: %s: %s\n", cli_tool_name, reason, err->message);
    } else {
        cli_error(what, reason);
    }
    return 1;
}

void cli_print_version(void)
{
    printf("%s (liberd %s)\n", cli_tool_name, erd_version_string());
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= 0.0))
        return -1;
    *out = v;
    return 0;
}

int cli_parse_uint(const char *s, unsigned long min, unsigned long max, unsigned long *out)
{
    char *end;
    unsigned long v;
    if (*s < '0' || *s > '9')
        return -1;
    errno = 0;
    v = strtoul(s, &end, 10);
    if (errno != 0 || *end != '\0' || v < min || v > max)
        return -1;
    *out = v;
    return 0;
}

int cli_set_generate_option(erd_generate_options *o, const char *arg)
{
    const char *eq = strchr(arg, '=');
    double v;
    size_t n;
    if (eq == NULL || cli_parse_double(eq + 1, &v) != 0 || !(v <= 4294967295.0))
        return -1; /* the integer fields must not overflow the conversion */
    n = (size_t)(eq - arg);
#define OPT(name, expr)                                                                        \
    if (n == strlen(#name) && strncmp(arg, #name, n) == 0) {                                   \
        expr;                                                                                  \
        return 0;                                                                              \
    }
    OPT(edge_sigma, o->edge_sigma = v)
    OPT(edge_high, o->edge_high = v)
    OPT(edge_low_ratio, o->edge_low_ratio = v)
    OPT(edge_min_length, o->edge_min_length = (uint32_t)v)
    OPT(dp_tolerance, o->dp_tolerance = v)
    OPT(edge_budget, o->edge_budget = v)
    OPT(mmsodd_taps, o->mmsodd_taps = (uint32_t)v)
    OPT(mmsodd_symmetric, o->mmsodd_symmetric = (int)v)
    OPT(ed_gamma, o->ed_gamma = v)
    OPT(edge_density_scale, o->edge_density_scale = v)
    OPT(ed_taken_feedback, o->ed_taken_feedback = (int)v)
    OPT(joint_all_free, o->joint_all_free = (int)v)
    OPT(ed_refine_passes, o->ed_refine_passes = (uint32_t)v)
    OPT(ed_refine_weight, o->ed_refine_weight = v)
    OPT(ed_refine_radius, o->ed_refine_radius = (uint32_t)v)
    OPT(ed_refine_oversample, o->ed_refine_oversample = v)
    OPT(value_step, o->value_step = (uint32_t)v)
    OPT(ed_grid_block, o->ed_grid_block = (uint32_t)v)
    OPT(point_selection, o->point_selection = (int)v)
    OPT(greedy_edge_share, o->greedy_edge_share = v)
    OPT(greedy_oversample, o->greedy_oversample = v)
    OPT(greedy_edge_dist, o->greedy_edge_dist = v)
    OPT(greedy_sweeps, o->greedy_sweeps = (uint32_t)v)
#undef OPT
    return -1;
}
