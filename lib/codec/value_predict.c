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
    if (g.n > 0) {
        uint64_t am = (g.mag + g.n / 2) / g.n;
        *pred = (uint32_t)((g.weighted + g.weight / 2) / g.weight);
        *cls = activity_class((3 * am + (g.hi - g.lo)) / 4);
        return ERD_OK;
    }
    /* Nothing decoded on this side yet: the same weighted mean over every
     * face of v (across its constrained edges), else the previous value. */
    gather(p, v, w, 1, &g);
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
