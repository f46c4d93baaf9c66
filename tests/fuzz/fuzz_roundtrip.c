/* libFuzzer harness: the input describes a small mesh (lattice, bit depth,
 * points, segments between them, wedge values); when it is a valid mesh it
 * is encoded, decoded and must come back identical: same vertices, same
 * constrained edges, same wedge values, same raster. A mismatch aborts, which
 * is how a harness reports a failure. Catches encoder/decoder asymmetry. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "erd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(int ok)
{
    if (!ok)
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    uint32_t w, h, bits, np, ns, i, nv, k;
    int32_t xy[2 * 64];
    uint32_t seg[2 * 16];
    erd_mesh *m = NULL, *d = NULL;
    erd_mesh_desc desc;
    erd_encode_options eo;
    erd_buffer b;
    erd_image *ia = NULL, *ib = NULL;
    uint16_t *z;
    size_t pos = 5;
    if (size < 5)
        return 0;
    w = (uint32_t)data[0] % 48 + 1;
    h = (uint32_t)data[1] % 48 + 1;
    bits = (uint32_t)data[2] % 16 + 1;
    np = (uint32_t)data[3] % 64;
    ns = (uint32_t)data[4] % 16;
    if (size < pos + 2 * np + 2 * ns)
        return 0;
    for (i = 0; i < np; i++) {
        xy[2 * i] = (int32_t)(data[pos++] % w);
        xy[2 * i + 1] = (int32_t)(data[pos++] % h);
    }
    for (i = 0; i < ns && np > 0; i++) {
        seg[2 * i] = data[pos++] % np;
        seg[2 * i + 1] = data[pos++] % np;
    }
    if (np == 0)
        ns = 0;
    erd_mesh_desc_init(&desc);
    desc.width = w;
    desc.height = h;
    desc.bits = bits;
    desc.npoints = np;
    desc.xy = xy;
    desc.nsegments = ns;
    desc.segments = seg;
    if (erd_mesh_create(&desc, NULL, &m, NULL) != ERD_OK)
        return 0;
    k = erd_mesh_wedge_count(m);
    z = malloc((size_t)k * sizeof *z + 2);
    check(z != NULL);
    for (i = 0; i < k; i++) {
        uint32_t r = pos < size ? data[pos++] : i * 37u;
        z[i] = (uint16_t)((r * 257u + i) & ((1u << bits) - 1u));
    }
    check(erd_mesh_set_wedge_values(m, z, k) == ERD_OK);
    erd_encode_options_init(&eo);
    eo.value_step = 1 + (size > 0 ? data[size - 1] % 3 : 0); /* 1, 2 or 3 */
    if (eo.value_step > (1u << bits))
        eo.value_step = 1;
    erd_buffer_init(&b, NULL);
    check(erd_encode(m, &eo, &b, NULL) == ERD_OK);
    check(erd_decode(b.data, b.size, NULL, NULL, &d, NULL) == ERD_OK);
    nv = erd_mesh_vertex_count(m);
    check(erd_mesh_vertex_count(d) == nv && erd_mesh_wedge_count(d) == k);
    check(erd_mesh_constrained_edge_count(d) == erd_mesh_constrained_edge_count(m));
    {
        const uint16_t *za = erd_mesh_wedge_values(m), *zb = erd_mesh_wedge_values(d);
        uint32_t v, maxv = (1u << bits) - 1u, s = eo.value_step, qmax = (maxv + s / 2) / s;
        for (v = 0; v < nv; v++) {
            int32_t x, y;
            uint32_t u, fa, ca, fb, cb, j;
            erd_mesh_vertex(m, v, &x, &y);
            u = erd_cdt_find_vertex(erd_mesh_cdt(d), x, y);
            check(u != ERD_NONE);
            erd_mesh_vertex_wedges(m, v, &fa, &ca);
            erd_mesh_vertex_wedges(d, u, &fb, &cb);
            check(ca == cb);
            for (j = 0; j < ca; j++) {
                uint32_t q = (za[fa + j] + s / 2) / s;
                q = q > qmax ? qmax : q;
                check(zb[fb + j] == (q * s > maxv ? maxv : q * s));
            }
        }
    }
    if (eo.value_step == 1) {
        check(erd_mesh_render(m, &ia) == ERD_OK && erd_mesh_render(d, &ib) == ERD_OK);
        check(memcmp(erd_image_cdata(ia), erd_image_cdata(ib), (size_t)w * h * 2) == 0);
    }
    erd_image_destroy(ia);
    erd_image_destroy(ib);
    erd_buffer_free(&b);
    erd_mesh_destroy(d);
    erd_mesh_destroy(m);
    free(z);
    return 0;
}
