/* The edge stage driver: parameters, the budget rule's size, and
 * erdp_extract_pslg (docs/algorithms.md 2). */
#include <math.h>
#include <string.h>

#include "analysis/edges_impl.h"

void erdp_edge_params_default(erdp_edge_params *p, uint32_t bits)
{
    if (bits < 1)
        bits = 1;
    if (bits > 16)
        bits = 16;
    memset(p, 0, sizeof *p);
    p->bits = bits;
    p->sigma = 1.5; /* measured: see polylines.h */
    p->high = ERDP_EDGE_HIGH_DEFAULT * (double)((1u << bits) - 1u);
    p->low_ratio = 0.4;
    p->min_chain = 10;
    p->dp_eps = 1.0;
    p->dp_eps_max = 1.0; /* no growth: measured better, see polylines.h */
    p->dp_eps_growth = 1.5;
    p->budget_fraction = 0.8;
    p->side = ERDP_SIDE_CENTRE; /* measured: see erdp_edge_side */
    p->colour = 0;
}

uint32_t erdp_pslg_budget(const erdp_edge_params *p, uint32_t n)
{
    double b = floor(p->budget_fraction * (double)n) - 4.0;
    if (!(b > 0.0))
        return 0;
    return b >= 4294967295.0 ? UINT32_MAX : (uint32_t)b;
}

static int params_valid(const erdp_edge_params *p)
{
    return p->bits >= 1 && p->bits <= 16 &&
           p->sigma >= 0.0 && p->sigma <= 100.0 &&
           p->high >= 0.0 && p->high <= 1e9 &&
           p->low_ratio >= 0.0 && p->low_ratio <= 1.0 &&
           p->dp_eps >= 0.0 && p->dp_eps <= 1e6 &&
           p->dp_eps_max >= p->dp_eps && p->dp_eps_max <= 1e6 &&
           p->dp_eps_growth > 1.0 && p->dp_eps_growth <= 100.0 &&
           p->budget_fraction >= 0.0 && p->budget_fraction <= 1.0 &&
           (p->side == ERDP_SIDE_CENTRE || p->side == ERDP_SIDE_OWNER ||
            p->side == ERDP_SIDE_OPPOSITE || p->side == ERDP_SIDE_OWNER_CHAIN);
}

erd_status erdp_extract_pslg(const erd_image *img, const erdp_edge_params *p,
                             uint32_t max_points, const erd_allocator *a,
                             erdp_pslg *out)
{
    return erdp_extract_pslg_ex(img, p, max_points, a, out, NULL);
}

static erd_status extract(const erd_image *img, const erdp_edge_params *p, uint32_t max_points,
                          const erd_allocator *a, erdp_pslg *out, erdp_edge_stats *stats,
                          uint32_t max_points2, erdp_pslg *out2);

erd_status erdp_extract_pslg_ex(const erd_image *img, const erdp_edge_params *p,
                                uint32_t max_points, const erd_allocator *a,
                                erdp_pslg *out, erdp_edge_stats *stats)
{
    return extract(img, p, max_points, a, out, stats, 0, NULL);
}

erd_status erdp_extract_pslg_pair(const erd_image *img, const erdp_edge_params *p,
                                  uint32_t max_points, uint32_t max_points2,
                                  const erd_allocator *a, erdp_pslg *out, erdp_pslg *out2)
{
    if (out2 == NULL)
        return ERD_E_INVALID_ARG;
    memset(out2, 0, sizeof *out2);
    return extract(img, p, max_points, a, out, NULL, max_points2, out2);
}

static erd_status extract(const erd_image *img, const erdp_edge_params *p, uint32_t max_points,
                          const erd_allocator *a, erdp_pslg *out, erdp_edge_stats *stats,
                          uint32_t max_points2, erdp_pslg *out2)
{
    erd_allocator ra;
    erdp_edge_stats local;
    erdp_gradient g;
    erdp_chains chains;
    uint8_t *map = NULL;
    uint32_t w, h, bits;
    size_t n;
    double scale, hi, lo;
    erd_status st;

    if (out != NULL)
        memset(out, 0, sizeof *out);
    if (stats == NULL)
        stats = &local;
    memset(stats, 0, sizeof *stats);
    if (img == NULL || p == NULL || out == NULL || !params_valid(p))
        return ERD_E_INVALID_ARG;
    if ((st = erdp_allocator_resolve(a, &ra)) != ERD_OK)
        return st;
    if (erd_image_channels(img) != 1)
        return ERD_E_UNSUPPORTED;
    w = erd_image_width(img);
    h = erd_image_height(img);
    bits = erd_image_bits(img);
    if (erdp_mul_overflow(w, h, &n) || n > UINT32_MAX / 2)
        return ERD_E_LIMIT;
    stats->eps_used = p->dp_eps;
    if (w < 2 || h < 2 || (max_points == 0 && max_points2 == 0))
        return ERD_OK; /* nothing to constrain: empty PSLG */

    /* Thresholds: step heights in p->bits units, rescaled to the image's
     * depth, times the detector's response to a unit step. */
    scale = (double)((1u << bits) - 1u) / (double)((1u << p->bits) - 1u);
    hi = p->high * scale * erdp_step_response(p->sigma);
    lo = p->low_ratio * hi;

    if ((st = erdp_gradient_compute(img, p->sigma, p->colour, &ra, &g)) != ERD_OK)
        return st;
    map = erdp_malloc(&ra, n);
    if (map == NULL) {
        erdp_gradient_free(&g, &ra);
        return ERD_E_NOMEM;
    }
    memset(&chains, 0, sizeof chains);
    st = erdp_canny(&g, lo, hi, &ra, map, &stats->nms_pixels, &stats->edge_pixels);
    if (st == ERD_OK)
        st = erdp_thin(map, w, h, &ra, &stats->thin_pixels);
    if (st == ERD_OK && (stats->bridged = erdp_bridge_gaps(map, w, h, g.mag)) > 0)
        st = erdp_thin(map, w, h, &ra, &stats->thin_pixels);
    if (st == ERD_OK)
        st = erdp_chains_trace(map, &g, &ra, &chains);
    erdp_free(&ra, map);
    if (st == ERD_OK) {
        stats->chains = chains.n;
        st = erdp_chains_prune(&chains, w, h, p->min_chain, &ra);
    }
    if (st == ERD_OK) {
        stats->kept_chains = chains.n;
        st = erdp_chains_place(&chains, &g, p->side, &ra);
    }
    erdp_gradient_free(&g, &ra); /* 12 bytes a pixel, not needed by the polylines */
    if (st == ERD_OK && max_points > 0)
        st = erdp_pslg_build(&chains, w, h, p, max_points, &ra, out, stats);
    if (st == ERD_OK && out2 != NULL && max_points2 > 0) {
        erdp_edge_stats s2;
        memset(&s2, 0, sizeof s2);
        st = erdp_pslg_build(&chains, w, h, p, max_points2, &ra, out2, &s2);
        if (st != ERD_OK)
            erdp_pslg_free(out, &ra);
    }
    erdp_chains_free(&chains, &ra);
    if (st != ERD_OK)
        memset(out, 0, sizeof *out);
    return st;
}
