/* The validator: every structural invariant and the perturbed Delaunay
 * condition, O(n) (plus the length of the inserted constraints). */
#include "geometry/cdt_impl.h"

#define BAD(...) erdp_fail(err, ERD_E_INTERNAL, __VA_ARGS__)

static int on_border(const erd_cdt *c, uint32_t v)
{
    return c->vxy[v].x == 0 || c->vxy[v].y == 0 || c->vxy[v].x == c->w - 1 ||
           c->vxy[v].y == c->h - 1;
}

/* Both endpoints on one side of the rectangle: the edge lies on the hull. */
static int hull_edge(const erd_cdt *c, uint32_t a, uint32_t b)
{
    const erdp_cdt_xy *p = &c->vxy[a], *q = &c->vxy[b];
    return (p->x == 0 && q->x == 0) || (p->y == 0 && q->y == 0) ||
           (p->x == c->w - 1 && q->x == c->w - 1) || (p->y == c->h - 1 && q->y == c->h - 1);
}

static erd_status validate_line(const erd_cdt *c, erd_error *err)
{
    uint32_t v, len = c->w > c->h ? c->w : c->h, i, used = 0;
    if (c->nt != 0 || c->ncons != 0)
        return BAD("degenerate domain has triangles or constraints");
    if (c->nv < 1 || c->vxy[0].x != 0 || c->vxy[0].y != 0)
        return BAD("vertex 0 is not the corner (0, 0)");
    if (len > 1 && (c->nv < 2 || c->vxy[1].x != c->w - 1 || c->vxy[1].y != c->h - 1))
        return BAD("vertex 1 is not the far end of the line");
    for (v = 0; v < c->nv; v++) {
        uint32_t pos = c->h == 1 ? c->vxy[v].x : c->vxy[v].y;
        if (c->vxy[v].x >= c->w || c->vxy[v].y >= c->h || c->line[pos] != v)
            return BAD("vertex %u is out of the domain or not indexed", (unsigned)v);
    }
    for (i = 0; i < len; i++)
        used += c->line[i] != ERD_NONE;
    if (used != c->nv)
        return BAD("line index has %u entries for %u vertices", (unsigned)used, (unsigned)c->nv);
    return ERD_OK;
}

/* Constrained edge leaving a along the direction a->b (collinear, forward),
 * or ERD_NONE. */
static uint32_t next_on_segment(const erd_cdt *c, uint32_t a, uint32_t b)
{
    uint32_t h = c->vedge[a], start, guard;
    int64_t dx = (int64_t)c->vxy[b].x - c->vxy[a].x, dy = (int64_t)c->vxy[b].y - c->vxy[a].y;
    /* Visit every edge leaving a: spoke h, and for a fan's last triangle also
     * the reverse of its edge (v[i+2], a). Rotating clockwise first makes
     * the fan complete. */
    for (guard = 0; guard <= c->nt; guard++) {
        uint32_t in = CDTP_TW(c, h) & CDTP_HMASK;
        if (in == CDTP_HNONE)
            break;
        h = erdp_cdt_next(in);
        if (h == c->vedge[a])
            break;
    }
    start = h;
    for (guard = 0; guard <= c->nt; guard++) {
        uint32_t cand[2], k, w;
        cand[0] = h;
        cand[1] = ERD_NONE;
        w = CDTP_TW(c, erdp_cdt_prev(h));
        if ((w & CDTP_HMASK) == CDTP_HNONE)
            cand[1] = erdp_cdt_prev(h); /* the hull edge entering a */
        for (k = 0; k < 2; k++) {
            uint32_t e = cand[k], r;
            int64_t ex, ey;
            if (e == ERD_NONE || !(CDTP_TW(c, e) & CDTP_CFLAG))
                continue;
            r = k == 0 ? CDTP_HV(c, erdp_cdt_next(e)) : CDTP_HV(c, e);
            ex = (int64_t)c->vxy[r].x - c->vxy[a].x;
            ey = (int64_t)c->vxy[r].y - c->vxy[a].y;
            if (ex * dy - ey * dx == 0 && ex * dx + ey * dy > 0)
                return r;
        }
        w &= CDTP_HMASK;
        if (w == CDTP_HNONE || w == start)
            break;
        h = w;
    }
    return ERD_NONE;
}

