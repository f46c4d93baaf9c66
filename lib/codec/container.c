/* The .erd container (formats/erd.md, "File layout") and the public
 * encode/decode entry points. */
#include <stdio.h>
#include <stddef.h>
#include <string.h>

#include "codec/crc32.h"
#include "codec/payload.h"
#include "util/util.h"

#define HEADER_BYTES 28u
#define VERSION_MAJOR 1u
#define VERSION_MINOR 0u

static const uint8_t signature[8] = {0x8A, 'E', 'R', 'D', 0x0D, 0x0A, 0x1A, 0x0A};

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static uint32_t get32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

void erd_encode_options_init(erd_encode_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->value_step = 0;
}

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

/* Options and limits may come from an older caller with a smaller struct:
 * fields beyond its `size` take their defaults. */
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

static uint32_t gcd32(uint32_t a, uint32_t b)
{
    while (b != 0) { /* bounded: Euclid halves the pair every two steps */
        uint32_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* value_step 0: the largest step at which every wedge value re-quantises to
 * itself. Grid values other than the top one are multiples of the step, so
 * the step divides their gcd; the gcd itself is tried, else 1. */
static uint32_t exact_step(const erd_mesh *mesh)
{
    const uint16_t *v = erd_mesh_wedge_values(mesh);
    uint32_t bits = erd_mesh_bits(mesh), maxv = (1u << bits) - 1u, g = 0, s, qmax, k;
    uint32_t K = erd_mesh_wedge_count(mesh);
    if (v == NULL)
        return 1;
    for (k = 0; k < K; k++)
        if (v[k] != maxv)
            g = gcd32(g, v[k]);
    s = g == 0 || g > (1u << bits) ? (1u << bits) : g;
    qmax = (maxv + s / 2) / s;
    for (k = 0; k < K; k++) {
        uint32_t q = (v[k] + s / 2) / s, z;
        if (q > qmax)
            q = qmax;
        z = (uint64_t)q * s > maxv ? maxv : q * s;
        if (z != v[k])
            return 1;
    }
    return s;
}

static erd_status encode_common(const erd_mesh *mesh, const erd_encode_options *o,
                                erd_buffer *out, int with_header, erd_error *err)
{
    erd_encode_options opt;
    erd_buffer tmp;
    erd_status st;
    if (mesh == NULL || out == NULL || out->alloc.alloc == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL mesh or uninitialised buffer");
    if (resolve_options(o, &opt) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad options size");
    if (opt.value_step > (1u << erd_mesh_bits(mesh)))
        return erdp_fail(err, ERD_E_INVALID_ARG, "value_step must be 0..2^bits");
    if (opt.value_step == 0)
        opt.value_step = exact_step(mesh);
    /* Build into a fresh buffer so that `out` stays unchanged on error. */
    tmp = *out;
    tmp.data = NULL;
    tmp.size = 0;
    tmp.capacity = 0;
    if (with_header && (st = erdp_buffer_reserve(&tmp, HEADER_BYTES + 4096)) != ERD_OK)
        return erdp_fail(err, st, "out of memory");
    if (with_header)
        tmp.size = HEADER_BYTES;
    st = erdp_payload_write(mesh, opt.value_step, &tmp, err);
    if (st == ERD_OK && with_header) {
        size_t n = tmp.size - HEADER_BYTES;
        uint8_t *h = tmp.data, crc[4];
        if (n > UINT32_MAX - ERD_FILE_OVERHEAD) {
            erd_buffer_free(&tmp);
            return erdp_fail(err, ERD_E_UNSUPPORTED, "payload too large for the format");
        }
        memcpy(h, signature, 8);
        h[8] = VERSION_MAJOR;
        h[9] = VERSION_MINOR;
        h[10] = 0;
        h[11] = 0;
        put32(h + 12, erd_mesh_width(mesh));
        put32(h + 16, erd_mesh_height(mesh));
        h[20] = 1; /* channels */
        h[21] = (uint8_t)erd_mesh_bits(mesh);
        h[22] = 0; /* colour tag */
        h[23] = 0; /* reserved */
        put32(h + 24, (uint32_t)n);
        put32(crc, erdp_crc32(0, tmp.data, tmp.size));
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
    FILE *f;
    if (path == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL path");
    erd_buffer_init(&b, NULL);
    st = erd_encode(mesh, o, &b, err);
    if (st != ERD_OK)
        return st;
    f = fopen(path, "wb");
    if (f == NULL) {
        erd_buffer_free(&b);
        return erdp_fail(err, ERD_E_IO, "cannot open for writing");
    }
    if (fwrite(b.data, 1, b.size, f) != b.size)
        st = erdp_fail(err, ERD_E_IO, "write failed");
    if (fclose(f) != 0 && st == ERD_OK)
        st = erdp_fail(err, ERD_E_IO, "write failed");
    erd_buffer_free(&b);
    return st;
}

/* Container checks, in the order of formats/erd.md "Errors". */
static erd_status parse_header(const uint8_t *p, size_t size, const erd_decode_limits *lim,
                               erd_file_info *info, erd_error *err)
{
    uint32_t n, w, h, stored, computed;
    if (size < ERD_FILE_OVERHEAD)
        return erdp_fail(err, ERD_E_FORMAT, "file too short (%zu bytes)", size);
    if (memcmp(p, signature, 8) != 0)
        return erdp_fail(err, ERD_E_FORMAT, "not an .erd file (bad signature)");
    n = get32(p + 24);
    if ((uint64_t)n + ERD_FILE_OVERHEAD != size)
        return erdp_fail(err, ERD_E_FORMAT, "payload length %u does not match the file size",
                         (unsigned)n);
    stored = get32(p + HEADER_BYTES + n);
    computed = erdp_crc32(0, p, HEADER_BYTES + (size_t)n);
    if (info != NULL) {
        info->crc_stored = stored;
        info->crc_computed = computed;
    }
    if (stored != computed && !(lim->flags & ERD_DECODE_IGNORE_CRC))
        return erdp_fail(err, ERD_E_CHECKSUM, "CRC-32 mismatch (stored %08x, computed %08x)",
                         (unsigned)stored, (unsigned)computed);
    if (p[8] != VERSION_MAJOR)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "major version %u", (unsigned)p[8]);
    if (p[10] != 0 || p[11] != 0)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "unknown flags 0x%04x",
                         (unsigned)(p[10] << 8 | p[11]));
    w = get32(p + 12);
    h = get32(p + 16);
    if (w < 1 || w > ERD_MAX_DIMENSION || h < 1 || h > ERD_MAX_DIMENSION)
        return erdp_fail(err, ERD_E_FORMAT, "size %ux%u outside 1..65535", (unsigned)w,
                         (unsigned)h);
    if (p[20] != 1)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "%u channels", (unsigned)p[20]);
    if (p[21] < 1 || p[21] > 16)
        return erdp_fail(err, ERD_E_FORMAT, "bit depth %u outside 1..16", (unsigned)p[21]);
    if (p[22] != 0)
        return erdp_fail(err, ERD_E_UNSUPPORTED, "colour tag %u", (unsigned)p[22]);
    if (p[23] != 0)
        return erdp_fail(err, ERD_E_FORMAT, "reserved byte is not 0");
    if ((uint64_t)w * h > lim->max_pixels)
        return erdp_fail(err, ERD_E_LIMIT, "%ux%u pixels exceed the limit", (unsigned)w,
                         (unsigned)h);
    if (info != NULL) {
        info->version_major = p[8];
        info->version_minor = p[9];
        info->flags = 0;
        info->width = w;
        info->height = h;
        info->channels = 1;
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
    return erdp_payload_read(p + HEADER_BYTES, size - ERD_FILE_OVERHEAD, get32(p + 12),
                             get32(p + 16), p[21], &lim, alloc, out, info, err);
}

erd_status erd_decode(const void *data, size_t size, const erd_decode_limits *limits,
                      const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    return decode_common(data, size, limits, alloc, NULL, out, err);
}

erd_status erd_payload_decode(const void *data, size_t size, uint32_t width, uint32_t height,
                              uint32_t bits, const erd_decode_limits *limits,
                              const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    erd_decode_limits lim;
    if ((data == NULL && size > 0) || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL data or output");
    if (width < 1 || width > ERD_MAX_DIMENSION || height < 1 ||
        height > ERD_MAX_DIMENSION || bits < 1 || bits > 16)
        return erdp_fail(err, ERD_E_INVALID_ARG, "width, height or bits out of range");
    if (resolve_limits(limits, &lim) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bad limits size");
    return erdp_payload_read(data, size, width, height, bits, &lim, alloc, out, NULL, err);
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
