/* Image readers: options, format detection by content, limits, and the
 * path reader that loads a file into memory for the codecs. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "image/image_io.h"

void erd_read_options_init(erd_read_options *options)
{
    if (options == NULL)
        return;
    memset(options, 0, sizeof *options);
    options->size = sizeof *options;
    options->flags = 0;
    options->max_pixels = ERD_READ_DEFAULT_MAX_PIXELS;
    options->max_bytes = ERD_READ_DEFAULT_MAX_BYTES;
    options->alloc = NULL;
}

erd_status erd_image_detect_format(const void *data, size_t size, erd_image_format *format)
{
    static const uint8_t png_sig[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    const uint8_t *d = data;
    if ((data == NULL && size > 0) || format == NULL)
        return ERD_E_INVALID_ARG;
    if (size >= 8 && memcmp(d, png_sig, 8) == 0) {
        *format = ERD_FORMAT_PNG;
        return ERD_OK;
    }
    /* Classic TIFF (42) and BigTIFF (43), either byte order. */
    if (size >= 4 && ((d[0] == 'I' && d[1] == 'I' && (d[2] == 42 || d[2] == 43) && d[3] == 0) ||
                      (d[0] == 'M' && d[1] == 'M' && d[2] == 0 && (d[3] == 42 || d[3] == 43)))) {
        *format = ERD_FORMAT_TIFF;
        return ERD_OK;
    }
    /* Any Netpbm magic: the reader refuses the kinds it does not read
     * (PBM) with ERD_E_UNSUPPORTED rather than "unknown format". */
    if (size >= 2 && d[0] == 'P' && d[1] >= '1' && d[1] <= '7') {
        *format = d[1] == '3' || d[1] == '6' || d[1] == '7' ? ERD_FORMAT_PPM : ERD_FORMAT_PGM;
        return ERD_OK;
    }
    return ERD_E_FORMAT;
}

erd_status erdp_read_check_size(const erdp_read_ctx *ctx, const char *what,
                                uint64_t width, uint64_t height)
{
    if (width == 0 || height == 0)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: zero width or height (%llux%llu)", what,
                         (unsigned long long)width, (unsigned long long)height);
    if (width > ERD_MAX_DIMENSION || height > ERD_MAX_DIMENSION)
        return erdp_fail(ctx->err, ERD_E_LIMIT, "%s: %llux%llu exceeds the largest size %ux%u",
                         what, (unsigned long long)width, (unsigned long long)height,
                         ERD_MAX_DIMENSION, ERD_MAX_DIMENSION);
    /* Both factors are <= 65535 here, so the product cannot overflow. */
    if (width * height > ctx->max_pixels)
        return erdp_fail(ctx->err, ERD_E_LIMIT, "%s: %llux%llu is more than %llu pixels", what,
                         (unsigned long long)width, (unsigned long long)height,
                         (unsigned long long)ctx->max_pixels);
    return ERD_OK;
}

