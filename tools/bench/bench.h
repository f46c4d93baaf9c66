/* erd-bench: shared declarations of the benchmark subcommands and helpers.
 *
 * Each subcommand lives in tools/bench/bench_<name>.c, exports
 * `int bench_<name>(int argc, char **argv)` (argv[0] is the subcommand name,
 * the return value is the exit status), prints TSV with a header row on
 * stdout, and is listed in the table of tools/erd-bench.c. Subcommands use
 * the public API only. */
#ifndef ERD_TOOLS_BENCH_H
#define ERD_TOOLS_BENCH_H

#include <stddef.h>
#include <stdint.h>

/* The benchmark images folder the build was configured with (-Dshared_images). */
#ifndef ERD_SHARED_IMAGES_DEFAULT
#define ERD_SHARED_IMAGES_DEFAULT "images"
#endif

#include "erd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ subcommands */

int bench_cdt(int argc, char **argv);
int bench_decode(int argc, char **argv);
int bench_encode(int argc, char **argv);
int bench_decoders(int argc, char **argv);
int bench_table2(int argc, char **argv);
int bench_raster(int argc, char **argv);
int bench_rd(int argc, char **argv);
int bench_scale(int argc, char **argv);

/* ---------------------------------------------------------------- helpers */

/* Seconds on the monotonic clock (CLOCK_MONOTONIC); only differences mean
 * anything. */
double bench_now(void);

/* 1 when the shell finds program `name`. */
int bench_have_prog(const char *name);

/* Size of the file at path in bytes, -1 when it cannot be read. */
long bench_file_size(const char *path);

/* SplitMix64, the project's deterministic generator. */
uint64_t bench_rand(uint64_t *state);

/* A counting erd_allocator: live and peak bytes requested through it (the
 * sizes the library asked for, without malloc's own overhead). */
typedef struct bench_counter {
    size_t live, peak;
    uint64_t calls;
} bench_counter;

/* Fill *out with functions that count into *c (reset to zero). */
void bench_counting_allocator(bench_counter *c, erd_allocator *out);

/* ------------------------------------------- CGAL timings (optional C++) */

/* Defined in tools/bench/cgal_timing.cpp, which is compiled only when CGAL
 * is found; callers test ERD_BENCH_HAVE_CGAL. */
typedef enum bench_cgal_mode {
    BENCH_CGAL_BULK = 0,    /* range insert (CGAL spatially sorts inside) */
    BENCH_CGAL_HINTED = 1,  /* one by one in the given order, hint = face of the previous vertex */
    BENCH_CGAL_NOHINT = 2,  /* one by one in the given order, no hint */
    BENCH_CGAL_CONSTRAINTS = 3 /* points (spatially sorted, hinted; untimed), then the
                                  constraints by vertex handle (timed) */
} bench_cgal_mode;

typedef struct bench_cgal_result {
    double seconds;      /* timed part only */
    size_t peak_bytes;   /* peak bytes live through operator new during the build */
    uint32_t vertices;   /* finite vertices */
    uint32_t faces;      /* finite faces */
    uint32_t constrained;/* constrained edges */
    char error[128];     /* non-empty when CGAL threw */
} bench_cgal_result;

/* Build CGAL's Constrained_Delaunay_triangulation_2 (EPICK, default
 * intersection tag) of the W x H domain's four corners and the n points
 * xy[2i], xy[2i+1] (and, in BENCH_CGAL_CONSTRAINTS mode, the nsegs point-index
 * pairs segs[2k], segs[2k+1]). Returns 0 on success, -1 if CGAL threw. */
int bench_cgal_cdt(bench_cgal_mode mode, uint32_t width, uint32_t height,
                   const int32_t *xy, size_t n, const uint32_t *segs, size_t nsegs,
                   bench_cgal_result *out);

#ifdef __cplusplus
}
#endif

#endif
