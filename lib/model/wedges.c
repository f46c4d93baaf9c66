/* Wedges of every vertex from its CCW star (formats/raster.md, "Wedges").
 *
 * The fan of vertex v is walked with the neighbour links: from corner i of
 * triangle t the next triangle counter-clockwise (positive orient sense) is
 * the one across edge (i+2)%3, i.e. across (v[i+2] -> v); the previous one is
 * across edge i. Boundary edges (constrained or hull) cut the fan into
 * wedges. Every walk is bounded by the vertex's corner count, so corrupt
 * input gives ERD_E_INTERNAL instead of a loop. */
#include <string.h>

#include "geometry/cdt_impl.h"
#include "model/wedges.h"

int erdp_dir_less(int64_t ax, int64_t ay, int64_t bx, int64_t by)
{
    /* half 0: angle in [0, pi), half 1: [pi, 2pi) */
    int ha = !(ay > 0 || (ay == 0 && ax > 0));
    int hb = !(by > 0 || (by == 0 && bx > 0));
    if (ha != hb)
        return ha < hb;
    return ax * by - ay * bx > 0;
}

/* Corners grouped by vertex (CSR): corners of v are cidx[cstart[v] ..
 * cstart[v+1]), each a half-edge id 3*t+i with tri_v[3t+i] == v. */
static erd_status corners_by_vertex(uint32_t nverts, uint32_t ntris, const uint32_t *tri_v,
                                    const erd_allocator *a, uint32_t **cstart_out,
                                    uint32_t **cidx_out)
{
    uint32_t *cstart, *cidx, *fill;
    size_t n = (size_t)ntris * 3, k;
    cstart = erdp_calloc(a, (size_t)nverts + 1, sizeof *cstart);
    cidx = erdp_malloc_array(a, n ? n : 1, sizeof *cidx);
    fill = erdp_malloc_array(a, (size_t)nverts + 1, sizeof *fill);
    if (cstart == NULL || cidx == NULL || fill == NULL) {
        erdp_free(a, cstart);
        erdp_free(a, cidx);
        erdp_free(a, fill);
        return ERD_E_NOMEM;
    }
    for (k = 0; k < n; k++) {
        if (tri_v[k] >= nverts) {
            erdp_free(a, cstart);
            erdp_free(a, cidx);
            erdp_free(a, fill);
            return ERD_E_INVALID_ARG;
        }
        cstart[tri_v[k] + 1]++;
    }
    for (k = 0; k < nverts; k++)
        cstart[k + 1] += cstart[k];
    memcpy(fill, cstart, ((size_t)nverts + 1) * sizeof *fill);
    for (k = 0; k < n; k++)
        cidx[fill[tri_v[k]]++] = (uint32_t)k;
    erdp_free(a, fill);
    *cstart_out = cstart;
    *cidx_out = cidx;
    return ERD_OK;
}

erd_status erdp_match_neighbours(uint32_t nverts, uint32_t ntris, const uint32_t *tri_v,
                                 const erd_allocator *a, uint32_t *nbr)
{
    uint32_t *cstart, *cidx;
    size_t n = (size_t)ntris * 3, h;
    erd_status st = corners_by_vertex(nverts, ntris, tri_v, a, &cstart, &cidx);
    if (st != ERD_OK)
        return st;
    for (h = 0; h < n; h++)
        nbr[h] = ERD_NONE;
    for (h = 0; h < n && st == ERD_OK; h++) {
        uint32_t t = (uint32_t)(h / 3), i = (uint32_t)(h % 3);
        uint32_t va = tri_v[h], vb = tri_v[3 * t + (i + 1) % 3], k;
        /* the twin runs vb -> va: a corner at vb whose next vertex is va */
        for (k = cstart[vb]; k < cstart[vb + 1]; k++) {
            uint32_t c = cidx[k], ct = c / 3, ci = c % 3;
            if (tri_v[3 * ct + (ci + 1) % 3] != va)
                continue;
            if (nbr[h] != ERD_NONE)
                st = ERD_E_INVALID_ARG; /* non-manifold edge */
            nbr[h] = ct;
        }
        /* the same directed edge twice means inconsistent orientation */
        for (k = cstart[va]; k < cstart[va + 1] && st == ERD_OK; k++) {
            uint32_t c = cidx[k];
            if (c != h && tri_v[3 * (c / 3) + (c % 3 + 1) % 3] == vb)
                st = ERD_E_INVALID_ARG;
        }
    }
    erdp_free(a, cstart);
    erdp_free(a, cidx);
    return st;
}

