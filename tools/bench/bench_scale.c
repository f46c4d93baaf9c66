/* erd-bench scale: rendering a mesh at another resolution
 * (erd_mesh_render_scaled, formats/resample.md) against the usual way of
 * getting a larger image from a codec, a bicubic upscale of the decoded
 * image: CPU times measured in the same run, and optionally a picture of
 * the same crop from both, side by side (bicubic left, mesh right). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench/bench.h"
#include "cli.h"
#include "cli_io.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: erd-bench scale [-s FACTOR] [-r RUNS] [--picture OUT.png [--crop X,Y,W,H]]\n"
               "                       FILE.erd\n"
               "Render the mesh FACTOR times its size (default 4) with erd_mesh_render_scaled\n"
               "and, for comparison, upscale its 1x rendering by FACTOR with bicubic\n"
               "interpolation (Keys, a = -1/2, pixel centres aligned, edges clamped); print\n"
               "the best CPU time of each (RUNS runs, default 5). --picture writes the crop\n"
               "X,Y,W,H (source pixels; default the centre 64 x 64) of both, bicubic left and\n"
               "mesh right, as one PNG.\n"
               "columns: file width height factor out_width out_height decode_ms render_1x_ms\n"
               "         scaled_ms bicubic_ms\n"
               "  scaled_ms   erd_mesh_render_scaled at FACTOR\n"
               "  bicubic_ms  the bicubic upscale of the 1x rendering (render_1x_ms not included)\n");
}

static double keys(double t)
{
    t = fabs(t);
    if (t < 1)
        return (1.5 * t - 2.5) * t * t + 1;
    if (t < 2)
        return ((-0.5 * t + 2.5) * t - 4) * t + 2;
    return 0;
}

/* Bicubic upscale of src to ow x oh, pixel centres aligned as in
 * formats/resample.md, samples beyond the border clamped to it. */
static erd_image *bicubic(const erd_image *src, uint32_t ow, uint32_t oh)
{
    uint32_t w = erd_image_width(src), h = erd_image_height(src), i, j, maxv;
    const uint16_t *s = erd_image_cdata(src);
    erd_image *out = NULL;
    if (erd_image_create(ow, oh, 1, erd_image_bits(src), NULL, &out) != ERD_OK)
        return NULL;
    maxv = erd_image_max_value(src);
    for (j = 0; j < oh; j++) {
        double y = (j + 0.5) * h / oh - 0.5;
        int y0 = (int)floor(y);
        double wy[4];
        int k;
        for (k = 0; k < 4; k++)
            wy[k] = keys(y - (y0 - 1 + k));
        for (i = 0; i < ow; i++) {
            double x = (i + 0.5) * w / ow - 0.5, acc = 0;
            int x0 = (int)floor(x), a, b;
            for (b = 0; b < 4; b++) {
                int yy = y0 - 1 + b;
                double row = 0;
                yy = yy < 0 ? 0 : yy >= (int)h ? (int)h - 1 : yy;
                for (a = 0; a < 4; a++) {
                    int xx = x0 - 1 + a;
                    xx = xx < 0 ? 0 : xx >= (int)w ? (int)w - 1 : xx;
                    row += keys(x - (x0 - 1 + a)) * s[(size_t)yy * w + (size_t)xx];
                }
                acc += wy[b] * row;
            }
            acc = floor(acc + 0.5);
            erd_image_data(out)[(size_t)j * ow + i] =
                (uint16_t)(acc < 0 ? 0 : acc > maxv ? maxv : acc);
        }
    }
    return out;
}

/* Both crops side by side, 8 pixels of mid grey between them. */
static int picture(const char *path, const erd_image *left, const erd_image *right,
                   uint32_t factor_x, uint32_t factor_y, const long crop[4])
{
    uint32_t cw = (uint32_t)crop[2] * factor_x, ch = (uint32_t)crop[3] * factor_y, gap = 8;
    uint32_t x0 = (uint32_t)crop[0] * factor_x, y0 = (uint32_t)crop[1] * factor_y, i, j, side;
    erd_image *pic = NULL;
    erd_error err;
    erd_status st = erd_image_create(2 * cw + gap, ch, 1, erd_image_bits(left), NULL, &pic);
    if (st != ERD_OK)
        return cli_status_error(path, st, NULL);
    for (i = 0; i < (2 * cw + gap) * ch; i++)
        erd_image_data(pic)[i] = (uint16_t)(erd_image_max_value(left) / 2);
    for (side = 0; side < 2; side++) {
        const erd_image *src = side ? right : left;
        uint32_t w = erd_image_width(src);
        for (j = 0; j < ch; j++)
            for (i = 0; i < cw; i++)
                erd_image_data(pic)[(size_t)j * (2 * cw + gap) + side * (cw + gap) + i] =
                    erd_image_cdata(src)[(size_t)(y0 + j) * w + x0 + i];
    }
    st = erd_image_write_file(pic, path, ERD_FORMAT_AUTO, &err);
    erd_image_destroy(pic);
    return st == ERD_OK ? 0 : cli_status_error(path, st, &err);
}

