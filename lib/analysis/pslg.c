/* Polylines -> a valid planar straight-line graph within a vertex budget
 * (docs/algorithms.md 2.7-2.9).
 *
 * The polylines are kept as flags on the chain pixels ("this pixel is a
 * polyline vertex"), so refining a segment is setting one more flag and the
 * original chain is always at hand. One pass of the repair loop:
 *   1. segments = consecutive flagged pixels of each chain;
 *   2. find conflicting pairs with a uniform grid of buckets: proper
 *      crossings, and collinear overlaps (duplicates included);
 *   3. refine each conflicting segment that has interior chain pixels by
 *      flagging the one farthest from its chord; a conflict between two
 *      pixel-resolution segments drops the segment of the shorter chain.
 * Refinement only adds flags and drops only remove segments, so the loop
 * ends; after a fixed number of passes a last pass drops one segment of
 * every remaining conflict, which cannot create new ones.
 * Segments through another vertex, or ending on another segment, are fine:
 * the CDT splits them there. */
#include <stdlib.h>
#include <string.h>

#include "analysis/edges_impl.h"

#define PSLG_CELL 16            /* bucket size in pixels */
#define PSLG_REFINE_PASSES 48   /* passes before the final drop pass */
#define PSLG_BISECT_STEPS 5     /* tolerance bisection steps of the budget rule */
#define NO_POINT UINT32_MAX

typedef struct seg {
    uint32_t j0, j1;  /* span in the chain pixel array */
    uint32_t chain;
    uint32_t p0, p1;  /* point ids */
} seg;

typedef struct work {
    const erdp_chains *c;
    uint32_t w, h;
    const erd_allocator *a;
    int32_t *xy;        /* coordinates of every chain pixel, as placed */
    int32_t *dp_xy;     /* as traced (Douglas-Peucker runs on these) */
    uint8_t *keep;      /* polyline vertex flags */
    uint8_t *dropped;   /* the segment starting at this flagged pixel is dropped */
    uint32_t *stack;    /* Douglas-Peucker scratch */
    uint32_t *point_of; /* w*h: point id of a lattice point, or NO_POINT */
    erdp_vec pts;       /* uint32_t lattice index of each point id */
    erdp_vec segs;      /* seg */
    erdp_vec bucket_start, bucket_items; /* uint32_t */
    erdp_vec conflicts; /* uint32_t pairs */
    uint8_t *mark;      /* per segment: 1 refine, 2 drop */
    size_t mark_cap;
} work;

static int64_t orient(const int32_t *a, const int32_t *b, const int32_t *c)
{
    return ((int64_t)b[0] - a[0]) * ((int64_t)c[1] - a[1]) -
           ((int64_t)b[1] - a[1]) * ((int64_t)c[0] - a[0]);
}

static int sgn(int64_t v) { return (v > 0) - (v < 0); }

/* 1 if the closed segments ab and cd properly cross (interiors meet in one
 * point) or overlap collinearly in more than a point. Exact. */
static int conflict(const int32_t *a, const int32_t *b, const int32_t *c, const int32_t *d)
{
    int d1 = sgn(orient(a, b, c)), d2 = sgn(orient(a, b, d));
    int d3 = sgn(orient(c, d, a)), d4 = sgn(orient(c, d, b));
    if (d1 == 0 && d2 == 0) {
        /* Collinear: compare the projections on the dominant axis. */
        int ax = (a[0] != b[0]) ? 0 : 1;
        int32_t s0 = a[ax] < b[ax] ? a[ax] : b[ax], s1 = a[ax] < b[ax] ? b[ax] : a[ax];
        int32_t t0 = c[ax] < d[ax] ? c[ax] : d[ax], t1 = c[ax] < d[ax] ? d[ax] : c[ax];
        int32_t lo = s0 > t0 ? s0 : t0, hi = s1 < t1 ? s1 : t1;
        return hi > lo;
    }
    return d1 * d2 < 0 && d3 * d4 < 0;
}

