/* Payload decoder: formats/erd.md, "Payload", with every count checked
 * against the format's bounds and the caller's limits before use. */
#include <string.h>

#include "codec/container.h"
#include "codec/contexts.h"
#include "codec/grid_dither.h"
#include "codec/value_predict.h"
#include "decode/payload_read.h"
#include "model/mesh_impl.h"
#include "util/util.h"

/* Estimated decoder bytes per vertex: working arrays (positions, ranks,
 * segments, predictor state) plus the CDT and wedges of the mesh. */
#define BYTES_PER_VERTEX 320u
/* and per vertex for each channel after the first: its wedge values in the
 * decoder and in the mesh, its residual classes, and (once) the predictor's
 * plan of neighbours that the further channels share */
#define BYTES_PER_VERTEX_CHANNEL 64u

typedef struct dec_ctx {
    erd_allocator a;
    uint32_t w, h, bits, nv, nc, channels;
    uint32_t steps[3];   /* per group: grey or luma, chroma, alpha */
    size_t tvals[ERDP_MAX_CHANNELS + 1]; /* coder positions at channel starts */
    uint64_t npix;
    uint8_t *map;
    uint32_t *colsum;
    uint32_t *segs;      /* rank pairs */
    uint32_t nsegs, max_segs, seg_cap;
    uint32_t *rank;      /* sorted raster ranks of all vertices */
    int32_t *xy;
    uint32_t *idx;       /* segments as index pairs */
    uint32_t *order;     /* mesh vertex id of each position of rank */
    uint16_t *values;
    erdp_models m;
    erdp_rc_dec rc;
    erdp_grid grid;      /* points mode 1; level NULL otherwise */
    uint64_t mem, max_memory; /* the memory estimate of formats/erd.md 7 */
    erd_file_info *info;
    erd_error *err;
} dec_ctx;

static erd_status bad(dec_ctx *c, const char *what)
{
    return erdp_fail(c->err, ERD_E_FORMAT, "%s", what);
}

static erd_status get_params(dec_ctx *c, const erd_decode_limits *lim)
{
    uint32_t v, corners[4], i;
    uint64_t mem;
    c->nc = erdp_corners(c->w, c->h, corners);
    if (erdp_get_eg(&c->rc, &c->m.vertices, (uint32_t)(c->npix - c->nc), &v) != 0)
        return bad(c, "vertex count exceeds the lattice");
    c->nv = v + c->nc;
    if (c->nv > lim->max_vertices)
        return erdp_fail(c->err, ERD_E_LIMIT, "%u vertices exceed the limit of %u",
                         (unsigned)c->nv, (unsigned)lim->max_vertices);
    mem = c->npix + 4 * ERDP_OCC_WORK * (uint64_t)c->w + (uint64_t)BYTES_PER_VERTEX * c->nv +
          (uint64_t)BYTES_PER_VERTEX_CHANNEL * (c->channels - 1) * c->nv;
    c->mem = mem;
    c->max_memory = lim->max_memory;
    if (mem > lim->max_memory)
        return erdp_fail(c->err, ERD_E_LIMIT, "needs about %llu bytes, limit %llu",
                         (unsigned long long)mem, (unsigned long long)lim->max_memory);
    if (erdp_get_eg(&c->rc, &c->m.step, (1u << c->bits) - 1u, &v) != 0)
        return bad(c, "value step out of range");
    c->steps[0] = v + 1;
    c->steps[1] = c->steps[2] = 0;
    if (c->channels >= 3) {
        if (erdp_get_eg(&c->rc, &c->m.step, (1u << c->bits) - 1u, &v) != 0)
            return bad(c, "chroma value step out of range");
        c->steps[1] = v + 1;
    }
    if (c->channels == 2 || c->channels == 4) {
        if (erdp_get_eg(&c->rc, &c->m.step, (1u << c->bits) - 1u, &v) != 0)
            return bad(c, "alpha value step out of range");
        c->steps[2] = v + 1;
    }
    c->map = erdp_calloc(&c->a, (size_t)c->npix, 1);
    c->colsum = erdp_malloc_array(&c->a, c->w, ERDP_OCC_WORK * sizeof *c->colsum);
    if (c->map == NULL || c->colsum == NULL)
        return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
    for (i = 0; i < c->nc; i++)
        c->map[corners[i]] = ERDP_SITE_OCC;
    /* A planar straight-line graph on nv vertices has at most 3nv edges. */
    c->max_segs = c->nv > UINT32_MAX / 3 ? UINT32_MAX : 3 * c->nv;
    return ERD_OK;
}

