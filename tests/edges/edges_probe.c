/*
 * edges-probe: a debugging and measurement aid for the edge stage (not a
 * test, not installed). For each PNG image it runs erdp_extract_pslg_ex and
 * prints one TSV row with the counts, the time and the on-edge side proxy:
 *
 *   onedge   lattice points lying on the PSLG (vertices with two incident
 *            segments and points inside segments)
 *   own_rmse RMS of phi(p) - phi(r_own), r_own = the lattice point 2 px into
 *            the wedge that owns p under formats/raster.md 3 (the face that
 *            contains p + eps*(sx, eps*sy)); small = the on-edge pixel looks
 *            like the side it is scored against
 *   wrong    fraction of those p closer in value to the other side's point
 *
 * Options: --side 0|1|2 --high H --sigma S --min-chain L --eps E
 *          --points N (budget: max_points = erdp_pslg_budget(N))
 *          --repeat R (best CPU time of R runs, ms) --overlay OUT.png
 *          --crop X,Y,W,H --zoom Z (overlay window and magnification)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/polylines.h"
#include <png.h>

static int write_rgb(const char *path, const unsigned char *rgb, unsigned w, unsigned h)
{
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    im.width = w;
    im.height = h;
    im.format = PNG_FORMAT_RGB;
    return png_image_write_to_file(&im, path, 0, rgb, 0, NULL) ? 0 : 1;
}

static erd_image *read_grey(const char *path)
{
    erd_read_options ro;
    erd_image *img = NULL;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    return erd_image_read_file(path, &ro, &img, NULL) == ERD_OK ? img : NULL;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static unsigned gcdu(unsigned a, unsigned b)
{
    while (b) {
        unsigned t = a % b;
        a = b;
        b = t;
    }
    return a;
}

typedef struct proxy {
    double se;
    unsigned long n, wrong;
} proxy;

/* One on-edge pixel p with incident directions d1, d2 (angles). */
static void score(const erd_image *img, int32_t px, int32_t py, double t1, double t2,
                  proxy *pr)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img);
    const uint16_t *d = erd_image_cdata(img);
    double sx = px < (int32_t)w - 1 ? 1.0 : -1.0, sy = py < (int32_t)h - 1 ? 1.0 : -1.0;
    double alpha = atan2(1e-9 * sy, sx), two_pi = 6.283185307179586;
    double span = fmod(t2 - t1 + 2 * two_pi, two_pi), off = fmod(alpha - t1 + 2 * two_pi, two_pi);
    double lo, width, bis, v, vo, vx;
    long ox, oy, xx, xy2;
    if (off < span) {
        lo = t1;
        width = span;
    } else {
        lo = t2;
        width = two_pi - span;
    }
    bis = lo + width / 2;
    ox = lround(px + 2 * cos(bis));
    oy = lround(py + 2 * sin(bis));
    xx = lround(px - 2 * cos(bis));
    xy2 = lround(py - 2 * sin(bis));
    if (ox < 0 || oy < 0 || ox >= (long)w || oy >= (long)h || xx < 0 || xy2 < 0 ||
        xx >= (long)w || xy2 >= (long)h)
        return;
    v = d[(size_t)py * w + px];
    vo = d[(size_t)oy * w + ox];
    vx = d[(size_t)xy2 * w + xx];
    pr->se += (v - vo) * (v - vo);
    pr->n++;
    if (fabs(v - vx) < fabs(v - vo))
        pr->wrong++;
}

