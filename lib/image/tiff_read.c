/* TIFF reader through libtiff: unsigned grey, grey+alpha, RGB, RGBA and
 * palette images at 1/2/4/8/16 bits, contiguous or separate planes, strips
 * or tiles, first directory only. */
#include "erd_config.h"
#include "image/image_io.h"

#if ERD_HAVE_TIFF

#include "image/tiff_common.h"

typedef struct tiff_reader {
    const erdp_read_ctx *ctx;
    erdp_tiff_stream *s;
    TIFF *tif;
    erd_image *img;
    erd_image *stage;    /* separate RGB planes under ERD_READ_TO_GREY, before luma */
    uint8_t *buf;        /* one strip or one tile */
    uint64_t max_alloc;  /* bound on any one buffer */
    uint32_t w, h;
    uint16_t bps, spp, photometric, planar;
    uint32_t model, out; /* channels of the colour model and of the image */
    uint32_t keep[4];    /* the file's sample for each channel of the model */
    uint32_t lut_bits;   /* palette: depth of the colour map's entries */
    uint16_t lut[256][3];
} tiff_reader;

static erd_status fail_lib(const tiff_reader *t, const char *what)
{
    if (t->s->nomem)
        return erdp_fail(t->ctx->err, ERD_E_NOMEM, "TIFF: out of memory (%s)", what);
    return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %s: %s", what,
                     t->s->msg[0] ? t->s->msg : "read failed");
}

/* Sample i of a raw row (samples packed MSB first below 8 bits; libtiff
 * has already put 16-bit samples in host byte order). */
static uint32_t sample_at(const tiff_reader *t, const uint8_t *row, size_t i)
{
    if (t->bps == 16) {
        uint16_t v;
        memcpy(&v, row + 2 * i, 2);
        return v;
    }
    if (t->bps == 8)
        return row[i];
    {
        size_t bit = i * t->bps;
        uint32_t shift = 8u - t->bps - (uint32_t)(bit & 7u);
        return ((uint32_t)row[bit >> 3] >> shift) & ((1u << t->bps) - 1u);
    }
}

/* MinIsWhite stores grey inverted; alpha is never inverted. */
static uint32_t grey_sample(const tiff_reader *t, uint32_t v, uint32_t channel)
{
    if (t->photometric == PHOTOMETRIC_MINISWHITE && channel == 0)
        return ((1u << t->bps) - 1u) - v;
    return v;
}

/* Convert `count` pixels of a raw row into the image from pixel index
 * `first` on. plane < 0: contiguous samples, every channel at once; else
 * the row holds one sample a pixel, channel `plane` of the model, written
 * to the staging image when there is one. */
static void convert_span(const tiff_reader *t, const uint8_t *row, uint32_t count, size_t first,
                         int plane)
{
    uint32_t x, c, s[4], p[4];
    if (plane >= 0) {
        erd_image *dst = t->stage != NULL ? t->stage : t->img;
        uint16_t *d = dst->data + first * dst->channels + (uint32_t)plane;
        for (x = 0; x < count; x++)
            d[(size_t)x * dst->channels] =
                (uint16_t)grey_sample(t, sample_at(t, row, x), (uint32_t)plane);
        return;
    }
    for (x = 0; x < count; x++) {
        uint16_t *d = t->img->data + (first + x) * t->out;
        /* a palette pixel is one index, whatever the model */
        uint32_t n = t->photometric == PHOTOMETRIC_PALETTE ? 1 : t->model;
        for (c = 0; c < n; c++)
            s[c] = grey_sample(t, sample_at(t, row, (size_t)x * t->spp + t->keep[c]), c);
        if (t->photometric == PHOTOMETRIC_PALETTE) {
            for (c = 0; c < t->model; c++)
                p[c] = t->lut[s[0]][c];
            erdp_put_pixel(p, t->model, t->out, d);
        } else {
            erdp_put_pixel(s, t->model, t->out, d);
        }
    }
}

