/* Wedge-value prediction from already-coded neighbours on the same side of
 * the constrained edges (formats/erd.md, "Wedge values"): an
 * inverse-distance-weighted mean, integer-exact so that every platform
 * decodes the same values. */
#include <stdlib.h>
#include <string.h>

#include "codec/value_predict.h"
#include "geometry/cdt_impl.h"
#include "model/mesh_impl.h"
#include "util/util.h"

/* Per star face: the wedges seen at v, at the next and at the previous
 * corner, and bit j-1 set when the edge from v to corner j is constrained. */
#define FW 4

erd_status erdp_pred_init(erdp_pred *p, const erd_mesh *mesh, uint32_t qmid,
                          const erd_allocator *a)
{
    uint32_t k = erd_mesh_wedge_count(mesh);
    size_t n = k > 0 ? k : 1;
    memset(p, 0, sizeof *p);
    p->mesh = mesh;
    p->last = qmid;
    p->star_cap = 64;
    p->cached = ERD_NONE;
    p->fw = erdp_malloc_array(a, p->star_cap, FW * sizeof *p->fw);
    p->stamp = erdp_calloc(a, n, sizeof *p->stamp);
    p->done = erdp_calloc(a, n, 1);
    p->q = erdp_calloc(a, n, sizeof *p->q);
    p->mag = erdp_calloc(a, n, sizeof *p->mag);
    if (!p->fw || !p->stamp || !p->done || !p->q || !p->mag) {
        erdp_pred_free(p, a);
        return ERD_E_NOMEM;
    }
    return ERD_OK;
}

void erdp_pred_free(erdp_pred *p, const erd_allocator *a)
{
    erdp_free(a, p->fw);
    erdp_free(a, p->stamp);
    erdp_free(a, p->done);
    erdp_free(a, p->q);
    erdp_free(a, p->mag);
    memset(p, 0, sizeof *p);
}

/* The star of v with the wedges each face sees and its constrained edges at
 * v, fetched once per vertex (all of v's wedges use it), straight from the
 * triangulation's half-edges: counter-clockwise from v's outgoing
 * half-edge (the next triangle is across the edge entering v) and, when
 * that meets the hull, clockwise from it for the rest of the fan. The
 * order does not matter: the sums over the star are over sets. */
static erd_status load_star(erdp_pred *p, const erd_allocator *a, uint32_t v)
{
    const erd_cdt *c = erd_mesh_cdt(p->mesh);
    const uint32_t *cw = erdp_mesh_corner_wedges(p->mesh);
    uint32_t count = 0, nt = erd_mesh_triangle_count(p->mesh), h, h0, guard;
    int pass, closed = 0;
    p->cached = ERD_NONE;
    p->count = 0;
    if (nt == 0 || cw == NULL) {
        p->cached = v;
        return ERD_OK;
    }
    if (c == NULL || c->degenerate || c->nt != nt || v >= c->nv)
        return ERD_E_INVALID_ARG;
    h0 = c->vedge[v];
    for (pass = 0; pass < 2; pass++) {
        if (pass == 1) { /* the hull was met: clockwise from the start */
            h = CDTP_TW(c, h0) & CDTP_HMASK;
            if (h == CDTP_HNONE)
                break;
            h = erdp_cdt_next(h);
        } else
            h = h0;
        for (guard = 0; guard <= nt; guard++) {
            uint32_t t = h / 3u, k = h - 3u * t, kn = k == 2 ? 0 : k + 1, kp = k == 0 ? 2 : k - 1;
            const uint32_t *f = cw + 3 * (size_t)t, *tw = c->tri + 6u * (size_t)t + 3u;
            uint32_t *o, nx;
            if (count == p->star_cap) {
                uint32_t ncap = 2 * p->star_cap, *nf;
                nf = erdp_realloc_array(a, p->fw, ncap, FW * sizeof *nf);
                if (nf == NULL)
                    return ERD_E_NOMEM;
                p->fw = nf;
                p->star_cap = ncap;
            }
            o = p->fw + FW * (size_t)count++;
            o[0] = f[k];
            o[1] = f[kn];
            o[2] = f[kp];
            /* edge k runs v -> corner kn, edge kp runs corner kp -> v */
            o[3] = (tw[k] >> 31) | ((tw[kp] >> 31) << 1);
            nx = pass == 0 ? tw[kp] & CDTP_HMASK : tw[k] & CDTP_HMASK;
            if (nx == CDTP_HNONE)
                break;
            h = pass == 0 ? nx : erdp_cdt_next(nx);
            if (pass == 0 && h == h0) {
                closed = 1;
                break;
            }
        }
        if (guard > nt)
            return ERD_E_INTERNAL;
        if (closed)
            break; /* an interior vertex: the sweep closed */
    }
    p->count = count;
    p->cached = v;
    return ERD_OK;
}

