/* erdp_parallel_for on POSIX threads, or in the caller's thread. */
#define _POSIX_C_SOURCE 200809L /* sysconf; harmless where threads are off */

#include "erd_config.h"

#if ERD_HAVE_THREADS
#include <pthread.h>
#include <unistd.h>
#endif

#include "util/threads.h"

uint32_t erdp_thread_count(uint32_t requested)
{
#if ERD_HAVE_THREADS
    if (requested == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        requested = n > 0 ? (uint32_t)(n < (long)ERDP_MAX_THREADS ? n : (long)ERDP_MAX_THREADS)
                          : 1u;
    }
    return requested > ERDP_MAX_THREADS ? ERDP_MAX_THREADS : requested;
#else
    (void)requested;
    return 1u;
#endif
}

typedef struct share {
    erdp_task_fn fn;
    void *ctx;
    uint32_t first, step, n;
} share;

static void run_share(const share *s)
{
    uint32_t i;
    for (i = s->first; i < s->n; i += s->step)
        s->fn(s->ctx, i);
}

#if ERD_HAVE_THREADS
static void *thread_main(void *arg)
{
    run_share((const share *)arg);
    return NULL;
}
#endif

void erdp_parallel_for(uint32_t threads, uint32_t n, erdp_task_fn fn, void *ctx)
{
    uint32_t t = erdp_thread_count(threads), k;
    share sh[ERDP_MAX_THREADS];
#if ERD_HAVE_THREADS
    pthread_t tid[ERDP_MAX_THREADS];
    int started[ERDP_MAX_THREADS];
#endif
    if (n == 0)
        return;
    if (t > n)
        t = n;
    for (k = 0; k < t; k++) {
        sh[k].fn = fn;
        sh[k].ctx = ctx;
        sh[k].first = k;
        sh[k].step = t;
        sh[k].n = n;
    }
#if ERD_HAVE_THREADS
    for (k = 1; k < t; k++)
        started[k] = pthread_create(&tid[k], NULL, thread_main, &sh[k]) == 0;
    run_share(&sh[0]);
    for (k = 1; k < t; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            run_share(&sh[k]); /* could not start: done here instead */
    }
#else
    for (k = 0; k < t; k++)
        run_share(&sh[k]);
#endif
}

typedef struct ranges {
    erdp_range_fn fn;
    void *ctx;
    uint32_t n, count;
} ranges;

static void range_task(void *ctx, uint32_t t)
{
    const ranges *r = ctx;
    uint32_t begin = (uint32_t)((uint64_t)r->n * t / r->count);
    uint32_t end = (uint32_t)((uint64_t)r->n * (t + 1) / r->count);
    r->fn(r->ctx, t, begin, end);
}

uint32_t erdp_parallel_ranges(uint32_t threads, uint32_t n, uint32_t min_items, erdp_range_fn fn,
                              void *ctx)
{
    ranges r;
    uint32_t t = erdp_thread_count(threads);
    if (min_items == 0)
        min_items = 1;
    r.fn = fn;
    r.ctx = ctx;
    r.n = n;
    r.count = n / min_items < t ? n / min_items : t;
    if (r.count < 2) {
        fn(ctx, 0, 0, n);
        return 1;
    }
    erdp_parallel_for(r.count, r.count, range_task, &r);
    return r.count;
}
