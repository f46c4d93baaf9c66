/* R, G, B <-> Y, Co, Cg (colour.h). */
#include "model/colour.h"

double erdp_colour_weight(uint32_t channels, uint32_t c)
{
    return channels >= 3 && c == 1 ? 2.0 / 3.0 : 1.0;
}

uint16_t erdp_colour_neutral(uint32_t channels, uint32_t c, uint32_t bits)
{
    uint32_t maxv = (1u << bits) - 1u;
    if ((channels == 2 && c == 1) || (channels == 4 && c == 3))
        return (uint16_t)maxv;                  /* alpha: opaque */
    if (channels >= 3 && (c == 1 || c == 2))
        return (uint16_t)(1u << (bits - 1));    /* Co, Cg: no colour */
    return 0;
}

void erdp_colour_forward(const uint16_t *samples, size_t npix, uint32_t channels,
                         uint32_t bits, uint16_t *planes)
{
    int32_t maxv = (int32_t)((1u << bits) - 1u), half = (int32_t)(1u << (bits - 1));
    int32_t bias = 4 * half; /* 2^(bits+1): keeps the shifted sums non-negative */
    size_t i;
    uint32_t c;
    if (channels < 3) {
        for (i = 0; i < npix; i++)
            for (c = 0; c < channels; c++)
                planes[c * npix + i] = samples[i * channels + c];
        return;
    }
    for (i = 0; i < npix; i++) {
        const uint16_t *p = samples + i * channels;
        int32_t r = p[0], g = p[1], b = p[2], co, cg;
        /* nearest integers of (R + 2G + B)/4, (R - B)/2 + h, (2G - R - B)/4 + h */
        co = ((r - b + 1 + bias) >> 1) - half;     /* bias / 2 = 2h */
        cg = (2 * g - r - b + 2 + bias) >> 2;      /* bias / 4 = h */
        planes[i] = (uint16_t)((r + 2 * g + b + 2) >> 2);
        planes[npix + i] = (uint16_t)(co > maxv ? maxv : co);
        planes[2 * npix + i] = (uint16_t)(cg > maxv ? maxv : cg);
        if (channels == 4)
            planes[3 * npix + i] = p[3];
    }
}

#if defined(__SSE2__)
#include <emmintrin.h>

/* Pixels [0, n) (n a multiple of 8) of the inverse for bits <= 14, eight
 * at a time in 16-bit lanes: every intermediate lies in [-2h, M + 2h], which
 * int16 holds up to 14 bits, and the clamp is a signed min and max. */
static void inverse_sse2(const uint16_t *py, const uint16_t *pco, const uint16_t *pcg, size_t n,
                         uint32_t channels, uint32_t bits, const uint16_t *pa,
                         uint16_t *samples)
{
    const __m128i half = _mm_set1_epi16((short)(1 << (bits - 1)));
    const __m128i maxv = _mm_set1_epi16((short)((1 << bits) - 1)), zero = _mm_setzero_si128();
    size_t i;
    int k;
    for (i = 0; i < n; i += 8) {
        uint16_t r[8], g[8], b[8];
        __m128i y = _mm_loadu_si128((const __m128i *)(const void *)(py + i));
        __m128i u = _mm_sub_epi16(_mm_loadu_si128((const __m128i *)(const void *)(pco + i)), half);
        __m128i v = _mm_sub_epi16(_mm_loadu_si128((const __m128i *)(const void *)(pcg + i)), half);
        __m128i t = _mm_sub_epi16(y, v);
        __m128i gg = _mm_min_epi16(_mm_max_epi16(_mm_add_epi16(y, v), zero), maxv);
        __m128i rr = _mm_min_epi16(_mm_max_epi16(_mm_add_epi16(t, u), zero), maxv);
        __m128i bb = _mm_min_epi16(_mm_max_epi16(_mm_sub_epi16(t, u), zero), maxv);
        uint16_t *p = samples + i * channels;
        _mm_storeu_si128((__m128i *)(void *)r, rr);
        _mm_storeu_si128((__m128i *)(void *)g, gg);
        _mm_storeu_si128((__m128i *)(void *)b, bb);
        if (channels == 3) {
            for (k = 0; k < 8; k++, p += 3) {
                p[0] = r[k];
                p[1] = g[k];
                p[2] = b[k];
            }
        } else {
            for (k = 0; k < 8; k++, p += 4) {
                p[0] = r[k];
                p[1] = g[k];
                p[2] = b[k];
                p[3] = pa[i + (size_t)k];
            }
        }
    }
}
#endif

void erdp_colour_inverse(const uint16_t *planes, size_t npix, uint32_t channels,
                         uint32_t bits, uint16_t *samples)
{
    int32_t maxv = (int32_t)((1u << bits) - 1u), half = (int32_t)(1u << (bits - 1));
    const uint16_t *py = planes, *pco = planes + npix, *pcg = planes + 2 * npix;
    size_t i = 0;
    uint32_t c;
    if (channels < 3) {
        for (i = 0; i < npix; i++)
            for (c = 0; c < channels; c++)
                samples[i * channels + c] = planes[c * npix + i];
        return;
    }
#if defined(__SSE2__)
    if (bits <= 14) {
        i = npix & ~(size_t)7;
        inverse_sse2(py, pco, pcg, i, channels, bits, planes + 3 * npix, samples);
    }
#endif
    for (; i < npix; i++) {
        int32_t y = py[i], u = (int32_t)pco[i] - half, v = (int32_t)pcg[i] - half;
        int32_t g = y + v, t = y - v, r = t + u, b = t - u;
        uint16_t *p = samples + i * channels;
        r = r < 0 ? 0 : r > maxv ? maxv : r;
        g = g < 0 ? 0 : g > maxv ? maxv : g;
        b = b < 0 ? 0 : b > maxv ? maxv : b;
        p[0] = (uint16_t)r;
        p[1] = (uint16_t)g;
        p[2] = (uint16_t)b;
        if (channels == 4)
            p[3] = planes[3 * npix + i];
    }
}
