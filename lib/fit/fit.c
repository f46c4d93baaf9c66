/* erd_mesh_fit(): options, validation, shared state, and the final
 * rounding and storing of the wedge values. */
#include <string.h>

#include "analysis/mmsodd.h"
#include "image/image_impl.h"
#include "fit/fit.h"
#include "fit/fit_sparse.h"
#include "model/colour.h"
#include "model/raster.h"
#include "model/span.h"
#include "util/threads.h"

void erd_fit_options_init(erd_fit_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->method = ERD_WEDGES_JOINT_LS;
    o->all_free = 1;
    o->refine = 1;
    o->refine_sweeps = 3;
    o->cg_max_iterations = 500;
    o->cg_tolerance = 1e-10;
    o->weighted_mean = 0;
    o->paper_literal_wedge_rule = 0;
    o->mmsodd = NULL;
    o->value_step = 1;
    o->threads = 1;
}

void erd_fit_report_init(erd_fit_report *r)
{
    if (r == NULL)
        return;
    memset(r, 0, sizeof *r);
    r->size = sizeof *r;
    r->se_unrounded = -1.0;
}

erd_status erdp_fit_mmsodd(erdp_fit_ctx *c, const float **map)
{
    /* computed once per fit, on first use: the reproduction defaults */
    if (c->mmsodd == NULL) {
        erdp_mmsodd_params p;
        erd_status st;
        erdp_mmsodd_params_default(&p);
        st = erdp_mmsodd(c->image, &p, c->a, &c->mmsodd_owned);
        if (st != ERD_OK)
            return erdp_mesh_fail(c->mesh, st, "fit: MMSODD map: %s", erd_status_string(st));
        c->mmsodd = c->mmsodd_owned;
    }
    *map = c->mmsodd;
    return ERD_OK;
}

/* The exact error of every face (before NULL: the total, face_se filled
 * when not NULL), or the change of the total from the faces whose corners
 * differ between before and vals (face_se_in: their errors under before). */
typedef struct se_job {
    const erdp_fit_ctx *c;
    const uint16_t *vals, *before;
    const uint64_t *face_se_in;
    uint64_t *face_se;
    uint64_t sum[ERDP_MAX_THREADS]; /* per range; wrapping sums add in any order */
} se_job;

static void se_range(void *ctx, uint32_t t, uint32_t begin, uint32_t end)
{
    se_job *j = ctx;
    const erd_mesh *m = j->c->mesh;
    uint64_t sum = 0;
    uint32_t f;
    for (f = begin; f < end; f++) {
        const uint32_t *w = m->face_w + 3 * (size_t)f;
        uint64_t se;
        if (j->before != NULL && j->vals[w[0]] == j->before[w[0]] &&
            j->vals[w[1]] == j->before[w[1]] && j->vals[w[2]] == j->before[w[2]])
            continue;
        se = erdp_face_squared_error(m, j->vals, j->c->img, f);
        if (j->face_se != NULL)
            j->face_se[f] = se;
        sum += j->before != NULL ? se - j->face_se_in[f] : se;
    }
    j->sum[t] = sum;
}

static uint64_t se_run(se_job *j)
{
    uint64_t total = 0;
    uint32_t n = erdp_parallel_ranges(j->c->o->threads, j->c->mesh->nfaces,
                                      ERDP_FIT_FACES_PER_TASK, se_range, j),
             t;
    for (t = 0; t < n; t++)
        total += j->sum[t];
    return total;
}

uint64_t erdp_fit_squared_error(const erdp_fit_ctx *c, const uint16_t *vals, uint64_t *face_se)
{
    se_job j;
    memset(&j, 0, sizeof j);
    j.c = c;
    j.vals = vals;
    j.face_se = face_se;
    return se_run(&j);
}

uint64_t erdp_fit_squared_error_update(const erdp_fit_ctx *c, const uint16_t *before,
                                       const uint16_t *after, const uint64_t *face_se,
                                       uint64_t se_before)
{
    se_job j;
    memset(&j, 0, sizeof j);
    j.c = c;
    j.vals = after;
    j.before = before;
    j.face_se_in = face_se;
    return se_before + se_run(&j);
}

