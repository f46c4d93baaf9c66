/* The golden vectors (see vectors.h). v1 .. v8 are random meshes
 * (meshgen.h recipes); v9 .. v15 are small hand-built meshes, one for each
 * decoding path no earlier vector takes, each with a check that it still
 * takes it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "encode/polyline_split.h"
#include "codec/crc32.h"
#include "codec/contexts.h"
#include "codec/value_predict.h"
#include "encode/range_encoder.h"
#include "meshgen.h"
#include "model/mesh_impl.h"
#include "testutil.h"
#include "util/util.h"
#include "vectors.h"

/* ------------------------------------------------- v1 .. v8: recipes */

static const tu_mesh_recipe recipes[] = {
    {101, 1, 1, 8, 0, 0, 0, 0, 0},
    {102, 9, 1, 8, 3, 0, 1, 0, 0},
    {103, 16, 16, 8, 20, 1, 0, 0, 0},
    {104, 64, 48, 12, 120, 4, 1, 0, 0},
    {105, 40, 30, 8, 60, 3, 0, 0, 0},
    {106, 33, 20, 1, 40, 2, 0, 0, 0},
    {107, 48, 40, 8, 60, 2, 1, 3, 0},
    {108, 70, 21, 10, 150, 1, 0, 3, 0},
};
static const uint32_t recipe_steps[] = {1, 1, 1, 1, 4, 1, 3, 1};
#define NRECIPES (sizeof recipes / sizeof recipes[0])

/* v16..: recipes of format 1.1 (after the hand-built v9..v15). v16: the
 * leaking grid dither (header flag GRID_LEAK, version 1.1), with points on
 * the last row and a last row that would otherwise collect the leftover. */
static const tu_mesh_recipe late_recipes[] = {
    {116, 52, 37, 8, 90, 2, 1, 3, 1},
};
static const uint32_t late_steps[] = {2};
#define NLATE (sizeof late_recipes / sizeof late_recipes[0])

/* v17..: format 1.2, channels. Each a random mesh (channel 0 as its
 * recipe says) given further channels by tu_colour_channels, encoded with
 * its steps (grey or luma, chroma, alpha). */
typedef struct colour_vector {
    const char *name;
    tu_mesh_recipe recipe;
    uint32_t channels;
    uint32_t steps[3];
} colour_vector;

static const colour_vector colours[] = {
    /* RGB: chroma step 3 above the luma step 2; constraints, points in mode 1 */
    {"v17-48x36-8bit-rgb-q-grid.erd", {117, 48, 36, 8, 70, 2, 1, 3, 1}, 3, {2, 6, 1}},
    /* RGBA at 12 bits: every step different */
    {"v18-40x30-12bit-rgba-q.erd", {118, 40, 30, 12, 60, 2, 1, 0, 0}, 4, {16, 64, 256}},
    /* grey+alpha, exact values */
    {"v19-30x24-8bit-grey-alpha.erd", {119, 30, 24, 8, 40, 1, 0, 0, 0}, 2, {1, 1, 1}},
};
#define NCOLOURS (sizeof colours / sizeof colours[0])

static void colour_make(const colour_vector *cv, erd_buffer *file)
{
    erd_mesh *m = NULL;
    erd_encode_options o;
    erd_error e;
    erd_status st;
    ck_assert_status(tu_random_mesh(&cv->recipe, &m), ERD_OK);
    if (cv->steps[0] > 1) { /* channel 0 on its grid, as a fit on it leaves it */
        uint32_t k = erd_mesh_wedge_count(m), j, s = cv->steps[0];
        uint32_t maxv = (1u << cv->recipe.bits) - 1u, qmax = (maxv + s / 2) / s;
        uint16_t *z = malloc((size_t)k * sizeof *z + 2);
        ck_assert_ptr_nonnull(z);
        for (j = 0; j < k; j++) {
            uint32_t q = (erd_mesh_wedge_values(m)[j] + s / 2) / s;
            q = q > qmax ? qmax : q;
            z[j] = (uint16_t)(q * s > maxv ? maxv : q * s);
        }
        ck_assert_status(erd_mesh_set_wedge_values(m, z, k), ERD_OK);
        free(z);
    }
    ck_assert_status(tu_colour_channels(m, cv->channels, cv->recipe.seed, cv->steps), ERD_OK);
    erd_encode_options_init(&o);
    o.value_step = cv->steps[0];
    o.chroma_value_step = cv->steps[1];
    o.alpha_value_step = cv->steps[2];
    ck_assert_status(erd_buffer_init(file, NULL), ERD_OK);
    st = erd_encode(m, &o, file, &e);
    ck_assert_msg(st == ERD_OK, "%s: %s: %s", cv->name, erd_status_name(st), e.message);
    erd_mesh_destroy(m);
}

/* ------------------------------------------- v9 .. v15: hand-built */

typedef struct hand_vector {
    const char *name;
    uint32_t w, h, bits, step;
    uint32_t npts;
    const int32_t *xy;
    /* Constrained segments as point-index pairs (erd_mesh_create). */
    uint32_t nseg;
    const uint32_t *seg;
    /* by_hand: the segments are coded as they are, one displacement each,
     * in this order, one chain per segment (liberd's encoder codes the
     * mesh's constrained edges instead, which never contain a vertex). */
    int by_hand;
    uint16_t (*value)(int32_t x, int32_t y, uint32_t k, uint32_t maxv);
    void (*check)(const struct hand_vector *hv, const erd_mesh *decoded);
} hand_vector;

