/*
 * erd-bench table2: the seed paper's Table II, re-measured.
 *
 * For every Table II image found in the image folder (lena, peppers, bull;
 * cthead12 and wheel256 as stand-ins for ct and wheel) at the paper's
 * densities, generate a mesh with every method and print one TSV row per
 * (image, density, method): the PSNR, the paper's figure where it is
 * comparable (its ERDED column for erded, its Proposed column for paper and
 * joint), the difference and the generation time (decoded image to finished
 * mesh, single-threaded; the minimum over --repeat runs).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "bench/bench.h"
#include "cli.h"
#include "erd.h"


typedef struct table_case {
    const char *image;    /* file stem in the image folder */
    const char *paper;    /* the paper's name when this is a stand-in, else NULL */
    double density_pct;
    double proposed, erded; /* Table II, dB */
} table_case;

/* docs/algorithms.md 12.1 (Table II of Mostafavian & Adams). */
static const table_case cases[] = {
    {"peppers", NULL, 0.5, 22.49, 22.14}, {"peppers", NULL, 1, 26.47, 25.97},
    {"peppers", NULL, 2, 29.26, 29.00},   {"peppers", NULL, 3, 30.37, 30.17},
    {"lena", NULL, 0.5, 20.81, 20.55},    {"lena", NULL, 1, 26.14, 25.81},
    {"lena", NULL, 2, 29.38, 29.28},      {"lena", NULL, 3, 31.30, 31.31},
    {"cthead12", "ct", 0.125, 18.72, 15.63}, {"cthead12", "ct", 0.25, 27.42, 25.97},
    {"cthead12", "ct", 0.5, 31.62, 30.06},   {"cthead12", "ct", 1, 36.62, 36.51},
    {"bull", NULL, 0.125, 25.22, 24.68},  {"bull", NULL, 0.25, 29.47, 28.86},
    {"bull", NULL, 0.5, 35.35, 35.15},    {"bull", NULL, 1, 39.21, 39.02},
    {"wheel256", "wheel", 0.0625, 35.75, 30.69}, {"wheel256", "wheel", 0.125, 36.54, 34.55},
    {"wheel256", "wheel", 0.25, 37.24, 35.56},   {"wheel256", "wheel", 0.5, 37.38, 37.86},
};

/* Tuning images (outside the test set) at the photo densities of Table II. */
static const char *const tuning_images[] = {"camera", "boat", "barbara", "man", "mandrill"};
static const double tuning_densities[] = {0.5, 1, 2, 3};

/* joint-ed: joint least squares on the error-diffusion points of the
 * paper's pipeline (point_selection 1), the default of joint before greedy
 * insertion, side by side with joint's own (point_selection 0). */
static const struct {
    const char *name;
    erd_generate_method method;
    int point_selection; /* 0: the method's own (or --set point_selection) */
} methods[] = {
    {"erded", ERD_METHOD_ERDED, 0},
    {"paper", ERD_METHOD_PAPER, 0},
    {"joint-ed", ERD_METHOD_JOINT, 1},
    {"joint", ERD_METHOD_JOINT, 0},
    {"ed", ERD_METHOD_ED, 0},
};

