/* The paper's wedge values (docs/algorithms.md 8.3): per face, least squares of
 * the corners whose vertex is multi-wedge over the pixels the face owns
 * (other corners fixed at phi(v)), then the mean of the corner values of
 * each wedge. Solved in closed form from the per-face moments. */
#include <math.h>
#include <string.h>

#include "fit/fit.h"

/* Solve the n x n (n <= 3) SPD system A x = b by Gaussian elimination
 * with partial pivoting; 0 if singular. */
static int solve_small(int n, double A[3][3], double b[3], double x[3])
{
    int i, j, k;
    for (i = 0; i < n; i++) {
        int p = i;
        for (k = i + 1; k < n; k++)
            if (fabs(A[k][i]) > fabs(A[p][i]))
                p = k;
        if (A[p][i] == 0.0)
            return 0;
        if (p != i) {
            double t;
            for (j = 0; j < n; j++) {
                t = A[i][j];
                A[i][j] = A[p][j];
                A[p][j] = t;
            }
            t = b[i];
            b[i] = b[p];
            b[p] = t;
        }
        for (k = i + 1; k < n; k++) {
            double f = A[k][i] / A[i][i];
            for (j = i; j < n; j++)
                A[k][j] -= f * A[i][j];
            b[k] -= f * b[i];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (j = i + 1; j < n; j++)
            s -= A[i][j] * x[j];
        x[i] = s / A[i][i];
    }
    return 1;
}

static double det_small(int n, double A[3][3])
{
    if (n == 1)
        return A[0][0];
    if (n == 2)
        return A[0][0] * A[1][1] - A[0][1] * A[1][0];
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
           A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

erd_status erdp_face_ls_begin(const erdp_fit_ctx *c, erdp_face_ls *fl)
{
    const erd_mesh *m = c->mesh;
    fl->sum = erdp_calloc(c->a, (size_t)m->nwedges * 2 + 1, sizeof(double));
    if (fl->sum == NULL)
        return ERD_E_NOMEM;
    fl->wsum = fl->sum + m->nwedges;
    return ERD_OK;
}

void erdp_face_ls_add(const erdp_fit_ctx *c, erdp_face_ls *fl, const erdp_moments *mo)
{
    const erd_mesh *m = c->mesh;
    double *sum = fl->sum, *wsum = fl->wsum;
    uint32_t f, k;
    for (f = mo->base; f < mo->base + mo->nfaces; f++) {
        const uint32_t *fv = m->face_v + 3 * (size_t)f, *fw = m->face_w + 3 * (size_t)f;
        const double *r = erdp_moments_r(mo, f);
        double M[9];
        int U[3], F[3], nu = 0, nfix = 0, i, j;
        double A[3][3], b[3], x[3], zf[3], tr = 0.0, det, wt;
        erdp_moments_m(mo, f, M);
        for (i = 0; i < 3; i++) {
            /* a 1-D face repeats its second corner with weight 0: skip it */
            if (m->one_d && i == 2)
                continue;
            if (c->vert_multi[fv[i]])
                U[nu++] = i;
            else {
                zf[nfix] = erdp_fit_phi_v(c, fv[i]);
                F[nfix++] = i;
            }
        }
        if (nu == 0 || erdp_moments_n(mo, f) < (uint32_t)nu)
            continue;
        for (i = 0; i < nu; i++) {
            b[i] = r[U[i]];
            for (j = 0; j < nfix; j++)
                b[i] -= M[3 * U[i] + F[j]] * zf[j];
            for (j = 0; j < nu; j++)
                A[i][j] = M[3 * U[i] + U[j]];
            tr += A[i][i];
        }
        det = det_small(nu, A);
        if (!(tr > 0.0) || det < 1e-9 * pow(tr, nu) || !solve_small(nu, A, b, x))
            continue;
        wt = c->o->weighted_mean ? (double)erdp_moments_n(mo, f) : 1.0;
        for (i = 0; i < nu; i++) {
            k = fw[U[i]];
            sum[k] += wt * x[i];
            wsum[k] += wt;
        }
    }
}

erd_status erdp_face_ls_end(erdp_fit_ctx *c, erdp_face_ls *fl, double *u, uint32_t *empty)
{
    const erd_mesh *m = c->mesh;
    const double *sum = fl->sum, *wsum = fl->wsum;
    uint32_t k, nempty = 0;
    erd_status st = ERD_OK;
    for (k = 0; k < m->nwedges; k++) {
        uint32_t v = m->wedge_vert[k];
        if (!c->vert_multi[v]) {
            u[k] = erdp_fit_phi_v(c, v);
        } else if (wsum[k] > 0.0) {
            u[k] = sum[k] / wsum[k];
        } else {
            /* no face gave a value: the line search when the caller gave
             * an MMSODD map or a source of its values (computing one here would cost
             * more than the whole fit), else phi(v) */
            nempty++;
            if (st == ERD_OK)
                st = erdp_line_search_wedge(c, c->o->mmsodd, k, &u[k]);
        }
    }
    erdp_free(c->a, fl->sum);
    fl->sum = fl->wsum = NULL;
    *empty = nempty;
    return st;
}

erd_status erdp_fit_face_ls(erdp_fit_ctx *c, double *u, uint32_t *empty)
{
    erdp_face_ls fl;
    erd_status st = erdp_face_ls_begin(c, &fl);
    if (st != ERD_OK)
        return st;
    erdp_face_ls_add(c, &fl, &c->mo);
    return erdp_face_ls_end(c, &fl, u, empty);
}
