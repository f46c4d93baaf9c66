/* CSR pattern of the wedge graph and masked, Jacobi-preconditioned CG. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fit/fit_sparse.h"

void erdp_wedge_graph_free(erdp_wedge_graph *g, const erd_allocator *a)
{
    if (g == NULL)
        return;
    erdp_free(a, g->row);
    erdp_free(a, g->col);
    erdp_free(a, g->diag);
    erdp_free(a, g);
}

static int cmp_u32(const void *pa, const void *pb)
{
    uint32_t a = *(const uint32_t *)pa, b = *(const uint32_t *)pb;
    return (a > b) - (a < b);
}

static void sort_small(uint32_t *v, uint32_t n)
{
    uint32_t i, j;
    if (n > 32) {
        qsort(v, n, sizeof *v, cmp_u32);
        return;
    }
    for (i = 1; i < n; i++) {
        uint32_t x = v[i];
        for (j = i; j > 0 && v[j - 1] > x; j--)
            v[j] = v[j - 1];
        v[j] = x;
    }
}

/* The distinct wedges of the faces fl[0..nfl) (a face's three, k's own
 * included), stamped k, into out (when not NULL); returns their count. */
static uint32_t row_columns(const erd_mesh *mesh, const uint32_t *fl, uint32_t nfl, uint32_t k,
                            uint32_t *stamp, uint32_t *out)
{
    uint32_t i, j, m = 0;
    for (i = 0; i < nfl; i++) {
        const uint32_t *w = mesh->face_w + 3 * (size_t)fl[i];
        for (j = 0; j < 3; j++)
            if (stamp[w[j]] != k) {
                stamp[w[j]] = k;
                if (out != NULL)
                    out[m] = w[j];
                m++;
            }
    }
    return m;
}

erd_status erdp_wedge_graph_build(const erd_mesh *mesh, const erd_allocator *a,
                                  erdp_wedge_graph **out)
{
    erdp_wedge_graph *g;
    uint32_t n = mesh->nwedges, nf = mesh->nfaces, f, k, pass, *fstart = NULL, *flist = NULL,
             *stamp = NULL;
    size_t entries = (size_t)nf * 9;
    if (entries / 9 != nf || entries > UINT32_MAX)
        return ERD_E_LIMIT;
    g = erdp_calloc(a, 1, sizeof *g);
    if (g == NULL)
        return ERD_E_NOMEM;
    g->n = n;
    g->row = erdp_calloc(a, (size_t)n + 1, sizeof(uint32_t));
    g->diag = erdp_malloc_array(a, n ? n : 1, sizeof(uint32_t));
    fstart = erdp_calloc(a, (size_t)n + 1, sizeof(uint32_t));
    flist = erdp_malloc_array(a, (size_t)nf * 3 + 1, sizeof(uint32_t));
    stamp = erdp_malloc_array(a, n ? n : 1, sizeof(uint32_t));
    if (g->row == NULL || g->diag == NULL || fstart == NULL || flist == NULL || stamp == NULL)
        goto nomem;
    /* the faces of every wedge (a face's three corners have three distinct
     * wedges); then row k's columns are the distinct wedges of k's faces,
     * counted in a first pass (which sizes col exactly) and written and
     * sorted in a second */
    for (f = 0; f < nf; f++)
        for (k = 0; k < 3; k++)
            fstart[mesh->face_w[3 * (size_t)f + k] + 1]++;
    for (k = 0; k < n; k++)
        fstart[k + 1] += fstart[k];
    for (f = 0; f < nf; f++)
        for (k = 0; k < 3; k++)
            flist[fstart[mesh->face_w[3 * (size_t)f + k]]++] = f;
    for (k = n; k > 0; k--) /* fstart[k] ended row k: shift back to starts */
        fstart[k] = fstart[k - 1];
    fstart[0] = 0;
    for (pass = 0; pass < 2; pass++) {
        for (k = 0; k < n; k++)
            stamp[k] = UINT32_MAX;
        if (pass == 1) {
            g->col = erdp_malloc_array(a, g->row[n] ? g->row[n] : 1, sizeof(uint32_t));
            if (g->col == NULL)
                goto nomem;
        }
        for (k = 0; k < n; k++) {
            const uint32_t *fl = flist + fstart[k];
            uint32_t nfl = fstart[k + 1] - fstart[k], *row, m, i;
            if (pass == 0) {
                g->row[k + 1] = g->row[k] + row_columns(mesh, fl, nfl, k, stamp, NULL);
                continue;
            }
            row = g->col + g->row[k];
            m = row_columns(mesh, fl, nfl, k, stamp, row);
            sort_small(row, m);
            /* a wedge without faces (1-D lone vertices never: each has a
             * face) gets no diagonal; mark it so the solver keeps it fixed */
            g->diag[k] = UINT32_MAX;
            for (i = 0; i < m; i++)
                if (row[i] == k)
                    g->diag[k] = g->row[k] + i;
        }
    }
    erdp_free(a, fstart);
    erdp_free(a, flist);
    erdp_free(a, stamp);
    *out = g;
    return ERD_OK;
nomem:
    erdp_free(a, fstart);
    erdp_free(a, flist);
    erdp_free(a, stamp);
    erdp_wedge_graph_free(g, a);
    return ERD_E_NOMEM;
}

