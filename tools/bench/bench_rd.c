/* erd-bench rd: rate-distortion of the .erd codec at several densities and,
 * at the same file sizes, of JPEG (cjpeg -optimize), JPEG 2000 (opj_compress
 * -I -r), WebP (cwebp -m 6) and AVIF (avifenc -s 4) when those programs are
 * installed. Grey by default (luma of every image); with --color the RGB
 * images of the color/ subfolder, the peers at 4:2:0. Every file is decoded
 * back and compared with the original. bpp counts whole files, headers
 * included. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bench.h"
#include "cli.h"

#define MAX_IMAGES 64
#define MAX_DENS 16

struct quality_codec;

typedef struct rd_ctx {
    char tmp[256];
    int colour; /* RGB originals and peers; else grey luma */
    int have_jpeg, have_j2k, have_webp;
    const struct quality_codec *avif; /* NULL: avifenc/avifdec missing */
    erd_generate_method method;
} rd_ctx;

static void rd_usage(FILE *f)
{
    fprintf(f,
            "usage: erd-bench rd [--color] [--images DIR] [--image NAME]... [--densities D1,D2,...]\n"
            "                    [--steps S1,S2,...] [--method joint|paper|erded] [--no-baselines]\n"
            "For every image (default: every .png in DIR, default $ERD_SHARED_IMAGES or\n"
            "the folder the build was configured with, -Dshared_images), encode with\n"
            "liberd at each density (percent, default\n"
            "0.5,1,2,3,4) and each wedge-value step (default 0,1; 0: the generator's\n"
            "rate-distortion choice; the values are fitted on the step's grid), then JPEG, JPEG 2000,\n"
            "WebP and AVIF at the largest file not above the first step's file size (when\n"
            "cjpeg/djpeg, opj_compress/opj_decompress, cwebp/dwebp and avifenc/avifdec are\n"
            "installed).\n"
            "  --color    (or --colour) the images of DIR/color/ in RGB instead of their luma:\n"
            "             colour meshes; JPEG -sample 2x2, AVIF -y 420 (grey: --yuv 400)\n"
            "columns: image codec param bytes bpp psnr decode_ms luma_psnr\n"
            "  codec      erd, jpeg, j2k, webp or avif\n"
            "  param      erd: density %%, vertices, value step; jpeg/webp/avif: quality q or\n"
            "             (older avifenc) quantizer qp; j2k: ratio; target= the erd size matched\n"
            "  psnr       over all samples (RGB: of the mean of the channels' MSE)\n"
            "  decode_ms  erd only: decode + rasterise, best of 5 (noisy)\n"
            "  luma_psnr  of the BT.709 luma (grey: equal to psnr)\n"
            "A baseline that cannot make a file that small prints NA.\n");
}

/* Read an image as this mode compares images: its luma, or exactly three
 * channels, since a decoder may write grey, RGB or RGBA whatever it was
 * given and erd_image_compare needs the original's model. */
static erd_status read_image(const rd_ctx *c, const char *path, erd_image **out, erd_error *err)
{
    erd_read_options o;
    erd_image *img = NULL, *rgb = NULL;
    erd_status st;
    size_t i, px, ch;
    erd_read_options_init(&o);
    o.flags = c->colour ? 0 : ERD_READ_TO_GREY;
    st = erd_image_read_file(path, &o, &img, err);
    if (st != ERD_OK || !c->colour || erd_image_channels(img) == 3) {
        *out = img;
        return st;
    }
    ch = erd_image_channels(img);
    st = erd_image_create(erd_image_width(img), erd_image_height(img), 3, erd_image_bits(img),
                          NULL, &rgb);
    if (st == ERD_OK) {
        const uint16_t *s = erd_image_cdata(img);
        uint16_t *d = erd_image_data(rgb);
        px = (size_t)erd_image_width(img) * erd_image_height(img);
        /* alpha dropped; grey (1 or 2 channels) into all three */
        for (i = 0; i < 3 * px; i++)
            d[i] = s[i / 3 * ch + (ch >= 3 ? i % 3 : 0)];
        *out = rgb;
    }
    erd_image_destroy(img);
    return st;
}

