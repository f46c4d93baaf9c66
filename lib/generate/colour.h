/* erd_generate() of an image with more than one channel. */
#ifndef ERDP_GENERATE_COLOUR_H
#define ERDP_GENERATE_COLOUR_H

#include "util/util.h"

/* The mesh of a grey+alpha, RGB or RGBA image (formats/raster.md,
 * "Channels"): one geometry for every channel, then each channel's values.
 * Arguments as erd_generate_with_report(); image has 2..4 channels. */
erd_status erdp_generate_colour(const erd_image *image, const erd_generate_options *o,
                                erd_mesh **out, erd_generate_report *report, erd_error *err);

#endif
