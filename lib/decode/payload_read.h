/*
 * The .erd payload reader (formats/erd.md, "Payload"), used by the
 * container reader and the headerless payload API.
 */
#ifndef ERDP_DECODE_PAYLOAD_READ_H
#define ERDP_DECODE_PAYLOAD_READ_H

#include "erd.h"

/* Decode a payload of `channels` value channels for a width x height x bits
 * lattice (already validated: 1..65535, 1..16, 1..4). `info` (optional) receives counts and section sizes. */
erd_status erdp_payload_read(const uint8_t *data, size_t size, uint32_t width,
                             uint32_t height, uint32_t bits, uint32_t channels,
                             const erd_decode_limits *limits, const erd_allocator *alloc,
                             erd_mesh **out, erd_file_info *info, erd_error *err);

#endif
