/* The colour transform of colour meshes (formats/raster.md, "Channels"):
 * R, G, B <-> Y, Co, Cg, every channel kept in 0 .. 2^bits - 1 so that
 * the three planes are grey models like any other. Alpha passes through.
 *
 * The inverse is normative (every renderer applies it per pixel, after
 * interpolating the planes); it is adds and subtracts only, so it is exact
 * in any integer width. The forward transform is the encoder's choice; the
 * one here rounds to the nearest and inverts exactly on R = G = B (grey
 * input gives Co = Cg = 2^(bits-1), the neutral chroma). */
#ifndef ERDP_MODEL_COLOUR_H
#define ERDP_MODEL_COLOUR_H

#include "util/util.h"

/* The image's interleaved samples (npix pixels of `channels`, 1..4) as
 * planes: plane c at planes + c * npix. 1 and 2 channels are copied. */
void erdp_colour_forward(const uint16_t *samples, size_t npix, uint32_t channels,
                         uint32_t bits, uint16_t *planes);

/* The planes back as interleaved samples (the normative inverse). */
void erdp_colour_inverse(const uint16_t *planes, size_t npix, uint32_t channels,
                         uint32_t bits, uint16_t *samples);

/* What an error in channel c of a `channels`-channel model costs in the
 * image's samples relative to one in channel 0 (formats/raster.md 6: R, G,
 * B take 3 dY^2 + 2 dCo^2 + 3 dCg^2, so Co 2/3; Cg and alpha 1). */
double erdp_colour_weight(uint32_t channels, uint32_t c);

/* The neutral value of channel c of a `channels`-channel model. */
uint16_t erdp_colour_neutral(uint32_t channels, uint32_t c, uint32_t bits);

#endif