static int activity_class(uint64_t m)
{
    if (m == 0)
        return 1;
    if (m <= 2)
        return 2;
    if (m <= 6)
        return 3;
    return m <= 14 ? 4 : 5;
}

/* Sums over the distinct decoded wedges seen at the other corners of the
 * faces of v whose corner at v sees wedge w (all faces of v: any w). */
typedef struct gather_sums {
    uint64_t weight, weighted, mag;
    uint32_t n, lo, hi;
} gather_sums;

/* Weight of a neighbour at L1 distance d, 1 <= d < 2^17 (so the weight is
 * 8 .. 3 * 2^20), 3:2 along a constrained edge. No sum overflows: at most
 * 4d lattice sites lie at distance d and each gives at most 2 wedges, so
 * the weights of a star total < 2^43 and the weighted values < 2^59. */
static uint64_t neighbour_weight(uint32_t d, int constrained)
{
    return (uint64_t)(constrained ? 3 : 2) * (((uint32_t)1 << 20) / d);
}

/* Append neighbour (uw, wt) of the wedge being planned. */
static int plan_add(erdp_pred_plan *pl, const erd_allocator *a, uint32_t uw, uint32_t wt)
{
    if (pl->n == pl->cap) {
        size_t ncap = pl->cap < 64 ? 64 : 2 * pl->cap;
        uint32_t *nb = erdp_realloc_array(a, pl->nb, ncap, sizeof *nb), *nw;
        if (nb == NULL)
            return -1;
        pl->nb = nb;
        nw = erdp_realloc_array(a, pl->wt, ncap, sizeof *nw);
        if (nw == NULL)
            return -1;
        pl->wt = nw;
        pl->cap = ncap;
    }
    pl->nb[pl->n] = uw;
    pl->wt[pl->n++] = wt;
    return 0;
}

static void gather(erdp_pred *p, uint32_t v, uint32_t w, int all, gather_sums *g)
{
    const int32_t *pv = p->mesh->vxy + 2 * (size_t)v;
    uint32_t i, j;
    memset(g, 0, sizeof *g);
    g->lo = 0xFFFFu;
    for (i = 0; i < p->count; i++) {
        const uint32_t *f = &p->fw[FW * i];
        if (!all && f[0] != w)
            continue;
        for (j = 1; j <= 2; j++) {
            uint32_t uw = f[j], q, d;
            const int32_t *pu;
            uint64_t wt;
            if (!p->done[uw] || p->stamp[uw] == w + 1)
                continue;
            p->stamp[uw] = w + 1;
            q = p->q[uw];
            pu = p->mesh->vxy + 2 * (size_t)p->mesh->wedge_vert[uw];
            d = (uint32_t)abs(pu[0] - pv[0]) + (uint32_t)abs(pu[1] - pv[1]);
            wt = neighbour_weight(d, (int)((f[3] >> (j - 1)) & 1u));
            g->weight += wt;
            g->weighted += wt * q;
            g->mag += p->mag[uw];
            if (q < g->lo)
                g->lo = q;
            if (q > g->hi)
                g->hi = q;
            g->n++;
        }
    }
}

/* Record what gather() just summed for wedge w (the neighbours it took are
 * the decoded ones it stamped w + 1), with `all` as it was called. */
static erd_status plan_record(erdp_pred *p, const erd_allocator *a, uint32_t v, uint32_t w,
                              int all)
{
    erdp_pred_plan *pl = p->plan;
    const int32_t *pv = p->mesh->vxy + 2 * (size_t)v;
    uint32_t i, j;
    pl->start[w] = (uint32_t)pl->n;
    pl->side[w] = (uint8_t)!all;
    for (i = 0; i < p->count; i++) {
        const uint32_t *f = &p->fw[FW * i];
        if (!all && f[0] != w)
            continue;
        for (j = 1; j <= 2; j++) {
            uint32_t uw = f[j], d, k2;
            const int32_t *pu;
            int dup = 0;
            if (!p->done[uw] || p->stamp[uw] != w + 1)
                continue;
            for (k2 = pl->start[w]; k2 < pl->n; k2++)
                dup |= pl->nb[k2] == uw;
            if (dup)
                continue;
            pu = p->mesh->vxy + 2 * (size_t)p->mesh->wedge_vert[uw];
            d = (uint32_t)abs(pu[0] - pv[0]) + (uint32_t)abs(pu[1] - pv[1]);
            if (plan_add(pl, a, uw,
                         (uint32_t)neighbour_weight(d, (int)((f[3] >> (j - 1)) & 1u))) != 0)
                return ERD_E_NOMEM;
        }
    }
    pl->len[w] = (uint32_t)(pl->n - pl->start[w]);
    return ERD_OK;
}

