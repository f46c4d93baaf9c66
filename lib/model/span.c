/* Per-face setup of the ownership iterator (see span.h). */
#include <string.h>

#include "model/span.h"

/* e_i as affine functions of (x, y) from the corner coordinates. */
static void coeffs_2d(erdp_face_iter *it, const int32_t px[3], const int32_t py[3])
{
    int k;
    it->d = ((int64_t)px[1] - px[0]) * ((int64_t)py[2] - py[0]) -
            ((int64_t)py[1] - py[0]) * ((int64_t)px[2] - px[0]);
    for (k = 0; k < 3; k++) {
        /* edge k: a = P_k -> b = P_k+1, E = orient(a, b, p) = gx*(x - ax) +
         * gy*(y - ay) with gx = ay - by, gy = bx - ax: the numerator of
         * corner k+2 */
        int32_t a = k, b = (k + 1) % 3, c = (k + 2) % 3;
        int64_t gx = (int64_t)py[a] - py[b];
        int64_t gy = (int64_t)px[b] - px[a];
        it->de[c] = gx;
        it->dy[c] = gy;
        it->e0[c] = -gx * px[a] - gy * py[a];
    }
}

void erdp_face_coeffs(erdp_face_iter *it, const erd_mesh *m, uint32_t f)
{
    const uint32_t *fv = m->face_v + 3 * (size_t)f;
    int32_t px[3], py[3];
    int k;
    it->w = (int32_t)m->width;
    if (m->one_d) {
        /* e_0 = tb - t, e_1 = t - ta along the line position t (held in x);
         * a lone vertex: e = (1, 0, 0), d = 1 */
        int32_t ta = m->face_t[2 * (size_t)f], tb = m->face_t[2 * (size_t)f + 1];
        int lone = ta == tb;
        it->d = lone ? 1 : (int64_t)tb - ta;
        it->e0[0] = lone ? 1 : tb;
        it->e0[1] = lone ? 0 : -(int64_t)ta;
        it->de[0] = lone ? 0 : -1;
        it->de[1] = lone ? 0 : 1;
        it->e0[2] = it->de[2] = 0;
        it->dy[0] = it->dy[1] = it->dy[2] = 0;
        return;
    }
    for (k = 0; k < 3; k++) {
        px[k] = m->vxy[2 * (size_t)fv[k]];
        py[k] = m->vxy[2 * (size_t)fv[k] + 1];
    }
    coeffs_2d(it, px, py);
}

/* Walker of the edge from (xa, ya) down to (xb, yb), yb >= ya, on row ya:
 * the root is xa there. A horizontal edge (never walked) gets den 1.
 * floor(dx / den) through a double division: |dx|, den < 2^16, so a
 * non-integer quotient is at least 2^-16 from an integer, far more than
 * the rounding error, and truncating the rounded quotient truncates the
 * exact one; the remainder's sign makes it a floor. Cheaper than an integer
 * division, and the three of a face run in parallel. */
static void edge_walk(erdp_edge_walk *e, int32_t xa, int32_t ya, int32_t xb, int32_t yb)
{
    int32_t dx = xb - xa, den = yb - ya + (int32_t)(yb == ya), q, r, neg;
    q = (int32_t)((double)dx / (double)den);
    r = dx - q * den;
    neg = -(int32_t)(r < 0);
    e->den = den;
    e->dq = q + neg;
    e->dr = r + (den & neg);
    e->q = xa;
    e->t = 0;
}

/* One row's step when `on` (0 or 1), branch-free. */
static void edge_step_if(erdp_edge_walk *e, int32_t on)
{
    int32_t m = -on, t = e->t + (e->dr & m), c = -(int32_t)(t > 0);
    e->q += (e->dq & m) - c;
    e->t = t - (e->den & c);
}

void erdp_face_iter_init(erdp_face_iter *it, const erd_mesh *m, uint32_t f)
{
    const uint32_t *fv = m->face_v + 3 * (size_t)f;
    int32_t x[3], y[3];
    int k;
    if (m->one_d) {
        it->w = (int32_t)m->width;
        it->wm1 = it->w - 1;
        it->one_d = 1;
        erdp_face_coeffs(it, m, f);
        /* segment [ta, tb] along the line; it owns [ta, tb) except the last
         * one, which also owns its end; a lone vertex owns its pixel */
        int32_t ta = m->face_t[2 * (size_t)f], tb = m->face_t[2 * (size_t)f + 1];
        it->t0 = ta;
        it->t1 = f + 1 == m->nfaces ? tb : tb - 1;
        it->y = 0;
        it->y_end = it->t1 < it->t0 ? -1 : 0;
        return;
    }
    for (k = 0; k < 3; k++) {
        x[k] = m->vxy[2 * (size_t)fv[k]];
        y[k] = m->vxy[2 * (size_t)fv[k] + 1];
    }
    erdp_tri_iter_init(it, m->width, m->height, x, y);
}

