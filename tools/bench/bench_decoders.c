/* erd-bench decoders: erd-decode against dwebp, opj_decompress and avifdec
 * on files of matched size, each timed as a whole process (start-up, file
 * reading, decoding and writing the output included), in paired rounds.
 *
 * For each image: liberd encodes it at the density asked (erd-encode's
 * settings), which sets the target size S; cwebp (-m 6, its -size search),
 * opj_compress (-I, ratio raised until it fits) and avifenc (4:0:0, min =
 * max quantizer bisected) make the largest files they can that are not
 * larger than S, when those programs are installed. Then every round runs
 * each decoder once, in an order that rotates from round to round, and
 * each decoder's wall and CPU times are divided by erd-decode's of the
 * same round, so that the machine's speed, which drifts on a shared host,
 * cancels in the ratios; the medians are printed. Outputs, compared like
 * with like:
 *   png   every decoder writes a PNG (erd-decode: grey, liberd's writer;
 *         dwebp: RGB; opj_decompress and avifdec: grey);
 *   pnm   the raw formats: erd-decode PGM, dwebp -pgm (its YUV planes as
 *         one PGM, 1.5 times the samples), opj_decompress PGM, avifdec Y4M;
 *   none  no image written: erd-decode -o /dev/null (PGM into the null
 *         device) and dwebp without -o (decoding only); opj_decompress and
 *         avifdec cannot, NA. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench.h"
#include "cli.h"

extern char **environ;

#define MAX_IMAGES 16
#define MAX_ARGS 16
#define NCODECS 4

enum { MODE_PNG, MODE_PNM, MODE_NONE, NMODES };
static const char *const mode_names[NMODES] = {"png", "pnm", "none"};
static const char *const codec_names[NCODECS] = {"erd", "webp", "j2k", "avif"};

static void usage(FILE *f)
{
    fprintf(f,
        "usage: erd-bench decoders [--images DIR] [--image NAME]... [--density D]\n"
        "                          [--runs N] [--output png|pnm|none]... [--erd-decode PATH]\n"
        "Time erd-decode against dwebp, opj_decompress and avifdec (those installed) on\n"
        "files of matched size, as whole processes in paired rounds (see the top of\n"
        "tools/bench/bench_decoders.c). Defaults: image lena from DIR ($ERD_SHARED_IMAGES\n"
        "or the folder the build was configured with), density 2 (percent), 21 rounds,\n"
        "every output (png, pnm, none), the erd-decode next to erd-bench.\n"
        "columns: image codec output bytes runs wall_ms cpu_ms wall_vs_erd cpu_vs_erd\n"
        "  bytes        the coded file (erd: the target the others match, not exceed)\n"
        "  wall_ms      median wall time of the whole process\n"
        "  cpu_ms       median user + system time of the process\n"
        "  wall_vs_erd  median over the rounds of this decoder's wall time / erd-decode's\n"
        "               in the same round (below 1: faster than erd-decode)\n"
        "  cpu_vs_erd   the same for CPU time\n"
        "A decoder that is not installed, cannot make a file that small, or cannot write\n"
        "that output prints NA.\n");
}

/* Run argv (NULL-terminated) with stdin, stdout and stderr on /dev/null;
 * its wall and CPU seconds (the child's own rusage). 0 if it exited 0. */
