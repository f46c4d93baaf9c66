/* Edge stage: detector pieces, chains, Douglas-Peucker, PSLG validity and
 * the vertex budget (lib/analysis/polylines.h). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "analysis/edges_impl.h"
#include "testutil.h"

#define PI_ 3.14159265358979323846

/* ------------------------------------------------------------ helpers */

static erd_image *make_image(uint32_t w, uint32_t h, uint32_t bits)
{
    erd_image *img = NULL;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    return img;
}

static void set_px(erd_image *img, uint32_t x, uint32_t y, int v)
{
    int maxv = (int)erd_image_max_value(img);
    erd_image_data(img)[(size_t)y * erd_image_width(img) + x] =
        (uint16_t)(v < 0 ? 0 : v > maxv ? maxv : v);
}

/* Disc of radius r at (cx, cy): inside `in`, outside `out`, plus noise. */
static erd_image *make_disc(uint32_t w, uint32_t h, double cx, double cy, double r, int in,
                            int out, int noise, uint64_t seed)
{
    erd_image *img = make_image(w, h, 8);
    uint32_t x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double dx = x - cx, dy = y - cy;
            int v = dx * dx + dy * dy <= r * r ? in : out;
            if (noise)
                v += (int)tu_rand_below(&seed, 2 * (uint32_t)noise + 1) - noise;
            set_px(img, x, y, v);
        }
    return img;
}

/* The PSLG goes into the CDT: every point, then every segment, without
 * ERD_E_CROSSING, and the result validates. */
static void check_in_cdt(const erdp_pslg *g, uint32_t w, uint32_t h)
{
    erd_cdt *cdt = NULL;
    uint32_t *ids = malloc(sizeof *ids * (g->npoints + 1)), i;
    ck_assert_status(erd_cdt_create(w, h, NULL, &cdt), ERD_OK);
    ck_assert_status(erd_cdt_insert_points(cdt, g->npoints, g->xy, ids), ERD_OK);
    for (i = 0; i < g->nsegs; i++) {
        erd_status s = erd_cdt_insert_constraint(cdt, ids[g->segs[2 * i]], ids[g->segs[2 * i + 1]]);
        ck_assert_msg(s == ERD_OK, "segment %u (%d,%d)-(%d,%d): %s: %s", i,
                      g->xy[2 * g->segs[2 * i]], g->xy[2 * g->segs[2 * i] + 1],
                      g->xy[2 * g->segs[2 * i + 1]], g->xy[2 * g->segs[2 * i + 1] + 1],
                      erd_status_name(s), erd_cdt_last_error(cdt));
    }
    ck_assert_status(erd_cdt_validate(cdt, NULL), ERD_OK);
    /* Every segment is present (possibly split at vertices on it). */
    ck_assert_uint_ge(erd_cdt_constrained_edge_count(cdt), g->nsegs);
    erd_cdt_destroy(cdt);
    free(ids);
}

static void extract(const erd_image *img, const erdp_edge_params *p, uint32_t max_points,
                    erdp_pslg *g, erdp_edge_stats *st)
{
    char msg[200];
    erd_status s;
    ck_assert_status(erdp_extract_pslg_ex(img, p, max_points, NULL, g, st), ERD_OK);
    s = erdp_pslg_check(g, erd_image_width(img), erd_image_height(img), msg, sizeof msg);
    ck_assert_msg(s == ERD_OK, "invalid PSLG: %s", msg);
    ck_assert_uint_le(g->npoints, max_points);
    check_in_cdt(g, erd_image_width(img), erd_image_height(img));
}

/* Vertex degrees; returns the number of connected components (union-find
 * over the points, iterative). */
static uint32_t components(const erdp_pslg *g, uint32_t *deg)
{
    uint32_t *parent = malloc(sizeof *parent * (g->npoints + 1)), i, n = 0;
    for (i = 0; i < g->npoints; i++) {
        parent[i] = i;
        deg[i] = 0;
    }
    for (i = 0; i < g->nsegs; i++) {
        uint32_t a = g->segs[2 * i], b = g->segs[2 * i + 1];
        deg[a]++;
        deg[b]++;
        while (parent[a] != a) a = parent[a];
        while (parent[b] != b) b = parent[b];
        if (a != b)
            parent[a < b ? b : a] = a < b ? a : b;
    }
    for (i = 0; i < g->npoints; i++)
        n += parent[i] == i;
    free(parent);
    return n;
}

/* ------------------------------------------------------------- params */

