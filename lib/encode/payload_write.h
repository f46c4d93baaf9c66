/*
 * The .erd payload writer (formats/erd.md, "Payload"): one arithmetic-coded
 * stream params -> polylines -> points -> wedge values, every model starting
 * at p = 1/2. Used by the container writer and the headerless payload API.
 */
#ifndef ERDP_ENCODE_PAYLOAD_WRITE_H
#define ERDP_ENCODE_PAYLOAD_WRITE_H

#include "erd.h"

/* Append the payload of `mesh` to `out`, values on the grid of steps[0]
 * (grey or luma), steps[1] (chroma) and steps[2] (alpha); the steps of
 * groups the mesh lacks are ignored but must be valid (1..2^bits).
 * *flags (optional) receives the header flags the payload needs
 * (ERDP_FLAG_*, codec/container.h). */
erd_status erdp_payload_write(const erd_mesh *mesh, const uint32_t steps[3], erd_buffer *out,
                              uint32_t *flags, erd_error *err);

#endif