/* A value per wedge that differs between the wedges of a vertex. */
static uint16_t value_mixed(int32_t x, int32_t y, uint32_t k, uint32_t maxv)
{
    return (uint16_t)(((uint32_t)(29 * x + 17 * y) + 83 * k + 11) % (maxv + 1));
}

/* A smooth ramp, the same for every wedge of a vertex (cheap to code). */
static uint16_t value_ramp(int32_t x, int32_t y, uint32_t k, uint32_t maxv)
{
    (void)k;
    return (uint16_t)((uint32_t)(40 + 9 * x + 6 * y) % (maxv + 1));
}

/* Only the two ends of the range, in 3 x 3 blocks, flipped per wedge. */
static uint16_t value_extremes(int32_t x, int32_t y, uint32_t k, uint32_t maxv)
{
    return (uint16_t)((((uint32_t)(x / 3 + y / 3) + k) & 1u) ? maxv : 0);
}

static erd_status hand_mesh(const hand_vector *hv, erd_mesh **out)
{
    erd_mesh *m = NULL;
    uint32_t nw, v, maxv = (1u << hv->bits) - 1u;
    uint16_t *z;
    erd_status st = tu_mesh_create(hv->w, hv->h, hv->bits, hv->npts, hv->xy, hv->nseg,
                                    hv->seg, NULL, &m, NULL);
    if (st != ERD_OK)
        return st;
    nw = erd_mesh_wedge_count(m);
    z = malloc((size_t)nw * sizeof *z + 2);
    ck_assert_ptr_nonnull(z);
    for (v = 0; v < erd_mesh_vertex_count(m); v++) {
        int32_t x, y;
        uint32_t first, count, k;
        erd_mesh_vertex(m, v, &x, &y);
        erd_mesh_vertex_wedges(m, v, &first, &count);
        for (k = 0; k < count; k++)
            z[first + k] = hv->value(x, y, k, maxv);
    }
    st = erd_mesh_set_wedge_values(m, z, nw);
    free(z);
    if (st != ERD_OK) {
        erd_mesh_destroy(m);
        return st;
    }
    *out = m;
    return ERD_OK;
}

/* Vertex ids of `m` in raster order, and every vertex's rank. */
static void raster_order(const erd_mesh *m, uint32_t **rank_out, uint32_t **order_out)
{
    uint32_t nv = erd_mesh_vertex_count(m), w = erd_mesh_width(m), v, i;
    uint32_t *rank = malloc((size_t)nv * sizeof *rank + 4);
    uint32_t *order = malloc((size_t)nv * sizeof *order + 4);
    ck_assert_ptr_nonnull(rank);
    ck_assert_ptr_nonnull(order);
    for (v = 0; v < nv; v++) {
        int32_t x, y;
        erd_mesh_vertex(m, v, &x, &y);
        rank[v] = (uint32_t)y * w + (uint32_t)x;
        order[v] = v;
    }
    for (i = 1; i < nv; i++) { /* insertion sort: the meshes are small */
        uint32_t t = order[i], j = i;
        for (; j > 0 && rank[order[j - 1]] > rank[t]; j--)
            order[j] = order[j - 1];
        order[j] = t;
    }
    *rank_out = rank;
    *order_out = order;
}

/* The values section as formats/erd.md 5.4 codes it, wedge by wedge in
 * coding order: prediction, class and residual (the encoder's loop). */
typedef struct value_trace {
    uint32_t n;
    uint32_t *pred;
    int *cls;
    int32_t *res;
} value_trace;

static void trace_values(const erd_mesh *m, uint32_t step, value_trace *t)
{
    uint32_t bits = erd_mesh_bits(m), qmax = erdp_qmax(bits, step), nw = erd_mesh_wedge_count(m);
    const uint16_t *z = erd_mesh_wedge_values(m);
    uint32_t *rank, *order, i;
    erd_allocator a;
    erdp_pred p;
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    raster_order(m, &rank, &order);
    t->n = 0;
    t->pred = malloc((size_t)nw * sizeof *t->pred + 4);
    t->cls = malloc((size_t)nw * sizeof *t->cls + 4);
    t->res = malloc((size_t)nw * sizeof *t->res + 4);
    ck_assert(t->pred != NULL && t->cls != NULL && t->res != NULL);
    ck_assert_status(erdp_pred_init(&p, m, (qmax + 1) / 2, &a), ERD_OK);
    for (i = 0; i < erd_mesh_vertex_count(m); i++) {
        uint32_t v = order[i], first, count, k;
        erd_mesh_vertex_wedges(m, v, &first, &count);
        for (k = 0; k < count; k++) {
            uint32_t q = (z[first + k] + step / 2) / step, pred;
            int cls;
            if (q > qmax)
                q = qmax;
            ck_assert_status(erdp_pred_wedge(&p, &a, v, first, k, &pred, &cls), ERD_OK);
            t->pred[t->n] = pred;
            t->cls[t->n] = cls;
            t->res[t->n] = (int32_t)q - (int32_t)pred;
            t->n++;
            erdp_pred_store(&p, first + k, q, (int32_t)q - (int32_t)pred);
        }
    }
    erdp_pred_free(&p, &a);
    free(rank);
    free(order);
}

