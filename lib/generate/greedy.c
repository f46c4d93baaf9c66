/*
 * Greedy insertion (greedy.h) on the incremental model of gstate.h.
 *
 * The pixel inserted into the worst face is the free pixel whose 3x3
 * window, clipped to the face, holds the most squared error, not the pixel
 * of largest error: on the tuning images (lena 2 %, joint) the largest
 * error gave 30.20 dB, windows of radius 1 / 2 / 3 / 5 31.13 / 31.04 /
 * 30.93 / 30.50 (single pixels of large error are often noise, texture or
 * the border row, where the error of one pixel says little about what a
 * vertex there would gain).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/border.h"
#include "generate/generate_impl.h"
#include "generate/greedy.h"
#include "generate/thin.h"
#include "model/span.h"

#define NONE UINT32_MAX
/* Gauss-Seidel sweeps over the first vertices (corners and seed). */
#define INITIAL_SWEEPS 8u
/* A polyline piece: the segments within this many hops of the chosen one. */
#define PIECE_REACH 1u
#define PIECE_MAX 64u
/* The seed polylines may coarsen their Douglas-Peucker tolerance up to this
 * (pixels) to fit their share before whole chains are dropped (the growth
 * rule of erdp_edge_params, which error diffusion does not use): more
 * chains, fewer vertices each. Tuning images (joint, 0.5-3 %, greedy
 * defaults), dp_eps_max 1 / 2 / 3: mean 32.637 / 32.659 / 32.623 dB; at
 * N = 200 and 500 on camera, boat, barbara, man, mandrill, mean 20.41 /
 * 20.98 / 21.04 dB. */
#define SEED_DP_MAX 2.0
/* A border line (row 0 or H-1, column 0 or W-1) takes no inserted point
 * once it holds its cap of vertices (border.h): pixels on a border line lie
 * on hull edges, interpolated from the two vertices of their edge alone, so
 * their error is the largest of their faces and greedy insertion put up to
 * 5 times the mean density of points there (camera 2 %: 49 of 5243 on row
 * 511; with the cap the tuning images lose 0.02-0.03 dB). */

typedef struct ins {
    erdp_gstate *g;
    const erdp_greedy_params *p;
    /* candidate polylines (pieces) */
    const erdp_pslg *cand;
    uint32_t *near;  /* per pixel: the nearest candidate segment within edge_dist */
    uint8_t *sdone;  /* per segment: inserted or given up */
    uint32_t *adj_first, *adj; /* point -> its segments (CSR) */
    /* the runs of one face and the prefix sums of their squared errors */
    int32_t *ry, *rx;
    uint32_t *rn, *roff, rcap;
    double *pre;
    size_t pcap;
    uint32_t line[4], cap[4]; /* vertices on rows 0, H-1, columns 0, W-1; their caps */
    erdp_greedy_stats stats;
} ins;

/* 1 when (x, y) lies on a border line that holds its cap of vertices. */
static int border_full(const ins *s, int32_t x, int32_t y)
{
    const erdp_gstate *g = s->g;
    return (y == 0 && s->line[0] >= s->cap[0]) ||
           ((uint32_t)y == g->h - 1 && s->line[1] >= s->cap[1]) ||
           (x == 0 && s->line[2] >= s->cap[2]) ||
           ((uint32_t)x == g->w - 1 && s->line[3] >= s->cap[3]);
}

/* Count a new vertex at (x, y) on its border lines. */
static void border_count(ins *s, int32_t x, int32_t y)
{
    const erdp_gstate *g = s->g;
    s->line[0] += y == 0;
    s->line[1] += (uint32_t)y == g->h - 1;
    s->line[2] += x == 0;
    s->line[3] += (uint32_t)x == g->w - 1;
}

static erd_status push_u32(erdp_gstate *g, erdp_vec *v, uint32_t x)
{
    return erdp_vec_push(v, g->a, &x);
}

/* ------------------------------------------------------ the best pixel */

