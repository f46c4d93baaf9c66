/*
 * erd_generate(): target size, and the pipeline of generate.h.
 *
 * Two point selections (point_selection, generate.h): greedy insertion and
 * thinning (greedy.c), the default of the joint method, and the paper's
 * error-diffusion pipeline (below), the default of the others; the codec
 * preset keeps the better per byte of both (choose.c). With error diffusion
 * every method builds the same point set and triangulation (ED aside) and
 * differs only in the wedge values, so comparisons between methods measure
 * the wedge values alone (the paper's Fig. 7 makes the same point). The
 * options and their defaults are options.c; the measurements behind the
 * defaults and the constants below are docs/tuning.md.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "analysis/mmsodd.h"
#include "analysis/polylines.h"
#include "fit/fit.h"
#include "generate/border.h"
#include "generate/choose.h"
#include "generate/colour.h"
#include "generate/decimate.h"
#include "generate/generate_impl.h"
#include "generate/greedy.h"
#include "generate/refine.h"
#include "generate/sample.h"
#include "image/image_impl.h"
#include "model/colour.h"
#include "model/mesh_impl.h"
#include "model/span.h"

/* value_step 0: s = round(sqrt(RD_STEP_K * MSE)) of the step-1 mesh, fitted
 * to the rate-distortion fronts of the tuning images (docs/tuning.md 6.1). */
#define RD_STEP_K 2.4
/* Rounds of decimation batches: every batch drops at least the point it
 * ranks first (and in practice far more), so this bound only turns a
 * runaway into a clean error. */
#define MAX_DECIMATE_ROUNDS 64u
/* The first round drops at most this share of the surplus, the next ones
 * the rest, each on a refit of the points the round before kept: the
 * significances of the last points to go are then measured without the
 * first ones (docs/tuning.md 5.4). */
#define DECIMATE_FIRST_SHARE (2.0 / 3.0)
/* CG tolerance of the oversampled fits: the significances need the values
 * to well under one grey level, not to 1e-10 (docs/tuning.md 5.5). */
#define DECIMATE_CG_TOLERANCE 1e-3

/* The MMSODD density: made when first needed and freed while the fits that
 * set the encoder's peak run; they read the few values their line-search
 * fallback needs made again, bit for bit (erdp_mmsodd_at). */
typedef struct gen_mm {
    const erd_image *image;
    erdp_mmsodd_params mp;
    int colour;                /* add the colour planes' weighted maps */
    const erd_allocator *a;
    float *map;                /* NULL while released */
    erdp_mm_source source;     /* for the fits: values of the map */
} gen_mm;

/* What every stage of one erd_generate call shares. */
typedef struct gen_ctx {
    const erd_image *image;
    const erdp_gen_config *cfg;
    const erd_allocator *a;
    uint32_t w, h, bits;
    uint32_t n;                /* the target size N */
    struct gen_mm *mm;         /* the MMSODD density */
    erdp_sample_params sp;
    erdp_fixed_set fixed;      /* the corners, then the distinct polyline vertices */
    erd_error *err;
} gen_ctx;

/* Colour (the geometry plane of a colour image, colour.c): add to the
 * geometry plane's MMSODD that of every further plane of Y, Co, Cg (and
 * alpha), weighted by what their errors cost in R, G, B relative to luma's
 * (formats/raster.md 6: Co 2/3, Cg 1) and alpha 1, so that error diffusion
 * also puts points where the colour bends. Planes without curvature add
 * exactly 0: a grey image keeps its density. */
static erd_status add_colour_density(const erd_image *geo, const erdp_mmsodd_params *mp,
                                     const erd_allocator *a, float *mm)
{
    const erd_image *src = geo->colour_source;
    size_t npix = (size_t)src->width * src->height, i;
    erd_image *plane = NULL;
    erd_status st;
    uint32_t c;
    st = erd_image_create(src->width, src->height, 1, src->bits, a, &plane);
    for (c = 1; st == ERD_OK && c < src->channels; c++) {
        float *m2 = NULL;
        double wc = erdp_colour_weight(src->channels, c);
        memcpy(plane->data, geo->colour_planes + c * npix, npix * sizeof *plane->data);
        st = erdp_mmsodd(plane, mp, a, &m2);
        if (st == ERD_OK)
            for (i = 0; i < npix; i++)
                mm[i] += (float)(wc * m2[i]);
        erdp_free(a, m2);
    }
    erd_image_destroy(plane);
    return st;
}