static void trace_free(value_trace *t)
{
    free(t->pred);
    free(t->cls);
    free(t->res);
}

/* Header, payload and CRC (formats/erd.md 2) around `payload`. */
static void wrap_payload(uint32_t w, uint32_t h, uint32_t bits, const erd_buffer *payload,
                         erd_buffer *file)
{
    static const uint8_t sig[8] = {0x8A, 'E', 'R', 'D', 0x0D, 0x0A, 0x1A, 0x0A};
    uint8_t hdr[28] = {0}, tail[4];
    uint32_t n = (uint32_t)payload->size, crc;
    int i;
    memcpy(hdr, sig, 8);
    hdr[8] = 1;
    for (i = 0; i < 4; i++) {
        hdr[12 + i] = (uint8_t)(w >> (24 - 8 * i));
        hdr[16 + i] = (uint8_t)(h >> (24 - 8 * i));
        hdr[24 + i] = (uint8_t)(n >> (24 - 8 * i));
    }
    hdr[20] = 1;
    hdr[21] = (uint8_t)bits;
    ck_assert_status(erd_buffer_init(file, NULL), ERD_OK);
    ck_assert_status(erdp_buffer_append(file, hdr, 28), ERD_OK);
    ck_assert_status(erdp_buffer_append(file, payload->data, payload->size), ERD_OK);
    crc = erdp_crc32(0, file->data, file->size);
    for (i = 0; i < 4; i++)
        tail[i] = (uint8_t)(crc >> (24 - 8 * i));
    ck_assert_status(erdp_buffer_append(file, tail, 4), ERD_OK);
}

#define SITE_TARGET 4u /* a vertex of the mesh (the bit the decoder leaves free) */

/* The payload of formats/erd.md 5 for mesh `m` (built from hv's points and
 * segments) with every segment of hv coded as one displacement, one chain
 * each, in hv's order; points in mode 0. */
static void write_by_hand(const hand_vector *hv, const erd_mesh *m, erd_buffer *file)
{
    uint32_t w = hv->w, h = hv->h, nv = erd_mesh_vertex_count(m), corners[4], nc, i;
    uint32_t prev_start = 0, placed, remaining, *rank, *order, *segs, x, y;
    size_t npix = (size_t)w * h;
    uint8_t *map = calloc(npix, 1);
    uint32_t *colsum = malloc((size_t)w * ERDP_OCC_WORK * sizeof *colsum);
    erdp_models M;
    erdp_rc_enc rc;
    erdp_occ_scan s;
    erd_buffer payload;
    value_trace t;
    ck_assert(map != NULL && colsum != NULL);
    segs = malloc((size_t)2 * hv->nseg * sizeof *segs + 4);
    ck_assert_ptr_nonnull(segs);
    raster_order(m, &rank, &order);
    for (i = 0; i < nv; i++)
        map[rank[i]] |= SITE_TARGET;
    nc = erdp_corners(w, h, corners);
    for (i = 0; i < nc; i++)
        map[corners[i]] |= ERDP_SITE_OCC;
    ck_assert_status(erd_buffer_init(&payload, NULL), ERD_OK);
    erdp_models_init(&M);
    erdp_rc_enc_init(&rc, &payload);
    erdp_put_eg(&rc, &M.vertices, nv - nc);
    erdp_put_eg(&rc, &M.step, hv->step - 1);
    erdp_put_eg(&rc, &M.polylines, hv->nseg);
    for (i = 0; i < hv->nseg; i++) {
        const int32_t *a = hv->xy + 2 * hv->seg[2 * i], *b = hv->xy + 2 * hv->seg[2 * i + 1];
        int32_t dx = b[0] - a[0], dy = b[1] - a[1];
        uint32_t adx = (uint32_t)abs(dx), ady = (uint32_t)abs(dy), len = adx > ady ? adx : ady;
        uint32_t ra = (uint32_t)a[1] * w + (uint32_t)a[0], rb = (uint32_t)b[1] * w + (uint32_t)b[0];
        ck_assert_uint_ge(ra, prev_start);
        erdp_put_eg(&rc, &M.start, ra - prev_start);
        prev_start = ra;
        erdp_rc_put(&rc, &M.closed, 0);
        erdp_put_eg(&rc, &M.segments, 0); /* one displacement */
        erdp_put_eg(&rc, &M.length, len - 1);
        erdp_put_signed(&rc, &M.ring[1][erdp_ring_class(len)],
                        erdp_ring_offset(erdp_ring_index(dx, dy, len),
                                         erdp_ring_predict(0, 0, len), 8 * len));
        segs[2 * i] = ra;
        segs[2 * i + 1] = rb;
    }
    placed = nc;
    for (i = 0; i < 2 * hv->nseg; i++)
        if (!(map[segs[i]] & ERDP_SITE_OCC)) {
            map[segs[i]] |= ERDP_SITE_OCC;
            placed++;
        }
    erdp_mark_near_all(map, w, h, segs, hv->nseg);
    remaining = nv - placed;
    erdp_put_bits(&rc, 0, 1); /* points mode 0 */
    erdp_occ_begin(&s, map, w, h, colsum);
    for (y = 0; y < h && remaining > 0; y++) {
        uint8_t *row = map + (size_t)y * w;
        erdp_occ_row(&s, y);
        for (x = 0; x < w && remaining > 0; x++) {
            if (!(row[x] & ERDP_SITE_OCC)) {
                int bit = (row[x] & SITE_TARGET) != 0;
                erdp_rc_put(&rc, &M.occ[erdp_occ_context(&s)], bit);
                if (bit) {
                    row[x] |= ERDP_SITE_OCC;
                    remaining--;
                }
            }
            erdp_occ_next(&s);
        }
    }
    trace_values(m, hv->step, &t);
    for (i = 0; i < t.n; i++)
        erdp_put_signed(&rc, &M.value[t.cls[i]], t.res[i]);
    trace_free(&t);
    ck_assert_status(erdp_rc_enc_finish(&rc), ERD_OK);
    wrap_payload(w, h, hv->bits, &payload, file);
    erd_buffer_free(&payload);
    free(map);
    free(colsum);
    free(segs);
    free(rank);
    free(order);
}