#define NCASES (sizeof cases / sizeof cases[0])
#define NMETHODS (sizeof methods / sizeof methods[0])

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: erd-bench table2 [--images DIR] [--image NAME]... [--method M]...\n"
            "                        [--repeat R]\n"
            "Re-measures Table II of Mostafavian & Adams on the images in DIR\n"
            "(default %s).\n"
            "  --image NAME  only this image (lena, peppers, bull, cthead12, wheel256)\n"
            "  --method M    only this method (erded, paper, joint-ed, joint, ed)\n"
            "  --repeat R    time R runs and report the fastest (default 1)\n"
            "  --set K=V     set a tuning option of the generator, e.g. edge_high=0.06\n"
            "                (erd-encode --list-options lists them); repeatable\n"
            "  --tuning      run the tuning images instead (camera, boat, barbara, man,\n"
            "                mandrill at 0.5, 1, 2, 3 %%; no paper figures)\n"
            "  --tune-image S  tuning mode on DIR/S.png instead (repeatable, up to 8)\n"
            "  --summary     after the table, print to stderr the comparison with the\n"
            "                paper (erded and paper within 0.5 dB of it, joint at least\n"
            "                1 dB above Proposed, ed on lena at 2 %%) and each method's\n"
            "                mean over the Table II cases run\n"
            "Columns (TSV, one header row):\n"
            "  image        file stem (stand-ins say so in `note`)\n"
            "  density_pct  sampling density, percent of the pixels\n"
            "  n            mesh vertices\n"
            "  method       erded | paper | joint-ed | joint | ed (joint-ed: joint's\n"
            "               values on the error-diffusion points, point_selection 1)\n"
            "  psnr         dB (peak 2^bits - 1)\n"
            "  paper_psnr   Table II: ERDED column for erded, Proposed for paper and\n"
            "               joint; empty for stand-ins and ed\n"
            "  delta_db     psnr - paper_psnr (empty when paper_psnr is)\n"
            "  seconds      erd_generate() wall time, decoded image to finished mesh\n"
            "  cpu_seconds  the same call's process CPU time (clock()), less disturbed\n"
            "               by other load on a shared machine\n"
            "  n0           corners plus polyline vertices\n"
            "  segments     constrained segments given to the triangulation\n"
            "  border       the most vertices on one border row or column, over its\n"
            "               cap max(8, 3 N / H) (rows) or max(8, 3 N / W) (columns):\n"
            "               at most 1 unless the image has an edge along that line\n"
            "  note         \"stand-in for <paper image>\" or empty\n",
            ERD_SHARED_IMAGES_DEFAULT);
}

/* What --summary reports, gathered over the comparable rows. */
typedef struct summary {
    unsigned cases[NMETHODS], close[NMETHODS]; /* rows with a paper figure; |delta| <= 0.5 */
    unsigned joint_ahead, joint_below;         /* joint: delta >= 1; delta < 0 */
    double joint_min;                          /* smallest joint delta */
    const table_case *joint_min_case;
    double ed_lena2;                           /* NAN when not run */
    double psnr_sum[NMETHODS];                 /* over the Table II images */
    unsigned psnr_cnt[NMETHODS];
    double border_max;                         /* largest border column */
    unsigned rows;
} summary;

static void summary_add(summary *s, size_t m, const table_case *tc, double psnr, double paper)
{
    double d = psnr - paper;
    if (tc->paper == NULL) {
        s->psnr_sum[m] += psnr;
        s->psnr_cnt[m]++;
    }
    if (methods[m].method == ERD_METHOD_ED && tc->paper == NULL &&
        strcmp(tc->image, "lena") == 0 && tc->density_pct == 2.0)
        s->ed_lena2 = psnr;
    if (isnan(paper))
        return;
    s->cases[m]++;
    s->close[m] += fabs(d) <= 0.5;
    if (methods[m].method == ERD_METHOD_JOINT) {
        s->joint_ahead += d >= 1.0;
        s->joint_below += d < 0.0;
        if (s->joint_min_case == NULL || d < s->joint_min) {
            s->joint_min = d;
            s->joint_min_case = tc;
        }
    }
}

static void summary_print(const summary *s)
{
    size_t m;
    unsigned any = 0;
    for (m = 0; m < NMETHODS; m++)
        any += s->cases[m];
    if (any == 0 && isnan(s->ed_lena2)) {
        fprintf(stderr, "# summary: no case with a paper figure ran\n");
        return;
    }
    for (m = 0; m < NMETHODS; m++)
        if (s->cases[m] > 0 && methods[m].method != ERD_METHOD_JOINT)
            fprintf(stderr,
                    "# %s within 0.5 dB of the paper: %u of %u (an earlier target, 10 of 12; "
                    "withdrawn: the paper's pipeline differs in unpublished ways)\n",
                    methods[m].name, s->close[m], s->cases[m]);
    for (m = 0; m < NMETHODS; m++)
        if (s->cases[m] > 0 && methods[m].method == ERD_METHOD_JOINT)
            fprintf(stderr,
                    "# joint at least 1 dB above Proposed: %u of %u, below it: %u (target: 11 "
                    "of 12, none below); smallest margin %+.2f dB (%s %g %%)\n",
                    s->joint_ahead, s->cases[m], s->joint_below, s->joint_min,
                    s->joint_min_case->image, s->joint_min_case->density_pct);
    if (!isnan(s->ed_lena2))
        fprintf(stderr,
                "# ed on lena at 2 %%: %.2f dB (the reference 26.45 +- 0.3 was with the "
                "zero-extension MMSODD)\n",
                s->ed_lena2);
    for (m = 0; m < NMETHODS; m++)
        if (s->psnr_cnt[m] > 0)
            fprintf(stderr, "# %s: mean %.3f dB over %u Table II cases\n", methods[m].name,
                    s->psnr_sum[m] / s->psnr_cnt[m], s->psnr_cnt[m]);
    fprintf(stderr, "# border: the fullest border line holds %.2f of its cap (over %u meshes)\n",
            s->border_max, s->rows);
}