START_TEST(test_params_default_scale_with_bits)
{
    erdp_edge_params p;
    erdp_edge_params_default(&p, 8);
    ck_assert_uint_eq(p.bits, 8);
    ck_assert(fabs(p.high - ERDP_EDGE_HIGH_DEFAULT * 255.0) < 1e-12);
    ck_assert(fabs(p.low_ratio - 0.4) < 1e-12);
    ck_assert_int_eq(p.side, ERDP_SIDE_CENTRE);
    erdp_edge_params_default(&p, 12);
    ck_assert(fabs(p.high - ERDP_EDGE_HIGH_DEFAULT * 4095.0) < 1e-9);
    erdp_edge_params_default(&p, 16);
    ck_assert(fabs(p.high - ERDP_EDGE_HIGH_DEFAULT * 65535.0) < 1e-9);
    /* Budget: floor(f N) - 4 corners. */
    erdp_edge_params_default(&p, 8);
    p.budget_fraction = 0.5;
    ck_assert_uint_eq(erdp_pslg_budget(&p, 5243), 2617);
    ck_assert_uint_eq(erdp_pslg_budget(&p, 164), 78);
    p.budget_fraction = 0.8;
    ck_assert_uint_eq(erdp_pslg_budget(&p, 5243), 4190);
    ck_assert_uint_eq(erdp_pslg_budget(&p, 8), 2);
    ck_assert_uint_eq(erdp_pslg_budget(&p, 0), 0);
}
END_TEST

START_TEST(test_step_response_matches_gradient)
{
    /* A unit-height step of 100 levels between x = 15 and 16: the peak
     * gradient magnitude is 100 * erdp_step_response(sigma). */
    double sigmas[] = {0.0, 0.7, 1.0, 1.5, 2.5};
    unsigned k;
    ck_assert(fabs(erdp_step_response(0.0) - 0.5) < 1e-15);
    for (k = 0; k < sizeof sigmas / sizeof sigmas[0]; k++) {
        erd_image *img = make_image(32, 8, 8);
        erdp_gradient g;
        erd_allocator a;
        double peak = 0.0;
        uint32_t x, y;
        for (y = 0; y < 8; y++)
            for (x = 0; x < 32; x++)
                set_px(img, x, y, x >= 16 ? 150 : 50);
        ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
        ck_assert_status(erdp_gradient_compute(img, sigmas[k], 0, &a, &g), ERD_OK);
        for (x = 0; x < 32; x++)
            if (g.mag[4 * 32 + x] > peak)
                peak = g.mag[4 * 32 + x];
        ck_assert_msg(fabs(peak - 100.0 * erdp_step_response(sigmas[k])) < 1e-4,
                      "sigma %g: peak %g, expected %g", sigmas[k], peak,
                      100.0 * erdp_step_response(sigmas[k]));
        erdp_gradient_free(&g, &a);
        erd_image_destroy(img);
    }
}
END_TEST

/* The gradient of an image flipped upside down is the flipped gradient
 * with gy negated, bit for bit (the taps pair up alike both ways): a row of
 * the column pass overwritten before the row below had read it would show
 * on one side only. */
START_TEST(test_gradient_of_flipped_image_is_flipped)
{
    const uint32_t w = 37, h = 29;
    const double sigmas[] = {0.0, 0.7, 1.3, 2.5};
    erd_image *img = make_image(w, h, 8), *flip = make_image(w, h, 8);
    erd_allocator a;
    uint32_t x, y, seed = 99;
    unsigned k;
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            uint32_t v;
            seed = seed * 1103515245u + 12345u;
            v = (seed >> 16) % 256;
            set_px(img, x, y, v);
            set_px(flip, x, h - 1 - y, v);
        }
    for (k = 0; k < sizeof sigmas / sizeof sigmas[0]; k++) {
        erdp_gradient g, f;
        ck_assert_status(erdp_gradient_compute(img, sigmas[k], 0, &a, &g), ERD_OK);
        ck_assert_status(erdp_gradient_compute(flip, sigmas[k], 0, &a, &f), ERD_OK);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                size_t p = (size_t)y * w + x, q = (size_t)(h - 1 - y) * w + x;
                ck_assert_msg(g.gx[p] == f.gx[q] && g.gy[p] == -f.gy[q] && g.mag[p] == f.mag[q],
                              "sigma %g, (%u, %u): (%g, %g, %g) flipped (%g, %g, %g)",
                              sigmas[k], x, y, g.gx[p], g.gy[p], g.mag[p], f.gx[q], -f.gy[q],
                              f.mag[q]);
            }
        erdp_gradient_free(&g, &a);
        erdp_gradient_free(&f, &a);
    }
    erd_image_destroy(img);
    erd_image_destroy(flip);
}
END_TEST

/* Hysteresis over one connected blob of candidates: a checkerboard of
 * maxima (every "black" pixel a maximum across x, its diagonal neighbours
 * black too), so the walk holds many pixels at once and its stack grows
 * past its first size; every candidate becomes an edge. */
