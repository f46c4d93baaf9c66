/* erd-bench rd: rate-distortion of the .erd codec at several densities and,
 * at the same file sizes, of JPEG (cjpeg -optimize -grayscale), JPEG 2000
 * (opj_compress -I -r) and WebP (cwebp -m 6) when those programs are
 * installed. Every file is decoded back and compared with the grey original.
 * bpp counts whole files, headers included. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bench.h"
#include "cli.h"

#define MAX_IMAGES 64
#define MAX_DENS 16

typedef struct rd_ctx {
    char tmp[256];
    int have_jpeg, have_j2k, have_webp;
    erd_generate_method method;
} rd_ctx;

static void rd_usage(FILE *f)
{
    fprintf(f,
            "usage: erd-bench rd [--images DIR] [--image NAME]... [--densities D1,D2,...]\n"
            "                    [--steps S1,S2,...] [--method joint|paper|erded] [--no-baselines]\n"
            "For every image (default: every .png in DIR, default $ERD_SHARED_IMAGES or\n"
            "the folder the build was configured with, -Dshared_images), encode with\n"
            "liberd at each density (percent, default\n"
            "0.5,1,2,3,4) and each wedge-value step (default 0,1; 0: the generator's\n"
            "rate-distortion choice; the values are fitted on the step's grid), then JPEG, JPEG 2000 and\n"
            "WebP at the largest file not above the first step's file size (when cjpeg/djpeg,\n"
            "opj_compress/opj_decompress and\n"
            "cwebp/dwebp are installed).\n"
            "columns: image codec param bytes bpp psnr decode_ms\n"
            "  codec      erd, jpeg, j2k or webp\n"
            "  param      erd: density %%, vertices, value step; jpeg/webp: quality;\n"
            "             j2k: ratio; target= the erd size matched\n"
            "  decode_ms  erd only: decode + rasterise, best of 5 (noisy)\n"
            "A baseline that cannot make a file that small prints NA.\n");
}

static int have_prog(const char *name)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

static long file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static int psnr_of(const erd_image *ref, const char *path, double *psnr)
{
    erd_read_options o;
    erd_image *img = NULL;
    erd_image_metrics m;
    int rc = -1;
    erd_read_options_init(&o);
    o.flags = ERD_READ_TO_GREY;
    if (erd_image_read_file(path, &o, &img, NULL) != ERD_OK)
        return -1;
    erd_image_metrics_init(&m);
    if (erd_image_compare(ref, img, &m, NULL) == ERD_OK) {
        *psnr = m.psnr;
        rc = 0;
    }
    erd_image_destroy(img);
    return rc;
}

static int run(const char *cmd)
{
    return system(cmd) == 0 ? 0 : -1;
}

/* One baseline row: the file that was kept, or NA when none fits. */
static void print_row(const char *name, const char *codec, const char *param, long target,
                      long bytes, const erd_image *ref, double psnr)
{
    if (bytes > 0)
        printf("%s\t%s\t%s,target=%ld\t%ld\t%.5f\t%.3f\tNA\n", name, codec, param, target,
               bytes, 8.0 * bytes / ((double)erd_image_width(ref) * erd_image_height(ref)),
               psnr);
    else
        printf("%s\t%s\ttarget=%ld\tNA\tNA\tNA\tNA\n", name, codec, target);
}

/* A codec whose file size grows with an integer quality. Its commands are
 * built by functions so that each tool keeps its own argument order. */
typedef struct quality_codec {
    const char *name;
    int lo, hi;
    void (*encode)(char *cmd, size_t cap, int q, const char *tmp, const char *coded);
    void (*decode)(char *cmd, size_t cap, const char *coded, const char *decoded);
    const char *coded, *decoded; /* file names inside the temporary folder */
} quality_codec;

