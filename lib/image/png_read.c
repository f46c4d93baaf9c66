/* PNG reader through libpng. libpng reports errors by longjmp, so all
 * decoding happens in one guarded function whose resources live in a
 * caller-owned struct; the caller frees them on every path. */
#include "erd_config.h"
#include "image/image_io.h"

#if ERD_HAVE_PNG

#include <setjmp.h>
#include <string.h>

#include "image/png_common.h"

typedef struct png_reader {
    erdp_png_base base; /* first: libpng's error and memory pointer */
    const erdp_read_ctx *ctx;
    const uint8_t *data;
    size_t size, pos;
    png_structp png;
    png_infop info;
    uint8_t *raw;       /* one raw row, or every row of an interlaced image */
    png_bytep *rowptr;  /* row pointers into raw (interlaced only) */
    erd_image *img;
    uint16_t lut[256][4]; /* palette index -> the pixel of the colour model */
    int ctype, depth, spp;  /* spp: samples a pixel has in the file */
    uint32_t model, out;    /* channels of the colour model and of the image */
    uint32_t npalette;
} png_reader;

static void read_cb(png_structp png, png_bytep out, size_t n)
{
    png_reader *r = png_get_io_ptr(png);
    if (r->size - r->pos < n)
        png_error(png, "file truncated");
    memcpy(out, r->data + r->pos, n);
    r->pos += n;
}

static uint64_t be32(const uint8_t *d)
{
    return ((uint64_t)d[0] << 24) | ((uint64_t)d[1] << 16) | ((uint64_t)d[2] << 8) | d[3];
}

/* IHDR must come first (PNG 11.2.2): check what it declares before libpng
 * runs, so that absurd dimensions get ERD_E_LIMIT whatever libpng's limits
 * say, and a header whose image data cannot hold the samples it declares
 * (a few bytes claiming 16000 x 16000 at 16 bits) is refused before the
 * image is allocated. Malformed headers are left to libpng. */
static erd_status precheck_ihdr(const png_reader *r)
{
    static const uint8_t channels[7] = {1, 0, 3, 1, 2, 0, 4}; /* by colour type; 0: invalid */
    const uint8_t *d = r->data;
    uint64_t w, h, depth, spp, idat = 0, need, work, rowbytes;
    uint32_t kept;
    size_t pos;
    erd_status st;
    if (r->size < 33 || memcmp(d + 12, "IHDR", 4) != 0)
        return ERD_OK; /* libpng reports the malformed file */
    w = be32(d + 16);
    h = be32(d + 20);
    st = erdp_read_check_size(r->ctx, "PNG", w, h);
    if (st != ERD_OK)
        return st;
    depth = d[24];
    spp = d[25] < 7 ? channels[d[25]] : 0;
    if (spp == 0 || depth < 1 || depth > 16)
        return ERD_OK;
    /* the reader's row buffer: one byte per sample below 8 bits, 2 at 16;
     * every row at once for an interlaced image */
    rowbytes = w * spp * (depth == 16 ? 2u : 1u);
    work = d[28] != 0 ? rowbytes * h + h * sizeof(void *) : rowbytes;
    /* a palette's channels are known once PLTE and tRNS are read: decode()
     * checks again then */
    kept = d[25] == PNG_COLOR_TYPE_PALETTE ? 1u : erdp_read_channels(r->ctx, (uint32_t)spp);
    st = erdp_read_check_memory(r->ctx, "PNG", w, h, kept, work);
    if (st != ERD_OK)
        return st;
    /* The IDAT chunks present (a truncated chunk counts what is there). */
    for (pos = 8; r->size - pos >= 8;) {
        uint64_t len = be32(d + pos), room = r->size - pos - 8;
        if (memcmp(d + pos + 4, "IDAT", 4) == 0)
            idat += len < room ? len : room;
        if (memcmp(d + pos + 4, "IEND", 4) == 0 || len + 4 > room)
            break;
        pos += 12 + (size_t)len;
    }
    need = (w * h * spp * depth) / 8u; /* the samples alone, without filter bytes */
    return erdp_read_check_data(r->ctx, "PNG", w, h, need, idat, ERDP_DEFLATE_MAX_RATIO);
}

