/* erd-bench decode: CPU time of decoding .erd files and rasterising them,
 * the figure behind the "decode plus rasterise <= 5 ms" target. CPU time
 * (CLOCK_PROCESS_CPUTIME_ID) is less disturbed than wall time by other
 * processes on a shared machine; the best of several runs is printed. With
 * -j T (T > 1) the mesh is drawn on T threads and every figure is wall
 * time, since process CPU time would add the threads up. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench/bench.h"
#include "cli.h"

/* Process CPU time, or the wall clock (wall != 0). */
static double now(int wall)
{
    struct timespec ts;
    clock_gettime(wall ? CLOCK_MONOTONIC : CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: erd-bench decode [-r RUNS] [-j THREADS] FILE.erd...\n"
               "Decode each file and rasterise the mesh RUNS times (default 30); print the\n"
               "best CPU time of each step. -j T (default 1): the mesh is drawn on T threads\n"
               "(erd_mesh_render_with; 0: every core), and then the times are wall time.\n"
               "columns: file width height vertices decode_ms render_ms total_ms runs\n"
               "  decode_ms  erd_decode (header, payload, mesh rebuild, wedge values)\n"
               "  render_ms  erd_mesh_render_into a preallocated image\n"
               "  total_ms   best of the per-run sums (not the sum of the bests)\n");
}

static unsigned char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf = NULL;
    long n;
    if (f == NULL)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc((size_t)n);
        if (buf != NULL && fread(buf, 1, (size_t)n, f) != (size_t)n) {
            free(buf);
            buf = NULL;
        }
        *size = (size_t)n;
    }
    fclose(f);
    return buf;
}

/* One file: returns 0 on success. */
static int run_file(const char *path, int runs, uint32_t threads)
{
    erd_render_options ro;
    const int wall = threads != 1;
    size_t size = 0;
    unsigned char *data = slurp(path, &size);
    double best_dec = 1e30, best_ren = 1e30, best_tot = 1e30;
    erd_image *img = NULL;
    erd_mesh *mesh = NULL;
    erd_error err;
    int r, rc = 0;
    if (data == NULL) {
        cli_error(path, "cannot read the file");
        return 1;
    }
    erd_render_options_init(&ro);
    ro.threads = threads;
    for (r = 0; r < runs && rc == 0; r++) {
        double t0 = now(wall), t1, t2, td;
        erd_status st = erd_decode(data, size, NULL, NULL, &mesh, &err);
        td = now(wall) - t0;
        if (st != ERD_OK) {
            cli_error(path, err.message);
            rc = 1;
            break;
        }
        if (img == NULL &&
            erd_image_create(erd_mesh_width(mesh), erd_mesh_height(mesh),
                             erd_mesh_channels(mesh), erd_mesh_bits(mesh), NULL,
                             &img) != ERD_OK) {
            cli_error(path, "out of memory");
            rc = 1;
        }
        t1 = now(wall); /* the one-time image allocation is not timed */
        if (rc == 0 && erd_mesh_render_with(mesh, img, &ro) != ERD_OK) {
            cli_error(path, "rasterisation failed");
            rc = 1;
        }
        t2 = now(wall);
        if (rc == 0) {
            double d = td, g = t2 - t1;
            if (d < best_dec)
                best_dec = d;
            if (g < best_ren)
                best_ren = g;
            if (d + g < best_tot)
                best_tot = d + g;
        }
        if (r + 1 < runs || rc != 0) {
            erd_mesh_destroy(mesh);
            mesh = NULL;
        }
    }
    if (rc == 0)
        printf("%s\t%u\t%u\t%u\t%.3f\t%.3f\t%.3f\t%d\n", path, (unsigned)erd_mesh_width(mesh),
               (unsigned)erd_mesh_height(mesh), (unsigned)erd_mesh_vertex_count(mesh),
               1e3 * best_dec, 1e3 * best_ren, 1e3 * best_tot, runs);
    erd_mesh_destroy(mesh);
    erd_image_destroy(img);
    free(data);
    return rc;
}

int bench_decode(int argc, char **argv)
{
    int i, runs = 30, rc = 0, nfiles = 0;
    unsigned long threads = 1;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return 0;
        }
        if (strcmp(argv[i], "-r") == 0 && i + 1 < argc) {
            runs = atoi(argv[++i]);
            if (runs < 1 || runs > 100000) {
                cli_error("-r", "RUNS must be 1..100000");
                return 2;
            }
        }
        if (strcmp(argv[i], "-j") == 0 && i + 1 < argc) {
            if (cli_parse_uint(argv[++i], 0, 64, &threads) != 0) {
                cli_error("-j", "THREADS must be 0 (every core) or 1..64");
                return 2;
            }
        }
    }
    printf("file\twidth\theight\tvertices\tdecode_ms\trender_ms\ttotal_ms\truns\n");
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-r") == 0 || strcmp(argv[i], "-j") == 0) {
            i++;
            continue;
        }
        nfiles++;
        rc |= run_file(argv[i], runs, (uint32_t)threads);
    }
    if (nfiles == 0) {
        usage(stderr);
        return 2;
    }
    return rc;
}
