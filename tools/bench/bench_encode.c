/* erd-bench encode: how encoding scales with the image, in time and memory.
 *
 * A benchmark image is enlarged to S x S (bilinear, integer; "synthetic
 * images made by upscaling": their edges stay few and smooth as S grows,
 * so the figures are a floor for real scans of that size), and erd_generate
 * plus erd_encode run at a density: once with a counting allocator (peak
 * bytes the library holds, the input image not included, 1 thread), then
 * timed with 1 thread and with T threads (best of R wall times each). The
 * files of both thread counts are compared byte for byte. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench/bench.h"
#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: erd-bench encode [--images DIR] [--image NAME] [--sizes S1,S2,...]\n"
            "                        [-d PERCENT] [--mesh] [-j THREADS] [-r RUNS]\n"
            "                        [--save DIR]\n"
            "Enlarge DIR/NAME.png (default %s/lena.png) to S x S for each size\n"
            "(default 512,1024,2048), generate at PERCENT %% of the pixels (default 1) with\n"
            "the codec defaults (--mesh: the per-vertex defaults) and encode. Peak library\n"
            "memory is measured with 1 thread; time is the best of RUNS (default 3) with 1\n"
            "and with THREADS threads (default 2). --save DIR also writes each enlarged\n"
            "image as DIR/NAME-S.png, to encode it again with erd-encode.\n"
            "columns: image size pixels points file_bytes psnr peak_bytes bytes_per_pixel\n"
            "         seconds_1 seconds_T threads speedup same\n"
            "  peak_bytes       largest live allocation total of generate + encode\n"
            "  bytes_per_pixel  peak_bytes / pixels (the 2-byte input image not counted)\n"
            "  speedup          seconds_1 / seconds_T (wall)\n"
            "  same             1 when both thread counts wrote the same file\n",
            ERD_SHARED_IMAGES_DEFAULT);
}

/* src enlarged to s x s, bilinear with pixel centres aligned, in integers
 * (weights in 1/256). */
static erd_image *enlarge(const erd_image *src, uint32_t s)
{
    uint32_t w = erd_image_width(src), h = erd_image_height(src), x, y;
    const uint16_t *p = erd_image_cdata(src);
    erd_image *out = NULL;
    uint16_t *q;
    if (erd_image_create(s, s, 1, erd_image_bits(src), NULL, &out) != ERD_OK)
        return NULL;
    q = erd_image_data(out);
    for (y = 0; y < s; y++) {
        int64_t fy = ((int64_t)(2 * y + 1) * h * 256) / (2 * (int64_t)s) - 128;
        int64_t y0 = fy < 0 ? 0 : fy >> 8, ty = fy < 0 ? 0 : fy & 255;
        int64_t y1 = y0 + 1 < (int64_t)h ? y0 + 1 : y0;
        for (x = 0; x < s; x++) {
            int64_t fx = ((int64_t)(2 * x + 1) * w * 256) / (2 * (int64_t)s) - 128;
            int64_t x0 = fx < 0 ? 0 : fx >> 8, tx = fx < 0 ? 0 : fx & 255;
            int64_t x1 = x0 + 1 < (int64_t)w ? x0 + 1 : x0;
            int64_t a = p[y0 * w + x0], b = p[y0 * w + x1], c = p[y1 * w + x0],
                    d = p[y1 * w + x1];
            int64_t top = a * (256 - tx) + b * tx, bot = c * (256 - tx) + d * tx;
            q[(size_t)y * s + x] = (uint16_t)((top * (256 - ty) + bot * ty + 32768) >> 16);
        }
    }
    return out;
}

typedef struct run_cfg {
    double density;
    int mesh;
    uint32_t threads;
    const erd_allocator *alloc;
} run_cfg;

/* One generate + encode; *seconds its wall time. */
static erd_status encode_once(const erd_image *img, const run_cfg *rc, erd_buffer *file,
                              double *psnr, uint32_t *points, double *seconds, erd_error *err)
{
    erd_generate_options o;
    erd_mesh *m = NULL;
    erd_status st;
    double t0 = bench_now();
    if (rc->mesh)
        erd_generate_options_init(&o);
    else
        erd_generate_options_init_codec(&o);
    o.density = rc->density;
    o.alloc = rc->alloc;
    st = erd_generate_options_set_number(&o, "threads", (double)rc->threads, err);
    if (st == ERD_OK)
        st = erd_generate(img, &o, &m, err);
    if (st == ERD_OK)
        st = erd_buffer_init(file, rc->alloc);
    if (st == ERD_OK)
        st = erd_encode(m, NULL, file, err);
    *seconds = bench_now() - t0;
    if (st == ERD_OK && psnr != NULL)
        st = erd_mesh_psnr(m, img, psnr);
    if (points != NULL)
        *points = erd_mesh_vertex_count(m);
    erd_mesh_destroy(m);
    return st;
}

/* Best wall time of `runs` encodes with `threads`; the last file in *file. */
static erd_status timed(const erd_image *img, run_cfg rc, uint32_t threads, unsigned long runs,
                        erd_buffer *file, double *best, erd_error *err)
{
    unsigned long r;
    erd_status st = ERD_OK;
    rc.threads = threads;
    rc.alloc = NULL;
    *best = 1e300;
    for (r = 0; r < runs && st == ERD_OK; r++) {
        double s;
        erd_buffer_free(file);
        st = encode_once(img, &rc, file, NULL, NULL, &s, err);
        if (s < *best)
            *best = s;
    }
    return st;
}

