/* Private interface between the image reader/writer dispatch and the
 * per-format codecs. Every codec reads from memory and writes to an
 * erd_buffer; the path functions wrap these. */
#ifndef ERDP_IMAGE_IO_H
#define ERDP_IMAGE_IO_H

#include "image/image_impl.h"

/* What a reader needs besides the bytes: resolved options. */
typedef struct erdp_read_ctx {
    erd_allocator alloc;
    uint32_t flags;      /* ERD_READ_* */
    uint64_t max_pixels; /* >= 1 */
    uint64_t max_bytes;  /* >= 1 */
    uint64_t held;       /* bytes the caller holds for the reader (erd_image_read_file's copy of the file) */
    erd_error *err;      /* optional */
} erdp_read_ctx;

/* Zero dimensions -> ERD_E_FORMAT; above ERD_MAX_DIMENSION or more than
 * ctx->max_pixels pixels -> ERD_E_LIMIT. `what` names the format. */
erd_status erdp_read_check_size(const erdp_read_ctx *ctx, const char *what,
                                uint64_t width, uint64_t height);

/* Before a reader allocates a w x h image of `channels` (2 bytes a sample)
 * and `work` bytes of its own buffers: that, plus ctx->held, must fit
 * ctx->max_bytes, else ERD_E_LIMIT. w and h passed erdp_read_check_size. */
erd_status erdp_read_check_memory(const erdp_read_ctx *ctx, const char *what, uint64_t width,
                                  uint64_t height, uint32_t channels, uint64_t work);

/* Before a reader allocates anything of the image's size: `coded` bytes of
 * image data that expand at most `ratio` times (deflate: 1032) must be able
 * to hold the `need` bytes of samples the header declares, else the file
 * is truncated or lies about its size: ERD_E_FORMAT. ratio 0: no bound
 * known (the check passes). */
erd_status erdp_read_check_data(const erdp_read_ctx *ctx, const char *what, uint64_t width,
                                uint64_t height, uint64_t need, uint64_t coded, uint64_t ratio);

/* The largest expansion of a deflate (zlib) stream: 258 bytes from a
 * 1-bit length and a 1-bit distance code. */
#define ERDP_DEFLATE_MAX_RATIO 1032u

/* BT.709 luma, integer-exact (see ERD_READ_TO_GREY); inputs <= 65535. */
static inline uint16_t erdp_luma709(uint32_t r, uint32_t g, uint32_t b)
{
    return (uint16_t)((2126u * r + 7152u * g + 722u * b + 5000u) / 10000u);
}

/* Every reader meets the same four colour models, named by the channels a
 * pixel has once palettes are expanded and unused samples dropped: 1 grey,
 * 2 grey+alpha, 3 RGB, 4 RGBA. The image gets them all, or one grey
 * channel under ERD_READ_TO_GREY. */
static inline uint32_t erdp_read_channels(const erdp_read_ctx *ctx, uint32_t model)
{
    return (ctx->flags & ERD_READ_TO_GREY) ? 1u : model;
}

/* Store a pixel of `model` channels (s[0..model-1]) as `out` channels,
 * out = erdp_read_channels(model): a copy, or the grey of one channel
 * (luma of RGB; alpha dropped, never composited). */
static inline void erdp_put_pixel(const uint32_t *s, uint32_t model, uint32_t out, uint16_t *dst)
{
    uint32_t c;
    if (out == 1 && model >= 3) {
        dst[0] = erdp_luma709(s[0], s[1], s[2]);
        return;
    }
    for (c = 0; c < out; c++)
        dst[c] = (uint16_t)s[c];
}

/* Smallest depth that holds 0..maxval: ceil(log2(maxval + 1)), maxval >= 1. */
uint32_t erdp_bits_for_max(uint32_t maxval);

/* Largest sample of an image (0 for an all-zero image). */
uint32_t erdp_image_max_sample(const erd_image *img);

/* Writers check that every sample fits the image's bits. */
erd_status erdp_write_check(const erd_image *img, const char *what, erd_error *err);

/* PNG sample scaling (png_write.c): value v of a `bits`-bit image stored
 * at PNG depth d >= bits, round(v * (2^d - 1) / (2^bits - 1)); the identity
 * when bits == d. The reader inverts it with a right shift. */
uint32_t erdp_png_scale(uint32_t v, uint32_t bits, uint32_t d);

/* Per-format codecs. Readers: `data` holds `size` >= 1 bytes whose signature
 * matched. Writers append to an initialised buffer; on error they restore
 * out->size. Without the library a codec returns ERD_E_UNSUPPORTED. */
erd_status erdp_read_png(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out);
erd_status erdp_read_tiff(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                          erd_image **out);
erd_status erdp_read_pnm(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out);
erd_status erdp_write_png(const erd_image *img, erd_buffer *out, erd_error *err);
erd_status erdp_write_tiff(const erd_image *img, erd_buffer *out, erd_error *err);
erd_status erdp_write_pgm(const erd_image *img, erd_buffer *out, erd_error *err);
erd_status erdp_write_ppm(const erd_image *img, erd_buffer *out, erd_error *err);

#endif