/* The map, made if it was released. */
static erd_status mm_make(gen_mm *m)
{
    erd_status st;
    if (m->map != NULL)
        return ERD_OK;
    st = erdp_mmsodd(m->image, &m->mp, m->a, &m->map);
    if (st == ERD_OK && m->colour)
        st = add_colour_density(m->image, &m->mp, m->a, m->map);
    if (st != ERD_OK) {
        erdp_free(m->a, m->map);
        m->map = NULL;
    }
    return st;
}

static void mm_release(gen_mm *m)
{
    erdp_free(m->a, m->map);
    m->map = NULL;
}

/* erdp_mm_source for the fits: the held map's value, else the same value made
 * again from the image (and the colour planes, added as add_colour_density
 * adds them). */
static erd_status mm_at(const void *ctx, uint32_t x, uint32_t y, float *v)
{
    const gen_mm *m = ctx;
    const erd_image *img = m->image;
    uint32_t w = img->width, h = img->height, c;
    float m2;
    erd_status st;
    if (m->map != NULL) {
        *v = m->map[(size_t)y * w + x];
        return ERD_OK;
    }
    st = erdp_mmsodd_at(img->data, w, h, &m->mp, x, y, v);
    for (c = 1; st == ERD_OK && m->colour && c < img->colour_source->channels; c++) {
        double wc = erdp_colour_weight(img->colour_source->channels, c);
        st = erdp_mmsodd_at(img->colour_planes + c * (size_t)w * h, w, h, &m->mp, x, y, &m2);
        if (st == ERD_OK)
            *v += (float)(wc * m2);
    }
    return st;
}

/* Whether error diffusion's points are refined (refine_points). */
static int refines(const erdp_gen_config *c)
{
    return c->method != ERD_METHOD_ED && c->ed_refine_passes > 0;
}

/* A mesh of a candidate point set, with what its fits share. */
typedef struct candidate {
    erd_mesh *mesh;            /* NULL while parked */
    erdp_fit_cache cache;
    erdp_grid grid;            /* the grid its free points were dithered from, or none */
    uint64_t se;               /* squared error of its joint fit, when fitted */
    int joint_fitted;
    int32_t *xy;               /* the points its mesh was made of (mesh_of), n of them */
    uint32_t n;
    uint16_t *parked;          /* the values of a parked mesh */
} candidate;