/* ---------------------------------------------------- path checks */

static uint32_t find_vertex(const erd_mesh *m, int32_t x, int32_t y)
{
    return erd_cdt_find_vertex(erd_mesh_cdt(m), x, y);
}

/* v9: coded segments with a vertex strictly inside, which the decoder must
 * split (formats/erd.md 5.4, cdt.md "Constraints"). */
static void check_split(const hand_vector *hv, const erd_mesh *m)
{
    uint32_t i, split = 0, inner = 0;
    for (i = 0; i < hv->nseg; i++) {
        const int32_t *a = hv->xy + 2 * hv->seg[2 * i], *b = hv->xy + 2 * hv->seg[2 * i + 1];
        uint32_t v, here = 0;
        for (v = 0; v < erd_mesh_vertex_count(m); v++) {
            int32_t x, y;
            int64_t cross, dot;
            erd_mesh_vertex(m, v, &x, &y);
            cross = (int64_t)(b[0] - a[0]) * (y - a[1]) - (int64_t)(b[1] - a[1]) * (x - a[0]);
            dot = (int64_t)(x - a[0]) * (b[0] - a[0]) + (int64_t)(y - a[1]) * (b[1] - a[1]);
            if (cross == 0 && dot > 0 &&
                dot < (int64_t)(b[0] - a[0]) * (b[0] - a[0]) + (int64_t)(b[1] - a[1]) * (b[1] - a[1]))
                here++;
        }
        split += here > 0;
        inner += here;
    }
    ck_assert_msg(split >= 2 && inner >= 3,
                  "%s: %u coded segments hold %u vertices; want >= 2 and >= 3", hv->name,
                  split, inner);
    /* the decoded mesh has more constrained edges than the file has segments */
    ck_assert_uint_gt(erd_mesh_constrained_edge_count(m), hv->nseg);
}

/* v10: constrained edges on the image border, and the predictor weighs them
 * as constrained: without those constraints (same triangles and wedges)
 * some prediction changes. */
static void check_border(const hand_vector *hv, const erd_mesh *m)
{
    const erd_cdt *c = erd_mesh_cdt(m);
    uint32_t ne = erd_mesh_constrained_edge_count(m), got = 0, i, nb = 0, keep = 0, differ = 0;
    uint32_t *pairs = malloc((size_t)2 * ne * sizeof *pairs + 4);
    uint32_t *seg = malloc((size_t)2 * hv->nseg * sizeof *seg + 4);
    erd_mesh *plain = NULL;
    value_trace ta, tb;
    ck_assert(pairs != NULL && seg != NULL);
    ck_assert_status(erd_cdt_constrained_edges(c, pairs, ne, &got), ERD_OK);
    for (i = 0; i < got; i++) {
        int32_t ax, ay, bx, by;
        erd_mesh_vertex(m, pairs[2 * i], &ax, &ay);
        erd_mesh_vertex(m, pairs[2 * i + 1], &bx, &by);
        nb += (ax == bx && (ax == 0 || ax == (int32_t)hv->w - 1)) ||
              (ay == by && (ay == 0 || ay == (int32_t)hv->h - 1));
    }
    ck_assert_msg(nb >= 3, "%s: %u constrained border edges, want >= 3", hv->name, nb);
    for (i = 0; i < hv->nseg; i++) {
        const int32_t *a = hv->xy + 2 * hv->seg[2 * i], *b = hv->xy + 2 * hv->seg[2 * i + 1];
        int border = (a[0] == b[0] && (a[0] == 0 || a[0] == (int32_t)hv->w - 1)) ||
                     (a[1] == b[1] && (a[1] == 0 || a[1] == (int32_t)hv->h - 1));
        if (!border) {
            seg[2 * keep] = hv->seg[2 * i];
            seg[2 * keep + 1] = hv->seg[2 * i + 1];
            keep++;
        }
    }
    ck_assert_status(tu_mesh_create(hv->w, hv->h, hv->bits, hv->npts, hv->xy, keep, seg, NULL,
                                     &plain, NULL),
                     ERD_OK);
    ck_assert_uint_eq(erd_mesh_wedge_count(plain), erd_mesh_wedge_count(m));
    ck_assert_status(erd_mesh_set_wedge_values(plain, erd_mesh_wedge_values(m),
                                               erd_mesh_wedge_count(m)),
                     ERD_OK);
    trace_values(m, hv->step, &ta);
    trace_values(plain, hv->step, &tb);
    ck_assert_uint_eq(ta.n, tb.n);
    for (i = 0; i < ta.n; i++)
        differ += ta.pred[i] != tb.pred[i];
    ck_assert_msg(differ > 0, "%s: no prediction depends on the border constraints", hv->name);
    trace_free(&ta);
    trace_free(&tb);
    erd_mesh_destroy(plain);
    free(pairs);
    free(seg);
}

