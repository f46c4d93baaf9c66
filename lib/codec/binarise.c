/* Exp-Golomb and signed-residual binarisation: models and decoding. */
#include "codec/binarise.h"

void erdp_eg_init(erdp_eg *m)
{
    erdp_bits_init(m->pre, ERDP_EG_CTX);
    erdp_bits_init(&m->suf[0][0], 16 * ERDP_EG_SUF);
}

void erdp_signed_init(erdp_signed *m)
{
    erdp_bits_init(&m->zero, 1);
    erdp_bits_init(&m->sign, 1);
    erdp_eg_init(&m->mag);
}

unsigned erdp_bit_width(uint32_t max)
{
    unsigned n = 0;
    while (max != 0) {
        n++;
        max >>= 1;
    }
    return n;
}

uint32_t erdp_get_bits(erdp_rc_dec *d, unsigned n)
{
    uint32_t v = 0;
    while (n > 0) {
        v = (v << 1) | (uint32_t)erdp_rc_get_bypass(d);
        n--;
    }
    return v;
}

int erdp_get_eg(erdp_rc_dec *d, erdp_eg *m, uint32_t max, uint32_t *v)
{
    /* v + 1 <= max + 1 has at most nmax + 1 bits (nmax = floor(log2(max +
     * 1))), so n <= nmax: n > nmax exactly when (max + 1) >> n is 0,
     * checked as the prefix grows (it is short; nmax would take a loop). */
    unsigned n = 0, i;
    uint64_t w;
    while (erdp_rc_get(d, erdp_eg_prefix_ctx(m, n))) {
        n++;
        if ((((uint64_t)max + 1) >> n) == 0)
            return -1;
    }
    w = 1;
    for (i = 0; i < n; i++) {
        erdp_bit *c = erdp_eg_suffix_ctx(m, n, i);
        w = (w << 1) | (uint64_t)(c != NULL ? erdp_rc_get(d, c) : erdp_rc_get_bypass(d));
    }
    if (w - 1 > max)
        return -1;
    *v = (uint32_t)(w - 1);
    return 0;
}

int erdp_get_signed(erdp_rc_dec *d, erdp_signed *m, int32_t lo, int32_t hi, int32_t *r)
{
    int neg;
    uint32_t mag, lim;
    if (erdp_rc_get(d, &m->zero)) {
        *r = 0;
        return 0;
    }
    neg = erdp_rc_get(d, &m->sign);
    lim = neg ? (uint32_t)(-(int64_t)lo) : (uint32_t)hi;
    if (lim == 0)
        return -1;
    if (erdp_get_eg(d, &m->mag, lim - 1, &mag) != 0)
        return -1;
    *r = neg ? -(int32_t)(mag + 1) : (int32_t)(mag + 1);
    return 0;
}