/* The most vertices on one border line of `mesh` relative to that line's
 * cap, max(8, 3 N / H) for rows and max(8, 3 N / W) for columns. */
static double border_load(const erd_mesh *mesh)
{
    uint32_t w = erd_mesh_width(mesh), h = erd_mesh_height(mesh);
    uint32_t n = erd_mesh_vertex_count(mesh), c[4] = {0, 0, 0, 0}, v;
    double worst = 0.0;
    int l;
    for (v = 0; v < n; v++) {
        int32_t x, y;
        if (erd_mesh_vertex(mesh, v, &x, &y) != ERD_OK)
            continue;
        c[0] += y == 0;
        c[1] += (uint32_t)y == h - 1;
        c[2] += x == 0;
        c[3] += (uint32_t)x == w - 1;
    }
    for (l = 0; l < 4; l++) {
        double cap = 3.0 * n / (double)(l < 2 ? h : w);
        double load = (double)c[l] / (cap < 8.0 ? 8.0 : cap);
        worst = load > worst ? load : worst;
    }
    return worst;
}

static int listed(const char *name, char **list, int n)
{
    int i;
    if (n == 0)
        return 1;
    for (i = 0; i < n; i++)
        if (strcmp(list[i], name) == 0)
            return 1;
    return 0;
}

