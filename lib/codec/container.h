/* The .erd container (formats/erd.md, "File layout"): what the writer and
 * the reader of the header share. */
#ifndef ERDP_CODEC_CONTAINER_H
#define ERDP_CODEC_CONTAINER_H

#include <stdint.h>

#define ERDP_HEADER_BYTES 28u
#define ERDP_VERSION_MAJOR 1u
#define ERDP_VERSION_MINOR 0u
/* Header flags (formats/erd.md 2): a decoder refuses a file with a flag it
 * does not know. GRID_LEAK (format 1.1): the payload may use the leaking
 * grid dither (a grid size code of 5..9, 5.3.2); such files are version
 * 1.1, the others stay 1.0, byte for byte. */
#define ERDP_FLAG_GRID_LEAK 0x0001u
#define ERDP_KNOWN_FLAGS ERDP_FLAG_GRID_LEAK
#define ERDP_VERSION_MINOR_LEAK 1u
/* Files of more than one channel (format 1.2) are version 1.2; a 1.0 or
 * 1.1 decoder refuses their channel count as unsupported. */
#define ERDP_VERSION_MINOR_CHANNELS 2u
/* The grid size code: k - 2 for the dither of 1.0, k - 2 + 5 for the
 * leaking one (k = log2 of the cell side, 2..6). */
#define ERDP_GRID_SIZE_LEAK 5u
#define ERDP_GRID_SIZE_MAX 9u

static const uint8_t erdp_signature[8] = {0x8A, 'E', 'R', 'D', 0x0D, 0x0A, 0x1A, 0x0A};

static inline void erdp_put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static inline uint32_t erdp_get32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

#endif
