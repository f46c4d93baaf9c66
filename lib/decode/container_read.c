/* The .erd reader (formats/erd.md, "File layout" and "Errors"): the public
 * decode entry points around the payload reader. */
#include <stdio.h>
#include <stddef.h>
#include <string.h>

#include "codec/container.h"
#include "codec/contexts.h"
#include "codec/crc32.h"
#include "decode/payload_read.h"
#include "util/util.h"

void erd_decode_limits_init(erd_decode_limits *l)
{
    if (l == NULL)
        return;
    memset(l, 0, sizeof *l);
    l->size = sizeof *l;
    l->max_pixels = (uint64_t)1 << 26;
    l->max_vertices = (uint32_t)1 << 22;
    l->max_memory = (uint64_t)1 << 30;
    l->flags = 0;
}

/* Limits may come from an older caller with a smaller struct: fields beyond
 * its `size` take their defaults. */
static erd_status resolve_limits(const erd_decode_limits *l, erd_decode_limits *out)
{
    erd_decode_limits_init(out);
    if (l == NULL)
        return ERD_OK;
    if (l->size < sizeof(size_t) || l->size > sizeof *out)
        return ERD_E_INVALID_ARG;
    memcpy(out, l, l->size);
    out->size = sizeof *out;
    return ERD_OK;
}

/* Container checks, in the order of formats/erd.md "Errors". */
static erd_status parse_header(const uint8_t *p, size_t size, const erd_decode_limits *lim,
                               erd_file_info *info, erd_error *err)
{
    uint32_t n, w, h, stored, computed;
    if (size < ERD_FILE_OVERHEAD)
        return erdp_fail(err, ERD_E_FORMAT, "file too short (%zu bytes)", size);
    if (memcmp(p, erdp_signature, 8) != 0)
        return erdp_fail(err, ERD_E_FORMAT, "not an .erd file (bad erdp_signature)");
    n = erdp_get32(p + 24);
    if ((uint64_t)n + ERD_FILE_OVERHEAD != size)
        return erdp_fail(err, ERD_E_FORMAT, "payload length %u does not match the file size",
                         (unsigned)n);
    stored = erdp_get32(p + ERDP_HEADER_BYTES + n);
    computed = erdp_crc32(0, p, ERDP_HEADER_BYTES + (size_t)n);
    if (info != NULL) {
        info->crc_stored = stored;
        info->crc_computed = computed;
    }
    if (stored != computed && !(lim->flags & ERD_DECODE_IGNORE_CRC))
        return erdp_fail(err, ERD_E_CHECKSUM, "CRC-32 mismatch (stored %08x, computed %08x)",
                         (unsigned)stored, (unsigned)computed);
    if (p[8] != ERDP_VERSION_MAJOR)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "major version %u", (unsigned)p[8]);
    if (((unsigned)(p[10] << 8 | p[11]) & ~ERDP_KNOWN_FLAGS) != 0)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "unknown flags 0x%04x",
                         (unsigned)(p[10] << 8 | p[11]) & ~ERDP_KNOWN_FLAGS);
    w = erdp_get32(p + 12);
    h = erdp_get32(p + 16);
    if (w < 1 || w > ERD_MAX_DIMENSION || h < 1 || h > ERD_MAX_DIMENSION)
        return erdp_fail(err, ERD_E_FORMAT, "size %ux%u outside 1..65535", (unsigned)w,
                         (unsigned)h);
    if (p[20] < 1 || p[20] > ERDP_MAX_CHANNELS)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "%u channels", (unsigned)p[20]);
    if (p[21] < 1 || p[21] > 16)
        return erdp_fail(err, ERD_E_FORMAT, "bit depth %u outside 1..16", (unsigned)p[21]);
    /* each channel count has exactly one colour model (formats/erd.md 2) */
    if (p[22] != erdp_colour_tag(p[20]))
        return erdp_fail(err, ERD_E_UNSUPPORTED, "colour tag %u with %u channels",
                         (unsigned)p[22], (unsigned)p[20]);
    if (p[23] != 0)
        return erdp_fail(err, ERD_E_FORMAT, "reserved byte is not 0");
    if ((uint64_t)w * h > lim->max_pixels)
        return erdp_fail(err, ERD_E_LIMIT, "%ux%u pixels exceed the limit", (unsigned)w,
                         (unsigned)h);
    if (info != NULL) {
        info->version_major = p[8];
        info->version_minor = p[9];
        info->flags = (uint32_t)(p[10] << 8 | p[11]);
        info->width = w;
        info->height = h;
        info->channels = p[20];
        info->colour_tag = p[22];
        info->bits = p[21];
        info->file_bytes = size;
        info->payload_bytes = n;
    }
    return ERD_OK;
}