/* A palette whose entries are all grey gives grey, else RGB; tRNS adds
 * alpha (entries it does not cover are opaque). */
static erd_status setup_palette(png_reader *r)
{
    png_colorp pal = NULL;
    png_bytep trans = NULL;
    int n = 0, ntrans = 0, i, grey = 1;
    if (png_get_PLTE(r->png, r->info, &pal, &n) != PNG_INFO_PLTE || n <= 0 || n > 256)
        return erdp_fail(r->ctx->err, ERD_E_FORMAT, "PNG: palette image without a palette");
    if (png_get_tRNS(r->png, r->info, &trans, &ntrans, NULL) != PNG_INFO_tRNS || trans == NULL)
        ntrans = 0;
    for (i = 0; i < n; i++)
        grey &= pal[i].red == pal[i].green && pal[i].green == pal[i].blue;
    r->model = (grey ? 1u : 3u) + (ntrans > 0 ? 1u : 0u);
    for (i = 0; i < n; i++) {
        uint16_t *e = r->lut[i];
        uint16_t alpha = i < ntrans ? trans[i] : 255;
        e[0] = pal[i].red;
        if (grey) {
            e[1] = alpha;
        } else {
            e[1] = pal[i].green;
            e[2] = pal[i].blue;
            e[3] = alpha;
        }
    }
    r->npalette = (uint32_t)n;
    return ERD_OK;
}

/* Samples per pixel and the colour model of each colour type. A grey or
 * RGB image's tRNS (one transparent colour) is not turned into alpha. */
static erd_status setup_colour(png_reader *r)
{
    erd_status st = ERD_OK;
    switch (r->ctype) {
    case PNG_COLOR_TYPE_GRAY: r->spp = 1; break;
    case PNG_COLOR_TYPE_PALETTE: r->spp = 1; st = setup_palette(r); break;
    case PNG_COLOR_TYPE_GRAY_ALPHA: r->spp = 2; break;
    case PNG_COLOR_TYPE_RGB: r->spp = 3; break;
    case PNG_COLOR_TYPE_RGB_ALPHA: r->spp = 4; break;
    default:
        return erdp_fail(r->ctx->err, ERD_E_FORMAT, "PNG: colour type %d is invalid", r->ctype);
    }
    if (r->ctype != PNG_COLOR_TYPE_PALETTE)
        r->model = (uint32_t)r->spp;
    r->out = erdp_read_channels(r->ctx, r->model);
    return st;
}

/* One raw row (after libpng's packing transform) to the image's pixels. */
static erd_status convert_row(png_reader *r, const uint8_t *raw, uint16_t *dst)
{
    uint32_t x, w = r->img->width, k, s[4], p[4];
    int wide = r->depth == 16;
    for (x = 0; x < w; x++) {
        for (k = 0; k < (uint32_t)r->spp; k++) {
            size_t i = (size_t)x * (size_t)r->spp + k;
            s[k] = wide ? ((uint32_t)raw[2 * i] << 8) | raw[2 * i + 1] : raw[i];
        }
        if (r->ctype == PNG_COLOR_TYPE_PALETTE) {
            if (s[0] >= r->npalette)
                return erdp_fail(r->ctx->err, ERD_E_FORMAT,
                                 "PNG: palette index %u beyond the %u entries", s[0], r->npalette);
            for (k = 0; k < r->model; k++)
                p[k] = r->lut[s[0]][k];
            erdp_put_pixel(p, r->model, r->out, dst + (size_t)x * r->out);
        } else {
            erdp_put_pixel(s, r->model, r->out, dst + (size_t)x * r->out);
        }
    }
    return ERD_OK;
}

/* Whether x could be a scaled sample of a value with k fewer bits: it is
 * the exact rounding liberd writes (erdp_png_scale), a plain left shift, or
 * the bit replication the PNG specification also suggests. */
