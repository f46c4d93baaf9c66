/*
 * edges-mesh: measures the edge stage by the quality of the meshes built on
 * it (not a test, not installed). For each image and density: PSLG within
 * the budget -> corners + PSLG vertices + error-diffusion points (MMSODD,
 * reproduction defaults) to exactly N -> erd_mesh_create with the segments
 * -> wedge values by LINE_SEARCH (ERDED), FACE_LS (the paper) and JOINT_LS
 * (ours) -> PSNR. One TSV row per image, density and method.
 *
 * An image argument "synth<seed>" is generated in code (see synth_image),
 * "synth<seed>.png" with --write-synth writes it out.
 * Options: --side 0|1|2|3 --high H (levels at 8 bits) --sigma S --low R
 *          --min-chain L --eps E --eps-max E --budget F --density D[,D...]
 *          --methods ls,face,joint,ed (ed: plain error diffusion, corners
 *          only, no constraints, interpolated values)
 *          --kappa K --kappa-radius R: ED density times K within distance R
 *          of a segment (lib/analysis/segdist.h)
 *          --breakdown: per method, the squared error and the ED points by
 *          distance to the nearest segment (stderr, lines starting "#bd")
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/mmsodd.h"
#include "analysis/segdist.h"
#include "analysis/polylines.h"
#include "generate/sample.h"

static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}


/* Synthetic piecewise-smooth test image "synth<seed>" (tuning material
 * outside the test set): a shaded background and 14 shaded ellipses and
 * rotated rectangles, supersampled 4x4, blurred with a sigma that depends
 * on the seed (0.6 + 0.5 * (seed % 4) pixels: soft edges like bull's),
 * plus +-2 levels of noise. Deterministic. */
static uint64_t sm_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double sm_unit(uint64_t *s) { return (double)(sm_next(s) >> 11) / 9007199254740992.0; }

static erd_image *synth_image(unsigned seed)
{
    enum { W = 512, H = 512, K = 14 };
    double cx[K], cy[K], ra[K], rb[K], th[K], base[K], gx[K], gy[K], sigma;
    int kind[K], k, x, y, i, j, r;
    double *v = malloc(sizeof *v * W * H), *t = malloc(sizeof *t * W * H), ker[64];
    uint64_t s = 0x5eed0000u + seed;
    erd_image *img = NULL;
    double bg0 = 40 + 150 * sm_unit(&s), bgx = (sm_unit(&s) - 0.5) * 0.2, bgy = (sm_unit(&s) - 0.5) * 0.2;
    for (k = 0; k < K; k++) {
        cx[k] = W * sm_unit(&s);
        cy[k] = H * sm_unit(&s);
        ra[k] = 20 + 110 * sm_unit(&s);
        rb[k] = 20 + 110 * sm_unit(&s);
        th[k] = 3.14159265 * sm_unit(&s);
        base[k] = 20 + 215 * sm_unit(&s);
        gx[k] = (sm_unit(&s) - 0.5) * 0.6;
        gy[k] = (sm_unit(&s) - 0.5) * 0.6;
        kind[k] = (int)(sm_next(&s) % 2);
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double acc = 0;
            for (j = 0; j < 4; j++)
                for (i = 0; i < 4; i++) {
                    double px = x + (i + 0.5) / 4 - 0.5, py = y + (j + 0.5) / 4 - 0.5;
                    double val = bg0 + bgx * (px - W / 2) + bgy * (py - H / 2);
                    for (k = 0; k < K; k++) {
                        double dx = px - cx[k], dy = py - cy[k];
                        double u = dx * cos(th[k]) + dy * sin(th[k]), w = -dx * sin(th[k]) + dy * cos(th[k]);
                        int in = kind[k] ? (u * u / (ra[k] * ra[k]) + w * w / (rb[k] * rb[k]) <= 1.0)
                                         : (fabs(u) <= ra[k] && fabs(w) <= rb[k] * 0.5);
                        if (in)
                            val = base[k] + gx[k] * dx + gy[k] * dy;
                    }
                    acc += val;
                }
            v[y * W + x] = acc / 16;
        }
    sigma = 0.6 + 0.5 * (seed % 4);
    r = (int)ceil(3 * sigma);
    {
        double sum = 0;
        for (i = -r; i <= r; i++) sum += ker[i + r] = exp(-i * i / (2 * sigma * sigma));
        for (i = -r; i <= r; i++) ker[i + r] /= sum;
    }
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double acc = 0;
            for (i = -r; i <= r; i++) {
                int xx = x + i < 0 ? 0 : x + i >= W ? W - 1 : x + i;
                acc += ker[i + r] * v[y * W + xx];
            }
            t[y * W + x] = acc;
        }
    erd_image_create(W, H, 1, 8, NULL, &img);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double acc = 0;
            long q;
            for (i = -r; i <= r; i++) {
                int yy = y + i < 0 ? 0 : y + i >= H ? H - 1 : y + i;
                acc += ker[i + r] * t[yy * W + x];
            }
            q = lround(acc + (double)(sm_next(&s) % 5) - 2.0);
            erd_image_data(img)[y * W + x] = (uint16_t)(q < 0 ? 0 : q > 255 ? 255 : q);
        }
    free(v);
    free(t);
    return img;
}

