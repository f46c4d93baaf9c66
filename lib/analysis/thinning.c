/* Thinning to one-pixel-wide 8-connected curves (docs/algorithms.md 2.4)
 * and the crossing number used to classify curve pixels (step 6).
 *
 * Method: repeated raster-order passes that delete every "simple" pixel
 * (deleting it changes neither the 8-connected components of the curves nor
 * the 4-connected components of the background, Yokoi connectivity number
 * 1) that has at least two neighbours (so curve ends are kept). This removes
 * 2-pixel-thick spots and the redundant corner pixels of staircases while
 * preserving loops and junctions. */
#include "analysis/edges_impl.h"

/* Ring order N, NE, E, SE, S, SW, W, NW. */
static const int ring_dx[8] = {0, 1, 1, 1, 0, -1, -1, -1};
static const int ring_dy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};

static void ring(const uint8_t *map, uint32_t w, uint32_t h, uint32_t x, uint32_t y,
                 int v[8])
{
    int i;
    for (i = 0; i < 8; i++) {
        int64_t nx = (int64_t)x + ring_dx[i], ny = (int64_t)y + ring_dy[i];
        v[i] = nx >= 0 && ny >= 0 && nx < w && ny < h &&
               map[(size_t)ny * w + (size_t)nx] != 0;
    }
}

unsigned erdp_crossing_number(const uint8_t *map, uint32_t w, uint32_t h,
                              uint32_t x, uint32_t y)
{
    int v[8], i;
    unsigned a = 0;
    ring(map, w, h, x, y, v);
    for (i = 0; i < 8; i++)
        a += !v[i] && v[(i + 1) & 7];
    return a;
}

/* Yokoi's 8-connectivity number: sum over the 4-neighbours k of
 * (1-x_k) - (1-x_k)(1-x_k+1)(1-x_k+2). With the ring starting at N, the
 * 4-neighbours are the even positions. */
static int deletable(const uint8_t *map, uint32_t w, uint32_t h, uint32_t x, uint32_t y)
{
    int v[8], i, b = 0, conn = 0;
    ring(map, w, h, x, y, v);
    for (i = 0; i < 8; i++)
        b += v[i];
    if (b < 2)
        return 0;
    for (i = 0; i < 8; i += 2) {
        int n0 = !v[i], n1 = !v[(i + 1) & 7], n2 = !v[(i + 2) & 7];
        conn += n0 - n0 * n1 * n2;
    }
    return conn == 1;
}

erd_status erdp_thin(uint8_t *map, uint32_t w, uint32_t h,
                     const erd_allocator *a, uint32_t *count)
{
    size_t n = (size_t)w * h, i, len = 0, pass;
    uint32_t *list;
    int changed = 1;

    for (i = 0; i < n; i++)
        len += map[i] != 0;
    list = erdp_malloc_array(a, len ? len : 1, sizeof *list);
    if (list == NULL)
        return ERD_E_NOMEM;
    len = 0;
    for (i = 0; i < n; i++)
        if (map[i])
            list[len++] = (uint32_t)i;

    /* Every pass that changes something deletes a pixel: at most len passes. */
    for (pass = 0; changed && pass <= len; pass++) {
        size_t j, kept = 0;
        changed = 0;
        for (j = 0; j < len; j++) {
            uint32_t p = list[j];
            if (deletable(map, w, h, p % w, p / w)) {
                map[p] = 0;
                changed = 1;
            } else {
                list[kept++] = p;
            }
        }
        len = kept;
    }
    erdp_free(a, list);
    *count = (uint32_t)len;
    return ERD_OK;
}

/* 1 if q is 8-adjacent to p or to one of p's curve neighbours: then p and q
 * are on one curve locally and the gap between them is not a gap. */
static int near_curve(const uint8_t *map, uint32_t w, uint32_t h, uint32_t px, uint32_t py,
                      uint32_t qx, uint32_t qy)
{
    int dx, dy;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            int64_t nx = (int64_t)px + dx, ny = (int64_t)py + dy;
            int64_t ex, ey;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h || !map[(size_t)ny * w + (size_t)nx])
                continue;
            ex = nx - (int64_t)qx;
            ey = ny - (int64_t)qy;
            if (ex >= -1 && ex <= 1 && ey >= -1 && ey <= 1)
                return 1;
        }
    return 0;
}

uint32_t erdp_bridge_gaps(uint8_t *map, uint32_t w, uint32_t h, const float *mag)
{
    uint32_t x, y, bridged = 0;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int dx, dy, done = 0;
            if (!map[(size_t)y * w + x] || erdp_crossing_number(map, w, h, x, y) != 1)
                continue;
            for (dy = -2; dy <= 2 && !done; dy++)
                for (dx = -2; dx <= 2 && !done; dx++) {
                    int64_t qx = (int64_t)x + dx, qy = (int64_t)y + dy;
                    int64_t mx[2], my[2];
                    size_t m0, m1, m;
                    if ((dx > -2 && dx < 2 && dy > -2 && dy < 2) || qx < 0 || qy < 0 ||
                        qx >= w || qy >= h || !map[(size_t)qy * w + (size_t)qx] ||
                        erdp_crossing_number(map, w, h, (uint32_t)qx, (uint32_t)qy) != 1 ||
                        near_curve(map, w, h, x, y, (uint32_t)qx, (uint32_t)qy))
                        continue;
                    /* The two lattice points adjacent to both ends (one when
                     * the offset is straight or diagonal). */
                    mx[0] = (int64_t)x + (dx > 0) - (dx < 0);
                    my[0] = (int64_t)y + (dy > 0) - (dy < 0);
                    mx[1] = (int64_t)x + dx / 2;
                    my[1] = (int64_t)y + dy / 2;
                    m0 = (size_t)my[0] * w + (size_t)mx[0];
                    m1 = (size_t)my[1] * w + (size_t)mx[1];
                    m = mag[m1] > mag[m0] ? m1 : m0;
                    map[m] = 1;
                    bridged++;
                    done = 1;
                }
        }
    return bridged;
}
