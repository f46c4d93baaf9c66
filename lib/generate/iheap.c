/* Indexed binary heap (iheap.h). */
#include <string.h>

#include "generate/iheap.h"

#define NOPOS UINT32_MAX

void erdp_iheap_init(erdp_iheap *h, int min)
{
    memset(h, 0, sizeof *h);
    h->min = min;
}

erd_status erdp_iheap_reserve(erdp_iheap *h, uint32_t cap, const erd_allocator *a)
{
    uint32_t *ids, *pos, i;
    double *key;
    if (cap <= h->cap)
        return ERD_OK;
    ids = erdp_realloc_array(a, h->ids, cap, sizeof *ids);
    if (ids == NULL)
        return ERD_E_NOMEM;
    h->ids = ids;
    pos = erdp_realloc_array(a, h->pos, cap, sizeof *pos);
    if (pos == NULL)
        return ERD_E_NOMEM;
    h->pos = pos;
    key = erdp_realloc_array(a, h->key, cap, sizeof *key);
    if (key == NULL)
        return ERD_E_NOMEM;
    h->key = key;
    for (i = h->cap; i < cap; i++)
        h->pos[i] = NOPOS;
    h->cap = cap;
    return ERD_OK;
}

void erdp_iheap_free(erdp_iheap *h, const erd_allocator *a)
{
    erdp_free(a, h->ids);
    erdp_free(a, h->pos);
    erdp_free(a, h->key);
    memset(h, 0, sizeof *h);
}

/* a goes before b */
static int before(const erdp_iheap *h, uint32_t a, uint32_t b)
{
    double ka = h->key[a], kb = h->key[b];
    if (ka != kb)
        return h->min ? ka < kb : ka > kb;
    return a < b;
}

static void place(erdp_iheap *h, uint32_t i, uint32_t id)
{
    h->ids[i] = id;
    h->pos[id] = i;
}

static void sift_up(erdp_iheap *h, uint32_t i)
{
    uint32_t id = h->ids[i];
    while (i > 0) {
        uint32_t p = (i - 1) / 2;
        if (!before(h, id, h->ids[p]))
            break;
        place(h, i, h->ids[p]);
        i = p;
    }
    place(h, i, id);
}

static void sift_down(erdp_iheap *h, uint32_t i)
{
    uint32_t id = h->ids[i];
    for (;;) {
        uint32_t l = 2 * i + 1, r = l + 1, m = i, mid = id;
        if (l < h->n && before(h, h->ids[l], mid)) {
            m = l;
            mid = h->ids[l];
        }
        if (r < h->n && before(h, h->ids[r], mid))
            m = r;
        if (m == i)
            break;
        place(h, i, h->ids[m]);
        i = m;
    }
    place(h, i, id);
}

void erdp_iheap_set(erdp_iheap *h, uint32_t id, double key)
{
    uint32_t i = h->pos[id];
    if (i == NOPOS) {
        h->key[id] = key;
        i = h->n++;
        place(h, i, id);
        sift_up(h, i);
        return;
    }
    if (key == h->key[id])
        return;
    h->key[id] = key;
    sift_up(h, i);
    sift_down(h, h->pos[id]);
}

void erdp_iheap_remove(erdp_iheap *h, uint32_t id)
{
    uint32_t i, last;
    if (id >= h->cap || h->pos[id] == NOPOS)
        return;
    i = h->pos[id];
    h->pos[id] = NOPOS;
    last = h->ids[--h->n];
    if (i == h->n)
        return;
    place(h, i, last);
    sift_up(h, i);
    sift_down(h, h->pos[last]);
}

void erdp_iheap_rename(erdp_iheap *h, uint32_t from, uint32_t to)
{
    uint32_t i;
    if (from >= h->cap || h->pos[from] == NOPOS)
        return;
    i = h->pos[from];
    h->pos[from] = NOPOS;
    h->key[to] = h->key[from];
    place(h, i, to);
    /* the tie order depends on the id */
    sift_up(h, i);
    sift_down(h, h->pos[to]);
}
