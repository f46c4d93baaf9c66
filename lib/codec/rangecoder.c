/* Carry-less binary arithmetic decoder and the adaptive models; see
 * rangecoder.h and formats/erd.md. */
#include "codec/rangecoder.h"

void erdp_bits_init(erdp_bit *m, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++) {
        m[i].p = 32768;
        m[i].n = 0;
    }
}

void erdp_rc_dec_init(erdp_rc_dec *d, const uint8_t *buf, size_t len)
{
    int i;
    d->buf = buf;
    d->len = len;
    d->pos = 0;
    d->x1 = 0;
    d->x2 = 0xFFFFFFFFu;
    d->x = 0;
    for (i = 0; i < 4; i++)
        d->x = (d->x << 8) | erdp_rc_next_byte(d);
}

int erdp_rc_dec_overrun(const erdp_rc_dec *d)
{
    return d->pos > d->len + 3;
}

int erdp_rc_dec_exact(const erdp_rc_dec *d)
{
    return d->len >= 1 && d->pos == d->len + 3;
}

size_t erdp_rc_dec_tell(const erdp_rc_dec *d)
{
    return d->pos >= 3 ? d->pos - 3 : 0;
}
