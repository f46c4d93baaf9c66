/*
 * Greedy insertion driven by the mesh's own squared error (greedy.h).
 *
 * The state follows the CDT through its public API. Per triangle slot
 * (CDT triangle id) it keeps the vertices and constrained mask as last seen
 * (to tell which triangles an operation changed), the least-squares moments
 * of the pixels the triangle owns (formats/raster.md ownership, the same
 * moments as lib/model/fit_moments.c: SE(z) = z'Mz - 2r'z + s), and the
 * value of each corner's wedge. A point insertion changes exactly the star
 * of the new vertex (every other triangle keeps its id and corners); a
 * constraint insertion only flips inside the triangles it crosses, so the
 * triangles whose corners or flags differ from the record are the changed
 * ones. Untouched triangles keep their moments; each changed one costs one
 * pass over its pixels.
 *
 * Wedge values: all corners of a wedge (a vertex's fan between two boundary
 * edges, formats/raster.md 2) hold the same value. After a change, a corner
 * of a changed triangle takes the value its wedge has in an unchanged
 * triangle; a wedge with none (a new vertex) starts at the pixel's own value
 * and is solved by least squares over its faces with the other corners
 * fixed, then `sweeps` Gauss-Seidel sweeps re-solve every wedge of every
 * vertex of the changed triangles. The faces whose corners moved get their
 * error again from their moments, in O(1), and go back into a max-heap of
 * faces by squared error (stale entries are skipped by a per-slot stamp).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/generate_impl.h"
#include "generate/greedy.h"
#include "model/span.h"

#define GR_NONE UINT32_MAX
/* Gauss-Seidel sweeps over the four corners of the first two triangles. */
#define GR_INITIAL_SWEEPS 8u

typedef struct heap_ent {
    double key;
    uint32_t t, stamp;
} heap_ent;

typedef struct gr {
    const erd_allocator *a;
    const uint16_t *img;
    uint32_t w, h, maxv, n;
    erd_cdt *cdt;
    /* per triangle slot */
    uint32_t tcap;
    uint32_t *tv;    /* 3 per slot: corners as last seen, GR_NONE: never seen */
    uint8_t *tc;     /* constrained mask as last seen */
    double *mo;      /* 10 per slot: M00 M01 M02 M11 M12 M22 r0 r1 r2 s */
    double *cv;      /* 3 per slot: the value of each corner's wedge */
    uint32_t *stamp; /* heap version */
    uint32_t *tmark; /* epoch mark (dirty list) */
    /* per vertex (at most n) */
    uint32_t *vmark;
    uint8_t *vnew;
    uint32_t epoch;
    /* per pixel */
    uint8_t *occ;
    /* heap */
    heap_ent *heap;
    size_t hn, hcap;
    /* scratch */
    uint32_t *star, *swid, starcap;
    erdp_vec chg, dirty, verts;
    /* candidate polylines */
    const erdp_pslg *cand, *seed;
    uint32_t *near;  /* per pixel: the nearest candidate segment within edge_dist */
    uint8_t *sdone;  /* per segment: inserted or given up */
    uint32_t *adj_first, *adj; /* point -> its segments (CSR) */
    double edge_dist, edge_bias;
    uint32_t sweeps, window, reach, piece_limit;
    double *wbuf;
    size_t wcap;
    erdp_greedy_stats stats;
} gr;

static const int midx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* ------------------------------------------------------------ heap */

static int heap_before(const heap_ent *x, const heap_ent *y)
{
    if (x->key != y->key)
        return x->key > y->key;
    return x->t < y->t;
}

static erd_status heap_push(gr *g, double key, uint32_t t, uint32_t stamp)
{
    size_t i;
    if (g->hn == g->hcap) {
        size_t cap = g->hcap < 64 ? 64 : 2 * g->hcap;
        heap_ent *nh = erdp_realloc_array(g->a, g->heap, cap, sizeof *nh);
        if (nh == NULL)
            return ERD_E_NOMEM;
        g->heap = nh;
        g->hcap = cap;
    }
    i = g->hn++;
    g->heap[i].key = key;
    g->heap[i].t = t;
    g->heap[i].stamp = stamp;
    while (i > 0) {
        size_t p = (i - 1) / 2;
        heap_ent tmp;
        if (!heap_before(&g->heap[i], &g->heap[p]))
            break;
        tmp = g->heap[i];
        g->heap[i] = g->heap[p];
        g->heap[p] = tmp;
        i = p;
    }
    return ERD_OK;
}

static heap_ent heap_pop(gr *g)
{
    heap_ent top = g->heap[0];
    size_t i = 0;
    g->heap[0] = g->heap[--g->hn];
    for (;;) {
        size_t l = 2 * i + 1, r = l + 1, m = i;
        heap_ent tmp;
        if (l < g->hn && heap_before(&g->heap[l], &g->heap[m]))
            m = l;
        if (r < g->hn && heap_before(&g->heap[r], &g->heap[m]))
            m = r;
        if (m == i)
            break;
        tmp = g->heap[i];
        g->heap[i] = g->heap[m];
        g->heap[m] = tmp;
        i = m;
    }
    return top;
}

/* ------------------------------------------------------- slot arrays */

