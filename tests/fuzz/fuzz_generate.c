/* libFuzzer harness: the input is a small image (first bytes: width,
 * height 1..40, bit depth 1..16 in the low nibble and 1..4 channels in the
 * high one (old seeds: grey), target density, settings; then the samples,
 * repeated to fill the image). The generator makes a mesh with the
 * codec defaults and grid cells of 4, 8 or 16 pixels, or with the per-vertex
 * defaults (oversampling and decimation, an occupancy map in the file); it
 * must have exactly the asked number of vertices and come back from encode +
 * decode with the same vertices and the same raster. This fuzzes the
 * generator on arbitrary images and the grid points of the codec (format
 * mode 1) from both sides. A mismatch aborts. */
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
    uint32_t w, h, bits, ch, i, npix, maxv;
    erd_image *img = NULL, *ra = NULL, *rb = NULL;
    erd_generate_options o;
    erd_mesh *m = NULL, *d = NULL;
    erd_buffer b;
    uint16_t *px;
    if (size < 5)
        return 0;
    w = (uint32_t)data[0] % 40 + 1;
    h = (uint32_t)data[1] % 40 + 1;
    bits = (uint32_t)data[2] % 16 + 1;
    ch = ((uint32_t)data[2] >> 4) % 4 + 1;
    npix = w * h;
    maxv = (1u << bits) - 1u;
    check(erd_image_create(w, h, ch, bits, NULL, &img) == ERD_OK);
    px = erd_image_data(img);
    for (i = 0; i < npix * ch; i++) { /* the sample bytes, repeated as needed */
        uint32_t v = size > 5 ? data[5 + i % (size - 5)] : 0;
        px[i] = (uint16_t)((v * 257u) & maxv);
    }
    if (data[4] % 4 == 3) {
        erd_generate_options_init(&o);
    } else {
        erd_generate_options_init_codec(&o);
        check(erd_generate_options_set_number(&o, "ed_grid_block", (double)(4u << (data[4] % 4)),
                                              NULL) == ERD_OK); /* 4, 8, 16 */
    }
    o.density = (double)(data[3] % 50 + 1) / 100.0; /* 1..50 % */
    if (erd_generate(img, &o, &m, NULL) != ERD_OK) {
        erd_image_destroy(img);
        return 0; /* e.g. fewer pixels than corners need: a clean refusal */
    }
    {
        uint32_t corners = npix == 1 ? 1 : (w == 1 || h == 1) ? 2 : 4;
        uint32_t want = (uint32_t)(o.density * npix + 0.5);
        check(erd_mesh_vertex_count(m) == (want < corners ? corners : want));
    }
    check(erd_buffer_init(&b, NULL) == ERD_OK);
    check(erd_encode(m, NULL, &b, NULL) == ERD_OK);
    check(erd_decode(b.data, b.size, NULL, NULL, &d, NULL) == ERD_OK);
    check(erd_mesh_vertex_count(d) == erd_mesh_vertex_count(m));
    check(erd_mesh_wedge_count(d) == erd_mesh_wedge_count(m));
    check(erd_mesh_channels(d) == ch && erd_mesh_channels(m) == ch);
    check(erd_mesh_constrained_edge_count(d) == erd_mesh_constrained_edge_count(m));
    for (i = 0; i < erd_mesh_vertex_count(m); i++) {
        int32_t x, y;
        check(erd_mesh_vertex(m, i, &x, &y) == ERD_OK);
        check(erd_cdt_find_vertex(erd_mesh_cdt(d), x, y) != ERD_NONE);
    }
    check(erd_mesh_render(m, &ra) == ERD_OK && erd_mesh_render(d, &rb) == ERD_OK);
    check(memcmp(erd_image_cdata(ra), erd_image_cdata(rb), (size_t)npix * ch * 2) == 0);
    erd_image_destroy(ra);
    erd_image_destroy(rb);
    erd_buffer_free(&b);
    erd_mesh_destroy(d);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
    return 0;
}
