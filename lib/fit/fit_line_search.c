/* ERDED wedge values (docs/algorithms.md 8.2): phi at the largest-MMSODD lattice
 * point on the ray that bisects the wedge, at distance 1..1.5 from v. Uses
 * doubles (not normative) in a fixed, deterministic order. */
#include <math.h>

#include "fit/fit.h"

/* The map's value at (x, y): from the whole map, or made by c->mm_source. */
static erd_status map_value(erdp_fit_ctx *c, const float *map, uint32_t x, uint32_t y, float *v)
{
    if (map != NULL) {
        *v = map[(size_t)y * c->mesh->width + x];
        return ERD_OK;
    }
    return c->mm_source->at(c->mm_source->ctx, x, y, v);
}

erd_status erdp_line_search_wedge(erdp_fit_ctx *c, const float *map, uint32_t k, double *u)
{
    const erd_mesh *m = c->mesh;
    uint32_t v = m->wedge_vert[k], from = m->wedge_from[k], to = m->wedge_to[k];
    const double two_pi = 6.283185307179586476925286766559;
    double vx = m->vxy[2 * (size_t)v], vy = m->vxy[2 * (size_t)v + 1], t1, t2, delta, th, ux, uy;
    int32_t cx[6], cy[6];
    int n = 0, i, best = -1;
    float vbest = 0.0f;
    if (from == ERD_NONE || to == ERD_NONE || (map == NULL && c->mm_source == NULL)) {
        *u = erdp_fit_phi_v(c, v);
        return ERD_OK;
    }
    t1 = atan2((double)m->vxy[2 * (size_t)from + 1] - vy, (double)m->vxy[2 * (size_t)from] - vx);
    t2 = atan2((double)m->vxy[2 * (size_t)to + 1] - vy, (double)m->vxy[2 * (size_t)to] - vx);
    delta = fmod(t2 - t1 + 2.0 * two_pi, two_pi);
    if (delta <= 0.0)
        delta += two_pi;
    th = t1 + 0.5 * delta;
    ux = cos(th);
    uy = sin(th);
    for (i = 0; i <= 5; i++) {
        double t = 1.0 + 0.1 * i;
        int32_t px = (int32_t)floor(vx + t * ux + 0.5), py = (int32_t)floor(vy + t * uy + 0.5);
        int j, dup = 0;
        if (px < 0 || py < 0 || px >= (int32_t)m->width || py >= (int32_t)m->height ||
            (px == (int32_t)vx && py == (int32_t)vy))
            continue;
        for (j = 0; j < n; j++)
            if (cx[j] == px && cy[j] == py)
                dup = 1;
        if (dup)
            continue;
        cx[n] = px;
        cy[n] = py;
        n++;
    }
    for (i = 0; i < n; i++) {
        float vi;
        erd_status st = map_value(c, map, (uint32_t)cx[i], (uint32_t)cy[i], &vi);
        if (st != ERD_OK)
            return st;
        /* strict > keeps the smaller t on ties */
        if (best < 0 || vi > vbest) {
            best = i;
            vbest = vi;
        }
    }
    *u = best < 0 ? erdp_fit_phi_v(c, v)
                  : (double)c->img[(size_t)cy[best] * m->width + (size_t)cx[best]];
    return ERD_OK;
}

erd_status erdp_fit_line_search(erdp_fit_ctx *c, double *u)
{
    const erd_mesh *m = c->mesh;
    const float *map = NULL;
    uint32_t k;
    /* the caller's map, else its source, else one made here */
    erd_status st = c->mmsodd == NULL && c->mm_source != NULL ? ERD_OK : erdp_fit_mmsodd(c, &map);
    if (st != ERD_OK)
        return st;
    if (map == NULL && c->mm_source == NULL && m->nmulti > 0)
        return erdp_mesh_fail(c->mesh, ERD_E_UNSUPPORTED, "fit: the line search needs an MMSODD map");
    for (k = 0; k < m->nwedges; k++) {
        uint32_t v = m->wedge_vert[k];
        if (!c->vert_multi[v])
            u[k] = erdp_fit_phi_v(c, v);
        else if ((st = erdp_line_search_wedge(c, map, k, &u[k])) != ERD_OK)
            return st;
    }
    return ERD_OK;
}