void erdp_wedge_graph_face_slots(const erdp_wedge_graph *g, const uint32_t w[3],
                                 uint32_t slot[9])
{
    const uint32_t w0 = w[0], w1 = w[1], w2 = w[2];
    uint32_t i, e;
    for (i = 0; i < 3; i++) {
        /* one pass over the row (a handful of columns) finds all three;
         * each is there once, so sums of the matches need no branch */
        const uint32_t *col = g->col, lo = g->row[w[i]], hi = g->row[w[i] + 1];
        uint32_t s0 = 0, s1 = 0, s2 = 0;
        for (e = lo; e < hi; e++) {
            uint32_t c = col[e];
            s0 += (uint32_t)(c == w0) * e;
            s1 += (uint32_t)(c == w1) * e;
            s2 += (uint32_t)(c == w2) * e;
        }
        slot[3 * i] = s0;
        slot[3 * i + 1] = s1;
        slot[3 * i + 2] = s2;
    }
}

void erdp_csr_mul(const erdp_wedge_graph *g, const double *val, const double *x, double *y)
{
    uint32_t k;
    for (k = 0; k < g->n; k++) {
        double s = 0.0;
        uint32_t i;
        for (i = g->row[k]; i < g->row[k + 1]; i++)
            s += val[i] * x[g->col[i]];
        y[k] = s;
    }
}

int erdp_cg_solve(const erdp_wedge_graph *g, const double *val, const double *b,
                  const uint8_t *free_mask, double tol, uint32_t max_iter, double *x,
                  const erd_allocator *a)
{
    uint32_t n = g->n, k, it;
    double *r, *z, *p, *ap, *dinv, rz, bnorm = 0.0, rnorm;
    r = erdp_malloc_array(a, (size_t)n * 5 + 1, sizeof(double));
    if (r == NULL)
        return -1;
    z = r + n;
    p = z + n;
    ap = p + n;
    dinv = ap + n;
    erdp_csr_mul(g, val, x, ap);
    rz = 0.0;
    for (k = 0; k < n; k++) {
        int fr = free_mask[k] && g->diag[k] != UINT32_MAX && val[g->diag[k]] > 0.0;
        dinv[k] = fr ? 1.0 / val[g->diag[k]] : 0.0;
        r[k] = fr ? b[k] - ap[k] : 0.0;
        bnorm += fr ? b[k] * b[k] : 0.0;
        z[k] = dinv[k] * r[k];
        p[k] = z[k];
        rz += r[k] * z[k];
    }
    bnorm = sqrt(bnorm);
    for (it = 0; it < max_iter; it++) {
        double pap = 0.0, alpha, rz_new = 0.0, beta;
        rnorm = 0.0;
        for (k = 0; k < n; k++)
            rnorm += r[k] * r[k];
        if (sqrt(rnorm) <= tol * bnorm || rz <= 0.0)
            break;
        erdp_csr_mul(g, val, p, ap);
        for (k = 0; k < n; k++) {
            if (dinv[k] == 0.0)
                ap[k] = 0.0;
            pap += p[k] * ap[k];
        }
        if (!(pap > 0.0))
            break;
        alpha = rz / pap;
        for (k = 0; k < n; k++) {
            x[k] += alpha * p[k];
            r[k] -= alpha * ap[k];
            z[k] = dinv[k] * r[k];
            rz_new += r[k] * z[k];
        }
        beta = rz_new / rz;
        rz = rz_new;
        for (k = 0; k < n; k++)
            p[k] = z[k] + beta * p[k];
    }
    erdp_free(a, r);
    return (int)it;
}
