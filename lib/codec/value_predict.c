/* Wedge-value prediction from already-coded neighbours on the same side of
 * the constrained edges (formats/erd.md, "Wedge values"): an
 * inverse-distance-weighted mean, integer-exact so that every platform
 * decodes the same values. */
#include <stdlib.h>
#include <string.h>

#include "codec/value_predict.h"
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
    p->star = erdp_malloc_array(a, p->star_cap, sizeof *p->star);
    p->fw = erdp_malloc_array(a, p->star_cap, FW * sizeof *p->fw);
    p->stamp = erdp_calloc(a, n, sizeof *p->stamp);
    p->done = erdp_calloc(a, n, 1);
    p->q = erdp_calloc(a, n, sizeof *p->q);
    p->mag = erdp_calloc(a, n, sizeof *p->mag);
    if (!p->star || !p->fw || !p->stamp || !p->done || !p->q || !p->mag) {
        erdp_pred_free(p, a);
        return ERD_E_NOMEM;
    }
    return ERD_OK;
}

void erdp_pred_free(erdp_pred *p, const erd_allocator *a)
{
    erdp_free(a, p->star);
    erdp_free(a, p->fw);
    erdp_free(a, p->stamp);
    erdp_free(a, p->done);
    erdp_free(a, p->q);
    erdp_free(a, p->mag);
    memset(p, 0, sizeof *p);
}

/* The star of v with the wedges each face sees and its constrained edges at
 * v, fetched once per vertex (all of v's wedges use it). */
static erd_status load_star(erdp_pred *p, const erd_allocator *a, uint32_t v)
{
    const erd_cdt *cdt = erd_mesh_cdt(p->mesh);
    const uint32_t *cw = erdp_mesh_corner_wedges(p->mesh);
    uint32_t count = 0, i, nt = erd_mesh_triangle_count(p->mesh);
    erd_status st;
    p->cached = ERD_NONE;
    p->count = 0;
    if (nt == 0 || cw == NULL) {
        p->cached = v;
        return ERD_OK;
    }
    st = erd_cdt_vertex_star(cdt, v, p->star, p->star_cap, &count);
    if (st == ERD_E_BUFFER_TOO_SMALL) {
        uint32_t *ns = erdp_realloc_array(a, p->star, count, sizeof *ns);
        uint32_t *nf;
        if (ns == NULL)
            return ERD_E_NOMEM;
        p->star = ns;
        nf = erdp_realloc_array(a, p->fw, count, FW * sizeof *nf);
        if (nf == NULL)
            return ERD_E_NOMEM;
        p->fw = nf;
        p->star_cap = count;
        st = erd_cdt_vertex_star(cdt, v, p->star, p->star_cap, &count);
    }
    if (st != ERD_OK)
        return st;
    for (i = 0; i < count; i++) {
        uint32_t t = p->star[i] / 3, c = p->star[i] % 3;
        uint32_t cn = c == 2 ? 0 : c + 1, cp = c == 0 ? 2 : c - 1;
        const uint32_t *f = cw + 3 * (size_t)t;
        uint8_t cons = 0;
        if (t >= nt)
            return ERD_E_INTERNAL;
        st = erd_cdt_triangle(cdt, t, NULL, NULL, &cons);
        if (st != ERD_OK)
            return st;
        p->fw[FW * i] = f[c];
        p->fw[FW * i + 1] = f[cn];
        p->fw[FW * i + 2] = f[cp];
        /* Edge c runs v -> corner cn, edge cp runs corner cp -> v. */
        p->fw[FW * i + 3] = ((cons >> c) & 1u) | (((cons >> cp) & 1u) << 1);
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