static erd_status runs_reserve(ins *s, uint32_t nr, size_t np)
{
    const erd_allocator *a = s->g->a;
    if (nr > s->rcap) {
        uint32_t cap = nr < 64 ? 64 : 2 * nr;
        void *p;
        if ((p = erdp_realloc_array(a, s->ry, cap, sizeof *s->ry)) == NULL)
            return ERD_E_NOMEM;
        s->ry = p;
        if ((p = erdp_realloc_array(a, s->rx, cap, sizeof *s->rx)) == NULL)
            return ERD_E_NOMEM;
        s->rx = p;
        if ((p = erdp_realloc_array(a, s->rn, cap, sizeof *s->rn)) == NULL)
            return ERD_E_NOMEM;
        s->rn = p;
        if ((p = erdp_realloc_array(a, s->roff, cap, sizeof *s->roff)) == NULL)
            return ERD_E_NOMEM;
        s->roff = p;
        s->rcap = cap;
    }
    if (np > s->pcap) {
        size_t cap = np < 1024 ? 1024 : 2 * np;
        void *p = erdp_realloc_array(a, s->pre, cap, sizeof *s->pre);
        if (p == NULL)
            return ERD_E_NOMEM;
        s->pre = p;
        s->pcap = cap;
    }
    return ERD_OK;
}

/* 1 when the pixel k steps along a run whose barycentric numerators start
 * at e lies on a constrained edge of its face (`cons`, bit i: edge i, from
 * corner i to i + 1, which the numerator of corner i + 2 vanishes on): its
 * owner is fixed by the edge, and a point there removes none of its error. */
static int on_constraint(unsigned cons, const int64_t e[3], const int64_t de[3], uint32_t k)
{
    int i;
    for (i = 0; i < 3; i++)
        if (((cons >> i) & 1u) && e[(i + 2) % 3] + de[(i + 2) % 3] * (int64_t)k == 0)
            return 1;
    return 0;
}

/* Sum of run r's squared errors over columns [x0, x1]. */
static double run_sum(const ins *s, uint32_t r, int32_t x0, int32_t x1)
{
    int32_t lo = x0 > s->rx[r] ? x0 - s->rx[r] : 0;
    int32_t hi = x1 - s->rx[r] + 1;
    if (hi > (int32_t)s->rn[r])
        hi = (int32_t)s->rn[r];
    if (hi <= lo)
        return 0.0;
    return s->pre[s->roff[r] + (uint32_t)hi] - s->pre[s->roff[r] + (uint32_t)lo];
}

/* The free pixel of face t whose 3x3 window within the face holds the most
 * squared error (*at, SIZE_MAX when every pixel it owns is a vertex), and
 * with pieces the best one within edge_dist of a live candidate segment
 * (*at_edge). Ties: the first in pixel order. */
