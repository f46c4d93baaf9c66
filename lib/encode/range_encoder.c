/* The binary arithmetic encoder and the binarisation of integers onto it;
 * see range_encoder.h and formats/erd.md. */
#include "encode/range_encoder.h"
#include "util/util.h"

void erdp_rc_enc_init(erdp_rc_enc *e, erd_buffer *out)
{
    e->x1 = 0;
    e->x2 = 0xFFFFFFFFu;
    e->out = out;
    e->status = ERD_OK;
}

static void put_byte(erdp_rc_enc *e, uint8_t byte)
{
    erd_buffer *b = e->out;
    if (e->status != ERD_OK)
        return;
    if (b->size == b->capacity) {
        erd_status st = erdp_buffer_reserve(b, 4096);
        if (st != ERD_OK) {
            e->status = st;
            return;
        }
    }
    b->data[b->size++] = byte;
}

static void enc_code(erdp_rc_enc *e, uint32_t p, int bit)
{
    uint32_t xmid = erdp_rc_split(e->x1, e->x2, p);
    if (bit)
        e->x2 = xmid;
    else
        e->x1 = xmid + 1;
    while (((e->x1 ^ e->x2) & 0xFF000000u) == 0) {
        put_byte(e, (uint8_t)(e->x2 >> 24));
        e->x1 <<= 8;
        e->x2 = (e->x2 << 8) | 0xFFu;
    }
}

void erdp_rc_put(erdp_rc_enc *e, erdp_bit *m, int bit)
{
    enc_code(e, m->p, bit != 0);
    erdp_bit_update(m, bit != 0);
}

void erdp_rc_put_bypass(erdp_rc_enc *e, int bit)
{
    enc_code(e, 32768u, bit != 0);
}

erd_status erdp_rc_enc_finish(erdp_rc_enc *e)
{
    /* x1's top byte followed by 0xFF padding lies in [x1, x2], because x2's
     * top byte is larger than x1's after renormalisation. */
    put_byte(e, (uint8_t)(e->x1 >> 24));
    return e->status;
}

void erdp_put_bits(erdp_rc_enc *e, uint32_t v, unsigned n)
{
    while (n > 0) {
        n--;
        erdp_rc_put_bypass(e, (int)((v >> n) & 1u));
    }
}

void erdp_put_eg(erdp_rc_enc *e, erdp_eg *m, uint32_t v)
{
    uint64_t w = (uint64_t)v + 1;
    unsigned n = 0, i;
    while ((w >> (n + 1)) != 0)
        n++;
    for (i = 0; i < n; i++)
        erdp_rc_put(e, erdp_eg_prefix_ctx(m, i), 1);
    erdp_rc_put(e, erdp_eg_prefix_ctx(m, n), 0);
    for (i = 0; i < n; i++) {
        int bit = (int)((w >> (n - 1 - i)) & 1u);
        erdp_bit *c = erdp_eg_suffix_ctx(m, n, i);
        if (c != NULL)
            erdp_rc_put(e, c, bit);
        else
            erdp_rc_put_bypass(e, bit);
    }
}

void erdp_put_signed(erdp_rc_enc *e, erdp_signed *m, int32_t r)
{
    erdp_rc_put(e, &m->zero, r == 0);
    if (r == 0)
        return;
    erdp_rc_put(e, &m->sign, r < 0);
    erdp_put_eg(e, &m->mag, (uint32_t)(r < 0 ? -(int64_t)r : r) - 1u);
}
