/* Thinning (thin.h). */
#include <math.h>
#include <string.h>

#include "generate/thin.h"
#include "geometry/cdt_remove.h"

/* The significance of free vertex u (thin.h), INFINITY for a corner, a
 * vertex with a constrained edge or a degenerate neighbourhood. */
static erd_status significance(erdp_gstate *g, uint32_t u, double *sig)
{
    uint32_t k, nw, j;
    int32_t ux = g->vx[u], uy = g->vy[u];
    int fan = ux == 0 || uy == 0 || (uint32_t)ux == g->w - 1 || (uint32_t)uy == g->h - 1;
    double A[6] = {0}, B[3 * 4] = {0}, area = 0.0, zu[4], det, sum;
    uint32_t c, n = g->nch;
    erd_status st;
    *sig = INFINITY;
    if (u < 4)
        return ERD_OK;
    st = erdp_gstate_star(g, u, &k, &nw);
    if (st != ERD_OK)
        return st;
    for (c = 0; c < n; c++)
        zu[c] = g->cv[(size_t)g->star[0] * n + c];
    for (j = 0; j < k; j++) {
        uint32_t he = g->star[j], t = he / 3u, i = he % 3u, i1 = (i + 1) % 3u, i2 = (i + 2) % 3u;
        uint32_t nb[2], q, cnt = 1, v1 = g->tv[3 * (size_t)t + i1], v2 = g->tv[3 * (size_t)t + i2];
        if (((g->tc[t] >> i) & 1u) || ((g->tc[t] >> i2) & 1u))
            return ERD_OK; /* a constrained edge at u */
        area += 0.5 * (double)(((int64_t)g->vx[v1] - ux) * ((int64_t)g->vy[v2] - uy) -
                               ((int64_t)g->vy[v1] - uy) * ((int64_t)g->vx[v2] - ux));
        nb[0] = i1;
        if (j + 1 == k && fan) /* the last triangle of a fan brings its far neighbour */
            nb[cnt++] = i2;
        for (q = 0; q < cnt; q++) {
            uint32_t o = g->tv[3 * (size_t)t + nb[q]];
            double dx = (double)(g->vx[o] - ux), dy = (double)(g->vy[o] - uy);
            const double *z = g->cv + (3 * (size_t)t + nb[q]) * n;
            A[0] += 1.0;
            A[1] += dx;
            A[2] += dy;
            A[3] += dx * dx;
            A[4] += dx * dy;
            A[5] += dy * dy;
            for (c = 0; c < n; c++) {
                B[3 * c] += z[c];
                B[3 * c + 1] += dx * z[c];
                B[3 * c + 2] += dy * z[c];
            }
        }
    }
    /* the plane a0 + b dx + c dy: a0 by Cramer's rule */
    det = A[0] * (A[3] * A[5] - A[4] * A[4]) - A[1] * (A[1] * A[5] - A[4] * A[2]) +
          A[2] * (A[1] * A[4] - A[3] * A[2]);
    if (!(fabs(det) > 1e-9 * (A[3] * A[5] + 1.0)))
        return ERD_OK;
    /* per channel: a0 by Cramer's rule; the channels' errors weighted */
    sum = 0.0;
    for (c = 0; c < n; c++) {
        const double *b = B + 3 * c;
        double a0 = (b[0] * (A[3] * A[5] - A[4] * A[4]) - A[1] * (b[1] * A[5] - A[4] * b[2]) +
                     A[2] * (b[1] * A[4] - A[3] * b[2])) /
                    det;
        sum += g->wch[c] * ((zu[c] - a0) * (zu[c] - a0) * area / 6.0);
    }
    *sig = sum;
    return ERD_OK;
}

static erd_status rank(erdp_gstate *g, erdp_iheap *h, uint32_t u)
{
    double sig;
    erd_status st = significance(g, u, &sig);
    if (st != ERD_OK)
        return st;
    if (sig < INFINITY)
        erdp_iheap_set(h, u, sig);
    else
        erdp_iheap_remove(h, u);
    return ERD_OK;
}

