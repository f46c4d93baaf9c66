/* Netpbm reader: PGM (P2 plain, P5 binary), PPM (P3 plain, P6 binary) and
 * PAM (P7). maxval sets the depth; the sample values are kept as they are. */
#include <string.h>

#include "image/image_io.h"

typedef struct pnm_cursor {
    const uint8_t *d;
    size_t n, pos;
} pnm_cursor;

/* What a header declares. */
typedef struct pnm_header {
    const char *what; /* "PGM", "PPM" or "PAM", for messages */
    uint32_t w, h, depth, maxval;
    int plain;        /* samples as decimal text (P2, P3) */
} pnm_header;

static int is_space(uint8_t c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/* Skip whitespace and '#' comments (to the end of the line). */
static void skip_space(pnm_cursor *c)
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
static int read_uint(pnm_cursor *c, uint32_t cap, uint32_t *out)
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

/* P2, P3, P5, P6: width, height, maxval, then one whitespace byte before
 * the raster. */
static erd_status read_classic_header(pnm_cursor *c, const erdp_read_ctx *ctx, pnm_header *hd)
{
    if (c->n < 3 || !is_space(c->d[2]))
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: no whitespace after the magic number",
                         hd->what);
    if (read_uint(c, UINT32_MAX - 1, &hd->w) != 0 || read_uint(c, UINT32_MAX - 1, &hd->h) != 0)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: header truncated or malformed (size)",
                         hd->what);
    if (read_uint(c, 65535, &hd->maxval) != 0)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: header truncated or malformed (maxval)",
                         hd->what);
    /* Exactly one whitespace byte separates the header from a binary raster. */
    if (c->pos >= c->n || !is_space(c->d[c->pos]))
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: header truncated after maxval", hd->what);
    c->pos++;
    return ERD_OK;
}

/* The PAM tuple types liberd reads, with the depth each needs. */
static uint32_t tuple_depth(const uint8_t *s, size_t n)
{
    static const struct {
        const char *name;
        uint32_t depth;
    } types[] = {{"GRAYSCALE", 1},     {"BLACKANDWHITE", 1}, {"GRAYSCALE_ALPHA", 2},
                 {"BLACKANDWHITE_ALPHA", 2}, {"RGB", 3},     {"RGB_ALPHA", 4}};
    size_t i;
    for (i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strlen(types[i].name) == n && memcmp(types[i].name, s, n) == 0)
            return types[i].depth;
    return 0;
}

/* P7: "KEY value" lines up to ENDHDR and its newline. Without TUPLTYPE,
 * DEPTH 1..4 is taken as grey, grey+alpha, RGB, RGBA. */
static erd_status read_pam_header(pnm_cursor *c, const erdp_read_ctx *ctx, pnm_header *hd)
{
    uint32_t seen = 0, tdepth = 0, *field;
    int have_type = 0;
    if (c->n < 3 || c->d[2] != '\n')
        return erdp_fail(ctx->err, ERD_E_FORMAT, "PAM: no newline after P7");
    c->pos = 3;
    for (;;) {
        size_t k;
        skip_space(c);
        k = c->pos;
        while (c->pos < c->n && !is_space(c->d[c->pos]))
            c->pos++;
        if (c->pos == k)
            return erdp_fail(ctx->err, ERD_E_FORMAT, "PAM: header truncated (no ENDHDR)");
        if (c->pos - k == 6 && memcmp(c->d + k, "ENDHDR", 6) == 0) {
            while (c->pos < c->n && c->d[c->pos] != '\n' && is_space(c->d[c->pos]))
                c->pos++;
            if (c->pos >= c->n || c->d[c->pos] != '\n')
                return erdp_fail(ctx->err, ERD_E_FORMAT, "PAM: no newline after ENDHDR");
            c->pos++; /* the raster follows the newline */
            break;
        }
        if (c->pos - k == 8 && memcmp(c->d + k, "TUPLTYPE", 8) == 0) {
            size_t v, e;
            while (c->pos < c->n && c->d[c->pos] != '\n' && is_space(c->d[c->pos]))
                c->pos++;
            v = c->pos;
            while (c->pos < c->n && c->d[c->pos] != '\n' && c->d[c->pos] != '\r')
                c->pos++;
            for (e = c->pos; e > v && is_space(c->d[e - 1]); e--)
                ;
            tdepth = tuple_depth(c->d + v, e - v);
            if (tdepth == 0 || have_type)
                return erdp_fail(ctx->err, ERD_E_UNSUPPORTED,
                                 "PAM: tuple type \"%.*s\" (GRAYSCALE, GRAYSCALE_ALPHA, RGB and "
                                 "RGB_ALPHA are read)",
                                 (int)(e - v > 40 ? 40 : e - v), (const char *)c->d + v);
            have_type = 1;
            continue;
        }
        field = c->pos - k == 5 && memcmp(c->d + k, "WIDTH", 5) == 0    ? &hd->w
                : c->pos - k == 6 && memcmp(c->d + k, "HEIGHT", 6) == 0 ? &hd->h
                : c->pos - k == 5 && memcmp(c->d + k, "DEPTH", 5) == 0  ? &hd->depth
                : c->pos - k == 6 && memcmp(c->d + k, "MAXVAL", 6) == 0 ? &hd->maxval
                                                                        : NULL;
        if (field == NULL)
            return erdp_fail(ctx->err, ERD_E_FORMAT, "PAM: unknown header line \"%.*s\"",
                             (int)(c->pos - k > 20 ? 20 : c->pos - k), (const char *)c->d + k);
        if (read_uint(c, field == &hd->maxval ? 65535 : UINT32_MAX - 1, field) != 0)
            return erdp_fail(ctx->err, ERD_E_FORMAT, "PAM: malformed %.*s", (int)(c->pos - k),
                             (const char *)c->d + k);
        seen |= field == &hd->w ? 1u : field == &hd->h ? 2u : field == &hd->depth ? 4u : 8u;
    }
    if (seen != 15u)
        return erdp_fail(ctx->err, ERD_E_FORMAT,
                         "PAM: WIDTH, HEIGHT, DEPTH and MAXVAL are all required");
    if (have_type ? hd->depth != tdepth : hd->depth < 1 || hd->depth > 4)
        return erdp_fail(ctx->err, have_type ? ERD_E_FORMAT : ERD_E_UNSUPPORTED,
                         "PAM: depth %u %s", hd->depth,
                         have_type ? "does not match the tuple type" : "(1..4 are read)");
    return ERD_OK;
}