static void side_proxy(const erd_image *img, const erdp_pslg *g, proxy *pr)
{
    unsigned *deg = calloc(g->npoints + 1, sizeof *deg);
    double *ang = calloc(2 * (size_t)g->npoints + 2, sizeof *ang);
    uint32_t i;
    memset(pr, 0, sizeof *pr);
    for (i = 0; i < g->nsegs; i++) {
        uint32_t a = g->segs[2 * i], b = g->segs[2 * i + 1];
        int32_t dx = g->xy[2 * b] - g->xy[2 * a], dy = g->xy[2 * b + 1] - g->xy[2 * a + 1];
        unsigned k = gcdu((unsigned)abs(dx), (unsigned)abs(dy)), j;
        double t = atan2(dy, dx), tb = atan2(-dy, -dx);
        if (deg[a] < 2) ang[2 * a + deg[a]] = t;
        if (deg[b] < 2) ang[2 * b + deg[b]] = tb;
        deg[a]++;
        deg[b]++;
        for (j = 1; j < k; j++)
            score(img, g->xy[2 * a] + (int32_t)(dx / (int)k) * (int32_t)j,
                  g->xy[2 * a + 1] + (int32_t)(dy / (int)k) * (int32_t)j, t, tb, pr);
    }
    for (i = 0; i < g->npoints; i++)
        if (deg[i] == 2)
            score(img, g->xy[2 * i], g->xy[2 * i + 1], ang[2 * i], ang[2 * i + 1], pr);
    free(deg);
    free(ang);
}

static void put(unsigned char *rgb, unsigned W, unsigned H, long x, long y, unsigned r,
                unsigned g, unsigned b)
{
    if (x < 0 || y < 0 || x >= (long)W || y >= (long)H)
        return;
    rgb[3 * ((size_t)y * W + x)] = (unsigned char)r;
    rgb[3 * ((size_t)y * W + x) + 1] = (unsigned char)g;
    rgb[3 * ((size_t)y * W + x) + 2] = (unsigned char)b;
}

static void overlay(const char *path, const erd_image *img, const erdp_pslg *g, long cx,
                    long cy, long cw, long ch, int zoom)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), i;
    unsigned maxv = erd_image_max_value(img);
    unsigned W, H, x, y;
    unsigned char *rgb;
    if (cw <= 0 || cx + cw > (long)w) cw = (long)w - cx;
    if (ch <= 0 || cy + ch > (long)h) ch = (long)h - cy;
    W = (unsigned)(cw * zoom);
    H = (unsigned)(ch * zoom);
    rgb = malloc((size_t)W * H * 3);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            unsigned v = erd_image_cdata(img)[(size_t)(cy + y / zoom) * w + (cx + x / zoom)];
            unsigned c = v * 200u / (maxv ? maxv : 1) + 30;
            put(rgb, W, H, x, y, c, c, c);
        }
    /* Segments through pixel centres. */
    for (i = 0; i < g->nsegs; i++) {
        const int32_t *a = g->xy + 2 * g->segs[2 * i], *b = g->xy + 2 * g->segs[2 * i + 1];
        double ax = (a[0] - cx + 0.5) * zoom, ay = (a[1] - cy + 0.5) * zoom;
        double bx = (b[0] - cx + 0.5) * zoom, by = (b[1] - cy + 0.5) * zoom;
        double len = fmax(fabs(bx - ax), fabs(by - ay)), t;
        for (t = 0; t <= len; t += 0.5)
            put(rgb, W, H, lround(ax + (bx - ax) * t / (len > 0 ? len : 1)) ,
                lround(ay + (by - ay) * t / (len > 0 ? len : 1)), 255, 40, 40);
    }
    for (i = 0; i < g->npoints; i++) {
        long px = (g->xy[2 * i] - cx) * zoom, py = (g->xy[2 * i + 1] - cy) * zoom;
        int dx, dy;
        for (dy = 0; dy < zoom; dy++)
            for (dx = 0; dx < zoom; dx++)
                if (zoom < 3 || (dx > 0 && dy > 0 && dx < zoom - 1 && dy < zoom - 1))
                    put(rgb, W, H, px + dx, py + dy, 40, 255, 40);
    }
    if (write_rgb(path, rgb, W, H) != 0)
        fprintf(stderr, "edges-probe: cannot write %s\n", path);
    free(rgb);
}