static int on_hull(const erd_mesh *m, uint32_t v)
{
    int32_t x = m->vxy[2 * (size_t)v], y = m->vxy[2 * (size_t)v + 1];
    return x == 0 || y == 0 || x == (int32_t)m->width - 1 || y == (int32_t)m->height - 1;
}

void erdp_fit_cache_free(erdp_fit_cache *cache, const erd_allocator *a)
{
    if (cache == NULL)
        return;
    erdp_wedge_graph_free(cache->graph, a);
    cache->graph = NULL;
    cache->mesh = NULL;
}

/* The caller's options over the defaults (0.1's layout ends before
 * chroma_value_step). */
static erd_status read_options(erd_mesh *mesh, const erd_fit_options *opts, erd_fit_options *o)
{
    erd_fit_options_init(o);
    if (opts != NULL && erdp_options_read(o, sizeof *o, opts,
                                          offsetof(erd_fit_options, chroma_value_step)) != ERD_OK)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                              "fit: options not initialised (erd_fit_options_init) or unknown "
                              "fields set");
    return ERD_OK;
}

/* The moments a block of faces at a time when the fit needs no more than
 * the normal equations (ERDP_FIT_NO_UNROUNDED): a fit's largest array
 * otherwise, 84 bytes a face. */
#define FIT_BLOCK_FACES 16384u

/* JOINT_LS: the moments of every face into the paper's prior and the normal
 * equations in one pass over the faces, then the joint solve. */
static erd_status joint_from_moments(erdp_fit_ctx *c, double *prior, double *u, uint16_t *vals,
                                     erd_fit_report *rep)
{
    const erd_mesh *mesh = c->mesh;
    uint32_t nf = mesh->nfaces, f0, empty = 0;
    uint32_t block = (c->flags & ERDP_FIT_NO_UNROUNDED) && nf > FIT_BLOCK_FACES ? FIT_BLOCK_FACES
                                                                                 : nf;
    erdp_face_ls fl;
    erdp_joint js;
    erd_status st = erdp_moments_alloc(&c->mo, block, c->a);
    if (st != ERD_OK)
        return st;
    if ((st = erdp_face_ls_begin(c, &fl)) != ERD_OK)
        return st;
    if ((st = erdp_joint_begin(c, &js)) != ERD_OK) {
        erdp_free(c->a, fl.sum);
        return st;
    }
    f0 = 0;
    do {
        uint32_t f1 = nf - f0 < block ? nf : f0 + block;
        erdp_moments_fill(mesh, c->img, c->o->threads, f0, f1, &c->mo);
        erdp_face_ls_add(c, &fl, &c->mo);
        erdp_joint_add(c, &js, &c->mo);
        f0 = f1;
    } while (f0 < nf);
    if (c->flags & ERDP_FIT_NO_UNROUNDED)
        erdp_moments_free(&c->mo, c->a); /* N and b say it all now */
    if ((st = erdp_face_ls_end(c, &fl, prior, &empty)) != ERD_OK) {
        erdp_joint_free(c, &js);
        return st;
    }
    return erdp_fit_joint_ls(c, &js, prior, u, vals, rep);
}