/* One sample of the raster, checked against maxval; i counts samples. */
static erd_status next_sample(pnm_cursor *c, const erdp_read_ctx *ctx, const pnm_header *hd,
                              size_t i, size_t count, uint32_t *v)
{
    if (hd->plain) {
        if (read_uint(c, 65535, v) != 0)
            return erdp_fail(ctx->err, ERD_E_FORMAT,
                             "%s: sample %zu of %zu is missing or not a number", hd->what, i,
                             count);
    } else if (hd->maxval > 255) {
        *v = ((uint32_t)c->d[c->pos] << 8) | c->d[c->pos + 1];
        c->pos += 2;
    } else {
        *v = c->d[c->pos++];
    }
    if (*v > hd->maxval)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: sample %zu is %u, above maxval %u",
                         hd->what, i, *v, hd->maxval);
    return ERD_OK;
}

static erd_status read_raster(pnm_cursor *c, const erdp_read_ctx *ctx, const pnm_header *hd,
                              erd_image *img)
{
    size_t npix = (size_t)hd->w * hd->h, count = npix * hd->depth, i;
    size_t bytes = count * (hd->maxval > 255 ? 2u : 1u); /* the image of count uint16 exists */
    uint32_t k, s[4];
    erd_status st;
    if (!hd->plain && c->n - c->pos < bytes)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: raster truncated (%zu of %zu bytes)",
                         hd->what, c->n - c->pos, bytes);
    for (i = 0; i < npix; i++) {
        for (k = 0; k < hd->depth; k++) {
            st = next_sample(c, ctx, hd, i * hd->depth + k, count, &s[k]);
            if (st != ERD_OK)
                return st;
        }
        erdp_put_pixel(s, hd->depth, img->channels, img->data + i * img->channels);
    }
    return ERD_OK;
}

erd_status erdp_read_pnm(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                         erd_image **out)
{
    pnm_cursor c = {data, size, 2};
    pnm_header hd;
    uint64_t per;
    erd_image *img;
    erd_status st;

    if (size < 2 || data[0] != 'P')
        return erdp_fail(ctx->err, ERD_E_FORMAT, "not a Netpbm file");
    memset(&hd, 0, sizeof hd);
    switch (data[1]) {
    case '2': case '5': hd.what = "PGM"; hd.depth = 1; break;
    case '3': case '6': hd.what = "PPM"; hd.depth = 3; break;
    case '7': hd.what = "PAM"; break;
    default:
        return erdp_fail(ctx->err, ERD_E_UNSUPPORTED,
                         "Netpbm P%c files are not read; only PGM (P2, P5), PPM (P3, P6) and "
                         "PAM (P7)",
                         data[1]);
    }
    hd.plain = data[1] == '2' || data[1] == '3';
    st = data[1] == '7' ? read_pam_header(&c, ctx, &hd) : read_classic_header(&c, ctx, &hd);
    if (st != ERD_OK)
        return st;
    if (hd.maxval == 0 || hd.maxval > 65535)
        return erdp_fail(ctx->err, ERD_E_FORMAT, "%s: maxval must be 1..65535", hd.what);
    st = erdp_read_check_size(ctx, hd.what, hd.w, hd.h);
    if (st != ERD_OK)
        return st;
    /* The raster must be there before the image is allocated: a binary
     * raster holds 1 or 2 bytes a sample, a plain one at least a digit and
     * a separator (but the last). */
    per = hd.plain ? 2u : hd.maxval > 255 ? 2u : 1u;
    st = erdp_read_check_memory(ctx, hd.what, hd.w, hd.h, erdp_read_channels(ctx, hd.depth), 0);
    if (st == ERD_OK)
        st = erdp_read_check_data(ctx, hd.what, hd.w, hd.h,
                                  (uint64_t)hd.w * hd.h * hd.depth * per - (hd.plain ? 1u : 0u),
                                  c.n - c.pos, 1);
    if (st != ERD_OK)
        return st;
    st = erd_image_create(hd.w, hd.h, erdp_read_channels(ctx, hd.depth),
                          erdp_bits_for_max(hd.maxval), &ctx->alloc, &img);
    if (st != ERD_OK)
        return erdp_fail(ctx->err, st, "%s: cannot create a %ux%u image", hd.what, hd.w, hd.h);
    st = read_raster(&c, ctx, &hd, img);
    if (st != ERD_OK) {
        erd_image_destroy(img);
        return st;
    }
    *out = img;
    return ERD_OK;
}
