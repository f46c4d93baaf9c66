/*
 * Rate-distortion rounding of wedge values (value_rdo.h).
 *
 * A least-squares fit spends a residual on every wedge whose value strays
 * a grid step from its neighbours' prediction, however little that step
 * buys. Walking the wedges in the order the encoder codes them, with the
 * encoder's own predictor over the values already decided, each wedge may
 * instead take the prediction (a zero residual, the cheapest symbol) or
 * the grid point one step towards it, whichever minimises
 * SE + lambda * step^2 * bits. SE is exact: the faces the wedge's value
 * reaches are evaluated again. The bit count is the exp-Golomb length of
 * the residual's index, a proxy for what the adaptive coder spends.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "codec/contexts.h"
#include "codec/value_predict.h"
#include "fit/fit.h"
#include "generate/value_rdo.h"
#include "model/mesh_impl.h"
#include "model/raster.h"

/* Bits of a residual r in the proxy: 1 for zero; else a zero flag, a sign
 * and the exp-Golomb code of |r| - 1. */
static double residual_bits(int32_t r)
{
    uint32_t a = (uint32_t)(r < 0 ? -r : r), n = 0;
    if (a == 0)
        return 1.0;
    while ((a >> n) > 1)
        n++;
    return 2.0 + 2.0 * (double)n + 1.0;
}

/* Squared error of the faces in fl[0..nf) with values z. */
static uint64_t faces_se(const erd_mesh *m, const uint16_t *z, const uint16_t *plane,
                         const uint32_t *fl, uint32_t nf)
{
    uint64_t se = 0;
    uint32_t i;
    for (i = 0; i < nf; i++)
        se += erdp_face_squared_error(m, z, plane, fl[i]);
    return se;
}

static int cmp_rank(const void *pa, const void *pb)
{
    const uint64_t *a = pa, *b = pb;
    return *a < *b ? -1 : *a > *b;
}

/* What every channel's pass shares: the faces each wedge reaches
 * (wf[first[w] .. first[w+1])) and the vertices in coding order. */
typedef struct rdo_mesh {
    const erd_mesh *m;
    uint32_t *first, *wf;
    uint64_t *order;
} rdo_mesh;

/* One channel's values z (against `plane`) in coding order, with the
 * file's predictor over the values already decided. */
static erd_status round_channel(const rdo_mesh *r, uint16_t *z, const uint16_t *plane,
                                uint32_t step, double lambda, const erd_allocator *a)
{
    const erd_mesh *m = r->m;
    uint32_t qmax = erdp_qmax(m->bits, step), i, k;
    double mu = lambda * (double)step * (double)step;
    erdp_pred p;
    erd_status st = erdp_pred_init(&p, m, (qmax + 1) / 2, a);
    if (st != ERD_OK)
        return st;
    for (i = 0; i < m->nverts && st == ERD_OK; i++) {
        uint32_t v = (uint32_t)(r->order[i] & 0xffffffffu), first = m->vert_wfirst[v];
        uint32_t count = m->vert_wfirst[v + 1] - first;
        for (k = 0; k < count && st == ERD_OK; k++) {
            uint32_t w = first + k, pred, q = erdp_grid_index(z[w], step), cand[3], nc = 1, j;
            const uint32_t *fl = r->wf + r->first[w];
            uint32_t nfl = r->first[w + 1] - r->first[w], best;
            uint16_t own = z[w];
            uint64_t se0;
            double bestj;
            int cls;
            st = erdp_pred_wedge(&p, a, v, first, k, &pred, &cls);
            if (st != ERD_OK)
                break;
            if (q > qmax)
                q = qmax;
            best = q;
            if (q != pred) {
                cand[0] = q;
                cand[nc++] = pred;
                if (q > pred + 1)
                    cand[nc++] = q - 1;
                else if (q + 1 < pred)
                    cand[nc++] = q + 1;
                se0 = faces_se(m, z, plane, fl, nfl);
                bestj = mu * residual_bits((int32_t)q - (int32_t)pred);
                for (j = 1; j < nc; j++) {
                    uint64_t se;
                    double jj;
                    z[w] = erdp_grid_value(cand[j], m->maxval, step);
                    se = faces_se(m, z, plane, fl, nfl);
                    jj = (double)se - (double)se0 +
                         mu * residual_bits((int32_t)cand[j] - (int32_t)pred);
                    if (jj < bestj) {
                        bestj = jj;
                        best = cand[j];
                    }
                }
                z[w] = best == q ? own : erdp_grid_value(best, m->maxval, step);
            }
            erdp_pred_store(&p, w, best, (int32_t)best - (int32_t)pred);
        }
    }
    erdp_pred_free(&p, a);
    return st;
}

erd_status erdp_values_rdo(erd_mesh *m, uint32_t c0, uint32_t c1, const uint16_t *planes,
                           uint32_t step, double lambda, const erd_allocator *a)
{
    uint32_t K = m->nwedges, nf = m->nfaces, i, f, k, c, *fill = NULL;
    size_t npix = (size_t)m->width * m->height;
    rdo_mesh r;
    erd_status st = ERD_OK;

    if (!(lambda > 0.0) || K == 0 || m->one_d)
        return ERD_OK;
    r.m = m;
    /* faces by wedge: the faces whose corners see it */
    r.first = erdp_calloc(a, (size_t)K + 1, sizeof *r.first);
    fill = erdp_malloc_array(a, (size_t)K + 1, sizeof *fill);
    r.wf = erdp_malloc_array(a, (size_t)nf * 3 + 1, sizeof *r.wf);
    r.order = erdp_malloc_array(a, (size_t)m->nverts + 1, sizeof *r.order);
    if (r.first == NULL || fill == NULL || r.wf == NULL || r.order == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    for (i = 0; i < 3 * nf; i++)
        r.first[m->face_w[i] + 1]++;
    for (k = 0; k < K; k++)
        r.first[k + 1] += r.first[k];
    memcpy(fill, r.first, (size_t)K * sizeof *fill);
    for (f = 0; f < nf; f++)
        for (i = 0; i < 3; i++) {
            uint32_t w = m->face_w[3 * (size_t)f + i];
            /* a face lists a wedge once even if two corners saw it */
            if (fill[w] == r.first[w] || r.wf[fill[w] - 1] != f)
                r.wf[fill[w]++] = f;
        }
    /* vertices by raster rank, as the encoder codes them */
    for (i = 0; i < m->nverts; i++)
        r.order[i] = ((uint64_t)((uint32_t)m->vxy[2 * (size_t)i + 1] * m->width +
                                 (uint32_t)m->vxy[2 * (size_t)i])
                      << 32) | i;
    qsort(r.order, m->nverts, sizeof *r.order, cmp_rank);
    for (c = c0; c < c1 && st == ERD_OK; c++)
        st = round_channel(&r, erdp_mesh_plane(m, c), planes + c * npix, step, lambda, a);
done:
    erdp_free(a, r.first);
    erdp_free(a, fill);
    erdp_free(a, r.wf);
    erdp_free(a, r.order);
    return st;
}