static erd_status alloc_buf(tiff_reader *t, uint64_t n)
{
    if (n == 0 || n > t->max_alloc || n > SIZE_MAX)
        return erdp_fail(t->ctx->err, ERD_E_LIMIT, "TIFF: strip or tile of %llu bytes",
                         (unsigned long long)n);
    t->buf = erdp_malloc(&t->ctx->alloc, (size_t)n);
    if (t->buf == NULL)
        return erdp_fail(t->ctx->err, ERD_E_NOMEM, "TIFF: no memory for a strip or tile");
    return ERD_OK;
}

/* Read the strips of every row; `plane` as for convert_span. */
static erd_status read_strips(tiff_reader *t, int plane)
{
    uint32_t rps = 0, nstrips, s, r, rows, strip;
    uint64_t scan = TIFFScanlineSize64(t->tif);
    tmsize_t need;
    erd_status st;

    if (!TIFFGetFieldDefaulted(t->tif, TIFFTAG_ROWSPERSTRIP, &rps) || rps == 0 || rps > t->h)
        rps = t->h;
    if (scan == 0)
        return fail_lib(t, "scanline size");
    if (t->buf == NULL) {
        st = alloc_buf(t, scan * rps); /* rps <= h, scan*h bounded by max_alloc check */
        if (st != ERD_OK)
            return st;
    }
    nstrips = (uint32_t)((t->h + (uint64_t)rps - 1) / rps);
    for (s = 0; s < nstrips; s++) {
        strip = TIFFComputeStrip(t->tif, s * rps, (uint16_t)(plane < 0 ? 0 : t->keep[plane]));
        if (strip >= TIFFNumberOfStrips(t->tif))
            return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %u strips, strip %u needed",
                             (unsigned)TIFFNumberOfStrips(t->tif), (unsigned)strip);
        rows = t->h - s * rps < rps ? t->h - s * rps : rps;
        need = (tmsize_t)(scan * rows);
        if (TIFFReadEncodedStrip(t->tif, strip, t->buf, need) != need)
            return fail_lib(t, "strip");
        for (r = 0; r < rows; r++)
            convert_span(t, t->buf + (size_t)(scan * r), t->w, ((size_t)s * rps + r) * t->w,
                         plane);
    }
    return ERD_OK;
}

/* Read the tiles covering the image; `plane` as for convert_span. */
static erd_status read_tiles(tiff_reader *t, int plane)
{
    uint32_t tw = 0, th = 0, r, rows, cols;
    uint64_t tx, ty, tsize = TIFFTileSize64(t->tif), trow = TIFFTileRowSize64(t->tif);
    erd_status st;

    if (!TIFFGetField(t->tif, TIFFTAG_TILEWIDTH, &tw) ||
        !TIFFGetField(t->tif, TIFFTAG_TILELENGTH, &th) || tw == 0 || th == 0)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: tiled without tile size");
    if (tsize == 0 || trow == 0 || tsize / trow < th)
        return fail_lib(t, "tile size");
    if (t->buf == NULL) {
        st = alloc_buf(t, tsize);
        if (st != ERD_OK)
            return st;
    }
    for (ty = 0; ty < t->h; ty += th) {
        for (tx = 0; tx < t->w; tx += tw) {
            uint32_t tile = TIFFComputeTile(t->tif, (uint32_t)tx, (uint32_t)ty, 0,
                                            (uint16_t)(plane < 0 ? 0 : t->keep[plane]));
            if (tile >= TIFFNumberOfTiles(t->tif))
                return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %u tiles, tile %u needed",
                                 (unsigned)TIFFNumberOfTiles(t->tif), (unsigned)tile);
            if (TIFFReadEncodedTile(t->tif, tile, t->buf, (tmsize_t)tsize) != (tmsize_t)tsize)
                return fail_lib(t, "tile");
            rows = t->h - ty < th ? (uint32_t)(t->h - ty) : th;
            cols = t->w - tx < tw ? (uint32_t)(t->w - tx) : tw;
            for (r = 0; r < rows; r++)
                convert_span(t, t->buf + (size_t)(trow * r), cols,
                             ((size_t)ty + r) * t->w + (size_t)tx, plane);
        }
    }
    return ERD_OK;
}

