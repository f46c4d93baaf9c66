/* Chains (docs/algorithms.md 2.5): classify thinned curve pixels by the
 * crossing number, trace chains from endpoints and junctions, then the
 * closed loops that remain, and prune short spurs and fragments. */
#include <string.h>

#include "analysis/edges_impl.h"

/* A regular pixel becomes PIX_DONE once a chain has taken it (one byte a
 * pixel for the class and the visit). */
enum { PIX_NONE = 0, PIX_REGULAR = 1, PIX_NODE = 2, PIX_DONE = 3 };

/* Neighbour scan order: 4-neighbours first, so a curve is followed along
 * its staircase rather than cut across. */
static const int nb_dx[8] = {0, 1, 0, -1, 1, 1, -1, -1};
static const int nb_dy[8] = {-1, 0, 1, 0, -1, 1, 1, -1};

typedef struct tracer {
    uint8_t *type;
    uint32_t w, h;
    const erdp_gradient *g;
    const erd_allocator *a;
    erdp_chains *c;
} tracer;

static int neighbour(const tracer *t, uint32_t p, int k, uint32_t *out)
{
    int64_t x = (int64_t)(p % t->w) + nb_dx[k], y = (int64_t)(p / t->w) + nb_dy[k];
    if (x < 0 || y < 0 || x >= t->w || y >= t->h)
        return 0;
    *out = (uint32_t)((size_t)y * t->w + (size_t)x);
    return 1;
}

static erd_status push_pix(tracer *t, uint32_t p)
{
    return erdp_vec_push(&t->c->pix, t->a, &p);
}

/* Close the chain begun at offset `from` in c->pix. */
static erd_status end_chain(tracer *t, size_t from)
{
    erdp_chains *c = t->c;
    const uint32_t *pix = ERDP_CHAIN_PIX(c);
    double sum = 0.0, mean;
    uint32_t off;
    size_t i;
    erd_status st;
    for (i = from; i < c->pix.len; i++)
        sum += t->g->mag[pix[i]];
    mean = sum / (double)(c->pix.len - from);
    off = (uint32_t)c->pix.len;
    st = erdp_vec_push(&c->strength, t->a, &mean);
    if (st == ERD_OK)
        st = erdp_vec_push(&c->start, t->a, &off);
    if (st == ERD_OK)
        c->n++;
    return st;
}

/* Next pixel after cur: a node other than `start` (which ends the chain),
 * else an unvisited regular pixel, else `start` itself when the chain has
 * at least 3 pixels (a loop through a node or a closed loop). Returns 0 at a
 * dead end. */
static int next_pixel(const tracer *t, uint32_t cur, uint32_t prev, uint32_t start,
                      size_t len, uint32_t *out)
{
    uint32_t q;
    int k, start_adjacent = 0;
    for (k = 0; k < 8; k++)
        if (neighbour(t, cur, k, &q) && q != prev && q != start && t->type[q] == PIX_NODE) {
            *out = q;
            return 1;
        }
    for (k = 0; k < 8; k++) {
        if (!neighbour(t, cur, k, &q) || q == prev)
            continue;
        if (q == start)
            start_adjacent = 1;
        else if (t->type[q] == PIX_REGULAR) {
            *out = q;
            return 1;
        }
    }
    if (start_adjacent && len >= 3) {
        *out = start;
        return 1;
    }
    return 0;
}

/* Follow regular pixels from `first` (already pushed after `start`) until a
 * node, the start again, or a dead end. Bounded by the pixel count. */
static erd_status follow(tracer *t, uint32_t start, uint32_t first, size_t from)
{
    uint32_t prev = start, cur = first, next;
    size_t steps, limit = (size_t)t->w * t->h;
    erd_status st;
    for (steps = 0; steps < limit; steps++) {
        if (t->type[cur] == PIX_NODE || (cur == start && steps > 0))
            break;
        if (!next_pixel(t, cur, prev, start, t->c->pix.len - from, &next))
            break;
        if ((st = push_pix(t, next)) != ERD_OK)
            return st;
        if (t->type[next] == PIX_REGULAR)
            t->type[next] = PIX_DONE;
        prev = cur;
        cur = next;
    }
    return end_chain(t, from);
}