static erd_status ensure_slots(gr *g, uint32_t nt)
{
    uint32_t cap, t;
    if (nt <= g->tcap)
        return ERD_OK;
    cap = g->tcap < 64 ? 64 : g->tcap;
    while (cap < nt)
        cap = cap > UINT32_MAX / 2 ? nt : 2 * cap;
#define GROW(p, k)                                                                             \
    do {                                                                                       \
        void *q = erdp_realloc_array(g->a, (p), (size_t)cap * (k), sizeof *(p));               \
        if (q == NULL)                                                                         \
            return ERD_E_NOMEM;                                                                \
        (p) = q;                                                                               \
    } while (0)
    GROW(g->tv, 3);
    GROW(g->tc, 1);
    GROW(g->mo, 10);
    GROW(g->cv, 3);
    GROW(g->stamp, 1);
    GROW(g->tmark, 1);
#undef GROW
    for (t = g->tcap; t < cap; t++) {
        g->tv[3 * (size_t)t] = g->tv[3 * (size_t)t + 1] = g->tv[3 * (size_t)t + 2] = GR_NONE;
        g->tc[t] = 0;
        g->stamp[t] = 0;
        g->tmark[t] = 0;
    }
    g->tcap = cap;
    return ERD_OK;
}

static erd_status push_u32(gr *g, erdp_vec *v, uint32_t x)
{
    return erdp_vec_push(v, g->a, &x);
}

/* ----------------------------------------------------- pixel passes */

static void vertex_xy(const gr *g, uint32_t v, int32_t *x, int32_t *y)
{
    (void)erd_cdt_vertex(g->cdt, v, x, y);
}

static double phi(const gr *g, uint32_t v)
{
    int32_t x, y;
    vertex_xy(g, v, &x, &y);
    return (double)g->img[(size_t)y * g->w + (size_t)x];
}

static void tri_iter(const gr *g, uint32_t t, erdp_face_iter *it)
{
    int32_t x[3], y[3];
    int k;
    for (k = 0; k < 3; k++)
        vertex_xy(g, g->tv[3 * (size_t)t + (size_t)k], &x[k], &y[k]);
    erdp_tri_iter_init(it, g->w, g->h, x, y);
}

/* The moments of the pixels triangle t owns (its record must be current);
 * per run in closed form as in fit_moments.c. */
static void tri_moments(gr *g, uint32_t t)
{
    erdp_face_iter it;
    erdp_span s;
    double M[9] = {0}, R[3] = {0}, S = 0.0, inv, de[3], *out = g->mo + 10 * (size_t)t;
    int i, j;
    tri_iter(g, t, &it);
    inv = 1.0 / (double)it.d;
    for (i = 0; i < 3; i++)
        de[i] = (double)it.de[i] * inv;
    while (erdp_face_iter_next(&it, &s)) {
        const uint16_t *p = g->img + s.start;
        uint64_t s0 = 0, s1 = 0, s2 = 0, k;
        double n = (double)s.count, S1 = n * (n - 1.0) * 0.5,
               S2 = (n - 1.0) * n * (2.0 * n - 1.0) / 6.0, l[3];
        int64_t e[3];
        for (k = 0; k < s.count; k++) {
            uint64_t v = p[k];
            s0 += v;
            s1 += k * v;
            s2 += v * v;
        }
        erdp_span_e(&it, &s, e);
        for (i = 0; i < 3; i++)
            l[i] = (double)e[i] * inv;
        for (i = 0; i < 3; i++) {
            for (j = i; j < 3; j++)
                M[3 * i + j] += n * l[i] * l[j] + (l[i] * de[j] + l[j] * de[i]) * S1 +
                                de[i] * de[j] * S2;
            R[i] += l[i] * (double)s0 + de[i] * (double)s1;
        }
        S += (double)s2;
    }
    out[0] = M[0];
    out[1] = M[1];
    out[2] = M[2];
    out[3] = M[4];
    out[4] = M[5];
    out[5] = M[8];
    out[6] = R[0];
    out[7] = R[1];
    out[8] = R[2];
    out[9] = S;
}

/* Squared error of triangle t with its corner values, from the moments. */
static double tri_se(const gr *g, uint32_t t)
{
    const double *m = g->mo + 10 * (size_t)t, *z = g->cv + 3 * (size_t)t;
    double q = m[9];
    int i, j;
    for (i = 0; i < 3; i++) {
        double row = 0.0;
        for (j = 0; j < 3; j++)
            row += m[midx[i][j]] * z[j];
        q += z[i] * (row - 2.0 * m[6 + i]);
    }
    return q > 0.0 ? q : 0.0;
}

/* The free pixel of triangle t of largest absolute error (first in pixel
 * order on ties), or SIZE_MAX when every pixel it owns is a vertex. */
static size_t tri_worst(const gr *g, uint32_t t)
{
    erdp_face_iter it;
    erdp_span s;
    const double *z = g->cv + 3 * (size_t)t;
    double inv, dv, best = -1.0;
    size_t at = SIZE_MAX;
    tri_iter(g, t, &it);
    inv = 1.0 / (double)it.d;
    dv = ((double)it.de[0] * z[0] + (double)it.de[1] * z[1] + (double)it.de[2] * z[2]) * inv;
    while (erdp_face_iter_next(&it, &s)) {
        int64_t e[3];
        double v;
        uint32_t k;
        erdp_span_e(&it, &s, e);
        v = ((double)e[0] * z[0] + (double)e[1] * z[1] + (double)e[2] * z[2]) * inv;
        for (k = 0; k < s.count; k++, v += dv) {
            size_t i = s.start + k;
            double d;
            if (g->occ[i])
                continue;
            d = fabs((double)g->img[i] - v);
            if (d > best) {
                best = d;
                at = i;
            }
        }
    }
    return at;
}

/* As tri_worst, but the free pixel whose window of radius r (clipped to
 * the triangle's own pixels) holds the most squared error. */