static erd_status best_pixel(ins *s, uint32_t t, int pieces, size_t *at, size_t *at_edge)
{
    erdp_gstate *g = s->g;
    erdp_face_iter it;
    erdp_span sp;
    const double *z = g->cv + 3 * (size_t)g->nch * t; /* corner i, channel c: z[i * nch + c] */
    double inv, dv[4], best = -1.0, best_edge = -1.0;
    uint32_t c, n = g->nch;
    int32_t x[3], y[3];
    uint32_t nr = 0, r, k;
    unsigned cons = g->tc[t];
    size_t np = 0;
    int i;
    erd_status st;
    *at = *at_edge = SIZE_MAX;
    for (i = 0; i < 3; i++) {
        x[i] = g->vx[g->tv[3 * (size_t)t + (size_t)i]];
        y[i] = g->vy[g->tv[3 * (size_t)t + (size_t)i]];
    }
    erdp_tri_iter_init(&it, g->w, g->h, x, y);
    inv = 1.0 / (double)it.d;
    for (c = 0; c < n; c++)
        dv[c] = ((double)it.de[0] * z[c] + (double)it.de[1] * z[n + c] +
                 (double)it.de[2] * z[2 * n + c]) *
                inv;
    while (erdp_face_iter_next(&it, &sp)) {
        int64_t e[3];
        double v[4], acc = 0.0, *pre;
        st = runs_reserve(s, nr + 1, np + sp.count + 1);
        if (st != ERD_OK)
            return st;
        s->ry[nr] = sp.y;
        s->rx[nr] = sp.x;
        s->rn[nr] = sp.count;
        s->roff[nr] = (uint32_t)np;
        pre = s->pre + np;
        erdp_span_e(&it, &sp, e);
        for (c = 0; c < n; c++)
            v[c] = ((double)e[0] * z[c] + (double)e[1] * z[n + c] + (double)e[2] * z[2 * n + c]) *
                   inv;
        pre[0] = 0.0;
        for (k = 0; k < sp.count; k++) {
            if (!on_constraint(cons, e, it.de, k))
                for (c = 0; c < n; c++) {
                    double d = (double)g->imgs[c][sp.start + k] - v[c];
                    acc += g->wch[c] * (d * d);
                }
            for (c = 0; c < n; c++)
                v[c] += dv[c];
            pre[k + 1] = acc;
        }
        np += (size_t)sp.count + 1;
        nr++;
    }
    for (r = 0; r < nr; r++) {
        size_t row = (size_t)s->ry[r] * g->w;
        int up = r > 0 && s->ry[r - 1] == s->ry[r] - 1;
        int down = r + 1 < nr && s->ry[r + 1] == s->ry[r] + 1;
        int64_t e[3];
        sp.x = s->rx[r];
        sp.y = s->ry[r];
        erdp_span_e(&it, &sp, e);
        for (k = 0; k < s->rn[r]; k++) {
            int32_t px = s->rx[r] + (int32_t)k;
            size_t pi = row + (size_t)px;
            double sc;
            if (g->occ[pi])
                continue;
            sc = run_sum(s, r, px - 1, px + 1);
            if (up)
                sc += run_sum(s, r - 1, px - 1, px + 1);
            if (down)
                sc += run_sum(s, r + 1, px - 1, px + 1);
            if (border_full(s, px, s->ry[r]))
                continue;
            if (sc > best) {
                best = sc;
                *at = pi;
            }
            if (pieces && sc > best_edge && s->near[pi] != NONE && !s->sdone[s->near[pi]]) {
                best_edge = sc;
                *at_edge = pi;
            }
        }
    }
    /* a piece wins only where the error is worst; no error a point could
     * remove, no point */
    if (*at_edge != SIZE_MAX && best_edge < best)
        *at_edge = SIZE_MAX;
    if (!(best > 0.0))
        *at = SIZE_MAX;
    return ERD_OK;
}

/* The free pixel of face t farthest inside it (the largest smallest
 * barycentric coordinate; the first on ties), off its constrained edges, or
 * SIZE_MAX: where the points go that N asks for beyond the error's need. */
static size_t inner_pixel(const ins *s, uint32_t t)
{
    const erdp_gstate *g = s->g;
    erdp_face_iter it;
    erdp_span sp;
    int32_t x[3], y[3];
    int64_t best = -1;
    size_t at = SIZE_MAX;
    unsigned cons = g->tc[t];
    int i;
    for (i = 0; i < 3; i++) {
        x[i] = g->vx[g->tv[3 * (size_t)t + (size_t)i]];
        y[i] = g->vy[g->tv[3 * (size_t)t + (size_t)i]];
    }
    erdp_tri_iter_init(&it, g->w, g->h, x, y);
    while (erdp_face_iter_next(&it, &sp)) {
        int64_t e[3];
        uint32_t k;
        erdp_span_e(&it, &sp, e);
        for (k = 0; k < sp.count; k++) {
            int64_t m = e[0] + it.de[0] * k, m1 = e[1] + it.de[1] * k, m2 = e[2] + it.de[2] * k;
            if (m1 < m)
                m = m1;
            if (m2 < m)
                m = m2;
            if (m > best && !g->occ[sp.start + k] && !on_constraint(cons, e, it.de, k)) {
                best = m;
                at = sp.start + k;
            }
        }
    }
    return at;
}

/* --------------------------------------------------------- insertion */

