/*
 * erd_generate_options: the presets, the tuning options by name, and their
 * resolution into one erdp_gen_config per call.
 *
 * Every tuning option is one row of `knobs` below: its name, kind, range,
 * the defaults of both presets and where it lives in erdp_gen_config. The
 * reasons and measurements behind the defaults are in docs/tuning.md; the
 * row order is the order erd_generate_option_info() lists them in.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "analysis/mmsodd.h"
#include "generate/options.h"

#define DEF_DENSITY 0.02

typedef enum knob_rule {
    RULE_RANGE = 0, /* [min, max] with the exclusive flags */
    RULE_ODD,       /* and odd */
    RULE_GRID_BLOCK /* 0 or a power of two 4..64 */
} knob_rule;

typedef struct knob {
    const char *name;
    erd_option_kind kind;
    double min, max;
    uint32_t flags;
    knob_rule rule;
    double def_mesh, def_codec;
    size_t offset; /* in erdp_gen_config */
    const char *description;
} knob;

#define CFG(field) offsetof(erdp_gen_config, field)
#define OPEN_MIN ERD_OPTION_MIN_EXCLUSIVE

static const knob knobs[] = {
    {"edge_sigma", ERD_OPTION_REAL, 0.0, 20.0, OPEN_MIN, RULE_RANGE, 1.5, 1.5, CFG(edge_sigma),
     "Gaussian sigma of the edge detector, in pixels"},
    {"edge_high", ERD_OPTION_REAL, 0.0, 1.0, OPEN_MIN, RULE_RANGE, 0.05, 0.05, CFG(edge_high),
     "high hysteresis threshold as a step height, a fraction of the peak 2^bits - 1"},
    {"edge_low_ratio", ERD_OPTION_REAL, 0.0, 1.0, OPEN_MIN, RULE_RANGE, 0.4, 0.4,
     CFG(edge_low_ratio), "low hysteresis threshold as a fraction of the high one"},
    {"edge_min_length", ERD_OPTION_INTEGER, 0.0, 4294967295.0, 0, RULE_RANGE, 10.0, 10.0,
     CFG(edge_min_length), "edge chains shorter than this many pixels are dropped"},
    {"dp_tolerance", ERD_OPTION_REAL, 0.0, 100.0, 0, RULE_RANGE, 1.0, 1.0, CFG(dp_tolerance),
     "Douglas-Peucker tolerance of the polylines, in pixels"},
    {"edge_budget", ERD_OPTION_REAL, 0.0, 1.0, OPEN_MIN, RULE_RANGE, 0.85, 0.15,
     CFG(edge_budget), "largest share of the N points that polyline vertices may take"},
    {"mmsodd_taps", ERD_OPTION_INTEGER, 1.0, (double)ERDP_MMSODD_MAX_TAPS, 0, RULE_ODD, 5.0,
     5.0, CFG(mmsodd_taps), "length of the binomial smoothing before the MMSODD density"},
    {"mmsodd_symmetric", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(mmsodd_symmetric),
     "1: the MMSODD filters extend the image symmetrically; 0: with zeros (which sees an "
     "edge along the image border)"},
    {"ed_gamma", ERD_OPTION_REAL, 0.0, 10.0, OPEN_MIN, RULE_RANGE, 1.0, 1.0, CFG(ed_gamma),
     "exponent applied to the density before error diffusion"},
    {"edge_density_scale", ERD_OPTION_REAL, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(edge_density_scale),
     "density multiplier for pixels within about a pixel of a constrained segment"},
    {"ed_taken_feedback", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(ed_taken_feedback),
     "1: fixed vertices take part in the dither as chosen points; 0: they are skipped"},
    {"joint_all_free", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(joint_all_free),
     "joint method: 1 every wedge value is free; 0 only those of multi-wedge vertices"},
    {"ed_refine_passes", ERD_OPTION_INTEGER, 0.0, 8.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(ed_refine_passes),
     "error-driven refinement passes of the point set (0: off; ignored by method ed)"},
    {"ed_refine_weight", ERD_OPTION_REAL, 0.0, 100.0, 0, RULE_RANGE, 0.5, 4.0,
     CFG(ed_refine_weight),
     "weight of the first mesh's local squared error added to the density"},
    {"ed_refine_radius", ERD_OPTION_INTEGER, 0.0, 64.0, 0, RULE_RANGE, 6.0, 3.0,
     CFG(ed_refine_radius), "radius in pixels of the box that averages that error"},
    {"ed_grid_block", ERD_OPTION_INTEGER, 0.0, 64.0, 0, RULE_GRID_BLOCK, 0.0, 16.0,
     CFG(ed_grid_block),
     "0: dither every pixel's density; 4..64: a density grid of blocks of that many "
     "pixels, which a file stores instead of the points"},
    {"ed_refine_oversample", ERD_OPTION_REAL, 0.0, 4.0, 0, RULE_RANGE, 2.0, 0.0,
     CFG(ed_refine_oversample),
     "extra points the refinement dithers, as a multiple of the error-diffusion points, "
     "then decimates back to N"},
    {"point_selection", ERD_OPTION_INTEGER, 0.0, 3.0, 0, RULE_RANGE, 0.0, 3.0,
     CFG(point_selection),
     "0: greedy insertion for the joint method, error diffusion for the others; 1: error "
     "diffusion; 2: greedy insertion; 3: both, each encoded, keeping the better per byte"},
    {"greedy_edge_share", ERD_OPTION_REAL, 0.0, 1.0, 0, RULE_RANGE, 0.5, 0.5,
     CFG(greedy_edge_share),
     "greedy insertion: largest share of N the strongest edge polylines take first"},
    {"greedy_oversample", ERD_OPTION_REAL, 0.0, 4.0, 0, RULE_RANGE, 1.5, 1.5,
     CFG(greedy_oversample),
     "greedy insertion: insert (1 + this) N points, then thin the surplus away"},
    {"greedy_edge_dist", ERD_OPTION_REAL, 0.0, 16.0, 0, RULE_RANGE, 1.0, 0.0,
     CFG(greedy_edge_dist),
     "greedy insertion: within this distance of a further polyline segment, insert the "
     "segment instead of the point (0: off)"},
    {"greedy_sweeps", ERD_OPTION_INTEGER, 0.0, 8.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(greedy_sweeps),
     "greedy insertion: sweeps of the local value update after each insertion or removal"},
    {"chroma_step_ratio", ERD_OPTION_REAL, 0.25, 16.0, 0, RULE_RANGE, 1.0, 1.0,
     CFG(chroma_step_ratio),
     "colour images: the chroma (Co, Cg) value grid step is the largest power of two at "
     "most this times the luma step (powers of two keep neutral chroma on the grid)"},
    {"colour_edges", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0, CFG(colour_edges),
     "colour images: detect edges on every channel (Di Zenzo's colour gradient) instead of "
     "on the geometry plane alone"},
    {"colour_density", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 0.0, 0.0, CFG(colour_density),
     "colour images (with colour_edges): error diffusion's density adds the MMSODD of the "
     "chroma and alpha planes to the geometry plane's"},
    {"greedy_colour", ERD_OPTION_BOOLEAN, 0.0, 1.0, 0, RULE_RANGE, 1.0, 1.0, CFG(greedy_colour),
     "colour images: greedy insertion and thinning follow the error of every channel (Y, "
     "Co, Cg, alpha, weighted by their cost in R, G, B), not of the geometry plane alone"},
    {"chroma_rdo", ERD_OPTION_REAL, 0.0, 64.0, 0, RULE_RANGE, 0.0, 4.0, CFG(chroma_rdo),
     "colour images: lambda of the rate-distortion rounding of the chroma values towards "
     "the file's prediction, in squared steps per bit (0: off)"},
    {"threads", ERD_OPTION_INTEGER, 0.0, 64.0, 0, RULE_RANGE, 1.0, 1.0, CFG(threads),
     "threads for the parts that run in parallel, 0: every core (the mesh is the same for "
     "every count; with more than 1 the allocator is called from several threads at once)"},
};