static int run_timed(char *const *argv, double *wall, double *cpu)
{
    posix_spawn_file_actions_t fa;
    struct rusage r0, r1;
    struct timespec t0, t1;
    pid_t pid;
    int status = 0, rc;
    if (posix_spawn_file_actions_init(&fa) != 0)
        return -1;
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    getrusage(RUSAGE_CHILDREN, &r0);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    rc = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    if (rc == 0) {
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    getrusage(RUSAGE_CHILDREN, &r1);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return -1;
    *wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    *cpu = (double)(r1.ru_utime.tv_sec - r0.ru_utime.tv_sec + r1.ru_stime.tv_sec -
                    r0.ru_stime.tv_sec) +
           1e-6 * (double)(r1.ru_utime.tv_usec - r0.ru_utime.tv_usec + r1.ru_stime.tv_usec -
                           r0.ru_stime.tv_usec);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

static int run_quiet(const char *cmd)
{
    return system(cmd) == 0 ? 0 : -1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The erd-decode beside this erd-bench (/proc/self/exe), else on PATH. */
static void default_decoder(char *out, size_t cap)
{
    char self[1024];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    snprintf(out, cap, "erd-decode");
    if (n > 0) {
        char *slash;
        self[n] = '\0';
        slash = strrchr(self, '/');
        if (slash != NULL) {
            *slash = '\0';
            snprintf(out, cap, "%s/erd-decode", self);
            if (access(out, X_OK) != 0)
                snprintf(out, cap, "erd-decode");
        }
    }
}

/* Largest quality q in [lo, hi] whose file is <= target, the file size
 * increasing with q (dir = 1) or decreasing (dir = -1); -1 if none. The
 * file of the returned quality is left in `coded`. */
static int bisect_quality(const char *fmt_cmd, const char *in, const char *coded, int lo,
                          int hi, int dir, long target, long *bytes)
{
    char cmd[2048];
    int best = -1, a = lo, b = hi;
    while (a <= b) {
        int q = a + (b - a) / 2;
        long n;
        snprintf(cmd, sizeof cmd, fmt_cmd, q, q, in, coded);
        if (run_quiet(cmd) != 0 || (n = bench_file_size(coded)) < 0)
            return -1;
        if (n <= target) {
            best = q;
            if (dir > 0)
                a = q + 1;
            else
                b = q - 1;
        } else if (dir > 0) {
            b = q - 1;
        } else {
            a = q + 1;
        }
    }
    if (best < 0)
        return -1;
    snprintf(cmd, sizeof cmd, fmt_cmd, best, best, in, coded);
    if (run_quiet(cmd) != 0)
        return -1;
    *bytes = bench_file_size(coded);
    return best;
}

typedef struct dec_case {
    int ok;        /* a file exists */
    long bytes;
    char file[400];
} dec_case;

/* The command of codec c writing output mode m, into argv (strings in
 * buf); 0, or -1 when that decoder cannot write that output. */
static int decoder_argv(int c, int m, const char *erd_decode, const dec_case *dc,
                        const char *tmp, char *const argv[MAX_ARGS], char buf[MAX_ARGS][420])
{
    int n = 0;
    char **av = (char **)argv;
#define ARG(...) (snprintf(buf[n], sizeof buf[n], __VA_ARGS__), av[n] = buf[n], n++)
    if (c == 0) {
        ARG("%s", erd_decode);
        ARG("%s", dc->file);
        ARG("-o");
        if (m == MODE_PNG)
            ARG("%s/d_erd.png", tmp);
        else if (m == MODE_PNM)
            ARG("%s/d_erd.pgm", tmp);
        else
            ARG("/dev/null");
    } else if (c == 1) {
        ARG("dwebp");
        ARG("-quiet");
        ARG("%s", dc->file);
        if (m == MODE_PNG) {
            ARG("-o");
            ARG("%s/d_webp.png", tmp);
        } else if (m == MODE_PNM) {
            ARG("-pgm");
            ARG("-o");
            ARG("%s/d_webp.pgm", tmp);
        }
    } else if (c == 2) {
        if (m == MODE_NONE)
            return -1;
        ARG("opj_decompress");
        ARG("-i");
        ARG("%s", dc->file);
        ARG("-o");
        ARG("%s/d_j2k.%s", tmp, m == MODE_PNG ? "png" : "pgm");
    } else {
        if (m == MODE_NONE)
            return -1;
        ARG("avifdec");
        ARG("%s", dc->file);
        ARG("%s/d_avif.%s", tmp, m == MODE_PNG ? "png" : "y4m");
    }
#undef ARG
    av[n] = NULL;
    return 0;
}

static int bench_image(const char *dir, const char *name, double density, int runs,
                       const int *modes, const char *erd_decode, const char *tmp)
{
    char path[1200], in_png[400], in_pgm[400], cmd[2048];
    erd_read_options ro;
    erd_image *img = NULL;
    erd_generate_options go;
    erd_mesh *mesh = NULL;
    erd_buffer buf;
    erd_error err;
    dec_case dc[NCODECS];
    long target;
    int c, m, rc = 1;
    FILE *f;
    memset(dc, 0, sizeof dc);
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    if (erd_image_read_file(path, &ro, &img, &err) != ERD_OK) {
        cli_error(path, err.message);
        return 1;
    }
    snprintf(in_png, sizeof in_png, "%s/in.png", tmp);
    snprintf(in_pgm, sizeof in_pgm, "%s/in.pgm", tmp);
    if (erd_image_write_file(img, in_png, ERD_FORMAT_PNG, &err) != ERD_OK ||
        erd_image_write_file(img, in_pgm, ERD_FORMAT_PGM, &err) != ERD_OK) {
        cli_error(tmp, err.message);
        goto done;
    }
    /* liberd: the target size */
    erd_generate_options_init_codec(&go);
    go.density = density / 100.0;
    erd_buffer_init(&buf, NULL);
    if (erd_generate(img, &go, &mesh, &err) != ERD_OK ||
        erd_encode(mesh, NULL, &buf, &err) != ERD_OK) {
        cli_error(name, err.message);
        erd_buffer_free(&buf);
        goto done;
    }
    snprintf(dc[0].file, sizeof dc[0].file, "%s/o.erd", tmp);
    f = fopen(dc[0].file, "wb");
    if (f == NULL || fwrite(buf.data, 1, buf.size, f) != buf.size || fclose(f) != 0) {
        cli_error(dc[0].file, "cannot write");
        erd_buffer_free(&buf);
        goto done;
    }
    target = (long)buf.size;
    dc[0].ok = 1;
    dc[0].bytes = target;
    erd_buffer_free(&buf);
    /* the others at matched size */
    if (bench_have_prog("cwebp") && bench_have_prog("dwebp")) {
        /* cwebp's own size search (-size, 10 passes), its target lowered
         * until the file fits; the quality steps are too coarse at these
         * rates (lena: q 0 gives 2800 bytes, q 5 4794) */
        long want = target;
        int tries;
        snprintf(dc[1].file, sizeof dc[1].file, "%s/o.webp", tmp);
        for (tries = 0; tries < 12 && !dc[1].ok; tries++, want = want * 97 / 100) {
            snprintf(cmd, sizeof cmd, "cwebp -quiet -m 6 -pass 10 -size %ld %s -o %s", want,
                     in_png, dc[1].file);
            if (run_quiet(cmd) != 0)
                break;
            dc[1].bytes = bench_file_size(dc[1].file);
            dc[1].ok = dc[1].bytes > 0 && dc[1].bytes <= target;
        }
        if (!dc[1].ok)
            dc[1].ok = bisect_quality("cwebp -quiet -m 6 -q %d -alpha_q %d %s -o %s", in_png,
                                      dc[1].file, 0, 100, 1, target, &dc[1].bytes) >= 0;
    }
    if (bench_have_prog("opj_compress") && bench_have_prog("opj_decompress")) {
        double raw = (double)erd_image_width(img) * erd_image_height(img) *
                     (erd_image_bits(img) > 8 ? 2 : 1), ratio = raw / (double)target;
        int tries;
        snprintf(dc[2].file, sizeof dc[2].file, "%s/o.j2k", tmp);
        for (tries = 0; tries < 12 && !dc[2].ok; tries++, ratio *= 1.03) {
            snprintf(cmd, sizeof cmd, "opj_compress -i %s -o %s -I -r %.4f >/dev/null 2>&1",
                     in_pgm, dc[2].file, ratio);
            if (run_quiet(cmd) != 0)
                break;
            dc[2].bytes = bench_file_size(dc[2].file);
            dc[2].ok = dc[2].bytes > 0 && dc[2].bytes <= target;
        }
    }
    if (bench_have_prog("avifenc") && bench_have_prog("avifdec")) {
        snprintf(dc[3].file, sizeof dc[3].file, "%s/o.avif", tmp);
        /* a higher quantizer makes a smaller file: bisect downwards */
        dc[3].ok = bisect_quality("avifenc --min %d --max %d --yuv 400 %s %s >/dev/null 2>&1",
                                  in_png, dc[3].file, 0, 63, -1, target, &dc[3].bytes) >= 0;
    }
    for (m = 0; m < NMODES; m++) {
        double *wall = NULL, *cpu = NULL, *rw = NULL, *rcpu = NULL, vals[4];
        int r, nok[NCODECS];
        if (!modes[m])
            continue;
        wall = malloc(sizeof *wall * (size_t)runs * NCODECS * 4);
        if (wall == NULL)
            goto done;
        cpu = wall + runs * NCODECS;
        rw = cpu + runs * NCODECS;
        rcpu = rw + runs * NCODECS;
        memset(nok, 0, sizeof nok);
        for (r = 0; r < runs; r++) {
            double w0 = 0, c0 = 0;
            int k;
            for (k = 0; k < NCODECS; k++) {
                int cc = (k + r) % NCODECS; /* rotate the order */
                char *argv[MAX_ARGS];
                char abuf[MAX_ARGS][420];
                double w, cp;
                if (!dc[cc].ok || decoder_argv(cc, m, erd_decode, &dc[cc], tmp, argv, abuf) != 0)
                    continue;
                if (run_timed(argv, &w, &cp) != 0) {
                    dc[cc].ok = cc == 0 ? dc[cc].ok : 0; /* a failing baseline drops out */
                    if (cc == 0) {
                        cli_error(argv[0], "erd-decode failed");
                        free(wall);
                        goto done;
                    }
                    continue;
                }
                wall[cc * runs + r] = w;
                cpu[cc * runs + r] = cp;
            }
            w0 = wall[r];
            c0 = cpu[r];
            for (k = 0; k < NCODECS; k++) {
                char *argv[MAX_ARGS];
                char abuf[MAX_ARGS][420];
                if (!dc[k].ok || decoder_argv(k, m, erd_decode, &dc[k], tmp, argv, abuf) != 0)
                    continue;
                rw[k * runs + nok[k]] = wall[k * runs + r] / w0;
                rcpu[k * runs + nok[k]] = c0 > 0 ? cpu[k * runs + r] / c0 : NAN;
                nok[k]++;
            }
        }
        for (c = 0; c < NCODECS; c++) {
            char *argv[MAX_ARGS];
            char abuf[MAX_ARGS][420];
            int can = dc[c].ok && decoder_argv(c, m, erd_decode, &dc[c], tmp, argv, abuf) == 0;
            if (!can || nok[c] < runs) {
                char b[32];
                snprintf(b, sizeof b, dc[c].ok ? "%ld" : "NA", dc[c].bytes);
                printf("%s\t%s\t%s\t%s\tNA\tNA\tNA\tNA\tNA\n", name, codec_names[c],
                       mode_names[m], b);
                continue;
            }
            vals[0] = median(wall + c * runs, runs);
            vals[1] = median(cpu + c * runs, runs);
            vals[2] = median(rw + c * runs, runs);
            vals[3] = median(rcpu + c * runs, runs);
            printf("%s\t%s\t%s\t%ld\t%d\t%.2f\t%.2f\t%.3f\t%.3f\n", name, codec_names[c],
                   mode_names[m], dc[c].bytes, runs, 1e3 * vals[0], 1e3 * vals[1], vals[2],
                   vals[3]);
        }
        fflush(stdout);
        free(wall);
    }
    rc = 0;
done:
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
    return rc;
}

int bench_decoders(int argc, char **argv)
{
    const char *dir = getenv("ERD_SHARED_IMAGES"), *names[MAX_IMAGES];
    char erd_decode[1100], tmp[] = "/tmp/erd-bench-decoders.XXXXXX", cmd[1200];
    double density = 2.0;
    unsigned long runs = 21;
    int modes[NMODES] = {0, 0, 0}, any_mode = 0, nnames = 0, i, rc = 0;
    if (dir == NULL)
        dir = ERD_SHARED_IMAGES_DEFAULT;
    default_decoder(erd_decode, sizeof erd_decode);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--images") == 0 && val) {
            dir = val;
            i++;
        } else if (strcmp(a, "--image") == 0 && val && nnames < MAX_IMAGES) {
            names[nnames++] = val;
            i++;
        } else if (strcmp(a, "--density") == 0 && val && cli_parse_double(val, &density) == 0 &&
                   density > 0 && density <= 100) {
            i++;
        } else if (strcmp(a, "--runs") == 0 && val && cli_parse_uint(val, 1, 1000, &runs) == 0) {
            i++;
        } else if (strcmp(a, "--output") == 0 && val) {
            int m, found = 0;
            for (m = 0; m < NMODES; m++)
                if (strcmp(val, mode_names[m]) == 0) {
                    modes[m] = found = any_mode = 1;
                }
            if (!found) {
                cli_error(val, "unknown output (png, pnm or none)");
                return 2;
            }
            i++;
        } else if (strcmp(a, "--erd-decode") == 0 && val) {
            snprintf(erd_decode, sizeof erd_decode, "%s", val);
            i++;
        } else {
            cli_error(a, "bad option or value (see erd-bench decoders --help)");
            return 2;
        }
    }
    if (!any_mode)
        modes[MODE_PNG] = modes[MODE_PNM] = modes[MODE_NONE] = 1;
    if (nnames == 0)
        names[nnames++] = "lena";
    if (mkdtemp(tmp) == NULL) {
        cli_error(tmp, "cannot make a temporary folder");
        return 1;
    }
    printf("image\tcodec\toutput\tbytes\truns\twall_ms\tcpu_ms\twall_vs_erd\tcpu_vs_erd\n");
    for (i = 0; i < nnames; i++)
        rc |= bench_image(dir, names[i], density, (int)runs, modes, erd_decode, tmp);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    (void)run_quiet(cmd);
    return rc;
}