/* The colour map as 8-bit entries when they are all v * 257 (the usual
 * scaling of 8-bit colours) or all below 256 (writers that store 8-bit
 * values as they are), else as 16-bit entries. Whether all are grey picks
 * the model. */
static erd_status setup_palette(tiff_reader *t)
{
    uint16_t *rgb[3] = {NULL, NULL, NULL};
    uint32_t i, c, n, scaled = 1, small = 1, grey = 1;
    if (t->spp != 1 || t->bps > 8)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED,
                         "TIFF: palette with %u samples of %u bits (1 sample of 1..8 bits is read)",
                         t->spp, t->bps);
    if (!TIFFGetField(t->tif, TIFFTAG_COLORMAP, &rgb[0], &rgb[1], &rgb[2]) || rgb[0] == NULL ||
        rgb[1] == NULL || rgb[2] == NULL)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: palette image without a colour map");
    n = 1u << t->bps;
    for (i = 0; i < n; i++) {
        for (c = 0; c < 3; c++) {
            scaled &= rgb[c][i] % 257u == 0;
            small &= rgb[c][i] < 256u;
        }
        grey &= rgb[0][i] == rgb[1][i] && rgb[1][i] == rgb[2][i];
    }
    t->lut_bits = scaled || small ? 8 : 16;
    for (i = 0; i < n; i++)
        for (c = 0; c < 3; c++)
            t->lut[i][c] = (uint16_t)(scaled ? rgb[c][i] / 257u : rgb[c][i]);
    t->model = grey ? 1 : 3;
    t->keep[0] = 0;
    return ERD_OK;
}

/* The first extra sample is the model's alpha when ExtraSamples says it is
 * alpha, associated (premultiplied: kept as stored) or not; extra samples
 * of unspecified meaning, and any further ones, are dropped. */
static void setup_model(tiff_reader *t, uint32_t base)
{
    uint16_t nextra = 0, *extra = NULL;
    uint32_t c;
    t->model = base;
    for (c = 0; c < base; c++)
        t->keep[c] = c;
    if (t->spp > base && TIFFGetField(t->tif, TIFFTAG_EXTRASAMPLES, &nextra, &extra) &&
        nextra >= 1 && extra != NULL &&
        (extra[0] == EXTRASAMPLE_ASSOCALPHA || extra[0] == EXTRASAMPLE_UNASSALPHA)) {
        t->keep[base] = base;
        t->model = base + 1;
    }
}

/* Validate the first directory and say whether liberd reads it. */
static erd_status check_directory(tiff_reader *t)
{
    uint16_t fmt = SAMPLEFORMAT_UINT;
    erd_status st = ERD_OK;

    if (!TIFFGetField(t->tif, TIFFTAG_IMAGEWIDTH, &t->w) ||
        !TIFFGetField(t->tif, TIFFTAG_IMAGELENGTH, &t->h))
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: no image size");
    st = erdp_read_check_size(t->ctx, "TIFF", t->w, t->h);
    if (st != ERD_OK)
        return st;
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_BITSPERSAMPLE, &t->bps);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_SAMPLESPERPIXEL, &t->spp);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_SAMPLEFORMAT, &fmt);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_PLANARCONFIG, &t->planar);
    if (!TIFFGetField(t->tif, TIFFTAG_PHOTOMETRIC, &t->photometric))
        t->photometric = PHOTOMETRIC_MINISBLACK;
    if (t->bps != 1 && t->bps != 2 && t->bps != 4 && t->bps != 8 && t->bps != 16)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED, "TIFF: %u bits per sample", t->bps);
    if (fmt != SAMPLEFORMAT_UINT && fmt != SAMPLEFORMAT_VOID) /* VOID: untyped, read as uint */
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED,
                         "TIFF: sample format %u (only unsigned integers)", fmt);
    if (t->spp < 1 || t->spp > 8)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED, "TIFF: %u samples per pixel", t->spp);
    if (t->spp == 1)
        t->planar = PLANARCONFIG_CONTIG; /* one plane either way */
    if (t->planar != PLANARCONFIG_CONTIG && t->planar != PLANARCONFIG_SEPARATE)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: planar configuration %u", t->planar);
    switch (t->photometric) {
    case PHOTOMETRIC_MINISBLACK:
    case PHOTOMETRIC_MINISWHITE: setup_model(t, 1); break;
    case PHOTOMETRIC_RGB:
        if (t->spp < 3)
            return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: RGB with %u samples", t->spp);
        setup_model(t, 3);
        break;
    case PHOTOMETRIC_PALETTE: st = setup_palette(t); break;
    default:
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED,
                         "TIFF: photometric interpretation %u (YCbCr, CMYK, ... are not read)",
                         t->photometric);
    }
    t->out = erdp_read_channels(t->ctx, t->model);
    return st;
}