int erdp_segments_conflict(const int32_t *a, const int32_t *b, const int32_t *c,
                           const int32_t *d)
{
    return conflict(a, b, c, d);
}

static void clear_points(work *wk)
{
    const uint32_t *pt = wk->pts.data;
    size_t i;
    for (i = 0; i < wk->pts.len; i++)
        wk->point_of[pt[i]] = NO_POINT;
    wk->pts.len = 0;
}

static erd_status point_id(work *wk, uint32_t j, uint32_t *id)
{
    uint32_t lat = (uint32_t)((size_t)wk->xy[2 * j + 1] * wk->w + (size_t)wk->xy[2 * j]);
    erd_status st;
    if (wk->point_of[lat] == NO_POINT) {
        if ((st = erdp_vec_push(&wk->pts, wk->a, &lat)) != ERD_OK)
            return st;
        wk->point_of[lat] = (uint32_t)(wk->pts.len - 1);
    }
    *id = wk->point_of[lat];
    return ERD_OK;
}

/* Segments and points from the flags (step 1). Zero-length spans (a chain
 * revisiting a lattice point) give no segment. */
static erd_status collect(work *wk, const uint8_t *chain_alive)
{
    const uint32_t *s = ERDP_CHAIN_START(wk->c);
    uint32_t i;
    erd_status st;
    clear_points(wk);
    wk->segs.len = 0;
    for (i = 0; i < wk->c->n; i++) {
        uint32_t j, prev = s[i];
        if (chain_alive != NULL && !chain_alive[i])
            continue;
        for (j = s[i] + 1; j < s[i + 1]; j++) {
            seg sg;
            if (!wk->keep[j])
                continue;
            if (!wk->dropped[prev] &&
                (wk->xy[2 * prev] != wk->xy[2 * j] || wk->xy[2 * prev + 1] != wk->xy[2 * j + 1])) {
                sg.j0 = prev;
                sg.j1 = j;
                sg.chain = i;
                if ((st = point_id(wk, prev, &sg.p0)) != ERD_OK ||
                    (st = point_id(wk, j, &sg.p1)) != ERD_OK ||
                    (st = erdp_vec_push(&wk->segs, wk->a, &sg)) != ERD_OK)
                    return st;
            }
            prev = j;
        }
    }
    return ERD_OK;
}

static void seg_cells(const work *wk, const seg *sg, uint32_t *cx0, uint32_t *cy0,
                      uint32_t *cx1, uint32_t *cy1)
{
    const int32_t *a = wk->xy + 2 * sg->j0, *b = wk->xy + 2 * sg->j1;
    *cx0 = (uint32_t)(a[0] < b[0] ? a[0] : b[0]) / PSLG_CELL;
    *cx1 = (uint32_t)(a[0] < b[0] ? b[0] : a[0]) / PSLG_CELL;
    *cy0 = (uint32_t)(a[1] < b[1] ? a[1] : b[1]) / PSLG_CELL;
    *cy1 = (uint32_t)(a[1] < b[1] ? b[1] : a[1]) / PSLG_CELL;
}

/* Step 2: conflicting pairs, each reported once (in the first bucket the
 * two bounding boxes share). */