START_TEST(test_hysteresis_over_a_large_blob)
{
    const uint32_t w = 300, h = 200;
    size_t n = (size_t)w * h, i;
    float *gx = malloc(n * sizeof *gx), *gy = malloc(n * sizeof *gy), *mag = malloc(n * sizeof *mag);
    uint8_t *map = malloc(n);
    erdp_gradient g;
    erd_allocator a;
    uint32_t nms = 0, edges = 0, x, y, black = 0;
    ck_assert(gx != NULL && gy != NULL && mag != NULL && map != NULL);
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t p = (size_t)y * w + x;
            int b = (x + y) % 2 == 0 && x > 0 && x + 1 < w;
            mag[p] = b ? 110.0f : 100.0f;
            gx[p] = mag[p]; /* direction +x */
            gy[p] = 0.0f;
            black += (uint32_t)b;
        }
    memset(&g, 0, sizeof g);
    g.w = w;
    g.h = h;
    g.gx = gx;
    g.gy = gy;
    g.mag = mag;
    ck_assert_status(erdp_canny(&g, 105.0, 105.0, &a, map, &nms, &edges), ERD_OK);
    ck_assert_uint_eq(nms, black);
    ck_assert_uint_eq(edges, black);
    for (i = 0; i < n; i++) {
        x = (uint32_t)(i % w);
        y = (uint32_t)(i / w);
        ck_assert_uint_eq(map[i], (x + y) % 2 == 0 && x > 0 && x + 1 < w);
    }
    free(gx);
    free(gy);
    free(mag);
    free(map);
}
END_TEST

/* ------------------------------------------------- thinning and chains */

START_TEST(test_thinning_and_crossing_number)
{
    /* A 3-pixel-thick horizontal bar thins to a one-pixel curve whose
     * interior pixels all have crossing number 2; a square ring of width 2
     * stays a closed curve (no endpoints). */
    uint8_t map[20 * 12];
    erd_allocator a;
    uint32_t count, x, y, ends = 0, regular = 0;
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    memset(map, 0, sizeof map);
    for (y = 4; y < 7; y++)
        for (x = 2; x < 18; x++)
            map[y * 20 + x] = 1;
    ck_assert_status(erdp_thin(map, 20, 12, &a, &count), ERD_OK);
    ck_assert_uint_ge(count, 10);
    ck_assert_uint_le(count, 17);
    for (y = 0; y < 12; y++)
        for (x = 0; x < 20; x++) {
            unsigned cn;
            if (!map[y * 20 + x])
                continue;
            /* One pixel wide: no 2x2 block. */
            ck_assert(!(x + 1 < 20 && y + 1 < 12 && map[y * 20 + x + 1] &&
                        map[(y + 1) * 20 + x] && map[(y + 1) * 20 + x + 1]));
            cn = erdp_crossing_number(map, 20, 12, x, y);
            ends += cn == 1;
            regular += cn == 2;
            ck_assert_uint_le(cn, 2);
        }
    ck_assert_uint_eq(ends, 2);
    ck_assert_uint_eq(regular, count - 2);

    memset(map, 0, sizeof map);
    for (y = 2; y < 10; y++)
        for (x = 3; x < 13; x++)
            if (y < 4 || y >= 8 || x < 5 || x >= 11)
                map[y * 20 + x] = 1;
    ck_assert_status(erdp_thin(map, 20, 12, &a, &count), ERD_OK);
    ck_assert_uint_ge(count, 16);
    /* Thick corners may leave a spur; the chains after pruning are one
     * closed loop. */
    {
        erdp_gradient g;
        erdp_chains c;
        float mag[20 * 12];
        uint32_t *s, *pix;
        memset(mag, 0, sizeof mag);
        memset(&g, 0, sizeof g);
        g.w = 20;
        g.h = 12;
        g.mag = g.gx = g.gy = mag;
        ck_assert_status(erdp_chains_trace(map, &g, &a, &c), ERD_OK);
        ck_assert_status(erdp_chains_prune(&c, 20, 12, 5, &a), ERD_OK);
        ck_assert_uint_eq(c.n, 1);
        s = ERDP_CHAIN_START(&c);
        pix = ERDP_CHAIN_PIX(&c);
        ck_assert_uint_ge(s[1] - s[0], 17);
        ck_assert_uint_eq(pix[s[0]], pix[s[1] - 1]); /* closed */
        erdp_chains_free(&c, &a);
    }
}
END_TEST

START_TEST(test_douglas_peucker)
{
    /* Straight run: 2 points. L shape: 3 (the corner). Closed square loop:
     * first point, farthest point, and the other two corners. */
    int32_t line[2 * 9], ell[2 * 9], loop[2 * 13];
    uint8_t keep[13];
    uint32_t stack[26], i, kept;
    for (i = 0; i < 9; i++) {
        line[2 * i] = (int32_t)i;
        line[2 * i + 1] = (int32_t)(i / 3); /* a digital line of slope 1/3 */
        ell[2 * i] = i < 5 ? 0 : (int32_t)(i - 4);
        ell[2 * i + 1] = i < 5 ? (int32_t)i : 4;
    }
    erdp_douglas_peucker(line, 9, 1.0, keep, stack);
    for (i = 0, kept = 0; i < 9; i++)
        kept += keep[i];
    ck_assert_uint_eq(kept, 2);
    erdp_douglas_peucker(ell, 9, 1.0, keep, stack);
    ck_assert(keep[0] && keep[4] && keep[8]);
    for (i = 0, kept = 0; i < 9; i++)
        kept += keep[i];
    ck_assert_uint_eq(kept, 3);
    /* Square 0..3 x 0..3 walked as a loop of 12 steps. */
    {
        static const int32_t sq[13][2] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {3, 2},
                                          {3, 3}, {2, 3}, {1, 3}, {0, 3}, {0, 2}, {0, 1},
                                          {0, 0}};
        for (i = 0; i < 13; i++) {
            loop[2 * i] = sq[i][0];
            loop[2 * i + 1] = sq[i][1];
        }
    }
    erdp_douglas_peucker(loop, 13, 0.5, keep, stack);
    ck_assert(keep[0] && keep[3] && keep[6] && keep[9] && keep[12]);
    for (i = 0, kept = 0; i < 13; i++)
        kept += keep[i];
    ck_assert_uint_eq(kept, 5);
}
END_TEST

