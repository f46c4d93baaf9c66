/* erd-encode IN -o OUT.erd, or IN... -O DIR: generate the ERD mesh of each
 * image and write it as an .erd file. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "cli_io.h"
#include "util/threads.h"

enum {
    O_OUTPUT,
    O_OUTDIR,
    O_POINTS,
    O_DENSITY,
    O_SIZE,
    O_PSNR,
    O_EFFORT,
    O_METHOD,
    O_STEP,
    O_SET,
    O_LIST,
    O_GREY,
    O_VERBOSE,
    O_THREADS,
    O_MAXPX,
    O_MAXB
};

static const cli_opt options[] = {
    {"output", 'o', "FILE", O_OUTPUT, "the .erd file to write (\"-\": stdout); one input only"},
    {"output-dir", 'O', "DIR", O_OUTDIR,
     "write each input's file into DIR, named after the input with the\n"
     "extension .erd (several inputs: each failure is reported and the\n"
     "others are still encoded)"},
    {"points", 'n', "N", O_POINTS, "mesh size in vertices, corners included (4 .. every pixel)"},
    {"density", 'd', "PERCENT", O_DENSITY,
     "sampling density in percent of the pixels, in (0, 100] (default 2)"},
    {"size", 's', "BYTES", O_SIZE,
     "rate control: the largest file, in bytes (suffixes k = 1000, Ki =\n"
     "1024, M, Mi: \"4k\", \"16KiB\"); the file is never larger and lands\n"
     "within 3 % below it whenever the search finds such a file (the\n"
     "mesh size and value step are searched)"},
    {"psnr", 0, "DB", O_PSNR,
     "rate control: the smallest file found whose PSNR reaches DB"},
    {"effort", 0, "0|1", O_EFFORT,
     "with --size: 0 (default) searches the mesh size and value step; 1\n"
     "also tries the neighbours in the value step, the density grid and\n"
     "the polyline share and keeps the best PSNR (0.1-1 dB on some images,\n"
     "2-3 times the time)"},
    {"method", 0, "M", O_METHOD,
     "wedge values: joint (default: joint least squares), paper\n"
     "(Mostafavian & Adams), erded (Tu & Adams)"},
    {"step", 0, "S|auto", O_STEP,
     "wedge-value grid step 1..2^bits; the values are fitted on the grid\n"
     "(1: every integer); auto (default): the step that gives the most\n"
     "quality per byte, from the mesh's own error (sqrt(2.4 MSE);\n"
     "0.2-0.4 dB below exact values, for 25-45 % fewer bytes)"},
    {"set", 0, "NAME=VALUE", O_SET,
     "set a tuning option of the generator, e.g. edge_high=0.06 or\n"
     "ed_refine_passes=0; repeatable (see --list-options)"},
    {"list-options", 0, NULL, O_LIST, "list the tuning options with their defaults and ranges"},
    {"grey", 0, NULL, O_GREY,
     "encode the BT.709 luma of colour input as a grey file (alpha is\n"
     "dropped); without it colour and alpha are encoded as they are"},
    {"threads", 'j', "N", O_THREADS,
     "threads (0, the default: every core): for several inputs with -O,\n"
     "images encoded N at a time; else the parts of the generator that\n"
     "run in parallel (files are the same for every count)"},
    {"verbose", 'v', NULL, O_VERBOSE,
     "print points, wedges, bytes, bits per vertex, bpp, PSNR and time on\n"
     "stderr"},
    CLI_LIMIT_OPTIONS(O_MAXPX, O_MAXB),
    {NULL, 0, NULL, 0, NULL},
};

static const cli_spec spec = {
    "encode images as ERD triangle-mesh models (.erd files)",
    "erd-encode [options] IN -o OUT.erd [-n N | -d % | -s BYTES | --psnr DB]\n"
    "erd-encode [options] IN... -O DIR",
    "Generate the ERD triangle-mesh model of each image (PNG, TIFF, PGM, PPM or PAM;\n"
    "grey, grey+alpha, RGB or RGBA; found by content; \"-\" reads stdin) and write\n"
    "it as an .erd file. The mesh is a constrained Delaunay triangulation of lattice\n"
    "points whose constrained edges follow the image's edges, with one value per\n"
    "wedge and channel (colour as Y, Co, Cg on the same triangulation); its size is\n"
    "set by -n or -d, or by rate control: --size (a file size) or --psnr (a quality,\n"
    "for colour the RGB PSNR: the mean of the channels' MSE).\n"
    "\n"
    "Outputs are written to a temporary file in the target's directory and renamed\n"
    "only on success, so an error, a signal or a full disk never leaves a partial\n"
    "file. An output that is the same file as its input is refused before anything\n"
    "is read.",
    options,
    "Options take their value as \"-d 2\", \"-d2\", \"--density 2\" or\n"
    "\"--density=2\"; long names may be shortened to a unique prefix.",
};

typedef struct args {
    const char **inputs;
    int ninputs;
    const char *out, *outdir;
    unsigned long points;
    double density; /* percent, -1: not given */
    uint64_t size_target;
    double psnr_target;
    unsigned long effort;
    const char *step_text;
    erd_generate_options go;
    uint32_t flags;
    cli_limits lim;
    int verbose, list;
} args;