static uint32_t near_class(uint8_t site)
{
    return (site & ERDP_SITE_NEAR1) ? 2 : (site & ERDP_SITE_NEAR) ? 1 : 0;
}

/* v11: the near-mark budget (formats/erd.md 5.2) runs out, and that changes
 * the context of a site whose occupancy is coded. The segments are taken as
 * liberd's encoder orders them. */
static void check_budget(const hand_vector *hv, const erd_mesh *m)
{
    uint32_t w = hv->w, h = hv->h, nv = erd_mesh_vertex_count(m), *rank, *order, i, nseg = 0;
    uint32_t corners[4], nc, last = 0, differ = 0;
    size_t npix = (size_t)w * h;
    uint64_t cost = 0, budget = UINT64_MAX;
    uint8_t *map = calloc(npix, 1), *unl = calloc(npix, 1);
    uint32_t *segs;
    erdp_codec_chains ch;
    erd_allocator a;
    ck_assert(map != NULL && unl != NULL);
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    raster_order(m, &rank, &order);
    ck_assert_status(erdp_codec_chains_build(m, rank, order, &a, &ch), ERD_OK);
    segs = malloc((size_t)2 * (ch.nverts + ch.n) * sizeof *segs + 4);
    ck_assert_ptr_nonnull(segs);
    for (i = 0; i < ch.n; i++) {
        uint32_t j, o = ch.offset[i], e = ch.offset[i + 1];
        for (j = o; j + 1 < e; j++) {
            segs[2 * nseg] = rank[ch.verts[j]];
            segs[2 * nseg++ + 1] = rank[ch.verts[j + 1]];
        }
        if (ch.closed[i]) {
            segs[2 * nseg] = rank[ch.verts[e - 1]];
            segs[2 * nseg++ + 1] = rank[ch.verts[o]];
        }
    }
    for (i = 0; i < nseg; i++) {
        uint32_t a0 = segs[2 * i], b0 = segs[2 * i + 1];
        int32_t dx = (int32_t)(b0 % w) - (int32_t)(a0 % w), dy = (int32_t)(b0 / w) - (int32_t)(a0 / w);
        uint32_t adx = (uint32_t)abs(dx), ady = (uint32_t)abs(dy);
        cost += (adx > ady ? adx : ady) + 1;
    }
    ck_assert_msg(cost > 4 * (uint64_t)npix, "%s: the segments cost %llu, budget %llu", hv->name,
                  (unsigned long long)cost, (unsigned long long)(4 * npix));
    /* occupied before the points section: corners and polyline vertices */
    nc = erdp_corners(w, h, corners);
    for (i = 0; i < nc; i++)
        map[corners[i]] = ERDP_SITE_OCC;
    for (i = 0; i < ch.nverts; i++)
        map[rank[ch.verts[i]]] = ERDP_SITE_OCC;
    memcpy(unl, map, npix);
    erdp_mark_near_all(map, w, h, segs, nseg);
    for (i = 0; i < nseg; i++)
        erdp_mark_near(unl, w, h, (int32_t)(segs[2 * i] % w), (int32_t)(segs[2 * i] / w),
                       (int32_t)(segs[2 * i + 1] % w), (int32_t)(segs[2 * i + 1] / w), &budget);
    for (i = 0; i < nv; i++)
        if (!(map[rank[i]] & ERDP_SITE_OCC) && rank[i] > last)
            last = rank[i]; /* the occupancy map is coded up to here */
    for (i = 0; i <= last; i++)
        differ += !(map[i] & ERDP_SITE_OCC) && near_class(map[i]) != near_class(unl[i]);
    ck_assert_msg(differ > 0, "%s: the budget changes no coded occupancy context", hv->name);
    erdp_codec_chains_free(&ch, &a);
    free(segs);
    free(map);
    free(unl);
    free(rank);
    free(order);
}

/* v12: (0, 0) has several wedges, so its wedge k > 0 is predicted from its
 * wedge k - 1 (formats/erd.md 5.4: nothing else is decoded yet). */
