#include <math.h>
#include <string.h>

#include "model_testmesh.h"

static int64_t orient3(const int32_t *a, const int32_t *b, const int32_t *c)
{
    return ((int64_t)b[0] - a[0]) * ((int64_t)c[1] - a[1]) -
           ((int64_t)b[1] - a[1]) * ((int64_t)c[0] - a[0]);
}

erd_mesh *tm_mesh_from(uint32_t w, uint32_t h, uint32_t bits, uint32_t nv, const int32_t *xy,
                       uint32_t nt, const uint32_t *tri, uint32_t nc, const uint32_t *cons)
{
    uint32_t *tv = malloc(sizeof(uint32_t) * 3 * (nt ? nt : 1)), t, c, i;
    uint8_t *tc = calloc(nt ? nt : 1, 1);
    erd_mesh *m = NULL;
    erd_error err;
    ck_assert(tv != NULL && tc != NULL);
    for (t = 0; t < nt; t++) {
        memcpy(tv + 3 * t, tri + 3 * t, 3 * sizeof(uint32_t));
        if (orient3(xy + 2 * tv[3 * t], xy + 2 * tv[3 * t + 1], xy + 2 * tv[3 * t + 2]) < 0) {
            uint32_t s = tv[3 * t + 1];
            tv[3 * t + 1] = tv[3 * t + 2];
            tv[3 * t + 2] = s;
        }
        for (c = 0; c < nc; c++)
            for (i = 0; i < 3; i++) {
                uint32_t a = tv[3 * t + i], b = tv[3 * t + (i + 1) % 3];
                if ((a == cons[2 * c] && b == cons[2 * c + 1]) || (b == cons[2 * c] && a == cons[2 * c + 1]))
                    tc[t] |= (uint8_t)(1u << i);
            }
    }
    memset(&err, 0, sizeof err);
    ck_assert_msg(erdp_mesh_build(w, h, bits, nv, xy, nt, tv, NULL, tc, NULL, NULL, &m, &err) == ERD_OK,
                  "erdp_mesh_build: %s", err.message);
    free(tv);
    free(tc);
    return m;
}

static void sorted_positions(uint32_t n, uint32_t len, uint64_t *rng, int32_t *out, int regular)
{
    if (regular) {
        /* near-uniform spacing with a jitter of a quarter gap */
        uint32_t i, gap = (len - 1) / (n - 1), j = gap / 4;
        for (i = 0; i < n; i++) {
            int32_t p = (int32_t)((uint64_t)i * (len - 1) / (n - 1));
            if (i > 0 && i + 1 < n && j > 0)
                p += (int32_t)tu_rand_below(rng, 2 * j + 1) - (int32_t)j;
            out[i] = p;
        }
        return;
    }
    /* n distinct positions in [0, len-1] including both ends */
    uint32_t i, k = 0;
    uint8_t *used = calloc(len, 1);
    ck_assert(used != NULL && n >= 2 && n <= len);
    used[0] = used[len - 1] = 1;
    for (i = 2; i < n;) {
        uint32_t p = tu_rand_below(rng, len);
        if (!used[p]) {
            used[p] = 1;
            i++;
        }
    }
    for (i = 0; i < len; i++)
        if (used[i])
            out[k++] = (int32_t)i;
    free(used);
}

