/*
 * The .erd entropy coder: one adaptive binary arithmetic coder, carry-less,
 * with 32-bit bounds and 16-bit probabilities (formats/erd.md, "Coder").
 *
 * Encoder and decoder keep the interval [x1, x2]. A decision with model
 * probability p (of a 1, in 1/65536) splits it at
 *     xmid = x1 + floor((x2 - x1) * p / 65536)
 * a 1 keeps [x1, xmid], a 0 keeps [xmid + 1, x2]. While x1 and x2 share their
 * top byte it is emitted (decoder: a byte is shifted in) and both bounds
 * shift left by 8, x2 filling with 0xFF. The encoder flushes the top byte of
 * x1; the decoder starts from the first 4 bytes and reads 0xFF past the end.
 * A well-formed stream of n bytes leaves the decoder having read exactly
 * n + 3 bytes; anything else is a format error.
 */
#ifndef ERDP_RANGECODER_H
#define ERDP_RANGECODER_H

#include <stddef.h>
#include <stdint.h>

#include "erd.h"

/* The encoder half lives in encode/range_encoder.h: a decoder never links it. */

/* An adaptive binary context: p = P(bit = 1) in 1/65536 (1..65535) and the
 * number of updates so far (saturating), which sets the adaptation speed. */
typedef struct erdp_bit {
    uint16_t p;
    uint8_t n;
} erdp_bit;

/* Largest adaptation shift (slowest adaptation), reached after ERDP_BIT_NMAX updates. */
#define ERDP_BIT_SHIFT_MAX 7
#define ERDP_BIT_NMAX 126

void erdp_bits_init(erdp_bit *m, size_t count);

/* Adaptation shift after n updates: floor(log2(n + 2)), capped at
 * ERDP_BIT_SHIFT_MAX, so the first updates behave like a count-based
 * estimator and later ones like an exponential moving average with weight
 * 1/128 (slow enough for the rare events of the occupancy map). */
static const uint8_t erdp_bit_shift_table[ERDP_BIT_NMAX + 1] = {
    1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3, 3, 3, 4, 4,
    4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5,
    5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5,
    5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 6, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6,
    6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 6, 7,
};

/* p stays in 1..65535: an increase adds less than the gap to 65536 and a
 * decrease removes less than p itself (shift >= 1). */
static inline void erdp_bit_update(erdp_bit *m, int bit)
{
    unsigned s = erdp_bit_shift_table[m->n];
    if (bit)
        m->p = (uint16_t)(m->p + ((65536u - m->p) >> s));
    else
        m->p = (uint16_t)(m->p - (m->p >> s));
    if (m->n < ERDP_BIT_NMAX)
        m->n++;
}

static inline uint32_t erdp_rc_split(uint32_t x1, uint32_t x2, uint32_t p)
{
    return x1 + (uint32_t)(((uint64_t)(x2 - x1) * p) >> 16);
}

typedef struct erdp_rc_dec {
    uint32_t x1, x2, x;
    const uint8_t *buf;
    size_t len;
    size_t pos; /* bytes read, pad bytes included; saturates at len + 4 */
} erdp_rc_dec;

void erdp_rc_dec_init(erdp_rc_dec *d, const uint8_t *buf, size_t len);

/* The decoder's per-decision steps are inline: they run for every site of
 * the occupancy map. Past the end the pad byte 0xFF is fed; memory beyond
 * buf[len - 1] is never read. */
static inline uint8_t erdp_rc_next_byte(erdp_rc_dec *d)
{
    uint8_t b = d->pos < d->len ? d->buf[d->pos] : 0xFFu;
    if (d->pos < d->len + 4)
        d->pos++;
    return b;
}

static inline int erdp_rc_decode(erdp_rc_dec *d, uint32_t p)
{
    uint32_t xmid = erdp_rc_split(d->x1, d->x2, p);
    int bit = d->x <= xmid;
    if (bit)
        d->x2 = xmid;
    else
        d->x1 = xmid + 1;
    while (((d->x1 ^ d->x2) & 0xFF000000u) == 0) {
        d->x1 <<= 8;
        d->x2 = (d->x2 << 8) | 0xFFu;
        d->x = (d->x << 8) | erdp_rc_next_byte(d);
    }
    return bit;
}

static inline int erdp_rc_get(erdp_rc_dec *d, erdp_bit *m)
{
    int bit = erdp_rc_decode(d, m->p);
    erdp_bit_update(m, bit);
    return bit;
}

static inline int erdp_rc_get_bypass(erdp_rc_dec *d)
{
    return erdp_rc_decode(d, 32768u);
}
/* 1 once the decoder has read beyond the pad it may legitimately use. */
int erdp_rc_dec_overrun(const erdp_rc_dec *d);
/* 1 when the stream was consumed exactly (pos == len + 3, len >= 1). */
int erdp_rc_dec_exact(const erdp_rc_dec *d);
/* Bytes of the stream consumed so far (for section statistics). */
size_t erdp_rc_dec_tell(const erdp_rc_dec *d);

#endif
