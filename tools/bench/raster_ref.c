/* The rasteriser of liberd 0.1.0 (lib/model/span.h, span.c, raster.h and
 * raster.c as they were before the renderer was rewritten), kept here as
 * the baseline that erd-bench raster times against the library's in the
 * same run. It reads the mesh through the public API once (not timed) into
 * flat arrays (vertex coordinates, face vertices, corner wedges; the wedge
 * values in place), as the library's renderer reads its private ones. 2-D
 * meshes only. Bit-exact: erd-bench raster checks that both give the same
 * image. */
#include <stdlib.h>
#include <string.h>

#include "bench/raster_ref.h"

int bench_ref_load(const erd_mesh *m, bench_ref_mesh *r)
{
    uint32_t v, t, k;
    memset(r, 0, sizeof *r);
    r->w = erd_mesh_width(m);
    r->h = erd_mesh_height(m);
    r->maxval = (1u << erd_mesh_bits(m)) - 1u;
    r->nfaces = erd_mesh_triangle_count(m);
    if (r->w < 2 || r->h < 2 || r->nfaces == 0)
        return -1;
    r->vxy = malloc(sizeof *r->vxy * 2 * erd_mesh_vertex_count(m));
    r->fv = malloc(sizeof *r->fv * 3 * r->nfaces);
    r->fw = malloc(sizeof *r->fw * 3 * r->nfaces);
    r->values = erd_mesh_wedge_values(m);
    if (r->vxy == NULL || r->fv == NULL || r->fw == NULL) {
        bench_ref_free(r);
        return -1;
    }
    for (v = 0; v < erd_mesh_vertex_count(m); v++)
        erd_mesh_vertex(m, v, &r->vxy[2 * v], &r->vxy[2 * v + 1]);
    for (t = 0; t < r->nfaces; t++) {
        erd_mesh_triangle(m, t, r->fv + 3 * t, NULL);
        for (k = 0; k < 3; k++)
            erd_mesh_corner_wedge(m, t, k, &r->fw[3 * t + k]);
    }
    return 0;
}

void bench_ref_free(bench_ref_mesh *r)
{
    free(r->vxy);
    free(r->fv);
    free(r->fw);
    memset(r, 0, sizeof *r);
}

/* ------------------------------------------------ span.h / span.c */

typedef struct edge_walk {
    int32_t q, t, dq, dr, den;
} edge_walk;

static inline void edge_step(edge_walk *e)
{
    int32_t t = e->t + e->dr, c = -(int32_t)(t > 0);
    e->q += e->dq - c;
    e->t = t - (e->den & c);
}

typedef struct span {
    size_t start;
    int32_t x, y;
    uint32_t count;
} span;

typedef struct face_iter {
    int64_t d, e0[3], de[3], dy[3];
    int32_t w, wm1, y, y_end, y_switch;
    int side;
    edge_walk b[2], next;
} face_iter;

static void coeffs_2d(face_iter *it, const int32_t px[3], const int32_t py[3])
{
    int k;
    it->d = ((int64_t)px[1] - px[0]) * ((int64_t)py[2] - py[0]) -
            ((int64_t)py[1] - py[0]) * ((int64_t)px[2] - px[0]);
    for (k = 0; k < 3; k++) {
        int32_t a = k, b = (k + 1) % 3, c = (k + 2) % 3;
        int64_t gx = (int64_t)py[a] - py[b];
        int64_t gy = (int64_t)px[b] - px[a];
        it->de[c] = gx;
        it->dy[c] = gy;
        it->e0[c] = -gx * px[a] - gy * py[a];
    }
}

static void walk_init(edge_walk *e, int32_t xa, int32_t ya, int32_t xb, int32_t yb)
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

static void edge_step_if(edge_walk *e, int32_t on)
{
    int32_t m = -on, t = e->t + (e->dr & m), c = -(int32_t)(t > 0);
    e->q += (e->dq & m) - c;
    e->t = t - (e->den & c);
}

