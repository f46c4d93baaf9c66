/* Netpbm writers: PGM (binary P5) for grey, PPM (binary P6) for RGB and
 * PAM (P7) for grey+alpha and RGBA; maxval 2^bits - 1, so the samples are
 * stored as they are, big-endian above 8 bits. ERD_FORMAT_PPM takes every
 * model and writes grey as PGM. */
#include <stdio.h>

#include "image/image_io.h"

/* The header, then every sample in the image's order, which is Netpbm's. */
static erd_status write_raster(const erd_image *img, const char *what, const char *header,
                               size_t hlen, erd_buffer *out, erd_error *err)
{
    size_t base = out->size, count, bps = img->bits > 8 ? 2 : 1, i, bytes;
    uint8_t *p;
    erd_status st;
    if (erdp_mul_overflow((size_t)img->width * img->height, img->channels, &count) ||
        erdp_mul_overflow(count, bps, &bytes) || erdp_add_overflow(bytes, hlen, &bytes))
        return erdp_fail(err, ERD_E_LIMIT, "%s: image too large for memory", what);
    st = erdp_buffer_reserve(out, bytes);
    if (st != ERD_OK)
        return erdp_fail(err, st, "%s: cannot grow the output buffer", what);
    p = out->data + base;
    for (i = 0; i < hlen; i++)
        *p++ = (uint8_t)header[i];
    for (i = 0; i < count; i++) {
        if (bps == 2)
            *p++ = (uint8_t)(img->data[i] >> 8);
        *p++ = (uint8_t)img->data[i];
    }
    out->size = base + bytes;
    return ERD_OK;
}

static erd_status finish(const erd_image *img, const char *what, const char *header, int n,
                         size_t cap, erd_buffer *out, erd_error *err)
{
    if (n <= 0 || (size_t)n >= cap)
        return erdp_fail(err, ERD_E_INTERNAL, "%s: header formatting failed", what);
    return write_raster(img, what, header, (size_t)n, out, err);
}

erd_status erdp_write_pgm(const erd_image *img, erd_buffer *out, erd_error *err)
{
    char header[64];
    int n = snprintf(header, sizeof header, "P5\n%u %u\n%u\n", img->width, img->height,
                     (1u << img->bits) - 1u);
    return finish(img, "PGM", header, n, sizeof header, out, err);
}

erd_status erdp_write_ppm(const erd_image *img, erd_buffer *out, erd_error *err)
{
    static const char *const tuple[] = {"", "GRAYSCALE", "GRAYSCALE_ALPHA", "RGB", "RGB_ALPHA"};
    char header[160];
    uint32_t maxval = (1u << img->bits) - 1u;
    int n;
    /* P6 and P5 are the forms every PPM reader knows (Netpbm's read PGM as
     * PPM); only PAM holds alpha. */
    if (img->channels == 1)
        return erdp_write_pgm(img, out, err);
    if (img->channels == 3)
        n = snprintf(header, sizeof header, "P6\n%u %u\n%u\n", img->width, img->height, maxval);
    else
        n = snprintf(header, sizeof header,
                     "P7\nWIDTH %u\nHEIGHT %u\nDEPTH %u\nMAXVAL %u\nTUPLTYPE %s\nENDHDR\n",
                     img->width, img->height, img->channels, maxval, tuple[img->channels]);
    return finish(img, img->channels == 3 ? "PPM" : "PAM", header, n, sizeof header, out, err);
}
