/*
 * Binarisation of integers for the .erd coder (formats/erd.md, "Integers").
 *
 * Unsigned v >= 0 is coded as order-0 exp-Golomb of v + 1: with
 * n = floor(log2(v + 1)), n "1" decisions and one "0" (the prefix; decision i
 * uses context pre[min(i, ERDP_EG_CTX - 1)]), then the n low bits of v + 1,
 * most significant first: suffix bit j (j = 0 is the most significant) uses
 * the adaptive context suf[min(n, 15)][j] for j < ERDP_EG_SUF, later ones
 * are bypass bits.
 *
 * A signed residual r is a zero flag (1 = zero), then for r != 0 a sign bit
 * (1 = negative) and |r| - 1 as exp-Golomb, each with its own model.
 */
#ifndef ERDP_BINARISE_H
#define ERDP_BINARISE_H

#include "codec/rangecoder.h"

#define ERDP_EG_CTX 24
#define ERDP_EG_SUF 3

typedef struct erdp_eg {
    erdp_bit pre[ERDP_EG_CTX];
    erdp_bit suf[16][ERDP_EG_SUF];
} erdp_eg;

typedef struct erdp_signed {
    erdp_bit zero, sign;
    erdp_eg mag;
} erdp_signed;

/* Context of prefix decision i and of suffix bit j of an n-bit suffix
 * (NULL: a bypass bit). */
static inline erdp_bit *erdp_eg_prefix_ctx(erdp_eg *m, unsigned i)
{
    return &m->pre[i < ERDP_EG_CTX ? i : ERDP_EG_CTX - 1];
}

static inline erdp_bit *erdp_eg_suffix_ctx(erdp_eg *m, unsigned n, unsigned j)
{
    return j < ERDP_EG_SUF ? &m->suf[n < 16 ? n : 15][j] : NULL;
}

void erdp_eg_init(erdp_eg *m);
void erdp_signed_init(erdp_signed *m);

/* Decode into *v; return 0, or -1 when the value would exceed `max` (the
 * prefix is abandoned as soon as no value <= max can follow). */
int erdp_get_eg(erdp_rc_dec *d, erdp_eg *m, uint32_t max, uint32_t *v);
/* Decode a residual in [lo, hi] (lo <= 0 <= hi); -1 when out of range. */
int erdp_get_signed(erdp_rc_dec *d, erdp_signed *m, int32_t lo, int32_t hi, int32_t *r);
uint32_t erdp_get_bits(erdp_rc_dec *d, unsigned n);

/* Bits needed to write 0..max (0 for max == 0). */
unsigned erdp_bit_width(uint32_t max);

#endif
