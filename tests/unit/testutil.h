/* Helpers shared by the Check unit tests. */
#ifndef ERD_TESTUTIL_H
#define ERD_TESTUTIL_H

#include <check.h>
#include <stdint.h>
#include <stdlib.h>

#include "erd.h"

/* Assert a status with a readable failure message. */
#define ck_assert_status(expr, expected)                                        \
    do {                                                                        \
        erd_status st_ = (expr);                                                \
        ck_assert_msg(st_ == (expected), "%s returned %s, expected %s", #expr,  \
                      erd_status_name(st_), erd_status_name(expected));          \
    } while (0)

/* Deterministic PRNG for property tests (SplitMix64). */
static inline uint64_t tu_rand(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static inline uint32_t tu_rand_below(uint64_t *state, uint32_t n)
{
    return (uint32_t)(tu_rand(state) % n);
}

/* ------------------------------------------------ counting allocator
 *
 * One instrumented erd_allocator for every test that checks how the
 * library allocates: it counts blocks and bytes (each block carries a small
 * header with its size, so realloc and free keep the byte counts exact) and
 * can inject failures. Usage:
 *
 *     tu_alloc_counter c;
 *     erd_allocator a;
 *     tu_alloc_counter_init(&c);      (all counts 0, never fails)
 *     c.fail_at = 3;                  (optional: fail call number 3)
 *     a = tu_allocator(&c);
 *
 * "Calls" are alloc and realloc calls (failed ones included); free is not a
 * call. Fields may be changed between library calls (for instance to move
 * the failure point or reset `calls`).
 */
typedef struct tu_alloc_counter {
    /* Statistics. */
    long live;          /* blocks allocated and not yet freed */
    long allocs;        /* new blocks handed out (alloc, realloc of NULL) */
    long frees;         /* blocks released (free of non-NULL) */
    long calls;         /* alloc + realloc calls so far, failed ones too */
    size_t live_bytes;  /* bytes in live blocks */
    size_t peak_bytes;  /* maximum of live_bytes so far */
    size_t largest;     /* largest single request that was attempted */
    /* Failure injection (all off after tu_alloc_counter_init). */
    long fail_at;       /* -1: never; else the call whose index (the value of
                           `calls` before it) equals fail_at returns NULL */
    int fail_sticky;    /* nonzero: every call from fail_at on fails too */
    size_t max_request; /* 0: no cap; else requests above it return NULL */
} tu_alloc_counter;

/* Reset every count and switch failure injection off. */
void tu_alloc_counter_init(tu_alloc_counter *c);

/* Make the call `n` calls from now (0: the very next one) fail; with
 * `sticky`, every later call fails as well. */
void tu_alloc_fail_after(tu_alloc_counter *c, long n, int sticky);

/* The allocator that records into `c` (which must outlive it). */
erd_allocator tu_allocator(tu_alloc_counter *c);

/* CRC-32 (ISO-HDLC, as in PNG and .erd) of p[0..n), computed bit by bit:
 * an independent reference for the library's table-driven erdp_crc32 and
 * for hand-made PNG chunks. */
uint32_t tu_crc32(const void *p, size_t n);

/* erd_mesh_create() from loose arguments (values: NULL for none). */
erd_status tu_mesh_create(uint32_t width, uint32_t height, uint32_t bits, uint32_t npoints,
                          const int32_t *xy, uint32_t nsegments, const uint32_t *segments,
                          const erd_allocator *alloc, erd_mesh **out, erd_error *err);
erd_status tu_mesh_create_with_values(uint32_t width, uint32_t height, uint32_t bits,
                                      uint32_t npoints, const int32_t *xy, uint32_t nsegments,
                                      const uint32_t *segments, const uint16_t *values,
                                      uint32_t nvalues, const erd_allocator *alloc,
                                      erd_mesh **out, erd_error *err);

/* Set tuning option `name` of o to v; asserts that it is accepted. */
void tu_set_option(erd_generate_options *o, const char *name, double v);

/* Encode `m` with value step `step` into b (initialised here); asserts. */
void tu_encode(const erd_mesh *m, uint32_t step, erd_buffer *b);

/* Folder of the shared benchmark images, or NULL when absent. */
const char *tu_shared_images(void);

/* A committed file of the source tree (tests/data/camera.png, say), or NULL
 * when ERD_SOURCE_ROOT is not set: buf receives the path. */
const char *tu_source_file(const char *rel, char *buf, size_t cap);

/* The test case of `s` for the cases that need the benchmark images (tag
 * "images"). The suite's normal run leaves them out; a run with
 * ERD_TEST_IMAGES=1 (the "<name>-images" tests of meson) runs them alone, or
 * reports the whole run as skipped (exit 77) when the images are absent. */
TCase *tu_images_case(Suite *s);
/* tcase_add_test for the images case: counts the cases a skip leaves out. */
void tu_add_image_test(TCase *tc, const TTest *t);

/* Run one suite and return the process exit status. */
int tu_run_suite(Suite *s);

#endif