/* Insert pixel i; the star of the new vertex is the changed set. */
static erd_status insert_pixel(ins *s, size_t i, uint32_t hint)
{
    erdp_gstate *g = s->g;
    int32_t x = (int32_t)(i % g->w), y = (int32_t)(i / g->w);
    uint32_t v, k, nw, j;
    erd_status st = erd_cdt_insert_point(g->cdt, x, y, hint, &v);
    g->occ[i] = 1;
    if (st == ERD_DUPLICATE)
        return ERD_OK;
    if (st != ERD_OK)
        return st;
    erdp_gstate_vertex(g, v, x, y);
    border_count(s, x, y);
    st = erdp_gstate_slots(g, erd_cdt_triangle_count(g->cdt));
    if (st == ERD_OK)
        st = erdp_gstate_star(g, v, &k, &nw); /* before commit: the records may be stale */
    if (st != ERD_OK)
        return st;
    g->chg.len = 0;
    for (j = 0; j < k; j++)
        if ((st = push_u32(g, &g->chg, g->star[j] / 3u)) != ERD_OK)
            return st;
    return erdp_gstate_commit(g, s->p->sweeps);
}

/* The vertex at point cp of `pts` (2 coordinates each), inserted if need be
 * (no commit). */
static erd_status point_vertex(ins *s, const int32_t *pts, uint32_t cp, uint32_t *v)
{
    erdp_gstate *g = s->g;
    int32_t x = pts[2 * (size_t)cp], y = pts[2 * (size_t)cp + 1];
    erd_status st = erd_cdt_insert_point(g->cdt, x, y, ERD_NONE, v);
    g->occ[(size_t)y * g->w + (size_t)x] = 1;
    if (st == ERD_OK) {
        erdp_gstate_vertex(g, *v, x, y);
        border_count(s, x, y);
    }
    return st == ERD_DUPLICATE ? ERD_OK : st;
}

/* Every triangle whose corners or flags differ from its record, into chg. */
static erd_status scan_changed(erdp_gstate *g)
{
    uint32_t t, nt = erd_cdt_triangle_count(g->cdt);
    erd_status st = erdp_gstate_slots(g, nt);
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
    return ERD_OK;
}

/* ------------------------------------------------------------ pieces */

/* The candidate segments within PIECE_REACH hops of seg along the
 * polylines, seg first (inserted ones neither count nor lead on). */
static uint32_t piece_collect(const ins *s, uint32_t seg, uint32_t *piece)
{
    const uint32_t *segs = s->cand->segs;
    uint32_t np = 0, head = 0, depth[PIECE_MAX];
    piece[np] = seg;
    depth[np++] = 0;
    while (head < np) {
        uint32_t cur = piece[head], d = depth[head++], e;
        if (d >= PIECE_REACH)
            continue;
        for (e = 0; e < 2; e++) {
            uint32_t cp = segs[2 * (size_t)cur + e], j;
            for (j = s->adj_first[cp]; j < s->adj_first[cp + 1] && np < PIECE_MAX; j++) {
                uint32_t o = s->adj[j], q;
                int dup = 0;
                if (s->sdone[o])
                    continue;
                for (q = 0; q < np && !dup; q++)
                    dup = piece[q] == o;
                if (!dup) {
                    piece[np] = o;
                    depth[np++] = d + 1;
                }
            }
        }
    }
    return np;
}

/* 1 when point cp of `pts` is not a vertex yet and lies on a border line
 * that holds its cap. */
static int new_on_full_border(const ins *s, const int32_t *pts, uint32_t cp)
{
    int32_t x = pts[2 * (size_t)cp], y = pts[2 * (size_t)cp + 1];
    return !s->g->occ[(size_t)y * s->g->w + (size_t)x] && border_full(s, x, y);
}

/* Insert candidate segment seg with its neighbours along the polyline if the
 * vertex budget allows (else the segment alone, else nothing); *done says
 * whether anything changed. */