static erd_status tri_worst_window(gr *g, uint32_t t, int32_t r, size_t *out)
{
    erdp_face_iter it;
    erdp_span s;
    const double *z = g->cv + 3 * (size_t)t;
    double inv, dv, best = -1.0, best_edge = -1.0;
    int32_t x[3], y[3], x0, x1, y0, y1, bw, bh, xx, yy;
    size_t at = SIZE_MAX, at_edge = SIZE_MAX, need;
    int k, pieces = g->edge_dist > 0.0 && erd_cdt_vertex_count(g->cdt) < g->piece_limit;
    for (k = 0; k < 3; k++)
        vertex_xy(g, g->tv[3 * (size_t)t + (size_t)k], &x[k], &y[k]);
    x0 = x[0] < x[1] ? (x[0] < x[2] ? x[0] : x[2]) : (x[1] < x[2] ? x[1] : x[2]);
    x1 = x[0] > x[1] ? (x[0] > x[2] ? x[0] : x[2]) : (x[1] > x[2] ? x[1] : x[2]);
    y0 = y[0] < y[1] ? (y[0] < y[2] ? y[0] : y[2]) : (y[1] < y[2] ? y[1] : y[2]);
    y1 = y[0] > y[1] ? (y[0] > y[2] ? y[0] : y[2]) : (y[1] > y[2] ? y[1] : y[2]);
    bw = x1 - x0 + 1;
    bh = y1 - y0 + 1;
    need = (size_t)(bw + 1) * (size_t)(bh + 1);
    if (need > g->wcap) {
        double *nb = erdp_realloc_array(g->a, g->wbuf, need, sizeof *nb);
        if (nb == NULL)
            return ERD_E_NOMEM;
        g->wbuf = nb;
        g->wcap = need;
    }
    /* summed-area table of the squared error, 0 outside the triangle */
    memset(g->wbuf, 0, need * sizeof *g->wbuf);
    tri_iter(g, t, &it);
    inv = 1.0 / (double)it.d;
    dv = ((double)it.de[0] * z[0] + (double)it.de[1] * z[1] + (double)it.de[2] * z[2]) * inv;
    while (erdp_face_iter_next(&it, &s)) {
        int64_t e[3];
        double v;
        uint32_t kk;
        erdp_span_e(&it, &s, e);
        v = ((double)e[0] * z[0] + (double)e[1] * z[1] + (double)e[2] * z[2]) * inv;
        for (kk = 0; kk < s.count; kk++, v += dv) {
            double d = (double)g->img[s.start + kk] - v;
            g->wbuf[(size_t)(s.y - y0 + 1) * (size_t)(bw + 1) + (size_t)(s.x + (int32_t)kk - x0 + 1)] = d * d;
        }
    }
    for (yy = 1; yy <= bh; yy++)
        for (xx = 1; xx <= bw; xx++) {
            size_t i = (size_t)yy * (size_t)(bw + 1) + (size_t)xx;
            g->wbuf[i] += g->wbuf[i - 1] + g->wbuf[i - (size_t)(bw + 1)] -
                          g->wbuf[i - (size_t)(bw + 1) - 1];
        }
    tri_iter(g, t, &it);
    while (erdp_face_iter_next(&it, &s)) {
        uint32_t kk;
        for (kk = 0; kk < s.count; kk++) {
            int32_t px = s.x + (int32_t)kk - x0, py = s.y - y0;
            int32_t ax = px - r < 0 ? 0 : px - r, bx = px + r + 1 > bw ? bw : px + r + 1;
            int32_t ay = py - r < 0 ? 0 : py - r, by = py + r + 1 > bh ? bh : py + r + 1;
            size_t W1 = (size_t)(bw + 1);
            double v;
            if (g->occ[s.start + kk])
                continue;
            v = g->wbuf[(size_t)by * W1 + (size_t)bx] - g->wbuf[(size_t)ay * W1 + (size_t)bx] -
                g->wbuf[(size_t)by * W1 + (size_t)ax] + g->wbuf[(size_t)ay * W1 + (size_t)ax];
            if (v > best) {
                best = v;
                at = s.start + kk;
            }
            if (pieces && v > best_edge && g->near[s.start + kk] != GR_NONE &&
                !g->sdone[g->near[s.start + kk]]) {
                best_edge = v;
                at_edge = s.start + kk;
            }
        }
    }
    /* a polyline piece wins when the error beside it is within edge_bias
     * of the worst */
    if (at_edge != SIZE_MAX && best_edge >= g->edge_bias * best)
        at = at_edge;
    *out = at;
    return ERD_OK;
}

/* ------------------------------------------------------------ wedges */

/* The star of u (g->star, CCW half-edges) and the wedge of each entry
 * (g->swid); *k entries, *nw wedges. The records of its triangles must be
 * current. */
static erd_status star_wedges(gr *g, uint32_t u, uint32_t *k, uint32_t *nw)
{
    erd_status st;
    uint32_t j, cuts = 0, w = 0, j0 = 0;
    int32_t x, y;
    int fan;
    for (;;) {
        st = erd_cdt_vertex_star(g->cdt, u, g->star, g->starcap, k);
        if (st != ERD_E_BUFFER_TOO_SMALL)
            break;
        {
            uint32_t cap = 2 * *k, *s1, *s2;
            s1 = erdp_realloc_array(g->a, g->star, cap, sizeof *s1);
            if (s1 == NULL)
                return ERD_E_NOMEM;
            g->star = s1;
            s2 = erdp_realloc_array(g->a, g->swid, cap, sizeof *s2);
            if (s2 == NULL)
                return ERD_E_NOMEM;
            g->swid = s2;
            g->starcap = cap;
        }
    }
    if (st != ERD_OK)
        return st;
    vertex_xy(g, u, &x, &y);
    fan = x == 0 || y == 0 || (uint32_t)x == g->w - 1 || (uint32_t)y == g->h - 1;
#define CUT(jj)                                                                                \
    ((g->tc[g->star[jj] / 3u] >> ((g->star[jj] % 3u + 2u) % 3u)) & 1u)
    if (fan) {
        for (j = 0; j < *k; j++) {
            g->swid[j] = w;
            w += j + 1 < *k ? CUT(j) : 0u;
        }
        *nw = w + 1;
        return ERD_OK;
    }
    for (j = *k; j-- > 0;)
        if (CUT(j)) {
            cuts++;
            j0 = j;
        }
    if (cuts <= 1) {
        for (j = 0; j < *k; j++)
            g->swid[j] = 0;
        *nw = 1;
        return ERD_OK;
    }
    for (j = 1; j <= *k; j++) {
        uint32_t jj = (j0 + j) % *k;
        g->swid[jj] = w;
        w += CUT(jj);
    }
#undef CUT
    *nw = cuts;
    return ERD_OK;
}