erd_status erdp_pred_wedge(erdp_pred *p, const erd_allocator *a, uint32_t v, uint32_t first,
                           uint32_t k, uint32_t *pred, int *cls)
{
    uint32_t w = first + k;
    gather_sums g;
    if (p->cached != v) {
        erd_status st = load_star(p, a, v);
        if (st != ERD_OK)
            return st;
    }
    gather(p, v, w, 0, &g);
    if (p->plan != NULL && g.n > 0) {
        erd_status st = plan_record(p, a, v, w, 0);
        if (st != ERD_OK)
            return st;
    }
    if (g.n > 0) {
        uint64_t am = (g.mag + g.n / 2) / g.n;
        *pred = (uint32_t)((g.weighted + g.weight / 2) / g.weight);
        *cls = activity_class((3 * am + (g.hi - g.lo)) / 4);
        return ERD_OK;
    }
    /* Nothing decoded on this side yet: the same weighted mean over every
     * face of v (across its constrained edges), else the previous value. */
    gather(p, v, w, 1, &g);
    if (p->plan != NULL) {
        erd_status st = plan_record(p, a, v, w, 1);
        if (st != ERD_OK)
            return st;
    }
    if (g.n > 0)
        *pred = (uint32_t)((g.weighted + g.weight / 2) / g.weight);
    else
        *pred = k > 0 ? p->q[w - 1] : p->last;
    *cls = 0;
    return ERD_OK;
}

void erdp_pred_store(erdp_pred *p, uint32_t wedge, uint32_t q, int32_t residual)
{
    uint32_t m = (uint32_t)(residual < 0 ? -(int64_t)residual : residual);
    p->done[wedge] = 1;
    p->q[wedge] = (uint16_t)q;
    p->mag[wedge] = (uint16_t)(m > 65535 ? 65535 : m);
    p->last = q;
}

erd_status erdp_pred_plan_init(erdp_pred_plan *plan, const erd_mesh *mesh,
                               const erd_allocator *a)
{
    size_t n = (size_t)erd_mesh_wedge_count(mesh) + 1;
    memset(plan, 0, sizeof *plan);
    plan->start = erdp_calloc(a, n, sizeof *plan->start);
    plan->len = erdp_calloc(a, n, sizeof *plan->len);
    plan->side = erdp_calloc(a, n, 1);
    if (plan->start == NULL || plan->len == NULL || plan->side == NULL) {
        erdp_pred_plan_free(plan, a);
        return ERD_E_NOMEM;
    }
    return ERD_OK;
}

void erdp_pred_plan_free(erdp_pred_plan *plan, const erd_allocator *a)
{
    erdp_free(a, plan->start);
    erdp_free(a, plan->len);
    erdp_free(a, plan->side);
    erdp_free(a, plan->nb);
    erdp_free(a, plan->wt);
    memset(plan, 0, sizeof *plan);
}

void erdp_pred_wedge_planned(const erdp_pred *p, const erdp_pred_plan *plan, uint32_t first,
                             uint32_t k, uint32_t *pred, int *cls)
{
    uint32_t w = first + k, n = plan->len[w], i, lo = 0xFFFFu, hi = 0;
    const uint32_t *nb, *wt;
    uint64_t weight = 0, weighted = 0, mag = 0;
    if (n == 0) { /* (the arrays may still be NULL: nothing recorded yet) */
        *pred = k > 0 ? p->q[w - 1] : p->last;
        *cls = 0;
        return;
    }
    nb = plan->nb + plan->start[w];
    wt = plan->wt + plan->start[w];
    for (i = 0; i < n; i++) {
        uint32_t q = p->q[nb[i]];
        weight += wt[i];
        weighted += (uint64_t)wt[i] * q;
        mag += p->mag[nb[i]];
        lo = q < lo ? q : lo;
        hi = q > hi ? q : hi;
    }
    *pred = (uint32_t)((weighted + weight / 2) / weight);
    if (plan->side[w]) {
        uint64_t am = (mag + n / 2) / n;
        *cls = activity_class((3 * am + (hi - lo)) / 4);
    } else {
        *cls = 0;
    }
}