/* Index of the corner of triangle t at vertex v, or 3. */
static uint32_t corner_of(const uint32_t *tri_v, uint32_t t, uint32_t v)
{
    uint32_t i;
    for (i = 0; i < 3; i++)
        if (tri_v[3 * t + i] == v)
            return i;
    return 3;
}

void erdp_wedges_free(erdp_wedges *w, const erd_allocator *a)
{
    erdp_free(a, w->vert_wfirst);
    erdp_free(a, w->wedge_vert);
    erdp_free(a, w->wedge_from);
    erdp_free(a, w->wedge_to);
    erdp_free(a, w->corner_w);
    memset(w, 0, sizeof *w);
}

/* Scratch for one vertex's fan, sized by the largest corner count. */
typedef struct fan {
    uint32_t *corner; /* k half-edge ids in CCW order */
    uint32_t *edge_end; /* k+1: other endpoint of e_j (e_j precedes corner j) */
    uint8_t *bound;   /* k+1: e_j is a boundary edge */
    uint32_t *starts; /* positions j where a wedge begins */
} fan;

/* Walk the fan of v starting anywhere; fills f and reports hull-ness.
 * Returns the fan size, or UINT32_MAX if the links are inconsistent. */
static uint32_t walk_fan(uint32_t v, uint32_t any_corner, uint32_t deg, const uint32_t *tri_v,
                         const uint32_t *nbr, const uint8_t *tri_cons, fan *f, int *hull)
{
    uint32_t t = any_corner / 3, i = any_corner % 3, steps, k = 0;
    /* clockwise to the hull edge leaving v, or once around */
    *hull = 0;
    for (steps = 0; steps < deg; steps++) {
        uint32_t p = nbr[3 * t + i];
        if (p == ERD_NONE) {
            *hull = 1;
            break;
        }
        t = p;
        i = corner_of(tri_v, t, v);
        if (i == 3)
            return UINT32_MAX;
        if (3 * t + i == any_corner)
            break;
    }
    if (steps == deg && !*hull)
        return UINT32_MAX;
    /* counter-clockwise collection */
    for (k = 0; k < deg; k++) {
        uint32_t ip = (i + 2) % 3, nx;
        f->corner[k] = 3 * t + i;
        /* e_k: the edge leaving v towards v[i+1]; it is shared with corner
         * k-1 (or is the hull edge when k == 0 on a hull vertex) */
        f->edge_end[k] = tri_v[3 * t + (i + 1) % 3];
        f->bound[k] = (uint8_t)((tri_cons != NULL && (tri_cons[t] >> i) & 1u) ||
                                nbr[3 * t + i] == ERD_NONE);
        nx = nbr[3 * t + ip];
        if (nx == ERD_NONE) {
            if (!*hull || k + 1 != deg)
                return UINT32_MAX;
            f->edge_end[k + 1] = tri_v[3 * t + ip];
            f->bound[k + 1] = 1;
            return deg;
        }
        t = nx;
        i = corner_of(tri_v, t, v);
        if (i == 3)
            return UINT32_MAX;
    }
    if (*hull || 3 * t + i != f->corner[0])
        return UINT32_MAX;
    return deg;
}

/* The wedge starts of a walked fan into f->starts: for a hull vertex e_0
 * and every interior boundary edge e_1..e_{k-1}; for an interior vertex
 * every constrained edge, but only when there are at least two of them.
 * Returns their number, 0 for a single wedge. */