static erd_status mark_dirty(gr *g, uint32_t t)
{
    if (g->tmark[t] == g->epoch)
        return ERD_OK;
    g->tmark[t] = g->epoch;
    return push_u32(g, &g->dirty, t);
}

/* Set every corner of wedge wi in the current star to z. */
static erd_status wedge_set(gr *g, uint32_t k, uint32_t wi, double z)
{
    uint32_t j;
    for (j = 0; j < k; j++) {
        uint32_t he = g->star[j], t = he / 3u;
        double *c = g->cv + he; /* corner i of t: half-edge 3t + i */
        erd_status st;
        if (g->swid[j] != wi || *c == z)
            continue;
        *c = z;
        st = mark_dirty(g, t);
        if (st != ERD_OK)
            return st;
    }
    return ERD_OK;
}

/* Least-squares value of wedge wi of the current star with every other
 * corner fixed, a weak pull towards `prev`, clamped to [0, maxv]. */
static double wedge_solve(const gr *g, uint32_t k, uint32_t wi, double prev)
{
    double num = 0.0, den = 0.0, mu, z;
    uint32_t j;
    for (j = 0; j < k; j++) {
        uint32_t he = g->star[j], t = he / 3u, i = he % 3u, o;
        const double *m = g->mo + 10 * (size_t)t, *c = g->cv + 3 * (size_t)t;
        if (g->swid[j] != wi)
            continue;
        den += m[midx[i][i]];
        num += m[6 + i];
        for (o = 0; o < 3; o++)
            if (o != i)
                num -= m[midx[i][o]] * c[o];
    }
    mu = den < 0.25 ? 1.0 : 1e-9 * den;
    z = (num + mu * prev) / (den + mu);
    if (!(z >= 0.0))
        z = 0.0;
    if (z > (double)g->maxv)
        z = (double)g->maxv;
    return z;
}

/* Re-solve every wedge of u (only the unset ones when `only_new`). */
static erd_status solve_vertex(gr *g, uint32_t u)
{
    uint32_t k, nw, wi, j;
    erd_status st = star_wedges(g, u, &k, &nw);
    if (st != ERD_OK)
        return st;
    for (wi = 0; wi < nw; wi++) {
        double prev = 0.0;
        for (j = 0; j < k; j++)
            if (g->swid[j] == wi) {
                prev = g->cv[g->star[j]];
                break;
            }
        st = wedge_set(g, k, wi, wedge_solve(g, k, wi, prev));
        if (st != ERD_OK)
            return st;
    }
    return ERD_OK;
}

/* Bring the state up to date after the triangles in g->chg changed. */
static erd_status commit(gr *g, uint32_t sweeps)
{
    const uint32_t *chg;
    size_t c, nchg;
    uint32_t s;
    erd_status st = ensure_slots(g, erd_cdt_triangle_count(g->cdt));
    if (st != ERD_OK)
        return st;
    g->epoch++;
    g->dirty.len = 0;
    g->verts.len = 0;
    chg = g->chg.data;
    nchg = g->chg.len;
    for (c = 0; c < nchg; c++) {
        uint32_t t = chg[c], *v = g->tv + 3 * (size_t)t, i;
        st = erd_cdt_triangle(g->cdt, t, v, NULL, &g->tc[t]);
        if (st != ERD_OK)
            return st;
        tri_moments(g, t);
        for (i = 0; i < 3; i++)
            g->cv[3 * (size_t)t + i] = NAN;
        st = mark_dirty(g, t);
        if (st != ERD_OK)
            return st;
    }
    /* the vertices of the changed triangles, each once */
    for (c = 0; c < nchg; c++) {
        uint32_t i;
        for (i = 0; i < 3; i++) {
            uint32_t u = g->tv[3 * (size_t)chg[c] + i];
            if (g->vmark[u] == g->epoch)
                continue;
            g->vmark[u] = g->epoch;
            g->vnew[u] = 0;
            st = push_u32(g, &g->verts, u);
            if (st != ERD_OK)
                return st;
        }
    }
    /* unset corners take their wedge's value from an unchanged triangle;
     * a wedge without one starts at the vertex's pixel value */
    for (c = 0; c < g->verts.len; c++) {
        uint32_t u = ((const uint32_t *)g->verts.data)[c], k, nw, wi, j;
        st = star_wedges(g, u, &k, &nw);
        if (st != ERD_OK)
            return st;
        for (wi = 0; wi < nw; wi++) {
            double z = NAN;
            for (j = 0; j < k && isnan(z); j++)
                if (g->swid[j] == wi)
                    z = g->cv[g->star[j]];
            if (isnan(z)) {
                z = phi(g, u);
                g->vnew[u] = 1;
            }
            for (j = 0; j < k; j++) {
                double *cz = g->cv + g->star[j];
                if (g->swid[j] == wi && isnan(*cz))
                    *cz = z;
            }
        }
    }
    /* the new wedges first, then sweeps over every vertex touched */
    for (c = 0; c < g->verts.len; c++) {
        uint32_t u = ((const uint32_t *)g->verts.data)[c];
        if (g->vnew[u] && (st = solve_vertex(g, u)) != ERD_OK)
            return st;
    }
    for (s = 0; s < sweeps; s++)
        for (c = 0; c < g->verts.len; c++) {
            st = solve_vertex(g, ((const uint32_t *)g->verts.data)[c]);
            if (st != ERD_OK)
                return st;
        }
    for (c = 0; c < g->dirty.len; c++) {
        uint32_t t = ((const uint32_t *)g->dirty.data)[c];
        st = heap_push(g, tri_se(g, t), t, ++g->stamp[t]);
        if (st != ERD_OK)
            return st;
    }
    return ERD_OK;
}