/* MaxSampleValue below the container's maximum gives the true depth, when
 * every sample obeys it (liberd's writer records 12-bit data this way).
 * Not for palettes (the map has its own depth), nor for MinIsWhite or an
 * image converted from several samples, as before colour was read. */
static void apply_max_sample_value(tiff_reader *t)
{
    uint16_t m = 0;
    if (t->photometric == PHOTOMETRIC_PALETTE || t->photometric == PHOTOMETRIC_MINISWHITE ||
        ((t->ctx->flags & ERD_READ_TO_GREY) && t->spp != 1) ||
        !TIFFGetField(t->tif, TIFFTAG_MAXSAMPLEVALUE, &m) || m == 0 ||
        m >= (1u << t->bps) - 1u)
        return;
    if (erdp_image_max_sample(t->img) <= m)
        t->img->bits = erdp_bits_for_max(m);
}

/* Largest expansion of a strip or tile by its compression, 0 when no bound
 * is known: none 1; deflate 1032; LZW about 1460 (a full code table of
 * ever longer strings, 9 to 12 bits a code), bounded by 2048; PackBits 64
 * (a 2-byte run of 128 bytes). */
static uint64_t codec_ratio(uint16_t compression)
{
    switch (compression) {
    case COMPRESSION_NONE: return 1;
    case COMPRESSION_ADOBE_DEFLATE:
    case COMPRESSION_DEFLATE: return ERDP_DEFLATE_MAX_RATIO;
    case COMPRESSION_LZW: return 2048;
    case COMPRESSION_PACKBITS: return 64;
    default: return 0;
    }
}

/* Separate RGB planes under ERD_READ_TO_GREY meet only in the luma: they
 * are read into an RGB staging image first. */
static int needs_stage(const tiff_reader *t)
{
    return t->planar == PLANARCONFIG_SEPARATE && t->out == 1 && t->model >= 3;
}

/* Before the image is allocated: the memory limit (image plus the strip or
 * tile buffer, and a staging image) and whether the strips or tiles the
 * file holds can hold the samples the directory declares. */
static erd_status precheck(tiff_reader *t)
{
    uint64_t work, need, coded = 0, n, i;
    uint16_t compression = COMPRESSION_NONE;
    erd_status st;
    if (TIFFIsTiled(t->tif)) {
        work = TIFFTileSize64(t->tif);
        n = TIFFNumberOfTiles(t->tif);
    } else {
        uint32_t rps = 0;
        if (!TIFFGetFieldDefaulted(t->tif, TIFFTAG_ROWSPERSTRIP, &rps) || rps == 0 || rps > t->h)
            rps = t->h;
        work = TIFFScanlineSize64(t->tif) * rps; /* < 2^16 * 2^7 * 2^16 */
        n = TIFFNumberOfStrips(t->tif);
    }
    if (needs_stage(t))
        work += (uint64_t)t->w * t->h * 3u * 2u;
    st = erdp_read_check_memory(t->ctx, "TIFF", t->w, t->h, t->out, work);
    if (st != ERD_OK)
        return st;
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_COMPRESSION, &compression);
    for (i = 0; i < n; i++) {
        uint64_t c = TIFFGetStrileByteCount(t->tif, (uint32_t)i);
        coded += c < t->s->rsize ? c : t->s->rsize; /* at most the file each */
    }
    need = (uint64_t)t->w * t->h * t->spp * t->bps / 8u;
    return erdp_read_check_data(t->ctx, "TIFF", t->w, t->h, need, coded,
                                codec_ratio(compression));
}