static void check_prev_wedge(const hand_vector *hv, const erd_mesh *m)
{
    uint32_t v = find_vertex(m, 0, 0), first, count, k, pred;
    erd_allocator a;
    erdp_pred p;
    int cls;
    ck_assert_status(erd_mesh_vertex_wedges(m, v, &first, &count), ERD_OK);
    ck_assert_msg(count >= 3, "%s: (0, 0) has %u wedges, want >= 3", hv->name, count);
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    ck_assert_status(erdp_pred_init(&p, m, 128, &a), ERD_OK);
    for (k = 0; k < count; k++) {
        ck_assert_status(erdp_pred_wedge(&p, &a, v, first, k, &pred, &cls), ERD_OK);
        ck_assert_uint_eq(pred, k == 0 ? 128 : 50 + k - 1);
        ck_assert_int_eq(cls, 0);
        erdp_pred_store(&p, first + k, 50 + k, 7);
    }
    erdp_pred_free(&p, &a);
}

/* v13: interior vertices with three and with four wedges. */
static void check_junctions(const hand_vector *hv, const erd_mesh *m)
{
    uint32_t v, three = 0, four = 0;
    for (v = 0; v < erd_mesh_vertex_count(m); v++) {
        int32_t x, y;
        uint32_t first, count;
        erd_mesh_vertex(m, v, &x, &y);
        erd_mesh_vertex_wedges(m, v, &first, &count);
        if (x > 0 && y > 0 && x < (int32_t)hv->w - 1 && y < (int32_t)hv->h - 1) {
            three += count == 3;
            four += count >= 4;
        }
    }
    ck_assert_msg(three > 0 && four > 0, "%s: %u interior vertices with 3 wedges, %u with 4+",
                  hv->name, three, four);
}

/* v14: left-border vertices (0, y), 0 < y < H-1, whose wedge 0 does not
 * begin at the hull edge e_0 (raster.md 2), one with four wedges. */
static void check_left_border(const hand_vector *hv, const erd_mesh *m)
{
    uint32_t y, n = 0, most = 0;
    for (y = 1; y + 1 < hv->h; y++) {
        uint32_t v = find_vertex(m, 0, (int32_t)y), first, count;
        int32_t fx, fy;
        if (v == ERD_NONE)
            continue;
        erd_mesh_vertex_wedges(m, v, &first, &count);
        if (count < 2)
            continue;
        erd_mesh_vertex(m, m->wedge_from[first], &fx, &fy);
        if (fx > 0) { /* wedge 0 begins at an interior edge, not at e_0 */
            n++;
            most = count > most ? count : most;
        }
    }
    ck_assert_msg(n >= 2 && most >= 4,
                  "%s: %u left-border vertices number from an interior edge (most wedges %u)",
                  hv->name, n, most);
}

/* v15: 16 bits, both ends of the range, and residuals of the full range. */
static void check_extremes(const hand_vector *hv, const erd_mesh *m)
{
    const uint16_t *z = erd_mesh_wedge_values(m);
    uint32_t k, lo = 0, hi = 0;
    int32_t rmin = 0, rmax = 0;
    value_trace t;
    ck_assert_uint_eq(erd_mesh_bits(m), 16);
    for (k = 0; k < erd_mesh_wedge_count(m); k++) {
        lo += z[k] == 0;
        hi += z[k] == 65535;
    }
    trace_values(m, hv->step, &t);
    for (k = 0; k < t.n; k++) {
        rmin = t.res[k] < rmin ? t.res[k] : rmin;
        rmax = t.res[k] > rmax ? t.res[k] : rmax;
    }
    trace_free(&t);
    ck_assert_msg(lo > 0 && hi > 0 && rmin == -65535 && rmax == 65535,
                  "%s: %u values 0, %u values 65535, residuals %d .. %d", hv->name, lo, hi,
                  rmin, rmax);
}

/* ------------------------------------------------------- the meshes */

/* v9: segment (1,4)-(13,4) passes the free vertex (5,4) and (9,4), the start
 * of the next segment; (14,1)-(18,9) passes the free vertex (16,5). */
static const int32_t split_xy[] = {14, 1, 18, 9, 1, 4, 13, 4, 9, 4, 9, 10,
                                   5, 4, 16, 5, 3, 8, 12, 7, 6, 1, 17, 10};
static const uint32_t split_seg[] = {0, 1, 2, 3, 4, 5};

/* v10: constraints along the top, right, bottom and left borders. */
static const int32_t border_xy[] = {4, 0, 8, 0, 11, 4, 0, 5, 6, 9, 3, 3, 7, 5,
                                    5, 7, 9, 2, 2, 7, 0, 0, 11, 0, 11, 9, 0, 9};
static const uint32_t border_seg[] = {10, 0, 0, 5, 11, 2, 2, 12, 4, 12, 2, 6, 13, 9, 3, 13};

/* v11: rows 0..16 of an 8 x 22 lattice are all vertices with every edge of
 * their triangulation constrained (filled in by make_budget_points), then a
 * lone segment and free points below. */
#define BUDGET_W 8
#define BUDGET_H 22
#define BUDGET_ROWS 17
static int32_t budget_xy[2 * (BUDGET_W * BUDGET_ROWS + 8)];
static uint32_t budget_seg[2 * (3 * BUDGET_W * BUDGET_ROWS + 1)];

/* v12: two constraints leave (0, 0), which gets three wedges. */
static const int32_t prev_xy[] = {0, 0, 6, 3, 3, 6, 8, 6, 5, 1, 1, 5, 7, 5, 8, 2, 4, 6};
static const uint32_t prev_seg[] = {0, 1, 0, 2, 1, 3};