static double opt_kappa = 1.0, opt_kappa_radius = 1.0;
static int opt_breakdown = 0, opt_feedback = 0, opt_sym = 0;
static double opt_gamma = 1.0;
static int opt_crop[4] = {0, 0, 0, 0}, opt_scale = 8;
static const char *opt_dump = NULL;

/* --dump PREFIX --crop x,y,w,h: PREFIX_<image>_<method>.png, a magnified crop:
 * the original with the segments (white lines), polyline vertices (white
 * dots) and other vertices (black dots); the reconstruction; the inverted
 * absolute error times 4. */
static void dump_crop(const char *name, const char *label, const erd_mesh *mesh,
                      const erd_image *img, const int32_t *xy, uint32_t nfix, uint32_t n,
                      const erdp_pslg *g)
{
    int S = opt_scale, cx = opt_crop[0], cy = opt_crop[1], cw = opt_crop[2], ch = opt_crop[3];
    uint32_t w = erd_image_width(img), h = erd_image_height(img), i;
    erd_image *r = NULL, *o = NULL;
    uint16_t *od;
    int x, y, panel;
    char path[512];
    if (cw <= 0 || ch <= 0 || erd_mesh_render(mesh, &r) != ERD_OK)
        return;
    if (erd_image_create((uint32_t)(3 * cw * S + 4 * S), (uint32_t)(ch * S), 1, 8, NULL, &o) != ERD_OK)
        return;
    od = erd_image_data(o);
    memset(od, 0, sizeof *od * erd_image_width(o) * erd_image_height(o));
    for (panel = 0; panel < 3; panel++)
        for (y = 0; y < ch * S; y++)
            for (x = 0; x < cw * S; x++) {
                int px = cx + x / S, py = cy + y / S, v;
                if (px < 0 || py < 0 || px >= (int)w || py >= (int)h)
                    continue;
                {
                    int a = erd_image_cdata(img)[(size_t)py * w + (size_t)px];
                    int b = erd_image_data(r)[(size_t)py * w + (size_t)px];
                    v = panel == 0 ? a : panel == 1 ? b : 255 - 4 * abs(a - b);
                    if (v < 0) v = 0;
                }
                od[(size_t)y * erd_image_width(o) + (size_t)(panel * (cw + 2) * S + x)] = (uint16_t)v;
            }
    /* segments on panels 0 and 1 */
    for (i = 0; i < g->nsegs; i++) {
        const int32_t *a = g->xy + 2 * (size_t)g->segs[2 * i], *b = g->xy + 2 * (size_t)g->segs[2 * i + 1];
        int st, steps = 4 * S * (abs(b[0] - a[0]) + abs(b[1] - a[1]) + 1);
        for (st = 0; st <= steps; st++) {
            double t = (double)st / steps;
            int X = (int)floor(((a[0] + t * (b[0] - a[0])) - cx) * S + S / 2.0);
            int Y = (int)floor(((a[1] + t * (b[1] - a[1])) - cy) * S + S / 2.0);
            for (panel = 0; panel < 2; panel++)
                if (X >= 0 && Y >= 0 && X < cw * S && Y < ch * S)
                    od[(size_t)Y * erd_image_width(o) + (size_t)(panel * (cw + 2) * S + X)] = 255;
        }
    }
    for (i = 0; i < n; i++) {
        int X = (xy[2 * i] - cx) * S + S / 2, Y = (xy[2 * i + 1] - cy) * S + S / 2, dx, dy;
        for (dy = -1; dy <= 1; dy++)
            for (dx = -1; dx <= 1; dx++)
                for (panel = 0; panel < 2; panel++)
                    if (X + dx >= 0 && Y + dy >= 0 && X + dx < cw * S && Y + dy < ch * S)
                        od[(size_t)(Y + dy) * erd_image_width(o) + (size_t)(panel * (cw + 2) * S + X + dx)] =
                            i < nfix ? 255 : 0;
    }
    snprintf(path, sizeof path, "%s_%s_%s.png", opt_dump, name, label);
    erd_image_write_file(o, path, ERD_FORMAT_PNG, NULL);
    erd_image_destroy(o);
    erd_image_destroy(r);
}

