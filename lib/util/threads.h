/*
 * Work on several threads, behind one small interface so the rest of the
 * library stays plain C99 and a build without threads (ERD_HAVE_THREADS 0)
 * runs the same tasks in the caller's thread.
 *
 * Results never depend on the thread count: a task only writes outputs of
 * its own index, and the caller combines them in index order.
 */
#ifndef ERDP_UTIL_THREADS_H
#define ERDP_UTIL_THREADS_H

#include <stdint.h>

/* Largest thread count any call uses (a request above it is clamped). */
#define ERDP_MAX_THREADS 64u

/* The thread count for a request: 0 means the machine's online processors;
 * clamped to 1 .. ERDP_MAX_THREADS, and 1 without thread support. */
uint32_t erdp_thread_count(uint32_t requested);

typedef void (*erdp_task_fn)(void *ctx, uint32_t index);

/*
 * Run fn(ctx, i) once for every i in 0 .. n-1 on up to `threads` threads
 * (erdp_thread_count's rules; the caller's thread takes a share). Task i
 * goes to thread i mod T, so the assignment is fixed. A thread that cannot
 * be started leaves its tasks to the caller's thread: this never fails.
 */
void erdp_parallel_for(uint32_t threads, uint32_t n, erdp_task_fn fn, void *ctx);

/* Items 0 .. n-1 in contiguous ranges, one per task: fn(ctx, t, begin, end)
 * for t = 0 .. count-1, where count (the return value, at most
 * ERDP_MAX_THREADS) is 1 when n is below 2 * min_items, else at most the
 * thread count with min_items or more items each. What each range
 * produces must not depend on the split: per-item results, or integer
 * sums the caller adds in range order. */
typedef void (*erdp_range_fn)(void *ctx, uint32_t t, uint32_t begin, uint32_t end);
uint32_t erdp_parallel_ranges(uint32_t threads, uint32_t n, uint32_t min_items, erdp_range_fn fn,
                              void *ctx);

#endif