static int on_option(void *ud, int id, const char *opt, const char *val, const char *val2)
{
    args *a = ud;
    (void)val2;
    switch (id) {
    case CLI_OPERAND:
        a->inputs[a->ninputs++] = val;
        return 0;
    case O_OUTPUT:
        a->out = val;
        return 0;
    case O_OUTDIR:
        a->outdir = val;
        return 0;
    case O_POINTS:
        if (cli_parse_uint(val, 1, 0xFFFFFFFFul, &a->points) != 0) {
            return cli_usage_error(opt, val, "needs a positive integer");
        }
        return 0;
    case O_DENSITY: {
        char tmp[64];
        size_t n = strlen(val);
        if (n > 0 && n < sizeof tmp) {
            memcpy(tmp, val, n + 1);
            if (tmp[n - 1] == '%')
                tmp[n - 1] = '\0';
        }
        if (n == 0 || n >= sizeof tmp || cli_parse_double(tmp, &a->density) != 0 ||
            !(a->density > 0) || a->density > 100) {
            return cli_usage_error(opt, val, "needs a percentage in (0, 100]");
        }
        return 0;
    }
    case O_SIZE:
        if (cli_parse_bytes(val, &a->size_target) != 0)
            return cli_usage_error(opt, val, "needs a positive number of bytes");
        return 0;
    case O_PSNR:
        if (cli_parse_double(val, &a->psnr_target) != 0 || !(a->psnr_target > 0))
            return cli_usage_error(opt, val, "needs a positive number of dB");
        return 0;
    case O_EFFORT:
        if (cli_parse_uint(val, 0, 1, &a->effort) != 0)
            return cli_usage_error(opt, val, "needs 0 or 1");
        return 0;
    case O_METHOD:
        if (strcmp(val, "joint") == 0)
            a->go.method = ERD_METHOD_JOINT;
        else if (strcmp(val, "paper") == 0)
            a->go.method = ERD_METHOD_PAPER;
        else if (strcmp(val, "erded") == 0)
            a->go.method = ERD_METHOD_ERDED;
        else {
            return cli_usage_error(opt, val, "unknown method (joint, paper or erded)");
        }
        return 0;
    case O_STEP: {
        unsigned long step;
        if (strcmp(val, "auto") == 0) {
            a->go.value_step = 0;
        } else if (cli_parse_uint(val, 1, 65536, &step) != 0) {
            return cli_usage_error(opt, val, "needs auto or an integer in 1..65536");
        } else {
            a->go.value_step = (uint32_t)step; /* checked against 2^bits per image */
        }
        a->step_text = val;
        return 0;
    }
    case O_SET:
        return cli_set_generate_option(&a->go, val);
    case O_LIST:
        a->list = 1;
        return 0;
    case O_GREY:
        a->flags |= ERD_READ_TO_GREY;
        return 0;
    case O_VERBOSE:
        a->verbose = 1;
        return 0;
    case O_THREADS: {
        unsigned long t;
        if (cli_parse_uint(val, 0, 64, &t) != 0)
            return cli_usage_error(opt, val, "needs 0 (every core) or 1..64");
        return erd_generate_options_set_number(&a->go, "threads", (double)t, NULL) == ERD_OK
                   ? 0
                   : cli_usage_error(opt, val, "not accepted by the generator");
    }
    case O_MAXPX:
        return cli_parse_limit(&a->lim, 0, opt, val);
    case O_MAXB:
        return cli_parse_limit(&a->lim, 1, opt, val);
    default:
        return 2;
    }
}

/* The options that depend on the image, checked once it is read: usage
 * errors (exit 2), named after the option. */
static int check_for_image(const args *a, const char *in, const erd_image *img)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), bits = erd_image_bits(img);
    uint64_t pixels = (uint64_t)w * h;
    unsigned long corners = w > 1 && h > 1 ? 4 : w * h > 1 ? 2 : 1;
    char what[64];
    if (a->points != 0 && (a->points < corners || a->points > pixels)) {
        snprintf(what, sizeof what, "-n %lu", a->points);
        cli_errorf(what, "%s is %ux%u: needs %lu .. %llu points (its corners .. every pixel)",
                   in, (unsigned)w, (unsigned)h, corners, (unsigned long long)pixels);
        return 2;
    }
    if (a->go.value_step > (1u << bits)) {
        snprintf(what, sizeof what, "--step %s", a->step_text);
        cli_errorf(what, "%s is %u-bit: the step must be at most 2^%u = %u", in, (unsigned)bits,
                   (unsigned)bits, 1u << bits);
        return 2;
    }
    return 0;
}

