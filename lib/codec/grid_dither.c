/*
 * Grid dither: bilinear density from the grid and serpentine Floyd-Steinberg
 * in 64-bit integers (formats/erd.md 5.3.2).
 *
 * Integers, not floating point, because the decoder must repeat the dither
 * bit for bit on every platform (a fused multiply-add or an x87 register
 * would move a point). The error e of a site is split with the weights
 * 7 (ahead), 3 (behind-below), 5 (below), 1 (ahead-below) over the targets
 * that exist, each share floor(e * w / wsum) except the last existing
 * target's, which takes the remainder: the dither conserves mass exactly
 * (but for the last row's share below in the leaking variant of 1.1).
 */
#include <string.h>

#include "codec/grid_dither.h"

static int64_t floor_div(int64_t a, int64_t b) /* b > 0 */
{
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* floor(a / 16) without a division or a branch (the interior sites' common
 * case: the sign of the error is a coin toss, which a branch would
 * mispredict half the time). Every supported compiler shifts signed values
 * arithmetically; the portable form is the fallback. */
static inline int64_t floor_div16(int64_t a)
{
#if (-1 >> 1) == -1
    return a >> 4;
#else
    return a / 16 - (int64_t)(a % 16 < 0);
#endif
}

/* Interpolation taps of one axis (grid_dither.h). */
static erdp_grid_taps axis_taps(uint32_t i, uint32_t log2b, uint32_t cells)
{
    int64_t b2 = (int64_t)2 << log2b, num = 2 * (int64_t)i + 1 - ((int64_t)1 << log2b);
    int64_t c = floor_div(num, b2), r = num - c * b2;
    erdp_grid_taps t;
    t.c0 = c < 0 ? 0 : (uint32_t)c;
    t.c1 = c + 1 >= (int64_t)cells ? cells - 1 : (uint32_t)(c + 1);
    if (c < 0)
        t.c1 = 0;
    t.w0 = b2 - r;
    t.w1 = r;
    return t;
}

void erdp_grid_work_free(erdp_grid_work *wk, const erd_allocator *a)
{
    erdp_free(a, wk->xt);
    erdp_free(a, wk->rowd);
    erdp_free(a, wk->e0);
    erdp_free(a, wk->e1);
    erdp_free(a, wk->site);
}

erd_status erdp_grid_work_alloc(erdp_grid_work *wk, const erdp_grid *g, uint32_t w,
                             const erd_allocator *a)
{
    uint32_t x;
    wk->xt = erdp_malloc_array(a, w, sizeof *wk->xt);
    wk->rowd = erdp_malloc_array(a, g->gw, sizeof *wk->rowd);
    wk->e0 = erdp_malloc_array(a, (size_t)w + 2, sizeof *wk->e0);
    wk->e1 = erdp_malloc_array(a, (size_t)w + 2, sizeof *wk->e1);
    wk->site = erdp_malloc_array(a, w, sizeof *wk->site);
    if (wk->xt == NULL || wk->rowd == NULL || wk->e0 == NULL || wk->e1 == NULL ||
        wk->site == NULL) {
        erdp_grid_work_free(wk, a);
        return ERD_E_NOMEM;
    }
    for (x = 0; x < w; x++)
        wk->xt[x] = axis_taps(x, g->log2b, g->gw);
    return ERD_OK;
}

void erdp_grid_work_row(const erdp_grid *g, uint32_t y, erdp_grid_work *wk)
{
    erdp_grid_taps t = axis_taps(y, g->log2b, g->gh);
    int64_t *rowd = wk->rowd;
    const uint8_t *l0 = g->level + (size_t)t.c0 * g->gw, *l1 = g->level + (size_t)t.c1 * g->gw;
    uint32_t c;
    for (c = 0; c < g->gw; c++)
        rowd[c] = t.w0 * erdp_grid_level_density(l0[c]) + t.w1 * erdp_grid_level_density(l1[c]);
}

/* The site densities of the row last given to erdp_grid_work_row into
 * wk->site[0..w): erdp_grid_work_site of every site, stepped instead of
 * multiplied. Between two cell centres the taps stay and the weights move
 * by 2 per site (w0 - 2, w1 + 2: r grows by 2 until it wraps at 2B), so the
 * density moves by 2 (rowd[c1] - rowd[c0]); w0 = 2B - r is odd (r has the
 * parity of 2i + 1 - B), and the taps last (w0 + 1) / 2 sites. */
static void work_sites(const erdp_grid_work *wk, uint32_t w)
{
    const erdp_grid_taps *xt = wk->xt;
    const int64_t *rowd = wk->rowd;
    int64_t *sd = wk->site;
    uint32_t x = 0;
    while (x < w) {
        const erdp_grid_taps *t = &xt[x];
        int64_t r0 = rowd[t->c0], r1 = rowd[t->c1], d = t->w0 * r0 + t->w1 * r1;
        int64_t step = 2 * (r1 - r0);
        uint32_t run = (uint32_t)((t->w0 + 1) / 2), k;
        if (run > w - x)
            run = w - x;
        for (k = 0; k < run; k++, d += step)
            sd[x + k] = d;
        x += run;
    }
}

/* The error e of a border site: only the targets that exist, in the order
 * ahead, behind-below, below, ahead-below; each but the last gets
 * floor(e * weight / S), the last the rest. With `leak`, a site of the last
 * row sends floor(e * 7 / 16) ahead and the rest leaks: renormalised onto
 * the row, the residue every row above passed down turns into a row of
 * points along the bottom edge. */
static void spread_border(int64_t *cur, int64_t *next, ptrdiff_t xi, int dir, int64_t e,
                          int ahead, int behind, int below, int leak)
{
    int64_t *dst[4], wt[4], wsum = 0, given = 0;
    int n = 0, k;
    if (!below && leak) {
        if (ahead)
            cur[xi + dir] += floor_div16(e * 7);
        return;
    }
    if (ahead) {
        dst[n] = &cur[xi + dir];
        wt[n++] = 7;
    }
    if (below) {
        if (behind) {
            dst[n] = &next[xi - dir];
            wt[n++] = 3;
        }
        dst[n] = &next[xi];
        wt[n++] = 5;
        if (ahead) {
            dst[n] = &next[xi + dir];
            wt[n++] = 1;
        }
    }
    for (k = 0; k < n; k++)
        wsum += wt[k];
    for (k = 0; k + 1 < n; k++) {
        int64_t s = floor_div(e * wt[k], wsum);
        *dst[k] += s;
        given += s;
    }
    if (n > 0)
        *dst[n - 1] += e - given;
}

/* Site x of the current row, visited in direction dir: the on/off decision
 * and the error it leaves. */
static inline int64_t dither_site(uint8_t *row, uint32_t x, int64_t f, int64_t threshold,
                                  int64_t level, uint8_t taken, uint8_t mark, uint32_t *count)
{
    uint8_t site = row[x];
    int tk = (site & taken) != 0, on = tk || f >= threshold;
    site &= (uint8_t)~mark;
    if (on && !tk) {
        site |= mark;
        (*count)++;
    }
    row[x] = site;
    return on ? f - level : f;
}

#if defined(__GNUC__)
#define ERDP_UNLIKELY(x) __builtin_expect(!!(x), 0)
#else
#define ERDP_UNLIKELY(x) (x)
#endif

/* Clear `mark` in row[0..n), eight sites a word. */
static void clear_marks(uint8_t *row, uint32_t n, uint8_t mark)
{
    uint64_t keep = 0x0101010101010101ull * (uint8_t)~mark, v;
    uint32_t i;
    for (i = 0; i + 8 <= n; i += 8) {
        memcpy(&v, row + i, 8);
        v &= keep;
        memcpy(row + i, &v, 8);
    }
    for (; i < n; i++)
        row[i] &= (uint8_t)~mark;
}

#if defined(__GNUC__)
#define GD_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define GD_ALWAYS_INLINE inline
#endif

/* The interior sites of a row (positions i = 1 .. w-2 in visiting order,
 * direction dir; the row below exists): S = 16, so each share is a shift.
 * The error carried to the site ahead stays in a register instead of a
 * round trip through memory (which would sit on the one serial chain of
 * the dither, site to site), and each error of the row below is summed in
 * registers from its three contributions and stored once. The border
 * sites before and after (spread_border) work in memory, so the row below
 * is read where they added to it and written back where this stops. */
static GD_ALWAYS_INLINE uint32_t dither_interior(const erdp_grid_work *wk, uint32_t w,
                                                 uint8_t *row, int64_t *cur, int64_t *next,
                                                 int64_t threshold, int64_t level, uint8_t taken,
                                                 uint8_t mark, const int dir)
{
    const int64_t *sd = wk->site;
    /* visiting position 1: x1; the error array index is x + 1 */
    ptrdiff_t x = dir > 0 ? 1 : (ptrdiff_t)w - 2, end = dir > 0 ? (ptrdiff_t)w - 1 : 0;
    int64_t carry = 0, acc_prev = next[x - dir + 1], acc_cur = next[x + 1];
    uint32_t count = 0;
    for (; x != end; x += dir) {
        int64_t f = sd[x] + cur[x + 1] + carry, e = f, s7, s3, s5;
        /* Branches, not masks: a site is on rarely (a few per cent of the
         * sites are chosen or taken), so the predicted path carries the
         * error on with no compare or select on the site-to-site chain.
         * The row's old marks were cleared before. */
        if (ERDP_UNLIKELY(f >= threshold || (row[x] & taken) != 0)) {
            e = f - level;
            if ((row[x] & taken) == 0) {
                row[x] = (uint8_t)(row[x] | mark);
                count++;
            }
        }
        s7 = floor_div16(e * 7);
        s3 = floor_div16(e * 3);
        s5 = floor_div16(e * 5);
        carry = s7;
        next[x - dir + 1] = acc_prev + s3;
        acc_prev = acc_cur + s5;
        acc_cur = e - s7 - s3 - s5; /* next[x + dir] was 0 */
    }
    /* x is now the row's last site */
    cur[x + 1] += carry;
    next[x - dir + 1] = acc_prev;
    next[x + 1] += acc_cur;
    return count;
}

uint32_t erdp_grid_dither_pass(const erdp_grid *g, erdp_grid_work *wk, uint32_t w, uint32_t h,
                               uint8_t *map, uint8_t taken, uint8_t mark)
{
    int64_t *cur = wk->e0, *next = wk->e1, level = 2 * (int64_t)g->threshold;
    const int64_t threshold = (int64_t)g->threshold;
    uint32_t y, i, count = 0;
    memset(cur, 0, ((size_t)w + 2) * sizeof *cur);
    for (y = 0; y < h; y++) {
        int dir = (y & 1u) ? -1 : 1, below = y + 1 < h;
        uint8_t *row = map + (size_t)y * w;
        erdp_grid_work_row(g, y, wk);
        work_sites(wk, w);
        if (below && w >= 3) {
            /* the first site, the interior, the last site; the interior
             * stores every error of the row below but those the border
             * sites add to, which start at 0 */
            uint32_t xf = dir > 0 ? 0 : w - 1, xl = dir > 0 ? w - 1 : 0;
            int64_t e;
            next[xf + 1] = next[xf + 1 + dir] = next[xl + 1] = 0;
            clear_marks(row, w, mark); /* the interior's mark once it is chosen */
            e = dither_site(row, xf, wk->site[xf] + cur[xf + 1], threshold, level, taken, mark,
                            &count);
            spread_border(cur, next, (ptrdiff_t)xf + 1, dir, e, 1, 0, 1, 0);
            count += dir > 0 ? dither_interior(wk, w, row, cur, next, threshold, level, taken,
                                               mark, 1)
                             : dither_interior(wk, w, row, cur, next, threshold, level, taken,
                                               mark, -1);
            e = dither_site(row, xl, wk->site[xl] + cur[xl + 1], threshold, level, taken, mark,
                            &count);
            spread_border(cur, next, (ptrdiff_t)xl + 1, dir, e, 0, 1, 1, 0);
        } else {
            /* the last row (where the leaking variant of 1.1 differs) and
             * rows of one or two sites: every site a border site */
            memset(next, 0, ((size_t)w + 2) * sizeof *next);
            for (i = 0; i < w; i++) {
                uint32_t x = dir > 0 ? i : w - 1 - i;
                ptrdiff_t xi = (ptrdiff_t)x + 1;
                int64_t e = dither_site(row, x, wk->site[x] + cur[xi], threshold, level, taken,
                                        mark, &count);
                spread_border(cur, next, xi, dir, e, i + 1 < w, i > 0, below,
                              g->leak != 0);
            }
        }
        {
            int64_t *s = cur;
            cur = next;
            next = s;
        }
    }
    return count;
}

erd_status erdp_grid_work_begin(const erdp_grid *g, uint32_t w, uint32_t h, const uint8_t *map,
                                uint8_t taken, uint8_t mark, const erd_allocator *a,
                                erdp_grid_work *wk)
{
    if (!erdp_grid_fits(g, w, h) || map == NULL || a == NULL || mark == 0 ||
        (taken & mark) != 0 || w > UINT32_MAX - 2)
        return ERD_E_INVALID_ARG;
    return erdp_grid_work_alloc(wk, g, w, a);
}

erd_status erdp_grid_dither(const erdp_grid *g, uint32_t w, uint32_t h, uint8_t *map,
                            uint8_t taken, uint8_t mark, const erd_allocator *a,
                            uint32_t *count)
{
    erdp_grid_work wk;
    erd_status st = count == NULL ? ERD_E_INVALID_ARG
                                  : erdp_grid_work_begin(g, w, h, map, taken, mark, a, &wk);
    if (st != ERD_OK)
        return st;
    *count = erdp_grid_dither_pass(g, &wk, w, h, map, taken, mark);
    erdp_grid_work_free(&wk, a);
    return ERD_OK;
}
