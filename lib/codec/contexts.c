/* Context modelling shared by the payload encoder and decoder. */
#include <string.h>

#include "codec/contexts.h"
#include "util/util.h"

void erdp_models_init(erdp_models *m)
{
    int i, j, c;
    erdp_eg_init(&m->vertices);
    erdp_eg_init(&m->step);
    erdp_eg_init(&m->polylines);
    erdp_eg_init(&m->start);
    erdp_eg_init(&m->segments);
    erdp_bits_init(&m->closed, 1);
    erdp_eg_init(&m->length);
    for (j = 0; j < 2; j++)
        for (i = 0; i < ERDP_RING_CLASSES; i++)
            erdp_signed_init(&m->ring[j][i]);
    erdp_bits_init(m->occ, ERDP_OCC_CTX);
    erdp_eg_init(&m->grid_size);
    erdp_eg_init(&m->threshold);
    erdp_eg_init(&m->fix_count);
    erdp_eg_init(&m->fix_gap);
    for (i = 0; i < ERDP_LEVEL_CLASSES; i++)
        erdp_signed_init(&m->level[i]);
    for (i = 0; i < ERDP_VAL_CLASSES; i++)
        erdp_signed_init(&m->value[i]);
    for (c = 0; c < ERDP_MAX_CHANNELS - 1; c++)
        for (j = 0; j < ERDP_CROSS_CLASSES; j++)
            for (i = 0; i < ERDP_VAL_CLASSES; i++)
                erdp_signed_init(&m->cvalue[c][j][i]);
}

/* ---------------------------------------------------------- grid levels */

uint32_t erdp_level_predict(const uint8_t *level, uint32_t gw, uint32_t cx, uint32_t cy,
                            int *cls)
{
    uint32_t a, b, c, lo, hi, act;
    *cls = ERDP_LEVEL_CLASSES - 1;
    if (cy == 0)
        return cx == 0 ? ERDP_GRID_MAX_LEVEL / 2 : level[cx - 1];
    if (cx == 0)
        return level[(size_t)(cy - 1) * gw];
    a = level[(size_t)cy * gw + cx - 1];
    b = level[(size_t)(cy - 1) * gw + cx];
    c = level[(size_t)(cy - 1) * gw + cx - 1];
    act = (a > c ? a - c : c - a) + (b > c ? b - c : c - b);
    *cls = act == 0 ? 0 : act <= 3 ? 1 : 2;
    lo = a < b ? a : b;
    hi = a < b ? b : a;
    if (c >= hi)
        return lo;
    if (c <= lo)
        return hi;
    return a + b - c;
}

/* ------------------------------------------------------------ polylines */

int erdp_ring_class(uint32_t len)
{
    if (len <= 2)
        return (int)len - 1;
    if (len <= 4)
        return 2;
    return len <= 8 ? 3 : 4;
}

uint32_t erdp_ring_index(int32_t dx, int32_t dy, uint32_t len)
{
    int32_t L = (int32_t)len;
    if (dx == L && dy > -L)
        return (uint32_t)(dy + L - 1);
    if (dy == L && dx < L)
        return (uint32_t)(2 * L + (L - 1 - dx));
    if (dx == -L && dy < L)
        return (uint32_t)(4 * L + (L - 1 - dy));
    return (uint32_t)(6 * L + (dx + L - 1));
}

void erdp_ring_point(uint32_t len, uint32_t r, int32_t *dx, int32_t *dy)
{
    int32_t L = (int32_t)len;
    int32_t o = (int32_t)(r % (2 * len));
    switch (r / (2 * len)) {
    case 0: *dx = L; *dy = o - L + 1; break;
    case 1: *dx = L - 1 - o; *dy = L; break;
    case 2: *dx = -L; *dy = L - 1 - o; break;
    default: *dx = o - L + 1; *dy = -L; break;
    }
}

/* sign(a) * round(|a| * len / lp), halves away from zero. */
static int32_t scale_coord(int32_t a, uint32_t len, uint32_t lp)
{
    uint64_t m = (uint64_t)(a < 0 ? -(int64_t)a : a);
    int32_t q = (int32_t)((2 * m * len + lp) / (2 * (uint64_t)lp));
    return a < 0 ? -q : q;
}

uint32_t erdp_ring_predict(int32_t pdx, int32_t pdy, uint32_t len)
{
    uint32_t ax = (uint32_t)(pdx < 0 ? -pdx : pdx), ay = (uint32_t)(pdy < 0 ? -pdy : pdy);
    uint32_t lp = ax > ay ? ax : ay;
    if (lp == 0)
        return erdp_ring_index(0, (int32_t)len, len);
    return erdp_ring_index(scale_coord(pdx, len, lp), scale_coord(pdy, len, lp), len);
}