static erd_status add_segment(dec_ctx *c, uint32_t a, uint32_t b)
{
    if (c->nsegs >= c->max_segs)
        return bad(c, "too many constrained segments");
    if (c->nsegs == c->seg_cap) {
        /* Double up to max_segs, which bounds the array. */
        uint32_t cap = c->seg_cap == 0 ? 32 : c->seg_cap;
        uint32_t *n;
        cap = cap > c->max_segs / 2 ? c->max_segs : 2 * cap;
        n = erdp_realloc_array(&c->a, c->segs, cap, 2 * sizeof *n);
        if (n == NULL)
            return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
        c->segs = n;
        c->seg_cap = cap;
    }
    c->segs[2 * c->nsegs] = a;
    c->segs[2 * c->nsegs + 1] = b;
    c->nsegs++;
    return ERD_OK;
}

/* Mark a polyline vertex; count it once. */
static erd_status place(dec_ctx *c, uint32_t rank, uint32_t *placed)
{
    if (c->map[rank] & ERDP_SITE_OCC)
        return ERD_OK;
    if (*placed >= c->nv)
        return bad(c, "polylines place more vertices than the vertex count");
    c->map[rank] |= ERDP_SITE_OCC;
    (*placed)++;
    return ERD_OK;
}

static erd_status get_polylines(dec_ctx *c, uint32_t *placed)
{
    uint32_t npoly, i, prev_start = 0, closed_count = 0;
    uint32_t maxlen = (c->w > c->h ? c->w : c->h) - 1;
    uint32_t maxpoly = (c->w == 1 || c->h == 1) ? 0 : c->max_segs;
    erd_status st;
    if (erdp_get_eg(&c->rc, &c->m.polylines, maxpoly, &npoly) != 0)
        return bad(c, "polyline count out of range");
    for (i = 0; i < npoly; i++) {
        uint32_t delta, start, nd, minseg, j, cur, left;
        int closed;
        int32_t pdx = 0, pdy = 0, cx, cy;
        if (erdp_rc_dec_overrun(&c->rc))
            return bad(c, "payload truncated in the polylines");
        if (erdp_get_eg(&c->rc, &c->m.start, (uint32_t)(c->npix - 1) - prev_start, &delta) != 0)
            return bad(c, "polyline start outside the lattice");
        start = prev_start + delta;
        prev_start = start;
        closed = erdp_rc_get(&c->rc, &c->m.closed);
        closed_count += (uint32_t)closed;
        minseg = closed ? 3 : 1; /* segments of the chain, closing one included */
        left = c->max_segs - c->nsegs;
        if (left < minseg)
            return bad(c, "too many constrained segments");
        if (erdp_get_eg(&c->rc, &c->m.segments, left - minseg, &nd) != 0)
            return bad(c, "polyline too long");
        nd += closed ? 2 : 1; /* displacements actually coded */
        if ((st = place(c, start, placed)) != ERD_OK)
            return st;
        cur = start;
        cx = (int32_t)(start % c->w);
        cy = (int32_t)(start / c->w);
        for (j = 0; j < nd; j++) {
            uint32_t lm1, len, r, n;
            int32_t off, dx, dy, nx, ny;
            if (erdp_get_eg(&c->rc, &c->m.length, maxlen - 1, &lm1) != 0)
                return bad(c, "displacement too long");
            len = lm1 + 1;
            n = 8 * len;
            if (erdp_get_signed(&c->rc, &c->m.ring[j == 0][erdp_ring_class(len)],
                                -(int32_t)(n / 2 - 1), (int32_t)(n / 2), &off) != 0)
                return bad(c, "bad ring position");
            r = erdp_ring_apply(erdp_ring_predict(pdx, pdy, len), off, n);
            erdp_ring_point(len, r, &dx, &dy);
            nx = cx + dx;
            ny = cy + dy;
            if (nx < 0 || ny < 0 || nx >= (int32_t)c->w || ny >= (int32_t)c->h)
                return bad(c, "polyline leaves the lattice");
            {
                uint32_t nr = (uint32_t)ny * c->w + (uint32_t)nx;
                if ((st = place(c, nr, placed)) != ERD_OK)
                    return st;
                if ((st = add_segment(c, cur, nr)) != ERD_OK)
                    return st;
                cur = nr;
            }
            cx = nx;
            cy = ny;
            pdx = dx;
            pdy = dy;
        }
        if (closed) {
            if (cur == start)
                return bad(c, "closed polyline ends at its start");
            if ((st = add_segment(c, cur, start)) != ERD_OK)
                return st;
        }
    }
    if (c->info != NULL) {
        c->info->polylines = npoly;
        c->info->closed_polylines = closed_count;
        c->info->polyline_segments = c->nsegs;
        c->info->polyline_vertices = *placed - c->nc;
    }
    return ERD_OK;
}

