/* Image writers: argument checks, format choice, and the path writer that
 * encodes to memory and then replaces the file in one go. */
#include <string.h>

#include "image/image_io.h"

uint32_t erdp_image_max_sample(const erd_image *img)
{
    size_t i, n = (size_t)img->width * img->height * img->channels;
    uint32_t m = 0;
    for (i = 0; i < n; i++)
        if (img->data[i] > m)
            m = img->data[i];
    return m;
}

erd_status erdp_write_check(const erd_image *img, const char *what, erd_error *err)
{
    uint32_t m = erdp_image_max_sample(img);
    if (m > (1u << img->bits) - 1u)
        return erdp_fail(err, ERD_E_INVALID_ARG, "%s: sample value %u does not fit %u bits", what,
                         m, img->bits);
    return ERD_OK;
}

static int ends_with_ci(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix), i;
    if (n < k)
        return 0;
    for (i = 0; i < k; i++) {
        char a = s[n - k + i];
        if (a >= 'A' && a <= 'Z')
            a = (char)(a - 'A' + 'a');
        if (a != suffix[i])
            return 0;
    }
    return 1;
}

erd_status erd_image_format_from_path(const char *path, erd_image_format *format)
{
    if (path == NULL || format == NULL)
        return ERD_E_INVALID_ARG;
    if (ends_with_ci(path, ".png"))
        *format = ERD_FORMAT_PNG;
    else if (ends_with_ci(path, ".tif") || ends_with_ci(path, ".tiff"))
        *format = ERD_FORMAT_TIFF;
    else if (ends_with_ci(path, ".pgm"))
        *format = ERD_FORMAT_PGM;
    else if (ends_with_ci(path, ".ppm") || ends_with_ci(path, ".pam"))
        *format = ERD_FORMAT_PPM;
    else
        return ERD_E_INVALID_ARG;
    return ERD_OK;
}

erd_status erd_image_write_buffer(const erd_image *image, erd_image_format format,
                                  erd_buffer *out, erd_error *err)
{
    static const char *const names[] = {"AUTO", "PNG", "TIFF", "PGM", "PPM"};
    size_t base;
    erd_status st;
    if (image == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL image or buffer");
    if (out->alloc.alloc == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "buffer not initialised (erd_buffer_init)");
    if (format != ERD_FORMAT_PNG && format != ERD_FORMAT_TIFF && format != ERD_FORMAT_PGM &&
        format != ERD_FORMAT_PPM)
        return erdp_fail(err, ERD_E_INVALID_ARG, "format %d is not PNG, TIFF, PGM or PPM",
                         (int)format);
    if (format == ERD_FORMAT_PGM && image->channels != 1)
        return erdp_fail(err, ERD_E_UNSUPPORTED,
                         "PGM holds one grey channel (the image has %u); use ERD_FORMAT_PPM",
                         image->channels);
    st = erdp_write_check(image, names[format], err);
    if (st != ERD_OK)
        return st;
    base = out->size;
    switch (format) {
    case ERD_FORMAT_PNG: st = erdp_write_png(image, out, err); break;
    case ERD_FORMAT_TIFF: st = erdp_write_tiff(image, out, err); break;
    case ERD_FORMAT_PPM: st = erdp_write_ppm(image, out, err); break;
    default: st = erdp_write_pgm(image, out, err); break;
    }
    if (st != ERD_OK)
        out->size = base;
    return st;
}

erd_status erd_image_write_file(const erd_image *image, const char *path,
                                erd_image_format format, erd_error *err)
{
    erd_buffer b;
    erd_status st;
    if (image == NULL || path == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL image or path");
    if (format == ERD_FORMAT_AUTO && erd_image_format_from_path(path, &format) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "cannot choose a format from the file name (use .png, .tif, .tiff, "
                         ".pgm, .ppm or .pam)");
    st = erd_buffer_init(&b, &image->alloc);
    if (st != ERD_OK)
        return erdp_fail(err, st, "bad allocator");
    st = erd_image_write_buffer(image, format, &b, err);
    if (st == ERD_OK)
        st = erdp_write_file(path, b.data, b.size, err);
    erd_buffer_free(&b);
    return st;
}
