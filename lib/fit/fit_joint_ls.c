/* liberd's wedge values (docs/algorithms.md 8.5-8.8): all free wedge values solved
 * jointly for the least total squared error.
 *
 * Normal equations N u = b assembled from the per-face moment blocks into
 * the cached CSR pattern; empty wedges (N_kk == 0: no face of theirs owns a
 * pixel) are fixed at the prior; a ridge towards the prior keeps weak wedges
 * well posed; Jacobi-preconditioned CG from the prior. Because the prior is
 * the paper's (unrounded) solution and CG only lowers the regularised
 * energy from its start, the result is never worse than the paper's before
 * rounding. Then rounding, and integer coordinate descent on the quadratic
 * model, kept only if the exact rasterised error does not rise. */
#include <math.h>
#include <string.h>

#include "fit/fit.h"
#include "fit/fit_sparse.h"
#include "model/raster.h"

erd_status erdp_joint_begin(erdp_fit_ctx *c, erdp_joint *js)
{
    const erd_mesh *m = c->mesh;
    erd_status st;
    memset(js, 0, sizeof *js);
    if (c->cache->graph == NULL) {
        st = erdp_wedge_graph_build(m, c->a, &c->cache->graph);
        if (st != ERD_OK)
            return st;
    }
    js->val = erdp_calloc(c->a, (size_t)c->cache->graph->row[m->nwedges] + 1, sizeof(double));
    js->b = erdp_calloc(c->a, (size_t)m->nwedges * 3 + 1, sizeof(double));
    if (js->val == NULL || js->b == NULL) {
        erdp_joint_free(c, js);
        return ERD_E_NOMEM;
    }
    return ERD_OK;
}

void erdp_joint_add(const erdp_fit_ctx *c, erdp_joint *js, const erdp_moments *mo)
{
    const erd_mesh *m = c->mesh;
    const erdp_wedge_graph *g = c->cache->graph;
    double *val = js->val, *b = js->b;
    uint32_t f;
    for (f = mo->base; f < mo->base + mo->nfaces; f++) {
        const uint32_t *w = m->face_w + 3 * (size_t)f;
        const double *r = erdp_moments_r(mo, f);
        uint32_t slot[9];
        double M[9];
        int i;
        erdp_wedge_graph_face_slots(g, w, slot);
        erdp_moments_m(mo, f, M);
        for (i = 0; i < 9; i++)
            val[slot[i]] += M[i];
        for (i = 0; i < 3; i++)
            b[w[i]] += r[i];
    }
}

void erdp_joint_free(const erdp_fit_ctx *c, erdp_joint *js)
{
    erdp_free(c->a, js->val);
    erdp_free(c->a, js->b);
    js->val = js->b = NULL;
}