/* The first position at or after i, below n, where map has a bit of `bits`
 * (n if none): eight sites a word, since the vertices are a few per cent of
 * the sites. */
static size_t skip_clear(const uint8_t *map, size_t i, size_t n, uint8_t bits)
{
    uint64_t mask = 0x0101010101010101ull * bits, v;
    while (i < n && (i & 7u) != 0 && !(map[i] & bits))
        i++;
    while (i + 8 <= n) {
        memcpy(&v, map + i, 8);
        if (v & mask)
            break;
        i += 8;
    }
    while (i < n && !(map[i] & bits))
        i++;
    return i;
}

/* Points mode 1 (formats/erd.md 5.3). */
static erd_status get_grid(dec_ctx *c, uint32_t remaining)
{
    erdp_grid *g = &c->grid;
    uint32_t v, cx, cy, npred = 0, nrem, nadd, k, j, next, prev;
    size_t npix = (size_t)c->npix, i;
    erd_status st;
    uint32_t leak;
    if (erdp_get_eg(&c->rc, &c->m.grid_size, ERDP_GRID_SIZE_MAX, &v) != 0)
        return bad(c, "grid block size out of range");
    leak = v >= ERDP_GRID_SIZE_LEAK; /* the dither of 1.1 (5.3.2) */
    v %= ERDP_GRID_SIZE_LEAK;
    {
        uint64_t b = (uint64_t)1 << (v + ERDP_GRID_MIN_LOG2);
        uint64_t mem = c->mem + 48 * (uint64_t)c->w + ((c->w - 1) / b + 1) * ((c->h - 1) / b + 1);
        if (mem > c->max_memory)
            return erdp_fail(c->err, ERD_E_LIMIT, "needs about %llu bytes, limit %llu",
                             (unsigned long long)mem, (unsigned long long)c->max_memory);
    }
    if ((st = erdp_grid_alloc(g, c->w, c->h, v + ERDP_GRID_MIN_LOG2, &c->a)) != ERD_OK)
        return erdp_fail(c->err, st, "out of memory");
    g->leak = leak;
    if (erdp_get_eg(&c->rc, &c->m.threshold, UINT32_MAX - 1u, &v) != 0)
        return bad(c, "grid threshold out of range");
    g->threshold = v + 1;
    for (cy = 0; cy < g->gh; cy++) {
        if (erdp_rc_dec_overrun(&c->rc))
            return bad(c, "payload truncated in the density grid");
        for (cx = 0; cx < g->gw; cx++) {
            int cls;
            int32_t p = (int32_t)erdp_level_predict(g->level, g->gw, cx, cy, &cls), r;
            if (erdp_get_signed(&c->rc, &c->m.level[cls], -p,
                                (int32_t)ERDP_GRID_MAX_LEVEL - p, &r) != 0)
                return bad(c, "grid level out of range");
            g->level[(size_t)cy * g->gw + cx] = (uint8_t)(p + r);
        }
    }
    st = erdp_grid_dither(g, c->w, c->h, c->map, ERDP_SITE_OCC, ERDP_SITE_PRED, &c->a, &npred);
    if (st != ERD_OK)
        return erdp_fail(c->err, st, "grid dither failed");
    if (erdp_get_eg(&c->rc, &c->m.fix_count, npred, &nrem) != 0)
        return bad(c, "more removals than dithered points");
    /* removals: k-th dithered site in raster order */
    next = 0;
    for (j = 0, i = 0, k = 0; j < nrem; j++) {
        if (erdp_rc_dec_overrun(&c->rc))
            return bad(c, "payload truncated in the grid corrections");
        if (erdp_get_eg(&c->rc, &c->m.fix_gap, npred - 1 - next, &v) != 0)
            return bad(c, "removal beyond the dithered points");
        next += v; /* index of the site to remove among the dithered */
        for (;; i++) {
            i = skip_clear(c->map, i, npix, ERDP_SITE_PRED);
            if (i >= npix)
                return erdp_fail(c->err, ERD_E_INTERNAL, "dithered site count mismatch");
            if (k++ == next)
                break;
        }
        c->map[i++] &= (uint8_t)~ERDP_SITE_PRED;
        next++;
        if (j + 1 < nrem && next >= npred)
            return bad(c, "removal beyond the dithered points");
    }
    npred -= nrem;
    if (npred > remaining)
        return bad(c, "the grid places more vertices than the vertex count");
    nadd = remaining - npred; /* implied by the vertex count */
    for (j = 0, prev = 0; j < nadd; j++) {
        if (erdp_rc_dec_overrun(&c->rc))
            return bad(c, "payload truncated in the grid corrections");
        if ((uint64_t)prev >= npix ||
            erdp_get_eg(&c->rc, &c->m.fix_gap, (uint32_t)(npix - 1 - prev), &v) != 0)
            return bad(c, "added vertex outside the lattice");
        prev += v;
        if (c->map[prev] & (ERDP_SITE_OCC | ERDP_SITE_PRED))
            return bad(c, "added vertex on an existing vertex");
        c->map[prev++] |= ERDP_SITE_OCC;
    }
    /* the dithered sites stay marked ERDP_SITE_PRED: collect() takes both */
    if (c->info != NULL) {
        c->info->points_mode = 1;
        c->info->grid_block = 1u << g->log2b;
        c->info->grid_removed = nrem;
        c->info->grid_added = nadd;
    }
    return ERD_OK;
}