/* v13: a junction of three arms at (4,5) and one of four at (11,6). */
static const int32_t junction_xy[] = {4, 5, 1, 1, 8, 2, 4, 10, 11, 6, 14, 2, 14, 10,
                                      8, 9, 2, 8, 7, 6, 12, 3, 10, 10, 6, 1};
static const uint32_t junction_seg[] = {0, 1, 0, 2, 0, 3, 4, 2, 4, 5, 4, 6, 4, 7};

/* v14: (0,4) with constraints to (6,4) (angle 0), (5,8) and (6,1); (0,8)
 * with one to (3,9). */
static const int32_t left_xy[] = {0, 4, 6, 4, 5, 8, 6, 1, 3, 2, 9, 6, 2, 7,
                                  8, 2, 10, 8, 4, 6, 0, 8, 3, 9};
static const uint32_t left_seg[] = {0, 1, 0, 2, 0, 3, 10, 11};

/* v15: points every third site and a constraint across the lattice. */
static const int32_t extremes_xy[] = {0, 3, 3, 0, 3, 3, 6, 0, 6, 3, 9, 0, 9, 3, 11, 3,
                                      0, 6, 3, 6, 6, 6, 9, 6, 11, 6, 3, 8, 6, 8, 9, 8,
                                      0, 4, 11, 5};
static const uint32_t extremes_seg[] = {16, 17};

static hand_vector hands[] = {
    {"v9-20x12-8bit-split.erd", 20, 12, 8, 1, 12, split_xy, 3, split_seg, 1, value_mixed,
     check_split},
    {"v10-12x10-8bit-border-edges.erd", 12, 10, 8, 1, 14, border_xy, 8, border_seg, 0,
     value_mixed, check_border},
    {"v11-8x22-8bit-near-budget.erd", BUDGET_W, BUDGET_H, 8, 1, 0, budget_xy, 0, budget_seg, 0,
     value_ramp, check_budget},
    {"v12-10x8-8bit-prev-wedge.erd", 10, 8, 8, 1, 9, prev_xy, 3, prev_seg, 0, value_mixed,
     check_prev_wedge},
    {"v13-16x12-8bit-junctions.erd", 16, 12, 8, 1, 13, junction_xy, 7, junction_seg, 0,
     value_mixed, check_junctions},
    {"v14-12x10-8bit-left-border.erd", 12, 10, 8, 1, 12, left_xy, 4, left_seg, 0, value_mixed,
     check_left_border},
    {"v15-12x9-16bit-extremes.erd", 12, 9, 16, 1, 18, extremes_xy, 1, extremes_seg, 0,
     value_extremes, check_extremes},
};
#define NHANDS (sizeof hands / sizeof hands[0])

/* The points and segments of v11 (static tables, filled once). */
static void make_budget_points(hand_vector *hv)
{
    static const int32_t below[] = {2, 20, 5, 20, 3, 18, 1, 19, 6, 21, 4, 21};
    uint32_t n = 0, ns = 0, x, y, i;
    if (hv->npts > 0)
        return;
    for (y = 0; y < BUDGET_ROWS; y++)
        for (x = 0; x < BUDGET_W; x++) {
            uint32_t id = n++;
            budget_xy[2 * id] = (int32_t)x;
            budget_xy[2 * id + 1] = (int32_t)y;
            if (x > 0) { /* (x-1, y)-(x, y) */
                budget_seg[2 * ns] = id - 1;
                budget_seg[2 * ns++ + 1] = id;
            }
            if (y > 0) { /* (x, y-1)-(x, y) and the diagonal (x+1, y-1)-(x, y) */
                budget_seg[2 * ns] = id - BUDGET_W;
                budget_seg[2 * ns++ + 1] = id;
                if (x + 1 < BUDGET_W) {
                    budget_seg[2 * ns] = id - BUDGET_W + 1;
                    budget_seg[2 * ns++ + 1] = id;
                }
            }
        }
    for (i = 0; i < sizeof below / sizeof below[0] / 2; i++) {
        budget_xy[2 * n] = below[2 * i];
        budget_xy[2 * n + 1] = below[2 * i + 1];
        n++;
    }
    budget_seg[2 * ns] = n - 6; /* (2,20)-(5,20) */
    budget_seg[2 * ns++ + 1] = n - 5;
    ck_assert_uint_le(2 * n, sizeof budget_xy / sizeof budget_xy[0]);
    ck_assert_uint_le(2 * ns, sizeof budget_seg / sizeof budget_seg[0]);
    hv->npts = n;
    hv->nseg = ns;
}

/* ------------------------------------------------------------ access */

size_t tu_vector_count(void)
{
    return NRECIPES + NHANDS + NLATE + NCOLOURS;
}

