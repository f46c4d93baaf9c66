/* The incremental model of greedy insertion and thinning (gstate.h). */
#include <math.h>
#include <string.h>

#include "fit/fit_moments.h"
#include "generate/gstate.h"
#include "image/image_impl.h"
#include "model/colour.h"
#include "model/span.h"

static const int midx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

erd_status erdp_gstate_init(erdp_gstate *g, const erd_image *image, int colour, uint32_t nmax,
                            const erd_allocator *a)
{
    const erd_image *src = image->colour_source;
    size_t npix;
    erd_status st;
    memset(g, 0, sizeof *g);
    g->a = a;
    g->w = erd_image_width(image);
    g->h = erd_image_height(image);
    g->maxv = erd_image_max_value(image);
    g->nmax = nmax;
    g->nch = 1;
    g->imgs[0] = erd_image_cdata(image);
    g->wch[0] = 1.0;
    erdp_iheap_init(&g->faces, 0);
    erdp_vec_init(&g->chg, sizeof(uint32_t));
    erdp_vec_init(&g->dirty, sizeof(uint32_t));
    erdp_vec_init(&g->verts, sizeof(uint32_t));
    erdp_vec_init(&g->sbuf, sizeof(uint32_t));
    erdp_vec_init(&g->soff, sizeof(uint32_t));
    if (erdp_mul_overflow(g->w, g->h, &npix) || nmax < 4)
        return ERD_E_INVALID_ARG;
    if (colour && src != NULL && image->colour_planes != NULL && src->channels > 1 &&
        !erdp_image_channels_equal(src)) {
        /* the source's planes, weighted by their cost in R, G, B */
        uint32_t c;
        g->nch = src->channels;
        for (c = 0; c < g->nch; c++) {
            g->imgs[c] = image->colour_planes + c * npix;
            g->wch[c] = erdp_colour_weight(g->nch, c);
        }
    }
    g->img = g->imgs[0];
    g->ms = 6 + 4 * g->nch;
    st = erd_cdt_create(g->w, g->h, a, &g->cdt);
    if (st == ERD_OK)
        st = erd_cdt_reserve(g->cdt, nmax);
    if (st != ERD_OK)
        return st;
    g->occ = erdp_calloc(a, npix, 1);
    g->vx = erdp_malloc_array(a, nmax, sizeof *g->vx);
    g->vy = erdp_malloc_array(a, nmax, sizeof *g->vy);
    g->vmark = erdp_calloc(a, nmax, sizeof *g->vmark);
    g->vnew = erdp_calloc(a, nmax, 1);
    g->starcap = 16;
    g->star = erdp_malloc_array(a, g->starcap, sizeof *g->star);
    g->swid = erdp_malloc_array(a, g->starcap, sizeof *g->swid);
    if (g->occ == NULL || g->vx == NULL || g->vy == NULL || g->vmark == NULL ||
        g->vnew == NULL || g->star == NULL || g->swid == NULL)
        return ERD_E_NOMEM;
    {
        uint32_t v;
        for (v = 0; v < 4; v++) {
            int32_t x, y;
            (void)erd_cdt_vertex(g->cdt, v, &x, &y);
            erdp_gstate_vertex(g, v, x, y);
            g->occ[(size_t)y * g->w + (size_t)x] = 1;
        }
    }
    return erdp_gstate_slots(g, 64);
}

void erdp_gstate_free(erdp_gstate *g)
{
    const erd_allocator *a = g->a;
    if (a == NULL)
        return;
    erd_cdt_destroy(g->cdt);
    erdp_free(a, g->vx);
    erdp_free(a, g->vy);
    erdp_free(a, g->vmark);
    erdp_free(a, g->vnew);
    erdp_free(a, g->tv);
    erdp_free(a, g->tc);
    erdp_free(a, g->mo);
    erdp_free(a, g->cv);
    erdp_free(a, g->tmark);
    erdp_free(a, g->occ);
    erdp_iheap_free(&g->faces, a);
    erdp_free(a, g->star);
    erdp_free(a, g->swid);
    erdp_vec_free(&g->chg, a);
    erdp_vec_free(&g->dirty, a);
    erdp_vec_free(&g->verts, a);
    erdp_vec_free(&g->sbuf, a);
    erdp_vec_free(&g->soff, a);
    memset(g, 0, sizeof *g);
}

