/* Non-maximum suppression and hysteresis (docs/algorithms.md 2.2, 2.3). */
#include <math.h>

#include "analysis/edges_impl.h"

double erdp_mag_at(const erdp_gradient *g, double fx, double fy)
{
    double maxx = (double)(g->w - 1), maxy = (double)(g->h - 1), tx, ty;
    uint32_t x0, y0, x1, y1;
    const float *m = g->mag;
    if (fx < 0.0) fx = 0.0;
    if (fy < 0.0) fy = 0.0;
    if (fx > maxx) fx = maxx;
    if (fy > maxy) fy = maxy;
    x0 = (uint32_t)fx;
    y0 = (uint32_t)fy;
    x1 = x0 + 1 < g->w ? x0 + 1 : x0;
    y1 = y0 + 1 < g->h ? y0 + 1 : y0;
    tx = fx - (double)x0;
    ty = fy - (double)y0;
    return (1.0 - ty) * ((1.0 - tx) * m[(size_t)y0 * g->w + x0] + tx * m[(size_t)y0 * g->w + x1]) +
           ty * ((1.0 - tx) * m[(size_t)y1 * g->w + x0] + tx * m[(size_t)y1 * g->w + x1]);
}

/* p is a maximum along its gradient direction d: G(p) >= G(p - d) and
 * G(p) > G(p + d). The asymmetric test keeps exactly one pixel of a
 * two-pixel plateau (an ideal step between two pixels). */
static int is_max(const erdp_gradient *g, uint32_t x, uint32_t y)
{
    size_t p = (size_t)y * g->w + x;
    double G = g->mag[p], ux, uy;
    if (!(G > 0.0))
        return 0;
    ux = g->gx[p] / G;
    uy = g->gy[p] / G;
    return G >= erdp_mag_at(g, (double)x - ux, (double)y - uy) &&
           G > erdp_mag_at(g, (double)x + ux, (double)y + uy);
}

erd_status erdp_canny(const erdp_gradient *g, double lo, double hi,
                      const erd_allocator *a, uint8_t *map,
                      uint32_t *nms_count, uint32_t *edge_count)
{
    uint32_t w = g->w, h = g->h, x, y, nms = 0, edges = 0;
    size_t n = (size_t)w * h, i;
    erdp_vec stack; /* grows with the walk, a fraction of the candidates */
    erd_status st = ERD_OK;

    /* 1: NMS maximum above the low threshold (candidate); 2: edge. */
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            map[p] = 0;
            /* Only pixels above the low threshold can become edges: test
             * the (costlier) maximum condition on those alone. */
            if (g->mag[p] >= lo && is_max(g, x, y)) {
                nms++;
                map[p] = 1;
            }
        }

    erdp_vec_init(&stack, sizeof(uint32_t));
    /* Grow 8-connected from every strong pixel through candidates; each
     * pixel is pushed at most once (it is marked 2 when pushed). */
    for (i = 0; i < n && st == ERD_OK; i++) {
        uint32_t seed = (uint32_t)i;
        if (map[i] != 1 || g->mag[i] < hi)
            continue;
        map[i] = 2;
        st = erdp_vec_push(&stack, a, &seed);
        while (st == ERD_OK && stack.len > 0) {
            uint32_t q = ((const uint32_t *)stack.data)[--stack.len], qx = q % w, qy = q / w;
            int dx, dy;
            edges++;
            for (dy = -1; dy <= 1; dy++)
                for (dx = -1; dx <= 1; dx++) {
                    int64_t nx = (int64_t)qx + dx, ny = (int64_t)qy + dy;
                    uint32_t r;
                    if (nx < 0 || ny < 0 || nx >= w || ny >= h)
                        continue;
                    r = (uint32_t)((size_t)ny * w + (size_t)nx);
                    if (map[r] == 1 && st == ERD_OK) {
                        map[r] = 2;
                        st = erdp_vec_push(&stack, a, &r);
                    }
                }
        }
    }
    erdp_vec_free(&stack, a);
    if (st != ERD_OK)
        return st;
    for (i = 0; i < n; i++)
        map[i] = map[i] == 2;
    *nms_count = nms;
    *edge_count = edges;
    return ERD_OK;
}