/* --------------------------------------------------------- insertion */

/* Insert pixel i; the star of the new vertex is the changed set. */
static erd_status insert_pixel(gr *g, size_t i, uint32_t hint)
{
    uint32_t v, k, j;
    erd_status st = erd_cdt_insert_point(g->cdt, (int32_t)(i % g->w), (int32_t)(i / g->w), hint,
                                         &v);
    g->occ[i] = 1;
    if (st == ERD_DUPLICATE)
        return ERD_OK;
    if (st != ERD_OK)
        return st;
    for (;;) {
        st = erd_cdt_vertex_star(g->cdt, v, g->star, g->starcap, &k);
        if (st != ERD_E_BUFFER_TOO_SMALL)
            break;
        st = star_wedges(g, v, &k, &j); /* grows the buffers */
        if (st != ERD_OK)
            return st;
    }
    if (st != ERD_OK)
        return st;
    g->chg.len = 0;
    for (j = 0; j < k; j++)
        if ((st = push_u32(g, &g->chg, g->star[j] / 3u)) != ERD_OK)
            return st;
    return commit(g, g->sweeps);
}

/* The vertex at candidate point cp, inserted if need be (no commit). */
static erd_status cand_vertex(gr *g, uint32_t cp, uint32_t *v)
{
    int32_t x = g->cand->xy[2 * (size_t)cp], y = g->cand->xy[2 * (size_t)cp + 1];
    erd_status st = erd_cdt_insert_point(g->cdt, x, y, ERD_NONE, v);
    g->occ[(size_t)y * g->w + (size_t)x] = 1;
    return st == ERD_DUPLICATE ? ERD_OK : st;
}

static int cand_has_vertex(const gr *g, uint32_t cp)
{
    int32_t x = g->cand->xy[2 * (size_t)cp], y = g->cand->xy[2 * (size_t)cp + 1];
    return g->occ[(size_t)y * g->w + (size_t)x] != 0;
}

/* Insert candidate segment s with its neighbours along the polyline, if the
 * budget allows; *done says whether anything changed. */
#define GR_PIECE_MAX 256u

/* The candidate segments within `reach` hops of s along the polylines (s
 * first; segments already inserted neither count nor lead on). */
static uint32_t piece_collect(const gr *g, uint32_t s, uint32_t reach, uint32_t *piece,
                              uint8_t *depth)
{
    const uint32_t *segs = g->cand->segs;
    uint32_t np = 0, head = 0;
    piece[np] = s;
    depth[np++] = 0;
    while (head < np) {
        uint32_t cur = piece[head], e;
        uint8_t d = depth[head++];
        if (d >= reach)
            continue;
        for (e = 0; e < 2; e++) {
            uint32_t cp = segs[2 * (size_t)cur + e], j;
            for (j = g->adj_first[cp]; j < g->adj_first[cp + 1] && np < GR_PIECE_MAX; j++) {
                uint32_t o = g->adj[j], q;
                int dup = 0;
                if (g->sdone[o])
                    continue;
                for (q = 0; q < np && !dup; q++)
                    dup = piece[q] == o;
                if (!dup) {
                    piece[np] = o;
                    depth[np++] = (uint8_t)(d + 1);
                }
            }
        }
    }
    return np;
}

/* Insert candidate segment s with its neighbours along the polyline, if the
 * budget allows; *done says whether anything changed. */
static erd_status insert_piece(gr *g, uint32_t s, int *done)
{
    uint32_t piece[GR_PIECE_MAX], pts[2 * GR_PIECE_MAX], np = 0, e, need = 0, i;
    uint32_t nv = erd_cdt_vertex_count(g->cdt), t, nt, reach = g->reach;
    uint8_t depth[GR_PIECE_MAX];
    const uint32_t *segs = g->cand->segs;
    int changed = 0;
    erd_status st;
    *done = 0;
    for (;;) {
        /* the distinct endpoints that are not vertices yet */
        uint32_t npts = 0;
        np = piece_collect(g, s, reach, piece, depth);
        for (i = 0; i < np; i++)
            for (e = 0; e < 2; e++) {
                uint32_t cp = segs[2 * (size_t)piece[i] + e], q;
                int seen = cand_has_vertex(g, cp);
                for (q = 0; q < npts && !seen; q++)
                    seen = pts[q] == cp;
                if (!seen)
                    pts[npts++] = cp;
            }
        need = npts;
        if (nv + need <= g->n || reach == 0)
            break;
        reach--;
    }
    if (nv + need > g->n)
        return ERD_OK;
    for (i = 0; i < np; i++) {
        uint32_t v0, v1;
        g->sdone[piece[i]] = 1;
        st = cand_vertex(g, segs[2 * (size_t)piece[i]], &v0);
        if (st == ERD_OK)
            st = cand_vertex(g, segs[2 * (size_t)piece[i] + 1], &v1);
        if (st != ERD_OK)
            return st;
        st = erd_cdt_insert_constraint(g->cdt, v0, v1);
        if (st == ERD_E_CROSSING)
            continue; /* cannot happen for a valid PSLG; skip it if it does */
        if (st != ERD_OK)
            return st;
        g->stats.segments++;
        changed = 1;
    }
    nt = erd_cdt_triangle_count(g->cdt);
    st = ensure_slots(g, nt);
    if (st != ERD_OK)
        return st;
    g->chg.len = 0;
    for (t = 0; t < nt; t++) {
        uint32_t v[3];
        uint8_t cm;
        const uint32_t *r = g->tv + 3 * (size_t)t;
        st = erd_cdt_triangle(g->cdt, t, v, NULL, &cm);
        if (st != ERD_OK)
            return st;
        if (v[0] != r[0] || v[1] != r[1] || v[2] != r[2] || cm != g->tc[t])
            if ((st = push_u32(g, &g->chg, t)) != ERD_OK)
                return st;
    }
    if (g->chg.len == 0 && !changed)
        return ERD_OK;
    g->stats.pieces++;
    *done = 1;
    return commit(g, g->sweeps);
}