int32_t erdp_ring_offset(uint32_t r, uint32_t pred, uint32_t n)
{
    uint32_t d = (r + n - pred) % n;
    return d > n / 2 ? (int32_t)d - (int32_t)n : (int32_t)d;
}

uint32_t erdp_ring_apply(uint32_t pred, int32_t off, uint32_t n)
{
    int64_t r = ((int64_t)pred + off) % (int64_t)n;
    return (uint32_t)(r < 0 ? r + n : r);
}

/* The near marks: squares of two radii around the segment points. */
static const struct near_ring {
    int32_t r;
    uint8_t bit;
} near_rings[2] = {{ERDP_NEAR_RADIUS, ERDP_SITE_NEAR}, {ERDP_NEAR1_RADIUS, ERDP_SITE_NEAR1}};

/* Mark the rectangle [x0, x1] x [y0, y1], clipped to the lattice. */
static void mark_rect(uint8_t *map, uint32_t w, uint32_t h, int32_t x0, int32_t x1,
                      int32_t y0, int32_t y1, uint8_t bit)
{
    int32_t x, y;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > (int32_t)w - 1) x1 = (int32_t)w - 1;
    if (y1 > (int32_t)h - 1) y1 = (int32_t)h - 1;
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++)
            map[(size_t)y * w + (size_t)x] |= bit;
}

static void mark_squares(uint8_t *map, uint32_t w, uint32_t h, int32_t cx, int32_t cy)
{
    int k;
    for (k = 0; k < 2; k++) {
        int32_t r = near_rings[k].r;
        mark_rect(map, w, h, cx - r, cx + r, cy - r, cy + r, near_rings[k].bit);
    }
}

void erdp_mark_near(uint8_t *map, uint32_t width, uint32_t height, int32_t ax, int32_t ay,
                    int32_t bx, int32_t by, uint64_t *budget)
{
    int32_t dx = bx - ax, dy = by - ay;
    uint32_t adx = (uint32_t)(dx < 0 ? -dx : dx), ady = (uint32_t)(dy < 0 ? -dy : dy);
    uint32_t len = adx > ady ? adx : ady, i;
    if ((uint64_t)len + 1 > *budget) {
        *budget = 0;
        return;
    }
    *budget -= (uint64_t)len + 1;
    /* Consecutive points differ by at most 1 in each coordinate, so the
     * square of a point adds to its predecessor's only the leading column
     * (x moved) and the leading row (y moved): marking those gives the same
     * union of squares with a fifth of the writes. */
    mark_squares(map, width, height, ax, ay);
    {
        /* Point i is (ax, ay) + sign * floor((2|d|i + len) / (2 len)) per
         * coordinate (scale_coord), stepped exactly without a division: the
         * remainders grow by 2|d| <= 2 len, so each quotient moves by 0 or 1. */
        int32_t px = ax, py = ay, sx = dx < 0 ? -1 : 1, sy = dy < 0 ? -1 : 1;
        uint32_t rx = len, ry = len, two = 2 * len;
        for (i = 1; i <= len; i++) {
            int32_t x = px, y = py;
            int k;
            rx += 2 * adx;
            ry += 2 * ady;
            if (rx >= two) {
                rx -= two;
                x += sx;
            }
            if (ry >= two) {
                ry -= two;
                y += sy;
            }
            for (k = 0; k < 2; k++) {
                int32_t r = near_rings[k].r;
                uint8_t bit = near_rings[k].bit;
                if (x != px) {
                    int32_t ex = x + (x > px ? r : -r);
                    mark_rect(map, width, height, ex, ex, y - r, y + r, bit);
                }
                if (y != py) {
                    int32_t ey = y + (y > py ? r : -r);
                    mark_rect(map, width, height, x - r, x + r, ey, ey, bit);
                }
            }
            px = x;
            py = y;
        }
    }
}

/* ------------------------------------------------------------ occupancy */

void erdp_occ_begin(erdp_occ_scan *s, const uint8_t *map, uint32_t width, uint32_t height,
                    uint32_t *work)
{
    int i;
    s->map = map;
    s->width = width;
    s->height = height;
    s->winrow = work;
    for (i = 0; i < ERDP_OCC_ROWS; i++) {
        s->list[i] = work + (size_t)(1 + i) * width;
        s->nlist[i] = 0;
    }
    s->rowmin = (uint8_t *)(work + (size_t)(1 + ERDP_OCC_ROWS) * width);
    memset(s->winrow, 0, (size_t)width * sizeof *s->winrow);
    s->row = map;
    s->cur = s->list[0];
    s->ncur = &s->nlist[0];
    s->y = 0;
    s->x = 0;
    s->rowc = 0;
    s->lastx = -65536;
}

