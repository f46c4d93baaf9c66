/*
 * liberd — images: creation, access, file I/O and metrics.
 *
 * An erd_image is width x height x channels samples of 1..16 bits, stored as
 * uint16_t in row-major order with channels interleaved. Values are the true
 * sample values (a 12-bit image holds 0..4095), never rescaled.
 *
 * The channels are one of four colour models, the same for every reader
 * and writer:
 *   1  grey
 *   2  grey, alpha
 *   3  red, green, blue
 *   4  red, green, blue, alpha
 * All channels share the image's bit depth. Alpha is stored as the file
 * holds it: 0 transparent, 2^bits - 1 opaque, the colour not premultiplied
 * (PNG, PAM and liberd's TIFF writer), except that a TIFF whose alpha is
 * declared associated keeps its premultiplied colour as stored. The mesh
 * functions (erd_generate() and the others that take an image) model grey
 * only and refuse more than one channel with ERD_E_UNSUPPORTED.
 */
#ifndef ERD_IMAGE_H
#define ERD_IMAGE_H

#include "common.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct erd_image erd_image;

/** Largest width or height of any liberd image. */
#define ERD_MAX_DIMENSION 65535u

/**
 * Create an image with every sample 0.
 * @param width, height 1..ERD_MAX_DIMENSION
 * @param channels 1..4
 * @param bits bits per sample, 1..16
 * @param alloc optional allocator (NULL: malloc)
 * @param out receives the new image; untouched on error
 * @return ERD_OK, ERD_E_INVALID_ARG, ERD_E_LIMIT (too many samples for
 *         size_t) or ERD_E_NOMEM.
 */
ERD_API erd_status erd_image_create(uint32_t width, uint32_t height,
                                    uint32_t channels, uint32_t bits,
                                    const erd_allocator *alloc,
                                    erd_image **out);

/** Free an image. NULL is a no-op. */
ERD_API void erd_image_destroy(erd_image *image);

/** Deep copy (same allocator). ERD_OK, ERD_E_INVALID_ARG or ERD_E_NOMEM. */
ERD_API erd_status erd_image_clone(const erd_image *image, erd_image **out);

ERD_API uint32_t erd_image_width(const erd_image *image);    /**< 0 if NULL */
ERD_API uint32_t erd_image_height(const erd_image *image);   /**< 0 if NULL */
ERD_API uint32_t erd_image_channels(const erd_image *image); /**< 0 if NULL */
ERD_API uint32_t erd_image_bits(const erd_image *image);     /**< 0 if NULL */

/** Largest sample value, 2^bits - 1 (0 if NULL). */
ERD_API uint32_t erd_image_max_value(const erd_image *image);

/**
 * Sample storage: width*height*channels values, row-major, channels
 * interleaved; sample (x, y, c) is data[(y*width + x)*channels + c]. Rows
 * are packed: row y starts at data + y*width*channels, with no padding.
 * Writers must keep every value <= erd_image_max_value(). NULL if image is NULL.
 */
ERD_API uint16_t *erd_image_data(erd_image *image);
ERD_API const uint16_t *erd_image_cdata(const erd_image *image);

/* ------------------------------------------------------------ file formats */

/** Image file formats. Readers always choose by content; writers take one. */
typedef enum erd_image_format {
    ERD_FORMAT_AUTO = 0, /**< path writers: by extension (.png, .tif/.tiff, .pgm,
                              .ppm/.pam) */
    ERD_FORMAT_PNG = 1,  /**< needs libpng (ERD_E_UNSUPPORTED without it) */
    ERD_FORMAT_TIFF = 2, /**< needs libtiff (ERD_E_UNSUPPORTED without it) */
    ERD_FORMAT_PGM = 3,  /**< binary PGM (P5) on write; P2 and P5 on read */
    ERD_FORMAT_PPM = 4   /**< binary PPM (P6; P5 for grey) or PAM (P7, alpha) on
                              write; P3, P6 and P7 on read (since 0.2) */
} erd_image_format;

/** Reader flag: convert colour input (RGB, RGBA, grey+alpha, colour
 *  palettes) to one grey channel with BT.709 luma instead of returning its
 *  channels. The conversion is integer-exact:
 *      Y = floor((2126*R + 7152*G + 722*B + 5000) / 10000),
 *  i.e. round(0.2126R + 0.7152G + 0.0722B) with halves rounded up, so that
 *  R = G = B = v gives Y = v. Alpha is dropped (no compositing). The luma
 *  is of the samples as the file stores them: a PNG's sBIT rule and a
 *  TIFF's MaxSampleValue then apply as for the grey image (the latter only
 *  when the TIFF has one sample a pixel), exactly as before colour was
 *  read. */
