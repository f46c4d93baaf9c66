/* Private layout of erd_image, shared by the image module's files. */
#ifndef ERDP_IMAGE_IMPL_H
#define ERDP_IMAGE_IMPL_H

#include "util/util.h"

struct erd_image {
    erd_allocator alloc;
    uint32_t width, height, channels, bits;
    uint16_t *data;
    /* Internal, NULL but in the generator: the colour image behind this
     * one-channel geometry plane, whose channels the edge detector, the
     * density and greedy insertion may read (their colour_* options). Not
     * owned; clones drop it. */
    const struct erd_image *colour_source;
    /* With colour_source: its planes (model/colour.h), made once for all. */
    const uint16_t *colour_planes;
};

/* 1 when every pixel's channels are equal (a grey image stored as colour). */
int erdp_image_channels_equal(const erd_image *img);

/* Validate dimensions and compute the sample count; ERD_E_INVALID_ARG or
 * ERD_E_LIMIT on failure. */
erd_status erdp_image_check_size(uint32_t width, uint32_t height,
                                 uint32_t channels, size_t *samples);

#endif
