/* PGM reader (Netpbm P2 plain and P5 binary). maxval sets the depth; the
 * sample values are kept as they are. */
#include "image/image_io.h"

typedef struct pgm_cursor {
    const uint8_t *d;
    size_t n, pos;
} pgm_cursor;

static int is_space(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* Skip whitespace and '#' comments (to the end of the line). */
static void skip_space(pgm_cursor *c)
{
    while (c->pos < c->n) {
        if (is_space(c->d[c->pos])) {
            c->pos++;
        } else if (c->d[c->pos] == '#') {
            while (c->pos < c->n && c->d[c->pos] != '\n' && c->d[c->pos] != '\r')
                c->pos++;
        } else {
            break;
        }
    }
}

/* Parse a decimal number; values above `cap` are clamped to cap + 1 so the
 * caller can report them without overflowing. 0 on success. */
static int read_uint(pgm_cursor *c, uint32_t cap, uint32_t *out)
{
    uint64_t v = 0;
    size_t start;
    skip_space(c);
    start = c->pos;
    while (c->pos < c->n && c->d[c->pos] >= '0' && c->d[c->pos] <= '9') {
        v = v * 10 + (uint64_t)(c->d[c->pos] - '0');
        if (v > cap)
            v = (uint64_t)cap + 1;
        c->pos++;
    }
    if (c->pos == start)
        return -1;
    /* A number must end at whitespace, a comment or the end of the data. */
    if (c->pos < c->n && !is_space(c->d[c->pos]) && c->d[c->pos] != '#')
        return -1;
    *out = (uint32_t)v;
    return 0;
}

static erd_status read_raster_plain(pgm_cursor *c, const erdp_read_ctx *ctx, uint32_t maxval,
                                    uint16_t *px, size_t count)
{
    size_t i;
    uint32_t v;
    for (i = 0; i < count; i++) {
        if (read_uint(c, 65535, &v) != 0)
            return erdp_fail(ctx->err, ERD_E_FORMAT,
                             "PGM: sample %zu of %zu is missing or not a number", i, count);
        if (v > maxval)
            return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: sample %zu is %u, above maxval %u",
                             i, v, maxval);
        px[i] = (uint16_t)v;
    }
    return ERD_OK;
}

static erd_status read_raster_binary(pgm_cursor *c, const erdp_read_ctx *ctx, uint32_t maxval,
                                     uint16_t *px, size_t count)
{
    size_t bps = maxval > 255 ? 2 : 1, i;
    const uint8_t *s;
    uint32_t v;
    /* count * bps cannot overflow: the image buffer of count uint16 exists. */
    if (c->n - c->pos < count * bps)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: raster truncated (%zu of %zu bytes)",
                         c->n - c->pos, count * bps);
    s = c->d + c->pos;
    for (i = 0; i < count; i++) {
        v = bps == 2 ? ((uint32_t)s[2 * i] << 8) | s[2 * i + 1] : s[i];
        if (v > maxval)
            return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: sample %zu is %u, above maxval %u",
                             i, v, maxval);
        px[i] = (uint16_t)v;
    }
    return ERD_OK;
}

erd_status erdp_read_pgm(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out)
{
    pgm_cursor c = {data, size, 2};
    uint32_t w, h, maxval;
    int plain;
    erd_image *img;
    erd_status st;

    if (size < 2 || data[0] != 'P')
        return erdp_fail(ctx->err, ERD_E_FORMAT, "not a PGM file");
    if (data[1] != '2' && data[1] != '5')
        return erdp_fail(ctx->err, ERD_E_UNSUPPORTED,
                         "Netpbm P%c files are not read; only PGM (P2, P5)", data[1]);
    plain = data[1] == '2';
    if (size < 3 || !is_space(data[2]))
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: no whitespace after the magic number");
    if (read_uint(&c, UINT32_MAX - 1, &w) != 0 || read_uint(&c, UINT32_MAX - 1, &h) != 0)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: header truncated or malformed (size)");
    if (read_uint(&c, 65535, &maxval) != 0)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: header truncated or malformed (maxval)");
    if (maxval == 0 || maxval > 65535)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: maxval must be 1..65535");
    st = erdp_read_check_size(ctx, "PGM", w, h);
    if (st != ERD_OK)
        return st;
    /* Exactly one whitespace byte separates the header from a P5 raster. */
    if (c.pos >= c.n || !is_space(c.d[c.pos]))
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PGM: header truncated after maxval");
    c.pos++;
    /* The raster must be there before the image is allocated: P5 holds 1 or
     * 2 bytes a sample, P2 at least a digit and a separator (but the last). */
    st = erdp_read_check_memory(ctx, "PGM", w, h, 0);
    if (st == ERD_OK)
        st = erdp_read_check_data(ctx, "PGM", w, h,
                                  (uint64_t)w * h * (plain ? 2u : maxval > 255 ? 2u : 1u) -
                                      (plain ? 1u : 0u),
                                  c.n - c.pos, 1);
    if (st != ERD_OK)
        return st;
    st = erd_image_create(w, h, 1, erdp_bits_for_max(maxval), &ctx->alloc, &img);
    if (st != ERD_OK)
        return erdp_fail(ctx->err, st, "PGM: cannot create a %ux%u image", w, h);
    st = (plain ? read_raster_plain : read_raster_binary)(&c, ctx, maxval, img->data,
                                                          (size_t)w * h);
    if (st != ERD_OK) {
        erd_image_destroy(img);
        return st;
    }
    *out = img;
    return ERD_OK;
}