/* --------------------------------------------------------- candidates */

static double seg_dist2(double px, double py, const int32_t *a, const int32_t *b)
{
    double dx = (double)b[0] - a[0], dy = (double)b[1] - a[1], l2 = dx * dx + dy * dy, u;
    double ex, ey;
    u = l2 > 0.0 ? ((px - a[0]) * dx + (py - a[1]) * dy) / l2 : 0.0;
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    ex = px - (a[0] + u * dx);
    ey = py - (a[1] + u * dy);
    return ex * ex + ey * ey;
}

/* near[] (the nearest candidate segment within edge_dist of every pixel)
 * and the point -> segment lists. */
static erd_status build_candidates(gr *g)
{
    const erdp_pslg *c = g->cand;
    size_t npix = (size_t)g->w * g->h, i;
    float *best = NULL;
    uint32_t s, p;
    int32_t r = (int32_t)ceil(g->edge_dist);
    double d2max = g->edge_dist * g->edge_dist;
    g->near = erdp_malloc_array(g->a, npix, sizeof *g->near);
    best = erdp_malloc_array(g->a, npix, sizeof *best);
    g->sdone = erdp_calloc(g->a, (size_t)c->nsegs + 1, 1);
    g->adj_first = erdp_calloc(g->a, (size_t)c->npoints + 1, sizeof *g->adj_first);
    g->adj = erdp_malloc_array(g->a, 2 * (size_t)c->nsegs + 1, sizeof *g->adj);
    if (g->near == NULL || best == NULL || g->sdone == NULL || g->adj_first == NULL ||
        g->adj == NULL) {
        erdp_free(g->a, best);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < npix; i++) {
        g->near[i] = GR_NONE;
        best[i] = INFINITY;
    }
    for (s = 0; s < c->nsegs; s++) {
        const int32_t *a = c->xy + 2 * (size_t)c->segs[2 * (size_t)s];
        const int32_t *b = c->xy + 2 * (size_t)c->segs[2 * (size_t)s + 1];
        int32_t x0 = (a[0] < b[0] ? a[0] : b[0]) - r, x1 = (a[0] > b[0] ? a[0] : b[0]) + r;
        int32_t y0 = (a[1] < b[1] ? a[1] : b[1]) - r, y1 = (a[1] > b[1] ? a[1] : b[1]) + r;
        int64_t len = (int64_t)(x1 - x0) > (int64_t)(y1 - y0) ? x1 - x0 : y1 - y0, k;
        int64_t steps = 2 * len;
        /* walk the segment in half-pixel steps, testing the square of
         * radius r around each sample */
        for (k = 0; k <= steps; k++) {
            double tt = steps > 0 ? (double)k / (double)steps : 0.0;
            int32_t cx = (int32_t)floor(a[0] + tt * (b[0] - a[0]) + 0.5);
            int32_t cy = (int32_t)floor(a[1] + tt * (b[1] - a[1]) + 0.5);
            int32_t xx, yy;
            for (yy = cy - r; yy <= cy + r; yy++) {
                if (yy < 0 || (uint32_t)yy >= g->h)
                    continue;
                for (xx = cx - r; xx <= cx + r; xx++) {
                    size_t pi;
                    double d2;
                    if (xx < 0 || (uint32_t)xx >= g->w)
                        continue;
                    pi = (size_t)yy * g->w + (size_t)xx;
                    d2 = seg_dist2(xx, yy, a, b);
                    if (d2 <= d2max && d2 < (double)best[pi]) {
                        best[pi] = (float)d2;
                        g->near[pi] = s;
                    }
                }
            }
        }
    }
    erdp_free(g->a, best);
    for (s = 0; s < c->nsegs; s++) {
        g->adj_first[c->segs[2 * (size_t)s] + 1]++;
        g->adj_first[c->segs[2 * (size_t)s + 1] + 1]++;
    }
    for (p = 0; p < c->npoints; p++)
        g->adj_first[p + 1] += g->adj_first[p];
    {
        uint32_t *fill = erdp_malloc_array(g->a, (size_t)c->npoints + 1, sizeof *fill);
        if (fill == NULL)
            return ERD_E_NOMEM;
        memcpy(fill, g->adj_first, ((size_t)c->npoints + 1) * sizeof *fill);
        for (s = 0; s < c->nsegs; s++) {
            g->adj[fill[c->segs[2 * (size_t)s]]++] = s;
            g->adj[fill[c->segs[2 * (size_t)s + 1]]++] = s;
        }
        erdp_free(g->a, fill);
    }
    return ERD_OK;
}

/* Key of the segment between lattice points a and b, either order. */
static uint64_t seg_key(const int32_t *a, const int32_t *b)
{
    uint64_t ka = ((uint64_t)(uint32_t)a[0] << 16) | (uint32_t)a[1];
    uint64_t kb = ((uint64_t)(uint32_t)b[0] << 16) | (uint32_t)b[1];
    return ka < kb ? (ka << 32) | kb : (kb << 32) | ka;
}

static int cmp_u64(const void *x, const void *y)
{
    uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
    return a < b ? -1 : a > b;
}