static erd_status decode_common(const void *data, size_t size, const erd_decode_limits *limits,
                                const erd_allocator *alloc, erd_file_info *info,
                                erd_mesh **out, erd_error *err)
{
    const uint8_t *p = data;
    erd_decode_limits lim;
    erd_status st;
    if ((data == NULL && size > 0) || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL data or output");
    if (resolve_limits(limits, &lim) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad limits size");
    st = parse_header(p, size, &lim, info, err);
    if (st != ERD_OK)
        return st;
    return erdp_payload_read(p + ERDP_HEADER_BYTES, size - ERD_FILE_OVERHEAD, erdp_get32(p + 12),
                             erdp_get32(p + 16), p[21], p[20], &lim, alloc, out, info, err);
}

erd_status erd_decode(const void *data, size_t size, const erd_decode_limits *limits,
                      const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    return decode_common(data, size, limits, alloc, NULL, out, err);
}

erd_status erd_payload_decode_channels(const void *data, size_t size, uint32_t width,
                                       uint32_t height, uint32_t bits, uint32_t channels,
                                       const erd_decode_limits *limits,
                                       const erd_allocator *alloc, erd_mesh **out,
                                       erd_error *err)
{
    erd_decode_limits lim;
    if ((data == NULL && size > 0) || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL data or output");
    if (width < 1 || width > ERD_MAX_DIMENSION || height < 1 ||
        height > ERD_MAX_DIMENSION || bits < 1 || bits > 16)
        return erdp_fail(err, ERD_E_INVALID_ARG, "width, height or bits out of range");
    if (channels < 1 || channels > ERDP_MAX_CHANNELS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "channels must be 1..4");
    if (resolve_limits(limits, &lim) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad limits size");
    return erdp_payload_read(data, size, width, height, bits, channels, &lim, alloc, out, NULL,
                             err);
}

erd_status erd_payload_decode(const void *data, size_t size, uint32_t width, uint32_t height,
                              uint32_t bits, const erd_decode_limits *limits,
                              const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    return erd_payload_decode_channels(data, size, width, height, bits, 1, limits, alloc, out,
                                       err);
}

erd_status erd_inspect(const void *data, size_t size, const erd_decode_limits *limits,
                       const erd_allocator *alloc, erd_file_info *info, erd_mesh **out_mesh,
                       erd_error *err)
{
    erd_file_info tmp;
    erd_mesh *mesh = NULL;
    erd_status st;
    /* 0.1's layout ended before points_mode; an older caller gets its part */
    if (info == NULL || info->size < offsetof(erd_file_info, points_mode) ||
        info->size > sizeof *info)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "info->size must be sizeof(erd_file_info) (or an older layout's)");
    memset(&tmp, 0, sizeof tmp);
    tmp.size = sizeof tmp;
    st = decode_common(data, size, limits, alloc, &tmp, &mesh, err);
    if (st != ERD_OK)
        return st;
    (void)erdp_output_write(info, &tmp, sizeof tmp, offsetof(erd_file_info, points_mode));
    if (out_mesh != NULL)
        *out_mesh = mesh;
    else
        erd_mesh_destroy(mesh);
    return ERD_OK;
}

erd_status erd_decode_file(const char *path, const erd_decode_limits *limits,
                           const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    erd_decode_limits lim;
    erd_allocator a;
    uint8_t *buf;
    long len;
    size_t got;
    erd_status st;
    FILE *f;
    if (path == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL path or output");
    if (resolve_limits(limits, &lim) != ERD_OK || erdp_allocator_resolve(alloc, &a) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad limits or allocator");
    f = fopen(path, "rb");
    if (f == NULL)
        return erdp_fail(err, ERD_E_IO, "cannot open");
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return erdp_fail(err, ERD_E_IO, "cannot determine the file size");
    }
    if ((uint64_t)len > lim.max_memory) {
        fclose(f);
        return erdp_fail(err, ERD_E_LIMIT, "file of %ld bytes exceeds the memory limit", len);
    }
    buf = erdp_malloc(&a, (size_t)len);
    if (buf == NULL) {
        fclose(f);
        return erdp_fail(err, ERD_E_NOMEM, "out of memory");
    }
    got = fread(buf, 1, (size_t)len, f);
    fclose(f);
    if (got != (size_t)len) {
        erdp_free(&a, buf);
        return erdp_fail(err, ERD_E_IO, "read failed");
    }
    st = erd_decode(buf, got, &lim, alloc, out, err);
    erdp_free(&a, buf);
    return st;
}
