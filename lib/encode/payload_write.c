/* Payload encoder: the syntax of formats/erd.md, "Payload", written out. */
#include <stdlib.h>
#include <string.h>

#include "codec/container.h"
#include "codec/contexts.h"
#include "codec/grid_dither.h"
#include "codec/value_predict.h"
#include "encode/payload_write.h"
#include "encode/polyline_split.h"
#include "encode/range_encoder.h"
#include "model/mesh_impl.h"
#include "util/util.h"

typedef struct rank_id {
    uint32_t rank, id;
} rank_id;

static int cmp_rank(const void *pa, const void *pb)
{
    const rank_id *a = pa, *b = pb;
    if (a->rank != b->rank)
        return a->rank < b->rank ? -1 : 1;
    return a->id < b->id ? -1 : (a->id > b->id);
}

typedef struct enc_ctx {
    const erd_mesh *mesh;
    erd_allocator a;
    uint32_t w, h, bits, nv, channels;
    uint32_t step[ERDP_MAX_CHANNELS]; /* per channel (its group's step) */
    uint32_t *rank, *order;
    int32_t *xy;
    uint8_t *map;       /* ERDP_SITE_* bits, plus TARGET for free vertices */
    uint32_t *colsum;
    uint32_t *segs;     /* coded segments as rank pairs */
    size_t nsegs;
    erdp_codec_chains chains;
    erdp_models m;
    erdp_rc_enc rc;
} enc_ctx;

#define SITE_TARGET 4u

static void put_polylines(enc_ctx *c)
{
    const erdp_codec_chains *ch = &c->chains;
    uint32_t i, prev_start = 0;
    erdp_put_eg(&c->rc, &c->m.polylines, ch->n);
    for (i = 0; i < ch->n; i++) {
        const uint32_t *v = ch->verts + ch->offset[i];
        uint32_t m = ch->offset[i + 1] - ch->offset[i], j;
        int closed = ch->closed[i];
        int32_t pdx = 0, pdy = 0;
        erdp_put_eg(&c->rc, &c->m.start, c->rank[v[0]] - prev_start);
        prev_start = c->rank[v[0]];
        erdp_rc_put(&c->rc, &c->m.closed, closed);
        erdp_put_eg(&c->rc, &c->m.segments, (m - 1) - (closed ? 2u : 1u));
        for (j = 1; j < m; j++) {
            int32_t dx = c->xy[2 * v[j]] - c->xy[2 * v[j - 1]];
            int32_t dy = c->xy[2 * v[j] + 1] - c->xy[2 * v[j - 1] + 1];
            uint32_t adx = (uint32_t)abs(dx), ady = (uint32_t)abs(dy);
            uint32_t len = adx > ady ? adx : ady;
            uint32_t r = erdp_ring_index(dx, dy, len);
            uint32_t pred = erdp_ring_predict(pdx, pdy, len);
            erdp_put_eg(&c->rc, &c->m.length, len - 1);
            erdp_put_signed(&c->rc, &c->m.ring[j == 1][erdp_ring_class(len)],
                            erdp_ring_offset(r, pred, 8 * len));
            c->segs[2 * c->nsegs] = c->rank[v[j - 1]];
            c->segs[2 * c->nsegs + 1] = c->rank[v[j]];
            c->nsegs++;
            pdx = dx;
            pdy = dy;
        }
        if (closed) {
            c->segs[2 * c->nsegs] = c->rank[v[m - 1]];
            c->segs[2 * c->nsegs + 1] = c->rank[v[0]];
            c->nsegs++;
        }
    }
}

/* Points mode 1: the grid, its dither, then the sites where the mesh
 * differs from the dither (removed predictions, added vertices). */
