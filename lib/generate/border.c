/*
 * Border caps (border.h).
 *
 * Chains of the edge detector that reach the image border end on it, one
 * vertex per chain: on lena and camera at 2 % about 23 polyline ends lay on
 * row 511, most of the cap of 30 there, in texture that has no edge along
 * the border. A chain that ends one vertex earlier keeps its edge where it
 * matters and leaves the border to the points.
 */
#include <math.h>
#include <string.h>

#include "generate/border.h"

uint32_t erdp_border_cap(uint32_t n, uint32_t across)
{
    double lim = across > 0 ? 3.0 * (double)n / (double)across : 8.0;
    return (uint32_t)floor(lim > 8.0 ? lim : 8.0);
}

/* Bit l set when (x, y) lies on border line l (rows 0, H-1, columns 0, W-1). */
static unsigned lines_of(int32_t x, int32_t y, uint32_t w, uint32_t h)
{
    return (y == 0 ? 1u : 0u) | ((uint32_t)y == h - 1 ? 2u : 0u) | (x == 0 ? 4u : 0u) |
           ((uint32_t)x == w - 1 ? 8u : 0u);
}

erd_status erdp_pslg_trim_border(erdp_pslg *g, uint32_t w, uint32_t h, uint32_t n,
                                 const erd_allocator *a)
{
    uint32_t cap[4], count[4] = {2, 2, 2, 2}, *deg, *map, p, s, k, np = 0, ns = 0, l;
    uint8_t *gone_s;
    int any = 0;
    if (g == NULL || g->npoints == 0 || w < 3 || h < 3)
        return ERD_OK;
    cap[0] = cap[1] = erdp_border_cap(n, h);
    cap[2] = cap[3] = erdp_border_cap(n, w);
    for (p = 0; p < g->npoints; p++) {
        unsigned b = lines_of(g->xy[2 * (size_t)p], g->xy[2 * (size_t)p + 1], w, h);
        for (l = 0; l < 4; l++)
            count[l] += (b >> l) & 1u;
    }
    for (l = 0; l < 4; l++)
        any |= count[l] > cap[l];
    if (!any)
        return ERD_OK;
    deg = erdp_calloc(a, g->npoints, sizeof *deg);
    map = erdp_malloc_array(a, g->npoints, sizeof *map);
    gone_s = erdp_calloc(a, (size_t)g->nsegs + 1, 1);
    if (deg == NULL || map == NULL || gone_s == NULL) {
        erdp_free(a, deg);
        erdp_free(a, map);
        erdp_free(a, gone_s);
        return ERD_E_NOMEM;
    }
    for (s = 0; s < 2 * g->nsegs; s++)
        deg[g->segs[s]]++;
    /* the last segments first: a chain end on a line over its cap goes */
    for (s = g->nsegs; s-- > 0;)
        for (k = 0; k < 2; k++) {
            uint32_t q = g->segs[2 * (size_t)s + k], o = g->segs[2 * (size_t)s + 1 - k];
            unsigned b = lines_of(g->xy[2 * (size_t)q], g->xy[2 * (size_t)q + 1], w, h), ob;
            int over = 0;
            if (gone_s[s] || deg[q] != 1 || b == 0)
                continue;
            for (l = 0; l < 4; l++)
                over |= ((b >> l) & 1u) && count[l] > cap[l];
            if (!over)
                continue;
            gone_s[s] = 1;
            deg[q]--;
            deg[o]--;
            for (l = 0; l < 4; l++)
                count[l] -= (b >> l) & 1u;
            ob = lines_of(g->xy[2 * (size_t)o], g->xy[2 * (size_t)o + 1], w, h);
            if (deg[o] == 0)
                for (l = 0; l < 4; l++)
                    count[l] -= (ob >> l) & 1u;
            break;
        }
    /* compact: points with a segment left, then the segments */
    for (p = 0; p < g->npoints; p++) {
        map[p] = deg[p] > 0 ? np : UINT32_MAX;
        if (deg[p] > 0) {
            g->xy[2 * (size_t)np] = g->xy[2 * (size_t)p];
            g->xy[2 * (size_t)np + 1] = g->xy[2 * (size_t)p + 1];
            np++;
        }
    }
    for (s = 0; s < g->nsegs; s++)
        if (!gone_s[s]) {
            g->segs[2 * (size_t)ns] = map[g->segs[2 * (size_t)s]];
            g->segs[2 * (size_t)ns + 1] = map[g->segs[2 * (size_t)s + 1]];
            ns++;
        }
    g->npoints = np;
    g->nsegs = ns;
    erdp_free(a, deg);
    erdp_free(a, map);
    erdp_free(a, gone_s);
    return ERD_OK;
}