erd_status erdp_gstate_slots(erdp_gstate *g, uint32_t nt)
{
    uint32_t cap, t;
    erd_status st;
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
    GROW(g->mo, g->ms);
    GROW(g->cv, 3 * g->nch);
    GROW(g->tmark, 1);
#undef GROW
    st = erdp_iheap_reserve(&g->faces, cap, g->a);
    if (st != ERD_OK)
        return st;
    for (t = g->tcap; t < cap; t++) {
        g->tv[3 * (size_t)t] = g->tv[3 * (size_t)t + 1] = g->tv[3 * (size_t)t + 2] = ERDP_GS_NONE;
        g->tc[t] = 0;
        g->tmark[t] = 0;
    }
    g->tcap = cap;
    return ERD_OK;
}

static erd_status push_u32(erdp_gstate *g, erdp_vec *v, uint32_t x)
{
    return erdp_vec_push(v, g->a, &x);
}

static double phi(const erdp_gstate *g, uint32_t v, uint32_t c)
{
    return (double)g->imgs[c][(size_t)g->vy[v] * g->w + (size_t)g->vx[v]];
}

/* The moments of the pixels triangle t owns (its record must be current). */
static void tri_moments(erdp_gstate *g, uint32_t t)
{
    erdp_face_iter it;
    erdp_span s;
    double M[9] = {0}, Mc[9], R[3 * 4] = {0}, S[4] = {0}, inv, de[3];
    double *out = g->mo + (size_t)g->ms * t;
    int32_t x[3], y[3];
    uint32_t c;
    int i;
    for (i = 0; i < 3; i++) {
        x[i] = g->vx[g->tv[3 * (size_t)t + (size_t)i]];
        y[i] = g->vy[g->tv[3 * (size_t)t + (size_t)i]];
    }
    erdp_tri_iter_init(&it, g->w, g->h, x, y);
    inv = 1.0 / (double)it.d;
    for (i = 0; i < 3; i++)
        de[i] = (double)it.de[i] * inv;
    while (erdp_face_iter_next(&it, &s))
        for (c = 0; c < g->nch; c++) /* the matrix once: it is the geometry's */
            erdp_span_moments_add(&it, &s, g->imgs[c], inv, de, c == 0 ? M : Mc, R + 3 * c,
                                  &S[c]);
    erdp_moments_pack(M, out);
    for (c = 0; c < g->nch; c++) {
        out[6 + 4 * c] = R[3 * c];
        out[7 + 4 * c] = R[3 * c + 1];
        out[8 + 4 * c] = R[3 * c + 2];
        out[9 + 4 * c] = S[c];
    }
}

double erdp_gstate_tri_se(const erdp_gstate *g, uint32_t t)
{
    const double *m = g->mo + (size_t)g->ms * t, *cv = g->cv + 3 * (size_t)g->nch * t;
    double total = 0.0;
    uint32_t c, n = g->nch;
    int i, j;
    for (c = 0; c < n; c++) {
        double q = m[9 + 4 * c];
        for (i = 0; i < 3; i++) {
            double row = 0.0;
            for (j = 0; j < 3; j++)
                row += m[midx[i][j]] * cv[(size_t)j * n + c];
            q += cv[(size_t)i * n + c] * (row - 2.0 * m[6 + 4 * c + (uint32_t)i]);
        }
        total += g->wch[c] * (q > 0.0 ? q : 0.0);
    }
    return total;
}

double erdp_gstate_tri_pixels(const erdp_gstate *g, uint32_t t)
{
    const double *m = g->mo + (size_t)g->ms * t; /* sum of (l0 + l1 + l2)^2 = 1 per pixel */
    return m[0] + m[3] + m[5] + 2.0 * (m[1] + m[2] + m[4]);
}

/* The star of u and its wedges into star[] / swid[] (room for cap; *k
 * entries, *nw wedges); ERD_E_BUFFER_TOO_SMALL with *k set when cap is too
 * small. */