static int looks_scaled(uint32_t x, uint32_t s, uint32_t d)
{
    uint32_t k = d - s, v = x >> k, rep = 0, filled = 0;
    if ((x & ((1u << k) - 1u)) == 0 || x == erdp_png_scale(v, s, d))
        return 1;
    while (filled < d) {
        rep = (rep << s) | v;
        filled += s;
    }
    return x == rep >> (filled - d);
}

/* The sBIT rule of erd_image_read_memory(): true depth s; samples scaled
 * up as the PNG specification says are shifted back. Files whose samples
 * all fit s bits and are not all of a scaled form hold the true values as
 * they are (liberd's writer before it scaled, and 12-in-16-bit medical
 * data): kept. A scaled file is always recognised (its samples are all of
 * the scaled form), so liberd's own files read back exactly.
 * An erd_image has one depth for all its channels, so s is the largest
 * sBIT of the channels the image keeps: shifting by d - s then keeps every
 * channel's significant bits (under ERD_READ_TO_GREY alpha is dropped and
 * does not count, as before colour was read). */
static uint32_t sbit_depth(const png_reader *r, const png_color_8 *sig)
{
    uint32_t s;
    if (r->ctype & PNG_COLOR_MASK_COLOR) {
        s = sig->red > sig->green ? sig->red : sig->green;
        s = sig->blue > s ? sig->blue : s;
    } else {
        s = sig->gray;
    }
    if ((r->ctype & PNG_COLOR_MASK_ALPHA) && r->out == r->model && sig->alpha > s)
        s = sig->alpha;
    return s;
}

static void apply_sbit(png_reader *r)
{
    png_color_8p sig = NULL;
    uint32_t s = 0, shift, d = (uint32_t)r->depth;
    size_t i, n;
    int scaled = 1;
    erd_image *img = r->img;
    if (r->ctype == PNG_COLOR_TYPE_PALETTE ||
        png_get_sBIT(r->png, r->info, &sig) != PNG_INFO_sBIT || sig == NULL)
        return;
    s = sbit_depth(r, sig);
    if (s < 1 || s >= d)
        return;
    n = (size_t)img->width * img->height * img->channels;
    if (erdp_image_max_sample(img) <= (1u << s) - 1u)
        for (i = 0; i < n && scaled; i++)
            scaled = looks_scaled(img->data[i], s, d);
    if (scaled) {
        shift = d - s;
        for (i = 0; i < n; i++)
            img->data[i] = (uint16_t)(img->data[i] >> shift);
    }
    img->bits = s;
}

