/* erd_image: creation, copies and accessors. */
#include <string.h>

#include "image/image_impl.h"

erd_status erdp_image_check_size(uint32_t width, uint32_t height,
                                 uint32_t channels, size_t *samples)
{
    size_t n;
    if (width == 0 || height == 0 || width > ERD_MAX_DIMENSION ||
        height > ERD_MAX_DIMENSION || channels == 0 || channels > 4)
        return ERD_E_INVALID_ARG;
    if (erdp_mul_overflow(width, height, &n) || erdp_mul_overflow(n, channels, &n) ||
        erdp_mul_overflow(n, sizeof(uint16_t), samples))
        return ERD_E_LIMIT;
    *samples = n;
    return ERD_OK;
}

erd_status erd_image_create(uint32_t width, uint32_t height, uint32_t channels,
                            uint32_t bits, const erd_allocator *alloc,
                            erd_image **out)
{
    erd_allocator a;
    erd_image *img;
    size_t n;
    erd_status st;

    if (out == NULL || bits < 1 || bits > 16)
        return ERD_E_INVALID_ARG;
    st = erdp_image_check_size(width, height, channels, &n);
    if (st != ERD_OK)
        return st;
    st = erdp_allocator_resolve(alloc, &a);
    if (st != ERD_OK)
        return st;
    img = erdp_malloc(&a, sizeof *img);
    if (img == NULL)
        return ERD_E_NOMEM;
    img->data = erdp_calloc(&a, n, sizeof(uint16_t));
    if (img->data == NULL) {
        erdp_free(&a, img);
        return ERD_E_NOMEM;
    }
    img->alloc = a;
    img->width = width;
    img->height = height;
    img->channels = channels;
    img->bits = bits;
    img->colour_source = NULL;
    img->colour_planes = NULL;
    *out = img;
    return ERD_OK;
}

void erd_image_destroy(erd_image *image)
{
    erd_allocator a;
    if (image == NULL)
        return;
    a = image->alloc;
    erdp_free(&a, image->data);
    erdp_free(&a, image);
}

erd_status erd_image_clone(const erd_image *image, erd_image **out)
{
    erd_image *copy;
    erd_status st;
    if (image == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    st = erd_image_create(image->width, image->height, image->channels,
                          image->bits, &image->alloc, &copy);
    if (st != ERD_OK)
        return st;
    memcpy(copy->data, image->data,
           (size_t)image->width * image->height * image->channels * sizeof(uint16_t));
    *out = copy;
    return ERD_OK;
}

uint32_t erd_image_width(const erd_image *image) { return image ? image->width : 0; }
uint32_t erd_image_height(const erd_image *image) { return image ? image->height : 0; }
uint32_t erd_image_channels(const erd_image *image) { return image ? image->channels : 0; }
uint32_t erd_image_bits(const erd_image *image) { return image ? image->bits : 0; }

uint32_t erd_image_max_value(const erd_image *image)
{
    return image ? (uint32_t)((1u << image->bits) - 1u) : 0;
}

uint16_t *erd_image_data(erd_image *image) { return image ? image->data : NULL; }
const uint16_t *erd_image_cdata(const erd_image *image) { return image ? image->data : NULL; }

int erdp_image_channels_equal(const erd_image *img)
{
    size_t n = (size_t)img->width * img->height, i;
    uint32_t c, nc = img->channels;
    for (i = 0; i < n; i++)
        for (c = 1; c < nc; c++)
            if (img->data[i * nc + c] != img->data[i * nc])
                return 0;
    return 1;
}
