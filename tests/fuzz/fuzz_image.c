/* libFuzzer harness: the image readers (PNG, TIFF, PGM, PPM, PAM by
 * content) through erd_image_read_memory, with a small pixel limit, once
 * as the file is (colour kept) and once with ERD_READ_TO_GREY. A colour
 * image that reads must also survive the way back: written as PPM/PAM and
 * read again it gives the same samples (abort() otherwise, which the
 * fuzzer reports). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "erd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void round_trip(const erd_image *img)
{
    erd_buffer b;
    erd_image *back = NULL;
    size_t n = (size_t)erd_image_width(img) * erd_image_height(img) * erd_image_channels(img);
    if (erd_buffer_init(&b, NULL) != ERD_OK)
        return;
    if (erd_image_write_buffer(img, ERD_FORMAT_PPM, &b, NULL) == ERD_OK) {
        if (erd_image_read_memory(b.data, b.size, NULL, &back, NULL) != ERD_OK ||
            erd_image_channels(back) != erd_image_channels(img) ||
            erd_image_bits(back) != erd_image_bits(img) ||
            memcmp(erd_image_cdata(back), erd_image_cdata(img), n * sizeof(uint16_t)) != 0)
            abort();
        erd_image_destroy(back);
    }
    erd_buffer_free(&b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    erd_read_options o;
    erd_image *img = NULL;
    erd_read_options_init(&o);
    o.max_pixels = (uint64_t)1 << 22;
    if (erd_image_read_memory(data, size, &o, &img, NULL) == ERD_OK) {
        if (erd_image_channels(img) > 1)
            round_trip(img);
        erd_image_destroy(img);
    }
    o.flags = ERD_READ_TO_GREY;
    if (erd_image_read_memory(data, size, &o, &img, NULL) == ERD_OK)
        erd_image_destroy(img);
    return 0;
}