/* The occupied sites of one row enter (add) or leave the rows above: each
 * changes the window sums of the columns within R of it. A row holds few
 * sites, so this is much cheaper than sliding a window over every column. */
static void window_update(erdp_occ_scan *s, const uint32_t *cols, uint32_t n, int add)
{
    uint32_t i, x, w = s->width;
    for (i = 0; i < n; i++) {
        uint32_t c = cols[i];
        uint32_t x0 = c > ERDP_OCC_RADIUS ? c - ERDP_OCC_RADIUS : 0;
        uint32_t x1 = c + ERDP_OCC_RADIUS < w ? c + ERDP_OCC_RADIUS : w - 1;
        if (add)
            for (x = x0; x <= x1; x++)
                s->winrow[x]++;
        else
            for (x = x0; x <= x1; x++)
                s->winrow[x]--;
    }
}

void erdp_occ_row(erdp_occ_scan *s, uint32_t y)
{
    int32_t w = (int32_t)s->width, dx;
    uint32_t r, i;
    /* Rows y-R..y-1 form the window: row y-1 enters, row y-1-R leaves. Every
     * row before y was scanned to its end (a scan stops only when the map is
     * complete), so its list holds all its occupied columns. */
    if (y > 0) {
        uint32_t in = (y - 1) % ERDP_OCC_ROWS;
        window_update(s, s->list[in], s->nlist[in], 1);
        if (y >= 1 + ERDP_OCC_RADIUS) {
            uint32_t out = (y - 1 - ERDP_OCC_RADIUS) % ERDP_OCC_ROWS;
            window_update(s, s->list[out], s->nlist[out], 0);
        }
    }
    /* Distance to the nearest occupied site of the rows y-1..y-4 within the
     * band of columns, capped; those rows' sites are kept in small lists. */
    memset(s->rowmin, ERDP_OCC_DIST + 1, s->width);
    for (r = 1; r <= ERDP_OCC_DIST && r <= y; r++) {
        uint32_t slot = (y - r) % ERDP_OCC_ROWS;
        for (i = 0; i < s->nlist[slot]; i++) {
            int32_t cx = (int32_t)s->list[slot][i];
            for (dx = -ERDP_OCC_DIST; dx <= ERDP_OCC_DIST; dx++) {
                int32_t xx = cx + dx, adx = dx < 0 ? -dx : dx;
                int32_t d = adx > (int32_t)r ? adx : (int32_t)r;
                if (xx >= 0 && xx < w && d < s->rowmin[xx])
                    s->rowmin[xx] = (uint8_t)d;
            }
        }
    }
    s->cur = s->list[y % ERDP_OCC_ROWS];
    s->ncur = &s->nlist[y % ERDP_OCC_ROWS];
    *s->ncur = 0;
    s->row = s->map + (size_t)y * s->width;
    s->y = y;
    s->x = 0;
    s->rowc = 0;
    s->lastx = -65536;
}

/* ------------------------------------------------------ shared helpers */

uint32_t erdp_corners(uint32_t width, uint32_t height, uint32_t r[4])
{
    uint32_t cand[4], n = 0, i, j;
    cand[0] = 0;
    cand[1] = width - 1;
    cand[2] = (height - 1) * width + (width - 1);
    cand[3] = (height - 1) * width;
    /* Distinct ranks in increasing order. */
    for (i = 0; i < 4; i++) {
        int dup = 0;
        for (j = 0; j < n; j++)
            dup |= r[j] == cand[i];
        if (!dup)
            r[n++] = cand[i];
    }
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && r[j - 1] > r[j]; j--) {
            uint32_t t = r[j];
            r[j] = r[j - 1];
            r[j - 1] = t;
        }
    return n;
}

void erdp_mark_near_all(uint8_t *map, uint32_t width, uint32_t height,
                        const uint32_t *seg_ranks, size_t nseg)
{
    uint64_t budget = 4 * (uint64_t)width * height;
    size_t i;
    for (i = 0; i < nseg && budget > 0; i++) {
        uint32_t a = seg_ranks[2 * i], b = seg_ranks[2 * i + 1];
        erdp_mark_near(map, width, height, (int32_t)(a % width), (int32_t)(a / width),
                       (int32_t)(b % width), (int32_t)(b / width), &budget);
    }
}

uint32_t erdp_qmax(uint32_t bits, uint32_t step)
{
    uint32_t maxv = (1u << bits) - 1u;
    return (maxv + step / 2) / step;
}

/* ------------------------------------------------------------- channels */

uint32_t erdp_colour_tag(uint32_t channels)
{
    return channels >= 3 ? 1u : 0u;
}

uint32_t erdp_channel_group(uint32_t channels, uint32_t c)
{
    if (c == 0)
        return 0;
    if (channels == 2 || c == 3)
        return 2;
    return 1;
}