static void candidate_free(candidate *c, const erd_allocator *a)
{
    erdp_fit_cache_free(&c->cache, a);
    erd_mesh_destroy(c->mesh);
    erdp_grid_free(&c->grid, a);
    erdp_free(a, c->xy);
    erdp_free(a, c->parked);
    memset(c, 0, sizeof *c);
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

static erd_status target_size(const erdp_gen_config *c, uint32_t npix, uint32_t ncorner,
                              uint32_t *n, erd_error *err)
{
    if (c->points != 0) {
        if (c->points < ncorner || c->points > npix)
            return erdp_fail(err, ERD_E_INVALID_ARG,
                             "points %u is not in [%u, %u] (corners .. all pixels)", c->points,
                             ncorner, npix);
        *n = c->points;
        return ERD_OK;
    }
    {
        double v = floor(c->density * (double)npix + 0.5);
        *n = v < (double)ncorner ? ncorner : v > (double)npix ? npix : (uint32_t)v;
    }
    return ERD_OK;
}

void erdp_generate_edge_params(const erdp_gen_config *c, uint32_t bits, erdp_edge_params *ep)
{
    erdp_edge_params_default(ep, bits);
    ep->bits = bits;
    ep->sigma = c->edge_sigma;
    ep->high = c->edge_high * (double)((1u << bits) - 1u);
    ep->low_ratio = c->edge_low_ratio;
    ep->min_chain = c->edge_min_length;
    ep->dp_eps = c->dp_tolerance;
    if (ep->dp_eps_max < ep->dp_eps)
        ep->dp_eps_max = ep->dp_eps;
    ep->budget_fraction = c->edge_budget;
    ep->colour = c->colour_edges;
}

erd_wedge_method erdp_generate_wedge_method(erd_generate_method m)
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

/* The mesh of n points xy with the context's segments (vertex ids as
 * erd_mesh_create numbers them). */
static erd_status mesh_of(const gen_ctx *g, const int32_t *xy, uint32_t n, erd_mesh **out)
{
    erd_mesh_desc d;
    erd_mesh_desc_init(&d);
    d.width = g->w;
    d.height = g->h;
    d.bits = g->bits;
    d.npoints = n;
    d.xy = xy;
    d.nsegments = g->fixed.nsegs;
    d.segments = g->fixed.segs;
    return erd_mesh_create(&d, g->a, out, g->err);
}

/* Park c while another candidate is made and fitted, which is the
 * encoder's peak: keep its values and free the mesh, which mesh_of rebuilds
 * exactly from c->xy (the same call: vertex, face and wedge numbering). */
static erd_status candidate_park(const gen_ctx *g, candidate *c)
{
    uint32_t nw = erd_mesh_wedge_count(c->mesh);
    const uint16_t *v = erd_mesh_channel_values(c->mesh, 0);
    c->parked = erdp_malloc_array(g->a, (size_t)nw + 1, sizeof *c->parked);
    if (c->parked == NULL || v == NULL)
        return erdp_fail(g->err, ERD_E_NOMEM, "out of memory");
    memcpy(c->parked, v, (size_t)nw * sizeof *v);
    erdp_fit_cache_free(&c->cache, g->a);
    erd_mesh_destroy(c->mesh);
    c->mesh = NULL;
    return ERD_OK;
}

static erd_status candidate_unpark(const gen_ctx *g, candidate *c)
{
    erd_status st = mesh_of(g, c->xy, c->n, &c->mesh);
    if (st == ERD_OK && erd_mesh_set_channel_values(c->mesh, 0, c->parked,
                                                    erd_mesh_wedge_count(c->mesh)) != ERD_OK)
        st = erdp_fail(g->err, ERD_E_INTERNAL, "a parked mesh came back different");
    erdp_free(g->a, c->parked);
    c->parked = NULL;
    return st;
}

/* A fit of `mesh` with `fo`, sharing `cache`; *se (optional) receives the
 * exact squared error of the stored values. */
static erd_status fit(const gen_ctx *g, erd_mesh *mesh, const erd_fit_options *fo,
                      erdp_fit_cache *cache, unsigned flags, uint64_t *se)
{
    erd_fit_report rep;
    erd_fit_options f = *fo;
    erd_status st;
    erd_fit_report_init(&rep);
    /* greedy insertion has no map; error diffusion's is NULL while
     * released, and then its source serves */
    f.mmsodd = g->mm != NULL ? g->mm->map : NULL;
    st = erdp_mesh_fit_core(mesh, g->image, 0, &f, se != NULL ? &rep : NULL, NULL,
                            flags | ERDP_FIT_NO_UNROUNDED, cache,
                            g->mm != NULL ? &g->mm->source : NULL);
    if (st != ERD_OK)
        return erdp_fail(g->err, st, "wedge values: %s", erd_mesh_last_error(mesh));
    if (se != NULL)
        *se = rep.se_final;
    return ERD_OK;
}

/* The triangulation of the fixed points and the segments, which every
 * decimation round shares: built once, each round copies it and inserts its
 * free points (the same CDT as erd_mesh_create builds, vertex ids
 * included). */
static erd_status skeleton_create(const gen_ctx *g, const int32_t *xy, uint32_t nfixed,
                                  erd_cdt **out)
{
    erd_cdt *c = NULL;
    uint32_t s;
    erd_status st = erd_cdt_create(g->w, g->h, g->a, &c);
    if (st == ERD_OK) /* distinct points: ids 0..nfixed-1 in order */
        st = erd_cdt_insert_points(c, nfixed, xy, NULL);
    if (st == ERD_DUPLICATE || (st == ERD_OK && erd_cdt_vertex_count(c) != nfixed))
        st = ERD_E_INTERNAL;
    for (s = 0; st == ERD_OK && s < g->fixed.nsegs; s++)
        st = erd_cdt_insert_constraint(c, g->fixed.segs[2 * s], g->fixed.segs[2 * s + 1]);
    if (st != ERD_OK) {
        erd_cdt_destroy(c);
        return erdp_fail(g->err, st, "decimation: the fixed triangulation failed");
    }
    *out = c;
    return ERD_OK;
}

/* The mesh of the skeleton plus the free points xy[nfixed..n), numbered as
 * erd_mesh_create numbers them. */
static erd_status round_mesh(const gen_ctx *g, const erd_cdt *skel, const int32_t *xy,
                             uint32_t n, uint32_t nfixed, erd_mesh **out)
{
    erd_cdt *c = NULL;
    erd_status st = erd_cdt_clone(skel, &c);
    if (st == ERD_OK)
        st = erd_cdt_insert_points(c, n - nfixed, xy + 2 * (size_t)nfixed, NULL);
    if (st == ERD_DUPLICATE || (st == ERD_OK && erd_cdt_vertex_count(c) != n))
        st = ERD_E_INTERNAL; /* the points are distinct */
    if (st == ERD_OK && (st = erd_mesh_adopt_cdt(c, g->bits, g->a, out, g->err)) == ERD_OK)
        return ERD_OK;
    erd_cdt_destroy(c);
    return erdp_fail(g->err, st, "decimation: the round's triangulation failed");
}

/* ps holds an over-complete set of distinct points, the first ps->nfixed
 * fixed: replace its points by the ps->n - drop that rounds of
 * erdp_decimate_points keep, each round on the fitted mesh of the points
 * the round before kept, the first dropping at most DECIMATE_FIRST_SHARE of
 * the drop. */
static erd_status decimate_set(const gen_ctx *g, const erd_fit_options *fo, uint32_t drop,
                               erdp_point_set *ps)
{
    erd_fit_options f = *fo;
    int32_t *kept = erdp_malloc_array(g->a, ps->n, 2 * sizeof *kept);
    erd_status st = kept == NULL ? erdp_fail(g->err, ERD_E_NOMEM, "out of memory") : ERD_OK;
    erd_cdt *skel = NULL;
    uint32_t round, n = ps->n;
    /* first round: at most the first share, and at least one point */
    uint32_t cap = (uint32_t)ceil(DECIMATE_FIRST_SHARE * (double)drop);
    f.refine = 0; /* the significance needs the fitted surface, not its best rounding */
    f.cg_tolerance = DECIMATE_CG_TOLERANCE;
    if (st == ERD_OK)
        st = skeleton_create(g, ps->xy, ps->nfixed, &skel);
    for (round = 0; st == ERD_OK && drop > 0 && round < MAX_DECIMATE_ROUNDS; round++) {
        erd_mesh *m = NULL;
        uint32_t removed = 0, batch = round == 0 && cap < drop ? cap : drop;
        int32_t *swap;
        st = round_mesh(g, skel, ps->xy, n, ps->nfixed, &m);
        if (st == ERD_OK)
            st = fit(g, m, &f, NULL, ERDP_FIT_VALUES_ONLY, NULL);
        if (st == ERD_OK &&
            (st = erdp_decimate_points(m, ps->xy, n, ps->nfixed, batch, g->a, kept,
                                       &removed)) != ERD_OK)
            erdp_fail(g->err, st, "decimation failed");
        erd_mesh_destroy(m);
        if (st == ERD_OK && removed == 0)
            st = erdp_fail(g->err, ERD_E_INTERNAL, "decimation made no progress");
        swap = ps->xy;
        ps->xy = kept;
        kept = swap;
        n -= removed;
        drop -= removed;
    }
    if (st == ERD_OK && drop > 0)
        st = erdp_fail(g->err, ERD_E_INTERNAL, "decimation left %u points", drop);
    ps->n = n;
    erd_cdt_destroy(skel);
    erdp_free(g->a, kept);
    return st;
}

/* One refinement pass: from the density of `cur`'s error, the next point set
 * (oversampled by `extra` points and decimated back to N), its mesh and
 * joint fit, in *next. The density (a float a pixel) lives only until the
 * points are drawn, so that the fit after it, the encoder's peak, does not
 * hold it. */
static erd_status refine_pass(const gen_ctx *g, candidate *cur, const erd_fit_options *fo,
                              uint32_t extra, candidate *next, uint32_t *passes)
{
    const erdp_gen_config *c = g->cfg;
    erdp_point_set ps;
    float *dens = NULL;
    erd_status st;
    /* cur's wedge graph is not needed to draw the next points; the MMSODD
     * map becomes the density in place (a later pass makes it again) */
    erdp_fit_cache_free(&cur->cache, g->a);
    st = mm_make(g->mm);
    if (st == ERD_OK) {
        dens = g->mm->map;
        g->mm->map = NULL;
        st = erdp_refine_density(cur->mesh, g->image, dens, c->ed_refine_weight,
                                 c->ed_refine_radius, g->a, dens);
    }
    /* cur's mesh would sit beside next's through its fit: parked, it is
     * rebuilt only when next loses, once a refinement */
    if (st == ERD_OK)
        st = candidate_park(g, cur);
    if (st == ERD_OK) /* the density goes as soon as it is read */
        st = erdp_sample_points_consume(dens, g->w, g->h, &g->sp, &g->fixed, g->n + extra,
                                        g->a, &ps);
    else
        erdp_free(g->a, dens);
    if (st == ERD_E_NOMEM)
        return erdp_fail(g->err, st, "out of memory");
    if (st != ERD_OK)
        return erdp_fail(g->err, st, "refinement: error diffusion failed");
    *passes += ps.passes;
    if (extra > 0)
        st = decimate_set(g, fo, extra, &ps);
    if (st == ERD_OK)
        st = mesh_of(g, ps.xy, ps.n, &next->mesh);
    if (st == ERD_OK)
        st = fit(g, next->mesh, fo, &next->cache, 0, &next->se);
    next->joint_fitted = st == ERD_OK;
    next->grid = ps.grid;
    ps.grid.level = NULL; /* now next's */
    next->xy = ps.xy;
    next->n = ps.n;
    ps.xy = NULL;
    erdp_point_set_free(&ps, g->a);
    return st;
}

/* Error-driven refinement of the error-diffusion points (ed_refine_passes in
 * generate.h): each pass replaces *best when its joint fit is better; the
 * first pass that is not ends the refinement. *best ends joint-fitted.
 * *kept receives the passes kept. */
static erd_status refine_points(const gen_ctx *g, candidate *best, uint32_t *kept,
                                uint32_t *passes)
{
    const erdp_gen_config *c = g->cfg;
    uint32_t pass, extra;
    erd_fit_options fo;
    erd_status st;
    *kept = 0;
    erd_fit_options_init(&fo);
    fo.method = ERD_WEDGES_JOINT_LS;
    fo.all_free = c->joint_all_free != 0;
    fo.threads = c->threads;
    /* the MMSODD map is not held through the fit, the encoder's peak when
     * it is a rerun's: the first pass makes it again for its density */
    mm_release(g->mm);
    st = fit(g, best->mesh, &fo, &best->cache, 0, &best->se);
    if (st != ERD_OK)
        return st;
    best->joint_fitted = 1;
    {
        /* extra = round(oversample * error-diffusion points), within the image */
        double e = floor(c->ed_refine_oversample * (double)(g->n - g->fixed.n) + 0.5);
        double room = (double)g->w * (double)g->h - (double)g->n;
        extra = e > room ? (uint32_t)room : (uint32_t)e;
    }
    for (pass = 0; pass < c->ed_refine_passes; pass++) {
        candidate next;
        memset(&next, 0, sizeof next);
        st = refine_pass(g, best, &fo, extra, &next, passes);
        if (st != ERD_OK || next.se >= best->se) { /* failed or no better: stop */
            candidate_free(&next, g->a);
            if (st == ERD_OK)
                st = candidate_unpark(g, best);
            break;
        }
        candidate_free(best, g->a);
        *best = next;
        (*kept)++;
    }
    return st;
}

/* The wedge values of the final mesh by the chosen method, on the value
 * grid; *step receives the step used. */
static erd_status final_values(const gen_ctx *g, candidate *cand, uint32_t *step)
{
    const erdp_gen_config *c = g->cfg;
    erd_fit_options fo;
    erd_status st = ERD_OK;
    erd_fit_options_init(&fo);
    fo.method = erdp_generate_wedge_method(c->method);
    fo.all_free = c->joint_all_free != 0;
    fo.threads = c->threads;
    fo.value_step = c->value_step == 0 ? 1 : c->value_step;
    if (fo.method == ERD_WEDGES_LINE_SEARCH && g->mm != NULL && (st = mm_make(g->mm)) != ERD_OK)
        return erdp_fail(g->err, st, "MMSODD map failed"); /* every wedge reads it */
    /* the refinement's joint values are final unless a grid is wanted; the
     * squared error only serves the choice of a step (value_step 0) */
    if (!(cand->joint_fitted && c->method == ERD_METHOD_JOINT && fo.value_step == 1))
        st = fit(g, cand->mesh, &fo, &cand->cache,
                 c->value_step == 0 ? 0u : ERDP_FIT_VALUES_ONLY,
                 c->value_step == 0 ? &cand->se : NULL);
    if (st == ERD_OK && c->value_step == 0) {
        double npix = (double)g->w * (double)g->h;
        double s = floor(sqrt(RD_STEP_K * (double)cand->se / npix) + 0.5);
        double top = (double)(1u << g->bits);
        fo.value_step = s < 1.0 ? 1u : s > top ? (uint32_t)top : (uint32_t)s;
        if (fo.value_step > 1)
            st = fit(g, cand->mesh, &fo, &cand->cache, 0, NULL);
    }
    *step = fo.value_step;
    return st;
}

/* The fixed points: the corners, then the polyline vertices. Constraints
 * need a 2-D domain and a method that uses them. On success the context's
 * fixed set points into *fixed and *segs (the caller frees them). */
static erd_status fixed_points(gen_ctx *g, int32_t **fixed, uint32_t **segs)
{
    const erdp_gen_config *c = g->cfg;
    int32_t cxy[8];
    uint32_t ncorner = corners(g->w, g->h, cxy), nfixed = ncorner, nsegs = 0;
    erdp_pslg pslg;
    erd_status st = ERD_OK;
    memset(&pslg, 0, sizeof pslg);
    if (c->method != ERD_METHOD_ED && g->w >= 2 && g->h >= 2) {
        erdp_edge_params ep;
        uint32_t maxp;
        erdp_generate_edge_params(c, g->bits, &ep);
        maxp = erdp_pslg_budget(&ep, g->n);
        if (maxp > 0 && ((st = erdp_extract_pslg(g->image, &ep, maxp, g->a, &pslg)) != ERD_OK ||
                         (st = erdp_pslg_trim_border(&pslg, g->w, g->h, g->n, g->a)) != ERD_OK)) {
            erdp_pslg_free(&pslg, g->a);
            return erdp_fail(g->err, st, "edge polylines failed");
        }
        nfixed += pslg.npoints;
        nsegs = pslg.nsegs;
    }
    *fixed = erdp_malloc_array(g->a, nfixed, 2 * sizeof(int32_t));
    *segs = erdp_malloc_array(g->a, nsegs, 2 * sizeof(uint32_t));
    if (*fixed == NULL || *segs == NULL)
        st = erdp_fail(g->err, ERD_E_NOMEM, "out of memory");
    if (st == ERD_OK && merge_fixed(cxy, ncorner, &pslg, g->a, *fixed, *segs, &nfixed) != ERD_OK)
        st = erdp_fail(g->err, ERD_E_NOMEM, "out of memory");
    erdp_pslg_free(&pslg, g->a);
    if (st == ERD_OK && nfixed > g->n) /* only if the edge stage broke its budget */
        st = erdp_fail(g->err, ERD_E_INTERNAL, "%u polyline points exceed the budget of %u",
                       nfixed, g->n);
    g->fixed.xy = *fixed;
    g->fixed.n = nfixed;
    g->fixed.segs = *segs;
    g->fixed.nsegs = nsegs;
    return st;
}

/* The first point set: the fixed points and error diffusion on the MMSODD
 * density, and its mesh. */
static erd_status first_set(const gen_ctx *g, candidate *cand, uint32_t *passes)
{
    erdp_point_set ps;
    erd_status st;
    if (refines(g->cfg)) {
        /* the refinement makes the map again for its density: this one
         * goes as soon as its levels are read */
        float *map = g->mm->map;
        g->mm->map = NULL;
        st = erdp_sample_points_consume(map, g->w, g->h, &g->sp, &g->fixed, g->n, g->a, &ps);
    } else {
        st = erdp_sample_points(g->mm->map, g->w, g->h, &g->sp, &g->fixed, g->n, g->a, &ps);
    }
    if (st != ERD_OK)
        return erdp_fail(g->err, st, "error diffusion failed");
    *passes += ps.passes;
    if (ps.nfixed != g->fixed.n) /* merge_fixed made them distinct */
        st = erdp_fail(g->err, ERD_E_INTERNAL, "polyline points are not distinct");
    if (st == ERD_OK)
        st = mesh_of(g, ps.xy, ps.n, &cand->mesh);
    if (st == ERD_OK && erd_mesh_vertex_count(cand->mesh) != g->n)
        st = erdp_fail(g->err, ERD_E_INTERNAL, "mesh has %u vertices, expected %u",
                       erd_mesh_vertex_count(cand->mesh), g->n);
    cand->grid = ps.grid;
    ps.grid.level = NULL;
    cand->xy = ps.xy;
    cand->n = ps.n;
    ps.xy = NULL;
    erdp_point_set_free(&ps, g->a);
    return st;
}

/* The report of a finished mesh, written no further than the caller's
 * struct holds (it may be older; its size was checked). */
static void write_report(erd_generate_report *report, const gen_ctx *g, uint32_t nfixed,
                         uint32_t nsegs, uint32_t passes, uint32_t kept, uint32_t step,
                         uint32_t selection)
{
    erd_generate_report r;
    if (report == NULL)
        return;
    erd_generate_report_init(&r);
    r.points = g->n;
    r.initial_points = nfixed;
    r.segments = nsegs;
    r.ed_points = g->n - nfixed;
    r.ed_passes = passes;
    r.refine_passes = kept;
    r.value_step = step;
    r.point_selection = selection;
    (void)erdp_output_write(report, &r, sizeof r, sizeof r);
}

/* point_selection 3: choose.c, on the caller's options. */
static erd_status by_bytes(const erd_image *image, const erd_generate_options *o, uint32_t n,
                           uint32_t threads, erd_mesh **out, erd_generate_report *report,
                           erd_error *err)
{
    erd_generate_report r;
    erd_status st = erdp_generate_by_bytes(image, o, n, threads, out, &r, err);
    if (st == ERD_OK && report != NULL)
        (void)erdp_output_write(report, &r, sizeof r, sizeof r);
    return st;
}

/* Greedy insertion and thinning (greedy.h), then the wedge values. */
static erd_status greedy(gen_ctx *g, erd_mesh **out, erd_generate_report *report)
{
    candidate cand;
    uint32_t npoly = 0, nsegs = 0, step = 1;
    erd_status st;
    memset(&cand, 0, sizeof cand);
    st = erdp_greedy_mesh(g->image, g->cfg, g->n, g->a, &cand.mesh, &npoly, &nsegs, g->err);
    if (st == ERD_OK)
        st = final_values(g, &cand, &step);
    if (st == ERD_OK) {
        write_report(report, g, npoly, nsegs, 0, 0, step, ERDP_POINTS_GREEDY);
        erdp_mesh_drop_spans(cand.mesh); /* the fits' cache: memory, not results */
        *out = cand.mesh;
        cand.mesh = NULL;
    }
    candidate_free(&cand, g->a);
    return st;
}

erd_status erd_generate_with_report(const erd_image *image, const erd_generate_options *o,
                                    erd_mesh **out, erd_generate_report *report,
                                    erd_error *err)
{
    erdp_gen_config cfg;
    gen_ctx g;
    candidate cand;
    gen_mm mm;
    int32_t *fixed = NULL;
    uint32_t *segs = NULL, ncorner, passes = 0, kept = 0, step = 1;
    int32_t cxy[8];
    size_t np;
    erd_status st;

    if (image == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "image and out must not be NULL");
    if (report != NULL && report->size < sizeof *report) /* 0.1 is the smallest layout */
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "report not initialised (call erd_generate_report_init)");
    st = erdp_gen_config_resolve(o, &cfg, err);
    if (st != ERD_OK)
        return st;
    memset(&g, 0, sizeof g);
    memset(&cand, 0, sizeof cand);
    memset(&mm, 0, sizeof mm);
    mm.a = &cfg.alloc;
    g.image = image;
    g.cfg = &cfg;
    g.a = &cfg.alloc;
    g.err = err;
    g.w = erd_image_width(image);
    g.h = erd_image_height(image);
    g.bits = erd_image_bits(image);
    if (cfg.value_step > (1u << g.bits))
        return erdp_fail(err, ERD_E_INVALID_ARG, "value_step %u exceeds 2^%u", cfg.value_step,
                         g.bits);
    if (erdp_mul_overflow(g.w, g.h, &np) || np > UINT32_MAX)
        return erdp_fail(err, ERD_E_LIMIT, "image of %ux%u pixels is too large", g.w, g.h);
    ncorner = corners(g.w, g.h, cxy);
    st = target_size(&cfg, (uint32_t)np, ncorner, &g.n, err);
    if (st != ERD_OK)
        return st;
    /* the per-byte choice compares whole files, colour ones for colour */
    if (cfg.method != ERD_METHOD_ED && g.w >= 2 && g.h >= 2 &&
        cfg.point_selection == ERDP_POINTS_BYTES)
        return by_bytes(image, o, g.n, cfg.threads, out, report, err);
    if (erd_image_channels(image) != 1)
        return erdp_generate_colour(image, o, out, report, err);
    if (cfg.method != ERD_METHOD_ED && g.w >= 2 && g.h >= 2) {
        if (cfg.point_selection == ERDP_POINTS_GREEDY ||
            (cfg.point_selection == ERDP_POINTS_AUTO && cfg.method == ERD_METHOD_JOINT))
            return greedy(&g, out, report);
    }

    /* the edges first: their gradient maps and the MMSODD map are each a
     * few bytes a pixel, and need not be held at once */
    st = fixed_points(&g, &fixed, &segs);
    if (st != ERD_OK)
        goto done;
    erdp_mmsodd_params_default(&mm.mp);
    mm.mp.binomial_taps = cfg.mmsodd_taps;
    mm.mp.symmetric_ext = cfg.mmsodd_symmetric != 0;
    mm.mp.threads = cfg.threads;
    mm.image = image;
    mm.colour = cfg.colour_density && image->colour_planes != NULL;
    mm.source.at = mm_at;
    mm.source.ctx = &mm;
    g.mm = &mm;
    if ((st = mm_make(&mm)) != ERD_OK) {
        erdp_fail(err, st, "MMSODD map failed");
        goto done;
    }
    erdp_ed_params_default(&g.sp.ed);
    g.sp.ed.gamma = cfg.ed_gamma;
    g.sp.ed.taken_feedback = cfg.ed_taken_feedback != 0;
    g.sp.ed.border_n = g.n; /* the refinement dithers more than n: the cap is n's */
    g.sp.edge_density_scale = cfg.edge_density_scale;
    for (g.sp.grid_log2 = 0; cfg.ed_grid_block > (1u << g.sp.grid_log2); g.sp.grid_log2++)
        ;
    st = first_set(&g, &cand, &passes);
    if (st == ERD_OK && refines(&cfg))
        st = refine_points(&g, &cand, &kept, &passes);
    if (st == ERD_OK)
        st = final_values(&g, &cand, &step);
    if (st == ERD_OK && cand.grid.level != NULL && erdp_mesh_set_grid(cand.mesh, &cand.grid) != ERD_OK)
        st = erdp_fail(err, ERD_E_NOMEM, "out of memory");
    if (st != ERD_OK)
        goto done;
    write_report(report, &g, g.fixed.n, g.fixed.nsegs, passes, kept, step, ERDP_POINTS_ED);
    erdp_mesh_drop_spans(cand.mesh); /* the fits' cache: memory, not results */
    *out = cand.mesh;
    cand.mesh = NULL;
done:
    candidate_free(&cand, g.a);
    mm_release(&mm);
    erdp_free(g.a, fixed);
    erdp_free(g.a, segs);
    return st;
}

erd_status erd_generate(const erd_image *image, const erd_generate_options *o,
                        erd_mesh **out, erd_error *err)
{
    return erd_generate_with_report(image, o, out, NULL, err);
}

void erd_generate_report_init(erd_generate_report *r)
{
    if (r == NULL)
        return;
    memset(r, 0, sizeof *r);
    r->size = sizeof *r;
}