/* Bisect the quality for the largest file <= target, decode it, print a row. */
static void bench_quality_codec(rd_ctx *c, const quality_codec *qc, const char *name,
                                const erd_image *ref, long target)
{
    char cmd[2048], dec[1024], coded[300], decoded[300], param[32];
    int lo = qc->lo, hi = qc->hi, best = -1;
    long bytes = -1;
    double psnr = 0;
    snprintf(coded, sizeof coded, "%s/%s", c->tmp, qc->coded);
    snprintf(decoded, sizeof decoded, "%s/%s", c->tmp, qc->decoded);
    while (lo <= hi) {
        int q = lo + (hi - lo) / 2;
        long n;
        qc->encode(cmd, sizeof cmd, q, c->tmp, coded);
        if (run(cmd) != 0 || (n = file_size(coded)) < 0)
            break;
        if (n <= target) {
            best = q;
            lo = q + 1;
        } else {
            hi = q - 1;
        }
    }
    if (best >= qc->lo) {
        qc->encode(cmd, sizeof cmd, best, c->tmp, coded);
        qc->decode(dec, sizeof dec, coded, decoded);
        if (run(cmd) == 0 && run(dec) == 0 && psnr_of(ref, decoded, &psnr) == 0)
            bytes = file_size(coded);
    }
    snprintf(param, sizeof param, "q=%d", best);
    print_row(name, qc->name, param, target, bytes, ref, psnr);
}

static void jpeg_encode(char *cmd, size_t cap, int q, const char *tmp, const char *coded)
{
    snprintf(cmd, cap, "cjpeg -optimize -grayscale -quality %d -outfile %s %s/in.pgm 2>/dev/null",
             q, coded, tmp);
}
static void jpeg_decode(char *cmd, size_t cap, const char *coded, const char *decoded)
{
    snprintf(cmd, cap, "djpeg -pnm -outfile %s %s", decoded, coded);
}
static void webp_encode(char *cmd, size_t cap, int q, const char *tmp, const char *coded)
{
    snprintf(cmd, cap, "cwebp -quiet -m 6 -q %d %s/in.png -o %s", q, tmp, coded);
}
static void webp_decode(char *cmd, size_t cap, const char *coded, const char *decoded)
{
    snprintf(cmd, cap, "dwebp -quiet %s -o %s", coded, decoded);
}

static const quality_codec jpeg_codec = {"jpeg", 1, 95, jpeg_encode, jpeg_decode, "o.jpg", "o.pgm"};
static const quality_codec webp_codec = {"webp", 0, 100, webp_encode, webp_decode, "o.webp", "o.png"};

static void bench_j2k(rd_ctx *c, const char *name, const erd_image *ref, long target)
{
    char cmd[2048], j2k[300], pgm[300], param[32];
    double raw = (double)erd_image_width(ref) * erd_image_height(ref) *
                 (erd_image_bits(ref) > 8 ? 2 : 1);
    double ratio = raw / (double)target, psnr = 0;
    long bytes = -1;
    int tries;
    snprintf(j2k, sizeof j2k, "%s/o.j2k", c->tmp);
    snprintf(pgm, sizeof pgm, "%s/o2.pgm", c->tmp);
    /* -r is a ratio to the raw size; the codestream may land a little above
     * the target, so raise the ratio until it fits. */
    for (tries = 0; tries < 12; tries++) {
        snprintf(cmd, sizeof cmd, "opj_compress -i %s/in.pgm -o %s -I -r %.4f >/dev/null 2>&1",
                 c->tmp, j2k, ratio);
        if (run(cmd) != 0)
            break;
        bytes = file_size(j2k);
        if (bytes > 0 && bytes <= target)
            break;
        bytes = -1;
        ratio *= 1.03;
    }
    if (bytes > 0) {
        snprintf(cmd, sizeof cmd, "opj_decompress -i %s -o %s >/dev/null 2>&1", j2k, pgm);
        if (run(cmd) != 0 || psnr_of(ref, pgm, &psnr) != 0)
            bytes = -1;
    }
    snprintf(param, sizeof param, "r=%.2f", ratio);
    print_row(name, "j2k", param, target, bytes, ref, psnr);
}


