/* Helpers shared by the erd-bench subcommands: clock, programs and files,
 * generator, counting allocator. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "bench.h"

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int bench_have_prog(const char *name)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "command -v %s >/dev/null 2>&1", name);
    return system(cmd) == 0;
}

long bench_file_size(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

uint64_t bench_rand(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Every block carries its requested size in a header as large as malloc's
 * alignment, so frees and reallocs can be subtracted exactly. */
typedef union bench_align {
    long double ld;
    void *p;
    long long ll;
    double d;
} bench_align;
#define BENCH_HDR (sizeof(bench_align) < 16 ? 16 : sizeof(bench_align))

static void count_add(bench_counter *c, size_t add, size_t sub)
{
    c->live = c->live + add - sub;
    if (c->live > c->peak)
        c->peak = c->live;
    c->calls++;
}

static void *count_alloc(void *ud, size_t size)
{
    unsigned char *p;
    if (size > (size_t)-1 - BENCH_HDR)
        return NULL;
    p = malloc(size + BENCH_HDR);
    if (p == NULL)
        return NULL;
    memcpy(p, &size, sizeof size);
    count_add(ud, size, 0);
    return p + BENCH_HDR;
}

static void count_free(void *ud, void *ptr)
{
    unsigned char *p = ptr;
    size_t old;
    if (p == NULL)
        return;
    p -= BENCH_HDR;
    memcpy(&old, p, sizeof old);
    count_add(ud, 0, old);
    free(p);
}

static void *count_realloc(void *ud, void *ptr, size_t size)
{
    unsigned char *p = ptr, *q;
    size_t old;
    if (p == NULL)
        return count_alloc(ud, size);
    if (size > (size_t)-1 - BENCH_HDR)
        return NULL;
    p -= BENCH_HDR;
    memcpy(&old, p, sizeof old);
    q = realloc(p, size + BENCH_HDR);
    if (q == NULL)
        return NULL;
    memcpy(q, &size, sizeof size);
    /* count the new block before the old one goes: realloc may move */
    count_add(ud, size, 0);
    count_add(ud, 0, old);
    return q + BENCH_HDR;
}

void bench_counting_allocator(bench_counter *c, erd_allocator *out)
{
    memset(c, 0, sizeof *c);
    out->alloc = count_alloc;
    out->realloc = count_realloc;
    out->free = count_free;
    out->ud = c;
}