static erd_mesh *trap_mesh(uint32_t w, uint32_t h, uint32_t bits, uint32_t nx, uint32_t ny,
                           uint32_t pcons_percent, uint64_t *rng, int regular)
{
    uint32_t nv = nx * ny, nt = 2 * (nx - 1) * (ny - 1), i, j, t = 0;
    int32_t *xy = malloc(sizeof(int32_t) * 2 * nv), *ys = malloc(sizeof(int32_t) * ny),
            *xs = malloc(sizeof(int32_t) * nx);
    uint32_t *tri = malloc(sizeof(uint32_t) * 3 * nt);
    uint8_t *tc = calloc(nt, 1);
    erd_mesh *m = NULL;
    erd_error err;
    ck_assert(xy && ys && xs && tri && tc);
    sorted_positions(ny, h, rng, ys, regular);
    for (j = 0; j < ny; j++) {
        sorted_positions(nx, w, rng, xs, regular);
        for (i = 0; i < nx; i++) {
            xy[2 * (j * nx + i)] = xs[i];
            xy[2 * (j * nx + i) + 1] = ys[j];
        }
    }
    for (j = 0; j + 1 < ny; j++)
        for (i = 0; i + 1 < nx; i++) {
            uint32_t a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
            if (tu_rand(rng) & 1) {
                uint32_t t1[3] = {a, b, c}, t2[3] = {a, c, d};
                memcpy(tri + 3 * t, t1, sizeof t1);
                memcpy(tri + 3 * (t + 1), t2, sizeof t2);
            } else {
                uint32_t t1[3] = {a, b, d}, t2[3] = {b, c, d};
                memcpy(tri + 3 * t, t1, sizeof t1);
                memcpy(tri + 3 * (t + 1), t2, sizeof t2);
            }
            t += 2;
        }
    for (t = 0; t < nt; t++)
        for (i = 0; i < 3; i++)
            if (tu_rand_below(rng, 100) < pcons_percent)
                tc[t] |= (uint8_t)(1u << i);
    memset(&err, 0, sizeof err);
    ck_assert_msg(erdp_mesh_build(w, h, bits, nv, xy, nt, tri, NULL, tc, NULL, NULL, &m, &err) == ERD_OK,
                  "erdp_mesh_build: %s", err.message);
    free(xy);
    free(ys);
    free(xs);
    free(tri);
    free(tc);
    return m;
}

erd_mesh *tm_trap_mesh(uint32_t w, uint32_t h, uint32_t bits, uint32_t nx, uint32_t ny,
                       uint32_t pcons_percent, uint64_t *rng)
{
    return trap_mesh(w, h, bits, nx, ny, pcons_percent, rng, 0);
}

erd_mesh *tm_regular_mesh(uint32_t w, uint32_t h, uint32_t bits, uint32_t nx, uint32_t ny,
                          uint32_t pcons_percent, uint64_t *rng)
{
    return trap_mesh(w, h, bits, nx, ny, pcons_percent, rng, 1);
}

int tm_owns(const erd_mesh *m, uint32_t f, int32_t x, int32_t y)
{
    int32_t sx = x < (int32_t)m->width - 1 ? 1 : -1, sy = y < (int32_t)m->height - 1 ? 1 : -1;
    int32_t p[2];
    uint32_t k;
    p[0] = x;
    p[1] = y;
    if (m->one_d) {
        int32_t t = m->height == 1 ? x : y, ta = m->face_t[2 * f], tb = m->face_t[2 * f + 1];
        if (f + 1 == m->nfaces)
            return t >= ta && t <= tb;
        return t >= ta && t < tb;
    }
    for (k = 0; k < 3; k++) {
        const int32_t *u = m->vxy + 2 * m->face_v[3 * f + k];
        const int32_t *v = m->vxy + 2 * m->face_v[3 * f + (k + 1) % 3];
        int64_t e = orient3(u, v, p), side;
        if (e > 0)
            side = 1;
        else if (e < 0)
            side = -1;
        else {
            int64_t gx = -((int64_t)v[1] - u[1]), gy = (int64_t)v[0] - u[0];
            side = gx != 0 ? (gx * sx > 0 ? 1 : -1) : (gy * sy > 0 ? 1 : -1);
        }
        if (side != 1)
            return 0;
    }
    return 1;
}

uint32_t tm_owner_count(const erd_mesh *m, int32_t x, int32_t y, uint32_t *owner)
{
    uint32_t f, n = 0;
    for (f = 0; f < m->nfaces; f++)
        if (tm_owns(m, f, x, y)) {
            n++;
            *owner = f;
        }
    return n;
}

void tm_random_values(erd_mesh *m, uint64_t *rng)
{
    uint32_t k;
    uint16_t *v = malloc(sizeof(uint16_t) * (m->nwedges + 1));
    ck_assert(v != NULL);
    for (k = 0; k < m->nwedges; k++)
        v[k] = (uint16_t)tu_rand_below(rng, m->maxval + 1);
    ck_assert_status(erd_mesh_set_wedge_values(m, v, m->nwedges), ERD_OK);
    free(v);
}