static erd_status get_occupancy(dec_ctx *c, uint32_t remaining)
{
    erdp_occ_scan s;
    uint32_t x, y;
    if (erdp_get_bits(&c->rc, 1) != 0)
        return get_grid(c, remaining);
    /* the occupancy contexts see the sites near the polylines (the grid
     * dither does not) */
    erdp_mark_near_all(c->map, c->w, c->h, c->segs, c->nsegs);
    erdp_occ_begin(&s, c->map, c->w, c->h, c->colsum);
    for (y = 0; y < c->h && remaining > 0; y++) {
        uint8_t *row = c->map + (size_t)y * c->w;
        if (erdp_rc_dec_overrun(&c->rc))
            return bad(c, "payload truncated in the occupancy map");
        erdp_occ_row(&s, y);
        for (x = 0; x < c->w && remaining > 0; x++) {
            if (!(row[x] & ERDP_SITE_OCC) &&
                erdp_rc_get(&c->rc, &c->m.occ[erdp_occ_context(&s)])) {
                row[x] |= ERDP_SITE_OCC;
                remaining--;
            }
            erdp_occ_next(&s);
        }
    }
    if (remaining > 0)
        return bad(c, "occupancy map ends before the vertex count");
    return ERD_OK;
}

/* Position of the last entry <= key in the ascending rank[0..n-1] (n >= 1),
 * by binary search: the caller checks rank[result] == key where it matters. */