/* Distance bins of the breakdown: 0, (0,1], (1,2], (2,4], >4. */
#define BD_BINS 5
#define BD_RADIUS 4.0
static int bd_bin(float d)
{
    return d <= 0.0f ? 0 : d <= 1.0f ? 1 : d <= 2.0f ? 2 : d <= 4.0f ? 3 : 4;
}

/* Squared error of the mesh per distance bin, and the non-fixed points per
 * bin; printed as "#bd" lines on stderr. */
static void breakdown(const char *name, double dens, const char *label, const erd_mesh *mesh,
                      const erd_image *img, const float *dist, const int32_t *xy, uint32_t nfix,
                      uint32_t n)
{
    erd_image *r = NULL;
    double se[BD_BINS] = {0}, tot = 0;
    unsigned long pix[BD_BINS] = {0}, pts[BD_BINS] = {0};
    uint32_t w = erd_image_width(img), h = erd_image_height(img), i;
    int b;
    if (erd_mesh_render(mesh, &r) != ERD_OK)
        return;
    for (i = 0; i < w * h; i++) {
        double e = (double)erd_image_data(r)[i] - (double)erd_image_cdata(img)[i];
        b = bd_bin(dist[i]);
        se[b] += e * e;
        pix[b]++;
        tot += e * e;
    }
    {
        unsigned long border = 0;
        for (i = nfix; i < n; i++) {
            pts[bd_bin(dist[(size_t)xy[2 * i + 1] * w + (size_t)xy[2 * i]])]++;
            border += xy[2 * i] == 0 || xy[2 * i + 1] == 0 || xy[2 * i] == (int32_t)w - 1 ||
                      xy[2 * i + 1] == (int32_t)h - 1;
        }
        fprintf(stderr, "#bd\t%s\t%.3f\t%s\tborder_points\t%lu\n", name, dens * 100, label, border);
    }
    fprintf(stderr, "#bd\t%s\t%.3f\t%s\tbins 0,<=1,<=2,<=4,>4\tpix", name, dens * 100, label);
    for (b = 0; b < BD_BINS; b++) fprintf(stderr, "\t%lu", pix[b]);
    fprintf(stderr, "\tse%%");
    for (b = 0; b < BD_BINS; b++) fprintf(stderr, "\t%.1f", 100.0 * se[b] / (tot > 0 ? tot : 1));
    fprintf(stderr, "\tmse");
    for (b = 0; b < BD_BINS; b++) fprintf(stderr, "\t%.1f", pix[b] ? se[b] / pix[b] : 0.0);
    fprintf(stderr, "\tedpts");
    for (b = 0; b < BD_BINS; b++) fprintf(stderr, "\t%lu", pts[b]);
    fprintf(stderr, "\n");
    erd_image_destroy(r);
}

/* Plain ED reference: the 4 corners plus error diffusion to n on the
 * unmodified density, an unconstrained Delaunay mesh, phi at the vertices. */