static erd_status decode(png_reader *r)
{
    png_uint_32 w, h, y;
    int interlace, passes, bits;
    size_t rowbytes, want, total;
    erd_status st;

    if (setjmp(png_jmpbuf(r->png)))
        return erdp_png_status(&r->base, ERD_E_FORMAT); /* libpng raised an error */
    png_set_read_fn(r->png, r, read_cb);
    png_set_user_limits(r->png, ERD_MAX_DIMENSION, ERD_MAX_DIMENSION);
    png_set_chunk_cache_max(r->png, 1000);
    png_set_chunk_malloc_max(r->png, (png_alloc_size_t)8 << 20);
    png_read_info(r->png, r->info);
    png_get_IHDR(r->png, r->info, &w, &h, &r->depth, &r->ctype, &interlace, NULL, NULL);
    st = erdp_read_check_size(r->ctx, "PNG", w, h);
    if (st != ERD_OK)
        return st;
    st = setup_colour(r);
    if (st != ERD_OK)
        return st;
    if (r->depth < 8)
        png_set_packing(r->png); /* one byte per sample, values not scaled */
    passes = png_set_interlace_handling(r->png);
    png_read_update_info(r->png, r->info);
    rowbytes = png_get_rowbytes(r->png, r->info);
    want = (size_t)w * (size_t)r->spp * (r->depth == 16 ? 2u : 1u);
    if (rowbytes != want)
        return erdp_fail(r->ctx->err, ERD_E_INTERNAL, "PNG: row is %zu bytes, expected %zu",
                         rowbytes, want);
    st = erdp_read_check_memory(r->ctx, "PNG", w, h, r->out,
                                passes > 1 ? (uint64_t)rowbytes * h + (uint64_t)h * sizeof(void *)
                                           : rowbytes);
    if (st != ERD_OK)
        return st;
    bits = r->ctype == PNG_COLOR_TYPE_PALETTE ? 8 : r->depth;
    st = erd_image_create(w, h, r->out, (uint32_t)bits, &r->ctx->alloc, &r->img);
    if (st != ERD_OK)
        return erdp_fail(r->ctx->err, st, "PNG: cannot create a %ux%u image", (unsigned)w,
                         (unsigned)h);
    if (passes > 1) {
        if (erdp_mul_overflow(rowbytes, h, &total))
            return erdp_fail(r->ctx->err, ERD_E_LIMIT, "PNG: image too large for memory");
        r->raw = erdp_malloc(&r->ctx->alloc, total);
        r->rowptr = erdp_malloc_array(&r->ctx->alloc, h, sizeof *r->rowptr);
        if (r->raw == NULL || r->rowptr == NULL)
            return erdp_fail(r->ctx->err, ERD_E_NOMEM, "PNG: no memory for the rows");
        for (y = 0; y < h; y++)
            r->rowptr[y] = r->raw + (size_t)y * rowbytes;
        png_read_image(r->png, r->rowptr);
        for (y = 0; y < h && st == ERD_OK; y++)
            st = convert_row(r, r->rowptr[y], r->img->data + (size_t)y * w * r->out);
    } else {
        r->raw = erdp_malloc(&r->ctx->alloc, rowbytes);
        if (r->raw == NULL)
            return erdp_fail(r->ctx->err, ERD_E_NOMEM, "PNG: no memory for a row");
        for (y = 0; y < h && st == ERD_OK; y++) {
            png_read_row(r->png, r->raw, NULL);
            st = convert_row(r, r->raw, r->img->data + (size_t)y * w * r->out);
        }
    }
    if (st != ERD_OK)
        return st;
    /* Read to IEND so that truncated files and bad CRCs are reported. */
    png_read_end(r->png, NULL);
    apply_sbit(r);
    return ERD_OK;
}

erd_status erdp_read_png(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out)
{
    png_reader r;
    erd_status st;

    memset(&r, 0, sizeof r);
    r.base.alloc = &ctx->alloc;
    r.ctx = ctx;
    r.data = data;
    r.size = size;
    st = precheck_ihdr(&r);
    if (st != ERD_OK)
        return st;
    r.png = png_create_read_struct_2(PNG_LIBPNG_VER_STRING, &r.base, erdp_png_error_cb,
                                     erdp_png_warning_cb, &r.base, erdp_png_alloc_cb,
                                     erdp_png_free_cb);
    if (r.png != NULL)
        r.info = png_create_info_struct(r.png);
    if (r.png == NULL || r.info == NULL) {
        png_destroy_read_struct(&r.png, NULL, NULL);
        return erdp_fail(ctx->err, ERD_E_NOMEM, "PNG: cannot create the libpng reader");
    }
    st = decode(&r);
    png_destroy_read_struct(&r.png, &r.info, NULL);
    erdp_free(&ctx->alloc, r.rowptr);
    erdp_free(&ctx->alloc, r.raw);
    if (st != ERD_OK) {
        erd_image_destroy(r.img);
        if (r.base.msg[0] != '\0')
            erdp_fail(ctx->err, st, "PNG: %s", r.base.msg);
        return st;
    }
    *out = r.img;
    return ERD_OK;
}

#else /* !ERD_HAVE_PNG */

erd_status erdp_read_png(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out)
{
    (void)data;
    (void)size;
    (void)out;
    return erdp_fail(ctx->err, ERD_E_UNSUPPORTED, "liberd was built without PNG support");
}

#endif
