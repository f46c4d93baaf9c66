/* The .erd container (formats/erd.md, "File layout"): what the writer and
 * the reader of the header share. */
#ifndef ERDP_CODEC_CONTAINER_H
#define ERDP_CODEC_CONTAINER_H

#include <stdint.h>

#define ERDP_HEADER_BYTES 28u
#define ERDP_VERSION_MAJOR 1u
#define ERDP_VERSION_MINOR 0u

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