static int run_ed(const char *name, double dens, const erd_image *img, const float *mm,
                  uint32_t n, const float *dist, const erdp_edge_params *p, const erd_allocator *a)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), nfd;
    int32_t corners[8];
    int32_t *xy = NULL;
    erdp_sample_params sp;
    erdp_fixed_set fs;
    erdp_point_set ps;
    erd_mesh *mesh = NULL;
    erd_mesh_desc d;
    erd_fit_options fo;
    double psnr, t0 = cpu_ms();
    corners[0] = 0; corners[1] = 0; corners[2] = (int32_t)w - 1; corners[3] = 0;
    corners[4] = 0; corners[5] = (int32_t)h - 1; corners[6] = (int32_t)w - 1; corners[7] = (int32_t)h - 1;
    erdp_ed_params_default(&sp.ed);
    sp.edge_density_scale = 1.0;
    sp.grid_log2 = 0;
    fs.xy = corners;
    fs.n = 4;
    fs.segs = NULL;
    fs.nsegs = 0;
    if (erdp_sample_points(mm, w, h, &sp, &fs, n, a, &ps) != ERD_OK)
        return 1;
    xy = ps.xy;
    nfd = ps.nfixed;
    erd_mesh_desc_init(&d);
    d.width = w;
    d.height = h;
    d.bits = erd_image_bits(img);
    d.npoints = n;
    d.xy = xy;
    if (erd_mesh_create(&d, NULL, &mesh, NULL) != ERD_OK)
        return 1;
    erd_fit_options_init(&fo);
    fo.method = ERD_WEDGES_LINE_SEARCH; /* no multi-wedge vertex: phi(v) everywhere */
    fo.mmsodd = mm;
    if (erd_mesh_fit(mesh, img, &fo) != ERD_OK || erd_mesh_psnr(mesh, img, &psnr) != ERD_OK)
        return 1;
    printf("%s\t%.4f\t%u\t%d\t%.1f\t%.2f\t%u\t%u\t%u\t%s\t%.3f\t%.1f\t%.1f\n", name, dens * 100,
           n, (int)p->side, 0.0, p->sigma, 0u, 0u, 0u, "ed", psnr, 0.0, cpu_ms() - t0);
    if (opt_breakdown)
        breakdown(name, dens, "ed", mesh, img, dist, xy, nfd, n);
    erd_mesh_destroy(mesh);
    erdp_free(a, xy);
    return 0;
}