START_TEST(test_pslg_check_detects_conflicts)
{
    int32_t xy[] = {0, 0, 4, 4, 0, 4, 4, 0, 2, 2, 6, 6, 2, 0};
    uint32_t cross[] = {0, 1, 2, 3};
    uint32_t overlap[] = {0, 1, 4, 5};
    uint32_t touch[] = {0, 1, 4, 6}; /* ends on the other segment's interior */
    uint32_t share[] = {0, 1, 1, 5}; /* collinear, sharing one end only */
    erdp_pslg g;
    char msg[200];
    g.npoints = 7;
    g.xy = xy;
    g.nsegs = 2;
    g.segs = cross;
    ck_assert_status(erdp_pslg_check(&g, 8, 8, msg, sizeof msg), ERD_E_CROSSING);
    g.segs = overlap;
    ck_assert_status(erdp_pslg_check(&g, 8, 8, msg, sizeof msg), ERD_E_CROSSING);
    g.segs = touch;
    ck_assert_status(erdp_pslg_check(&g, 8, 8, msg, sizeof msg), ERD_OK);
    g.segs = share;
    ck_assert_status(erdp_pslg_check(&g, 8, 8, msg, sizeof msg), ERD_OK);
    ck_assert_status(erdp_pslg_check(&g, 6, 8, msg, sizeof msg), ERD_E_INVALID_ARG);
}
END_TEST

/* ------------------------------------------------- synthetic images */