erd_status erd_cdt_validate(const erd_cdt *cdt, erd_error *err)
{
    const erd_cdt *c = cdt;
    uint32_t t, v, i, nhull = 0, ncons = 0;
    uint64_t area = 0, stars = 0;
    size_t s;
    if (cdt == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL triangulation");
    if (c->degenerate)
        return validate_line(c, err);
    if (c->nv < 4)
        return BAD("fewer than 4 vertices");
    if (c->vxy[0].x != 0 || c->vxy[0].y != 0 || c->vxy[1].x != c->w - 1 || c->vxy[1].y != 0 ||
        c->vxy[2].x != c->w - 1 || c->vxy[2].y != c->h - 1 || c->vxy[3].x != 0 ||
        c->vxy[3].y != c->h - 1)
        return BAD("vertices 0..3 are not the domain corners");
    for (v = 0; v < c->nv; v++) {
        uint32_t h = c->vedge[v];
        if (c->vxy[v].x >= c->w || c->vxy[v].y >= c->h)
            return BAD("vertex %u lies outside the domain", (unsigned)v);
        if (h >= 3u * c->nt || CDTP_HV(c, h) != v)
            return BAD("vertex %u: its half-edge %u does not leave it", (unsigned)v, (unsigned)h);
        nhull += (uint32_t)on_border(c, v);
    }
    for (t = 0; t < c->nt; t++) {
        int64_t o;
        for (i = 0; i < 3; i++)
            if (CDTP_V(c, t, i) >= c->nv)
                return BAD("triangle %u has a bad vertex id", (unsigned)t);
        o = erdp_cdt_orient(c, CDTP_V(c, t, 0), CDTP_V(c, t, 1), CDTP_V(c, t, 2));
        if (o <= 0)
            return BAD("triangle %u is not positively oriented", (unsigned)t);
        area += (uint64_t)o;
        for (i = 0; i < 3; i++) {
            uint32_t h = 3u * t + i, w = CDTP_TW(c, h), g = w & CDTP_HMASK;
            uint32_t a = CDTP_HV(c, h), b = CDTP_HV(c, erdp_cdt_next(h));
            if (w & CDTP_CFLAG)
                ncons += (g == CDTP_HNONE || g > h) ? 1u : 0u;
            if (g == CDTP_HNONE) {
                if (!hull_edge(c, a, b))
                    return BAD("half-edge %u has no twin but is not on the border", (unsigned)h);
                continue;
            }
            if (hull_edge(c, a, b))
                return BAD("border half-edge %u has a twin", (unsigned)h);
            if (g >= 3u * c->nt || (CDTP_TW(c, g) & CDTP_HMASK) != h)
                return BAD("half-edge %u: twin %u does not point back", (unsigned)h, (unsigned)g);
            if ((CDTP_TW(c, g) & CDTP_CFLAG) != (w & CDTP_CFLAG))
                return BAD("edge %u-%u constrained on one side only", (unsigned)a, (unsigned)b);
            if (CDTP_HV(c, g) != b || CDTP_HV(c, erdp_cdt_next(g)) != a)
                return BAD("half-edge %u and its twin do not share reversed vertices",
                           (unsigned)h);
            if (!(w & CDTP_CFLAG) && g > h) {
                uint32_t dv = CDTP_HV(c, erdp_cdt_prev(g)), pv = CDTP_HV(c, erdp_cdt_prev(h));
                int in1 = erdp_cdt_in_circle(c, t, dv), in2 = erdp_cdt_in_circle(c, g / 3u, pv);
                if (in1 != in2)
                    return BAD("perturbed incircle disagrees across edge %u-%u", (unsigned)a,
                               (unsigned)b);
                if (in1)
                    return BAD("edge %u-%u is not (perturbed) Delaunay", (unsigned)a,
                               (unsigned)b);
            }
        }
    }
    if (area != 2u * (uint64_t)(c->w - 1) * (c->h - 1))
        return BAD("triangles do not tile the domain (area %llu)", (unsigned long long)area);
    if ((uint64_t)c->nt != 2u * (uint64_t)c->nv - nhull - 2u)
        return BAD("%u triangles for %u vertices (%u on the border)", (unsigned)c->nt,
                   (unsigned)c->nv, (unsigned)nhull);
    if (ncons != c->ncons)
        return BAD("%u constrained edges flagged, %u counted", (unsigned)ncons,
                   (unsigned)c->ncons);
    for (v = 0; v < c->nv; v++) {
        uint32_t n = 0;
        erd_status st = erd_cdt_vertex_star(c, v, NULL, 0, &n);
        if (st != ERD_OK && st != ERD_E_BUFFER_TOO_SMALL)
            return BAD("vertex %u: star does not close", (unsigned)v);
        stars += n;
    }
    if (stars != 3u * (uint64_t)c->nt)
        return BAD("stars cover %llu corners, expected %llu", (unsigned long long)stars,
                   3ull * c->nt);
    for (s = 0; s + 1 < c->segs.len; s += 2) {
        uint32_t a = c->segs.a[s], b = c->segs.a[s + 1], cur = a, guard;
        for (guard = 0; cur != b && guard < c->nv; guard++) {
            cur = next_on_segment(c, cur, b);
            if (cur == ERD_NONE)
                return BAD("constraint %u-%u is not covered by constrained edges",
                           (unsigned)a, (unsigned)b);
        }
        if (cur != b)
            return BAD("constraint %u-%u: coverage walk did not end", (unsigned)a, (unsigned)b);
    }
    if (c->grid != NULL) {
        size_t k, n = (size_t)c->gw * c->gh;
        for (k = 0; k < n; k++) {
            uint32_t g = c->grid[k];
            if (g == ERD_NONE)
                continue;
            if (g >= c->nv || (size_t)(c->vxy[g].y >> c->gshift) * c->gw +
                                      (c->vxy[g].x >> c->gshift) != k)
                return BAD("bucket cell %lu names vertex %u outside it", (unsigned long)k,
                           (unsigned)g);
        }
    }
    return ERD_OK;
}