erd_status erdp_fit_joint_ls(erdp_fit_ctx *c, erdp_joint *js, const double *prior, double *u,
                             uint16_t *vals, erd_fit_report *rep)
{
    erd_mesh *m = c->mesh;
    const erd_fit_options *o = c->o;
    const erdp_wedge_graph *g = c->cache->graph;
    uint32_t K = m->nwedges, k, nfree = 0, nempty = 0, sweep;
    const uint32_t step = o->value_step > 0 ? o->value_step : 1,
                   qmax = erdp_grid_qmax(m->maxval, step);
    double *val = js->val, *b = js->b, *rhs, *grad = NULL, *ui, *dsave, mean_diag = 0.0;
    uint8_t *mask = NULL;
    uint16_t *refined = NULL;
    uint64_t *face_se = NULL;
    int iters;
    erd_status st = ERD_OK;

    mask = erdp_calloc(c->a, (size_t)K + 1, 1);
    refined = erdp_malloc_array(c->a, (size_t)K + 1, sizeof(uint16_t));
    if (mask == NULL || refined == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    /* b, rhs and the saved diagonal; the refinement's gradient and integer
     * values are allocated after the solve, whose scratch is gone then */
    rhs = b + K;
    dsave = rhs + K;

    for (k = 0; k < K; k++) {
        double d = g->diag[k] == UINT32_MAX ? 0.0 : val[g->diag[k]];
        int fr = o->all_free || c->vert_multi[m->wedge_vert[k]];
        if (fr && !(d > 0.0)) {
            nempty++;
            fr = 0;
        }
        mask[k] = (uint8_t)fr;
        if (fr) {
            nfree++;
            mean_diag += d;
        }
    }
    mean_diag = nfree ? mean_diag / nfree : 0.0;
    /* the ridge on the diagonal for the solve, N itself kept for the
     * refinement: the free rows' diagonal entries are saved and put back
     * (an exact copy, where subtracting the ridge again would round) */
    for (k = 0; k < K; k++) {
        rhs[k] = b[k];
        u[k] = prior[k];
        if (mask[k]) {
            double d = val[g->diag[k]], mu = 1e-6 * mean_diag + (d < 0.25 ? 1.0 : 0.0);
            dsave[k] = d;
            val[g->diag[k]] += mu;
            rhs[k] += mu * prior[k];
        }
    }
    iters = erdp_cg_solve(g, val, rhs, mask, o->cg_tolerance, o->cg_max_iterations, u, c->a);
    for (k = 0; k < K; k++)
        if (mask[k])
            val[g->diag[k]] = dsave[k];
    if (iters < 0) {
        st = ERD_E_NOMEM;
        goto done;
    }
    rep->iterations = (uint32_t)iters;
    rep->empty_wedges = nempty;
    if (!(c->flags & ERDP_FIT_NO_UNROUNDED))
        rep->se_unrounded = erdp_moments_total_se(m, &c->mo, u);

    for (k = 0; k < K; k++)
        vals[k] = erdp_round_grid(u[k], m->maxval, o->value_step);
    rep->refined = 0;
    if (c->flags & ERDP_FIT_VALUES_ONLY) /* never set with o->refine (fit.c) */
        goto done;
    face_se = erdp_malloc_array(c->a, (size_t)m->nfaces + 1, sizeof(uint64_t));
    if (face_se == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    rep->se_rounded = erdp_fit_squared_error(c, vals, face_se);
    rep->se_final = rep->se_rounded;
    if (!o->refine)
        goto done;

    /* coordinate descent on the value grid (integers when value_step is 1)
     * on SE(u) = u'Nu - 2b'u + s: with the gradient half g = N u - b, a step
     * delta at k changes SE by N_kk delta^2 + 2 delta g_k */
    grad = erdp_malloc_array(c->a, (size_t)K * 2 + 1, sizeof(double));
    if (grad == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    ui = grad + K;
    memcpy(refined, vals, (size_t)K * sizeof(uint16_t));
    for (k = 0; k < K; k++)
        ui[k] = refined[k];
    erdp_csr_mul(g, val, ui, grad);
    for (k = 0; k < K; k++)
        grad[k] -= b[k];
    for (sweep = 0; sweep < o->refine_sweeps; sweep++) {
        uint32_t changed = 0;
        for (k = 0; k < K; k++) {
            double nkk, best = 0.0;
            int delta = 0, dd;
            uint32_t i;
            if (!mask[k])
                continue;
            nkk = val[g->diag[k]];
            for (dd = -1; dd <= 1; dd += 2) {
                uint32_t q = erdp_grid_index(refined[k], step);
                double de;
                int step_to;
                if ((dd < 0 && q == 0) || (dd > 0 && q >= qmax))
                    continue;
                step_to = (int)erdp_grid_value(dd < 0 ? q - 1 : q + 1, m->maxval, step) -
                          (int)refined[k];
                if (step_to == 0)
                    continue;
                de = nkk * (double)step_to * step_to + 2.0 * step_to * grad[k];
                if (de < best - 1e-9 * nkk) {
                    best = de;
                    delta = step_to;
                }
            }
            if (delta == 0)
                continue;
            refined[k] = (uint16_t)(refined[k] + delta);
            for (i = g->row[k]; i < g->row[k + 1]; i++)
                grad[g->col[i]] += val[i] * delta;
            changed++;
        }
        if (changed == 0)
            break;
    }
    {
        /* exact error of the refined values: only faces with a changed
         * corner need a new pixel pass */
        uint64_t se = erdp_fit_squared_error_update(c, vals, refined, face_se, rep->se_rounded);
        if (se <= rep->se_rounded) {
            for (k = 0; k < K; k++)
                rep->refined += refined[k] != vals[k];
            memcpy(vals, refined, (size_t)K * sizeof(uint16_t));
            rep->se_final = se;
        }
    }
done:
    erdp_joint_free(c, js);
    erdp_free(c->a, grad);
    erdp_free(c->a, mask);
    erdp_free(c->a, refined);
    erdp_free(c->a, face_se);
    return st;
}
