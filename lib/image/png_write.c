/* PNG writer through libpng: grey, grey+alpha, RGB or RGBA at the smallest
 * PNG depth holding the image's bits (grey has 1/2/4/8/16, the others 8 and
 * 16), with sBIT and the samples scaled to the full range of that depth
 * when the two differ (PNG specification 12.5: a viewer shows a 12-bit
 * image as it is, a reader that knows sBIT shifts the true values back
 * out). */
#include "erd_config.h"
#include "image/image_io.h"

#if ERD_HAVE_PNG

#include <setjmp.h>
#include <string.h>

#include "image/png_common.h"

/* zlib's Z_RLE (3 since zlib 1.2.0), without needing zlib's header. */
#ifdef Z_RLE
#define ERDP_Z_RLE Z_RLE
#else
#define ERDP_Z_RLE 3
#endif

typedef struct png_writer {
    erdp_png_base base; /* first: libpng's error and memory pointer */
    const erd_image *img;
    erd_buffer *out;
    png_structp png;
    png_infop info;
    uint8_t *row;
    int depth;
} png_writer;

static void write_cb(png_structp png, png_bytep data, size_t n)
{
    png_writer *w = png_get_io_ptr(png);
    if (erdp_buffer_append(w->out, data, n) != ERD_OK) {
        w->base.nomem = 1;
        png_error(png, "cannot grow the output buffer");
    }
}

static void flush_cb(png_structp png)
{
    (void)png; /* memory output: nothing to flush */
}

static int png_depth_for(uint32_t bits, uint32_t channels)
{
    if (channels > 1)
        return bits <= 8 ? 8 : 16;
    return bits <= 1 ? 1 : bits <= 2 ? 2 : bits <= 4 ? 4 : bits <= 8 ? 8 : 16;
}

static int png_colour_type(uint32_t channels)
{
    static const int types[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                 PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    return types[channels];
}

/* The sample stored for value v of a `bits`-bit image at PNG depth d:
 * round(v * (2^d - 1) / (2^bits - 1)), halves up. v comes back exactly as
 * stored >> (d - bits): the stored value lies in [v << (d - bits),
 * (v + 1) << (d - bits)), because the factor is 2^(d - bits) plus less than
 * 2^(d - bits) / v. */
uint32_t erdp_png_scale(uint32_t v, uint32_t bits, uint32_t d)
{
    uint64_t in = (1u << bits) - 1u, top = (1u << d) - 1u;
    if (bits == d)
        return v;
    return (uint32_t)((2u * (uint64_t)v * top + in) / (2u * in));
}

/* Pack one image row MSB first (depth < 8, grey only), as bytes, or
 * big-endian pairs, each sample scaled to the depth. */
static void pack_row(const png_writer *w, const uint16_t *src, uint8_t *dst, size_t rowbytes)
{
    size_t i, n = (size_t)w->img->width * w->img->channels;
    uint32_t bits = w->img->bits, d = (uint32_t)w->depth;
    memset(dst, 0, rowbytes);
    for (i = 0; i < n; i++) {
        uint32_t v = erdp_png_scale(src[i], bits, d);
        if (d == 16) {
            dst[2 * i] = (uint8_t)(v >> 8);
            dst[2 * i + 1] = (uint8_t)v;
        } else if (d == 8) {
            dst[i] = (uint8_t)v;
        } else {
            uint32_t per = 8u / d, slot = (uint32_t)(i % per);
            dst[i / per] |= (uint8_t)(v << (8u - d * (slot + 1)));
        }
    }
}

static erd_status encode(png_writer *w)
{
    const erd_image *img = w->img;
    png_color_8 sig;
    size_t rowbytes;
    uint32_t y;

    if (setjmp(png_jmpbuf(w->png)))
        return erdp_png_status(&w->base, ERD_E_INTERNAL);
    png_set_write_fn(w->png, w, write_cb, flush_cb);
    png_set_IHDR(w->png, w->info, img->width, img->height, w->depth,
                 png_colour_type(img->channels), PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if ((uint32_t)w->depth != img->bits) {
        /* every channel has the image's depth; libpng writes the fields
         * the colour type has */
        memset(&sig, 0, sizeof sig);
        sig.gray = sig.red = sig.green = sig.blue = (png_byte)img->bits;
        if (img->channels == 2 || img->channels == 4)
            sig.alpha = (png_byte)img->bits;
        png_set_sBIT(w->png, w->info, &sig);
    }
    /* Paeth on every row and zlib's run-length strategy: on liberd's
     * decoded images (piecewise linear, so Paeth predicts them nearly
     * exactly) and on photographs alike, smaller files than libpng's
     * defaults (adaptive filters, deflate level 6: lena at 2 % 93,355 ->
     * 91,860 bytes; the lena photograph 167,370 -> 155,729) for about a
     * quarter of the instructions (108.9 -> 29.2 M on lena at 2 %). The
     * level does not matter to Z_RLE. */
    png_set_filter(w->png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_compression_strategy(w->png, ERDP_Z_RLE);
    png_write_info(w->png, w->info);
    rowbytes = png_get_rowbytes(w->png, w->info);
    w->row = erdp_malloc(w->base.alloc, rowbytes);
    if (w->row == NULL)
        return ERD_E_NOMEM;
    for (y = 0; y < img->height; y++) {
        pack_row(w, img->data + (size_t)y * img->width * img->channels, w->row, rowbytes);
        png_write_row(w->png, w->row);
    }
    png_write_end(w->png, NULL);
    return ERD_OK;
}

erd_status erdp_write_png(const erd_image *img, erd_buffer *out, erd_error *err)
{
    png_writer w;
    erd_status st;

    memset(&w, 0, sizeof w);
    w.base.alloc = &img->alloc;
    w.img = img;
    w.out = out;
    w.depth = png_depth_for(img->bits, img->channels);
    w.png = png_create_write_struct_2(PNG_LIBPNG_VER_STRING, &w.base, erdp_png_error_cb,
                                      erdp_png_warning_cb, &w.base, erdp_png_alloc_cb,
                                      erdp_png_free_cb);
    if (w.png != NULL)
        w.info = png_create_info_struct(w.png);
    if (w.png == NULL || w.info == NULL) {
        png_destroy_write_struct(&w.png, NULL);
        return erdp_fail(err, ERD_E_NOMEM, "PNG: cannot create the libpng writer");
    }
    st = encode(&w);
    png_destroy_write_struct(&w.png, &w.info);
    erdp_free(w.base.alloc, w.row);
    if (st != ERD_OK) {
        if (w.base.msg[0] != '\0')
            return erdp_fail(err, st, "PNG: %s", w.base.msg);
        return erdp_fail(err, st, "PNG: encoding failed");
    }
    return ERD_OK;
}

#else /* !ERD_HAVE_PNG */

erd_status erdp_write_png(const erd_image *img, erd_buffer *out, erd_error *err)
{
    (void)img;
    (void)out;
    return erdp_fail(err, ERD_E_UNSUPPORTED, "liberd was built without PNG support");
}

#endif