static erd_status put_grid(enc_ctx *c, const erdp_grid *g)
{
    uint32_t cx, cy, npred = 0, nrem = 0, k, prev;
    size_t npix = (size_t)c->w * c->h, i;
    erd_status st;
    erdp_put_bits(&c->rc, 1, 1);
    erdp_put_eg(&c->rc, &c->m.grid_size,
                g->log2b - ERDP_GRID_MIN_LOG2 + (g->leak ? ERDP_GRID_SIZE_LEAK : 0u));
    erdp_put_eg(&c->rc, &c->m.threshold, g->threshold - 1);
    for (cy = 0; cy < g->gh; cy++)
        for (cx = 0; cx < g->gw; cx++) {
            int cls;
            uint32_t pred = erdp_level_predict(g->level, g->gw, cx, cy, &cls);
            erdp_put_signed(&c->rc, &c->m.level[cls],
                            (int32_t)g->level[(size_t)cy * g->gw + cx] - (int32_t)pred);
        }
    st = erdp_grid_dither(g, c->w, c->h, c->map, ERDP_SITE_OCC, ERDP_SITE_PRED, &c->a, &npred);
    if (st != ERD_OK)
        return st;
    for (i = 0; i < npix; i++)
        nrem += (c->map[i] & ERDP_SITE_PRED) && !(c->map[i] & SITE_TARGET);
    erdp_put_eg(&c->rc, &c->m.fix_count, nrem);
    for (i = 0, k = 0, prev = 0; i < npix; i++)
        if (c->map[i] & ERDP_SITE_PRED) {
            if (!(c->map[i] & SITE_TARGET)) {
                erdp_put_eg(&c->rc, &c->m.fix_gap, k - prev);
                prev = k + 1;
            }
            k++;
        }
    /* additions (their count is implied by the vertex count) */
    for (i = 0, prev = 0; i < npix; i++)
        if ((c->map[i] & SITE_TARGET) && !(c->map[i] & (ERDP_SITE_PRED | ERDP_SITE_OCC))) {
            erdp_put_eg(&c->rc, &c->m.fix_gap, (uint32_t)i - prev);
            prev = (uint32_t)i + 1;
        }
    for (i = 0; i < npix; i++)
        if (c->map[i] & SITE_TARGET)
            c->map[i] |= ERDP_SITE_OCC;
    return ERD_OK;
}

static void put_occupancy(enc_ctx *c, uint32_t remaining)
{
    erdp_occ_scan s;
    uint32_t x, y;
    erdp_put_bits(&c->rc, 0, 1);
    erdp_occ_begin(&s, c->map, c->w, c->h, c->colsum);
    for (y = 0; y < c->h && remaining > 0; y++) {
        uint8_t *row = c->map + (size_t)y * c->w;
        erdp_occ_row(&s, y);
        for (x = 0; x < c->w && remaining > 0; x++) {
            if (!(row[x] & ERDP_SITE_OCC)) {
                int bit = (row[x] & SITE_TARGET) != 0;
                erdp_rc_put(&c->rc, &c->m.occ[erdp_occ_context(&s)], bit);
                if (bit) {
                    row[x] |= ERDP_SITE_OCC;
                    remaining--;
                }
            }
            erdp_occ_next(&s);
        }
    }
}

/* One channel's values (formats/erd.md 5.4): the predictor restarts, with
 * the channel's own step; channel 0 leaves in xcls the class of each
 * wedge's residual, which picks the models of that wedge in the later
 * channels (an edge or texture the luma predictor missed is usually there
 * in chroma and alpha too). */
/* Channel ch's values; channel 0 records the plan the others read. */
static erd_status put_channel(enc_ctx *c, uint32_t ch, uint8_t *xcls, erdp_pred_plan *plan)
{
    const uint16_t *z = erd_mesh_channel_values(c->mesh, ch);
    uint32_t step = c->step[ch], qmax = erdp_qmax(c->bits, step), i;
    erdp_pred p;
    erd_status st;
    if (z == NULL)
        return ERD_E_INTERNAL;
    st = erdp_pred_init(&p, c->mesh, (qmax + 1) / 2, &c->a);
    if (st != ERD_OK)
        return st;
    if (ch == 0)
        p.plan = plan;
    for (i = 0; i < c->nv && st == ERD_OK; i++) {
        uint32_t v = c->order[i], first, count, k;
        st = erd_mesh_vertex_wedges(c->mesh, v, &first, &count);
        for (k = 0; k < count && st == ERD_OK; k++) {
            uint32_t pred, q = (z[first + k] + step / 2) / step;
            int32_t r;
            int cls;
            if (q > qmax)
                q = qmax;
            if (ch > 0 && plan != NULL)
                erdp_pred_wedge_planned(&p, plan, first, k, &pred, &cls);
            else if ((st = erdp_pred_wedge(&p, &c->a, v, first, k, &pred, &cls)) != ERD_OK)
                break;
            r = (int32_t)q - (int32_t)pred;
            if (ch == 0)
                erdp_put_signed(&c->rc, &c->m.value[cls], r);
            else
                erdp_put_signed(&c->rc, &c->m.cvalue[ch - 1][xcls[first + k]][cls], r);
            if (ch == 0)
                xcls[first + k] = erdp_cross_class(r);
            erdp_pred_store(&p, first + k, q, r);
        }
    }
    erdp_pred_free(&p, &c->a);
    return st;
}

