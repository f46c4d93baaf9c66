#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "generate/grid_search.h"
#include "meshgen.h"
#include "model/mesh_impl.h"
#include "testutil.h"

typedef struct pts {
    int32_t *xy;
    uint32_t n, cap;
    uint32_t *seg;
    uint32_t ns, scap;
} pts;

static uint32_t add_pt(pts *p, int32_t x, int32_t y)
{
    if (p->n == p->cap) {
        p->cap = p->cap ? 2 * p->cap : 64;
        p->xy = realloc(p->xy, (size_t)p->cap * 2 * sizeof *p->xy);
    }
    p->xy[2 * p->n] = x;
    p->xy[2 * p->n + 1] = y;
    return p->n++;
}

static void add_seg(pts *p, uint32_t a, uint32_t b)
{
    if (p->ns == p->scap) {
        p->scap = p->scap ? 2 * p->scap : 64;
        p->seg = realloc(p->seg, (size_t)p->scap * 2 * sizeof *p->seg);
    }
    p->seg[2 * p->ns] = a;
    p->seg[2 * p->ns + 1] = b;
    p->ns++;
}

/* x-monotone chain from point `s` with rows in [ylo, yhi]. */
static void chain(pts *p, uint64_t *rng, uint32_t s, uint32_t w, int32_t ylo, int32_t yhi)
{
    int32_t x = p->xy[2 * s];
    uint32_t prev = s;
    for (;;) {
        int32_t y;
        uint32_t q;
        x += 1 + (int32_t)tu_rand_below(rng, 7);
        if (x >= (int32_t)w)
            break;
        y = ylo + (int32_t)tu_rand_below(rng, (uint32_t)(yhi - ylo + 1));
        q = add_pt(p, x, y);
        add_seg(p, prev, q);
        prev = q;
        if (tu_rand_below(rng, 9) == 0)
            break;
    }
}

/* The grid points of the recipe (see meshgen.h) added to p; the grid goes
 * to *g. Fixed points (already in p) and the corners are taken. */
static erd_status grid_points(const tu_mesh_recipe *r, uint64_t *rng, pts *p, erdp_grid *g)
{
    erd_allocator a;
    size_t npix = (size_t)r->width * r->height, i;
    uint8_t *map = calloc(npix, 1);
    uint32_t cells, k, count = 0, n = 0, added = 0, tries;
    erd_status st;
    erdp_allocator_resolve(NULL, &a);
    st = erdp_grid_alloc(g, r->width, r->height, r->grid_log2, &a);
    if (st != ERD_OK || map == NULL) {
        free(map);
        return st != ERD_OK ? st : ERD_E_NOMEM;
    }
    g->leak = (uint32_t)(r->grid_leak != 0);
    cells = g->gw * g->gh;
    for (k = 0; k < cells; k++) { /* diagonal ramps with noise, and some empty cells */
        uint32_t cx = k % g->gw, cy = k / g->gw;
        g->level[k] = (uint8_t)(k % 11 == 5 ? 0
                                            : 14 + 2 * ((cx + 2 * cy) % 12) + tu_rand_below(rng, 2));
    }
    for (k = 0; k < p->n; k++)
        map[(size_t)p->xy[2 * k + 1] * r->width + (size_t)p->xy[2 * k]] = 1;
    map[0] = map[r->width - 1] = map[npix - r->width] = map[npix - 1] = 1;
    st = erdp_grid_search(g, r->width, r->height, map, 1, 2, r->points, &a, &count, NULL);
    for (i = 0; st == ERD_OK && i < npix; i++)
        if ((map[i] & 2) && n++ % 5 != 4)
            add_pt(p, (int32_t)(i % r->width), (int32_t)(i / r->width));
    for (tries = 0; st == ERD_OK && added < 2 && tries < 64; tries++) {
        size_t s = tu_rand_below(rng, (uint32_t)npix);
        if (map[s] == 0) {
            map[s] = 4;
            add_pt(p, (int32_t)(s % r->width), (int32_t)(s / r->width));
            added++;
        }
    }
    free(map);
    return st;
}

