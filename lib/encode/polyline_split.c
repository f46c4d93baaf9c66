/* Constrained edges -> polylines (encoder side; see chains.h). */
#include <stdlib.h>
#include <string.h>

#include "encode/polyline_split.h"
#include "codec/contexts.h"
#include "util/util.h"

typedef struct graph {
    uint32_t *off;  /* V + 1 */
    uint32_t *nbr;  /* 2E: neighbour vertex */
    uint32_t *eid;  /* 2E: edge id */
    uint8_t *used;  /* E */
} graph;

static uint32_t deg(const graph *g, uint32_t v)
{
    return g->off[v + 1] - g->off[v];
}

/* Find an unused edge at v, the first in neighbour-rank order; ERD_NONE if
 * none. */
static uint32_t unused_edge(const graph *g, uint32_t v, uint32_t *slot)
{
    uint32_t i;
    for (i = g->off[v]; i < g->off[v + 1]; i++)
        if (!g->used[g->eid[i]]) {
            *slot = i;
            return g->eid[i];
        }
    return ERD_NONE;
}

typedef struct chain_rec {
    uint32_t start_rank, index, off, len;
    uint8_t closed;
} chain_rec;

static int cmp_chain(const void *pa, const void *pb)
{
    const chain_rec *a = pa, *b = pb;
    if (a->start_rank != b->start_rank)
        return a->start_rank < b->start_rank ? -1 : 1;
    return a->index < b->index ? -1 : (a->index > b->index);
}

static erd_status build_graph(const erd_mesh *mesh, const uint32_t *rank,
                              const erd_allocator *a, graph *g, uint32_t *pairs,
                              uint32_t ne)
{
    uint32_t nv = erd_mesh_vertex_count(mesh), i, *fill;
    g->off = erdp_calloc(a, (size_t)nv + 1, sizeof *g->off);
    g->nbr = erdp_malloc_array(a, (size_t)2 * ne + 1, sizeof *g->nbr);
    g->eid = erdp_malloc_array(a, (size_t)2 * ne + 1, sizeof *g->eid);
    g->used = erdp_calloc(a, (size_t)ne + 1, 1);
    fill = erdp_calloc(a, (size_t)nv + 1, sizeof *fill);
    if (!g->off || !g->nbr || !g->eid || !g->used || !fill) {
        erdp_free(a, fill);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < 2 * ne; i++)
        g->off[pairs[i] + 1]++;
    for (i = 0; i < nv; i++)
        g->off[i + 1] += g->off[i];
    for (i = 0; i < ne; i++) {
        uint32_t u = pairs[2 * i], v = pairs[2 * i + 1];
        uint32_t su = g->off[u] + fill[u]++, sv = g->off[v] + fill[v]++;
        g->nbr[su] = v;
        g->eid[su] = i;
        g->nbr[sv] = u;
        g->eid[sv] = i;
    }
    erdp_free(a, fill);
    /* Neighbours by raster rank (insertion sort: degrees are tiny). */
    for (i = 0; i < nv; i++) {
        uint32_t j, k;
        for (j = g->off[i] + 1; j < g->off[i + 1]; j++)
            for (k = j; k > g->off[i] && rank[g->nbr[k - 1]] > rank[g->nbr[k]]; k--) {
                uint32_t tn = g->nbr[k], te = g->eid[k];
                g->nbr[k] = g->nbr[k - 1];
                g->eid[k] = g->eid[k - 1];
                g->nbr[k - 1] = tn;
                g->eid[k - 1] = te;
            }
    }
    return ERD_OK;
}

static void free_graph(graph *g, const erd_allocator *a)
{
    erdp_free(a, g->off);
    erdp_free(a, g->nbr);
    erdp_free(a, g->eid);
    erdp_free(a, g->used);
}

/* Turn from displacement (pdx, pdy) into the edge to vertex b, as the
 * coder sees it: |ring offset| / (8L), returned as the fraction num / den. */
static void turn(const erd_mesh *mesh, int32_t pdx, int32_t pdy, uint32_t a, uint32_t b,
                 uint32_t *num, uint32_t *den)
{
    int32_t ax, ay, bx, by, dx, dy;
    uint32_t len, adx, ady;
    int32_t off;
    erd_mesh_vertex(mesh, a, &ax, &ay);
    erd_mesh_vertex(mesh, b, &bx, &by);
    dx = bx - ax;
    dy = by - ay;
    adx = (uint32_t)(dx < 0 ? -dx : dx);
    ady = (uint32_t)(dy < 0 ? -dy : dy);
    len = adx > ady ? adx : ady;
    off = erdp_ring_offset(erdp_ring_index(dx, dy, len), erdp_ring_predict(pdx, pdy, len),
                           8 * len);
    *num = (uint32_t)(off < 0 ? -off : off);
    *den = len;
}

/* At a junction v reached by the displacement (pdx, pdy): the unused edge
 * that turns least (first in neighbour-rank order on ties), ERD_NONE if all
 * are used. Continuing through the junction saves a chain start. */
static uint32_t straightest_edge(const graph *g, const erd_mesh *mesh, uint32_t v, int32_t pdx,
                                 int32_t pdy, uint32_t *slot)
{
    uint32_t i, best = ERD_NONE, bn = 0, bd = 1;
    for (i = g->off[v]; i < g->off[v + 1]; i++) {
        uint32_t n, d;
        if (g->used[g->eid[i]])
            continue;
        turn(mesh, pdx, pdy, v, g->nbr[i], &n, &d);
        if (best == ERD_NONE || (uint64_t)n * bd < (uint64_t)bn * d) {
            best = g->eid[i];
            *slot = i;
            bn = n;
            bd = d;
        }
    }
    return best;
}