static erd_status find_conflicts(work *wk)
{
    uint32_t gw = (wk->w + PSLG_CELL - 1) / PSLG_CELL, gh = (wk->h + PSLG_CELL - 1) / PSLG_CELL;
    size_t ncell = (size_t)gw * gh, i, total = 0;
    const seg *sg = wk->segs.data;
    uint32_t *bs, *items;
    erd_status st;

    wk->conflicts.len = 0;
    wk->bucket_start.len = 0;
    wk->bucket_items.len = 0;
    if ((st = erdp_vec_reserve(&wk->bucket_start, wk->a, ncell + 1)) != ERD_OK)
        return st;
    bs = wk->bucket_start.data;
    for (i = 0; i <= ncell; i++)
        bs[i] = 0;
    wk->bucket_start.len = ncell + 1;
    for (i = 0; i < wk->segs.len; i++) {
        uint32_t x0, y0, x1, y1, x, y;
        seg_cells(wk, &sg[i], &x0, &y0, &x1, &y1);
        for (y = y0; y <= y1; y++)
            for (x = x0; x <= x1; x++)
                bs[(size_t)y * gw + x + 1]++;
        total += (size_t)(x1 - x0 + 1) * (y1 - y0 + 1);
    }
    for (i = 0; i < ncell; i++)
        bs[i + 1] += bs[i];
    if ((st = erdp_vec_reserve(&wk->bucket_items, wk->a, total ? total : 1)) != ERD_OK)
        return st;
    items = wk->bucket_items.data;
    for (i = 0; i < wk->segs.len; i++) {
        uint32_t x0, y0, x1, y1, x, y;
        seg_cells(wk, &sg[i], &x0, &y0, &x1, &y1);
        for (y = y0; y <= y1; y++)
            for (x = x0; x <= x1; x++)
                items[bs[(size_t)y * gw + x]++] = (uint32_t)i;
    }
    /* bs[c] now holds the end of cell c; its start is bs[c-1] (0 for c=0). */
    for (i = 0; i < ncell; i++) {
        uint32_t b = i ? bs[i - 1] : 0, e = bs[i], u, v;
        uint32_t cx = (uint32_t)(i % gw), cy = (uint32_t)(i / gw);
        for (u = b; u < e; u++) {
            const seg *s1 = &sg[items[u]];
            uint32_t ax0, ay0, ax1, ay1;
            seg_cells(wk, s1, &ax0, &ay0, &ax1, &ay1);
            for (v = u + 1; v < e; v++) {
                const seg *s2 = &sg[items[v]];
                uint32_t bx0, by0, bx1, by1, pair[2];
                seg_cells(wk, s2, &bx0, &by0, &bx1, &by1);
                if ((ax0 > bx0 ? ax0 : bx0) != cx || (ay0 > by0 ? ay0 : by0) != cy)
                    continue;
                if (!conflict(wk->xy + 2 * s1->j0, wk->xy + 2 * s1->j1,
                              wk->xy + 2 * s2->j0, wk->xy + 2 * s2->j1))
                    continue;
                pair[0] = items[u];
                pair[1] = items[v];
                if ((st = erdp_vec_push(&wk->conflicts, wk->a, &pair[0])) != ERD_OK ||
                    (st = erdp_vec_push(&wk->conflicts, wk->a, &pair[1])) != ERD_OK)
                    return st;
            }
        }
    }
    return ERD_OK;
}

static uint32_t chain_pixels(const erdp_chains *c, uint32_t i)
{
    const uint32_t *s = ERDP_CHAIN_START(c);
    return s[i + 1] - s[i];
}

/* Of two segments that cannot be refined, the one to drop: the shorter
 * chain's, ties to the later chain, then the later segment. */
static uint32_t loser(const work *wk, uint32_t u, uint32_t v)
{
    const seg *sg = wk->segs.data;
    uint32_t lu = chain_pixels(wk->c, sg[u].chain), lv = chain_pixels(wk->c, sg[v].chain);
    if (lu != lv)
        return lu < lv ? u : v;
    if (sg[u].chain != sg[v].chain)
        return sg[u].chain > sg[v].chain ? u : v;
    return u > v ? u : v;
}