/* One input's file, made in memory: what emit() writes and reports. */
typedef struct encoded {
    erd_buffer buf;
    erd_rate_report rep;
    uint32_t channels, points, wedges, cons;
    double pixels, seconds;
    int rc; /* 0, or the exit status of an error already printed */
} encoded;

/* CPU seconds of the calling thread (several encode at once in a batch). */
static double thread_seconds(void)
{
#if defined(CLOCK_THREAD_CPUTIME_ID)
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0)
        return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
    return (double)clock() / CLOCKS_PER_SEC;
}

/* Read, generate and encode `in` into e (errors are printed here, one line
 * each, naming the input). Safe to run for several inputs at once: the
 * library keeps no shared state and nothing here writes a file. */
static void encode_mem(const args *a, const erd_generate_options *use, const char *in,
                       encoded *e)
{
    erd_generate_options go = *use;
    erd_rate_options rate;
    erd_read_options ro;
    erd_image *img = NULL;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_status st;
    uint8_t *data = NULL;
    size_t size = 0;
    double t0;

    erd_buffer_init(&e->buf, NULL);
    erd_rate_report_init(&e->rep);
    e->rc = 1;
    cli_read_options(&a->lim, a->flags, &ro);
    if (cli_read_all(in, ro.max_bytes, &data, &size) != 0)
        return;
    err.message[0] = '\0';
    st = erd_image_read_memory(data, size, &ro, &img, &err);
    free(data);
    if (st != ERD_OK) {
        e->rc = cli_status_error(in, st, &err);
        return;
    }
    if ((e->rc = check_for_image(a, in, img)) != 0) {
        erd_image_destroy(img);
        return;
    }
    if (a->points > 0)
        go.points = (uint32_t)a->points;
    else if (a->density > 0)
        go.density = a->density / 100.0;
    erd_rate_options_init(&rate);
    rate.max_bytes = a->size_target;
    rate.min_psnr = a->psnr_target;
    rate.effort = (uint32_t)a->effort;
    t0 = thread_seconds();
    st = erd_encode_image(img, &go, &rate, &e->buf, &mesh, &e->rep, &err);
    e->seconds = thread_seconds() - t0;
    if (st != ERD_OK) {
        e->rc = cli_status_error(in, st, &err);
    } else {
        e->rc = 0;
        e->channels = erd_mesh_channels(mesh);
        e->points = erd_mesh_vertex_count(mesh);
        e->wedges = erd_mesh_wedge_count(mesh);
        e->cons = erd_mesh_constrained_edge_count(mesh);
        e->pixels = (double)erd_image_width(img) * erd_image_height(img);
    }
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
}

/* Write e's file to `out` and report it, as one input's results; frees e. */
static int emit(const args *a, const char *in, const char *out, encoded *e)
{
    const erd_rate_report *rep = &e->rep;
    int rc = e->rc != 0 ? e->rc : cli_write_all(out, e->buf.data, e->buf.size);
    if (rc == 0 && a->verbose) {
        if (a->ninputs > 1)
            fprintf(stderr, "file %s\n", in);
        fprintf(stderr,
                "channels %u\npoints %u\nwedges %u\nconstrained_edges %u\nvalue_step %lu\n"
                "bytes %zu\nbits_per_vertex %.3f\nbpp %.4f\npsnr %.3f dB\n",
                (unsigned)e->channels, (unsigned)e->points, (unsigned)e->wedges,
                (unsigned)e->cons, (unsigned long)rep->value_step, e->buf.size,
                8.0 * (double)e->buf.size / e->points, 8.0 * (double)e->buf.size / e->pixels,
                rep->psnr);
        if (a->size_target != 0 || a->psnr_target > 0) {
            double grid = 0, budget = 0;
            erd_generate_options_get(&rep->options, "ed_grid_block", &grid, NULL);
            erd_generate_options_get(&rep->options, "edge_budget", &budget, NULL);
            /* with -n, --step and these --set, erd-encode makes the same file */
            fprintf(stderr, "trials %u\ntarget_met %d\ned_grid_block %g\nedge_budget %g\n",
                    (unsigned)rep->trials, rep->target_met, grid, budget);
        }
        fprintf(stderr, "time %.3f s\n", e->seconds);
    }
    if (rc == 0 && !rep->target_met)
        fprintf(stderr, "%s: %s: the size target was not met within %u trials: %zu bytes\n",
                cli_tool_name, in, (unsigned)rep->trials, e->buf.size);
    erd_buffer_free(&e->buf);
    return rc;
}

/* A batch of inputs (-O DIR) encoded several at a time: each image on one
 * thread of the generator, the files written afterwards in input order. */
