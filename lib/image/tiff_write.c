/* TIFF writer through libtiff: grey MinIsBlack (BitsPerSample 1, 8 or 16)
 * or RGB (8 or 16), with an unassociated alpha ExtraSample for 2 and 4
 * channels, contiguous samples, MaxSampleValue recording other depths,
 * deflate strips when available. */
#include "erd_config.h"
#include "image/image_io.h"

#if ERD_HAVE_TIFF

#include "image/tiff_common.h"

/* 1-bit samples only for grey, where bilevel TIFF is common. */
static uint16_t tiff_bps_for(uint32_t bits, uint32_t channels)
{
    return bits == 1 && channels == 1 ? 1 : bits <= 8 ? 8 : 16;
}

/* Pack `rows` image rows into a strip of `scan`-byte rows. */
static void pack_rows(const erd_image *img, uint16_t bps, uint32_t y0, uint32_t rows,
                      size_t scan, uint8_t *dst)
{
    size_t i, n = (size_t)img->width * img->channels;
    uint32_t r;
    memset(dst, 0, scan * rows);
    for (r = 0; r < rows; r++) {
        const uint16_t *src = img->data + ((size_t)y0 + r) * n;
        uint8_t *d = dst + scan * r;
        for (i = 0; i < n; i++) {
            if (bps == 16)
                memcpy(d + 2 * i, &src[i], 2); /* host order; libtiff records it */
            else if (bps == 8)
                d[i] = (uint8_t)src[i];
            else if (src[i])
                d[i >> 3] |= (uint8_t)(0x80u >> (i & 7u));
        }
    }
}

static erd_status set_fields(TIFF *tif, const erd_image *img, uint16_t bps, uint32_t rps)
{
    int deflate = TIFFIsCODECConfigured(COMPRESSION_ADOBE_DEFLATE);
    int ok = TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, img->width) &&
             TIFFSetField(tif, TIFFTAG_IMAGELENGTH, img->height) &&
             TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bps) &&
             TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, (uint16_t)img->channels) &&
             TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT) &&
             TIFFSetField(tif, TIFFTAG_PHOTOMETRIC,
                          img->channels >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK) &&
             TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG) &&
             TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, rps) &&
             TIFFSetField(tif, TIFFTAG_COMPRESSION,
                          deflate ? COMPRESSION_ADOBE_DEFLATE : COMPRESSION_NONE);
    if (ok && (img->channels == 2 || img->channels == 4)) {
        uint16_t alpha = EXTRASAMPLE_UNASSALPHA; /* as PNG's: colour not premultiplied */
        ok = TIFFSetField(tif, TIFFTAG_EXTRASAMPLES, 1, &alpha);
    }
    if (ok && deflate && bps >= 8)
        ok = TIFFSetField(tif, TIFFTAG_PREDICTOR, PREDICTOR_HORIZONTAL);
    if (ok && img->bits != bps)
        ok = TIFFSetField(tif, TIFFTAG_MAXSAMPLEVALUE, (uint16_t)((1u << img->bits) - 1u));
    return ok ? ERD_OK : ERD_E_INTERNAL;
}

static erd_status encode(TIFF *tif, const erd_image *img, uint8_t **bufp)
{
    uint16_t bps = tiff_bps_for(img->bits, img->channels);
    size_t scan = bps == 1 ? ((size_t)img->width + 7) / 8
                           : (size_t)img->width * img->channels * (bps / 8u);
    uint32_t rps = (uint32_t)(65536 / scan), s, nstrips, rows;
    erd_status st;

    if (rps < 1)
        rps = 1;
    if (rps > img->height)
        rps = img->height;
    st = set_fields(tif, img, bps, rps);
    if (st != ERD_OK)
        return st;
    *bufp = erdp_malloc(&img->alloc, scan * rps);
    if (*bufp == NULL)
        return ERD_E_NOMEM;
    nstrips = (img->height + rps - 1) / rps;
    for (s = 0; s < nstrips; s++) {
        rows = img->height - s * rps < rps ? img->height - s * rps : rps;
        pack_rows(img, bps, s * rps, rows, scan, *bufp);
        if (TIFFWriteEncodedStrip(tif, s, *bufp, (tmsize_t)(scan * rows)) < 0)
            return ERD_E_INTERNAL;
    }
    return TIFFFlush(tif) ? ERD_OK : ERD_E_INTERNAL;
}

erd_status erdp_write_tiff(const erd_image *img, erd_buffer *out, erd_error *err)
{
    erdp_tiff_stream s;
    uint8_t *buf = NULL;
    TIFF *tif;
    erd_status st;

    memset(&s, 0, sizeof s);
    s.out = out;
    s.base = out->size;
    tif = erdp_tiff_open(&s, "w", 0);
    if (tif == NULL) {
        st = s.nomem ? ERD_E_NOMEM : ERD_E_INTERNAL;
    } else {
        st = encode(tif, img, &buf);
        TIFFClose(tif);
    }
    erdp_free(&img->alloc, buf);
    if (st != ERD_OK) {
        if (s.nomem)
            st = ERD_E_NOMEM;
        return erdp_fail(err, st, "TIFF: %s", s.msg[0] ? s.msg : "encoding failed");
    }
    return ERD_OK;
}

#else /* !ERD_HAVE_TIFF */

erd_status erdp_write_tiff(const erd_image *img, erd_buffer *out, erd_error *err)
{
    (void)img;
    (void)out;
    return erdp_fail(err, ERD_E_UNSUPPORTED, "liberd was built without TIFF support");
}

#endif