static uint32_t fan_starts(fan *f, uint32_t deg, int hull)
{
    uint32_t j, ns = 0;
    for (j = 0; j < deg; j++)
        if (f->bound[j])
            f->starts[ns++] = j;
    return !hull && ns < 2 ? 0 : ns;
}

/* Canonical numbering of a fan with ns >= 1 starts (formats/raster.md 2):
 * wedge 0 begins at the start edge of smallest angle; each corner sees the
 * last start at or before it (cyclically), numbered from `total` into
 * corner_w. Returns the position in starts of wedge 0. */
static uint32_t fan_number(const fan *f, uint32_t ns, uint32_t deg, uint32_t v,
                           const int32_t *xy, uint32_t total, uint32_t *corner_w)
{
    uint32_t j, first = 0, pos = ns - 1;
    for (j = 1; j < ns; j++) {
        uint32_t e1 = f->edge_end[f->starts[j]], e0 = f->edge_end[f->starts[first]];
        if (erdp_dir_less((int64_t)xy[2 * e1] - xy[2 * v], (int64_t)xy[2 * e1 + 1] - xy[2 * v + 1],
                          (int64_t)xy[2 * e0] - xy[2 * v], (int64_t)xy[2 * e0 + 1] - xy[2 * v + 1]))
            first = j;
    }
    for (j = 0; j < deg; j++) {
        if (pos + 1 < ns && f->starts[pos + 1] == j)
            pos++;
        else if (j == f->starts[0])
            pos = 0;
        corner_w[f->corner[j]] = total + (pos + ns - first) % ns;
    }
    return first;
}

/* The bounding edges of wedge j (canonical) of a numbered fan: the other
 * ends of the boundary edges it begins and ends at. */
static void fan_bounds(const fan *f, uint32_t ns, uint32_t deg, int hull, uint32_t first,
                       uint32_t j, uint32_t *from, uint32_t *to)
{
    uint32_t s = (first + j) % ns;
    *from = f->edge_end[f->starts[s]];
    if (s + 1 < ns)
        *to = f->edge_end[f->starts[s + 1]];
    else
        *to = hull ? f->edge_end[deg] : f->edge_end[f->starts[0]];
}

