/* Placement of the chains relative to the two sides of each edge.
 *
 * Why: a pixel exactly on a constrained segment belongs to the face on the
 * side of p + eps*(1, eps) (formats/raster.md 3): the +x side of a
 * non-horizontal segment, the +y side of a horizontal one. The NMS pixel sits
 * on the transition, on whichever side of the sub-pixel edge its gradient
 * peak happens to fall, so with the chains left in place about half of the
 * on-edge pixels are scored against the other side's value. Moving every
 * chain pixel to the lattice point just on the owning side of the sub-pixel
 * edge makes the on-edge pixel's own value belong to the face that owns it.
 *
 * The sub-pixel edge position along the owner direction w (the unit gradient
 * oriented towards +x, or +y for near-horizontal edges) is the vertex of the
 * parabola through G(p - w), G(p), G(p + w). If it lies on the +w side of p,
 * p is on the wrong side and moves one 8-neighbour step along w. The move is
 * a function of the pixel alone, so shared junction pixels move alike.
 *
 * With ERDP_SIDE_OWNER, Douglas-Peucker still runs on the chains as traced
 * and only the geometry uses the moved pixels: the per-pixel moves jitter by
 * a pixel where the parabola vertex changes side, and simplifying the moved
 * chains (ERDP_SIDE_OWNER_CHAIN) spends vertices on that jitter. */
#include <math.h>

#include "analysis/edges_impl.h"

/* |gx| below this fraction of |gy|: treat the edge as horizontal (its
 * segments are then mostly exactly horizontal, owned from +y). */
#define SIDE_HORIZONTAL_SLOPE 0.25

static int clamp_step(double v)
{
    double r = floor(v * 1.4142135623730951 + 0.5);
    return r > 1.0 ? 1 : r < -1.0 ? -1 : (int)r;
}

static uint32_t place(const erdp_gradient *g, uint32_t p, int opposite)
{
    uint32_t x = p % g->w, y = p / g->w;
    double G = g->mag[p], ux, uy, s, gp, gm, den, delta;
    int dx, dy;
    int64_t nx, ny;
    if (!(G > 0.0))
        return p;
    ux = g->gx[p] / G;
    uy = g->gy[p] / G;
    if (fabs(ux) < SIDE_HORIZONTAL_SLOPE * fabs(uy))
        s = uy > 0.0 ? 1.0 : -1.0;
    else
        s = ux > 0.0 ? 1.0 : -1.0;
    if (opposite)
        s = -s;
    ux *= s;
    uy *= s;
    gp = erdp_mag_at(g, (double)x + ux, (double)y + uy);
    gm = erdp_mag_at(g, (double)x - ux, (double)y - uy);
    den = 2.0 * G - gp - gm;
    delta = den > 0.0 ? 0.5 * (gp - gm) / den : 0.0;
    if (!(delta > 0.0))
        return p;
    dx = clamp_step(ux);
    dy = clamp_step(uy);
    nx = (int64_t)x + dx;
    ny = (int64_t)y + dy;
    if (nx < 0 || ny < 0 || nx >= g->w || ny >= g->h)
        return p;
    return (uint32_t)((size_t)ny * g->w + (size_t)nx);
}

erd_status erdp_chains_place(erdp_chains *c, const erdp_gradient *g, erdp_edge_side side,
                             const erd_allocator *a)
{
    const uint32_t *pix = ERDP_CHAIN_PIX(c);
    uint32_t *out;
    size_t j;
    erd_status st;
    c->placed.len = 0;
    if (side == ERDP_SIDE_CENTRE)
        return ERD_OK;
    if ((st = erdp_vec_reserve(&c->placed, a, c->pix.len ? c->pix.len : 1)) != ERD_OK)
        return st;
    out = ERDP_CHAIN_PLACED(c);
    for (j = 0; j < c->pix.len; j++)
        out[j] = place(g, pix[j], side == ERDP_SIDE_OPPOSITE);
    c->placed.len = c->pix.len;
    return ERD_OK;
}