static int run(const char *path, const erdp_edge_params *base, int have_high, double high8,
               const double *dens, int ndens, const char *methods)
{
    erd_read_options ro;
    erd_image *img = NULL;
    erdp_edge_params p = *base;
    erdp_mmsodd_params mp;
    erd_allocator a;
    float *mm = NULL;
    uint32_t w, h, bits;
    int k;
    const char *name = strrchr(path, '/');
    name = name ? name + 1 : path;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    if (strncmp(path, "synth", 5) == 0)
        img = synth_image((unsigned)atoi(path + 5));
    else if (erd_image_read_file(path, &ro, &img, NULL) != ERD_OK)
        img = NULL;
    if (img == NULL) {
        fprintf(stderr, "edges-mesh: cannot read %s\n", path);
        return 1;
    }
    erdp_allocator_resolve(NULL, &a);
    w = erd_image_width(img);
    h = erd_image_height(img);
    bits = erd_image_bits(img);
    p.bits = bits;
    p.high = (have_high ? high8 / 255.0 : ERDP_EDGE_HIGH_DEFAULT) * (double)((1u << bits) - 1u);
    erdp_mmsodd_params_default(&mp);
    mp.symmetric_ext = opt_sym;
    if (erdp_mmsodd(img, &mp, &a, &mm) != ERD_OK)
        return 1;
    for (k = 0; k < ndens; k++) {
        uint32_t n = (uint32_t)floor(dens[k] * w * h + 0.5), i, nfd;
        erdp_pslg g;
        erdp_edge_stats st;
        erdp_sample_params sp;
        int32_t *fixed, *xy = NULL;
        uint32_t *segs;
        erd_mesh *mesh = NULL;
        erd_error err;
        double t0 = cpu_ms(), t_edges;
        static const struct { const char *key, *label; erd_wedge_method m; } meth[] = {
            {"ls", "erded", ERD_WEDGES_LINE_SEARCH},
            {"face", "paper", ERD_WEDGES_FACE_LS},
            {"joint", "joint", ERD_WEDGES_JOINT_LS},
            {"jfix", "joint_multi", ERD_WEDGES_JOINT_LS}};
        unsigned mi;
        float *dist = NULL, *dens_ed = NULL;
        if (erdp_extract_pslg_ex(img, &p, erdp_pslg_budget(&p, n), &a, &g, &st) != ERD_OK)
            return 1;
        t_edges = cpu_ms() - t0;
        fixed = malloc(sizeof *fixed * (2 * (size_t)g.npoints + 8));
        segs = malloc(sizeof *segs * (2 * (size_t)g.nsegs + 1));
        fixed[0] = 0; fixed[1] = 0;
        fixed[2] = (int32_t)w - 1; fixed[3] = 0;
        fixed[4] = 0; fixed[5] = (int32_t)h - 1;
        fixed[6] = (int32_t)w - 1; fixed[7] = (int32_t)h - 1;
        memcpy(fixed + 8, g.xy, sizeof *fixed * 2 * g.npoints);
        for (i = 0; i < 2 * g.nsegs; i++)
            segs[i] = g.segs[i] + 4;
        erdp_ed_params_default(&sp.ed);
        sp.ed.taken_feedback = opt_feedback;
        sp.ed.gamma = opt_gamma;
        sp.edge_density_scale = 1.0;
        {
            double rad = opt_kappa_radius > BD_RADIUS ? opt_kappa_radius : BD_RADIUS;
            dist = malloc(sizeof *dist * (size_t)w * h);
            dens_ed = malloc(sizeof *dens_ed * (size_t)w * h);
            if (erdp_segment_distance(w, h, g.xy, g.npoints, g.segs, g.nsegs, rad, dist) != ERD_OK ||
                erdp_density_near_segments(mm, dist, (size_t)w * h, opt_kappa_radius, opt_kappa,
                                           dens_ed) != ERD_OK)
                return 1;
        }
        if (strstr(methods, "ed") != NULL && run_ed(name, dens[k], img, mm, n, dist, &p, &a) != 0)
            return 1;
        {
            erdp_fixed_set fs;
            erdp_point_set ps;
            fs.xy = fixed;
            fs.n = g.npoints + 4;
            fs.segs = segs;
            fs.nsegs = g.nsegs;
            sp.grid_log2 = 0;
            if (erdp_sample_points(dens_ed, w, h, &sp, &fs, n, &a, &ps) != ERD_OK) {
                fprintf(stderr, "edges-mesh: sampling failed\n");
                return 1;
            }
            xy = ps.xy;
            nfd = ps.nfixed;
        }
        /* The sampler keeps the fixed points first, deduplicated: rebuild
         * the segment indices against its output. */
        {
            erd_status s;
            /* Map PSLG point j to its index in xy: fixed points are distinct
             * except corners that coincide with PSLG vertices. */
            uint32_t *map = malloc(sizeof *map * (g.npoints + 1));
            for (i = 0; i < g.npoints; i++) {
                uint32_t j;
                map[i] = UINT32_MAX;
                for (j = 0; j < nfd; j++)
                    if (xy[2 * j] == g.xy[2 * i] && xy[2 * j + 1] == g.xy[2 * i + 1]) {
                        map[i] = j;
                        break;
                    }
            }
            for (i = 0; i < 2 * g.nsegs; i++)
                segs[i] = map[g.segs[i]];
            free(map);
            erd_mesh_desc d;
            erd_mesh_desc_init(&d);
            d.width = w;
            d.height = h;
            d.bits = bits;
            d.npoints = n;
            d.xy = xy;
            d.nsegments = g.nsegs;
            d.segments = segs;
            s = erd_mesh_create(&d, NULL, &mesh, &err);
            if (s != ERD_OK) {
                fprintf(stderr, "edges-mesh: %s: mesh: %s (%s)\n", name, erd_status_name(s),
                        err.message);
                return 1;
            }
        }
        for (mi = 0; mi < 4; mi++) {
            erd_fit_options fo;
            double psnr, t1;
            if (strstr(methods, meth[mi].key) == NULL)
                continue;
            erd_fit_options_init(&fo);
            fo.method = meth[mi].m;
            fo.all_free = mi != 3; /* jfix: only the multi-wedge vertices' wedges are free */
            fo.mmsodd = mm;
            t1 = cpu_ms();
            {
                erd_fit_report rep;
                erd_fit_report_init(&rep);
                if (erd_mesh_fit_report(mesh, img, &fo, &rep) != ERD_OK ||
                    erd_mesh_psnr(mesh, img, &psnr) != ERD_OK)
                    return 1;
                if (opt_breakdown && rep.se_unrounded > 0.0) {
                    double pk = (double)((1u << bits) - 1u);
                    fprintf(stderr, "#bd\t%s\t%.3f\t%s\tpsnr_unrounded\t%.3f\n", name, dens[k] * 100,
                            meth[mi].label, 10.0 * log10(pk * pk * (double)w * h / rep.se_unrounded));
                }
            }
            printf("%s\t%.4f\t%u\t%d\t%.1f\t%.2f\t%u\t%u\t%u\t%s\t%.3f\t%.1f\t%.1f\n", name,
                   dens[k] * 100, n, (int)p.side, p.high * 255.0 / ((1u << bits) - 1u),
                   p.sigma, st.points_unbudgeted, g.npoints, g.nsegs, meth[mi].label, psnr,
                   t_edges, cpu_ms() - t1);
            fflush(stdout);
            if (opt_breakdown)
                breakdown(name, dens[k], meth[mi].label, mesh, img, dist, xy, nfd, n);
            if (opt_dump)
                dump_crop(name, meth[mi].label, mesh, img, xy, nfd, n, &g);
        }
        free(dist);
        free(dens_ed);
        erd_mesh_destroy(mesh);
        erdp_free(&a, xy);
        free(fixed);
        free(segs);
        erdp_pslg_free(&g, &a);
    }
    erdp_free(&a, mm);
    erd_image_destroy(img);
    return 0;
}