static uint64_t sat_add(uint64_t a, uint64_t b)
{
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

erd_status erdp_read_check_memory(const erdp_read_ctx *ctx, const char *what, uint64_t width,
                                  uint64_t height, uint32_t channels, uint64_t work)
{
    /* width, height <= 65535 and channels <= 4: the image's bytes fit 2^35 */
    uint64_t need = sat_add(sat_add(width * height * channels * 2u, work), ctx->held);
    if (need > ctx->max_bytes)
        return erdp_fail(ctx->err, ERD_E_LIMIT,
                         "%s: %llux%llu needs %llu bytes, more than the limit of %llu "
                         "(erd_read_options.max_bytes)",
                         what, (unsigned long long)width, (unsigned long long)height,
                         (unsigned long long)need, (unsigned long long)ctx->max_bytes);
    return ERD_OK;
}

erd_status erdp_read_check_data(const erdp_read_ctx *ctx, const char *what, uint64_t width,
                                uint64_t height, uint64_t need, uint64_t coded, uint64_t ratio)
{
    /* a little slack for the coder's own framing */
    uint64_t most = coded > (UINT64_MAX - 4096u) / (ratio ? ratio : 1u)
                        ? UINT64_MAX
                        : coded * ratio + 4096u;
    if (ratio != 0 && need > most)
        return erdp_fail(ctx->err, ERD_E_FORMAT,
                         "%s: truncated: %llu bytes of image data cannot hold the %llu bytes "
                         "of a %llux%llu image",
                         what, (unsigned long long)coded, (unsigned long long)need,
                         (unsigned long long)width, (unsigned long long)height);
    return ERD_OK;
}

uint32_t erdp_bits_for_max(uint32_t maxval)
{
    uint32_t bits = 1;
    while (bits < 32 && (maxval >> bits) != 0)
        bits++;
    return bits;
}

static erd_status resolve_options(const erd_read_options *o, erd_error *err, erdp_read_ctx *ctx)
{
    erd_read_options use;
    erd_status st;
    erd_read_options_init(&use);
    /* Every field exists since version 0.1, so its layout is the minimum. */
    if (o != NULL && erdp_options_read(&use, sizeof use, o, sizeof use) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "erd_read_options.size is %zu or unknown fields are set; call "
                         "erd_read_options_init()", o->size);
    o = &use;
    if (o->flags & ~(uint32_t)ERD_READ_TO_GREY)
        return erdp_fail(err, ERD_E_INVALID_ARG, "unknown reader flags 0x%x",
                         (unsigned)(o->flags & ~(uint32_t)ERD_READ_TO_GREY));
    if (o->max_pixels == 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "max_pixels is 0");
    if (o->max_bytes == 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "max_bytes is 0");
    st = erdp_allocator_resolve(o->alloc, &ctx->alloc);
    if (st != ERD_OK)
        return erdp_fail(err, st, "incomplete allocator");
    ctx->flags = o->flags;
    ctx->max_pixels = o->max_pixels;
    ctx->max_bytes = o->max_bytes;
    ctx->held = 0;
    ctx->err = err;
    return ERD_OK;
}

static erd_status read_detected(erd_image_format fmt, const uint8_t *data, size_t size,
                                const erdp_read_ctx *ctx, erd_image **out)
{
    switch (fmt) {
    case ERD_FORMAT_PNG: return erdp_read_png(data, size, ctx, out);
    case ERD_FORMAT_TIFF: return erdp_read_tiff(data, size, ctx, out);
    case ERD_FORMAT_PGM:
    case ERD_FORMAT_PPM: return erdp_read_pnm(data, size, ctx, out);
    case ERD_FORMAT_AUTO: break;
    }
    return erdp_fail(ctx->err, ERD_E_INTERNAL, "format detection returned AUTO");
}

erd_status erd_image_read_memory(const void *data, size_t size, const erd_read_options *options,
                                 erd_image **out, erd_error *err)
{
    erdp_read_ctx ctx;
    erd_image_format fmt;
    erd_status st;
    if ((data == NULL && size > 0) || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL data or output");
    st = resolve_options(options, err, &ctx);
    if (st != ERD_OK)
        return st;
    if (size == 0)
        return erdp_fail(err, ERD_E_FORMAT, "empty input");
    if (erd_image_detect_format(data, size, &fmt) != ERD_OK)
        return erdp_fail(err, ERD_E_FORMAT, "not a PNG, TIFF or PGM file (unknown signature)");
    return read_detected(fmt, data, size, &ctx, out);
}

/* Load a whole file through the caller's allocator, at most `limit` bytes. */
static erd_status slurp(FILE *f, uint64_t limit, erd_buffer *b, erd_error *err)
{
    uint8_t chunk[65536];
    size_t n;
    erd_status st;
    for (;;) {
        n = fread(chunk, 1, sizeof chunk, f);
        if (n > 0) {
            if ((uint64_t)b->size + n > limit)
                return erdp_fail(err, ERD_E_LIMIT,
                                 "file is larger than %llu bytes (erd_read_options.max_bytes)",
                                 (unsigned long long)limit);
            st = erdp_buffer_append(b, chunk, n);
            if (st != ERD_OK)
                return erdp_fail(err, st, "cannot hold the file in memory");
        }
        if (n < sizeof chunk) {
            if (ferror(f))
                return erdp_fail(err, ERD_E_IO, "read error: %s", strerror(errno));
            return ERD_OK; /* end of file: the loop ends because files are finite or limited */
        }
    }
}

erd_status erd_image_read_file(const char *path, const erd_read_options *options,
                               erd_image **out, erd_error *err)
{
    erdp_read_ctx ctx;
    erd_buffer b;
    FILE *f;
    erd_status st;
    if (path == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL path or output");
    st = resolve_options(options, err, &ctx);
    if (st != ERD_OK)
        return st;
    f = fopen(path, "rb");
    if (f == NULL)
        return erdp_fail(err, ERD_E_IO, "cannot open: %s", strerror(errno));
    st = erd_buffer_init(&b, &ctx.alloc);
    /* The copy of the file counts against max_bytes; the limit also bounds
     * reading an endless file such as /dev/zero. */
    if (st == ERD_OK)
        st = slurp(f, ctx.max_bytes, &b, err);
    fclose(f);
    if (st == ERD_OK) {
        erd_image_format fmt;
        ctx.held = b.size;
        if (b.size == 0)
            st = erdp_fail(err, ERD_E_FORMAT, "empty input");
        else if (erd_image_detect_format(b.data, b.size, &fmt) != ERD_OK)
            st = erdp_fail(err, ERD_E_FORMAT, "not a PNG, TIFF or PGM file (unknown signature)");
        else
            st = read_detected(fmt, b.data, b.size, &ctx, out);
    }
    erd_buffer_free(&b);
    return st;
}