/* NAN when not known. */
static void metrics_of(const erd_image *ref, const erd_image *img, double *psnr, double *luma)
{
    erd_image_metrics m;
    erd_image_metrics_init(&m);
    *psnr = *luma = NAN;
    if (erd_image_compare(ref, img, &m, NULL) == ERD_OK) {
        *psnr = m.psnr;
        *luma = m.luma_psnr;
    }
}

static int psnr_of(const rd_ctx *c, const erd_image *ref, const char *path, double *psnr,
                   double *luma)
{
    erd_image *img = NULL;
    if (read_image(c, path, &img, NULL) != ERD_OK)
        return -1;
    metrics_of(ref, img, psnr, luma);
    erd_image_destroy(img);
    return isnan(*psnr) ? -1 : 0;
}

static const char *db(char *buf, size_t cap, double v)
{
    if (isnan(v))
        return "NA";
    snprintf(buf, cap, "%.3f", v);
    return buf;
}

static int run(const char *cmd)
{
    return system(cmd) == 0 ? 0 : -1;
}

/* One baseline row: the file that was kept, or NA when none fits. */
static void print_row(const char *name, const char *codec, const char *param, long target,
                      long bytes, const erd_image *ref, double psnr, double luma)
{
    char b1[32], b2[32];
    if (bytes > 0)
        printf("%s\t%s\t%s,target=%ld\t%ld\t%.5f\t%s\tNA\t%s\n", name, codec, param, target,
               bytes, 8.0 * bytes / ((double)erd_image_width(ref) * erd_image_height(ref)),
               db(b1, sizeof b1, psnr), db(b2, sizeof b2, luma));
    else
        printf("%s\t%s\ttarget=%ld\tNA\tNA\tNA\tNA\tNA\n", name, codec, target);
}

/* A codec whose file size moves monotonically with an integer parameter
 * (dir +1: grows with it, a quality; -1: shrinks, a quantizer). Its commands
 * are built by functions so that each tool keeps its own argument order. */
typedef struct quality_codec {
    const char *name, *param; /* the codec column; the param column's name */
    int lo, hi, dir;
    void (*encode)(const rd_ctx *c, char *cmd, size_t cap, int q, const char *coded);
    void (*decode)(char *cmd, size_t cap, const char *coded, const char *decoded);
    const char *coded, *decoded; /* file names inside the temporary folder */
} quality_codec;

/* Bisect the parameter for the largest file <= target, decode it, print a row. */
static void bench_quality_codec(rd_ctx *c, const quality_codec *qc, const char *name,
                                const erd_image *ref, long target)
{
    char cmd[2048], dec[1024], coded[300], decoded[300], param[32];
    int lo = qc->lo, hi = qc->hi, best = -1, found = 0;
    long bytes = -1;
    double psnr = 0, luma = 0;
    snprintf(coded, sizeof coded, "%s/%s", c->tmp, qc->coded);
    snprintf(decoded, sizeof decoded, "%s/%s", c->tmp, qc->decoded);
    while (lo <= hi) {
        int q = lo + (hi - lo) / 2;
        long n;
        qc->encode(c, cmd, sizeof cmd, q, coded);
        if (run(cmd) != 0 || (n = bench_file_size(coded)) < 0)
            break;
        if ((n <= target) == (qc->dir > 0)) {
            lo = q + 1;
        } else {
            hi = q - 1;
        }
        if (n <= target) {
            best = q;
            found = 1;
        }
    }
    if (found) {
        qc->encode(c, cmd, sizeof cmd, best, coded);
        qc->decode(dec, sizeof dec, coded, decoded);
        if (run(cmd) == 0 && run(dec) == 0 && psnr_of(c, ref, decoded, &psnr, &luma) == 0)
            bytes = bench_file_size(coded);
    }
    snprintf(param, sizeof param, "%s=%d", qc->param, best);
    print_row(name, qc->name, param, target, bytes, ref, psnr, luma);
}

/* The input files: in.pnm is P5 for grey and P6 for colour (liberd's PPM
 * writer), which cjpeg and opj_compress both take; in.png for the others. */