typedef struct batch {
    const args *a;
    erd_generate_options one_thread;
    const int *todo; /* inputs to encode (others refused already) */
    encoded *res;
} batch;

static void batch_task(void *ctx, uint32_t i)
{
    batch *b = ctx;
    if (b->todo[i])
        encode_mem(b->a, &b->one_thread, b->a->inputs[i], &b->res[i]);
}

static int encode_one(const args *a, const char *in, const char *out)
{
    encoded e;
    encode_mem(a, &a->go, in, &e);
    return emit(a, in, out, &e);
}

int main(int argc, char **argv)
{
    args a;
    char (*names)[4096] = NULL;
    int i, j, rc = 0, prc;

    cli_tool_name = "erd-encode";
    cli_io_init();
    memset(&a, 0, sizeof a);
    a.density = -1;
    erd_generate_options_init_codec(&a.go); /* quality per byte */
    /* tools use every core; --threads or --set threads=N override */
    (void)erd_generate_options_set_number(&a.go, "threads", 0.0, NULL);
    a.inputs = malloc(sizeof *a.inputs * (size_t)(argc > 0 ? argc : 1));
    if (a.inputs == NULL) {
        cli_error(NULL, "out of memory");
        return 1;
    }
    prc = cli_parse(&spec, argc, argv, on_option, &a);
    if (prc >= 0 || a.list) {
        if (prc < 0)
            cli_list_generate_options(stdout);
        free(a.inputs);
        return prc >= 0 ? prc : 0;
    }
    if (a.ninputs == 0 || (a.out == NULL) == (a.outdir == NULL) ||
        (a.out != NULL && a.ninputs > 1)) {
        cli_error(NULL, a.ninputs > 1 && a.out != NULL
                            ? "-o takes one input; use -O DIR for several (see --help)"
                            : "expected IN -o OUT.erd, or IN... -O DIR (see --help)");
        free(a.inputs);
        return 2;
    }
    if ((a.points > 0) + (a.density > 0) + (a.size_target > 0) + (a.psnr_target > 0) > 1) {
        cli_error(a.points > 0 ? "-n" : a.density > 0 ? "-d" : "--size",
                  "-n, -d, --size and --psnr are exclusive");
        free(a.inputs);
        return 2;
    }
    if (a.outdir != NULL && cli_check_dir(a.outdir) != 0) {
        free(a.inputs);
        return 1;
    }
    names = malloc(sizeof *names * (size_t)a.ninputs);
    if (names == NULL) {
        cli_error(NULL, "out of memory");
        free(a.inputs);
        return 1;
    }
    {
        int *todo = calloc((size_t)a.ninputs, sizeof *todo);
        encoded *res = calloc((size_t)a.ninputs, sizeof *res);
        double threads = 1;
        int parallel;
        if (todo == NULL || res == NULL) {
            cli_error(NULL, "out of memory");
            free(todo);
            free(res);
            free(names);
            free(a.inputs);
            return 1;
        }
        (void)erd_generate_options_get(&a.go, "threads", &threads, NULL);
        /* several inputs: one image per thread beats threads inside one */
        parallel = a.outdir != NULL && a.ninputs > 1 && erdp_thread_count((uint32_t)threads) > 1;
        for (i = 0; i < a.ninputs; i++) {
            const char *in = a.inputs[i], *out = a.out;
            int r = 0, dup = 0;
            names[i][0] = '\0';
            if (a.outdir != NULL) {
                if (cli_output_name(a.outdir, in, ".erd", names[i], sizeof names[i]) != 0) {
                    rc = rc > 1 ? rc : 1;
                    continue;
                }
                out = names[i];
                for (j = 0; j < i; j++)
                    dup |= strcmp(names[j], out) == 0;
            }
            if (dup) {
                cli_errorf(out, "written already (from another input of the same name)");
                r = 1;
            } else if (cli_same_file(in, out)) {
                cli_errorf(out, "is the input file itself: refused");
                r = 1;
            } else if (parallel) {
                todo[i] = 1;
            } else {
                r = encode_one(&a, in, out);
            }
            rc = r > rc ? r : rc;
        }
        if (parallel) {
            batch b;
            b.a = &a;
            b.one_thread = a.go;
            (void)erd_generate_options_set_number(&b.one_thread, "threads", 1.0, NULL);
            b.todo = todo;
            b.res = res;
            erdp_parallel_for((uint32_t)threads, (uint32_t)a.ninputs, batch_task, &b);
            for (i = 0; i < a.ninputs; i++)
                if (todo[i]) {
                    int r = emit(&a, a.inputs[i], names[i], &res[i]);
                    rc = r > rc ? r : rc;
                }
        }
        free(todo);
        free(res);
    }
    free(names);
    free(a.inputs);
    return rc;
}