erd_status erdp_mesh_fit_core(erd_mesh *mesh, const erd_image *image, uint32_t channel,
                              const erd_fit_options *opts, erd_fit_report *report,
                              double *u_out, unsigned flags, erdp_fit_cache *cache,
                              const erdp_mm_source *mm_source)
{
    erdp_fit_cache local = {NULL, NULL};
    erd_fit_options o;
    erd_fit_report rep;
    erdp_fit_ctx c;
    double *u = NULL, *prior = NULL;
    uint16_t *vals = NULL;
    uint32_t v, k, empty = 0;
    erd_status st;

    if (mesh == NULL)
        return ERD_E_INVALID_ARG;
    if (report != NULL && report->size < sizeof *report) /* 0.1 is the smallest layout */
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                              "fit: report not initialised (call erd_fit_report_init)");
    if (!erdp_mesh_plane_ok(mesh, image) || image->bits != mesh->bits || channel >= mesh->channels)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                              "fit: the image must be %ux%u, %u channel%s, %u bits", mesh->width,
                              mesh->height, mesh->channels, mesh->channels > 1 ? "s" : "",
                              mesh->bits);
    if (read_options(mesh, opts, &o) != ERD_OK)
        return ERD_E_INVALID_ARG;
    if (o.method != ERD_WEDGES_LINE_SEARCH && o.method != ERD_WEDGES_FACE_LS &&
        o.method != ERD_WEDGES_JOINT_LS)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "fit: unknown wedge method %d", (int)o.method);
    if (o.value_step < 1 || o.value_step > (1u << mesh->bits))
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "fit: value_step %u is not in 1..%u",
                              o.value_step, 1u << mesh->bits);
    if (!(o.cg_tolerance >= 0.0))
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "fit: bad CG tolerance");
    if (o.method == ERD_WEDGES_JOINT_LS && o.refine)
        flags &= ~ERDP_FIT_VALUES_ONLY; /* the integer refinement needs the errors */
    if (report == NULL)
        flags |= ERDP_FIT_NO_UNROUNDED;
    erd_fit_report_init(&rep);
    /* fits evaluate the mesh several times: keep the owned runs (a failure
     * here only costs speed); a values-only fit reads them once */
    if (!(flags & ERDP_FIT_VALUES_ONLY))
        (void)erdp_mesh_build_spans(mesh, ERDP_FIT_SPAN_BYTES_PER_PIXEL);

    memset(&c, 0, sizeof c);
    c.mesh = mesh;
    c.image = image;
    c.img = image->data;
    c.o = &o;
    c.a = &mesh->alloc;
    c.mmsodd = o.mmsodd;
    c.mm_source = o.mmsodd == NULL ? mm_source : NULL;
    c.flags = flags;
    c.cache = cache != NULL ? cache : &local;
    if (c.cache->mesh != mesh) /* a cache of another mesh: start afresh */
        erdp_fit_cache_free(c.cache, c.a);
    c.cache->mesh = mesh;
    c.vert_multi = erdp_malloc_array(c.a, mesh->nverts, 1);
    u = erdp_malloc_array(c.a, (size_t)mesh->nwedges + 1, sizeof(double));
    vals = erdp_malloc_array(c.a, (size_t)mesh->nwedges + 1, sizeof(uint16_t));
    if (c.vert_multi == NULL || u == NULL || vals == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    prior = u; /* JOINT_LS starts from the prior where it stands: read before u moves */
    for (v = 0; v < mesh->nverts; v++) {
        uint32_t cnt = mesh->vert_wfirst[v + 1] - mesh->vert_wfirst[v];
        c.vert_multi[v] = (uint8_t)(cnt >= 2 && !(o.paper_literal_wedge_rule && cnt == 2 &&
                                                  on_hull(mesh, v)));
    }
    if (o.method == ERD_WEDGES_LINE_SEARCH) {
        st = erdp_fit_line_search(&c, u);
    } else if (o.method == ERD_WEDGES_FACE_LS) {
        st = erdp_moments_compute(mesh, c.img, c.a, o.threads, &c.mo);
        if (st == ERD_OK)
            st = erdp_fit_face_ls(&c, u, &empty);
        rep.empty_wedges = empty;
        if (st == ERD_OK)
            rep.se_unrounded = erdp_moments_total_se(mesh, &c.mo, u);
    } else {
        st = joint_from_moments(&c, prior, u, vals, &rep);
    }
    if (st != ERD_OK)
        goto done;
    if (o.method != ERD_WEDGES_JOINT_LS) {
        for (k = 0; k < mesh->nwedges; k++)
            vals[k] = erdp_round_grid(u[k], mesh->maxval, o.value_step);
        if (!(flags & ERDP_FIT_VALUES_ONLY))
            rep.se_rounded = rep.se_final = erdp_fit_squared_error(&c, vals, NULL);
    }
    memcpy(erdp_mesh_plane(mesh, channel), vals, (size_t)mesh->nwedges * sizeof(uint16_t));
    if (u_out != NULL)
        memcpy(u_out, u, (size_t)mesh->nwedges * sizeof(double));
    if (report != NULL)
        (void)erdp_output_write(report, &rep, sizeof rep, sizeof rep); /* size checked above */
done:
    if (st == ERD_E_NOMEM)
        erdp_mesh_fail(mesh, st, "fit: out of memory");
    erdp_fit_cache_free(&local, &mesh->alloc);
    erdp_moments_free(&c.mo, c.a);
    erdp_free(c.a, c.mmsodd_owned);
    erdp_free(c.a, c.vert_multi);
    erdp_free(c.a, u);
    erdp_free(c.a, vals);
    return st;
}

