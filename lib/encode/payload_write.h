/*
 * The .erd payload writer (formats/erd.md, "Payload"): one arithmetic-coded
 * stream params -> polylines -> points -> wedge values, every model starting
 * at p = 1/2. Used by the container writer and the headerless payload API.
 */
#ifndef ERDP_ENCODE_PAYLOAD_WRITE_H
#define ERDP_ENCODE_PAYLOAD_WRITE_H

#include "erd.h"

/* Append the payload of `mesh` to `out`, values on the grid of value_step.
 * *flags (optional) receives the header flags the payload needs
 * (ERDP_FLAG_*, codec/container.h). */
erd_status erdp_payload_write(const erd_mesh *mesh, uint32_t value_step, erd_buffer *out,
                              uint32_t *flags, erd_error *err);

#endif