void erdp_tri_iter_init(erdp_face_iter *it, uint32_t width, uint32_t height, const int32_t x[3],
                        const int32_t y[3])
{
    int32_t xt, yt, xa, ya, xc, yc, ymid, ymax, h = (int32_t)height, pointed;
    int32_t up, xu, yu, xl, yl;
    int top;
    it->w = (int32_t)width;
    it->wm1 = it->w - 1;
    it->one_d = 0;
    coeffs_2d(it, x, y);
    /* masks rather than branches: the shapes vary from face to face, a
     * branch on them would be mispredicted often */
    {
        int32_t m1 = -(int32_t)(y[1] < y[0]), y01 = (y[1] & m1) | (y[0] & ~m1), m2;
        top = (int)(1 & m1);
        m2 = -(int32_t)(y[2] < y01);
        top = (int)((2 & m2) | (top & ~m2));
    }
    /* T = the top corner; A = the next corner in orient-positive order lies
     * on the right chain, C = the one after it on the left chain */
    xt = x[top];
    yt = y[top];
    xa = x[top == 2 ? 0 : top + 1];
    ya = y[top == 2 ? 0 : top + 1];
    xc = x[top == 0 ? 2 : top - 1];
    yc = y[top == 0 ? 2 : top - 1];
    up = (int32_t)(ya < yc); /* A is above C: the right chain turns at A */
    {
        int32_t mu = -up;
        ymid = (ya & mu) | (yc & ~mu);
        ymax = (yc & mu) | (ya & ~mu);
        xu = (xa & mu) | (xc & ~mu);
        xl = (xc & mu) | (xa & ~mu);
    }
    yu = ymid;
    yl = ymax;
    /* left T -> C, right T -> A; the chain whose vertex is higher continues
     * along A -- C (downwards) from that vertex's row. A flat top switches on
     * its own row, before any use of its horizontal edge; a flat bottom
     * never switches. */
    edge_walk(&it->b[0], xt, yt, xc, yc);
    edge_walk(&it->b[1], xt, yt, xa, ya);
    edge_walk(&it->next, xu, yu, xl, yl);
    it->side = up;
    it->y_switch = ya == yc ? -1 : ymid;
    /* a flat top keeps its row; a pointed top's row is empty: start below */
    pointed = (int32_t)(ymid > yt);
    it->y = yt + pointed;
    edge_step_if(&it->b[0], pointed);
    edge_step_if(&it->b[1], pointed);
    /* a bottom edge keeps its row only on the last image row; a pointed
     * bottom's row is empty */
    it->y_end = ya == yc && ymax == h - 1 ? ymax : ymax - 1;
}

void erdp_mesh_drop_spans(erd_mesh *m)
{
    if (m == NULL)
        return;
    erdp_free(&m->alloc, m->span_first);
    erdp_free(&m->alloc, m->spans);
    m->span_first = NULL;
    m->spans = NULL;
}

erd_status erdp_mesh_build_spans(erd_mesh *m, double max_bytes_per_pixel)
{
    const erd_allocator *a = &m->alloc;
    uint32_t *first, f;
    uint64_t *spans;
    size_t n = 0;
    if (m->span_first != NULL || m->one_d)
        return ERD_OK;
    if (max_bytes_per_pixel > 0.0) {
        /* a face has at most a run a row it spans: the bound, from the
         * corners alone, decides before the runs are counted */
        double runs = 0.0;
        for (f = 0; f < m->nfaces; f++) {
            const uint32_t *v = m->face_v + 3 * (size_t)f;
            int32_t y0 = m->vxy[2 * (size_t)v[0] + 1], y1 = y0, y, k;
            for (k = 1; k < 3; k++) {
                y = m->vxy[2 * (size_t)v[k] + 1];
                y0 = y < y0 ? y : y0;
                y1 = y > y1 ? y : y1;
            }
            runs += (double)(y1 - y0 + 1);
        }
        if (runs * sizeof *spans + (double)m->nfaces * sizeof *first >
            max_bytes_per_pixel * (double)m->width * (double)m->height)
            return ERD_OK; /* a dense mesh: its walks run the iterator */
    }
    first = erdp_malloc_array(a, (size_t)m->nfaces + 1, sizeof *first);
    if (first == NULL)
        return ERD_E_NOMEM;
    /* count, then fill an array of exactly that size: a first guess grown
     * by doubling held up to four times the runs of a dense mesh */
    for (f = 0; f < m->nfaces; f++) {
        erdp_face_iter it;
        erdp_span s;
        first[f] = (uint32_t)n;
        erdp_face_iter_init(&it, m, f);
        while (erdp_face_iter_next(&it, &s))
            n++;
        if (n >= UINT32_MAX) {
            erdp_free(a, first);
            return ERD_E_LIMIT;
        }
    }
    first[m->nfaces] = (uint32_t)n;
    spans = erdp_malloc_array(a, n ? n : 1, sizeof *spans);
    if (spans == NULL) {
        erdp_free(a, first);
        return ERD_E_NOMEM;
    }
    for (f = 0, n = 0; f < m->nfaces; f++) {
        erdp_face_iter it;
        erdp_span s;
        erdp_face_iter_init(&it, m, f);
        while (erdp_face_iter_next(&it, &s))
            spans[n++] = (uint64_t)s.x | ((uint64_t)s.y << 16) | ((uint64_t)s.count << 32);
    }
    m->span_first = first;
    m->spans = spans;
    return ERD_OK;
}