static erd_status insert_piece(ins *s, uint32_t seg, int *done)
{
    erdp_gstate *g = s->g;
    const int32_t *xy = s->cand->xy;
    const uint32_t *segs = s->cand->segs;
    uint32_t piece[PIECE_MAX], np, i, e, need, nv = erd_cdt_vertex_count(g->cdt);
    int changed = 0;
    erd_status st;
    *done = 0;
    np = piece_collect(s, seg, piece);
    for (;;) {
        uint32_t pts[2 * PIECE_MAX], npts = 0, q;
        for (i = 0; i < np; i++)
            for (e = 0; e < 2; e++) {
                uint32_t cp = segs[2 * (size_t)piece[i] + e];
                int seen = g->occ[(size_t)xy[2 * (size_t)cp + 1] * g->w +
                                  (size_t)xy[2 * (size_t)cp]] != 0;
                for (q = 0; q < npts && !seen; q++)
                    seen = pts[q] == cp;
                if (!seen)
                    pts[npts++] = cp;
            }
        need = npts;
        if (nv + need <= s->p->n || np == 1)
            break;
        np = 1;
    }
    if (nv + need > s->p->n)
        return ERD_OK;
    for (i = 0; i < np; i++) {
        uint32_t v0, v1, c0 = segs[2 * (size_t)piece[i]], c1 = segs[2 * (size_t)piece[i] + 1];
        s->sdone[piece[i]] = 1;
        if (new_on_full_border(s, xy, c0) || new_on_full_border(s, xy, c1))
            continue; /* the border caps hold for polyline vertices too */
        st = point_vertex(s, xy, segs[2 * (size_t)piece[i]], &v0);
        if (st == ERD_OK)
            st = point_vertex(s, xy, segs[2 * (size_t)piece[i] + 1], &v1);
        if (st != ERD_OK)
            return st;
        st = erd_cdt_insert_constraint(g->cdt, v0, v1);
        if (st == ERD_E_CROSSING)
            continue; /* not in a valid PSLG; skipped if it happens */
        if (st != ERD_OK)
            return st;
        s->stats.segments++;
        changed = 1;
    }
    st = scan_changed(g);
    if (st != ERD_OK || (g->chg.len == 0 && !changed))
        return st;
    s->stats.pieces++;
    *done = 1;
    return erdp_gstate_commit(g, s->p->sweeps);
}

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
static erd_status build_candidates(ins *s)
{
    erdp_gstate *g = s->g;
    const erd_allocator *a = g->a;
    const erdp_pslg *c = s->cand;
    size_t npix = (size_t)g->w * g->h, i;
    float *best;
    uint32_t sg, p, *fill;
    int32_t r = (int32_t)ceil(s->p->edge_dist);
    double d2max = s->p->edge_dist * s->p->edge_dist;
    s->near = erdp_malloc_array(a, npix, sizeof *s->near);
    s->sdone = erdp_calloc(a, (size_t)c->nsegs + 1, 1);
    s->adj_first = erdp_calloc(a, (size_t)c->npoints + 1, sizeof *s->adj_first);
    s->adj = erdp_malloc_array(a, 2 * (size_t)c->nsegs + 1, sizeof *s->adj);
    if (s->near == NULL || s->sdone == NULL || s->adj_first == NULL || s->adj == NULL)
        return ERD_E_NOMEM;
    best = erdp_malloc_array(a, npix, sizeof *best);
    if (best == NULL)
        return ERD_E_NOMEM;
    for (i = 0; i < npix; i++) {
        s->near[i] = NONE;
        best[i] = INFINITY;
    }
    for (sg = 0; sg < c->nsegs; sg++) {
        const int32_t *pa = c->xy + 2 * (size_t)c->segs[2 * (size_t)sg];
        const int32_t *pb = c->xy + 2 * (size_t)c->segs[2 * (size_t)sg + 1];
        int64_t dx = (int64_t)pb[0] - pa[0], dy = (int64_t)pb[1] - pa[1], k;
        int64_t steps = 2 * ((dx < 0 ? -dx : dx) > (dy < 0 ? -dy : dy) ? (dx < 0 ? -dx : dx)
                                                                         : (dy < 0 ? -dy : dy));
        /* the segment in half-pixel steps, the square of radius r round each */
        for (k = 0; k <= steps; k++) {
            double tt = steps > 0 ? (double)k / (double)steps : 0.0;
            int32_t cx = (int32_t)floor(pa[0] + tt * (double)dx + 0.5);
            int32_t cy = (int32_t)floor(pa[1] + tt * (double)dy + 0.5), xx, yy;
            for (yy = cy - r; yy <= cy + r; yy++) {
                if (yy < 0 || (uint32_t)yy >= g->h)
                    continue;
                for (xx = cx - r; xx <= cx + r; xx++) {
                    size_t pi;
                    double d2;
                    if (xx < 0 || (uint32_t)xx >= g->w)
                        continue;
                    pi = (size_t)yy * g->w + (size_t)xx;
                    d2 = seg_dist2(xx, yy, pa, pb);
                    if (d2 <= d2max && d2 < (double)best[pi]) {
                        best[pi] = (float)d2;
                        s->near[pi] = sg;
                    }
                }
            }
        }
    }
    erdp_free(a, best);
    for (sg = 0; sg < c->nsegs; sg++) {
        s->adj_first[c->segs[2 * (size_t)sg] + 1]++;
        s->adj_first[c->segs[2 * (size_t)sg + 1] + 1]++;
    }
    for (p = 0; p < c->npoints; p++)
        s->adj_first[p + 1] += s->adj_first[p];
    fill = erdp_malloc_array(a, (size_t)c->npoints + 1, sizeof *fill);
    if (fill == NULL)
        return ERD_E_NOMEM;
    memcpy(fill, s->adj_first, ((size_t)c->npoints + 1) * sizeof *fill);
    for (sg = 0; sg < c->nsegs; sg++) {
        s->adj[fill[c->segs[2 * (size_t)sg]]++] = sg;
        s->adj[fill[c->segs[2 * (size_t)sg + 1]]++] = sg;
    }
    erdp_free(a, fill);
    return ERD_OK;
}