#define ERD_READ_TO_GREY 0x1u

/** Default largest width*height a reader accepts (2^28 pixels). */
#define ERD_READ_DEFAULT_MAX_PIXELS (UINT64_C(1) << 28)

/** Default largest memory a reader allocates (2^30 bytes, 1 GiB). */
#define ERD_READ_DEFAULT_MAX_BYTES (UINT64_C(1) << 30)

/**
 * Reader options. Initialise with erd_read_options_init(), then change
 * fields. New fields will only ever be added at the end.
 */
typedef struct erd_read_options {
    size_t size;                 /**< sizeof(erd_read_options), set by _init */
    uint32_t flags;              /**< ERD_READ_* flags; default 0 */
    uint64_t max_pixels;         /**< refuse larger images with ERD_E_LIMIT;
                                      default ERD_READ_DEFAULT_MAX_PIXELS */
    const erd_allocator *alloc;  /**< allocator for the image and all
                                      temporary memory (NULL: malloc); also
                                      used by libpng. libtiff uses its own. */
    /** Largest memory in bytes the reader may allocate: the image (2 bytes
     *  a sample, so 6 a pixel for RGB; 2 under ERD_READ_TO_GREY), its
     *  decoding buffers and, for erd_image_read_file(), the
     *  copy of the file. Checked from the header, before any allocation of
     *  the image's size; more gives ERD_E_LIMIT. Default
     *  ERD_READ_DEFAULT_MAX_BYTES; raise it for larger images. */
    uint64_t max_bytes;
} erd_read_options;

/** Fill `options` with the defaults. NULL is a no-op. */
ERD_API void erd_read_options_init(erd_read_options *options);

/**
 * Decode an image held in memory. The format (PNG, TIFF, PGM, PPM or PAM)
 * is found from the content, never from a name. The result has the file's
 * colour model (1 grey, 2 grey+alpha, 3 RGB, 4 RGBA channels; see the top
 * of this header), or 1 grey channel with ERD_READ_TO_GREY, and the true
 * depth of the data:
 *  - PNG: every colour type; grey 1/2/4/8/16-bit, the others 8/16-bit. An
 *    sBIT chunk with s bits below the PNG depth d gives depth s, where s is
 *    the largest sBIT of the channels the image keeps (one depth serves
 *    all channels, and shifting by d - s keeps every channel's significant
 *    bits). Samples scaled to the full range as the PNG specification says
 *    (liberd's writer, and a left shift or bit replication) are shifted
 *    right by d - s, which gives liberd's values back exactly. A file whose
 *    samples all fit s bits and are not all of such a scaled form holds the
 *    true values as stored (older liberd files, 12-in-16-bit medical
 *    data): kept. A palette gives an 8-bit image: grey when every entry is
 *    grey, else RGB, with alpha when it has tRNS (entries past tRNS are
 *    opaque). The tRNS of a grey or RGB image (one transparent colour) is
 *    not turned into alpha.
 *  - TIFF: 1/2/4/8/16-bit unsigned grey (MinIsBlack or MinIsWhite, which is
 *    inverted) and RGB, contiguous or separate planes, strips or tiles, any
 *    compression libtiff was built with. An extra sample is the alpha
 *    channel when ExtraSamples declares it alpha (associated: the colour
 *    stays premultiplied, as stored; unassociated); extra samples of
 *    unspecified meaning, and any after the first, are dropped. Palette
 *    images (1..8-bit indices) give RGB, or grey when every entry is grey:
 *    8-bit when every colour-map entry is v * 257 (then v) or below 256,
 *    else 16-bit. A MaxSampleValue tag m below 2^BitsPerSample-1 that every
 *    sample obeys gives depth ceil(log2(m+1)) (not for palettes or
 *    MinIsWhite).
 *  - PGM (P2, P5), PPM (P3, P6) and PAM (P7 with TUPLTYPE GRAYSCALE,
 *    GRAYSCALE_ALPHA, RGB, RGB_ALPHA or BLACKANDWHITE[_ALPHA], or without
 *    TUPLTYPE DEPTH 1..4 as those models): maxval m gives depth
 *    ceil(log2(m+1)); values are kept (not rescaled) and must not exceed
 *    m. Samples above 8 bits are big-endian.
 * Colour never needs a flag since 0.2; ERD_READ_TO_GREY converts it.
 * Grey files read exactly as before.
 *
 * @param data, size the file content (not retained)
 * @param options NULL for the defaults
 * @param out receives a new image (free with erd_image_destroy); untouched
 *        on error
 * @param err optional detail message
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL data with size > 0, NULL out, bad
 *         options); ERD_E_FORMAT (unknown signature, malformed or truncated
 *         data, zero width or height); ERD_E_UNSUPPORTED (a feature liberd
 *         does not read, such as CMYK or YCbCr TIFF, PBM or an unknown PAM
 *         tuple type, or a format left out of this build); ERD_E_LIMIT (width or height above
 *         ERD_MAX_DIMENSION, more than max_pixels pixels or more than
 *         max_bytes of memory: refused before any allocation of that size);
 *         ERD_E_NOMEM.
 * A header that declares more samples than the file's image data can hold
 * (a PNG's IDAT chunks expand at most 1032 times; an uncompressed, deflate,
 * LZW or PackBits TIFF strip by its codec's largest ratio; a Netpbm raster
 * needs its bytes) is ERD_E_FORMAT, also found before allocating.
 */