int main(int argc, char **argv)
{
    erdp_edge_params p;
    int i, have = 0, repeat = 1, zoom = 1, side = -1;
    double high = -1, sigma = -1, eps = -1;
    long min_chain = -1, points = 0, cx = 0, cy = 0, cw = 0, ch = 0;
    const char *ov = NULL;
    printf("image\tbits\tside\thigh\tpoints_target\tmax_points\tnms\tedge\tthin\tchains\tkept"
           "\tn0_unbudgeted\tnpoints\tnsegs\teps\trefine\tdropsegs\tdropchains\tms"
           "\tonedge\town_rmse\town_se\twrong\n");
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--side") && i + 1 < argc) side = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--high") && i + 1 < argc) high = atof(argv[++i]);
        else if (!strcmp(argv[i], "--sigma") && i + 1 < argc) sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--eps") && i + 1 < argc) eps = atof(argv[++i]);
        else if (!strcmp(argv[i], "--min-chain") && i + 1 < argc) min_chain = atol(argv[++i]);
        else if (!strcmp(argv[i], "--points") && i + 1 < argc) points = atol(argv[++i]);
        else if (!strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--zoom") && i + 1 < argc) zoom = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--overlay") && i + 1 < argc) ov = argv[++i];
        else if (!strcmp(argv[i], "--crop") && i + 1 < argc)
            sscanf(argv[++i], "%ld,%ld,%ld,%ld", &cx, &cy, &cw, &ch);
        else {
            erd_image *img = read_grey(argv[i]);
            erdp_pslg g;
            erdp_edge_stats st;
            uint32_t maxp;
            double best = 1e30;
            int r;
            proxy pr;
            const char *base = strrchr(argv[i], '/');
            have = 1;
            if (img == NULL) {
                fprintf(stderr, "edges-probe: cannot read %s\n", argv[i]);
                return 1;
            }
            erdp_edge_params_default(&p, erd_image_bits(img));
            if (side >= 0) p.side = (erdp_edge_side)side;
            if (high >= 0) p.high = high * (double)((1u << p.bits) - 1) / 255.0;
            if (sigma >= 0) p.sigma = sigma;
            if (eps >= 0) { p.dp_eps = eps; if (p.dp_eps_max < eps) p.dp_eps_max = eps; }
            if (min_chain >= 0) p.min_chain = (uint32_t)min_chain;
            maxp = points > 0 ? erdp_pslg_budget(&p, (uint32_t)points) : ERDP_PSLG_UNLIMITED;
            for (r = 0; r < repeat; r++) {
                double t0 = now_ms(), t;
                if (r > 0)
                    erdp_pslg_free(&g, NULL);
                if (erdp_extract_pslg_ex(img, &p, maxp, NULL, &g, &st) != ERD_OK) {
                    fprintf(stderr, "edges-probe: extraction failed on %s\n", argv[i]);
                    return 1;
                }
                t = now_ms() - t0;
                if (t < best)
                    best = t;
            }
            side_proxy(img, &g, &pr);
            printf("%s\t%u\t%d\t%.1f\t%ld\t%ld\t%u\t%u\t%u\t%u\t%u\t%u\t%u\t%u\t%.3f\t%u\t%u\t%u"
                   "\t%.2f\t%lu\t%.2f\t%.0f\t%.3f\n",
                   base ? base + 1 : argv[i], erd_image_bits(img), (int)p.side, p.high, points,
                   maxp == ERDP_PSLG_UNLIMITED ? -1L : (long)maxp, st.nms_pixels,
                   st.edge_pixels, st.thin_pixels, st.chains, st.kept_chains,
                   st.points_unbudgeted, g.npoints, g.nsegs, st.eps_used, st.refinements,
                   st.dropped_segments, st.dropped_chains, best, pr.n,
                   pr.n ? sqrt(pr.se / (double)pr.n) : 0.0, pr.se,
                   pr.n ? (double)pr.wrong / (double)pr.n : 0.0);
            if (ov != NULL)
                overlay(ov, img, &g, cx, cy, cw, ch, zoom < 1 ? 1 : zoom);
            erdp_pslg_free(&g, NULL);
            erd_image_destroy(img);
        }
    }
    if (!have)
        fprintf(stderr, "usage: edges-probe [options] image.png...\n");
    return have ? 0 : 2;
}