/* -------------------------------------------------------------- seed */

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

/* The seed polylines, all at once; the candidate segments among them are
 * done. */
static erd_status insert_seed(ins *s, const erdp_pslg *sd)
{
    erdp_gstate *g = s->g;
    uint32_t *ids, k;
    uint64_t *keys;
    erd_status st;
    if ((uint64_t)sd->npoints + erd_cdt_vertex_count(g->cdt) > s->p->n)
        return ERD_E_INVALID_ARG;
    ids = erdp_malloc_array(g->a, sd->npoints, sizeof *ids);
    keys = erdp_malloc_array(g->a, (size_t)sd->nsegs + 1, sizeof *keys);
    if (ids == NULL || keys == NULL) {
        erdp_free(g->a, ids);
        erdp_free(g->a, keys);
        return ERD_E_NOMEM;
    }
    st = erd_cdt_insert_points(g->cdt, sd->npoints, sd->xy, ids);
    for (k = 0; st == ERD_OK && k < sd->npoints; k++) {
        int32_t x = sd->xy[2 * (size_t)k], y = sd->xy[2 * (size_t)k + 1];
        g->occ[(size_t)y * g->w + (size_t)x] = 1;
        erdp_gstate_vertex(g, ids[k], x, y);
    }
    for (k = 0; st == ERD_OK && k < sd->nsegs; k++) {
        st = erd_cdt_insert_constraint(g->cdt, ids[sd->segs[2 * (size_t)k]],
                                       ids[sd->segs[2 * (size_t)k + 1]]);
        if (st == ERD_E_CROSSING)
            st = ERD_OK;
        else if (st == ERD_OK)
            s->stats.segments++;
        keys[k] = seg_key(sd->xy + 2 * (size_t)sd->segs[2 * (size_t)k],
                          sd->xy + 2 * (size_t)sd->segs[2 * (size_t)k + 1]);
    }
    if (st == ERD_OK && s->sdone != NULL) {
        const erdp_pslg *c = s->cand;
        qsort(keys, sd->nsegs, sizeof *keys, cmp_u64);
        for (k = 0; k < c->nsegs; k++) {
            uint64_t key = seg_key(c->xy + 2 * (size_t)c->segs[2 * (size_t)k],
                                   c->xy + 2 * (size_t)c->segs[2 * (size_t)k + 1]);
            if (bsearch(&key, keys, sd->nsegs, sizeof *keys, cmp_u64) != NULL)
                s->sdone[k] = 1;
        }
    }
    erdp_free(g->a, ids);
    erdp_free(g->a, keys);
    return st;
}

/* -------------------------------------------------------------- main */