ERD_API erd_status erd_image_read_memory(const void *data, size_t size,
                                         const erd_read_options *options,
                                         erd_image **out, erd_error *err);

/**
 * Read and decode an image file; as erd_image_read_memory() otherwise.
 * The file is loaded whole; one larger than max_bytes is refused with
 * ERD_E_LIMIT as soon as that many bytes were read, and its size counts
 * against max_bytes. Also returns ERD_E_IO when the file cannot be opened
 * or read.
 */
ERD_API erd_status erd_image_read_file(const char *path,
                                       const erd_read_options *options,
                                       erd_image **out, erd_error *err);

/**
 * Identify the format of file content from its first bytes.
 * @return ERD_OK with *format set, ERD_E_FORMAT for an unknown signature,
 *         ERD_E_INVALID_ARG for NULL arguments.
 */
ERD_API erd_status erd_image_detect_format(const void *data, size_t size,
                                           erd_image_format *format);

/**
 * The format a path writer would choose for `path` from its extension
 * (case-insensitive .png, .tif, .tiff, .pgm; .ppm and .pam give
 * ERD_FORMAT_PPM).
 * @return ERD_OK, or ERD_E_INVALID_ARG for NULL or an unknown extension.
 */
ERD_API erd_status erd_image_format_from_path(const char *path,
                                              erd_image_format *format);

/**
 * Encode an image of 1..4 channels and append the file to `out`, which must
 * have been initialised with erd_buffer_init(). On error out->size is
 * unchanged. Every layout and depth reads back with erd_image_read_*
 * exactly (same channels, bits and samples).
 *  - PNG: grey, grey+alpha, RGB or RGBA by the channel count, at the
 *    smallest PNG depth d that holds the image's bits b: 1/2/4/8/16 for
 *    grey, 8/16 for the others. When the two differ, the samples are
 *    scaled to the full range as the PNG specification requires,
 *    v -> round(v (2^d - 1) / (2^b - 1)) (halves up), with an sBIT chunk of
 *    b for every channel: viewers show the image as it is, and
 *    erd_image_read_* (or any reader that shifts right by d - sBIT) gets v
 *    back exactly.
 *  - TIFF: deflate-compressed strips when libtiff has deflate, else
 *    uncompressed; MinIsBlack for 1 and 2 channels, RGB for 3 and 4,
 *    contiguous samples, the alpha of 2 and 4 channels as an unassociated
 *    alpha ExtraSample; BitsPerSample 1 (1-bit grey), 8 (up to 8 bits) or
 *    16 (9..16 bits), with MaxSampleValue = 2^bits-1 when that differs.
 *  - PGM: 1 channel only; P5 with maxval 2^bits-1 (two big-endian bytes per
 *    sample above 8 bits).
 *  - PPM: RGB as P6, grey as PGM (P5, which PPM readers accept), grey+alpha
 *    and RGBA as PAM (P7, TUPLTYPE GRAYSCALE_ALPHA or RGB_ALPHA); maxval
 *    2^bits-1, samples as they are (big-endian above 8 bits).
 * @param format ERD_FORMAT_PNG, _TIFF, _PGM or _PPM (AUTO is
 *        ERD_E_INVALID_ARG here)
 * @return ERD_OK; ERD_E_INVALID_ARG (NULL, uninitialised buffer, bad format,
 *         a sample above 2^bits-1); ERD_E_UNSUPPORTED (PGM of more than one
 *         channel, or a format left out of this build); ERD_E_NOMEM;
 *         ERD_E_LIMIT.
 */
ERD_API erd_status erd_image_write_buffer(const erd_image *image,
                                          erd_image_format format,
                                          erd_buffer *out, erd_error *err);