static erd_status star_into(const erdp_gstate *g, uint32_t u, uint32_t *star, uint32_t *swid,
                            uint32_t cap, uint32_t *k, uint32_t *nw)
{
    uint32_t j, cuts = 0, w = 0, j0 = 0;
    int32_t x = g->vx[u], y = g->vy[u];
    erd_status st = erd_cdt_vertex_star(g->cdt, u, star, cap, k);
    if (st != ERD_OK)
        return st;
#define CUT(jj) ((g->tc[star[jj] / 3u] >> ((star[jj] % 3u + 2u) % 3u)) & 1u)
    if (x == 0 || y == 0 || (uint32_t)x == g->w - 1 || (uint32_t)y == g->h - 1) {
        /* a fan: a wedge begins at the first triangle and after every cut */
        for (j = 0; j < *k; j++) {
            swid[j] = w;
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
            swid[j] = 0;
        *nw = 1;
        return ERD_OK;
    }
    for (j = 1; j <= *k; j++) {
        uint32_t jj = (j0 + j) % *k;
        swid[jj] = w;
        w += CUT(jj);
    }
#undef CUT
    *nw = cuts;
    return ERD_OK;
}

erd_status erdp_gstate_star(erdp_gstate *g, uint32_t u, uint32_t *k, uint32_t *nw)
{
    for (;;) {
        erd_status st = star_into(g, u, g->star, g->swid, g->starcap, k, nw);
        uint32_t cap, *s1, *s2;
        if (st != ERD_E_BUFFER_TOO_SMALL)
            return st;
        cap = 2 * *k;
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

static erd_status mark_dirty(erdp_gstate *g, uint32_t t)
{
    if (g->tmark[t] == g->epoch)
        return ERD_OK;
    g->tmark[t] = g->epoch;
    return push_u32(g, &g->dirty, t);
}

erd_status erdp_gstate_mark_changed(erdp_gstate *g, uint32_t t)
{
    if (g->tmark[t] == g->epoch)
        return ERD_OK;
    g->tmark[t] = g->epoch;
    return push_u32(g, &g->chg, t);
}

erd_status erdp_gstate_find_changed(erdp_gstate *g, const uint32_t *vertices, uint32_t n)
{
    uint32_t i, j, k, nw;
    erd_status st;
    for (i = 0; i < n; i++) {
        st = erdp_gstate_star(g, vertices[i], &k, &nw);
        if (st != ERD_OK)
            return st;
        for (j = 0; j < k; j++) {
            uint32_t t = g->star[j] / 3u, v[3];
            uint8_t cm;
            const uint32_t *r = g->tv + 3 * (size_t)t;
            if (g->tmark[t] == g->epoch)
                continue;
            st = erd_cdt_triangle(g->cdt, t, v, NULL, &cm);
            if (st != ERD_OK)
                return st;
            if (v[0] != r[0] || v[1] != r[1] || v[2] != r[2] || cm != g->tc[t])
                if ((st = erdp_gstate_mark_changed(g, t)) != ERD_OK)
                    return st;
        }
    }
    return ERD_OK;
}

/* Set every corner of wedge wi of a star to z[0 .. nch). */
static erd_status wedge_set(erdp_gstate *g, const uint32_t *star, const uint32_t *swid,
                            uint32_t k, uint32_t wi, const double *z)
{
    uint32_t j, c, n = g->nch;
    for (j = 0; j < k; j++) {
        double *cz = g->cv + (size_t)star[j] * n; /* corner i of t: half-edge 3t + i */
        int moved = 0;
        erd_status st;
        if (swid[j] != wi)
            continue;
        for (c = 0; c < n; c++)
            if (cz[c] != z[c]) {
                cz[c] = z[c];
                moved = 1;
            }
        if (!moved)
            continue;
        st = mark_dirty(g, star[j] / 3u);
        if (st != ERD_OK)
            return st;
    }
    return ERD_OK;
}

/* Least-squares values z[0 .. nch) of wedge wi of a star with every other
 * corner fixed, a weak pull towards prev[], clamped to [0, maxv]. */
static void wedge_solve(const erdp_gstate *g, const uint32_t *star, const uint32_t *swid,
                        uint32_t k, uint32_t wi, const double *prev, double *z)
{
    double num[4] = {0.0, 0.0, 0.0, 0.0}, den = 0.0, mu;
    uint32_t j, c, n = g->nch;
    for (j = 0; j < k; j++) {
        uint32_t he = star[j], t = he / 3u, i = he % 3u, o;
        const double *m = g->mo + (size_t)g->ms * t, *cv = g->cv + 3 * (size_t)n * t;
        if (swid[j] != wi)
            continue;
        den += m[midx[i][i]];
        for (c = 0; c < n; c++) {
            num[c] += m[6 + 4 * c + i];
            for (o = 0; o < 3; o++)
                if (o != i)
                    num[c] -= m[midx[i][o]] * cv[(size_t)o * n + c];
        }
    }
    mu = den < 0.25 ? 1.0 : 1e-9 * den;
    for (c = 0; c < n; c++) {
        double zc = (num[c] + mu * prev[c]) / (den + mu);
        if (!(zc >= 0.0))
            zc = 0.0;
        if (zc > (double)g->maxv)
            zc = (double)g->maxv;
        z[c] = zc;
    }
}

/* Re-solve every wedge of a star (k entries, nw wedges). */
static erd_status solve_star(erdp_gstate *g, const uint32_t *star, const uint32_t *swid,
                             uint32_t k, uint32_t nw)
{
    uint32_t wi, j, c;
    for (wi = 0; wi < nw; wi++) {
        double prev[4] = {0.0, 0.0, 0.0, 0.0}, z[4];
        erd_status st;
        for (j = 0; j < k; j++)
            if (swid[j] == wi) {
                for (c = 0; c < g->nch; c++)
                    prev[c] = g->cv[(size_t)star[j] * g->nch + c];
                break;
            }
        wedge_solve(g, star, swid, k, wi, prev, z);
        st = wedge_set(g, star, swid, k, wi, z);
        if (st != ERD_OK)
            return st;
    }
    return ERD_OK;
}

erd_status erdp_gstate_commit(erdp_gstate *g, uint32_t sweeps)
{
    const uint32_t *chg;
    size_t c, nchg, nverts;
    uint32_t s, *off;
    erd_status st = erdp_gstate_slots(g, erd_cdt_triangle_count(g->cdt));
    if (st != ERD_OK)
        return st;
    g->epoch++;
    g->dirty.len = 0;
    g->verts.len = 0;
    g->sbuf.len = 0;
    g->soff.len = 0;
    chg = g->chg.data;
    nchg = g->chg.len;
    for (c = 0; c < nchg; c++) {
        uint32_t t = chg[c], *v = g->tv + 3 * (size_t)t, i;
        st = erd_cdt_triangle(g->cdt, t, v, NULL, &g->tc[t]);
        if (st != ERD_OK)
            return st;
        tri_moments(g, t);
        for (i = 0; i < 3 * g->nch; i++)
            g->cv[3 * (size_t)g->nch * t + i] = NAN;
        st = mark_dirty(g, t);
        if (st != ERD_OK)
            return st;
    }
    /* the vertices of the changed triangles, each once, with their stars */
    for (c = 0; c < nchg; c++) {
        uint32_t i;
        for (i = 0; i < 3; i++) {
            uint32_t u = g->tv[3 * (size_t)chg[c] + i];
            if (g->vmark[u] == g->epoch)
                continue;
            g->vmark[u] = g->epoch;
            g->vnew[u] = 0;
            if ((st = push_u32(g, &g->verts, u)) != ERD_OK)
                return st;
        }
    }
    nverts = g->verts.len;
    for (c = 0; c < nverts; c++) {
        uint32_t u = ((const uint32_t *)g->verts.data)[c], k, nw;
        st = erdp_gstate_star(g, u, &k, &nw);
        if (st != ERD_OK)
            return st;
        if ((st = push_u32(g, &g->soff, (uint32_t)g->sbuf.len)) != ERD_OK ||
            (st = push_u32(g, &g->soff, nw)) != ERD_OK ||
            (st = erdp_vec_reserve(&g->sbuf, g->a, g->sbuf.len + 2 * (size_t)k)) != ERD_OK)
            return st;
        memcpy((uint32_t *)g->sbuf.data + g->sbuf.len, g->star, k * sizeof *g->star);
        memcpy((uint32_t *)g->sbuf.data + g->sbuf.len + k, g->swid, k * sizeof *g->swid);
        g->sbuf.len += 2 * (size_t)k;
    }
    if ((st = push_u32(g, &g->soff, (uint32_t)g->sbuf.len)) != ERD_OK)
        return st;
    off = g->soff.data;
    /* unset corners take their wedge's value from an unchanged triangle;
     * a wedge without one starts at the vertex's pixel value */
    for (c = 0; c < nverts; c++) {
        uint32_t u = ((const uint32_t *)g->verts.data)[c], nw = off[2 * c + 1], wi, j;
        uint32_t k = (off[2 * c + 2] - off[2 * c]) / 2;
        const uint32_t *star = (const uint32_t *)g->sbuf.data + off[2 * c], *swid = star + k;
        for (wi = 0; wi < nw; wi++) {
            const double *z = NULL;
            double fresh[4];
            uint32_t ch, n = g->nch;
            for (j = 0; j < k && z == NULL; j++)
                if (swid[j] == wi && !isnan(g->cv[(size_t)star[j] * n]))
                    z = g->cv + (size_t)star[j] * n;
            if (z == NULL) {
                for (ch = 0; ch < n; ch++)
                    fresh[ch] = phi(g, u, ch);
                z = fresh;
                g->vnew[u] = 1;
            }
            for (j = 0; j < k; j++) {
                double *cz = g->cv + (size_t)star[j] * n;
                if (swid[j] == wi && isnan(*cz) && cz != z)
                    for (ch = 0; ch < n; ch++)
                        cz[ch] = z[ch];
            }
        }
    }
    /* the new wedges first, then sweeps over every vertex touched */
    for (s = 0; s <= sweeps; s++)
        for (c = 0; c < nverts; c++) {
            uint32_t u = ((const uint32_t *)g->verts.data)[c];
            uint32_t k = (off[2 * c + 2] - off[2 * c]) / 2;
            const uint32_t *star = (const uint32_t *)g->sbuf.data + off[2 * c];
            if (s == 0 && !g->vnew[u])
                continue;
            st = solve_star(g, star, star + k, k, off[2 * c + 1]);
            if (st != ERD_OK)
                return st;
        }
    if (g->track_faces)
        for (c = 0; c < g->dirty.len; c++) {
            uint32_t t = ((const uint32_t *)g->dirty.data)[c];
            erdp_iheap_set(&g->faces, t,
                           g->track_faces == 2 ? erdp_gstate_tri_pixels(g, t)
                                               : erdp_gstate_tri_se(g, t));
        }
    return ERD_OK;
}

erd_status erdp_gstate_sweep_all(erdp_gstate *g, uint32_t sweeps)
{
    uint32_t s, v, k, nw;
    erd_status st = ERD_OK;
    g->epoch++;
    g->dirty.len = 0;
    for (s = 0; s < sweeps && st == ERD_OK; s++)
        for (v = 0; v < erd_cdt_vertex_count(g->cdt) && st == ERD_OK; v++) {
            st = erdp_gstate_star(g, v, &k, &nw);
            if (st == ERD_OK)
                st = solve_star(g, g->star, g->swid, k, nw);
        }
    return st;
}

uint32_t erdp_gstate_stale(const erdp_gstate *g)
{
    uint32_t t, nt = erd_cdt_triangle_count(g->cdt), bad = 0;
    for (t = 0; t < nt; t++) {
        uint32_t v[3];
        uint8_t cm;
        const uint32_t *r = g->tv + 3 * (size_t)t;
        if (erd_cdt_triangle(g->cdt, t, v, NULL, &cm) != ERD_OK || v[0] != r[0] ||
            v[1] != r[1] || v[2] != r[2] || cm != g->tc[t])
            bad++;
    }
    return bad;
}
