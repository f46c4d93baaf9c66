/* Shared state of one erd_mesh_fit() call and the three wedge-value methods.
 * Each method writes real-valued wedge values u[0..K); fit.c rounds,
 * clamps and stores them. */
#ifndef ERDP_FIT_H
#define ERDP_FIT_H

#include <math.h>

#include "fit/fit_moments.h"
#include "model/mesh_impl.h"

/* What the fits of one mesh can share: the sparsity pattern of the joint
 * normal equations, which depends on the topology alone. The caller owns it
 * (zero-initialised, freed with erdp_fit_cache_free) and passes it to every
 * fit of the same mesh; a fit given NULL builds the pattern and frees it. */
typedef struct erdp_fit_cache {
    const erd_mesh *mesh;           /* the mesh the pattern was built for */
    struct erdp_wedge_graph *graph; /* fit_sparse.h */
} erdp_fit_cache;

void erdp_fit_cache_free(erdp_fit_cache *cache, const erd_allocator *a);

/* Values of an MMSODD map made on demand: the generator's, which it does
 * not hold through every fit. at(ctx, x, y, &v) gives the map's value at
 * (x, y); a fit without the map reads the few values its line-search
 * fallback needs from it. */
typedef struct erdp_mm_source {
    erd_status (*at)(const void *ctx, uint32_t x, uint32_t y, float *v);
    const void *ctx;
} erdp_mm_source;

typedef struct erdp_fit_ctx {
    erd_mesh *mesh;
    const erd_image *image;
    const uint16_t *img;       /* W*H samples */
    const erd_fit_options *o;
    const erd_allocator *a;
    const float *mmsodd;       /* NULL when unavailable */
    float *mmsodd_owned;       /* computed here, freed by fit.c */
    const erdp_mm_source *mm_source; /* when mmsodd is NULL, or NULL */
    uint8_t *vert_multi;       /* per vertex: its wedges are "multi-wedge" */
    erdp_moments mo;           /* per-face moments (FACE_LS, JOINT_LS) */
    unsigned flags;            /* ERDP_FIT_* */
    erdp_fit_cache *cache;     /* never NULL inside a fit */
} erdp_fit_ctx;

/* erdp_mesh_fit_core flags. VALUES_ONLY: the caller needs the values, not
 * the exact squared errors (the report's se_rounded and se_final are 0),
 * which saves a pass over every pixel (JOINT_LS: only with refine = 0, whose
 * refinement needs them), and no span cache is built for the fit. */
#define ERDP_FIT_VALUES_ONLY 1u
/* NO_UNROUNDED: the report's se_unrounded is not wanted (it stays -1), so
 * JOINT_LS frees the per-face moments once the normal equations hold them:
 * they are the largest part of a fit's memory. */
#define ERDP_FIT_NO_UNROUNDED 2u

/* Exact squared error of wedge values vals over every face (face_se, when
 * not NULL, receives each face's), the faces split over the fit's threads. */
uint64_t erdp_fit_squared_error(const erdp_fit_ctx *c, const uint16_t *vals, uint64_t *face_se);

/* The exact squared error after the wedge values change from `before` to
 * `after`: se_before less the old error of every face with a changed
 * corner plus its new error (face_se: every face's error under `before`),
 * the faces split over the fit's threads. */
uint64_t erdp_fit_squared_error_update(const erdp_fit_ctx *c, const uint16_t *before,
                                       const uint16_t *after, const uint64_t *face_se,
                                       uint64_t se_before);

/* phi at vertex v. */
static inline double erdp_fit_phi_v(const erdp_fit_ctx *c, uint32_t v)
{
    const erd_mesh *m = c->mesh;
    return (double)c->img[(size_t)m->vxy[2 * (size_t)v + 1] * m->width + (size_t)m->vxy[2 * (size_t)v]];
}

/* Round half up and clamp to [0, maxv] (NaN gives 0). */
static inline uint16_t erdp_round_clamp(double x, uint32_t maxv)
{
    double r = floor(x + 0.5);
    if (!(r >= 0.0))
        return 0;
    if (r >= (double)maxv)
        return (uint16_t)maxv;
    return (uint16_t)r;
}

/* The value grid of quantiser step s (formats/erd.md, values): the values
 * min(q * s, maxv) for q = 0 .. qmax, qmax = (maxv + s/2) / s. */
static inline uint32_t erdp_grid_qmax(uint32_t maxv, uint32_t s)
{
    return (maxv + s / 2) / s;
}

static inline uint16_t erdp_grid_value(uint32_t q, uint32_t maxv, uint32_t s)
{
    uint64_t v = (uint64_t)q * s;
    return (uint16_t)(v > maxv ? maxv : v);
}

