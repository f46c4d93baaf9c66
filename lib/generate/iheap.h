/*
 * Indexed binary heap of ids 0..cap-1 with double keys: each id at most
 * once, its key changed in place (no stale entries). Largest key first, or
 * smallest with `min`; ties: the smaller id first, so the order is
 * deterministic.
 */
#ifndef ERDP_GENERATE_IHEAP_H
#define ERDP_GENERATE_IHEAP_H

#include "util/util.h"

typedef struct erdp_iheap {
    uint32_t *ids;  /* heap order, n used */
    uint32_t *pos;  /* per id: its place in ids, or UINT32_MAX */
    double *key;    /* per id */
    uint32_t n, cap;
    int min;
} erdp_iheap;

/* Empty heap of no capacity; `min` selects the order. */
void erdp_iheap_init(erdp_iheap *h, int min);
/* Room for ids below cap (growing keeps the contents). */
erd_status erdp_iheap_reserve(erdp_iheap *h, uint32_t cap, const erd_allocator *a);
void erdp_iheap_free(erdp_iheap *h, const erd_allocator *a);

/* Insert id or change its key. The id must be below the capacity. */
void erdp_iheap_set(erdp_iheap *h, uint32_t id, double key);
/* Remove id if present. */
void erdp_iheap_remove(erdp_iheap *h, uint32_t id);
/* The id `from` (if present) becomes `to`, which must be absent. */
void erdp_iheap_rename(erdp_iheap *h, uint32_t from, uint32_t to);

static inline int erdp_iheap_has(const erdp_iheap *h, uint32_t id)
{
    return id < h->cap && h->pos[id] != UINT32_MAX;
}

/* The first id (the heap must not be empty). */
static inline uint32_t erdp_iheap_top(const erdp_iheap *h)
{
    return h->ids[0];
}

#endif