erd_status tu_random_mesh(const tu_mesh_recipe *r, erd_mesh **out)
{
    uint64_t rng = r->seed;
    pts p;
    uint32_t i, b;
    erd_status st;
    erdp_grid g;
    g.level = NULL;
    memset(&p, 0, sizeof p);
    for (i = 0; i < (r->grid_log2 ? 0 : r->points); i++) {
        /* Two statements: argument evaluation order is unspecified. */
        int32_t x = (int32_t)tu_rand_below(&rng, r->width);
        int32_t y = (int32_t)tu_rand_below(&rng, r->height);
        add_pt(&p, x, y);
    }
    if (r->bands > 0 && r->width >= 8 && r->height >= 8) {
        uint32_t bh = r->height / r->bands;
        for (b = 0; b < r->bands && bh >= 4; b++) {
            int32_t y0 = (int32_t)(b * bh), y1 = y0 + (int32_t)bh - 1, mid = y0 + (int32_t)bh / 2;
            if (b % 3 == 2 && bh >= 6 && r->width >= 12) {
                int32_t cx = (int32_t)r->width / 2, rx = (int32_t)r->width / 4;
                int32_t ry = mid - y0 - 1 < y1 - mid - 1 ? mid - y0 - 1 : y1 - mid - 1;
                uint32_t q0, q1, q2, q3;
                if (ry < 1)
                    continue;
                q0 = add_pt(&p, cx - rx, mid);
                q1 = add_pt(&p, cx, mid - ry);
                q2 = add_pt(&p, cx + rx, mid);
                q3 = add_pt(&p, cx, mid + ry);
                add_seg(&p, q0, q1);
                add_seg(&p, q1, q2);
                add_seg(&p, q2, q3);
                add_seg(&p, q3, q0);
            } else {
                uint32_t s = add_pt(&p, (int32_t)tu_rand_below(&rng, r->width / 4), mid);
                chain(&p, &rng, s, r->width, y0, mid);
                if (b % 2 == 1)
                    chain(&p, &rng, s, r->width, mid + 1, y1);
            }
        }
    }
    st = r->grid_log2 ? grid_points(r, &rng, &p, &g) : ERD_OK;
    if (st == ERD_OK)
        st = tu_mesh_create(r->width, r->height, r->bits, p.n, p.xy, p.ns, p.seg, NULL, out,
                             NULL);
    if (st == ERD_OK && g.level != NULL && (st = erdp_mesh_set_grid(*out, &g)) != ERD_OK)
        erd_mesh_destroy(*out);
    if (st == ERD_OK) {
        uint32_t k = erd_mesh_wedge_count(*out), maxv = (1u << r->bits) - 1u, v;
        uint16_t *z = malloc((size_t)k * sizeof *z + 2);
        for (v = 0; v < erd_mesh_vertex_count(*out); v++) {
            uint32_t first, count, j;
            int32_t x, y;
            erd_mesh_vertex(*out, v, &x, &y);
            erd_mesh_vertex_wedges(*out, v, &first, &count);
            for (j = 0; j < count; j++) {
                uint64_t val;
                if (r->smooth)
                    val = ((uint64_t)(x * 3 + y * 2) * (maxv + 1) / (5 * r->width + 1) +
                           j * (maxv / 3 + 1)) % ((uint64_t)maxv + 1);
                else
                    val = tu_rand(&rng) % ((uint64_t)maxv + 1);
                z[first + j] = (uint16_t)val;
            }
        }
        st = erd_mesh_set_wedge_values(*out, z, k);
        free(z);
        if (st != ERD_OK)
            erd_mesh_destroy(*out);
    }
    free(p.xy);
    free(p.seg);
    if (g.level != NULL) {
        erd_allocator a;
        erdp_allocator_resolve(NULL, &a);
        erdp_grid_free(&g, &a);
    }
    return st;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Sorted keys of the constrained edges by coordinates. */
static uint64_t *edge_keys(const erd_mesh *m, uint32_t *n)
{
    const erd_cdt *c = erd_mesh_cdt(m);
    uint32_t ne = erd_mesh_constrained_edge_count(m), got = 0, i;
    uint32_t *pairs = malloc((size_t)ne * 2 * sizeof *pairs + 8);
    uint64_t *keys = malloc((size_t)ne * sizeof *keys + 8);
    if (ne > 0)
        erd_cdt_constrained_edges(c, pairs, ne, &got);
    for (i = 0; i < got; i++) {
        int32_t ax, ay, bx, by;
        uint64_t ka, kb;
        erd_mesh_vertex(m, pairs[2 * i], &ax, &ay);
        erd_mesh_vertex(m, pairs[2 * i + 1], &bx, &by);
        ka = (uint64_t)ay * 65536 + (uint64_t)ax;
        kb = (uint64_t)by * 65536 + (uint64_t)bx;
        keys[i] = ka < kb ? ka << 32 | kb : kb << 32 | ka;
    }
    qsort(keys, got, sizeof *keys, cmp_u64);
    free(pairs);
    *n = got;
    return keys;
}

const char *tu_mesh_diff(const erd_mesh *a, const erd_mesh *b)
{
    uint32_t v, na, nb;
    uint64_t *ka, *kb;
    erd_image *ia = NULL, *ib = NULL;
    const char *diff = NULL;
    uint32_t ch, nch = erd_mesh_channels(a);
    if (erd_mesh_width(a) != erd_mesh_width(b) || erd_mesh_height(a) != erd_mesh_height(b) ||
        erd_mesh_bits(a) != erd_mesh_bits(b))
        return "lattice or bit depth differ";
    if (erd_mesh_vertex_count(a) != erd_mesh_vertex_count(b))
        return "vertex counts differ";
    if (erd_mesh_wedge_count(a) != erd_mesh_wedge_count(b))
        return "wedge counts differ";
    if (nch != erd_mesh_channels(b))
        return "channel counts differ";
    for (ch = 0; ch < nch; ch++)
    for (v = 0; v < erd_mesh_vertex_count(a); v++) {
        int32_t x, y;
        uint32_t u, fa, ca, fb, cb, j;
        const uint16_t *za = erd_mesh_channel_values(a, ch), *zb = erd_mesh_channel_values(b, ch);
        erd_mesh_vertex(a, v, &x, &y);
        u = erd_cdt_find_vertex(erd_mesh_cdt(b), x, y);
        if (u == ERD_NONE)
            return "a vertex is missing";
        erd_mesh_vertex_wedges(a, v, &fa, &ca);
        erd_mesh_vertex_wedges(b, u, &fb, &cb);
        if (ca != cb)
            return "a vertex has a different number of wedges";
        for (j = 0; j < ca; j++)
            if (za[fa + j] != zb[fb + j])
                return ch == 0 ? "a wedge value differs" : "a wedge value of a later channel differs";
    }
    ka = edge_keys(a, &na);
    kb = edge_keys(b, &nb);
    if (na != nb || (na > 0 && memcmp(ka, kb, na * sizeof *ka) != 0))
        diff = "constrained edges differ";
    free(ka);
    free(kb);
    if (diff != NULL)
        return diff;
    if (erd_mesh_render(a, &ia) != ERD_OK || erd_mesh_render(b, &ib) != ERD_OK)
        diff = "rendering failed";
    else if (memcmp(erd_image_cdata(ia), erd_image_cdata(ib),
                    (size_t)erd_mesh_width(a) * erd_mesh_height(a) * nch * 2) != 0)
        diff = "rasters differ";
    erd_image_destroy(ia);
    erd_image_destroy(ib);
    return diff;
}

erd_status tu_colour_channels(erd_mesh *m, uint32_t channels, uint64_t seed,
                              const uint32_t steps[3])
{
    uint32_t k = erd_mesh_wedge_count(m), bits = erd_mesh_bits(m), maxv = (1u << bits) - 1u;
    uint32_t v, c;
    uint64_t rng = seed;
    uint16_t *z;
    erd_status st = erd_mesh_set_channels(m, channels);
    if (st != ERD_OK)
        return st;
    z = malloc((size_t)k * sizeof *z + 2);
    if (z == NULL)
        return ERD_E_NOMEM;
    for (c = 1; c < channels && st == ERD_OK; c++) {
        /* chroma for 3 and 4 channels (c 1, 2), alpha otherwise */
        int alpha = channels == 2 || c == 3;
        uint32_t s = steps[alpha ? 2 : 1], qmax = (maxv + s / 2) / s;
        for (v = 0; v < erd_mesh_vertex_count(m); v++) {
            uint32_t first, count, j;
            int32_t x, y;
            erd_mesh_vertex(m, v, &x, &y);
            erd_mesh_vertex_wedges(m, v, &first, &count);
            for (j = 0; j < count; j++) {
                uint64_t q;
                uint32_t val;
                if (alpha) /* mostly opaque, some transparent, a ramp between */
                    q = x < (int32_t)erd_mesh_width(m) / 3 ? qmax
                        : (j + (uint32_t)y) % 5 == 0 ? 0
                                                      : (uint64_t)qmax * (uint32_t)y /
                                                            erd_mesh_height(m);
                else /* around neutral, a gradient plus noise, jumps across wedges */
                    q = (qmax / 2 + (uint64_t)(c * x + y) % (qmax / 4 + 1) + 2 * j +
                         tu_rand_below(&rng, 3)) % (qmax + 1);
                val = (uint32_t)(q * s > maxv ? maxv : q * s);
                z[first + j] = (uint16_t)val;
            }
        }
        st = erd_mesh_set_channel_values(m, c, z, k);
    }
    free(z);
    return st;
}