/* Step 3. Returns the number of changes through *changes. */
static erd_status resolve(work *wk, int final_pass, uint32_t *refined, uint32_t *dropped,
                          uint32_t *changes)
{
    const seg *sg = wk->segs.data;
    const uint32_t *cf = wk->conflicts.data;
    size_t i, npairs = wk->conflicts.len / 2;
    *changes = 0;
    if (npairs == 0)
        return ERD_OK;
    if (wk->segs.len > wk->mark_cap) {
        uint8_t *m = erdp_realloc(wk->a, wk->mark, wk->segs.len);
        if (m == NULL)
            return ERD_E_NOMEM;
        wk->mark = m;
        wk->mark_cap = wk->segs.len;
    }
    memset(wk->mark, 0, wk->segs.len);
    for (i = 0; i < npairs; i++) {
        uint32_t u = cf[2 * i], v = cf[2 * i + 1];
        int ru = !final_pass && sg[u].j1 - sg[u].j0 >= 2;
        int rv = !final_pass && sg[v].j1 - sg[v].j0 >= 2;
        if (wk->mark[u] == 2 || wk->mark[v] == 2)
            continue; /* already resolved by a drop */
        if (ru)
            wk->mark[u] = 1;
        if (rv)
            wk->mark[v] = 1;
        if (!ru && !rv)
            wk->mark[loser(wk, u, v)] = 2;
    }
    for (i = 0; i < wk->segs.len; i++) {
        if (wk->mark[i] == 1) {
            uint32_t m = erdp_farthest_from_chord(wk->xy, sg[i].j0, sg[i].j1);
            wk->keep[m] = 1;
            (*refined)++;
            (*changes)++;
        } else if (wk->mark[i] == 2) {
            wk->dropped[sg[i].j0] = 1;
            (*dropped)++;
            (*changes)++;
        }
    }
    return ERD_OK;
}

/* Douglas-Peucker of every chain at eps, then the repair loop. */
static erd_status simplify_and_repair(work *wk, double eps, erdp_edge_stats *stats)
{
    const uint32_t *s = ERDP_CHAIN_START(wk->c);
    uint32_t i, pass;
    erd_status st;
    /* The statistics describe the last tolerance tried. */
    stats->refinements = 0;
    stats->dropped_segments = 0;
    memset(wk->dropped, 0, wk->c->pix.len ? wk->c->pix.len : 1);
    for (i = 0; i < wk->c->n; i++)
        erdp_douglas_peucker(wk->dp_xy + 2 * (size_t)s[i], s[i + 1] - s[i], eps,
                             wk->keep + s[i], wk->stack);
    for (pass = 0; pass <= PSLG_REFINE_PASSES; pass++) {
        uint32_t changes;
        if ((st = collect(wk, NULL)) != ERD_OK || (st = find_conflicts(wk)) != ERD_OK)
            return st;
        if (wk->conflicts.len == 0)
            return ERD_OK;
        if ((st = resolve(wk, pass == PSLG_REFINE_PASSES, &stats->refinements,
                          &stats->dropped_segments, &changes)) != ERD_OK)
            return st;
    }
    /* The final pass dropped one segment of every conflict. */
    return collect(wk, NULL);
}

typedef struct chain_rank {
    double score;
    uint32_t chain;
} chain_rank;

static int rank_cmp(const void *pa, const void *pb)
{
    const chain_rank *a = pa, *b = pb;
    if (a->score != b->score)
        return a->score < b->score ? -1 : 1;
    return (a->chain > b->chain) - (a->chain < b->chain);
}

/* Budget step 2: drop whole chains, weakest (length x mean gradient) first,
 * until at most max_points points remain. */