erd_status erdp_mesh_fit_channels(erd_mesh *mesh, const erd_image *image,
                                  const erd_fit_options *opts, erd_fit_report *report,
                                  unsigned flags, erdp_fit_cache *cache)
{
    erdp_fit_cache local = {NULL, NULL};
    erd_fit_options o;
    erd_fit_report sum, one;
    erd_image plane;
    uint16_t *planes, *saved;
    size_t npix, nv;
    uint32_t c;
    erd_status st = ERD_OK;

    if (mesh == NULL)
        return ERD_E_INVALID_ARG;
    if (mesh->channels == 1)
        return erdp_mesh_fit_core(mesh, image, 0, opts, report, NULL, flags, cache, NULL);
    if (!erdp_mesh_image_ok(mesh, image) || image->bits != mesh->bits)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                              "fit: the image must be %ux%u, %u channels, %u bits", mesh->width,
                              mesh->height, mesh->channels, mesh->bits);
    if (report != NULL && report->size < sizeof *report)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                              "fit: report not initialised (call erd_fit_report_init)");
    if (read_options(mesh, opts, &o) != ERD_OK)
        return ERD_E_INVALID_ARG;
    if (o.chroma_value_step > (1u << mesh->bits))
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "fit: chroma_value_step %u is not in 0..%u",
                              o.chroma_value_step, 1u << mesh->bits);
    npix = (size_t)mesh->width * mesh->height;
    nv = (size_t)mesh->nwedges * mesh->channels;
    planes = erdp_malloc_array(&mesh->alloc, npix, (size_t)mesh->channels * sizeof *planes);
    saved = erdp_malloc_array(&mesh->alloc, nv + 1, sizeof *saved);
    if (planes == NULL || saved == NULL) {
        erdp_free(&mesh->alloc, planes);
        erdp_free(&mesh->alloc, saved);
        return erdp_mesh_fail(mesh, ERD_E_NOMEM, "fit: out of memory");
    }
    memcpy(saved, mesh->values, nv * sizeof *saved); /* a failed channel restores all */
    erdp_colour_forward(image->data, npix, mesh->channels, mesh->bits, planes);
    plane = *image;
    plane.channels = 1;
    erd_fit_report_init(&sum);
    sum.se_unrounded = 0.0;
    for (c = 0; st == ERD_OK && c < mesh->channels; c++) {
        erd_fit_options oc = o;
        int chroma = mesh->channels >= 3 && (c == 1 || c == 2);
        if (chroma && o.chroma_value_step != 0)
            oc.value_step = o.chroma_value_step;
        if (c != 0)
            oc.mmsodd = NULL; /* the caller's map is of luma */
        plane.data = planes + c * npix;
        erd_fit_report_init(&one);
        st = erdp_mesh_fit_core(mesh, &plane, c, &oc, &one, NULL, flags,
                                cache != NULL ? cache : &local, NULL);
        sum.se_unrounded = one.se_unrounded < 0.0 || sum.se_unrounded < 0.0
                               ? -1.0 : sum.se_unrounded + one.se_unrounded;
        sum.se_rounded += one.se_rounded;
        sum.se_final += one.se_final;
        sum.iterations += one.iterations;
        sum.empty_wedges = c == 0 ? one.empty_wedges : sum.empty_wedges;
        sum.refined += one.refined;
    }
    if (st != ERD_OK)
        memcpy(mesh->values, saved, nv * sizeof *saved);
    else if (report != NULL)
        (void)erdp_output_write(report, &sum, sizeof sum, sizeof sum);
    erdp_fit_cache_free(&local, &mesh->alloc);
    erdp_free(&mesh->alloc, planes);
    erdp_free(&mesh->alloc, saved);
    return st;
}

erd_status erd_mesh_fit_report(erd_mesh *mesh, const erd_image *image,
                               const erd_fit_options *o, erd_fit_report *report)
{
    return erdp_mesh_fit_channels(mesh, image, o, report, 0, NULL);
}

erd_status erd_mesh_fit(erd_mesh *mesh, const erd_image *image, const erd_fit_options *o)
{
    return erdp_mesh_fit_channels(mesh, image, o, NULL, 0, NULL);
}
