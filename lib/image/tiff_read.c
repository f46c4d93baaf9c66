/* TIFF reader through libtiff: unsigned grey (and RGB with the grey flag)
 * at 1/2/4/8/16 bits, strips or tiles, first directory only. */
#include "erd_config.h"
#include "image/image_io.h"

#if ERD_HAVE_TIFF

#include "image/tiff_common.h"

typedef struct tiff_reader {
    const erdp_read_ctx *ctx;
    erdp_tiff_stream *s;
    TIFF *tif;
    erd_image *img;
    uint8_t *buf;        /* one strip or one tile */
    uint64_t max_alloc;  /* bound on any one buffer */
    uint32_t w, h;
    uint16_t bps, spp, photometric;
} tiff_reader;

static erd_status fail_lib(const tiff_reader *t, const char *what)
{
    if (t->s->nomem)
        return erdp_fail(t->ctx->err, ERD_E_NOMEM, "TIFF: out of memory (%s)", what);
    return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %s: %s", what,
                     t->s->msg[0] ? t->s->msg : "read failed");
}

/* Sample k of pixel x in a raw row (samples packed MSB first below 8 bits;
 * libtiff has already put 16-bit samples in host byte order). */
static uint32_t sample_at(const tiff_reader *t, const uint8_t *row, uint32_t x, uint32_t k)
{
    size_t i = (size_t)x * t->spp + k;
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

/* Convert `count` pixels of a raw row starting at pixel 0 into dst. */
static void convert_span(const tiff_reader *t, const uint8_t *row, uint32_t count, uint16_t *dst)
{
    uint32_t x, maxv = (1u << t->bps) - 1u;
    for (x = 0; x < count; x++) {
        uint32_t v;
        if (t->photometric == PHOTOMETRIC_RGB)
            v = erdp_luma709(sample_at(t, row, x, 0), sample_at(t, row, x, 1),
                             sample_at(t, row, x, 2));
        else
            v = sample_at(t, row, x, 0); /* grey; extra samples (alpha) dropped */
        if (t->photometric == PHOTOMETRIC_MINISWHITE)
            v = maxv - v;
        dst[x] = (uint16_t)v;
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

static erd_status read_strips(tiff_reader *t)
{
    uint32_t rps = 0, nstrips, s, r, rows;
    uint64_t scan = TIFFScanlineSize64(t->tif);
    tmsize_t need;
    erd_status st;

    if (!TIFFGetFieldDefaulted(t->tif, TIFFTAG_ROWSPERSTRIP, &rps) || rps == 0 || rps > t->h)
        rps = t->h;
    if (scan == 0)
        return fail_lib(t, "scanline size");
    st = alloc_buf(t, scan * rps); /* rps <= h, scan*h bounded by max_alloc check */
    if (st != ERD_OK)
        return st;
    nstrips = (uint32_t)((t->h + (uint64_t)rps - 1) / rps);
    if (TIFFNumberOfStrips(t->tif) < nstrips)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %u strips, %u needed",
                         (unsigned)TIFFNumberOfStrips(t->tif), nstrips);
    for (s = 0; s < nstrips; s++) {
        rows = t->h - s * rps < rps ? t->h - s * rps : rps;
        need = (tmsize_t)(scan * rows);
        if (TIFFReadEncodedStrip(t->tif, s, t->buf, need) != need)
            return fail_lib(t, "strip");
        for (r = 0; r < rows; r++)
            convert_span(t, t->buf + (size_t)(scan * r), t->w,
                         t->img->data + ((size_t)s * rps + r) * t->w);
    }
    return ERD_OK;
}

static erd_status read_tiles(tiff_reader *t)
{
    uint32_t tw = 0, th = 0, r, rows, cols;
    uint64_t tx, ty, tsize = TIFFTileSize64(t->tif), trow = TIFFTileRowSize64(t->tif), ntiles;
    erd_status st;

    if (!TIFFGetField(t->tif, TIFFTAG_TILEWIDTH, &tw) ||
        !TIFFGetField(t->tif, TIFFTAG_TILELENGTH, &th) || tw == 0 || th == 0)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: tiled without tile size");
    if (tsize == 0 || trow == 0 || tsize / trow < th)
        return fail_lib(t, "tile size");
    ntiles = ((t->w + (uint64_t)tw - 1) / tw) * ((t->h + (uint64_t)th - 1) / th);
    if (TIFFNumberOfTiles(t->tif) < ntiles)
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: %u tiles, %llu needed",
                         (unsigned)TIFFNumberOfTiles(t->tif), (unsigned long long)ntiles);
    st = alloc_buf(t, tsize);
    if (st != ERD_OK)
        return st;
    for (ty = 0; ty < t->h; ty += th) {
        for (tx = 0; tx < t->w; tx += tw) {
            uint32_t tile = TIFFComputeTile(t->tif, (uint32_t)tx, (uint32_t)ty, 0, 0);
            if (TIFFReadEncodedTile(t->tif, tile, t->buf, (tmsize_t)tsize) != (tmsize_t)tsize)
                return fail_lib(t, "tile");
            rows = t->h - ty < th ? (uint32_t)(t->h - ty) : th;
            cols = t->w - tx < tw ? (uint32_t)(t->w - tx) : tw;
            for (r = 0; r < rows; r++)
                convert_span(t, t->buf + (size_t)(trow * r), cols,
                             t->img->data + ((size_t)ty + r) * t->w + (size_t)tx);
        }
    }
    return ERD_OK;
}

/* Validate the first directory and say whether liberd reads it. */
static erd_status check_directory(tiff_reader *t)
{
    uint16_t fmt = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    erd_status st;

    if (!TIFFGetField(t->tif, TIFFTAG_IMAGEWIDTH, &t->w) ||
        !TIFFGetField(t->tif, TIFFTAG_IMAGELENGTH, &t->h))
        return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: no image size");
    st = erdp_read_check_size(t->ctx, "TIFF", t->w, t->h);
    if (st != ERD_OK)
        return st;
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_BITSPERSAMPLE, &t->bps);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_SAMPLESPERPIXEL, &t->spp);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_SAMPLEFORMAT, &fmt);
    TIFFGetFieldDefaulted(t->tif, TIFFTAG_PLANARCONFIG, &planar);
    if (!TIFFGetField(t->tif, TIFFTAG_PHOTOMETRIC, &t->photometric))
        t->photometric = PHOTOMETRIC_MINISBLACK;
    if (t->bps != 1 && t->bps != 2 && t->bps != 4 && t->bps != 8 && t->bps != 16)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED, "TIFF: %u bits per sample", t->bps);
    if (fmt != SAMPLEFORMAT_UINT && fmt != SAMPLEFORMAT_VOID) /* VOID: untyped, read as uint */
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED,
                         "TIFF: sample format %u (only unsigned integers)", fmt);
    if (t->spp < 1 || t->spp > 8)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED, "TIFF: %u samples per pixel", t->spp);
    if (t->spp > 1 && planar != PLANARCONFIG_CONTIG)
        return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED, "TIFF: separate colour planes");
    switch (t->photometric) {
    case PHOTOMETRIC_MINISBLACK:
    case PHOTOMETRIC_MINISWHITE:
        return t->spp == 1 ? ERD_OK : erdp_read_need_grey_flag(t->ctx, "grey+alpha TIFF");
    case PHOTOMETRIC_RGB:
        if (t->spp < 3)
            return erdp_fail(t->ctx->err, ERD_E_FORMAT, "TIFF: RGB with %u samples", t->spp);
        return erdp_read_need_grey_flag(t->ctx, "RGB TIFF");
    default: break;
    }
    return erdp_fail(t->ctx->err, ERD_E_UNSUPPORTED,
                     "TIFF: photometric interpretation %u (palette, YCbCr, CMYK, ... are not read)",
                     t->photometric);
}

/* MaxSampleValue below the container's maximum gives the true depth, when
 * every sample obeys it (liberd's writer records 12-bit data this way). */
static void apply_max_sample_value(tiff_reader *t)
{
    uint16_t m = 0;
    if (t->photometric != PHOTOMETRIC_MINISBLACK || t->spp != 1 ||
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

/* Before the image is allocated: the memory limit (image plus the strip or
 * tile buffer) and whether the strips or tiles the file holds can hold the
 * samples the directory declares. */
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
    st = erdp_read_check_memory(t->ctx, "TIFF", t->w, t->h, work);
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

static erd_status decode(tiff_reader *t)
{
    erd_status st = check_directory(t);
    if (st == ERD_OK)
        st = precheck(t);
    if (st != ERD_OK)
        return st;
    st = erd_image_create(t->w, t->h, 1, t->bps, &t->ctx->alloc, &t->img);
    if (st != ERD_OK)
        return erdp_fail(t->ctx->err, st, "TIFF: cannot create a %ux%u image", t->w, t->h);
    st = TIFFIsTiled(t->tif) ? read_tiles(t) : read_strips(t);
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