erd_status erdp_wedges_build(uint32_t nverts, const int32_t *xy, uint32_t ntris,
                             const uint32_t *tri_v, const uint32_t *nbr,
                             const uint8_t *tri_cons, const erd_allocator *a,
                             erdp_wedges *w)
{
    uint32_t *cstart = NULL, *cidx = NULL, maxdeg = 0, v, total = 0;
    erdp_vec wv, wf, wt;
    fan f;
    erd_status st;
    size_t n3 = (size_t)ntris * 3;

    memset(w, 0, sizeof *w);
    memset(&f, 0, sizeof f);
    erdp_vec_init(&wv, sizeof(uint32_t));
    erdp_vec_init(&wf, sizeof(uint32_t));
    erdp_vec_init(&wt, sizeof(uint32_t));
    st = corners_by_vertex(nverts, ntris, tri_v, a, &cstart, &cidx);
    if (st != ERD_OK)
        return st;
    for (v = 0; v < nverts; v++)
        if (cstart[v + 1] - cstart[v] > maxdeg)
            maxdeg = cstart[v + 1] - cstart[v];
    w->vert_wfirst = erdp_malloc_array(a, (size_t)nverts + 1, sizeof(uint32_t));
    w->corner_w = erdp_malloc_array(a, n3 ? n3 : 1, sizeof(uint32_t));
    f.corner = erdp_malloc_array(a, (size_t)maxdeg + 1, sizeof(uint32_t));
    f.edge_end = erdp_malloc_array(a, (size_t)maxdeg + 2, sizeof(uint32_t));
    f.bound = erdp_malloc_array(a, (size_t)maxdeg + 2, 1);
    f.starts = erdp_malloc_array(a, (size_t)maxdeg + 2, sizeof(uint32_t));
    if (w->vert_wfirst == NULL || w->corner_w == NULL || f.corner == NULL ||
        f.edge_end == NULL || f.bound == NULL || f.starts == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }

    for (v = 0; v < nverts && st == ERD_OK; v++) {
        uint32_t deg = cstart[v + 1] - cstart[v], ns, j, first;
        int hull = 0;
        w->vert_wfirst[v] = total;
        if (deg == 0) { /* isolated vertex (1-D domains): one wedge */
            uint32_t none = ERD_NONE;
            if (erdp_vec_push(&wv, a, &v) || erdp_vec_push(&wf, a, &none) ||
                erdp_vec_push(&wt, a, &none))
                st = ERD_E_NOMEM;
            total++;
            continue;
        }
        if (walk_fan(v, cidx[cstart[v]], deg, tri_v, nbr, tri_cons, &f, &hull) != deg) {
            st = ERD_E_INTERNAL;
            break;
        }
        ns = fan_starts(&f, deg, hull);
        if (ns == 0) {
            uint32_t none = ERD_NONE;
            for (j = 0; j < deg; j++)
                w->corner_w[f.corner[j]] = total;
            if (erdp_vec_push(&wv, a, &v) || erdp_vec_push(&wf, a, &none) ||
                erdp_vec_push(&wt, a, &none))
                st = ERD_E_NOMEM;
            total++;
            continue;
        }
        first = fan_number(&f, ns, deg, v, xy, total, w->corner_w);
        for (j = 0; j < ns && st == ERD_OK; j++) {
            uint32_t from, to;
            fan_bounds(&f, ns, deg, hull, first, j, &from, &to);
            if (erdp_vec_push(&wv, a, &v) || erdp_vec_push(&wf, a, &from) ||
                erdp_vec_push(&wt, a, &to))
                st = ERD_E_NOMEM;
        }
        total += ns;
        if (ns >= 2)
            w->nmulti++;
    }
    if (st != ERD_OK)
        goto done;
    w->vert_wfirst[nverts] = total;
    w->nwedges = total;
    w->wedge_vert = wv.data;
    w->wedge_from = wf.data;
    w->wedge_to = wt.data;
    wv.data = wf.data = wt.data = NULL;
done:
    erdp_free(a, cstart);
    erdp_free(a, cidx);
    erdp_free(a, f.corner);
    erdp_free(a, f.edge_end);
    erdp_free(a, f.bound);
    erdp_free(a, f.starts);
    erdp_vec_free(&wv, a);
    erdp_vec_free(&wf, a);
    erdp_vec_free(&wt, a);
    if (st != ERD_OK)
        erdp_wedges_free(w, a);
    return st;
}

/* ------------------------------------------------ straight from a CDT
 *
 * The same wedges as erdp_wedges_build, read from the triangulation's own
 * half-edges: each vertex's fan is walked from its outgoing half-edge by the
 * twin links (the next triangle counter-clockwise is across the edge
 * entering v), so no corner table is built and no corner is searched for.
 * The wedge arrays are sized once by the bound nverts + 2 * (constrained
 * edges): a vertex has at most one wedge more than its constrained edges. */

/* Grow the fan scratch to hold k + 2 entries. */
static erd_status fan_grow(fan *f, uint32_t *cap, uint32_t k, const erd_allocator *a)
{
    uint32_t n = *cap * 2u, *p;
    uint8_t *b;
    if (k + 2u <= *cap)
        return ERD_OK;
    if (n < k + 2u)
        n = k + 2u;
    if ((p = erdp_realloc_array(a, f->corner, n, sizeof *p)) == NULL)
        return ERD_E_NOMEM;
    f->corner = p;
    if ((p = erdp_realloc_array(a, f->edge_end, n, sizeof *p)) == NULL)
        return ERD_E_NOMEM;
    f->edge_end = p;
    if ((p = erdp_realloc_array(a, f->starts, n, sizeof *p)) == NULL)
        return ERD_E_NOMEM;
    f->starts = p;
    if ((b = erdp_realloc_array(a, f->bound, n, 1)) == NULL)
        return ERD_E_NOMEM;
    f->bound = b;
    *cap = n;
    return ERD_OK;
}

