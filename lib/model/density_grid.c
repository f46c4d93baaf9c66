/* The density grid type: levels, size checks and storage. */
#include <string.h>

#include "model/density_grid.h"

uint32_t erdp_grid_level_density(uint32_t q)
{
    if (q == 0 || q > ERDP_GRID_MAX_LEVEL)
        return 0;
    return (4u + ((q - 1) & 3u)) << ((q - 1) >> 2);
}

int erdp_grid_fits(const erdp_grid *g, uint32_t w, uint32_t h)
{
    uint32_t b;
    if (g == NULL || g->level == NULL || w == 0 || h == 0 || g->log2b < ERDP_GRID_MIN_LOG2 ||
        g->log2b > ERDP_GRID_MAX_LOG2 || g->threshold == 0)
        return 0;
    b = 1u << g->log2b;
    return g->gw == (w - 1) / b + 1 && g->gh == (h - 1) / b + 1;
}

erd_status erdp_grid_alloc(erdp_grid *g, uint32_t w, uint32_t h, uint32_t log2b,
                           const erd_allocator *a)
{
    uint32_t b;
    if (g == NULL || w == 0 || h == 0 || log2b < ERDP_GRID_MIN_LOG2 ||
        log2b > ERDP_GRID_MAX_LOG2)
        return ERD_E_INVALID_ARG;
    b = 1u << log2b;
    g->log2b = log2b;
    g->gw = (w - 1) / b + 1;
    g->gh = (h - 1) / b + 1;
    g->threshold = 1;
    g->leak = 0;
    g->level = erdp_calloc(a, (size_t)g->gw * g->gh, 1);
    return g->level != NULL ? ERD_OK : ERD_E_NOMEM;
}

void erdp_grid_free(erdp_grid *g, const erd_allocator *a)
{
    if (g == NULL)
        return;
    erdp_free(a, g->level);
    g->level = NULL;
}

erd_status erdp_grid_copy(erdp_grid *dst, const erdp_grid *src, const erd_allocator *a)
{
    size_t n = (size_t)src->gw * src->gh;
    *dst = *src;
    dst->level = erdp_malloc(a, n);
    if (dst->level == NULL)
        return ERD_E_NOMEM;
    memcpy(dst->level, src->level, n);
    return ERD_OK;
}
