/* erd-bench raster: speed of the ERD model's pixel loops on a synthetic
 * mesh (random points plus random non-crossing polylines as constraints)
 * and a synthetic piecewise-smooth image. Public API only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "bench/raster_ref.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
        "usage: erd-bench raster [--size N] [--vertices N] [--repeat R] [--seed S] [--case NAME]\n"
        "Builds an N x N mesh (default 512) of about --vertices vertices (default 5000:\n"
        "random polylines inserted as constraints, then random points) and times, single-\n"
        "threaded, the median of R runs (default 25) of each operation (only case NAME when\n"
        "given, e.g. for a profiler), the operations taking turns run by run, so that the\n"
        "machine's speed drifts alike for all. TSV columns:\n"
        "  case           render (erd_mesh_render_into, after a fit: the mesh keeps its owned\n"
        "                 runs), render_cold (the same on a fresh clone: a decoder's case),\n"
        "                 render_cold_2t (render_cold with erd_mesh_render_with on 2 threads;\n"
        "                 its seconds are wall-clock, the others thread CPU time),\n"
        "                 render_0.1.0 (liberd 0.1.0's rasteriser, kept in erd-bench as the\n"
        "                 baseline, on the same mesh; checked to give the same image),\n"
        "                 memset (clearing the image: the floor of any renderer),\n"
        "                 squared_error (erd_mesh_squared_error, after a fit), squared_error_cold\n"
        "                 (the same on a fresh clone),\n"
        "                 continuous (erd_mesh_render_continuous, incl. allocation),\n"
        "                 joint_ls / face_ls / line_search (erd_mesh_fit with that method;\n"
        "                 line_search includes the MMSODD map)\n"
        "  pixels         pixels per run\n"
        "  vertices       mesh vertices\n"
        "  seconds        median thread-CPU seconds per run (CLOCK_THREAD_CPUTIME_ID; the\n"
        "                 wall clock on a shared machine also counts other processes)\n"
        "  mpixels_per_s  pixels / seconds / 1e6\n"
        "  vs_0.1.0       render_0.1.0's median time / this case's (render cases; else NA)\n"
        "Mesh statistics (triangles, wedges, constrained edges) go to stderr.\n");
}

/* Thread CPU seconds: on a shared machine the wall clock also counts the
 * time other processes hold the core; the figures are single-threaded CPU
 * time. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int proper_cross(const int32_t *a, const int32_t *b, const int32_t *c, const int32_t *d)
{
#define ORI(p, q, r) (((int64_t)(q)[0] - (p)[0]) * ((int64_t)(r)[1] - (p)[1]) - \
                      ((int64_t)(q)[1] - (p)[1]) * ((int64_t)(r)[0] - (p)[0]))
    int64_t o1 = ORI(a, b, c), o2 = ORI(a, b, d), o3 = ORI(c, d, a), o4 = ORI(c, d, b);
#undef ORI
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

/* Random-walk polylines (steps up to 12 px, no proper crossings, checked
 * against a coarse grid of buckets) then random points, npoints in all. */