void tu_vector_name(size_t i, char *buf, size_t cap)
{
    const tu_mesh_recipe *r;
    if (i >= NRECIPES + NHANDS + NLATE) {
        snprintf(buf, cap, "%s", colours[i - NRECIPES - NHANDS - NLATE].name);
        return;
    }
    if (i >= NRECIPES + NHANDS) {
        r = &late_recipes[i - NRECIPES - NHANDS];
        snprintf(buf, cap, "v%zu-%ux%u-%ubit%s-grid-leak.erd", i + 1, (unsigned)r->width,
                 (unsigned)r->height, (unsigned)r->bits,
                 late_steps[i - NRECIPES - NHANDS] > 1 ? "-q" : "");
        return;
    }
    if (i >= NRECIPES) {
        snprintf(buf, cap, "%s", hands[i - NRECIPES].name);
        return;
    }
    r = &recipes[i];
    snprintf(buf, cap, "v%zu-%ux%u-%ubit%s%s.erd", i + 1, (unsigned)r->width,
             (unsigned)r->height, (unsigned)r->bits, recipe_steps[i] > 1 ? "-q" : "",
             r->grid_log2 ? "-grid" : "");
}


void tu_vector_make(size_t i, erd_buffer *file)
{
    erd_mesh *m = NULL;
    if (i >= NRECIPES + NHANDS + NLATE) {
        colour_make(&colours[i - NRECIPES - NHANDS - NLATE], file);
        return;
    }
    if (i >= NRECIPES + NHANDS) {
        ck_assert_status(tu_random_mesh(&late_recipes[i - NRECIPES - NHANDS], &m), ERD_OK);
        tu_encode(m, late_steps[i - NRECIPES - NHANDS], file);
    } else if (i < NRECIPES) {
        ck_assert_status(tu_random_mesh(&recipes[i], &m), ERD_OK);
        tu_encode(m, recipe_steps[i], file);
    } else {
        hand_vector *hv = &hands[i - NRECIPES];
        if (hv->xy == budget_xy)
            make_budget_points(hv);
        ck_assert_status(hand_mesh(hv, &m), ERD_OK);
        if (hv->by_hand) {
            erd_mesh *d = NULL;
            const char *diff;
            write_by_hand(hv, m, file);
            /* the decoder rebuilds the mesh the segments and points make */
            ck_assert_status(erd_decode(file->data, file->size, NULL, NULL, &d, NULL), ERD_OK);
            diff = tu_mesh_diff(m, d);
            ck_assert_msg(diff == NULL, "%s: %s", hv->name, diff);
            erd_mesh_destroy(d);
        } else
            tu_encode(m, hv->step, file);
    }
    erd_mesh_destroy(m);
}

void tu_vector_check_path(size_t i, const erd_mesh *decoded)
{
    hand_vector *hv;
    if (i >= NRECIPES + NHANDS + NLATE) {
        /* v17..: version 1.2, the channel count and colour tag, the steps
         * as made, every channel's values different from its neutral */
        const colour_vector *cv = &colours[i - NRECIPES - NHANDS - NLATE];
        erd_file_info fi;
        erd_buffer b;
        uint32_t c, k, nw = erd_mesh_wedge_count(decoded);
        colour_make(cv, &b);
        memset(&fi, 0, sizeof fi);
        fi.size = sizeof fi;
        ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &fi, NULL, NULL), ERD_OK);
        ck_assert_uint_eq(fi.version_minor, 2);
        ck_assert_uint_eq(fi.channels, cv->channels);
        ck_assert_uint_eq(fi.colour_tag, cv->channels >= 3 ? 1 : 0);
        ck_assert_uint_eq(fi.value_step, cv->steps[0]);
        ck_assert_uint_eq(fi.chroma_value_step, cv->channels >= 3 ? cv->steps[1] : 0);
        ck_assert_uint_eq(fi.alpha_value_step, cv->channels % 2 == 0 ? cv->steps[2] : 0);
        ck_assert_uint_eq(fi.points_mode, cv->recipe.grid_log2 ? 1 : 0);
        ck_assert_uint_gt(fi.constrained_edges, 0);
        for (c = 1; c < cv->channels; c++) {
            const uint16_t *z = erd_mesh_channel_values(decoded, c);
            uint32_t off = 0;
            ck_assert_uint_gt(fi.bytes_values_channel[c], 0);
            for (k = 0; k < nw; k++)
                off += z[k] != z[0];
            ck_assert_uint_gt(off, 0);
        }
        erd_buffer_free(&b);
        return;
    }
    if (i >= NRECIPES + NHANDS) {
        /* v16: version 1.1, the flag, the leaking dither, points on the last row */
        erd_file_info fi;
        erd_buffer b;
        uint32_t v, last = 0;
        tu_vector_make(i, &b);
        memset(&fi, 0, sizeof fi);
        fi.size = sizeof fi;
        ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &fi, NULL, NULL), ERD_OK);
        ck_assert_uint_eq(fi.version_minor, 1);
        ck_assert_uint_eq(fi.flags, 1);
        ck_assert_uint_eq(fi.points_mode, 1);
        erd_buffer_free(&b);
        for (v = 0; v < erd_mesh_vertex_count(decoded); v++) {
            int32_t x, y;
            erd_mesh_vertex(decoded, v, &x, &y);
            last += (uint32_t)y == erd_mesh_height(decoded) - 1;
        }
        ck_assert_uint_ge(last, 3);
        return;
    }
    if (i < NRECIPES)
        return;
    hv = &hands[i - NRECIPES];
    if (hv->xy == budget_xy)
        make_budget_points(hv);
    hv->check(hv, decoded);
}