int bench_table2(int argc, char **argv)
{
    const char *dir = ERD_SHARED_IMAGES_DEFAULT;
    char *only_images[16], *only_methods[8];
    int nimg = 0, nmeth = 0, i, found = 0;
    unsigned long repeat = 1;
    size_t c, m;
    erd_image *img = NULL;
    const char *loaded = NULL, *failed = NULL;
    erd_generate_options base;
    int tuning = 0, ntune = 0;
    const char *tune_names[8];
    table_case tune_cases[8 * sizeof tuning_densities / sizeof tuning_densities[0]];
    const table_case *list = cases;
    size_t ncases = NCASES;
    int want_summary = 0;
    summary sum;

    memset(&sum, 0, sizeof sum);
    sum.ed_lena2 = NAN;

    erd_generate_options_init(&base);

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--images") == 0 && i + 1 < argc) {
            dir = argv[++i];
        } else if (strcmp(argv[i], "--image") == 0 && i + 1 < argc && nimg < 16) {
            only_images[nimg++] = argv[++i];
        } else if (strcmp(argv[i], "--method") == 0 && i + 1 < argc && nmeth < 8) {
            only_methods[nmeth++] = argv[++i];
        } else if (strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
            if (cli_parse_uint(argv[++i], 1, 1000, &repeat) != 0) {
                cli_error(argv[i], "--repeat needs an integer in 1..1000");
                return 2;
            }
        } else if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (cli_set_generate_option(&base, argv[++i]) != 0)
                return 2;
        } else if (strcmp(argv[i], "--summary") == 0) {
            want_summary = 1;
        } else if (strcmp(argv[i], "--tuning") == 0) {
            tuning = 1;
        } else if (strcmp(argv[i], "--tune-image") == 0 && i + 1 < argc && ntune < 8) {
            tuning = 1;
            tune_names[ntune++] = argv[++i];
        } else {
            cli_error(argv[i], "unknown argument (try --help)");
            return 2;
        }
    }

    if (tuning) {
        size_t a, b, k = 0, na = sizeof tuning_images / sizeof tuning_images[0];
        if (ntune > 0)
            na = (size_t)ntune;
        for (a = 0; a < na; a++)
            for (b = 0; b < sizeof tuning_densities / sizeof tuning_densities[0]; b++) {
                tune_cases[k].image = ntune > 0 ? tune_names[a] : tuning_images[a];
                tune_cases[k].paper = "";
                tune_cases[k].density_pct = tuning_densities[b];
                tune_cases[k].proposed = tune_cases[k].erded = NAN;
                k++;
            }
        list = tune_cases;
        ncases = k;
    }
    {
        /* One line when the folder itself is missing, not one per image. */
        struct stat st;
        if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
            cli_error(dir, stat(dir, &st) != 0 ? strerror(errno) : strerror(ENOTDIR));
            return 1;
        }
    }
    printf("image\tdensity_pct\tn\tmethod\tpsnr\tpaper_psnr\tdelta_db\tseconds\tcpu_seconds\tn0"
           "\tsegments\tborder"
           "\tnote\n");
    for (c = 0; c < ncases; c++) {
        const table_case *tc = &list[c];
        if (!listed(tc->image, only_images, nimg))
            continue;
        if (failed != NULL && strcmp(failed, tc->image) == 0)
            continue; /* reported once */
        if (loaded == NULL || strcmp(loaded, tc->image) != 0) {
            char path[4096];
            erd_error err;
            erd_status st;
            erd_image_destroy(img);
            img = NULL;
            loaded = NULL;
            snprintf(path, sizeof path, "%s/%s.png", dir, tc->image);
            st = erd_image_read_file(path, NULL, &img, &err);
            if (st != ERD_OK) {
                cli_status_error(path, st, &err);
                failed = tc->image;
                continue;
            }
            loaded = tc->image;
        }
        found++;
        for (m = 0; m < NMETHODS; m++) {
            erd_generate_options o;
            erd_generate_report rep;
            erd_mesh *mesh = NULL;
            erd_error err;
            erd_status st = ERD_OK;
            double best = INFINITY, best_cpu = INFINITY, psnr = 0.0, paper;
            unsigned long r;
            if (!listed(methods[m].name, only_methods, nmeth))
                continue;
            o = base;
            erd_generate_report_init(&rep);
            o.density = tc->density_pct / 100.0;
            o.method = methods[m].method;
            if (methods[m].point_selection != 0 &&
                erd_generate_options_set_number(&o, "point_selection",
                                                (double)methods[m].point_selection,
                                                &err) != ERD_OK)
                return cli_status_error(tc->image, ERD_E_INVALID_ARG, &err);
            for (r = 0; r < repeat && st == ERD_OK; r++) {
                double t0, t1;
                clock_t c0, c1;
                erd_mesh_destroy(mesh);
                mesh = NULL;
                c0 = clock();
                t0 = now_seconds();
                st = erd_generate_with_report(img, &o, &mesh, &rep, &err);
                t1 = now_seconds();
                c1 = clock();
                if (t1 - t0 < best)
                    best = t1 - t0;
                if ((double)(c1 - c0) / CLOCKS_PER_SEC < best_cpu)
                    best_cpu = (double)(c1 - c0) / CLOCKS_PER_SEC;
            }
            if (st == ERD_OK)
                st = erd_mesh_psnr(mesh, img, &psnr);
            if (st != ERD_OK) {
                cli_status_error(tc->image, st, &err);
                erd_mesh_destroy(mesh);
                continue;
            }
            paper = tc->paper != NULL || methods[m].method == ERD_METHOD_ED ||
                            methods[m].point_selection != 0
                        ? NAN
                        : methods[m].method == ERD_METHOD_ERDED ? tc->erded : tc->proposed;
            summary_add(&sum, m, tc, psnr, paper);
            printf("%s\t%g\t%u\t%s\t%.2f\t", tc->image, tc->density_pct,
                   erd_mesh_vertex_count(mesh), methods[m].name, psnr);
            if (isnan(paper))
                printf("\t\t");
            else
                printf("%.2f\t%+.2f\t", paper, psnr - paper);
            {
                double load = border_load(mesh);
                sum.border_max = load > sum.border_max ? load : sum.border_max;
                sum.rows++;
                printf("%.4f\t%.4f\t%u\t%u\t%.2f\t", best, best_cpu, rep.initial_points,
                       rep.segments, load);
            }
            if (tc->paper != NULL && tc->paper[0] != '\0')
                printf("stand-in for %s", tc->paper);
            printf("\n");
            fflush(stdout);
            erd_mesh_destroy(mesh);
        }
    }
    erd_image_destroy(img);
    if (want_summary)
        summary_print(&sum);
    if (found == 0) {
        cli_error(dir, "no Table II image found");
        return 1;
    }
    return 0;
}