int bench_encode(int argc, char **argv)
{
    const char *dir = ERD_SHARED_IMAGES_DEFAULT, *name = "lena", *sizes = "512,1024,2048";
    const char *save = NULL;
    unsigned long threads = 2, runs = 3;
    run_cfg rc;
    char path[4096];
    erd_image *src = NULL;
    erd_error err;
    const char *p;
    int i;
    rc.density = 0.01;
    rc.mesh = 0;
    rc.threads = 1;
    rc.alloc = NULL;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--mesh") == 0) {
            rc.mesh = 1;
        } else if (v == NULL) {
            cli_error(a, "needs a value (see erd-bench encode --help)");
            return 2;
        } else if (strcmp(a, "--images") == 0) {
            dir = v, i++;
        } else if (strcmp(a, "--image") == 0) {
            name = v, i++;
        } else if (strcmp(a, "--sizes") == 0) {
            sizes = v, i++;
        } else if (strcmp(a, "--save") == 0) {
            save = v, i++;
        } else if (strcmp(a, "-d") == 0) {
            if (cli_parse_double(v, &rc.density) != 0 || !(rc.density > 0) ||
                rc.density > 100) {
                cli_error(a, "needs a percentage in (0, 100]");
                return 2;
            }
            rc.density /= 100.0;
            i++;
        } else if (strcmp(a, "-j") == 0) {
            if (cli_parse_uint(v, 0, 64, &threads) != 0) {
                cli_error(a, "needs 0 (every core) or 1..64");
                return 2;
            }
            i++;
        } else if (strcmp(a, "-r") == 0) {
            if (cli_parse_uint(v, 1, 1000, &runs) != 0) {
                cli_error(a, "needs 1..1000 runs");
                return 2;
            }
            i++;
        } else {
            cli_error(a, "unknown option (see erd-bench encode --help)");
            return 2;
        }
    }
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    {
        erd_read_options ro;
        erd_read_options_init(&ro);
        ro.flags = ERD_READ_TO_GREY;
        if (erd_image_read_file(path, &ro, &src, &err) != ERD_OK) {
            cli_error(path, err.message);
            return 1;
        }
    }
    printf("image\tsize\tpixels\tpoints\tfile_bytes\tpsnr\tpeak_bytes\tbytes_per_pixel"
           "\tseconds_1\tseconds_T\tthreads\tspeedup\tsame\n");
    for (p = sizes; *p != '\0';) {
        char *end;
        unsigned long s = strtoul(p, &end, 10);
        erd_image *img;
        erd_buffer f1, fm, ft;
        bench_counter cnt;
        erd_allocator ca;
        double psnr = 0, s1 = 0, st_ = 0, dummy;
        uint32_t points = 0;
        if (end == p || s < 2 || s > ERD_MAX_DIMENSION) {
            cli_error(sizes, "--sizes needs a list of sizes 2..65535");
            erd_image_destroy(src);
            return 2;
        }
        p = *end == ',' ? end + 1 : end;
        img = enlarge(src, (uint32_t)s);
        if (img == NULL) {
            cli_error(name, "out of memory");
            break;
        }
        if (save != NULL) {
            char out[4096];
            snprintf(out, sizeof out, "%s/%s-%lu.png", save, name, s);
            if (erd_image_write_file(img, out, ERD_FORMAT_AUTO, &err) != ERD_OK) {
                cli_error(out, err.message);
                erd_image_destroy(img);
                break;
            }
        }
        memset(&f1, 0, sizeof f1);
        memset(&fm, 0, sizeof fm);
        memset(&ft, 0, sizeof ft);
        bench_counting_allocator(&cnt, &ca);
        rc.alloc = &ca;
        rc.threads = 1;
        if (encode_once(img, &rc, &fm, &psnr, &points, &dummy, &err) != ERD_OK ||
            timed(img, rc, 1, runs, &f1, &s1, &err) != ERD_OK ||
            timed(img, rc, (uint32_t)threads, runs, &ft, &st_, &err) != ERD_OK) {
            cli_error(name, err.message);
            erd_buffer_free(&fm);
            erd_buffer_free(&f1);
            erd_buffer_free(&ft);
            erd_image_destroy(img);
            break;
        }
        printf("%s\t%lu\t%lu\t%u\t%zu\t%.3f\t%zu\t%.2f\t%.3f\t%.3f\t%lu\t%.2f\t%d\n", name, s,
               s * s, (unsigned)points, f1.size, psnr, cnt.peak,
               (double)cnt.peak / ((double)s * (double)s), s1, st_, threads, s1 / st_,
               f1.size == ft.size && memcmp(f1.data, ft.data, f1.size) == 0);
        fflush(stdout);
        erd_buffer_free(&fm);
        erd_buffer_free(&f1);
        erd_buffer_free(&ft);
        erd_image_destroy(img);
    }
    erd_image_destroy(src);
    return 0;
}
