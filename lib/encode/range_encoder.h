/*
 * The encoder half of the .erd entropy coder (formats/erd.md, "Coder" and
 * "Integers"): the binary arithmetic encoder and the binarisation of
 * integers onto it. The models and the decoder are in codec/rangecoder.h
 * and codec/binarise.h, which both sides share.
 */
#ifndef ERDP_ENCODE_RANGE_ENCODER_H
#define ERDP_ENCODE_RANGE_ENCODER_H

#include "codec/binarise.h"

typedef struct erdp_rc_enc {
    uint32_t x1, x2;
    erd_buffer *out;
    erd_status status; /* sticky: first allocation failure */
} erdp_rc_enc;

/* Append the coded stream to `out` (already initialised). */
void erdp_rc_enc_init(erdp_rc_enc *e, erd_buffer *out);
void erdp_rc_put(erdp_rc_enc *e, erdp_bit *m, int bit);
/* A bit with fixed probability 1/2 (no model). */
void erdp_rc_put_bypass(erdp_rc_enc *e, int bit);
/* Emit the flush byte; returns the sticky status. */
erd_status erdp_rc_enc_finish(erdp_rc_enc *e);

void erdp_put_eg(erdp_rc_enc *e, erdp_eg *m, uint32_t v);
void erdp_put_signed(erdp_rc_enc *e, erdp_signed *m, int32_t r);
/* n bypass bits of v, most significant first (n <= 32). */
void erdp_put_bits(erdp_rc_enc *e, uint32_t v, unsigned n);

#endif