static int make_pslg(uint32_t n, uint32_t npoints, uint64_t *rng, int32_t **xy_out,
                     uint32_t *nseg_out, uint32_t **segs_out)
{
    uint32_t npoly = npoints / 6, cap = npoints + 4, np = 0, ns = 0, tries = 0;
    int32_t *xy = malloc(sizeof(int32_t) * 2 * cap);
    uint32_t *segs = malloc(sizeof(uint32_t) * 2 * cap);
    if (xy == NULL || segs == NULL) {
        free(xy);
        free(segs);
        return -1;
    }
    while (np < npoly && tries < 100 * npoints) {
        uint32_t prev = np, steps = 8 + (uint32_t)(bench_rand(rng) % 16), s;
        xy[2 * np] = (int32_t)(bench_rand(rng) % n);
        xy[2 * np + 1] = (int32_t)(bench_rand(rng) % n);
        np++;
        for (s = 0; s < steps && np < npoly; s++, tries++) {
            int32_t p[2];
            uint32_t k;
            int ok = 1;
            p[0] = xy[2 * prev] + (int32_t)(bench_rand(rng) % 25) - 12;
            p[1] = xy[2 * prev + 1] + (int32_t)(bench_rand(rng) % 25) - 12;
            if (p[0] < 0 || p[1] < 0 || p[0] >= (int32_t)n || p[1] >= (int32_t)n ||
                (p[0] == xy[2 * prev] && p[1] == xy[2 * prev + 1]))
                continue;
            for (k = 0; k < ns && ok; k++)
                ok = !proper_cross(xy + 2 * prev, p, xy + 2 * segs[2 * k], xy + 2 * segs[2 * k + 1]);
            if (!ok)
                continue;
            xy[2 * np] = p[0];
            xy[2 * np + 1] = p[1];
            segs[2 * ns] = prev;
            segs[2 * ns + 1] = np;
            ns++;
            prev = np++;
        }
    }
    while (np < npoints) {
        xy[2 * np] = (int32_t)(bench_rand(rng) % n);
        xy[2 * np + 1] = (int32_t)(bench_rand(rng) % n);
        np++;
    }
    *xy_out = xy;
    *nseg_out = ns;
    *segs_out = segs;
    return 0;
}

static erd_image *make_image(uint32_t n, uint64_t *rng)
{
    erd_image *img = NULL;
    uint16_t *d;
    uint32_t x, y;
    if (erd_image_create(n, n, 1, 8, NULL, &img) != ERD_OK)
        return NULL;
    d = erd_image_data(img);
    for (y = 0; y < n; y++)
        for (x = 0; x < n; x++) {
            double v = 110.0 + 60.0 * sin(x * 0.031) * cos(y * 0.023);
            double dx = x - 0.4 * n, dy = y - 0.6 * n;
            if (dx * dx + dy * dy < 0.06 * n * n)
                v += 70.0;
            if (x > y / 2 + n / 3)
                v -= 50.0;
            v += (double)(bench_rand(rng) % 9) - 4.0;
            d[(size_t)y * n + x] = (uint16_t)(v < 0 ? 0 : v > 255 ? 255 : v);
        }
    return img;
}

typedef enum op {
    OP_RENDER, OP_RENDER_COLD, OP_RENDER_COLD_2T, OP_REF, OP_MEMSET, OP_SE, OP_SE_COLD, OP_CONT,
    OP_JOINT, OP_FACE, OP_LINE
} op;
#define NOPS 11

static int run_op(op o, erd_mesh *m, const bench_ref_mesh *ref, const erd_image *img,
                  erd_image *dst, double *secs)
{
    double t0 = cpu_now();
    erd_status st = ERD_OK;
    if (o == OP_REF) {
        bench_ref_render(ref, erd_image_data(dst));
    } else if (o == OP_MEMSET) {
        memset(erd_image_data(dst), 0,
               sizeof(uint16_t) * erd_image_width(dst) * erd_image_height(dst));
    } else if (o == OP_RENDER) {
        st = erd_mesh_render_into(m, dst);
    } else if (o == OP_RENDER_COLD || o == OP_SE_COLD) {
        /* a decoder's case: a fresh mesh without the fits' span cache (the
         * clone's own time is excluded) */
        erd_mesh *c = NULL;
        st = erd_mesh_clone(m, &c);
        if (st == ERD_OK) {
            uint64_t se;
            t0 = cpu_now();
            st = o == OP_SE_COLD ? erd_mesh_squared_error(c, img, &se) : erd_mesh_render_into(c, dst);
            *secs = cpu_now() - t0;
            erd_mesh_destroy(c);
            if (st == ERD_OK)
                return 0;
        }
    } else if (o == OP_RENDER_COLD_2T) {
        erd_mesh *c = NULL;
        st = erd_mesh_clone(m, &c);
        if (st == ERD_OK) {
            erd_render_options ro;
            double w0;
            erd_render_options_init(&ro);
            ro.threads = 2;
            w0 = wall_now();
            st = erd_mesh_render_with(c, dst, &ro);
            *secs = wall_now() - w0;
            erd_mesh_destroy(c);
            if (st == ERD_OK)
                return 0;
        }
    } else if (o == OP_SE) {
        uint64_t se;
        st = erd_mesh_squared_error(m, img, &se);
    } else if (o == OP_CONT) {
        erd_image *c = NULL;
        st = erd_mesh_render_continuous(m, NULL, &c);
        erd_image_destroy(c);
    } else {
        erd_fit_options fo;
        erd_fit_options_init(&fo);
        fo.method = o == OP_JOINT ? ERD_WEDGES_JOINT_LS
                    : o == OP_FACE ? ERD_WEDGES_FACE_LS : ERD_WEDGES_LINE_SEARCH;
        st = erd_mesh_fit(m, img, &fo);
    }
    *secs = cpu_now() - t0;
    if (st != ERD_OK) {
        cli_status_error("raster", st, NULL);
        return -1;
    }
    return 0;
}