/* The grid value nearest to x (ties: the smaller). s = 1 is erdp_round_clamp. */
static inline uint16_t erdp_round_grid(double x, uint32_t maxv, uint32_t s)
{
    uint32_t qmax = erdp_grid_qmax(maxv, s), q, best;
    double r, bd = -1.0;
    int i;
    if (s <= 1)
        return erdp_round_clamp(x, maxv);
    r = floor(x / (double)s + 0.5);
    q = !(r >= 0.0) ? 0u : r >= (double)qmax ? qmax : (uint32_t)r;
    best = q;
    for (i = -1; i <= 1; i++) {
        int64_t qq = (int64_t)q + i;
        double d;
        if (qq < 0 || qq > (int64_t)qmax)
            continue;
        d = fabs(x - (double)erdp_grid_value((uint32_t)qq, maxv, s));
        if (bd < 0.0 || d < bd) {
            bd = d;
            best = (uint32_t)qq;
        }
    }
    return erdp_grid_value(best, maxv, s);
}

/* Index of grid value v (v must be on the grid). */
static inline uint32_t erdp_grid_index(uint32_t v, uint32_t s)
{
    return (v + s / 2) / s;
}

/* The MMSODD map: the caller's, else computed on first use. */
erd_status erdp_fit_mmsodd(erdp_fit_ctx *c, const float **map);

/* ERDED line search (docs/algorithms.md 8.2) for wedge k of a multi-wedge
 * vertex, on the MMSODD map `map` (else the values of c->mm_source) into *u;
 * phi(v) when no candidate exists or there is no map. ERD_E_NOMEM, or what
 * the rows return. */
erd_status erdp_line_search_wedge(erdp_fit_ctx *c, const float *map, uint32_t k, double *u);

/* LINE_SEARCH: every wedge value. ERD_E_UNSUPPORTED without an MMSODD map. */
erd_status erdp_fit_line_search(erdp_fit_ctx *c, double *u);

/* FACE_LS (docs/algorithms.md 8.3): every wedge value, unrounded, from
 * c->mo. *empty receives the number of multi-wedge wedges no face gave a
 * value to. */
erd_status erdp_fit_face_ls(erdp_fit_ctx *c, double *u, uint32_t *empty);

/* FACE_LS from moments given a block of faces at a time, in face order (the
 * same sums as erdp_fit_face_ls): begin (ERD_E_NOMEM), add each block, end
 * (which frees). */
typedef struct erdp_face_ls {
    double *sum, *wsum; /* per wedge */
} erdp_face_ls;
erd_status erdp_face_ls_begin(const erdp_fit_ctx *c, erdp_face_ls *fl);
void erdp_face_ls_add(const erdp_fit_ctx *c, erdp_face_ls *fl, const erdp_moments *mo);
erd_status erdp_face_ls_end(erdp_fit_ctx *c, erdp_face_ls *fl, double *u, uint32_t *empty);

/* JOINT_LS (docs/algorithms.md 8.5-8.8) in two steps. erdp_joint_begin
 * builds (or takes from the cache) the wedge graph and the zero normal
 * equations, erdp_joint_add adds a block of faces' moments into them (in
 * face order, every face once). erdp_fit_joint_ls then solves from `prior`
 * (also the warm start), rounds, refines; writes the integer values to vals
 * and fills the report fields it knows (se_unrounded unless
 * ERDP_FIT_NO_UNROUNDED, from c->mo; se_rounded, se_final, iterations,
 * empty_wedges, refined); u receives the real-valued solution (u may be
 * prior itself: each prior[k] is read before u[k] is written). It frees js,
 * as erdp_joint_free does on the way out of a failed fit. */
typedef struct erdp_joint {
    double *val; /* the matrix on the graph's pattern */
    double *b;   /* 3 K: the right-hand side, then scratch */
} erdp_joint;
erd_status erdp_joint_begin(erdp_fit_ctx *c, erdp_joint *js);
void erdp_joint_add(const erdp_fit_ctx *c, erdp_joint *js, const erdp_moments *mo);
void erdp_joint_free(const erdp_fit_ctx *c, erdp_joint *js);
erd_status erdp_fit_joint_ls(erdp_fit_ctx *c, erdp_joint *js, const double *prior, double *u,
                             uint16_t *vals, erd_fit_report *rep);

/* The fit of one channel: `image` is that channel's plane (1 channel, the
 * mesh's lattice and bits), the values go to channel `channel` of the mesh
 * with opts->value_step. Like erd_mesh_fit_report(), and it also copies the
 * real-valued wedge values before rounding into u_out[0..K) (may be NULL;
 * LINE_SEARCH: the values themselves), with ERDP_FIT_* flags, an optional
 * cache for this mesh (its geometry serves every channel) and optional
 * values of the MMSODD map for a fit whose opts->mmsodd is NULL. */
erd_status erdp_mesh_fit_core(erd_mesh *mesh, const erd_image *image, uint32_t channel,
                              const erd_fit_options *opts, erd_fit_report *report,
                              double *u_out, unsigned flags, erdp_fit_cache *cache,
                              const erdp_mm_source *mm_source);

/* Every channel of a mesh from an image of the same channels (the colour
 * transform first): the fit of erd_mesh_fit_report(), with ERDP_FIT_*
 * flags and an optional cache. */
erd_status erdp_mesh_fit_channels(erd_mesh *mesh, const erd_image *image,
                                  const erd_fit_options *opts, erd_fit_report *report,
                                  unsigned flags, erdp_fit_cache *cache);

#endif