int bench_scale(int argc, char **argv)
{
    const char *file = NULL, *pic = NULL;
    double factor = 4, best[4] = {1e30, 1e30, 1e30, 1e30};
    unsigned long runs = 5, r;
    long crop[4] = {-1, -1, 64, 64};
    erd_image *one = NULL, *scaled = NULL, *cubic = NULL;
    erd_mesh *mesh = NULL;
    uint8_t *data = NULL;
    size_t size = 0;
    uint32_t w = 0, h = 0, ow = 0, oh = 0;
    erd_error err;
    int i, rc = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "-s") == 0 && i + 1 < argc) {
            if (cli_parse_double(argv[++i], &factor) != 0 || !(factor > 0))
                return cli_usage_error("-s", argv[i], "needs a positive number");
        } else if (strcmp(argv[i], "-r") == 0 && i + 1 < argc) {
            if (cli_parse_uint(argv[++i], 1, 1000, &runs) != 0)
                return cli_usage_error("-r", argv[i], "needs an integer in 1..1000");
        } else if (strcmp(argv[i], "--picture") == 0 && i + 1 < argc) {
            pic = argv[++i];
        } else if (strcmp(argv[i], "--crop") == 0 && i + 1 < argc) {
            if (sscanf(argv[++i], "%ld,%ld,%ld,%ld", &crop[0], &crop[1], &crop[2], &crop[3]) != 4 ||
                crop[0] < 0 || crop[1] < 0 || crop[2] < 1 || crop[3] < 1)
                return cli_usage_error("--crop", argv[i], "needs X,Y,W,H");
        } else if (argv[i][0] != '-' && file == NULL) {
            file = argv[i];
        } else {
            cli_error(argv[i], "unknown argument (see erd-bench scale --help)");
            return 2;
        }
    }
    if (file == NULL) {
        usage(stderr);
        return 2;
    }
    if (cli_read_all(file, (uint64_t)1 << 30, &data, &size) != 0)
        return 1;
    for (r = 0; r < runs && rc == 0; r++) {
        double t0 = cpu_now(), t1, t2, t3, t4;
        erd_status st;
        erd_mesh_destroy(mesh);
        erd_image_destroy(one);
        erd_image_destroy(scaled);
        erd_image_destroy(cubic);
        mesh = NULL;
        one = scaled = cubic = NULL;
        st = erd_decode(data, size, NULL, NULL, &mesh, &err);
        if (st != ERD_OK) {
            rc = cli_status_error(file, st, &err);
            break;
        }
        t1 = cpu_now();
        w = erd_mesh_width(mesh);
        h = erd_mesh_height(mesh);
        ow = (uint32_t)floor(factor * w + 0.5);
        oh = (uint32_t)floor(factor * h + 0.5);
        ow = ow < 1 ? 1 : ow;
        oh = oh < 1 ? 1 : oh;
        if (ow > ERD_MAX_DIMENSION || oh > ERD_MAX_DIMENSION) {
            cli_error(file, "the scaled image would exceed 65535 pixels a side");
            rc = 1;
            break;
        }
        st = erd_mesh_render(mesh, &one);
        t2 = cpu_now();
        if (st == ERD_OK)
            st = erd_mesh_render_scaled(mesh, ow, oh, &scaled);
        t3 = cpu_now();
        if (st == ERD_OK && (cubic = bicubic(one, ow, oh)) == NULL)
            st = ERD_E_NOMEM;
        t4 = cpu_now();
        if (st != ERD_OK) {
            rc = cli_status_error(file, st, NULL);
            break;
        }
        best[0] = t1 - t0 < best[0] ? t1 - t0 : best[0];
        best[1] = t2 - t1 < best[1] ? t2 - t1 : best[1];
        best[2] = t3 - t2 < best[2] ? t3 - t2 : best[2];
        best[3] = t4 - t3 < best[3] ? t4 - t3 : best[3];
    }
    free(data);
    if (rc == 0) {
        printf("file\twidth\theight\tfactor\tout_width\tout_height\tdecode_ms\trender_1x_ms"
               "\tscaled_ms\tbicubic_ms\n");
        printf("%s\t%u\t%u\t%g\t%u\t%u\t%.2f\t%.2f\t%.2f\t%.2f\n", file, (unsigned)w,
               (unsigned)h, factor, (unsigned)ow, (unsigned)oh, 1e3 * best[0], 1e3 * best[1],
               1e3 * best[2], 1e3 * best[3]);
        if (pic != NULL) {
            uint32_t fx = ow / w, fy = oh / h;
            if (crop[0] < 0) {
                crop[0] = (long)(w > 64 ? (w - 64) / 2 : 0);
                crop[1] = (long)(h > 64 ? (h - 64) / 2 : 0);
            }
            if (fx * w != ow || fy * h != oh || fx < 1 || fy < 1)
                rc = cli_usage_error("--picture", pic, "needs an integer factor");
            else if ((uint64_t)crop[0] + (uint64_t)crop[2] > w ||
                     (uint64_t)crop[1] + (uint64_t)crop[3] > h)
                rc = cli_usage_error("--crop", "", "reaches beyond the %ux%u image",
                                     (unsigned)w, (unsigned)h);
            else
                rc = picture(pic, cubic, scaled, fx, fy, crop);
        }
    }
    erd_image_destroy(cubic);
    erd_image_destroy(scaled);
    erd_image_destroy(one);
    erd_mesh_destroy(mesh);
    return rc;
}