/* One liberd point: returns the file size (or -1). */
static long bench_erd(rd_ctx *c, const char *name, const erd_image *img, double dens,
                      uint32_t step)
{
    erd_generate_options go;
    erd_generate_report gr;
    erd_mesh *mesh = NULL, *dec = NULL;
    erd_image *out = NULL;
    erd_image_metrics m;
    erd_encode_options eo;
    erd_buffer buf;
    erd_error err;
    double best = 1e9, psnr = 0;
    long bytes = -1;
    int rep;
    erd_generate_options_init_codec(&go); /* erd-encode's settings */
    go.density = dens / 100.0;
    go.method = c->method;
    go.value_step = step; /* 0: the generator's rate-distortion choice */
    err.message[0] = 0;
    erd_generate_report_init(&gr);
    if (erd_generate_with_report(img, &go, &mesh, &gr, &err) != ERD_OK) {
        fprintf(stderr, "erd-bench: %s: generate failed: %s\n", name, err.message);
        return -1;
    }
    erd_buffer_init(&buf, NULL);
    erd_encode_options_init(&eo); /* value_step 0: the values' grid, exactly */
    if (erd_encode(mesh, &eo, &buf, &err) != ERD_OK) {
        fprintf(stderr, "erd-bench: %s: encode failed: %s\n", name, err.message);
        erd_mesh_destroy(mesh);
        return -1;
    }
    for (rep = 0; rep < 5; rep++) {
        double t0 = bench_now(), t1;
        if (erd_decode(buf.data, buf.size, NULL, NULL, &dec, &err) != ERD_OK ||
            erd_mesh_render(dec, &out) != ERD_OK) {
            fprintf(stderr, "erd-bench: %s: decode failed: %s\n", name, err.message);
            break;
        }
        t1 = bench_now();
        if (t1 - t0 < best)
            best = t1 - t0;
        erd_image_metrics_init(&m);
        if (erd_image_compare(img, out, &m, NULL) == ERD_OK) {
            psnr = m.psnr;
            bytes = (long)buf.size;
        }
        erd_image_destroy(out);
        erd_mesh_destroy(dec);
        out = NULL;
        dec = NULL;
    }
    if (bytes > 0) {
        char path[300];
        FILE *f;
        snprintf(path, sizeof path, "%s/o.erd", c->tmp);
        f = fopen(path, "wb");
        if (f != NULL) {
            fwrite(buf.data, 1, buf.size, f);
            fclose(f);
        }
        printf("%s\terd\td=%g%%,n=%u,step=%u\t%ld\t%.5f\t%.3f\t%.3f\n", name, dens,
               (unsigned)erd_mesh_vertex_count(mesh), (unsigned)gr.value_step, bytes,
               8.0 * bytes / ((double)erd_image_width(img) * erd_image_height(img)), psnr,
               best * 1e3);
    }
    erd_buffer_free(&buf);
    erd_mesh_destroy(mesh);
    return bytes;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int bench_rd(int argc, char **argv)
{
    const char *dir = getenv("ERD_SHARED_IMAGES");
    char *names[MAX_IMAGES];
    double dens[MAX_DENS] = {0.5, 1, 2, 3, 4};
    unsigned long steps[MAX_DENS] = {0, 1};
    int ndens = 5, nsteps = 2, nnames = 0, baselines = 1, i, j, k;
    rd_ctx c;
    memset(&c, 0, sizeof c);
    c.method = ERD_METHOD_JOINT;
    if (dir == NULL)
        dir = ERD_SHARED_IMAGES_DEFAULT;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0) {
            rd_usage(stdout);
            return 0;
        } else if (strcmp(a, "--images") == 0 && val) {
            dir = val;
            i++;
        } else if (strcmp(a, "--image") == 0 && val && nnames < MAX_IMAGES) {
            names[nnames++] = strdup(val);
            i++;
        } else if (strcmp(a, "--densities") == 0 && val) {
            char *s = strdup(val), *tok, *save = NULL;
            ndens = 0;
            for (tok = strtok_r(s, ",", &save); tok && ndens < MAX_DENS;
                 tok = strtok_r(NULL, ",", &save))
                if (cli_parse_double(tok, &dens[ndens]) == 0 && dens[ndens] > 0)
                    ndens++;
            free(s);
            i++;
        } else if (strcmp(a, "--steps") == 0 && val) {
            char *s2 = strdup(val), *tok, *save = NULL;
            nsteps = 0;
            for (tok = strtok_r(s2, ",", &save); tok && nsteps < MAX_DENS;
                 tok = strtok_r(NULL, ",", &save))
                if (cli_parse_uint(tok, 0, 65536, &steps[nsteps]) == 0)
                    nsteps++;
            free(s2);
            i++;
        } else if (strcmp(a, "--method") == 0 && val) {
            c.method = strcmp(val, "paper") == 0   ? ERD_METHOD_PAPER
                       : strcmp(val, "erded") == 0 ? ERD_METHOD_ERDED
                                                   : ERD_METHOD_JOINT;
            i++;
        } else if (strcmp(a, "--no-baselines") == 0) {
            baselines = 0;
        } else {
            cli_error(a, "unknown option (see erd-bench rd --help)");
            return 2;
        }
    }
    if (nnames == 0) {
        DIR *d = opendir(dir);
        struct dirent *e;
        if (d == NULL) {
            cli_error(dir, "cannot open the image folder");
            return 1;
        }
        while ((e = readdir(d)) != NULL && nnames < MAX_IMAGES) {
            size_t n = strlen(e->d_name);
            if (n > 4 && strcmp(e->d_name + n - 4, ".png") == 0) {
                names[nnames] = strdup(e->d_name);
                names[nnames][n - 4] = 0;
                nnames++;
            }
        }
        closedir(d);
        qsort(names, (size_t)nnames, sizeof *names, cmp_str);
    }
    snprintf(c.tmp, sizeof c.tmp, "/tmp/erd-bench-rd-XXXXXX");
    if (mkdtemp(c.tmp) == NULL) {
        cli_error("/tmp", "cannot make a temporary folder");
        return 1;
    }
    if (baselines) {
        c.have_jpeg = have_prog("cjpeg") && have_prog("djpeg");
        c.have_j2k = have_prog("opj_compress") && have_prog("opj_decompress");
        c.have_webp = have_prog("cwebp") && have_prog("dwebp");
    }
    printf("image\tcodec\tparam\tbytes\tbpp\tpsnr\tdecode_ms\n");
    fflush(stdout);
    for (i = 0; i < nnames; i++) {
        char path[1024], tmpf[400];
        erd_read_options ro;
        erd_image *img = NULL;
        erd_error err;
        snprintf(path, sizeof path, "%s/%s.png", dir, names[i]);
        erd_read_options_init(&ro);
        ro.flags = ERD_READ_TO_GREY;
        if (erd_image_read_file(path, &ro, &img, &err) != ERD_OK) {
            cli_status_error(path, err.status, &err);
            continue;
        }
        snprintf(tmpf, sizeof tmpf, "%s/in.pgm", c.tmp);
        erd_image_write_file(img, tmpf, ERD_FORMAT_PGM, NULL);
        snprintf(tmpf, sizeof tmpf, "%s/in.png", c.tmp);
        erd_image_write_file(img, tmpf, ERD_FORMAT_PNG, NULL);
        for (j = 0; j < ndens; j++) {
            long target = -1;
            for (k = 0; k < nsteps; k++) {
                long b = bench_erd(&c, names[i], img, dens[j], (uint32_t)steps[k]);
                if (k == 0)
                    target = b;
            }
            /* Baselines at the size of the first step's file. */
            if (target > 0 && erd_image_bits(img) <= 8) {
                if (c.have_jpeg)
                    bench_quality_codec(&c, &jpeg_codec, names[i], img, target);
                if (c.have_j2k)
                    bench_j2k(&c, names[i], img, target);
                if (c.have_webp)
                    bench_quality_codec(&c, &webp_codec, names[i], img, target);
            }
            fflush(stdout);
        }
        erd_image_destroy(img);
    }
    {
        char cmd[400];
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", c.tmp);
        if (system(cmd) != 0)
            fprintf(stderr, "erd-bench: cannot remove %s\n", c.tmp);
    }
    for (i = 0; i < nnames; i++)
        free(names[i]);
    return 0;
}