int bench_raster(int argc, char **argv)
{
    static const char *names[NOPS] = {"render", "render_cold", "render_cold_2t", "render_0.1.0",
                                       "memset",
                                       "squared_error", "squared_error_cold", "continuous",
                                       "joint_ls", "face_ls", "line_search"};
    unsigned long size = 512, nv = 5000, repeat = 25, seed = 1;
    const char *only = NULL;
    uint64_t rng;
    int32_t *xy = NULL;
    uint32_t *segs = NULL, nseg = 0, pts;
    erd_mesh *m = NULL;
    erd_mesh_desc d;
    erd_image *img = NULL, *dst = NULL;
    erd_error err;
    erd_status st;
    double *t = NULL, med[NOPS];
    bench_ref_mesh ref;
    int i, rc = 1, ran[NOPS];

    for (i = 1; i < argc; i += 2) {
        const char *a = argv[i];
        unsigned long *target = NULL, lo = 1, hi = 1;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(a, "--case") == 0 && i + 1 < argc) {
            for (only = NULL, hi = 0; hi < NOPS && only == NULL; hi++)
                if (strcmp(argv[i + 1], names[hi]) == 0)
                    only = names[hi];
            if (only == NULL) {
                cli_error(argv[i + 1], "unknown case (see erd-bench raster --help)");
                return 2;
            }
            continue;
        }
        if (strcmp(a, "--size") == 0) {
            target = &size;
            lo = 16;
            hi = 8192;
        } else if (strcmp(a, "--vertices") == 0) {
            target = &nv;
            lo = 4;
            hi = 10000000;
        } else if (strcmp(a, "--repeat") == 0) {
            target = &repeat;
            hi = 10000;
        } else if (strcmp(a, "--seed") == 0) {
            target = &seed;
            lo = 0;
            hi = (unsigned long)-1;
        }
        if (target == NULL || i + 1 >= argc || cli_parse_uint(argv[i + 1], lo, hi, target) != 0) {
            cli_error(a, "bad option or value (see erd-bench raster --help)");
            return 2;
        }
    }
    rng = seed;
    pts = (uint32_t)(nv > 4 ? nv - 4 : 0); /* the four corners come for free */
    if (make_pslg((uint32_t)size, pts, &rng, &xy, &nseg, &segs) != 0 ||
        (img = make_image((uint32_t)size, &rng)) == NULL) {
        cli_error("raster", "out of memory");
        goto done;
    }
    erd_mesh_desc_init(&d);
    d.width = d.height = (uint32_t)size;
    d.npoints = pts;
    d.xy = xy;
    d.nsegments = nseg;
    d.segments = segs;
    st = erd_mesh_create(&d, NULL, &m, &err);
    if (st != ERD_OK) {
        rc = cli_status_error("erd_mesh_create", st, &err);
        goto done;
    }
    fprintf(stderr, "erd-bench raster: %lux%lu, %u vertices, %u triangles, %u constrained edges, "
                    "%u wedges, %u multi-wedge vertices\n",
            size, size, erd_mesh_vertex_count(m), erd_mesh_triangle_count(m),
            erd_mesh_constrained_edge_count(m), erd_mesh_wedge_count(m),
            erd_mesh_multi_wedge_vertex_count(m));
    if (erd_image_create((uint32_t)size, (uint32_t)size, 1, 8, NULL, &dst) != ERD_OK ||
        (t = malloc(sizeof(double) * repeat)) == NULL) {
        cli_error("raster", "out of memory");
        goto done;
    }
    /* realistic values for the render timings */
    if (erd_mesh_fit(m, img, NULL) != ERD_OK) {
        cli_error("raster", "erd_mesh_fit failed");
        goto done;
    }
    if (bench_ref_load(m, &ref) != 0) {
        cli_error("raster", "out of memory");
        goto done;
    }
    {
        /* the baseline must give the library's image */
        erd_image *a = NULL;
        int same;
        if (erd_mesh_render(m, &a) != ERD_OK) {
            cli_error("raster", "erd_mesh_render failed");
            bench_ref_free(&ref);
            goto done;
        }
        bench_ref_render(&ref, erd_image_data(dst));
        same = memcmp(erd_image_data(a), erd_image_data(dst),
                      sizeof(uint16_t) * (size_t)size * size) == 0;
        erd_image_destroy(a);
        if (!same) {
            cli_error("raster", "the library's image differs from liberd 0.1.0's");
            bench_ref_free(&ref);
            goto done;
        }
        fprintf(stderr, "erd-bench raster: render and render_0.1.0 give the same image\n");
    }
    /* repeat rounds of every case in turn; times[i * repeat + r] */
    free(t);
    t = malloc(sizeof(double) * repeat * NOPS);
    if (t == NULL) {
        cli_error("raster", "out of memory");
        bench_ref_free(&ref);
        goto done;
    }
    for (i = 0; i < NOPS; i++)
        ran[i] = only == NULL || strcmp(only, names[i]) == 0;
    {
        unsigned long r;
        for (r = 0; r < repeat; r++)
            for (i = 0; i < NOPS; i++)
                if (ran[i] && run_op((op)i, m, &ref, img, dst, &t[(size_t)i * repeat + r]) != 0) {
                    bench_ref_free(&ref);
                    goto done;
                }
    }
    bench_ref_free(&ref);
    printf("case\tpixels\tvertices\tseconds\tmpixels_per_s\tvs_0.1.0\n");
    for (i = 0; i < NOPS; i++)
        if (ran[i]) {
            qsort(t + (size_t)i * repeat, repeat, sizeof *t, cmp_double);
            med[i] = t[(size_t)i * repeat + repeat / 2];
        }
    for (i = 0; i < NOPS; i++) {
        double px = (double)size * (double)size;
        char vs[32];
        if (!ran[i])
            continue;
        if (ran[OP_REF] &&
            (i == OP_RENDER || i == OP_RENDER_COLD || i == OP_RENDER_COLD_2T || i == OP_REF))
            snprintf(vs, sizeof vs, "%.2f", med[OP_REF] / med[i]);
        else
            snprintf(vs, sizeof vs, "NA");
        printf("%s\t%.0f\t%u\t%.6f\t%.1f\t%s\n", names[i], px, erd_mesh_vertex_count(m), med[i],
               px / med[i] / 1e6, vs);
        fflush(stdout);
    }
    rc = 0;
done:
    free(t);
    free(xy);
    free(segs);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
    erd_image_destroy(dst);
    return rc;
}