static void ins_free(ins *s)
{
    const erd_allocator *a = s->g->a;
    erdp_free(a, s->near);
    erdp_free(a, s->sdone);
    erdp_free(a, s->adj_first);
    erdp_free(a, s->adj);
    erdp_free(a, s->ry);
    erdp_free(a, s->rx);
    erdp_free(a, s->rn);
    erdp_free(a, s->roff);
    erdp_free(a, s->pre);
}

static erd_status run(ins *s)
{
    erdp_gstate *g = s->g;
    const erdp_greedy_params *p = s->p;
    size_t npix = (size_t)g->w * g->h, scan = 0;
    uint32_t t;
    int use_pieces = p->edge_dist > 0.0 && s->cand != NULL && s->cand->nsegs > 0;
    erd_status st;
    if (use_pieces && (st = build_candidates(s)) != ERD_OK)
        return st;
    if (p->seed != NULL && p->seed->npoints > 0 && (st = insert_seed(s, p->seed)) != ERD_OK)
        return st;
    st = erdp_gstate_slots(g, erd_cdt_triangle_count(g->cdt));
    if (st != ERD_OK)
        return st;
    g->chg.len = 0;
    for (t = 0; t < erd_cdt_triangle_count(g->cdt); t++)
        if ((st = push_u32(g, &g->chg, t)) != ERD_OK)
            return st;
    {
        /* the caps of the border lines (see BORDER_CAP) */
        double nf = (double)(p->n_final != 0 ? p->n_final : p->n);
        double rows = 3.0 * nf / (double)g->h, cols = 3.0 * nf / (double)g->w;
        uint32_t v;
        s->cap[0] = s->cap[1] = (uint32_t)floor(rows > 8.0 ? rows : 8.0);
        s->cap[2] = s->cap[3] = (uint32_t)floor(cols > 8.0 ? cols : 8.0);
        for (v = 0; v < erd_cdt_vertex_count(g->cdt); v++)
            border_count(s, g->vx[v], g->vy[v]);
    }
    g->track_faces = 1;
    st = erdp_gstate_commit(g, INITIAL_SWEEPS);
    while (st == ERD_OK && erd_cdt_vertex_count(g->cdt) < p->n) {
        size_t q, qe;
        int pieces = use_pieces && erd_cdt_vertex_count(g->cdt) < p->piece_limit;
        if (g->faces.n == 0 && g->track_faces == 1) {
            /* no error a point could remove is left: the points N asks for
             * beyond that go inside the largest faces */
            uint32_t nt = erd_cdt_triangle_count(g->cdt);
            g->track_faces = 2;
            for (t = 0; t < nt; t++)
                erdp_iheap_set(&g->faces, t, erdp_gstate_tri_pixels(g, t));
        }
        if (g->faces.n == 0) {
            /* every face's free pixels lie on constrained edges (only when n
             * is near W*H): the free pixels in raster order */
            while (scan < npix && g->occ[scan])
                scan++;
            if (scan == npix)
                return ERD_E_INTERNAL;
            st = insert_pixel(s, scan, ERD_NONE);
            continue;
        }
        t = erdp_iheap_top(&g->faces);
        if (g->track_faces == 2) {
            q = inner_pixel(s, t);
            qe = SIZE_MAX;
        } else if ((st = best_pixel(s, t, pieces, &q, &qe)) != ERD_OK) {
            break;
        }
        if (q == SIZE_MAX) {
            erdp_iheap_remove(&g->faces, t); /* back when a change touches it */
            continue;
        }
        if (qe != SIZE_MAX) {
            int done;
            st = insert_piece(s, s->near[qe], &done);
            if (st != ERD_OK || done)
                continue;
        }
        st = insert_pixel(s, q, t);
    }
    g->track_faces = 0;
    return st;
}

erd_status erdp_greedy_insert(erdp_gstate *g, const erdp_pslg *cand,
                              const erdp_greedy_params *p, erdp_greedy_stats *stats)
{
    ins s;
    erd_status st;
    if (g == NULL || p == NULL || p->n > g->nmax || !(p->edge_dist >= 0.0))
        return ERD_E_INVALID_ARG;
    memset(&s, 0, sizeof s);
    s.g = g;
    s.p = p;
    s.cand = cand;
    st = run(&s);
    if (st == ERD_OK && erd_cdt_vertex_count(g->cdt) != p->n)
        st = ERD_E_INTERNAL;
    if (st == ERD_OK && stats != NULL)
        *stats = s.stats;
    ins_free(&s);
    return st;
}