/* Remove free vertex v and bring the state and the ranking up to date. */
static erd_status remove_vertex(erdp_gstate *g, erdp_iheap *h, uint32_t v, uint32_t sweeps)
{
    uint32_t k, nw, j, moved, tm[4], ntm, nt, ntouched;
    const uint32_t *touched;
    int32_t x = g->vx[v], y = g->vy[v];
    size_t c;
    erd_status st = erdp_cdt_remove_vertex(g->cdt, v, &moved, tm, &ntm, &touched, &ntouched);
    if (st != ERD_OK)
        return st;
    erdp_iheap_remove(h, v);
    g->occ[(size_t)y * g->w + (size_t)x] = 0;
    g->epoch++;
    g->chg.len = 0;
    /* moved triangles keep their records under the new id */
    for (j = 0; j < ntm; j++) {
        uint32_t from = tm[2 * j], to = tm[2 * j + 1];
        memcpy(g->tv + 3 * (size_t)to, g->tv + 3 * (size_t)from, 3 * sizeof *g->tv);
        memcpy(g->mo + (size_t)g->ms * to, g->mo + (size_t)g->ms * from, g->ms * sizeof *g->mo);
        memcpy(g->cv + 3 * (size_t)g->nch * to, g->cv + 3 * (size_t)g->nch * from,
               3 * g->nch * sizeof *g->cv);
        g->tc[to] = g->tc[from];
    }
    nt = erd_cdt_triangle_count(g->cdt);
    for (j = nt; j < nt + 2 && j < g->tcap; j++)
        g->tv[3 * (size_t)j] = g->tv[3 * (size_t)j + 1] = g->tv[3 * (size_t)j + 2] = ERDP_GS_NONE;
    /* the triangles the retriangulation wrote (copied before the next CDT
     * call overwrites the list) */
    for (j = 0; j < ntouched; j++)
        if ((st = erdp_gstate_mark_changed(g, touched[j])) != ERD_OK)
            return st;
    if (moved != ERD_NONE) {
        /* the last vertex is now v */
        erdp_gstate_vertex(g, v, g->vx[moved], g->vy[moved]);
        erdp_iheap_rename(h, moved, v);
        st = erdp_gstate_star(g, v, &k, &nw);
        if (st != ERD_OK)
            return st;
        for (j = 0; j < k; j++) {
            uint32_t t = g->star[j] / 3u, i;
            for (i = 0; i < 3; i++)
                if (g->tv[3 * (size_t)t + i] == moved)
                    g->tv[3 * (size_t)t + i] = v;
        }
    }
    /* a moved triangle the retriangulation did not write is unchanged
     * unless it was one of the moved vertex's (renamed above) */
    st = erdp_gstate_commit(g, sweeps);
    /* the vertices of the changed triangles, whose stars or values moved */
    for (c = 0; st == ERD_OK && c < g->verts.len; c++)
        st = rank(g, h, ((const uint32_t *)g->verts.data)[c]);
    return st;
}

erd_status erdp_thin_points(erdp_gstate *g, uint32_t n, uint32_t sweeps)
{
    erdp_iheap h;
    uint32_t v, nv = erd_cdt_vertex_count(g->cdt);
    erd_status st;
    if (n < 4)
        return ERD_E_INVALID_ARG;
    erdp_iheap_init(&h, 1);
    st = erdp_iheap_reserve(&h, nv, g->a);
    g->track_faces = 0;
    for (v = 4; st == ERD_OK && v < nv; v++)
        st = rank(g, &h, v);
    while (st == ERD_OK && erd_cdt_vertex_count(g->cdt) > n) {
        if (h.n == 0) {
            st = ERD_E_LIMIT; /* only constrained vertices left */
            break;
        }
        st = remove_vertex(g, &h, erdp_iheap_top(&h), sweeps);
    }
    erdp_iheap_free(&h, g->a);
    return st;
}