#define NKNOBS (sizeof knobs / sizeof knobs[0])

static const char *knob_constraint(const knob *k)
{
    switch (k->rule) {
    case RULE_ODD:
        return "odd";
    case RULE_GRID_BLOCK:
        return "0, 4, 8, 16, 32 or 64";
    case RULE_RANGE:
    default:
        return "";
    }
}

static int knob_find(const char *name)
{
    size_t i;
    for (i = 0; i < NKNOBS; i++)
        if (strcmp(knobs[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* 0 when v is a valid value of k, else -1 with the reason in err. */
static int knob_check(const knob *k, double v, erd_error *err)
{
    int ok = v == v && (k->flags & ERD_OPTION_MIN_EXCLUSIVE ? v > k->min : v >= k->min) &&
             (k->flags & ERD_OPTION_MAX_EXCLUSIVE ? v < k->max : v <= k->max);
    if (ok && k->kind != ERD_OPTION_REAL && floor(v) != v)
        ok = 0;
    if (ok && k->rule == RULE_ODD && fmod(v, 2.0) != 1.0)
        ok = 0;
    if (ok && k->rule == RULE_GRID_BLOCK && v != 0.0 && v != 4.0 && v != 8.0 && v != 16.0 &&
        v != 32.0 && v != 64.0)
        ok = 0;
    if (ok)
        return 0;
    if (k->rule == RULE_ODD)
        erdp_fail(err, ERD_E_INVALID_ARG, "%s: %.10g is not an odd integer in %.10g..%.10g",
                  k->name, v, k->min, k->max);
    else if (k->rule == RULE_GRID_BLOCK)
        erdp_fail(err, ERD_E_INVALID_ARG, "%s: %.10g is not one of %s", k->name, v,
                  knob_constraint(k));
    else if (k->kind == ERD_OPTION_BOOLEAN)
        erdp_fail(err, ERD_E_INVALID_ARG, "%s: %.10g is not 0 or 1", k->name, v);
    else
        erdp_fail(err, ERD_E_INVALID_ARG, "%s: %.10g is not %s in %c%.10g, %.10g%c", k->name,
                  v, k->kind == ERD_OPTION_INTEGER ? "an integer" : "a number",
                  k->flags & ERD_OPTION_MIN_EXCLUSIVE ? '(' : '[', k->min, k->max,
                  k->flags & ERD_OPTION_MAX_EXCLUSIVE ? ')' : ']');
    return -1;
}

static void knob_store(const knob *k, erdp_gen_config *c, double v)
{
    unsigned char *p = (unsigned char *)c + k->offset;
    if (k->kind == ERD_OPTION_REAL) {
        memcpy(p, &v, sizeof v);
    } else if (k->kind == ERD_OPTION_BOOLEAN) {
        int b = v != 0.0;
        memcpy(p, &b, sizeof b);
    } else {
        uint32_t u = (uint32_t)v; /* range-checked: fits */
        memcpy(p, &u, sizeof u);
    }
}

static double knob_default(const knob *k, erd_generate_preset preset)
{
    return preset == ERD_PRESET_CODEC ? k->def_codec : k->def_mesh;
}

void erd_generate_options_init(erd_generate_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->points = 0;
    o->density = DEF_DENSITY;
    o->method = ERD_METHOD_JOINT;
    o->preset = ERD_PRESET_MESH;
    o->value_step = 1;
    o->alloc = NULL;
    o->tuning_count = 0;
}

void erd_generate_options_init_codec(erd_generate_options *o)
{
    if (o == NULL)
        return;
    erd_generate_options_init(o);
    o->preset = ERD_PRESET_CODEC;
    o->value_step = 0;
}

/* The caller's struct is one this library can read: the full 0.1 layout
 * (the first released), every override well-formed. */
static int options_ok(const erd_generate_options *o)
{
    uint32_t i;
    if (o->size < sizeof *o || o->tuning_count > ERD_GENERATE_MAX_TUNING)
        return 0;
    for (i = 0; i < o->tuning_count; i++)
        if (o->tuning[i].key >= NKNOBS || o->tuning[i].reserved != 0)
            return 0;
    return 1;
}

erd_status erd_generate_options_set_number(erd_generate_options *o, const char *name,
                                           double value, erd_error *err)
{
    uint32_t i;
    int k;
    if (o == NULL || name == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL options or name");
    if (!options_ok(o))
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "options not initialised (use erd_generate_options_init)");
    k = knob_find(name);
    if (k < 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown option '%s'", name);
    if (knob_check(&knobs[k], value, err) != 0)
        return ERD_E_INVALID_ARG;
    for (i = 0; i < o->tuning_count; i++)
        if (o->tuning[i].key == (uint32_t)k) {
            o->tuning[i].value = value;
            return ERD_OK;
        }
    if (o->tuning_count == ERD_GENERATE_MAX_TUNING)
        return erdp_fail(err, ERD_E_LIMIT, "more than %u options set",
                         (unsigned)ERD_GENERATE_MAX_TUNING);
    o->tuning[o->tuning_count].key = (uint32_t)k;
    o->tuning[o->tuning_count].reserved = 0;
    o->tuning[o->tuning_count].value = value;
    o->tuning_count++;
    return ERD_OK;
}

erd_status erd_generate_options_set(erd_generate_options *o, const char *name,
                                    const char *value, erd_error *err)
{
    double v;
    int k;
    if (o == NULL || name == NULL || value == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL options, name or value");
    k = knob_find(name);
    if (k >= 0 && knobs[k].kind == ERD_OPTION_BOOLEAN &&
        (strcmp(value, "true") == 0 || strcmp(value, "false") == 0))
        v = value[0] == 't' ? 1.0 : 0.0;
    else if (erdp_parse_number(value, &v) != 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "%s: '%s' is not a number", name, value);
    return erd_generate_options_set_number(o, name, v, err);
}

int erdp_generate_option_is_set(const erd_generate_options *o, const char *name)
{
    uint32_t i;
    int k = knob_find(name);
    if (o == NULL || k < 0 || !options_ok(o))
        return 0;
    for (i = 0; i < o->tuning_count; i++)
        if (o->tuning[i].key == (uint32_t)k)
            return 1;
    return 0;
}

erd_status erd_generate_options_get(const erd_generate_options *o, const char *name,
                                    double *value, erd_error *err)
{
    uint32_t i;
    int k;
    if (o == NULL || name == NULL || value == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL options, name or value");
    if (!options_ok(o))
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "options not initialised (use erd_generate_options_init)");
    k = knob_find(name);
    if (k < 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown option '%s'", name);
    *value = knob_default(&knobs[k], o->preset);
    for (i = 0; i < o->tuning_count; i++)
        if (o->tuning[i].key == (uint32_t)k)
            *value = o->tuning[i].value;
    return ERD_OK;
}

uint32_t erd_generate_option_count(void)
{
    return (uint32_t)NKNOBS;
}

erd_status erd_generate_option_info(uint32_t index, erd_option_info *info)
{
    erd_option_info r;
    const knob *k;
    if (info == NULL || index >= NKNOBS || info->size < sizeof r)
        return ERD_E_INVALID_ARG;
    k = &knobs[index];
    memset(&r, 0, sizeof r);
    r.size = sizeof r;
    r.name = k->name;
    r.description = k->description;
    r.kind = k->kind;
    r.min = k->min;
    r.max = k->max;
    r.flags = k->flags;
    r.constraint = knob_constraint(k);
    r.default_mesh = k->def_mesh;
    r.default_codec = k->def_codec;
    return erdp_output_write(info, &r, sizeof r, sizeof r);
}

erd_status erdp_gen_config_resolve(const erd_generate_options *o, erdp_gen_config *c,
                                   erd_error *err)
{
    erd_generate_options def;
    size_t i;
    if (o == NULL) {
        erd_generate_options_init(&def);
        o = &def;
    }
    if (!options_ok(o))
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "options size %zu is too small or the tuning list is damaged (use "
                         "erd_generate_options_init)", o->size);
    if (o->preset != ERD_PRESET_MESH && o->preset != ERD_PRESET_CODEC)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown preset %d", (int)o->preset);
    if ((int)o->method < ERD_METHOD_JOINT || (int)o->method > ERD_METHOD_ED)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown method %d", (int)o->method);
    if (o->points == 0 && !(o->density > 0.0 && o->density <= 1.0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "density %g is not in (0, 1]", o->density);
    memset(c, 0, sizeof *c);
    if (erdp_allocator_resolve(o->alloc, &c->alloc) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "allocator sets alloc without realloc and free");
    c->points = o->points;
    c->density = o->density;
    c->method = o->method;
    c->preset = o->preset;
    c->value_step = o->value_step;
    for (i = 0; i < NKNOBS; i++)
        knob_store(&knobs[i], c, knob_default(&knobs[i], o->preset));
    for (i = 0; i < o->tuning_count; i++) {
        const knob *k = &knobs[o->tuning[i].key];
        if (knob_check(k, o->tuning[i].value, err) != 0)
            return ERD_E_INVALID_ARG;
        knob_store(k, c, o->tuning[i].value);
    }
    return ERD_OK;
}

/* ------------------------------------------------------------- numbers */

int erdp_parse_number(const char *s, double *out)
{
    /* Exact powers of ten: every one up to 1e22 is a double. */
    static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    uint64_t mant = 0;
    int neg = 0, sig = 0, any = 0;
    long e10 = 0, ex = 0;
    double v;
    if (s == NULL || out == NULL)
        return -1;
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    for (; *s >= '0' && *s <= '9'; s++, any = 1) {
        if (sig < 19) {
            mant = mant * 10u + (uint64_t)(*s - '0');
            sig += mant != 0;
        } else {
            e10++; /* a digit beyond the 19 kept */
        }
    }
    if (*s == '.') {
        for (s++; *s >= '0' && *s <= '9'; s++, any = 1) {
            if (sig < 19) {
                mant = mant * 10u + (uint64_t)(*s - '0');
                sig += mant != 0;
                e10--;
            }
        }
    }
    if (!any)
        return -1;
    if (*s == 'e' || *s == 'E') {
        int eneg = 0, edig = 0;
        s++;
        if (*s == '+' || *s == '-')
            eneg = *s++ == '-';
        for (; *s >= '0' && *s <= '9'; s++, edig = 1)
            if (ex < 100000)
                ex = ex * 10 + (*s - '0');
        if (!edig)
            return -1;
        e10 += eneg ? -ex : ex;
    }
    if (*s != '\0')
        return -1;
    if (mant == 0) {
        v = 0.0;
    } else if (mant <= ((uint64_t)1 << 53) && e10 >= -22 && e10 <= 22) {
        /* one correctly rounded operation on exact operands */
        v = e10 >= 0 ? (double)mant * p10[e10] : (double)mant / p10[-e10];
    } else if (e10 > 400) {
        return -1;
    } else if (e10 < -400) {
        v = 0.0;
    } else {
        v = (double)mant * pow(10.0, (double)e10);
    }
    if (!(v <= 1.7976931348623157e308))
        return -1;
    *out = neg ? -v : v;
    return 0;
}