/**
 * Encode an image as erd_image_write_buffer() does and write it to `path`.
 * ERD_FORMAT_AUTO chooses by extension. The file is replaced only once it
 * is complete: the bytes go to a new temporary file in the same directory
 * (with the old file's permissions), which is renamed over `path` on
 * success and removed on every error, so a failed call leaves the old file
 * as it was and nothing partial behind. A symbolic link is followed (the
 * file it names is replaced); a target that is not a regular file (a
 * device such as /dev/null, a FIFO) is written in place.
 * @return as erd_image_write_buffer(), plus ERD_E_IO when the file cannot be
 *         written (the message names the step and the system's reason) and
 *         ERD_E_INVALID_ARG for AUTO with an unknown extension.
 */
ERD_API erd_status erd_image_write_file(const erd_image *image, const char *path,
                                        erd_image_format format, erd_error *err);

/* ----------------------------------------------------------------- metrics */

/** Most channels an erd_image has. */
#define ERD_IMAGE_MAX_CHANNELS 4

/**
 * Differences between a reference image and a test image. Initialise with
 * erd_image_metrics_init() (which sets `size`); fields may be added later.
 * The first fields count every sample of every channel alike; for RGB
 * that is the mean of the three channels' MSE (the usual colour PSNR).
 */
typedef struct erd_image_metrics {
    size_t size;             /**< sizeof(erd_image_metrics), set by _init */
    uint64_t samples;        /**< number of samples compared (all channels) */
    uint64_t squared_error;  /**< exact sum of (a - b)^2 over all samples */
    double mse;              /**< squared_error / samples */
    double psnr;             /**< 10 log10(peak^2 / mse) in dB, peak =
                                  2^bits - 1; +infinity when mse is 0 */
    uint32_t max_abs_error;  /**< largest |a - b| */
    /* Since 0.2 (colour images); a caller built against 0.1 gets none. */
    /** Per channel c < channels, in the image's order (grey, alpha or R, G,
     *  B, alpha); 0 beyond `channels`. channel_psnr is +infinity for a
     *  channel without error. */
    double channel_mse[ERD_IMAGE_MAX_CHANNELS];
    double channel_psnr[ERD_IMAGE_MAX_CHANNELS];
    /** PSNR of the mean MSE of the colour channels, alpha left out: R, G
     *  and B for 3 and 4 channels (equal to psnr for RGB), the grey
     *  channel for 1 and 2. */
    double colour_psnr;
    /** MSE and PSNR between the two images' BT.709 luma, computed per pixel
     *  exactly as ERD_READ_TO_GREY does (integer luma); for 1 and 2
     *  channels the grey channel itself. */
    double luma_mse;
    double luma_psnr;
    uint32_t channel_max_abs_error[ERD_IMAGE_MAX_CHANNELS]; /**< per channel */
    uint32_t channels;       /**< channels compared, 1..ERD_IMAGE_MAX_CHANNELS */
} erd_image_metrics;

/** Fill `metrics` with zeros and set its size. NULL is a no-op. */
ERD_API void erd_image_metrics_init(erd_image_metrics *metrics);

/**
 * Compare two images sample by sample. Both must have the same width,
 * height, channels and bits (the common bits give the PSNR peak); images
 * that differ in any of these are refused. The fields added in 0.2 are
 * filled when metrics->size holds them; a struct of the 0.1 layout (up to
 * max_abs_error) gets the first fields only.
 * @param reference, test the images (unchanged)
 * @param metrics filled on success (its size must be set by _init)
 * @param err optional detail message
 * @return ERD_OK, ERD_E_INVALID_ARG (NULL, metrics not initialised, or images
 *         of different size, channels or bits).
 */
ERD_API erd_status erd_image_compare(const erd_image *reference,
                                     const erd_image *test,
                                     erd_image_metrics *metrics, erd_error *err);

/**
 * Error image as in the paper's Fig. 7: out = M - min(M, round(scale*|a-b|))
 * per sample, M = 2^bits(a) - 1, so darker means larger error. a and b must
 * have the same width, height and channels. @param scale >= 0 (1: plain).
 * The result uses a's bit depth and allocator. ERD_OK, ERD_E_INVALID_ARG
 * (NULL, size or channel mismatch, bad scale) or ERD_E_NOMEM.
 */
ERD_API erd_status erd_image_error_map(const erd_image *a, const erd_image *b,
                                       double scale, erd_image **out);

#ifdef __cplusplus
}
#endif

#endif /* ERD_IMAGE_H */