/* The fan of a CDT vertex from half-edge h0 counter-clockwise into f
 * (f->corner, edge_end and bound of each), until the hull (*hull = 1;
 * *last is the last corner's half-edge) or h0 again. ERD_E_INTERNAL when
 * the links do not close within nt steps, ERD_E_NOMEM. */
static erd_status cdt_fan(const erd_cdt *c, fan *f, uint32_t *cap, uint32_t h0, uint32_t nt,
                          const erd_allocator *a, uint32_t *deg, uint32_t *last, int *hull)
{
    uint32_t h = h0, guard;
    erd_status st;
    *deg = 0;
    *hull = 0;
    for (guard = 0; guard <= nt; guard++) {
        uint32_t nx;
        if (*deg + 2u > *cap && (st = fan_grow(f, cap, *deg, a)) != ERD_OK)
            return st;
        f->corner[*deg] = h;
        f->edge_end[*deg] = CDTP_HV(c, erdp_cdt_next(h));
        f->bound[*deg] = (uint8_t)((CDTP_TW(c, h) & CDTP_CFLAG) != 0 ||
                                   (CDTP_TW(c, h) & CDTP_HMASK) == CDTP_HNONE);
        (*deg)++;
        nx = CDTP_TW(c, erdp_cdt_prev(h)) & CDTP_HMASK;
        if (nx == CDTP_HNONE) {
            *hull = 1;
            *last = h;
            return ERD_OK;
        }
        h = nx;
        if (h == h0) {
            *last = h;
            return ERD_OK;
        }
    }
    return ERD_E_INTERNAL;
}


