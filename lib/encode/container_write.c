/* The .erd writer (formats/erd.md, "File layout"): the public encode entry
 * points around the payload writer. */
#include <stdio.h>
#include <stddef.h>
#include <string.h>

#include "codec/container.h"
#include "codec/contexts.h"
#include "codec/crc32.h"
#include "encode/payload_write.h"
#include "model/mesh_impl.h"
#include "util/util.h"

void erd_encode_options_init(erd_encode_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->value_step = 0;
}

/* Options may come from an older caller with a smaller struct: fields
 * beyond its `size` take their defaults. */
static erd_status resolve_options(const erd_encode_options *o, erd_encode_options *out)
{
    erd_encode_options_init(out);
    if (o == NULL)
        return ERD_OK;
    if (o->size < sizeof(size_t) || o->size > sizeof *out)
        return ERD_E_INVALID_ARG;
    memcpy(out, o, o->size);
    out->size = sizeof *out;
    return ERD_OK;
}

static uint32_t gcd32(uint32_t a, uint32_t b)
{
    while (b != 0) { /* bounded: Euclid halves the pair every two steps */
        uint32_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* A step of 0: the largest step at which every wedge value of the group's
 * channels [c0, c1) re-quantises to itself. Grid values other than the top
 * one are multiples of the step, so the step divides their gcd; the gcd
 * itself is tried, else 1. */
static uint32_t exact_step(const erd_mesh *mesh, uint32_t c0, uint32_t c1)
{
    uint32_t bits = erd_mesh_bits(mesh), maxv = (1u << bits) - 1u, g = 0, s, qmax, k, c;
    uint32_t K = erd_mesh_wedge_count(mesh);
    for (c = c0; c < c1; c++) {
        const uint16_t *v = erd_mesh_channel_values(mesh, c);
        if (v == NULL)
            return 1;
        for (k = 0; k < K; k++)
            if (v[k] != maxv)
                g = gcd32(g, v[k]);
    }
    s = g == 0 || g > (1u << bits) ? (1u << bits) : g;
    qmax = (maxv + s / 2) / s;
    for (c = c0; c < c1; c++) {
        const uint16_t *v = erd_mesh_channel_values(mesh, c);
        for (k = 0; k < K; k++) {
            uint32_t q = (v[k] + s / 2) / s, z;
            if (q > qmax)
                q = qmax;
            z = (uint64_t)q * s > maxv ? maxv : q * s;
            if (z != v[k])
                return 1;
        }
    }
    return s;
}

/* The channels [c0, c1) of step group g (0 grey/luma, 1 chroma, 2 alpha);
 * an empty range when the mesh has no such group. */
static void group_channels(uint32_t channels, uint32_t g, uint32_t *c0, uint32_t *c1)
{
    static const uint8_t range[5][3][2] = {
        {{0, 0}, {0, 0}, {0, 0}},
        {{0, 1}, {0, 0}, {0, 0}},
        {{0, 1}, {0, 0}, {1, 2}},
        {{0, 1}, {1, 3}, {0, 0}},
        {{0, 1}, {1, 3}, {3, 4}},
    };
    *c0 = range[channels][g][0];
    *c1 = range[channels][g][1];
}

static erd_status encode_common(const erd_mesh *mesh, const erd_encode_options *o,
                                erd_buffer *out, int with_header, erd_error *err)
{
    uint32_t flags = 0, steps[3], channels, g;
    erd_encode_options opt;
    erd_buffer tmp;
    erd_status st;
    if (mesh == NULL || out == NULL || out->alloc.alloc == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL mesh or uninitialised buffer");
    if (resolve_options(o, &opt) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad options size");
    channels = erd_mesh_channels(mesh);
    if (channels < 1 || channels > 4)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh with %u channels", (unsigned)channels);
    steps[0] = opt.value_step;
    steps[1] = opt.chroma_value_step;
    steps[2] = opt.alpha_value_step;
    for (g = 0; g < 3; g++) {
        uint32_t c0, c1;
        if (steps[g] > (1u << erd_mesh_bits(mesh)))
            return erdp_fail(err, ERD_E_INVALID_ARG,
                             "value_step, chroma_value_step and alpha_value_step must be "
                             "0..2^bits");
        group_channels(channels, g, &c0, &c1);
        if (steps[g] == 0)
            steps[g] = c0 < c1 ? exact_step(mesh, c0, c1) : 1;
    }
    /* Build into a fresh buffer so that `out` stays unchanged on error. */
    tmp = *out;
    tmp.data = NULL;
    tmp.size = 0;
    tmp.capacity = 0;
    if (with_header && (st = erdp_buffer_reserve(&tmp, ERDP_HEADER_BYTES + 4096)) != ERD_OK)
        return erdp_fail(err, st, "out of memory");
    if (with_header)
        tmp.size = ERDP_HEADER_BYTES;
    st = erdp_payload_write(mesh, steps, &tmp, &flags, err);
    if (st == ERD_OK && with_header) {
        size_t n = tmp.size - ERDP_HEADER_BYTES;
        uint8_t *h = tmp.data, crc[4];
        if (n > UINT32_MAX - ERD_FILE_OVERHEAD) {
            erd_buffer_free(&tmp);
            return erdp_fail(err, ERD_E_UNSUPPORTED, "payload too large for the format");
        }
        memcpy(h, erdp_signature, 8);
        h[8] = ERDP_VERSION_MAJOR;
        /* the lowest minor version whose features the file uses */
        h[9] = channels > 1 ? ERDP_VERSION_MINOR_CHANNELS
               : flags != 0 ? ERDP_VERSION_MINOR_LEAK
                            : ERDP_VERSION_MINOR;
        h[10] = (uint8_t)(flags >> 8);
        h[11] = (uint8_t)flags;
        erdp_put32(h + 12, erd_mesh_width(mesh));
        erdp_put32(h + 16, erd_mesh_height(mesh));
        h[20] = (uint8_t)channels;
        h[21] = (uint8_t)erd_mesh_bits(mesh);
        h[22] = (uint8_t)erdp_colour_tag(channels);
        h[23] = 0; /* reserved */
        erdp_put32(h + 24, (uint32_t)n);
        erdp_put32(crc, erdp_crc32(0, tmp.data, tmp.size));
        st = erdp_buffer_append(&tmp, crc, 4);
        if (st != ERD_OK)
            erdp_fail(err, st, "out of memory");
    }
    if (st != ERD_OK) {
        erd_buffer_free(&tmp);
        return st;
    }
    erd_buffer_free(out);
    *out = tmp;
    return ERD_OK;
}

erd_status erd_encode(const erd_mesh *mesh, const erd_encode_options *o, erd_buffer *out,
                      erd_error *err)
{
    return encode_common(mesh, o, out, 1, err);
}

erd_status erd_payload_encode(const erd_mesh *mesh, const erd_encode_options *o,
                              erd_buffer *out, erd_error *err)
{
    return encode_common(mesh, o, out, 0, err);
}

erd_status erd_encode_file(const erd_mesh *mesh, const erd_encode_options *o,
                           const char *path, erd_error *err)
{
    erd_buffer b;
    erd_status st;
    if (path == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL path");
    if (mesh == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL mesh");
    erd_buffer_init(&b, &mesh->alloc);
    st = erd_encode(mesh, o, &b, err);
    if (st == ERD_OK)
        st = erdp_write_file(path, b.data, b.size, err);
    erd_buffer_free(&b);
    return st;
}