static erd_status put_values(enc_ctx *c)
{
    uint32_t nw = erd_mesh_wedge_count(c->mesh), ch;
    erd_status st = ERD_OK;
    uint8_t *xcls = erdp_malloc_array(&c->a, (size_t)nw + 1, 1);
    if (xcls == NULL)
        return ERD_E_NOMEM;
    {
        erdp_pred_plan plan;
        int planned = c->channels > 1;
        if (planned && erdp_pred_plan_init(&plan, c->mesh, &c->a) != ERD_OK) {
            erdp_free(&c->a, xcls);
            return ERD_E_NOMEM;
        }
        for (ch = 0; ch < c->channels && st == ERD_OK; ch++)
            st = put_channel(c, ch, xcls, planned ? &plan : NULL);
        if (planned)
            erdp_pred_plan_free(&plan, &c->a);
    }
    erdp_free(&c->a, xcls);
    return st;
}

static erd_status prepare(enc_ctx *c)
{
    uint32_t i, corners[4], nc, ne;
    rank_id *ri;
    size_t npix = (size_t)c->w * c->h;
    c->rank = erdp_malloc_array(&c->a, c->nv, sizeof *c->rank);
    c->order = erdp_malloc_array(&c->a, c->nv, sizeof *c->order);
    c->xy = erdp_malloc_array(&c->a, c->nv, 2 * sizeof *c->xy);
    c->map = erdp_calloc(&c->a, npix, 1);
    c->colsum = erdp_malloc_array(&c->a, c->w, ERDP_OCC_WORK * sizeof *c->colsum);
    ne = erd_mesh_constrained_edge_count(c->mesh);
    c->segs = erdp_malloc_array(&c->a, (size_t)ne + 1, 2 * sizeof *c->segs);
    ri = erdp_malloc_array(&c->a, c->nv, sizeof *ri);
    if (!c->rank || !c->order || !c->xy || !c->map || !c->colsum || !c->segs || !ri) {
        erdp_free(&c->a, ri);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < c->nv; i++) {
        int32_t x, y;
        if (erd_mesh_vertex(c->mesh, i, &x, &y) != ERD_OK) {
            erdp_free(&c->a, ri);
            return ERD_E_INTERNAL;
        }
        c->xy[2 * i] = x;
        c->xy[2 * i + 1] = y;
        c->rank[i] = (uint32_t)y * c->w + (uint32_t)x;
        ri[i].rank = c->rank[i];
        ri[i].id = i;
        c->map[c->rank[i]] |= SITE_TARGET;
    }
    qsort(ri, c->nv, sizeof *ri, cmp_rank);
    for (i = 0; i < c->nv; i++)
        c->order[i] = ri[i].id;
    erdp_free(&c->a, ri);
    nc = erdp_corners(c->w, c->h, corners);
    for (i = 0; i < nc; i++) {
        if (!(c->map[corners[i]] & SITE_TARGET))
            return ERD_E_INTERNAL; /* the mesh always holds its corners */
        c->map[corners[i]] |= ERDP_SITE_OCC;
    }
    return ERD_OK;
}

static void release(enc_ctx *c)
{
    erdp_free(&c->a, c->rank);
    erdp_free(&c->a, c->order);
    erdp_free(&c->a, c->xy);
    erdp_free(&c->a, c->map);
    erdp_free(&c->a, c->colsum);
    erdp_free(&c->a, c->segs);
    erdp_codec_chains_free(&c->chains, &c->a);
}