static uint32_t rank_position(const uint32_t *rank, uint32_t n, uint32_t key)
{
    uint32_t lo = 0, hi = n;
    while (hi - lo > 1) { /* bounded: the interval halves */
        uint32_t mid = lo + (hi - lo) / 2;
        if (rank[mid] <= key)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* Positions in raster order from the map; segments to index pairs. */
static erd_status collect(dec_ctx *c)
{
    size_t p, npix = (size_t)c->npix, row = 0; /* row: the start of row y */
    uint32_t n = 0, i, y = 0;
    c->rank = erdp_malloc_array(&c->a, c->nv, sizeof *c->rank);
    c->xy = erdp_malloc_array(&c->a, c->nv, 2 * sizeof *c->xy);
    c->idx = erdp_malloc_array(&c->a, (size_t)c->nsegs + 1, 2 * sizeof *c->idx);
    if (!c->rank || !c->xy || !c->idx)
        return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
    /* the vertices: the occupied sites and those the grid dither chose */
    for (p = 0;; p++) {
        p = skip_clear(c->map, p, npix, ERDP_SITE_OCC | ERDP_SITE_PRED);
        if (p >= npix)
            break;
        if (n == c->nv)
            return erdp_fail(c->err, ERD_E_INTERNAL, "vertex count mismatch");
        while (p - row >= c->w) { /* the row of p, stepped: no division a vertex */
            row += c->w;
            y++;
        }
        c->rank[n] = (uint32_t)p;
        c->xy[2 * n] = (int32_t)(p - row);
        c->xy[2 * n + 1] = (int32_t)y;
        n++;
    }
    if (n != c->nv)
        return erdp_fail(c->err, ERD_E_INTERNAL, "vertex count mismatch");
    for (i = 0; i < 2 * c->nsegs; i++) /* present: every polyline vertex was placed */
        c->idx[i] = rank_position(c->rank, c->nv, c->segs[i]);
    return ERD_OK;
}

/* Mesh vertex id of each position of c->rank (raster order), by one binary
 * search per mesh vertex instead of one point location per position. Every
 * position must receive exactly one vertex. */
static erd_status vertex_order(dec_ctx *c, const erd_mesh *mesh, uint32_t *order)
{
    uint32_t v, i, prev = 0;
    for (i = 0; i < c->nv; i++)
        order[i] = ERD_NONE;
    for (v = 0; v < c->nv; v++) {
        int32_t x, y;
        uint32_t lo, key;
        if (erd_mesh_vertex(mesh, v, &x, &y) != ERD_OK)
            return erdp_fail(c->err, ERD_E_INTERNAL, "rebuilt mesh lacks a vertex");
        key = (uint32_t)y * c->w + (uint32_t)x;
        /* Past the corners the ids follow raster order: the next position,
         * or the one after it when a corner sits between. */
        if (prev + 1 < c->nv && c->rank[prev + 1] == key)
            lo = prev + 1;
        else if (prev + 2 < c->nv && c->rank[prev + 2] == key)
            lo = prev + 2;
        else
            lo = rank_position(c->rank, c->nv, key);
        prev = lo;
        if (c->rank[lo] != key || order[lo] != ERD_NONE)
            return erdp_fail(c->err, ERD_E_INTERNAL, "rebuilt mesh has other vertices");
        order[lo] = v;
    }
    return ERD_OK;
}

/* One channel's values into c->values + ch * nw (formats/erd.md 5.4); xcls
 * as in the encoder's put_channel: written by channel 0, read by the
 * others. */
/* Channel ch's values. Channel 0 records the predictor's plan when further
 * channels follow; they read it (value_predict.h). */
static erd_status get_channel(dec_ctx *c, erd_mesh *mesh, uint32_t ch, uint8_t *xcls,
                              erdp_pred_plan *plan)
{
    uint32_t step = c->steps[erdp_channel_group(c->channels, ch)];
    uint32_t qmax = erdp_qmax(c->bits, step), maxv = (1u << c->bits) - 1u, i;
    uint32_t nw = erd_mesh_wedge_count(mesh);
    uint16_t *values = c->values + (size_t)ch * nw;
    erdp_pred p;
    erd_status st = erdp_pred_init(&p, mesh, (qmax + 1) / 2, &c->a);
    if (st != ERD_OK)
        return erdp_fail(c->err, st, "out of memory");
    if (ch == 0)
        p.plan = plan;
    for (i = 0; i < c->nv && st == ERD_OK; i++) {
        uint32_t v = c->order[i];
        uint32_t first, count, k;
        if ((i & 255) == 0 && erdp_rc_dec_overrun(&c->rc)) {
            st = bad(c, "payload truncated in the wedge values");
            break;
        }
        if (v == ERD_NONE || erd_mesh_vertex_wedges(mesh, v, &first, &count) != ERD_OK) {
            st = erdp_fail(c->err, ERD_E_INTERNAL, "rebuilt mesh lacks a vertex");
            break;
        }
        for (k = 0; k < count; k++) {
            uint32_t pred, q, z;
            int32_t r;
            int cls;
            erdp_signed *model;
            if (ch > 0 && plan != NULL)
                erdp_pred_wedge_planned(&p, plan, first, k, &pred, &cls);
            else if ((st = erdp_pred_wedge(&p, &c->a, v, first, k, &pred, &cls)) != ERD_OK) {
                st = erdp_fail(c->err, st, "wedge prediction failed");
                break;
            }
            model = ch == 0 ? &c->m.value[cls] : &c->m.cvalue[ch - 1][xcls[first + k]][cls];
            if (erdp_get_signed(&c->rc, model, -(int32_t)pred, (int32_t)qmax - (int32_t)pred,
                                &r) != 0) {
                st = bad(c, "wedge value out of range");
                break;
            }
            q = (uint32_t)((int32_t)pred + r);
            z = q * step;
            values[first + k] = (uint16_t)(z > maxv ? maxv : z);
            if (ch == 0)
                xcls[first + k] = erdp_cross_class(r);
            erdp_pred_store(&p, first + k, q, r);
        }
    }
    erdp_pred_free(&p, &c->a);
    return st;
}

static erd_status get_values(dec_ctx *c, erd_mesh *mesh)
{
    uint32_t nw = erd_mesh_wedge_count(mesh), ch;
    uint8_t *xcls;
    erd_status st;
    c->values = erdp_malloc_array(&c->a, (size_t)nw + 1, c->channels * sizeof *c->values);
    if (c->values == NULL)
        return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
    c->order = erdp_malloc_array(&c->a, (size_t)c->nv + 1, sizeof *c->order);
    if (c->order == NULL)
        return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
    if ((st = vertex_order(c, mesh, c->order)) != ERD_OK)
        return st;
    xcls = erdp_malloc_array(&c->a, (size_t)nw + 1, 1);
    if (xcls == NULL)
        return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
    {
        erdp_pred_plan plan;
        int planned = c->channels > 1;
        if (planned && erdp_pred_plan_init(&plan, mesh, &c->a) != ERD_OK) {
            erdp_free(&c->a, xcls);
            return erdp_fail(c->err, ERD_E_NOMEM, "out of memory");
        }
        for (ch = 0; ch < c->channels && st == ERD_OK; ch++) {
            c->tvals[ch] = erdp_rc_dec_tell(&c->rc);
            st = get_channel(c, mesh, ch, xcls, planned ? &plan : NULL);
        }
        if (planned)
            erdp_pred_plan_free(&plan, &c->a);
    }
    c->tvals[c->channels] = erdp_rc_dec_tell(&c->rc);
    erdp_free(&c->a, xcls);
    return st;
}

static void release(dec_ctx *c)
{
    erdp_free(&c->a, c->map);
    erdp_free(&c->a, c->colsum);
    erdp_free(&c->a, c->segs);
    erdp_free(&c->a, c->rank);
    erdp_free(&c->a, c->xy);
    erdp_free(&c->a, c->idx);
    erdp_free(&c->a, c->order);
    erdp_free(&c->a, c->values);
    erdp_grid_free(&c->grid, &c->a);
}

static erd_status build_mesh(dec_ctx *c, const erd_allocator *user, erd_mesh **mesh)
{
    erd_error e2;
    erd_status st;
    /* the points are in raster order: the sorted construction, which gives
     * erd_mesh_create's vertex ids (corners 0..3, the others in raster
     * order) */
    st = erdp_mesh_create_sorted(c->w, c->h, c->bits, c->nv, c->xy, c->nsegs, c->idx, user, mesh,
                                 &e2);
    if (st == ERD_E_NOMEM)
        return erdp_fail(c->err, st, "out of memory building the mesh");
    if (st != ERD_OK)
        return erdp_fail(c->err, ERD_E_FORMAT, "invalid constraints: %s",
                         erd_status_string(st));
    if (erd_mesh_vertex_count(*mesh) != c->nv) {
        erd_mesh_destroy(*mesh);
        *mesh = NULL;
        return erdp_fail(c->err, ERD_E_INTERNAL, "rebuilt mesh has a different vertex count");
    }
    return ERD_OK;
}

erd_status erdp_payload_read(const uint8_t *data, size_t size, uint32_t width,
                             uint32_t height, uint32_t bits, uint32_t channels,
                             const erd_decode_limits *limits, const erd_allocator *alloc,
                             erd_mesh **out, erd_file_info *info, erd_error *err)
{
    dec_ctx c;
    erd_mesh *mesh = NULL;
    uint32_t placed;
    size_t t0, t1, t2;
    erd_status st;

    memset(&c, 0, sizeof c);
    c.err = err;
    c.info = info;
    if ((st = erdp_allocator_resolve(alloc, &c.a)) != ERD_OK)
        return erdp_fail(err, st, "incomplete allocator");
    c.w = width;
    c.h = height;
    c.bits = bits;
    c.channels = channels;
    c.npix = (uint64_t)width * height;
    if (c.npix > limits->max_pixels)
        return erdp_fail(err, ERD_E_LIMIT, "%llu pixels exceed the limit of %llu",
                         (unsigned long long)c.npix, (unsigned long long)limits->max_pixels);
    if (size < 1)
        return erdp_fail(err, ERD_E_FORMAT, "empty payload");
    erdp_models_init(&c.m);
    erdp_rc_dec_init(&c.rc, data, size);
    st = get_params(&c, limits);
    t0 = erdp_rc_dec_tell(&c.rc);
    placed = c.nc;
    if (st == ERD_OK)
        st = get_polylines(&c, &placed);
    t1 = erdp_rc_dec_tell(&c.rc);
    if (st == ERD_OK)
        st = get_occupancy(&c, c.nv - placed);
    t2 = erdp_rc_dec_tell(&c.rc);
    if (st == ERD_OK)
        st = collect(&c);
    if (st == ERD_OK) {
        /* The map is no longer needed: free it before the mesh is built. */
        erdp_free(&c.a, c.map);
        c.map = NULL;
        st = build_mesh(&c, alloc, &mesh);
    }
    if (st == ERD_OK && c.grid.level != NULL && erdp_mesh_set_grid(mesh, &c.grid) != ERD_OK)
        st = erdp_fail(err, ERD_E_NOMEM, "out of memory");
    if (st == ERD_OK)
        st = get_values(&c, mesh);
    if (st == ERD_OK && !erdp_rc_dec_exact(&c.rc))
        st = bad(&c, erdp_rc_dec_overrun(&c.rc) ? "payload truncated"
                                               : "payload longer than its contents");
    if (st == ERD_OK && c.channels > 1) {
        st = erd_mesh_set_channels(mesh, c.channels);
        if (st != ERD_OK)
            st = erdp_fail(err, st == ERD_E_NOMEM ? ERD_E_NOMEM : ERD_E_INTERNAL,
                           "cannot add the value channels");
    }
    if (st == ERD_OK) {
        uint32_t nw = erd_mesh_wedge_count(mesh), ch;
        for (ch = 0; ch < c.channels && st == ERD_OK; ch++)
            st = erd_mesh_set_channel_values(mesh, ch, c.values + (size_t)ch * nw, nw);
        if (st != ERD_OK)
            st = erdp_fail(err, ERD_E_INTERNAL, "cannot store wedge values");
    }
    if (st == ERD_OK && info != NULL) {
        size_t t3 = erdp_rc_dec_tell(&c.rc);
        uint32_t ch;
        if (t3 > size)
            t3 = size;
        info->value_step = c.steps[0];
        info->chroma_value_step = c.steps[1];
        info->alpha_value_step = c.steps[2];
        info->vertices = c.nv;
        info->constrained_edges = erd_mesh_constrained_edge_count(mesh);
        info->triangles = erd_mesh_triangle_count(mesh);
        info->wedges = erd_mesh_wedge_count(mesh);
        info->bytes_params = t0;
        info->bytes_polylines = t1 - t0;
        info->bytes_occupancy = t2 - t1;
        info->bytes_values = t3 - t2;
        /* the channels' boundaries, the last one ending where the values do */
        c.tvals[0] = t2;
        c.tvals[c.channels] = t3;
        for (ch = 0; ch < c.channels; ch++) {
            size_t a = c.tvals[ch] > t3 ? t3 : c.tvals[ch];
            size_t b = c.tvals[ch + 1] > t3 ? t3 : c.tvals[ch + 1];
            info->bytes_values_channel[ch] = b > a ? b - a : 0;
        }
    }
    release(&c);
    if (st != ERD_OK) {
        erd_mesh_destroy(mesh);
        return st;
    }
    *out = mesh;
    return ERD_OK;
}
