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
    erdp_free(a, g->face_slot);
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

erd_status erdp_wedge_graph_build(const erd_mesh *mesh, const erd_allocator *a,
                                  erdp_wedge_graph **out)
{
    erdp_wedge_graph *g;
    uint32_t n = mesh->nwedges, nf = mesh->nfaces, f, k, *cnt = NULL, *tmp = NULL, *stamp = NULL,
             *pos = NULL, *col;
    size_t entries = (size_t)nf * 9;
    if (entries / 9 != nf || entries > UINT32_MAX)
        return ERD_E_LIMIT;
    g = erdp_calloc(a, 1, sizeof *g);
    if (g == NULL)
        return ERD_E_NOMEM;
    g->n = n;
    g->row = erdp_calloc(a, (size_t)n + 1, sizeof(uint32_t));
    g->diag = erdp_malloc_array(a, n ? n : 1, sizeof(uint32_t));
    g->face_slot = erdp_malloc_array(a, entries ? entries : 1, sizeof(uint32_t));
    g->col = erdp_malloc_array(a, entries ? entries : 1, sizeof(uint32_t));
    cnt = erdp_calloc(a, (size_t)n + 1, sizeof(uint32_t));
    tmp = erdp_malloc_array(a, entries ? entries : 1, sizeof(uint32_t));
    stamp = erdp_malloc_array(a, n ? n : 1, sizeof(uint32_t));
    pos = erdp_malloc_array(a, n ? n : 1, sizeof(uint32_t));
    if (g->row == NULL || g->diag == NULL || g->face_slot == NULL || g->col == NULL ||
        cnt == NULL || tmp == NULL || stamp == NULL || pos == NULL)
        goto nomem;
    /* bucket the 9 entries e = 9f + 3i + j of each face by their row w[i]
     * (counting sort); then per row: its distinct columns (a stamp per
     * column says which row saw it last), sorted, give the slots, and a
     * column -> slot table gives every entry its slot without a search */
    for (f = 0; f < nf; f++)
        for (k = 0; k < 3; k++)
            cnt[mesh->face_w[3 * (size_t)f + k] + 1] += 3;
    for (k = 0; k < n; k++)
        cnt[k + 1] += cnt[k];
    for (f = 0; f < nf; f++) {
        const uint32_t *w = mesh->face_w + 3 * (size_t)f;
        uint32_t i, j;
        for (i = 0; i < 3; i++)
            for (j = 0; j < 3; j++)
                tmp[cnt[w[i]]++] = 9 * f + 3 * i + j;
    }
    /* cnt[k] now ends row k */
    for (k = 0; k < n; k++)
        stamp[k] = UINT32_MAX;
    {
        uint32_t start = 0, total = 0;
        for (k = 0; k < n; k++) {
            uint32_t end = cnt[k], i, m = 0, *row = g->col + total;
            for (i = start; i < end; i++) {
                uint32_t e = tmp[i], c = mesh->face_w[3 * (size_t)(e / 9) + e % 3];
                if (stamp[c] != k) {
                    stamp[c] = k;
                    row[m++] = c;
                }
            }
            sort_small(row, m);
            for (i = 0; i < m; i++)
                pos[row[i]] = total + i;
            for (i = start; i < end; i++) {
                uint32_t e = tmp[i];
                g->face_slot[e] = pos[mesh->face_w[3 * (size_t)(e / 9) + e % 3]];
            }
            /* a wedge without faces (1-D lone vertices never: each has a
             * face) gets no diagonal; mark it so the solver keeps it fixed */
            g->diag[k] = stamp[k] == k ? pos[k] : UINT32_MAX;
            total += m;
            g->row[k + 1] = total;
            start = end;
        }
        col = erdp_realloc_array(a, g->col, total ? total : 1, sizeof(uint32_t));
        if (col != NULL)
            g->col = col; /* else keep the larger block */
    }
    erdp_free(a, cnt);
    erdp_free(a, tmp);
    erdp_free(a, stamp);
    erdp_free(a, pos);
    *out = g;
    return ERD_OK;
nomem:
    erdp_free(a, cnt);
    erdp_free(a, tmp);
    erdp_free(a, stamp);
    erdp_free(a, pos);
    erdp_wedge_graph_free(g, a);
    return ERD_E_NOMEM;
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