static void jpeg_encode(const rd_ctx *c, char *cmd, size_t cap, int q, const char *coded)
{
    snprintf(cmd, cap, "cjpeg -optimize %s -quality %d -outfile %s %s/in.pnm 2>/dev/null",
             c->colour ? "-sample 2x2" : "-grayscale", q, coded, c->tmp);
}
static void jpeg_decode(char *cmd, size_t cap, const char *coded, const char *decoded)
{
    snprintf(cmd, cap, "djpeg -pnm -outfile %s %s", decoded, coded);
}
static void webp_encode(const rd_ctx *c, char *cmd, size_t cap, int q, const char *coded)
{
    snprintf(cmd, cap, "cwebp -quiet -m 6 -q %d %s/in.png -o %s", q, c->tmp, coded);
}
static void webp_decode(char *cmd, size_t cap, const char *coded, const char *decoded)
{
    snprintf(cmd, cap, "dwebp -quiet %s -o %s", coded, decoded);
}
/* avifenc 1.0 and later take a quality (-q, 0..100); older ones only the
 * quantizer range (--min/--max, 0..63), which is pinned to one value. */
static void avif_encode_with(const rd_ctx *c, char *cmd, size_t cap, const char *qarg,
                             const char *coded)
{
    snprintf(cmd, cap, "avifenc -s 4 -y %s %s %s/in.png %s >/dev/null 2>&1",
             c->colour ? "420" : "400", qarg, c->tmp, coded);
}
static void avif_encode_q(const rd_ctx *c, char *cmd, size_t cap, int q, const char *coded)
{
    char arg[32];
    snprintf(arg, sizeof arg, "-q %d", q);
    avif_encode_with(c, cmd, cap, arg, coded);
}
static void avif_encode_qp(const rd_ctx *c, char *cmd, size_t cap, int q, const char *coded)
{
    char arg[32];
    snprintf(arg, sizeof arg, "--min %d --max %d", q, q);
    avif_encode_with(c, cmd, cap, arg, coded);
}
static void avif_decode(char *cmd, size_t cap, const char *coded, const char *decoded)
{
    snprintf(cmd, cap, "avifdec %s %s >/dev/null 2>&1", coded, decoded);
}

static const quality_codec jpeg_codec = {"jpeg", "q", 1, 95, 1, jpeg_encode, jpeg_decode,
                                         "o.jpg", "o.pnm"};
static const quality_codec webp_codec = {"webp", "q", 0, 100, 1, webp_encode, webp_decode,
                                         "o.webp", "o.png"};
static const quality_codec avif_q_codec = {"avif", "q", 0, 100, 1, avif_encode_q, avif_decode,
                                           "o.avif", "o_avif.png"};
static const quality_codec avif_qp_codec = {"avif", "qp", 0, 63, -1, avif_encode_qp,
                                            avif_decode, "o.avif", "o_avif.png"};

static void bench_j2k(rd_ctx *c, const char *name, const erd_image *ref, long target)
{
    char cmd[2048], j2k[300], pnm[300], param[32];
    double raw = (double)erd_image_width(ref) * erd_image_height(ref) *
                 erd_image_channels(ref) * (erd_image_bits(ref) > 8 ? 2 : 1);
    double ratio = raw / (double)target, psnr = 0, luma = 0;
    long bytes = -1;
    int tries;
    snprintf(j2k, sizeof j2k, "%s/o.j2k", c->tmp);
    /* .pnm: opj_decompress writes PGM or PPM as the codestream has one or
     * three components (a .pgm name would keep the first only) */
    snprintf(pnm, sizeof pnm, "%s/o2.pnm", c->tmp);
    /* -r is a ratio to the raw size; the codestream may land a little above
     * the target, so raise the ratio until it fits. */
    for (tries = 0; tries < 12; tries++) {
        snprintf(cmd, sizeof cmd, "opj_compress -i %s/in.pnm -o %s -I -r %.4f >/dev/null 2>&1",
                 c->tmp, j2k, ratio);
        if (run(cmd) != 0)
            break;
        bytes = bench_file_size(j2k);
        if (bytes > 0 && bytes <= target)
            break;
        bytes = -1;
        ratio *= 1.03;
    }
    if (bytes > 0) {
        snprintf(cmd, sizeof cmd, "opj_decompress -i %s -o %s >/dev/null 2>&1", j2k, pnm);
        if (run(cmd) != 0 || psnr_of(c, ref, pnm, &psnr, &luma) != 0)
            bytes = -1;
    }
    snprintf(param, sizeof param, "r=%.2f", ratio);
    print_row(name, "j2k", param, target, bytes, ref, psnr, luma);
}