erd_status erdp_wedges_from_cdt(const erd_cdt *c, const int32_t *xy, const erd_allocator *a,
                                erdp_wedges *w)
{
    uint32_t nverts = c->nv, v, total = 0, cap = 64, nt = c->degenerate ? 0 : c->nt;
    size_t maxw = (size_t)nverts + 2u * (size_t)c->ncons + 1u, n3 = (size_t)nt * 3;
    fan f;
    uint8_t *nbound = NULL;
    erd_status st = ERD_OK;

    memset(w, 0, sizeof *w);
    memset(&f, 0, sizeof f);
    w->vert_wfirst = erdp_malloc_array(a, (size_t)nverts + 1, sizeof(uint32_t));
    w->wedge_vert = erdp_malloc_array(a, maxw, sizeof(uint32_t));
    w->wedge_from = erdp_malloc_array(a, maxw, sizeof(uint32_t));
    w->wedge_to = erdp_malloc_array(a, maxw, sizeof(uint32_t));
    w->corner_w = erdp_malloc_array(a, n3 ? n3 : 1, sizeof(uint32_t));
    f.corner = erdp_malloc_array(a, cap, sizeof(uint32_t));
    f.edge_end = erdp_malloc_array(a, cap, sizeof(uint32_t));
    f.bound = erdp_malloc_array(a, cap, 1);
    f.starts = erdp_malloc_array(a, cap, sizeof(uint32_t));
    if (w->vert_wfirst == NULL || w->wedge_vert == NULL || w->wedge_from == NULL ||
        w->wedge_to == NULL || w->corner_w == NULL || f.corner == NULL || f.edge_end == NULL ||
        f.bound == NULL || f.starts == NULL) {
        st = ERD_E_NOMEM;
        goto done;
    }
    if (nt > 0) {
        /* Most vertices are interior with fewer than two constrained edges:
         * one wedge and no fan to walk (fan_starts gives 0). Count each
         * vertex's constrained edges up to 2 (an interior edge has a
         * half-edge out of each end) and give hull vertices 2. */
        size_t h;
        if ((nbound = erdp_calloc(a, nverts, 1)) == NULL) {
            st = ERD_E_NOMEM;
            goto done;
        }
        for (h = 0; h < n3; h++) {
            uint32_t word = CDTP_TW(c, h), o = CDTP_HV(c, h);
            if (o >= nverts) {
                st = ERD_E_INTERNAL;
                goto done;
            }
            if ((word & CDTP_HMASK) == CDTP_HNONE) {
                uint32_t d = CDTP_HV(c, erdp_cdt_next((uint32_t)h));
                nbound[o] = 2;
                if (d < nverts)
                    nbound[d] = 2;
            } else if ((word & CDTP_CFLAG) && nbound[o] < 2) {
                nbound[o]++;
            }
        }
    }
    for (v = 0; v < nverts; v++) {
        uint32_t deg = 0, ns, j, first, h, h0, guard;
        int hull = 0;
        w->vert_wfirst[v] = total;
        if (nt == 0 || nbound[v] < 2) { /* one wedge without a boundary (1-D: every vertex) */
            w->wedge_vert[total] = v;
            w->wedge_from[total] = w->wedge_to[total] = ERD_NONE;
            total++;
            continue;
        }
        /* counter-clockwise from the outgoing half-edge; a hull vertex
         * starts again from the hull edge leaving it */
        h0 = c->vedge[v];
        if ((st = cdt_fan(c, &f, &cap, h0, nt, a, &deg, &h, &hull)) != ERD_OK)
            goto done;
        if (hull && (CDTP_TW(c, h0) & CDTP_HMASK) != CDTP_HNONE) {
            /* rotate clockwise to the hull edge leaving v, then collect */
            for (guard = 0; guard <= nt; guard++) {
                uint32_t in = CDTP_TW(c, h0) & CDTP_HMASK;
                if (in == CDTP_HNONE)
                    break;
                h0 = erdp_cdt_next(in);
            }
            if ((st = cdt_fan(c, &f, &cap, h0, nt, a, &deg, &h, &hull)) != ERD_OK)
                goto done;
            if (!hull) { /* began on the hull edge: must end on the hull */
                st = ERD_E_INTERNAL;
                goto done;
            }
        }
        if (hull) { /* e_k: the hull edge entering v */
            f.edge_end[deg] = CDTP_HV(c, erdp_cdt_prev(h));
            f.bound[deg] = 1;
        }
        ns = fan_starts(&f, deg, hull);
        if (ns == 0) {
            for (j = 0; j < deg; j++)
                w->corner_w[f.corner[j]] = total;
            w->wedge_vert[total] = v;
            w->wedge_from[total] = w->wedge_to[total] = ERD_NONE;
            total++;
            continue;
        }
        if (total + ns > maxw) {
            st = ERD_E_INTERNAL;
            goto done;
        }
        first = fan_number(&f, ns, deg, v, xy, total, w->corner_w);
        for (j = 0; j < ns; j++) {
            w->wedge_vert[total + j] = v;
            fan_bounds(&f, ns, deg, hull, first, j, &w->wedge_from[total + j],
                       &w->wedge_to[total + j]);
        }
        total += ns;
        if (ns >= 2)
            w->nmulti++;
    }
    w->vert_wfirst[nverts] = total;
    w->nwedges = total;
    if (nbound != NULL) {
        size_t h;
        for (h = 0; h < n3; h++) {
            uint32_t o = CDTP_HV(c, h);
            if (nbound[o] < 2)
                w->corner_w[h] = w->vert_wfirst[o];
        }
    }
done:
    erdp_free(a, nbound);
    erdp_free(a, f.corner);
    erdp_free(a, f.edge_end);
    erdp_free(a, f.bound);
    erdp_free(a, f.starts);
    if (st != ERD_OK)
        erdp_wedges_free(w, a);
    return st;
}