/* ---------------------------------------------------- the generator's use */

/* Greedy insertion up to n_ins vertices, then thinning down to n, into a
 * CDT (*out). */
static erd_status select_points(const erd_image *image, const erdp_gen_config *use,
                                const erdp_pslg *cand, const erdp_pslg *seed, uint32_t n,
                                uint32_t n_ins, const erd_allocator *a, erd_cdt **out,
                                uint32_t *nsegs)
{
    erdp_gstate g;
    erdp_greedy_params gp;
    erdp_greedy_stats gs;
    erd_status st = erdp_gstate_init(&g, image, use->greedy_colour, n_ins, a);
    gp.n = n_ins;
    gp.piece_limit = n;
    gp.edge_dist = use->greedy_edge_dist;
    gp.sweeps = use->greedy_sweeps;
    gp.seed = seed;
    gp.n_final = n;
    memset(&gs, 0, sizeof gs);
    if (st == ERD_OK)
        st = erdp_greedy_insert(&g, cand, &gp, &gs);
    if (st == ERD_OK && n_ins > n)
        st = erdp_thin_points(&g, n, use->greedy_sweeps);
    if (st == ERD_OK) {
        *out = g.cdt;
        g.cdt = NULL;
        *nsegs = gs.segments;
    }
    erdp_gstate_free(&g);
    return st;
}

erd_status erdp_greedy_mesh(const erd_image *image, const erdp_gen_config *use,
                            uint32_t n, const erd_allocator *a, erd_mesh **out,
                            uint32_t *npoly, uint32_t *nsegs, erd_error *err)
{
    erdp_pslg cand, seed;
    erdp_edge_params ep;
    erd_cdt *cdt = NULL;
    uint32_t bits = erd_image_bits(image), ncons = 0, *pairs = NULL, v, nv, n_ins;
    uint32_t npix = erd_image_width(image) * erd_image_height(image);
    uint8_t *on = NULL;
    double e = floor(use->greedy_oversample * (double)n + 0.5);
    erd_status st;
    memset(&cand, 0, sizeof cand);
    memset(&seed, 0, sizeof seed);
    n_ins = e > (double)(npix - n) ? npix : n + (uint32_t)e;
    if (use->greedy_edge_dist > 0.0 || use->greedy_edge_share > 0.0) {
        erdp_generate_edge_params(use, bits, &ep);
        ep.budget_fraction = use->greedy_edge_share;
        if (ep.dp_eps_max < SEED_DP_MAX)
            ep.dp_eps_max = SEED_DP_MAX;
        st = erdp_extract_pslg_pair(image, &ep, erdp_pslg_budget(&ep, n),
                                    use->greedy_edge_dist > 0.0 ? ERDP_PSLG_UNLIMITED : 0, a,
                                    &seed, &cand);
        if (st == ERD_OK)
            st = erdp_pslg_trim_border(&seed, erd_image_width(image), erd_image_height(image), n,
                                       a);
        if (st != ERD_OK) {
            erdp_pslg_free(&cand, a);
            erdp_pslg_free(&seed, a);
            return erdp_fail(err, st, "edge polylines failed");
        }
    }
    st = select_points(image, use, &cand, &seed, n, n_ins, a, &cdt, nsegs);
    if (st == ERD_E_LIMIT && n_ins > n) /* fewer free points than the surplus */
        st = select_points(image, use, &cand, &seed, n, n, a, &cdt, nsegs);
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
    *npoly = nv < 4 ? nv : 4;
    if (st == ERD_OK) {
        for (v = 0; v < 2 * ncons; v++)
            on[pairs[v]] = 1;
        for (v = 4; v < nv; v++)
            *npoly += on[v];
        st = erd_mesh_adopt_cdt(cdt, bits, a, out, err);
    }
    erdp_free(a, pairs);
    erdp_free(a, on);
    if (st != ERD_OK) {
        erd_cdt_destroy(cdt);
        return erdp_fail(err, st, "greedy point selection: the mesh failed");
    }
    return ERD_OK;
}