/* Every plane the image needs, one at a time, or all samples at once. */
static erd_status read_samples(tiff_reader *t)
{
    int tiled = TIFFIsTiled(t->tif), c, planes;
    erd_status st = ERD_OK;
    if (t->planar != PLANARCONFIG_SEPARATE)
        return tiled ? read_tiles(t, -1) : read_strips(t, -1);
    planes = (int)(t->stage != NULL ? t->stage->channels : t->out);
    for (c = 0; c < planes && st == ERD_OK; c++)
        st = tiled ? read_tiles(t, c) : read_strips(t, c);
    if (st == ERD_OK && t->stage != NULL) {
        size_t i, n = (size_t)t->w * t->h;
        uint32_t s[3];
        for (i = 0; i < n; i++) {
            const uint16_t *p = t->stage->data + 3 * i;
            s[0] = p[0];
            s[1] = p[1];
            s[2] = p[2];
            erdp_put_pixel(s, 3, 1, t->img->data + i);
        }
    }
    return st;
}

static erd_status decode(tiff_reader *t)
{
    uint32_t bits;
    erd_status st = check_directory(t);
    if (st == ERD_OK)
        st = precheck(t);
    if (st != ERD_OK)
        return st;
    bits = t->photometric == PHOTOMETRIC_PALETTE ? t->lut_bits : t->bps;
    st = erd_image_create(t->w, t->h, t->out, bits, &t->ctx->alloc, &t->img);
    if (st == ERD_OK && needs_stage(t))
        st = erd_image_create(t->w, t->h, 3, t->bps, &t->ctx->alloc, &t->stage);
    if (st != ERD_OK)
        return erdp_fail(t->ctx->err, st, "TIFF: cannot create a %ux%u image", t->w, t->h);
    st = read_samples(t);
    if (st != ERD_OK)
        return st;
    apply_max_sample_value(t);
    return ERD_OK;
}

erd_status erdp_read_tiff(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                          erd_image **out)
{
    erdp_tiff_stream s;
    tiff_reader t;
    erd_status st;

    memset(&s, 0, sizeof s);
    memset(&t, 0, sizeof t);
    s.rdata = data;
    s.rsize = size;
    t.ctx = ctx;
    t.s = &s;
    t.planar = PLANARCONFIG_CONTIG;
    /* One strip or tile of the largest allowed image at 8 bytes a pixel. */
    t.max_alloc = ctx->max_pixels > (UINT64_C(1) << 40) ? (UINT64_C(1) << 43)
                                                        : ctx->max_pixels * 8;
    if (t.max_alloc < (UINT64_C(16) << 20))
        t.max_alloc = UINT64_C(16) << 20;
    if ((uint64_t)TIFF_TMSIZE_T_MAX < t.max_alloc)
        t.max_alloc = (uint64_t)TIFF_TMSIZE_T_MAX;
    t.tif = erdp_tiff_open(&s, "rm", (tmsize_t)t.max_alloc);
    if (t.tif == NULL)
        return fail_lib(&t, "cannot open");
    st = decode(&t);
    TIFFClose(t.tif);
    erdp_free(&ctx->alloc, t.buf);
    erd_image_destroy(t.stage);
    if (st != ERD_OK) {
        erd_image_destroy(t.img);
        return st;
    }
    *out = t.img;
    return ERD_OK;
}

#else /* !ERD_HAVE_TIFF */

erd_status erdp_read_tiff(const uint8_t *data, size_t size, const erdp_read_ctx *ctx,
                          erd_image **out)
{
    (void)data;
    (void)size;
    (void)out;
    return erdp_fail(ctx->err, ERD_E_UNSUPPORTED, "liberd was built without TIFF support");
}

#endif