int main(int argc, char **argv)
{
    erdp_edge_params p;
    double dens[16] = {0.02}, high8 = 0;
    int ndens = 1, i, have_high = 0, rc = 0, any = 0;
    const char *methods = "ls,face,joint";
    erdp_edge_params_default(&p, 8);
    printf("image\tdensity_pct\tn\tside\thigh8\tsigma\tn0_unbudgeted\tn0\tnsegs\tmethod\tpsnr"
           "\tedge_ms\tfit_ms\n");
    for (i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--side") && i + 1 < argc) p.side = (erdp_edge_side)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--high") && i + 1 < argc) { high8 = atof(argv[++i]); have_high = 1; }
        else if (!strcmp(argv[i], "--sigma") && i + 1 < argc) p.sigma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--min-chain") && i + 1 < argc) p.min_chain = (uint32_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--eps") && i + 1 < argc) { p.dp_eps = atof(argv[++i]); if (p.dp_eps_max < p.dp_eps) p.dp_eps_max = p.dp_eps; }
        else if (!strcmp(argv[i], "--budget") && i + 1 < argc) p.budget_fraction = atof(argv[++i]);
        else if (!strcmp(argv[i], "--eps-max") && i + 1 < argc) p.dp_eps_max = atof(argv[++i]);
        else if (!strcmp(argv[i], "--low") && i + 1 < argc) p.low_ratio = atof(argv[++i]);
        else if (!strcmp(argv[i], "--methods") && i + 1 < argc) methods = argv[++i];
        else if (!strcmp(argv[i], "--kappa") && i + 1 < argc) opt_kappa = atof(argv[++i]);
        else if (!strcmp(argv[i], "--kappa-radius") && i + 1 < argc) opt_kappa_radius = atof(argv[++i]);
        else if (!strcmp(argv[i], "--breakdown")) opt_breakdown = 1;
        else if (!strcmp(argv[i], "--feedback")) opt_feedback = 1;
        else if (!strcmp(argv[i], "--sym")) opt_sym = 1;
        else if (!strcmp(argv[i], "--gamma") && i + 1 < argc) opt_gamma = atof(argv[++i]);
        else if (!strcmp(argv[i], "--dump") && i + 1 < argc) opt_dump = argv[++i];
        else if (!strcmp(argv[i], "--scale") && i + 1 < argc) opt_scale = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--crop") && i + 1 < argc)
            sscanf(argv[++i], "%d,%d,%d,%d", &opt_crop[0], &opt_crop[1], &opt_crop[2], &opt_crop[3]);
        else if (!strcmp(argv[i], "--write-synth") && i + 2 < argc) {
            erd_image *im = synth_image((unsigned)atoi(argv[i + 1]));
            rc |= erd_image_write_file(im, argv[i + 2], ERD_FORMAT_PNG, NULL) != ERD_OK;
            erd_image_destroy(im);
            i += 2;
            any = 1;
        }
        else if (!strcmp(argv[i], "--density") && i + 1 < argc) {
            char *s = argv[++i], *end;
            ndens = 0;
            while (*s && ndens < 16) {
                dens[ndens++] = strtod(s, &end) / 100.0;
                s = *end == ',' ? end + 1 : end;
                if (end == s && *s) break;
            }
        } else {
            any = 1;
            rc |= run(argv[i], &p, have_high, high8, dens, ndens, methods);
        }
    }
    if (!any)
        fprintf(stderr, "usage: edges-mesh [options] image.png...\n");
    return any ? rc : 2;
}