erd_image *tm_synthetic_image(uint32_t w, uint32_t h, uint32_t bits, uint64_t *rng)
{
    erd_image *img = NULL;
    uint16_t *d;
    uint32_t x, y, maxv = (1u << bits) - 1u;
    double cx = w * 0.4, cy = h * 0.55, r = (w < h ? w : h) * 0.3;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    d = erd_image_data(img);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double v = 0.3 + 0.25 * sin(x * 0.05) * cos(y * 0.04);
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r)
                v += 0.3;
            if (x + 2 * y > w)
                v -= 0.15;
            v += ((double)(tu_rand(rng) % 1000) / 1000.0 - 0.5) * 0.04;
            v = v < 0 ? 0 : v > 1 ? 1 : v;
            d[y * w + x] = (uint16_t)floor(v * maxv + 0.5);
        }
    return img;
}

static int64_t orient_pts(const int32_t *a, const int32_t *b, const int32_t *c)
{
    return orient3(a, b, c);
}

static int proper_cross(const int32_t *a, const int32_t *b, const int32_t *c, const int32_t *d)
{
    int64_t o1 = orient_pts(a, b, c), o2 = orient_pts(a, b, d);
    int64_t o3 = orient_pts(c, d, a), o4 = orient_pts(c, d, b);
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

void tm_random_pslg(uint32_t w, uint32_t h, uint32_t nrandom, uint32_t nchains, uint32_t chain_len,
                    uint32_t step, uint64_t *rng, tm_pslg *g)
{
    uint32_t cap = nrandom + nchains * (chain_len + 1), c, i, k;
    g->xy = malloc(sizeof(int32_t) * 2 * (cap + 1));
    g->segs = malloc(sizeof(uint32_t) * 2 * (cap + 1));
    g->npoints = g->nsegs = 0;
    ck_assert(g->xy != NULL && g->segs != NULL);
    for (c = 0; c < nchains; c++) {
        uint32_t prev = g->npoints;
        g->xy[2 * prev] = (int32_t)tu_rand_below(rng, w);
        g->xy[2 * prev + 1] = (int32_t)tu_rand_below(rng, h);
        g->npoints++;
        for (i = 0; i < chain_len; i++) {
            int32_t p[2];
            int ok = 1;
            p[0] = g->xy[2 * prev] + (int32_t)tu_rand_below(rng, 2 * step + 1) - (int32_t)step;
            p[1] = g->xy[2 * prev + 1] + (int32_t)tu_rand_below(rng, 2 * step + 1) - (int32_t)step;
            if (p[0] < 0 || p[1] < 0 || p[0] >= (int32_t)w || p[1] >= (int32_t)h ||
                (p[0] == g->xy[2 * prev] && p[1] == g->xy[2 * prev + 1]))
                continue;
            for (k = 0; k < g->nsegs && ok; k++)
                if (proper_cross(g->xy + 2 * prev, p, g->xy + 2 * g->segs[2 * k],
                                 g->xy + 2 * g->segs[2 * k + 1]))
                    ok = 0;
            if (!ok)
                continue;
            g->xy[2 * g->npoints] = p[0];
            g->xy[2 * g->npoints + 1] = p[1];
            g->segs[2 * g->nsegs] = prev;
            g->segs[2 * g->nsegs + 1] = g->npoints;
            g->nsegs++;
            prev = g->npoints++;
        }
    }
    for (i = 0; i < nrandom; i++) {
        g->xy[2 * g->npoints] = (int32_t)tu_rand_below(rng, w);
        g->xy[2 * g->npoints + 1] = (int32_t)tu_rand_below(rng, h);
        g->npoints++;
    }
}

void tm_pslg_free(tm_pslg *g)
{
    free(g->xy);
    free(g->segs);
}

erd_mesh *tm_cdt_mesh(uint32_t w, uint32_t h, uint32_t bits, uint32_t nrandom, uint32_t nchains,
                      uint64_t *rng, int *constrained)
{
    tm_pslg g;
    erd_mesh *m = NULL;
    erd_error err;
    erd_status st;
    tm_random_pslg(w, h, nrandom, nchains, 6, (w < h ? w : h) / 4 + 1, rng, &g);
    memset(&err, 0, sizeof err);
    st = tu_mesh_create(w, h, bits, g.npoints, g.xy, g.nsegs, g.segs, NULL, &m, &err);
    ck_assert_msg(st == ERD_OK, "erd_mesh_create: %s: %s", erd_status_name(st), err.message);
    *constrained = erd_mesh_constrained_edge_count(m) > 0;
    ck_assert(g.nsegs == 0 || *constrained);
    tm_pslg_free(&g);
    return m;
}