/* One payload with the points in `mode` (0: occupancy map, 1: the mesh's
 * grid), appended to out. */
static erd_status write_mode(const erd_mesh *mesh, const uint32_t steps[3], int mode,
                             erd_buffer *out, erd_error *err)
{
    enc_ctx c;
    uint32_t corners[4], nc, placed, i, g;
    size_t old_size = out->size;
    erd_status st;

    memset(&c, 0, sizeof c);
    c.mesh = mesh;
    c.a = out->alloc;
    c.w = erd_mesh_width(mesh);
    c.h = erd_mesh_height(mesh);
    c.bits = erd_mesh_bits(mesh);
    c.nv = erd_mesh_vertex_count(mesh);
    c.channels = erd_mesh_channels(mesh);
    if (c.w == 0 || c.h == 0 || c.bits == 0 || c.bits > 16 || c.channels < 1 ||
        c.channels > ERDP_MAX_CHANNELS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad mesh");
    for (g = 0; g < 3; g++)
        if (steps[g] == 0 || steps[g] > (1u << c.bits))
            return erdp_fail(err, ERD_E_INVALID_ARG, "bad value step");
    for (i = 0; i < c.channels; i++)
        c.step[i] = steps[erdp_channel_group(c.channels, i)];
    nc = erdp_corners(c.w, c.h, corners);
    st = prepare(&c);
    if (st == ERD_OK)
        st = erdp_codec_chains_build(mesh, c.rank, c.order, &c.a, &c.chains);
    if (st != ERD_OK) {
        release(&c);
        return erdp_fail(err, st, "cannot prepare the mesh for encoding");
    }
    erdp_models_init(&c.m);
    erdp_rc_enc_init(&c.rc, out);
    /* params */
    erdp_put_eg(&c.rc, &c.m.vertices, c.nv - nc);
    erdp_put_eg(&c.rc, &c.m.step, steps[0] - 1);
    if (c.channels >= 3)
        erdp_put_eg(&c.rc, &c.m.step, steps[1] - 1);
    if (c.channels == 2 || c.channels == 4)
        erdp_put_eg(&c.rc, &c.m.step, steps[2] - 1);
    put_polylines(&c);
    /* Polyline vertices are known sites; then the near-polyline marks. */
    placed = nc;
    for (i = 0; i < c.chains.nverts; i++) {
        uint8_t *site = &c.map[c.rank[c.chains.verts[i]]];
        if (!(*site & ERDP_SITE_OCC)) {
            *site |= ERDP_SITE_OCC;
            placed++;
        }
    }
    erdp_mark_near_all(c.map, c.w, c.h, c.segs, c.nsegs);
    st = ERD_OK;
    if (mode == 1)
        st = put_grid(&c, erdp_mesh_grid(mesh));
    else
        put_occupancy(&c, c.nv - placed);
    if (st == ERD_OK)
        st = put_values(&c);
    if (st == ERD_OK)
        st = erdp_rc_enc_finish(&c.rc);
    release(&c);
    if (st != ERD_OK) {
        out->size = old_size;
        return erdp_fail(err, st, "encoding failed");
    }
    return ERD_OK;
}

erd_status erdp_payload_write(const erd_mesh *mesh, const uint32_t steps[3], erd_buffer *out,
                              uint32_t *flags, erd_error *err)
{
    size_t base = out->size, n0;
    erd_status st = write_mode(mesh, steps, 0, out, err);
    const erdp_grid *g = erdp_mesh_grid(mesh);
    if (flags != NULL)
        *flags = 0;
    if (st != ERD_OK || !erdp_grid_fits(g, erd_mesh_width(mesh), erd_mesh_height(mesh)))
        return st;
    /* Both ways; keep the shorter (the grid's corrections can outgrow the map). */
    n0 = out->size - base;
    st = write_mode(mesh, steps, 1, out, err);
    if (st != ERD_OK) {
        out->size = base + n0;
        return st;
    }
    if (out->size - base - n0 < n0) {
        memmove(out->data + base, out->data + base + n0, out->size - base - n0);
        out->size -= n0;
        if (flags != NULL && g->leak)
            *flags = ERDP_FLAG_GRID_LEAK;
    } else {
        out->size = base + n0;
    }
    return ERD_OK;
}