static void face_iter_init(face_iter *it, const bench_ref_mesh *m, uint32_t f)
{
    const uint32_t *fv = m->fv + 3 * (size_t)f;
    int32_t x[3], y[3], xt, yt, xa, ya, xc, yc, ymid, ymax, h = (int32_t)m->h, pointed;
    int32_t up, xu, yu, xl, yl;
    int k, top;
    it->w = (int32_t)m->w;
    it->wm1 = it->w - 1;
    for (k = 0; k < 3; k++) {
        x[k] = m->vxy[2 * (size_t)fv[k]];
        y[k] = m->vxy[2 * (size_t)fv[k] + 1];
    }
    coeffs_2d(it, x, y);
    {
        int32_t m1 = -(int32_t)(y[1] < y[0]), y01 = (y[1] & m1) | (y[0] & ~m1), m2;
        top = (int)(1 & m1);
        m2 = -(int32_t)(y[2] < y01);
        top = (int)((2 & m2) | (top & ~m2));
    }
    xt = x[top];
    yt = y[top];
    xa = x[top == 2 ? 0 : top + 1];
    ya = y[top == 2 ? 0 : top + 1];
    xc = x[top == 0 ? 2 : top - 1];
    yc = y[top == 0 ? 2 : top - 1];
    up = (int32_t)(ya < yc);
    {
        int32_t mu = -up;
        ymid = (ya & mu) | (yc & ~mu);
        ymax = (yc & mu) | (ya & ~mu);
        xu = (xa & mu) | (xc & ~mu);
        xl = (xc & mu) | (xa & ~mu);
    }
    yu = ymid;
    yl = ymax;
    walk_init(&it->b[0], xt, yt, xc, yc);
    walk_init(&it->b[1], xt, yt, xa, ya);
    walk_init(&it->next, xu, yu, xl, yl);
    it->side = up;
    it->y_switch = ya == yc ? -1 : ymid;
    pointed = (int32_t)(ymid > yt);
    it->y = yt + pointed;
    edge_step_if(&it->b[0], pointed);
    edge_step_if(&it->b[1], pointed);
    it->y_end = ya == yc && ymax == h - 1 ? ymax : ymax - 1;
}

static inline int face_iter_next(face_iter *restrict it, span *restrict s)
{
    while (it->y <= it->y_end) {
        int32_t y = it->y++, lo, hi;
        if (y == it->y_switch)
            it->b[it->side] = it->next;
        lo = it->b[0].q;
        hi = it->b[1].q - 1;
        if (hi == it->wm1 - 1)
            hi += (int32_t)(it->b[1].t == 0);
        edge_step(&it->b[0]);
        edge_step(&it->b[1]);
        if (lo <= hi) {
            s->start = (size_t)y * (size_t)it->w + (size_t)lo;
            s->x = lo;
            s->y = y;
            s->count = (uint32_t)(hi - lo + 1);
            return 1;
        }
    }
    return 0;
}

/* ---------------------------------------------- raster.h / raster.c */

typedef struct value_face {
    int64_t t0, tx, ty;
    double inv, maxv;
} value_face;

#define CHUNK 8

static inline int32_t value_at(const value_face *v, int64_t t)
{
    double q = (double)t * v->inv;
    q = q > 0.0 ? q : 0.0;
    q = q < v->maxv ? q : v->maxv;
    return (int32_t)q;
}

static inline void value_chunk(const value_face *v, int64_t t, uint16_t q[CHUNK])
{
    double td = (double)t, tdx = (double)v->tx;
    int k;
    for (k = 0; k < CHUNK; k++) {
        double x = (td + (double)k * tdx) * v->inv;
        x = x > 0.0 ? x : 0.0;
        x = x < v->maxv ? x : v->maxv;
        q[k] = (uint16_t)(int32_t)x;
    }
}

static const uint16_t keep[CHUNK + 1][CHUNK] = {
    {0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0, 0, 0xffff},
    {0, 0, 0, 0, 0, 0, 0, 0}};

void bench_ref_render(const bench_ref_mesh *m, uint16_t *out)
{
    size_t npix = (size_t)m->w * m->h;
    uint32_t f;
    for (f = 0; f < m->nfaces; f++) {
        face_iter it;
        span s;
        value_face v;
        const uint32_t *fw = m->fw + 3 * (size_t)f;
        int64_t z[3];
        z[0] = m->values[fw[0]];
        z[1] = m->values[fw[1]];
        z[2] = m->values[fw[2]];
        face_iter_init(&it, m, f);
        v.tx = 4 * (it.de[0] * z[0] + it.de[1] * z[1] + it.de[2] * z[2]);
        v.ty = 4 * (it.dy[0] * z[0] + it.dy[1] * z[1] + it.dy[2] * z[2]);
        v.t0 = 4 * (it.e0[0] * z[0] + it.e0[1] * z[1] + it.e0[2] * z[2]) + 2 * it.d + 1;
        v.inv = 1.0 / (4.0 * (double)it.d);
        v.maxv = (double)m->maxval;
        while (face_iter_next(&it, &s)) {
            uint16_t *restrict p = out + s.start;
            int64_t t = v.t0 + v.tx * s.x + v.ty * s.y;
            uint32_t n, k;
            for (n = 0; n < s.count; n += CHUNK, p += CHUNK) {
                uint32_t left = s.count - n;
                uint16_t q[CHUNK];
                const uint16_t *mk;
                if (s.start + n + CHUNK > npix) {
                    for (k = 0; k < left; k++)
                        p[k] = (uint16_t)value_at(&v, t + (int64_t)k * v.tx);
                    break;
                }
                value_chunk(&v, t, q);
                mk = keep[left < CHUNK ? left : CHUNK];
                for (k = 0; k < CHUNK; k++)
                    p[k] = (uint16_t)((q[k] & ~mk[k]) | (p[k] & mk[k]));
                t += CHUNK * v.tx;
            }
        }
    }
}