/* The seed polylines, all at once (points that the budget leaves room for
 * only); the candidate segments among them are done. */
static erd_status insert_seed(gr *g)
{
    const erdp_pslg *sd = g->seed;
    uint32_t *ids, s, room = g->n - erd_cdt_vertex_count(g->cdt);
    uint64_t *keys;
    erd_status st;
    if (sd->npoints > room)
        return ERD_OK; /* cannot happen with a seed budget below n */
    ids = erdp_malloc_array(g->a, sd->npoints, sizeof *ids);
    keys = erdp_malloc_array(g->a, (size_t)sd->nsegs + 1, sizeof *keys);
    if (ids == NULL || keys == NULL) {
        erdp_free(g->a, ids);
        erdp_free(g->a, keys);
        return ERD_E_NOMEM;
    }
    st = erd_cdt_insert_points(g->cdt, sd->npoints, sd->xy, ids);
    for (s = 0; st == ERD_OK && s < sd->npoints; s++)
        g->occ[(size_t)sd->xy[2 * (size_t)s + 1] * g->w + (size_t)sd->xy[2 * (size_t)s]] = 1;
    for (s = 0; st == ERD_OK && s < sd->nsegs; s++) {
        st = erd_cdt_insert_constraint(g->cdt, ids[sd->segs[2 * (size_t)s]],
                                       ids[sd->segs[2 * (size_t)s + 1]]);
        if (st == ERD_E_CROSSING)
            st = ERD_OK;
        keys[s] = seg_key(sd->xy + 2 * (size_t)sd->segs[2 * (size_t)s],
                          sd->xy + 2 * (size_t)sd->segs[2 * (size_t)s + 1]);
    }
    if (st == ERD_OK && g->edge_dist > 0.0) {
        const erdp_pslg *c = g->cand;
        qsort(keys, sd->nsegs, sizeof *keys, cmp_u64);
        for (s = 0; s < c->nsegs; s++) {
            uint64_t k = seg_key(c->xy + 2 * (size_t)c->segs[2 * (size_t)s],
                                 c->xy + 2 * (size_t)c->segs[2 * (size_t)s + 1]);
            if (bsearch(&k, keys, sd->nsegs, sizeof *keys, cmp_u64) != NULL)
                g->sdone[s] = 1;
        }
    }
    erdp_free(g->a, ids);
    erdp_free(g->a, keys);
    return st;
}

/* -------------------------------------------------------------- main */

static void gr_free(gr *g)
{
    const erd_allocator *a = g->a;
    erdp_free(a, g->tv);
    erdp_free(a, g->tc);
    erdp_free(a, g->mo);
    erdp_free(a, g->cv);
    erdp_free(a, g->stamp);
    erdp_free(a, g->tmark);
    erdp_free(a, g->vmark);
    erdp_free(a, g->vnew);
    erdp_free(a, g->occ);
    erdp_free(a, g->heap);
    erdp_free(a, g->star);
    erdp_free(a, g->swid);
    erdp_vec_free(&g->chg, a);
    erdp_vec_free(&g->dirty, a);
    erdp_vec_free(&g->verts, a);
    erdp_free(a, g->near);
    erdp_free(a, g->sdone);
    erdp_free(a, g->adj_first);
    erdp_free(a, g->adj);
    erdp_free(a, g->wbuf);
}

static erd_status run(gr *g)
{
    size_t npix = (size_t)g->w * g->h, scan = 0;
    erd_status st;
    uint32_t t;
    g->cdt = NULL;
    st = erd_cdt_create(g->w, g->h, g->a, &g->cdt);
    if (st == ERD_OK)
        st = erd_cdt_reserve(g->cdt, g->n);
    if (st != ERD_OK)
        return st;
    g->occ = erdp_calloc(g->a, npix, 1);
    g->vmark = erdp_calloc(g->a, g->n, sizeof *g->vmark);
    g->vnew = erdp_calloc(g->a, g->n, 1);
    g->starcap = 16;
    g->star = erdp_malloc_array(g->a, g->starcap, sizeof *g->star);
    g->swid = erdp_malloc_array(g->a, g->starcap, sizeof *g->swid);
    if (g->occ == NULL || g->vmark == NULL || g->vnew == NULL || g->star == NULL ||
        g->swid == NULL)
        return ERD_E_NOMEM;
    g->occ[0] = g->occ[g->w - 1] = g->occ[npix - g->w] = g->occ[npix - 1] = 1;
    if (g->edge_dist > 0.0 && g->cand != NULL && g->cand->nsegs > 0) {
        st = build_candidates(g);
        if (st != ERD_OK)
            return st;
    } else {
        g->edge_dist = 0.0;
    }
    if (g->seed != NULL && g->seed->npoints > 0) {
        st = insert_seed(g);
        if (st != ERD_OK)
            return st;
    }
    g->chg.len = 0;
    for (t = 0; t < erd_cdt_triangle_count(g->cdt); t++)
        if ((st = push_u32(g, &g->chg, t)) != ERD_OK)
            return st;
    st = commit(g, GR_INITIAL_SWEEPS);
    while (st == ERD_OK && erd_cdt_vertex_count(g->cdt) < g->n) {
        heap_ent top;
        size_t q;
        if (g->hn == 0) {
            /* every face's pixels are vertices (only when n is near W*H):
             * the free pixels in raster order */
            while (scan < npix && g->occ[scan])
                scan++;
            if (scan == npix)
                return ERD_E_INTERNAL;
            st = insert_pixel(g, scan, ERD_NONE);
            continue;
        }
        top = heap_pop(g);
        if (top.stamp != g->stamp[top.t])
            continue;
        if (g->window > 0) {
            st = tri_worst_window(g, top.t, (int32_t)g->window, &q);
            if (st != ERD_OK)
                break;
        } else {
            q = tri_worst(g, top.t);
        }
        if (q == SIZE_MAX)
            continue; /* back in the heap when a change touches it */
        if (g->edge_dist > 0.0 && g->near[q] != GR_NONE && !g->sdone[g->near[q]] &&
            erd_cdt_vertex_count(g->cdt) < g->piece_limit) {
            int done;
            st = insert_piece(g, g->near[q], &done);
            if (st != ERD_OK || done)
                continue;
        }
        st = insert_pixel(g, q, top.t);
    }
    return st;
}