erd_status erdp_chains_trace(uint8_t *map, const erdp_gradient *g, const erd_allocator *a,
                             erdp_chains *c)
{
    uint32_t w = g->w, h = g->h, x, y, zero = 0;
    size_t n = (size_t)w * h, i;
    uint8_t *type = map, *held;
    tracer t;
    erd_status st = ERD_OK;

    memset(c, 0, sizeof *c);
    erdp_vec_init(&c->start, sizeof(uint32_t));
    erdp_vec_init(&c->pix, sizeof(uint32_t));
    erdp_vec_init(&c->strength, sizeof(double));
    erdp_vec_init(&c->placed, sizeof(uint32_t));
    if ((st = erdp_vec_push(&c->start, a, &zero)) != ERD_OK)
        return st;
    /* The classes replace the map's pixels: a row's wait in `held` until
     * the row below has read the row above them for the last time. */
    held = erdp_malloc_array(a, 2 * (size_t)w, 1);
    if (held == NULL) {
        erdp_chains_free(c, a);
        return ERD_E_NOMEM;
    }
    for (y = 0; y < h; y++) {
        uint8_t *row = held + (size_t)(y & 1u) * w;
        for (x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            unsigned cn;
            row[x] = PIX_NONE;
            if (!map[p])
                continue;
            cn = erdp_crossing_number(map, w, h, x, y);
            /* Isolated pixels (A = 0) carry no curve. */
            row[x] = cn == 0 ? PIX_NONE : cn == 2 ? PIX_REGULAR : PIX_NODE;
        }
        if (y > 0)
            memcpy(map + (size_t)(y - 1) * w, held + (size_t)((y - 1) & 1u) * w, w);
    }
    if (h > 0)
        memcpy(map + (size_t)(h - 1) * w, held + (size_t)((h - 1) & 1u) * w, w);
    erdp_free(a, held);
    t.type = type;
    t.w = w;
    t.h = h;
    t.g = g;
    t.a = a;
    t.c = c;

    /* Chains leaving every node, in raster order. */
    for (i = 0; i < n && st == ERD_OK; i++) {
        int k;
        if (type[i] != PIX_NODE)
            continue;
        for (k = 0; k < 8 && st == ERD_OK; k++) {
            uint32_t q;
            size_t from = c->pix.len;
            if (!neighbour(&t, (uint32_t)i, k, &q))
                continue;
            if (type[q] == PIX_NODE && q > i) {
                /* Adjacent nodes: a two-pixel link (kept or pruned below). */
                if ((st = push_pix(&t, (uint32_t)i)) == ERD_OK &&
                    (st = push_pix(&t, q)) == ERD_OK)
                    st = end_chain(&t, from);
            } else if (type[q] == PIX_REGULAR) {
                type[q] = PIX_DONE;
                if ((st = push_pix(&t, (uint32_t)i)) == ERD_OK &&
                    (st = push_pix(&t, q)) == ERD_OK)
                    st = follow(&t, (uint32_t)i, q, from);
            }
        }
    }
    /* What is left are closed loops (or fragments without nodes). */
    for (i = 0; i < n && st == ERD_OK; i++) {
        uint32_t next;
        size_t from = c->pix.len;
        if (type[i] != PIX_REGULAR)
            continue;
        type[i] = PIX_DONE;
        if ((st = push_pix(&t, (uint32_t)i)) != ERD_OK)
            break;
        if (!next_pixel(&t, (uint32_t)i, (uint32_t)i, (uint32_t)i, 1, &next)) {
            st = end_chain(&t, from);
            continue;
        }
        if ((st = push_pix(&t, next)) != ERD_OK)
            break;
        if (type[next] == PIX_REGULAR)
            type[next] = PIX_DONE;
        st = follow(&t, (uint32_t)i, next, from);
    }
    if (st != ERD_OK)
        erdp_chains_free(c, a);
    return st;
}

void erdp_chains_free(erdp_chains *c, const erd_allocator *a)
{
    erdp_vec_free(&c->start, a);
    erdp_vec_free(&c->pix, a);
    erdp_vec_free(&c->strength, a);
    erdp_vec_free(&c->placed, a);
    c->n = 0;
}

/* Pixels of chain i, counting a loop's repeated pixel once. */
static uint32_t chain_length(const erdp_chains *c, uint32_t i)
{
    const uint32_t *s = ERDP_CHAIN_START(c), *pix = ERDP_CHAIN_PIX(c);
    uint32_t len = s[i + 1] - s[i];
    if (len >= 2 && pix[s[i]] == pix[s[i + 1] - 1])
        len--;
    return len;
}

erd_status erdp_chains_prune(erdp_chains *c, uint32_t w, uint32_t h,
                             uint32_t min_len, const erd_allocator *a)
{
    uint32_t *s = ERDP_CHAIN_START(c), *pix = ERDP_CHAIN_PIX(c);
    double *str = ERDP_CHAIN_STRENGTH(c);
    uint8_t *deg, *drop;
    uint32_t i, kept, round;
    size_t out;

    deg = erdp_calloc(a, (size_t)w * h, 1);
    drop = erdp_calloc(a, c->n ? c->n : 1, 1);
    if (deg == NULL || drop == NULL) {
        erdp_free(a, deg);
        erdp_free(a, drop);
        return ERD_E_NOMEM;
    }
    /* Dropping a spur can leave a new one behind; a few rounds suffice
     * (the removed spurs are short), and each round is bounded. */
    for (round = 0; round < 4; round++) {
        int changed = 0;
        memset(deg, 0, (size_t)w * h);
        for (i = 0; i < c->n; i++) {
            uint32_t first = pix[s[i]], last = pix[s[i + 1] - 1];
            if (drop[i] || first == last)
                continue;
            if (deg[first] < 255) deg[first]++;
            if (deg[last] < 255) deg[last]++;
        }
        for (i = 0; i < c->n; i++) {
            uint32_t first = pix[s[i]], last = pix[s[i + 1] - 1];
            int free_end;
            if (drop[i] || chain_length(c, i) >= min_len)
                continue;
            free_end = first == last || deg[first] <= 1 || deg[last] <= 1;
            if (free_end) {
                drop[i] = 1;
                changed = 1;
            }
        }
        if (!changed)
            break;
    }
    /* Compact in place, keeping the order. */
    out = 0;
    kept = 0;
    for (i = 0; i < c->n; i++) {
        uint32_t b = s[i], e = s[i + 1], j;
        if (drop[i])
            continue;
        s[kept] = (uint32_t)out;
        str[kept] = str[i];
        for (j = b; j < e; j++)
            pix[out++] = pix[j];
        kept++;
    }
    s[kept] = (uint32_t)out;
    c->n = kept;
    c->start.len = (size_t)kept + 1;
    c->pix.len = out;
    c->strength.len = kept;
    erdp_free(a, deg);
    erdp_free(a, drop);
    return ERD_OK;
}