START_TEST(test_disc_gives_one_loop)
{
    static const erdp_edge_side sides[] = {ERDP_SIDE_CENTRE, ERDP_SIDE_OWNER,
                                           ERDP_SIDE_OPPOSITE, ERDP_SIDE_OWNER_CHAIN};
    unsigned k;
    for (k = 0; k < 4; k++) {
        erd_image *img = make_disc(128, 120, 63.3, 58.6, 30.0, 200, 50, 0, 1);
        erdp_edge_params p;
        erdp_pslg g;
        erdp_edge_stats st;
        uint32_t deg[256], i;
        double area = 0.0;
        erdp_edge_params_default(&p, 8);
        p.side = sides[k];
        extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
        ck_assert_uint_ge(g.npoints, 8);
        ck_assert_uint_le(g.npoints, 256);
        ck_assert_uint_eq(components(&g, deg), 1);
        ck_assert_uint_eq(g.nsegs, g.npoints); /* a cycle */
        for (i = 0; i < g.npoints; i++) {
            double dx = g.xy[2 * i] - 63.3, dy = g.xy[2 * i + 1] - 58.6;
            double r = sqrt(dx * dx + dy * dy);
            ck_assert_uint_eq(deg[i], 2);
            ck_assert_msg(fabs(r - 30.0) < 1.8, "side %d: vertex at radius %g", (int)p.side, r);
        }
        /* Polygon area (segments chained head to tail or not, the shoelace
         * sum over a cycle's segments needs their orientation: use |sum|
         * after orienting along the cycle). */
        {
            uint32_t cur = 0, prev = UINT32_MAX, steps;
            for (steps = 0; steps < g.nsegs; steps++) {
                uint32_t s, next = UINT32_MAX;
                for (s = 0; s < g.nsegs; s++) {
                    uint32_t a = g.segs[2 * s], b = g.segs[2 * s + 1];
                    if (a == cur && b != prev) { next = b; break; }
                    if (b == cur && a != prev) { next = a; break; }
                }
                ck_assert_uint_ne(next, UINT32_MAX);
                area += (double)g.xy[2 * cur] * g.xy[2 * next + 1] -
                        (double)g.xy[2 * next] * g.xy[2 * cur + 1];
                prev = cur;
                cur = next;
            }
            ck_assert_uint_eq(cur, 0);
            area = fabs(area) / 2.0;
            ck_assert_msg(fabs(area - PI_ * 900.0) < 0.08 * PI_ * 900.0,
                          "side %d: loop area %g, disc area %g", (int)p.side, area,
                          PI_ * 900.0);
        }
        erdp_pslg_free(&g, NULL);
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(test_rectangle_gives_few_vertices_on_its_outline)
{
    erd_image *img = make_image(100, 90, 8);
    erdp_edge_params p;
    erdp_pslg g;
    erdp_edge_stats st;
    uint32_t x, y, i, deg[64];
    for (y = 0; y < 90; y++)
        for (x = 0; x < 100; x++)
            set_px(img, x, y, x >= 20 && x < 80 && y >= 30 && y < 70 ? 40 : 180);
    erdp_edge_params_default(&p, 8);
    extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
    ck_assert_uint_ge(g.npoints, 4);
    ck_assert_uint_le(g.npoints, 16);
    ck_assert_uint_eq(components(&g, deg), 1);
    ck_assert_uint_eq(g.nsegs, g.npoints);
    for (i = 0; i < g.npoints; i++) {
        int32_t px = g.xy[2 * i], py = g.xy[2 * i + 1];
        int near_v = (abs(px - 20) <= 2 || abs(px - 79) <= 2) && py >= 27 && py <= 72;
        int near_h = (abs(py - 30) <= 2 || abs(py - 69) <= 2) && px >= 17 && px <= 82;
        ck_assert_msg(near_v || near_h, "vertex (%d, %d) off the outline", px, py);
    }
    erdp_pslg_free(&g, NULL);
    erd_image_destroy(img);
}
END_TEST

/* A noisy straight step: vertical (columns < 50 vs >= 50) or horizontal
 * (rows < 40 vs >= 40), either polarity. With OWNER the vertices sit on the
 * first pixel of the +x side (vertical) or +y side (horizontal), whatever the
 * polarity; CENTRE keeps the NMS pixel, either side's (expect < 0). */
static void step_case(int vertical, int bright_second, erdp_edge_side side, int expect)
{
    erd_image *img = make_image(100, 80, 8);
    erdp_edge_params p;
    erdp_pslg g;
    erdp_edge_stats st;
    uint64_t seed = 7;
    uint32_t x, y, i, good = 0, deg[256];
    for (y = 0; y < 80; y++)
        for (x = 0; x < 100; x++) {
            int second = vertical ? x >= 50 : y >= 40;
            int v = (second == bright_second) ? 170 : 70;
            set_px(img, x, y, v + (int)tu_rand_below(&seed, 9) - 4);
        }
    erdp_edge_params_default(&p, 8);
    p.side = side;
    extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
    ck_assert_uint_ge(g.npoints, 2);
    ck_assert_uint_le(g.npoints, 12);
    if (components(&g, deg) != 1) {
        for (i = 0; i < g.nsegs; i++)
            fprintf(stderr, "(%d,%d)-(%d,%d) ", g.xy[2 * g.segs[2 * i]],
                    g.xy[2 * g.segs[2 * i] + 1], g.xy[2 * g.segs[2 * i + 1]],
                    g.xy[2 * g.segs[2 * i + 1] + 1]);
        ck_abort_msg("vertical %d bright_second %d side %d: %u components", vertical,
                     bright_second, (int)side, components(&g, deg));
    }
    ck_assert_uint_eq(g.nsegs, g.npoints - 1); /* one open polyline */
    for (i = 0; i < g.npoints; i++)
    {
        int32_t t = vertical ? g.xy[2 * i] : g.xy[2 * i + 1];
        int32_t edge = vertical ? 50 : 40;
        good += expect >= 0 ? t == expect : (t == edge || t == edge - 1);
    }
    ck_assert_msg(good * 10 >= g.npoints * 9,
                  "vertical %d bright_second %d side %d: %u of %u vertices at %d", vertical,
                  bright_second, (int)side, good, g.npoints, expect);
    /* The polyline spans the image. */
    {
        int32_t lo = INT32_MAX, hi = INT32_MIN;
        for (i = 0; i < g.npoints; i++) {
            int32_t t = vertical ? g.xy[2 * i + 1] : g.xy[2 * i];
            lo = t < lo ? t : lo;
            hi = t > hi ? t : hi;
        }
        ck_assert_int_le(lo, 3);
        ck_assert_int_ge(hi, (vertical ? 80 : 100) - 4);
    }
    erdp_pslg_free(&g, NULL);
    erd_image_destroy(img);
}

START_TEST(test_step_side_placement)
{
    step_case(1, 1, ERDP_SIDE_OWNER, 50);
    step_case(1, 0, ERDP_SIDE_OWNER, 50);
    step_case(0, 1, ERDP_SIDE_OWNER, 40);
    step_case(0, 0, ERDP_SIDE_OWNER, 40);
    step_case(1, 1, ERDP_SIDE_OPPOSITE, 49);
    step_case(1, 0, ERDP_SIDE_OPPOSITE, 49);
    step_case(1, 1, ERDP_SIDE_OWNER_CHAIN, 50);
    step_case(1, 0, ERDP_SIDE_OWNER_CHAIN, 50);
    /* CENTRE: either pixel of the plateau, as the noise decides. */
    step_case(1, 1, ERDP_SIDE_CENTRE, -1);
    step_case(1, 0, ERDP_SIDE_CENTRE, -1);
}
END_TEST

START_TEST(test_constant_and_tiny_images)
{
    static const uint32_t dims[][2] = {{1, 1}, {2, 2}, {3, 500}, {500, 3}, {1, 300},
                                       {300, 1}, {2, 9}, {4, 4}, {64, 64}};
    unsigned k;
    for (k = 0; k < sizeof dims / sizeof dims[0]; k++) {
        uint32_t w = dims[k][0], h = dims[k][1], x, y, pattern;
        for (pattern = 0; pattern < 3; pattern++) {
            erd_image *img = make_image(w, h, 8);
            erdp_edge_params p;
            erdp_pslg g;
            erdp_edge_stats st;
            uint64_t seed = 99 + k;
            for (y = 0; y < h; y++)
                for (x = 0; x < w; x++) {
                    int v = pattern == 0 ? 77 : pattern == 1 ? ((x + y) % 2 ? 255 : 0)
                                                           : (int)tu_rand_below(&seed, 256);
                    if (pattern == 1 && h > w) /* a step along the long axis */
                        v = y >= h / 2 ? 220 : 20;
                    set_px(img, x, y, v);
                }
            erdp_edge_params_default(&p, 8);
            extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
            if (pattern == 0)
                ck_assert_uint_eq(g.npoints, 0); /* constant: nothing */
            if (w == 1 || h == 1)
                ck_assert_uint_eq(g.npoints, 0); /* 1-D: no constraints */
            ck_assert_uint_eq(g.nsegs == 0, g.npoints == 0);
            erdp_pslg_free(&g, NULL);
            erd_image_destroy(img);
        }
    }
}
END_TEST

START_TEST(test_deterministic)
{
    erd_image *img = make_disc(200, 150, 90.5, 70.2, 40.0, 160, 60, 40, 3);
    erdp_edge_params p;
    erdp_pslg g1, g2;
    erdp_edge_stats st;
    erdp_edge_params_default(&p, 8);
    p.high = 20.0; /* low enough to pick up many noise chains */
    extract(img, &p, ERDP_PSLG_UNLIMITED, &g1, &st);
    extract(img, &p, ERDP_PSLG_UNLIMITED, &g2, &st);
    ck_assert_uint_gt(g1.npoints, 20);
    ck_assert_uint_eq(g1.npoints, g2.npoints);
    ck_assert_uint_eq(g1.nsegs, g2.nsegs);
    ck_assert(memcmp(g1.xy, g2.xy, sizeof *g1.xy * 2 * g1.npoints) == 0);
    ck_assert(memcmp(g1.segs, g2.segs, sizeof *g1.segs * 2 * g1.nsegs) == 0);
    erdp_pslg_free(&g1, NULL);
    erdp_pslg_free(&g2, NULL);
    erd_image_destroy(img);
}
END_TEST

START_TEST(test_invalid_arguments)
{
    erd_image *img = make_image(16, 16, 8), *rgb = NULL;
    erdp_edge_params p, bad;
    erdp_pslg g;
    erdp_edge_params_default(&p, 8);
    ck_assert_status(erdp_extract_pslg(NULL, &p, 10, NULL, &g), ERD_E_INVALID_ARG);
    ck_assert_uint_eq(g.npoints, 0);
    ck_assert_status(erdp_extract_pslg(img, NULL, 10, NULL, &g), ERD_E_INVALID_ARG);
    ck_assert_status(erdp_extract_pslg(img, &p, 10, NULL, NULL), ERD_E_INVALID_ARG);
    bad = p;
    bad.sigma = -1.0;
    ck_assert_status(erdp_extract_pslg(img, &bad, 10, NULL, &g), ERD_E_INVALID_ARG);
    bad = p;
    bad.sigma = NAN;
    ck_assert_status(erdp_extract_pslg(img, &bad, 10, NULL, &g), ERD_E_INVALID_ARG);
    bad = p;
    bad.dp_eps_growth = 1.0;
    ck_assert_status(erdp_extract_pslg(img, &bad, 10, NULL, &g), ERD_E_INVALID_ARG);
    bad = p;
    bad.side = (erdp_edge_side)9;
    ck_assert_status(erdp_extract_pslg(img, &bad, 10, NULL, &g), ERD_E_INVALID_ARG);
    bad = p;
    bad.bits = 0;
    ck_assert_status(erdp_extract_pslg(img, &bad, 10, NULL, &g), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_create(16, 16, 3, 8, NULL, &rgb), ERD_OK);
    ck_assert_status(erdp_extract_pslg(rgb, &p, 10, NULL, &g), ERD_E_UNSUPPORTED);
    erdp_pslg_free(&g, NULL);
    erdp_pslg_free(NULL, NULL);
    erd_image_destroy(rgb);
    erd_image_destroy(img);
}
END_TEST

START_TEST(test_allocation_failures_are_clean)
{
    erd_image *img = make_disc(60, 50, 30.0, 25.0, 15.0, 200, 40, 10, 5);
    erdp_edge_params p;
    erdp_pslg g;
    tu_alloc_counter c;
    erd_allocator a = tu_allocator(&c);
    long k, total;
    erdp_edge_params_default(&p, 8);
    tu_alloc_counter_init(&c);
    ck_assert_status(erdp_extract_pslg(img, &p, ERDP_PSLG_UNLIMITED, &a, &g), ERD_OK);
    ck_assert_uint_gt(g.npoints, 0);
    erdp_pslg_free(&g, &a);
    ck_assert_int_eq(c.allocs, c.frees);
    /* Fail every call from call k on (alloc or realloc): each point where
     * the extraction can run out of memory. */
    total = c.calls;
    for (k = 0; k < total; k++) {
        erd_status st;
        tu_alloc_counter_init(&c);
        tu_alloc_fail_after(&c, k, 1);
        st = erdp_extract_pslg(img, &p, ERDP_PSLG_UNLIMITED, &a, &g);
        ck_assert_msg(st == ERD_E_NOMEM || st == ERD_OK, "allocation %ld: %s", k,
                      erd_status_name(st));
        if (st == ERD_OK)
            erdp_pslg_free(&g, &a);
        else
            ck_assert(g.npoints == 0 && g.xy == NULL && g.segs == NULL);
        ck_assert_msg(c.allocs == c.frees, "allocation %ld failed: %ld allocs, %ld frees", k,
                      c.allocs, c.frees);
    }
    erd_image_destroy(img);
}
END_TEST

/* ------------------------------------------------- the budget rule */

START_TEST(test_budget_is_respected)
{
    /* Many noisy discs: lots of chains. */
    erd_image *img = make_image(256, 256, 8);
    erdp_edge_params p;
    erdp_pslg g;
    erdp_edge_stats st;
    uint64_t seed = 11;
    uint32_t x, y, full, budgets[] = {0, 1, 2, 3, 5, 17, 60, 150, 400, 1000}, k;
    for (y = 0; y < 256; y++)
        for (x = 0; x < 256; x++) {
            double fx = (double)(x % 32) - 15.5, fy = (double)(y % 32) - 15.5;
            int v = fx * fx + fy * fy < 100.0 + (double)((x / 32 + y / 32) % 5) * 20 ? 190 : 60;
            set_px(img, x, y, v + (int)tu_rand_below(&seed, 21) - 10);
        }
    erdp_edge_params_default(&p, 8);
    extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
    full = g.npoints;
    ck_assert_uint_gt(full, 400);
    ck_assert_uint_eq(st.points_unbudgeted, full);
    erdp_pslg_free(&g, NULL);
    for (k = 0; k < 2 * sizeof budgets / sizeof budgets[0]; k++) {
        uint32_t b = budgets[k % (sizeof budgets / sizeof budgets[0])];
        int growth = k >= sizeof budgets / sizeof budgets[0];
        /* Default: whole chains go; with growth the tolerance grows (and
         * is bisected) first. */
        p.dp_eps_max = growth ? 4.0 : p.dp_eps;
        extract(img, &p, b, &g, &st);
        ck_assert_uint_le(g.npoints, b);
        ck_assert_uint_eq(st.points_unbudgeted, b == 0 ? 0 : full);
        if (b > 0 && b < full) {
            if (growth)
                ck_assert(st.eps_used > p.dp_eps && st.eps_used <= 4.0);
            else
                ck_assert(st.eps_used == p.dp_eps && st.dropped_chains > 0);
        }
        /* The budget is used: dropping stops at the first fit and the
         * bisection lands near the budget. */
        if (b >= full)
            ck_assert_uint_eq(g.npoints, full);
        else if (b >= 150)
            ck_assert_msg(g.npoints * 10 >= b * 7, "budget %u (growth %d): %u points of %u, %u chains dropped of %u", b,
                          growth, g.npoints, full, st.dropped_chains, st.kept_chains);
        erdp_pslg_free(&g, NULL);
    }
    erd_image_destroy(img);
}
END_TEST

/* ------------------------------------------------- shared images */

static int is_png(const char *name)
{
    size_t n = strlen(name);
    return n > 4 && strcmp(name + n - 4, ".png") == 0;
}

static unsigned run_dir(const char *dir, unsigned *twelve_bit)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    unsigned count = 0;
    if (d == NULL)
        return 0;
    while ((e = readdir(d)) != NULL) {
        char path[4096];
        erd_image *img;
        erdp_edge_params p;
        erdp_pslg g;
        erdp_edge_stats st;
        unsigned s;
        uint32_t n_target;
        if (!is_png(e->d_name))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        {
            erd_read_options ro;
            erd_error err;
            erd_read_options_init(&ro);
            ro.flags = ERD_READ_TO_GREY;
            img = NULL;
            ck_assert_msg(erd_image_read_file(path, &ro, &img, &err) == ERD_OK,
                          "cannot read %s: %s", path, err.message);
        }
        erdp_edge_params_default(&p, erd_image_bits(img));
        if (erd_image_bits(img) == 12) {
            ck_assert(fabs(p.high - ERDP_EDGE_HIGH_DEFAULT * 4095.0) < 1e-9);
            (*twelve_bit)++;
        }
        for (s = 0; s < 4; s++) {
            p.side = (erdp_edge_side)s;
            extract(img, &p, ERDP_PSLG_UNLIMITED, &g, &st);
            ck_assert_msg(g.npoints > 0, "%s: no polylines", e->d_name);
            erdp_pslg_free(&g, NULL);
        }
        p.side = ERDP_SIDE_CENTRE;
        /* Budgets of the Table II densities 0.125 % and 1 %. */
        n_target = (uint32_t)(0.00125 * erd_image_width(img) * erd_image_height(img) + 0.5);
        extract(img, &p, erdp_pslg_budget(&p, n_target), &g, &st);
        erdp_pslg_free(&g, NULL);
        n_target = (uint32_t)(0.01 * erd_image_width(img) * erd_image_height(img) + 0.5);
        extract(img, &p, erdp_pslg_budget(&p, n_target), &g, &st);
        erdp_pslg_free(&g, NULL);
        erd_image_destroy(img);
        count++;
    }
    closedir(d);
    return count;
}

START_TEST(test_committed_images_give_valid_pslgs)
{
    char dir[1024];
    unsigned twelve = 0;
    ck_assert_ptr_nonnull(tu_source_file("tests/data", dir, sizeof dir));
    ck_assert_uint_ge(run_dir(dir, &twelve), 1);
}
END_TEST

START_TEST(test_shared_images_give_valid_pslgs)
{
    const char *dir = tu_shared_images();
    char sub[4096];
    unsigned n, twelve = 0;
    n = run_dir(dir, &twelve);
    snprintf(sub, sizeof sub, "%s/color", dir);
    n += run_dir(sub, &twelve);
    ck_assert_uint_ge(n, 1);
    fprintf(stderr, "edges: %u shared images checked (%u 12-bit)\n", n, twelve);
}
END_TEST

START_TEST(test_twelve_bit_thresholds_scale)
{
    /* The same picture at 8 and at 12 bits (x 4095/255) gives the same edge
     * pixels with each depth's defaults, and an 8-bit parameter set applied
     * to the 12-bit image is rescaled to the same thresholds. */
    erd_image *i8 = make_disc(96, 96, 47.0, 45.0, 25.0, 150, 100, 6, 21);
    erd_image *i12 = make_image(96, 96, 12);
    erdp_edge_params p8, p12;
    erdp_pslg g8, g12, gx;
    erdp_edge_stats s8, s12, sx;
    size_t i;
    for (i = 0; i < 96 * 96; i++)
        erd_image_data(i12)[i] = (uint16_t)(erd_image_cdata(i8)[i] * 4095u / 255u);
    erdp_edge_params_default(&p8, 8);
    erdp_edge_params_default(&p12, 12);
    extract(i8, &p8, ERDP_PSLG_UNLIMITED, &g8, &s8);
    extract(i12, &p12, ERDP_PSLG_UNLIMITED, &g12, &s12);
    extract(i12, &p8, ERDP_PSLG_UNLIMITED, &gx, &sx);
    ck_assert_uint_gt(s8.edge_pixels, 50);
    /* x 4095/255 is rounded to integers: allow a pixel or two. */
    ck_assert_msg(abs((int)s8.edge_pixels - (int)s12.edge_pixels) <= 2 + (int)s8.edge_pixels / 50,
                  "8-bit %u vs 12-bit %u edge pixels", s8.edge_pixels, s12.edge_pixels);
    ck_assert_uint_eq(s12.edge_pixels, sx.edge_pixels);
    ck_assert_msg(abs((int)g8.npoints - (int)g12.npoints) <= 2 + (int)g8.npoints / 10,
                  "8-bit %u vs 12-bit %u points", g8.npoints, g12.npoints);
    /* Unscaled 8-bit thresholds on 12-bit data would see edges everywhere. */
    p8.bits = 12;
    erdp_pslg_free(&gx, NULL);
    extract(i12, &p8, ERDP_PSLG_UNLIMITED, &gx, &sx);
    ck_assert_uint_gt(sx.edge_pixels, s12.edge_pixels);
    erdp_pslg_free(&g8, NULL);
    erdp_pslg_free(&g12, NULL);
    erdp_pslg_free(&gx, NULL);
    erd_image_destroy(i8);
    erd_image_destroy(i12);
}
END_TEST

static Suite *edges_suite(void)
{
    Suite *s = suite_create("edges");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_params_default_scale_with_bits);
    tcase_add_test(tc, test_step_response_matches_gradient);
    tcase_add_test(tc, test_gradient_of_flipped_image_is_flipped);
    tcase_add_test(tc, test_hysteresis_over_a_large_blob);
    tcase_add_test(tc, test_thinning_and_crossing_number);
    tcase_add_test(tc, test_douglas_peucker);
    tcase_add_test(tc, test_pslg_check_detects_conflicts);
    tcase_add_test(tc, test_disc_gives_one_loop);
    tcase_add_test(tc, test_rectangle_gives_few_vertices_on_its_outline);
    tcase_add_test(tc, test_step_side_placement);
    tcase_add_test(tc, test_constant_and_tiny_images);
    tcase_add_test(tc, test_deterministic);
    tcase_add_test(tc, test_invalid_arguments);
    tcase_add_test(tc, test_allocation_failures_are_clean);
    tcase_add_test(tc, test_budget_is_respected);
    tcase_add_test(tc, test_twelve_bit_thresholds_scale);
    tcase_add_test(tc, test_committed_images_give_valid_pslgs);
    suite_add_tcase(s, tc);
    tu_add_image_test(tu_images_case(s), test_shared_images_give_valid_pslgs);
    return s;
}

int main(void)
{
    return tu_run_suite(edges_suite());
}