/* Other edge slot of a degree-2 vertex v, given edge e. */
static uint32_t other_slot(const graph *g, uint32_t v, uint32_t e)
{
    return g->eid[g->off[v]] == e ? g->off[v] + 1 : g->off[v];
}

erd_status erdp_codec_chains_build(const erd_mesh *mesh, const uint32_t *rank,
                             const uint32_t *order, const erd_allocator *a,
                             erdp_codec_chains *out)
{
    const erd_cdt *cdt = erd_mesh_cdt(mesh);
    uint32_t nv = erd_mesh_vertex_count(mesh), ne = 0, i, nchains = 0, nverts = 0;
    uint32_t *pairs = NULL, *verts = NULL;
    chain_rec *recs = NULL;
    graph g;
    erd_status st;
    int pass;

    memset(out, 0, sizeof *out);
    memset(&g, 0, sizeof g);
    ne = erd_mesh_constrained_edge_count(mesh);
    pairs = erdp_malloc_array(a, (size_t)2 * ne + 2, sizeof *pairs);
    if (pairs == NULL)
        return ERD_E_NOMEM;
    if (ne > 0) {
        uint32_t got = 0;
        st = erd_cdt_constrained_edges(cdt, pairs, ne, &got);
        if (st != ERD_OK || got != ne) {
            erdp_free(a, pairs);
            return st != ERD_OK ? st : ERD_E_INTERNAL;
        }
    }
    st = build_graph(mesh, rank, a, &g, pairs, ne);
    /* At most one chain per edge; a chain of m edges lists m + 1 vertices. */
    recs = erdp_malloc_array(a, (size_t)ne + 1, sizeof *recs);
    verts = erdp_malloc_array(a, (size_t)2 * ne + 1, sizeof *verts);
    if (st == ERD_OK && (recs == NULL || verts == NULL))
        st = ERD_E_NOMEM;
    /* Pass 0: open chains from every vertex of degree != 2; pass 1: loops. */
    for (pass = 0; pass < 2 && st == ERD_OK; pass++) {
        for (i = 0; i < nv && st == ERD_OK; i++) {
            uint32_t s = order[i], slot, e;
            uint32_t d = deg(&g, s);
            if (d == 0 || (pass == 0) != (d != 2))
                continue;
            while ((e = unused_edge(&g, s, &slot)) != ERD_NONE) {
                chain_rec *r = &recs[nchains];
                uint32_t steps = 0;
                r->start_rank = rank[s];
                r->index = nchains;
                r->off = nverts;
                r->closed = 0;
                verts[nverts++] = s;
                for (;;) {
                    uint32_t nxt = g.nbr[slot], cur = verts[nverts - 1];
                    g.used[e] = 1;
                    if (++steps > ne) {
                        st = ERD_E_INTERNAL;
                        break;
                    }
                    if (pass == 1 && nxt == s) {
                        r->closed = 1;
                        break;
                    }
                    verts[nverts++] = nxt;
                    if (deg(&g, nxt) != 2) {
                        int32_t ax, ay, bx, by;
                        erd_mesh_vertex(mesh, cur, &ax, &ay);
                        erd_mesh_vertex(mesh, nxt, &bx, &by);
                        e = straightest_edge(&g, mesh, nxt, bx - ax, by - ay, &slot);
                        if (e == ERD_NONE)
                            break;
                        continue;
                    }
                    slot = other_slot(&g, nxt, e);
                    e = g.eid[slot];
                    if (g.used[e])
                        break;
                }
                r->len = nverts - r->off;
                nchains++;
                if (pass == 1)
                    break; /* a degree-2 vertex lies on one loop */
            }
        }
    }
    if (st == ERD_OK) {
        uint32_t *sorted = erdp_malloc_array(a, (size_t)nverts + 1, sizeof *sorted);
        out->offset = erdp_malloc_array(a, (size_t)nchains + 1, sizeof *out->offset);
        out->closed = erdp_malloc_array(a, (size_t)nchains + 1, 1);
        if (sorted == NULL || out->offset == NULL || out->closed == NULL) {
            erdp_free(a, sorted);
            st = ERD_E_NOMEM;
        } else {
            uint32_t pos = 0;
            qsort(recs, nchains, sizeof *recs, cmp_chain);
            for (i = 0; i < nchains; i++) {
                out->offset[i] = pos;
                out->closed[i] = recs[i].closed;
                memcpy(sorted + pos, verts + recs[i].off, recs[i].len * sizeof *sorted);
                pos += recs[i].len;
            }
            out->offset[nchains] = pos;
            out->verts = sorted;
            out->n = nchains;
            out->nverts = pos;
        }
    }
    free_graph(&g, a);
    erdp_free(a, pairs);
    erdp_free(a, recs);
    erdp_free(a, verts);
    if (st != ERD_OK)
        erdp_codec_chains_free(out, a);
    return st;
}

void erdp_codec_chains_free(erdp_codec_chains *c, const erd_allocator *a)
{
    erdp_free(a, c->offset);
    erdp_free(a, c->verts);
    erdp_free(a, c->closed);
    memset(c, 0, sizeof *c);
}