erd_status erdp_greedy_select(const erd_image *image, const erdp_pslg *cand,
                              const erdp_greedy_params *p, const erd_allocator *a,
                              erd_cdt **out, erdp_greedy_stats *stats)
{
    gr g;
    erd_status st;
    if (image == NULL || p == NULL || a == NULL || out == NULL ||
        erd_image_channels(image) != 1 || erd_image_width(image) < 2 ||
        erd_image_height(image) < 2 || !(p->edge_dist >= 0.0 && p->edge_dist <= 16.0))
        return ERD_E_INVALID_ARG;
    memset(&g, 0, sizeof g);
    g.a = a;
    g.img = erd_image_cdata(image);
    g.w = erd_image_width(image);
    g.h = erd_image_height(image);
    g.maxv = erd_image_max_value(image);
    g.n = p->n;
    g.cand = cand;
    g.seed = p->seed;
    g.piece_limit = p->piece_limit == 0 ? p->n : p->piece_limit;
    g.edge_dist = p->edge_dist;
    g.sweeps = p->sweeps;
    g.window = p->window;
    g.edge_bias = p->edge_bias;
    g.reach = p->reach > 255 ? 255 : p->reach;
    if (g.n < 4 || (uint64_t)g.n > (uint64_t)g.w * g.h)
        return ERD_E_INVALID_ARG;
    erdp_vec_init(&g.chg, sizeof(uint32_t));
    erdp_vec_init(&g.dirty, sizeof(uint32_t));
    erdp_vec_init(&g.verts, sizeof(uint32_t));
    st = run(&g);
    if (st == ERD_OK && erd_cdt_vertex_count(g.cdt) != g.n)
        st = ERD_E_INTERNAL;
    if (st == ERD_OK) {
        *out = g.cdt;
        g.cdt = NULL;
        if (stats != NULL) {
            *stats = g.stats;
            stats->poly_points = 0;
        }
    }
    erd_cdt_destroy(g.cdt);
    gr_free(&g);
    return st;
}

/* ---------------------------------------------------- the generator's use */

erd_status erdp_greedy_mesh(const erd_image *image, const erd_generate_options *use,
                            uint32_t n, uint32_t piece_limit, const erd_allocator *a,
                            erd_mesh **out,
                            uint32_t *npoly, uint32_t *nsegs, erd_error *err)
{
    erdp_pslg cand, seed;
    erdp_greedy_params gp;
    erdp_greedy_stats gs;
    erdp_edge_params ep;
    erd_cdt *cdt = NULL;
    uint32_t bits = erd_image_bits(image), ncons = 0, *pairs = NULL, v, nv;
    uint8_t *on = NULL;
    erd_status st;
    memset(&cand, 0, sizeof cand);
    memset(&seed, 0, sizeof seed);
    gp.n = n;
    gp.seed = &seed;
    gp.piece_limit = piece_limit;
    gp.edge_dist = use->greedy_edge_dist;
    gp.sweeps = use->greedy_sweeps;
    gp.window = use->greedy_window;
    gp.edge_bias = use->greedy_edge_bias;
    gp.reach = use->greedy_reach;
    if (gp.edge_dist > 0.0 || use->greedy_seed > 0.0) {
        uint32_t nseed;
        erdp_generate_edge_params(use, bits, &ep);
        ep.budget_fraction = use->greedy_seed;
        nseed = erdp_pslg_budget(&ep, piece_limit != 0 && piece_limit < n ? piece_limit : n);
        st = erdp_extract_pslg_pair(image, &ep, gp.edge_dist > 0.0 ? ERDP_PSLG_UNLIMITED : 0,
                                    nseed, a, &cand, &seed);
        if (st != ERD_OK)
            return erdp_fail(err, st, "edge polylines failed");
    }
    st = erdp_greedy_select(image, &cand, &gp, a, &cdt, &gs);
    erdp_pslg_free(&cand, a);
    erdp_pslg_free(&seed, a);
    if (st != ERD_OK)
        return erdp_fail(err, st, "greedy point selection failed");
    /* the vertices on a constrained edge */
    nv = erd_cdt_vertex_count(cdt);
    st = erd_cdt_constrained_edges(cdt, NULL, 0, &ncons);
    if (st == ERD_OK || st == ERD_E_BUFFER_TOO_SMALL) {
        pairs = erdp_malloc_array(a, 2 * (size_t)ncons + 1, sizeof *pairs);
        on = erdp_calloc(a, nv, 1);
        st = pairs == NULL || on == NULL ? ERD_E_NOMEM
                                         : erd_cdt_constrained_edges(cdt, pairs, ncons, &ncons);
    }
    *npoly = 4;
    if (st == ERD_OK) {
        for (v = 0; v < 2 * ncons; v++)
            on[pairs[v]] = 1;
        for (v = 4; v < nv; v++)
            *npoly += on[v];
        *nsegs = gs.segments;
        st = erd_mesh_adopt_cdt(cdt, bits, NULL, out, err);
    }
    erdp_free(a, pairs);
    erdp_free(a, on);
    if (st != ERD_OK) {
        erd_cdt_destroy(cdt);
        return erdp_fail(err, st, "greedy point selection: the mesh failed");
    }
    return ERD_OK;
}