static erd_status drop_weakest(work *wk, uint32_t max_points, erdp_edge_stats *stats)
{
    const erdp_chains *c = wk->c;
    const double *str = ERDP_CHAIN_STRENGTH(c);
    const seg *sg = wk->segs.data;
    uint32_t *refs, *seg_first, i, alive;
    uint8_t *chain_alive;
    chain_rank *rank;
    size_t k;
    erd_status st = ERD_OK;

    refs = erdp_calloc(wk->a, wk->pts.len ? wk->pts.len : 1, sizeof *refs);
    seg_first = erdp_malloc_array(wk->a, (size_t)c->n + 1, sizeof *seg_first);
    chain_alive = erdp_malloc(wk->a, c->n ? c->n : 1);
    rank = erdp_malloc_array(wk->a, c->n ? c->n : 1, sizeof *rank);
    if (refs == NULL || seg_first == NULL || chain_alive == NULL || rank == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    /* Segments are collected chain by chain: index their runs. */
    for (i = 0, k = 0; i <= c->n; i++) {
        while (k < wk->segs.len && sg[k].chain < i)
            k++;
        seg_first[i] = (uint32_t)k;
    }
    for (k = 0; k < wk->segs.len; k++) {
        refs[sg[k].p0]++;
        refs[sg[k].p1]++;
    }
    for (i = 0; i < c->n; i++) {
        rank[i].score = (double)chain_pixels(c, i) * str[i];
        rank[i].chain = i;
        chain_alive[i] = 1;
    }
    qsort(rank, c->n, sizeof *rank, rank_cmp);
    alive = (uint32_t)wk->pts.len;
    for (i = 0; i < c->n && alive > max_points; i++) {
        uint32_t ch = rank[i].chain;
        chain_alive[ch] = 0;
        stats->dropped_chains++;
        for (k = seg_first[ch]; k < seg_first[ch + 1]; k++) {
            if (--refs[sg[k].p0] == 0)
                alive--;
            if (--refs[sg[k].p1] == 0)
                alive--;
        }
    }
    st = collect(wk, chain_alive);
done:
    erdp_free(wk->a, refs);
    erdp_free(wk->a, seg_first);
    erdp_free(wk->a, chain_alive);
    erdp_free(wk->a, rank);
    return st;
}

static erd_status emit(work *wk, erdp_pslg *out)
{
    const seg *sg = wk->segs.data;
    const uint32_t *pt = wk->pts.data;
    size_t i;
    out->npoints = 0;
    out->nsegs = 0;
    out->xy = erdp_malloc_array(wk->a, wk->pts.len ? 2 * wk->pts.len : 1, sizeof *out->xy);
    out->segs = erdp_malloc_array(wk->a, wk->segs.len ? 2 * wk->segs.len : 1, sizeof *out->segs);
    if (out->xy == NULL || out->segs == NULL) {
        erdp_pslg_free(out, wk->a);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < wk->pts.len; i++) {
        out->xy[2 * i] = (int32_t)(pt[i] % wk->w);
        out->xy[2 * i + 1] = (int32_t)(pt[i] / wk->w);
    }
    for (i = 0; i < wk->segs.len; i++) {
        out->segs[2 * i] = sg[i].p0;
        out->segs[2 * i + 1] = sg[i].p1;
    }
    out->npoints = (uint32_t)wk->pts.len;
    out->nsegs = (uint32_t)wk->segs.len;
    return ERD_OK;
}

static void work_free(work *wk)
{
    const erd_allocator *a = wk->a;
    erdp_free(a, wk->xy);
    erdp_free(a, wk->dp_xy);
    erdp_free(a, wk->keep);
    erdp_free(a, wk->dropped);
    erdp_free(a, wk->stack);
    erdp_free(a, wk->point_of);
    erdp_free(a, wk->mark);
    erdp_vec_free(&wk->pts, a);
    erdp_vec_free(&wk->segs, a);
    erdp_vec_free(&wk->bucket_start, a);
    erdp_vec_free(&wk->bucket_items, a);
    erdp_vec_free(&wk->conflicts, a);
}

erd_status erdp_pslg_build(const erdp_chains *c, uint32_t w, uint32_t h,
                           const erdp_edge_params *p, uint32_t max_points,
                           const erd_allocator *a, erdp_pslg *out,
                           erdp_edge_stats *stats)
{
    work wk;
    size_t npix = c->pix.len, i, nlat = (size_t)w * h;
    const uint32_t *pix = ERDP_CHAIN_PIX(c), *placed = ERDP_CHAIN_PLACED(c);
    double eps = p->dp_eps;
    erd_status st;

    memset(&wk, 0, sizeof wk);
    wk.c = c;
    wk.w = w;
    wk.h = h;
    wk.a = a;
    erdp_vec_init(&wk.pts, sizeof(uint32_t));
    erdp_vec_init(&wk.segs, sizeof(seg));
    erdp_vec_init(&wk.bucket_start, sizeof(uint32_t));
    erdp_vec_init(&wk.bucket_items, sizeof(uint32_t));
    erdp_vec_init(&wk.conflicts, sizeof(uint32_t));
    wk.xy = erdp_malloc_array(a, npix ? 2 * npix : 1, sizeof *wk.xy);
    wk.dp_xy = erdp_malloc_array(a, npix ? 2 * npix : 1, sizeof *wk.dp_xy);
    wk.keep = erdp_malloc(a, npix ? npix : 1);
    wk.dropped = erdp_malloc(a, npix ? npix : 1);
    wk.stack = erdp_malloc_array(a, npix ? 2 * npix : 1, sizeof *wk.stack);
    wk.point_of = erdp_malloc_array(a, nlat, sizeof *wk.point_of);
    if (wk.xy == NULL || wk.dp_xy == NULL || wk.keep == NULL || wk.dropped == NULL || wk.stack == NULL ||
        wk.point_of == NULL) {
        work_free(&wk);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < npix; i++) {
        uint32_t q = c->placed.len == npix ? placed[i] : pix[i];
        uint32_t d = p->side == ERDP_SIDE_OWNER_CHAIN ? q : pix[i];
        wk.dp_xy[2 * i] = (int32_t)(d % w);
        wk.dp_xy[2 * i + 1] = (int32_t)(d / w);
        wk.xy[2 * i] = (int32_t)(q % w);
        wk.xy[2 * i + 1] = (int32_t)(q / w);
    }
    for (i = 0; i < nlat; i++)
        wk.point_of[i] = NO_POINT;

    /* Budget step 1: grow the tolerance while over budget, then bisect
     * between the last tolerance over budget and the first within it, so
     * that the budget is used rather than undershot by a whole growth step
     * (more polyline vertices measured better, see the branch notes). */
    if ((st = simplify_and_repair(&wk, eps, stats)) != ERD_OK)
        goto fail;
    stats->points_unbudgeted = (uint32_t)wk.pts.len;
    if (wk.pts.len > max_points && eps < p->dp_eps_max) {
        double lo = eps;
        int k, current = 1; /* the state holds the result of eps */
        while (wk.pts.len > max_points && eps < p->dp_eps_max) {
            lo = eps;
            eps *= p->dp_eps_growth;
            if (eps > p->dp_eps_max)
                eps = p->dp_eps_max;
            if ((st = simplify_and_repair(&wk, eps, stats)) != ERD_OK)
                goto fail;
        }
        if (wk.pts.len <= max_points) {
            for (k = 0; k < PSLG_BISECT_STEPS; k++) {
                double mid = 0.5 * (lo + eps);
                if ((st = simplify_and_repair(&wk, mid, stats)) != ERD_OK)
                    goto fail;
                if (wk.pts.len <= max_points) {
                    eps = mid;
                    current = 1;
                } else {
                    lo = mid;
                    current = 0;
                }
            }
            if (!current && (st = simplify_and_repair(&wk, eps, stats)) != ERD_OK)
                goto fail;
        }
    }
    stats->eps_used = eps;
    /* Budget step 2. */
    if (wk.pts.len > max_points && (st = drop_weakest(&wk, max_points, stats)) != ERD_OK)
        goto fail;
    if ((st = emit(&wk, out)) != ERD_OK)
        goto fail;
    work_free(&wk);
    return ERD_OK;
fail:
    work_free(&wk);
    return st;
}

void erdp_pslg_free(erdp_pslg *g, const erd_allocator *a)
{
    erd_allocator ra;
    if (g == NULL)
        return;
    if (erdp_allocator_resolve(a, &ra) == ERD_OK) {
        erdp_free(&ra, g->xy);
        erdp_free(&ra, g->segs);
    }
    g->xy = NULL;
    g->segs = NULL;
    g->npoints = g->nsegs = 0;
}
