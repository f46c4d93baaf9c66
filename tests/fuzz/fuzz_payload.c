/* libFuzzer harness: a headerless payload. The first three bytes choose the
 * lattice (width, height 1..256), the bit depth (1..16: the low four bits of
 * the third) and the channel count (1..4: its bits 4 and 5), so the fuzzer
 * reaches the coder and the CDT without a container to get right. */
#include <stddef.h>
#include <stdint.h>

#include "erd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    erd_decode_limits l;
    erd_mesh *m = NULL;
    if (size < 3)
        return 0;
    erd_decode_limits_init(&l);
    l.max_vertices = (uint32_t)1 << 16;
    l.max_memory = (uint64_t)1 << 28;
    if (erd_payload_decode_channels(data + 3, size - 3, (uint32_t)data[0] + 1,
                                    (uint32_t)data[1] + 1, (uint32_t)(data[2] % 16) + 1,
                                    (uint32_t)((data[2] >> 4) & 3) + 1, &l, NULL, &m,
                                    NULL) == ERD_OK) {
        erd_image *img = NULL;
        if (erd_mesh_render(m, &img) == ERD_OK)
            erd_image_destroy(img);
        erd_mesh_destroy(m);
    }
    return 0;
}