/* One liberd point: returns the file size (or -1). */
static long bench_erd(rd_ctx *c, const char *name, const erd_image *img, double dens,
                      uint32_t step)
{
    erd_generate_options go;
    erd_generate_report gr;
    erd_mesh *mesh = NULL, *dec = NULL;
    erd_image *out = NULL;
    erd_encode_options eo;
    erd_buffer buf;
    erd_error err;
    double best = 1e9, psnr = NAN, luma = NAN;
    long bytes = -1;
    uint32_t got = 0;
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
        /* The size still sets the peers' target when the decoded model does
         * not compare (a stream of fewer channels than the mesh had). */
        metrics_of(img, out, &psnr, &luma);
        bytes = (long)buf.size;
        got = erd_image_channels(out);
        erd_image_destroy(out);
        erd_mesh_destroy(dec);
        out = NULL;
        dec = NULL;
    }
    if (bytes > 0) {
        char path[300], b1[32], b2[32];
        FILE *f;
        snprintf(path, sizeof path, "%s/o.erd", c->tmp);
        f = fopen(path, "wb");
        if (f != NULL) {
            fwrite(buf.data, 1, buf.size, f);
            fclose(f);
        }
        if (isnan(psnr))
            fprintf(stderr, "erd-bench: %s: the decoded image does not compare with the "
                            "original (%u channels, not %u)\n", name, (unsigned)got,
                    (unsigned)erd_image_channels(img));
        printf("%s\terd\td=%g%%,n=%u,step=%u\t%ld\t%.5f\t%s\t%.3f\t%s\n", name, dens,
               (unsigned)erd_mesh_vertex_count(mesh), (unsigned)gr.value_step, bytes,
               8.0 * bytes / ((double)erd_image_width(img) * erd_image_height(img)),
               db(b1, sizeof b1, psnr), best * 1e3, db(b2, sizeof b2, luma));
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
    char *names[MAX_IMAGES], folder[1024];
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
        } else if (strcmp(a, "--color") == 0 || strcmp(a, "--colour") == 0) {
            c.colour = 1;
        } else {
            cli_error(a, "unknown option (see erd-bench rd --help)");
            return 2;
        }
    }
    /* the colour images live apart: the grey run keeps its set */
    snprintf(folder, sizeof folder, "%s%s", dir, c.colour ? "/color" : "");
    if (nnames == 0) {
        DIR *d = opendir(folder);
        struct dirent *e;
        if (d == NULL) {
            cli_error(folder, "cannot open the image folder");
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
        c.have_jpeg = bench_have_prog("cjpeg") && bench_have_prog("djpeg");
        c.have_j2k = bench_have_prog("opj_compress") && bench_have_prog("opj_decompress");
        c.have_webp = bench_have_prog("cwebp") && bench_have_prog("dwebp");
        if (bench_have_prog("avifenc") && bench_have_prog("avifdec"))
            c.avif = system("avifenc --help 2>&1 | grep -q -- --qcolor") == 0 ? &avif_q_codec
                                                                              : &avif_qp_codec;
    }
    printf("image\tcodec\tparam\tbytes\tbpp\tpsnr\tdecode_ms\tluma_psnr\n");
    fflush(stdout);
    for (i = 0; i < nnames; i++) {
        char path[1100], tmpf[400];
        erd_image *img = NULL;
        erd_error err;
        erd_status st;
        snprintf(path, sizeof path, "%s/%s.png", folder, names[i]);
        memset(&err, 0, sizeof err);
        if ((st = read_image(&c, path, &img, &err)) != ERD_OK) {
            cli_status_error(path, st, &err);
            continue;
        }
        snprintf(tmpf, sizeof tmpf, "%s/in.pnm", c.tmp);
        erd_image_write_file(img, tmpf, ERD_FORMAT_PPM, NULL);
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
                if (c.avif != NULL)
                    bench_quality_codec(&c, c.avif, names[i], img, target);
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
