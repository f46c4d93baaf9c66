/* Formats 1.0, 1.1 and 1.2 are frozen (formats/erd.md 11): the golden vectors of
 * formats/vectors/ as they were when it was frozen, held here as constants.
 *
 * These hashes are deliberately not read from SHA256SUMS and nothing
 * regenerates them (ERD_WRITE_VECTORS rewrites the vectors and SHA256SUMS,
 * never this file). If this test fails, a change broke files that decoders
 * must read forever: it must not land. Change the format through the minor
 * version or the flags instead (formats/erd.md 2, 11), and add vectors for
 * the new version beside these. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sha256.h"
#include "testutil.h"

static const struct frozen_vector {
    const char *name;
    const char *file_sha256; /* the file's bytes */
    const char *pgm_sha256;  /* its decoded raster as the PGM, PPM or PAM of formats/erd.md 9 */
} frozen[] = {
    {"v1-1x1-8bit.erd",
     "7dcb9d74ca8ad2f81fa2dabd867b8667b1ad6aa5d785847b65703f2acfca5b2f",
     "fded6c59090cbe246a3e0c0184682b119c32f46f988f697e83698da6c102d46e"},
    {"v2-9x1-8bit.erd",
     "e0481cf709555f177a1fc7fec8ee835e5435df33f7c4a0f0cb06b551ad7e7839",
     "07aa0e29570b4463cde589d4e4f1e4423001527300c1ef3c300cb4df3cc6bd53"},
    {"v3-16x16-8bit.erd",
     "5ecb43e77467a97509598ac4f1750c13d037917348461f863357c8264f2273e2",
     "24236a8643ec54ef0f8b33a4f683329fb58b33ab8c5818fd5051ad846d72eb4e"},
    {"v4-64x48-12bit.erd",
     "e935850444ee54c5900da0772c5c26c856a793ec6d1595ff47a5c472f3adfc18",
     "0986f105e878a67fa40cdd31da79d1a67258efbf43f81296e946620dce85d2e1"},
    {"v5-40x30-8bit-q.erd",
     "b8478aab56b90b1e5919555c934fb031f942ab17e1694e1858db135222893c84",
     "cc0e3bdd8b0614ed592f0e057b3920d4616c483e95e911c2f200b4c794f968e2"},
    {"v6-33x20-1bit.erd",
     "f6b6acf807d086ca8360d89434f6436b3cad710ad15922418202d2331a0798c2",
     "34cdc86d1de7d0e11344fa861752911445ff4d3f475d0d6171e597cd7599341e"},
    {"v7-48x40-8bit-q-grid.erd",
     "a5f7504f89d4fa9101255f96dfd3d1bf4729193fd1e5f954dc940df67d183fcb",
     "223f06e5d33724e90d23d6a46f96122ead59cccb5b0e06d632b7a436666480e3"},
    {"v8-70x21-10bit-grid.erd",
     "9079838ee753724eaf9feca03dc814e83971b6ac8fc571badbc840f947ac1b8c",
     "df600d8557177888e12398cfb8eab31a42eb9aa587e5d9e6ac80d74760fe3f01"},
    {"v9-20x12-8bit-split.erd",
     "a01436a6509549661dc9701acc6a2f14d164a5228190eff52fc9f05db49b7e06",
     "4a434d4df347269a0c8a38f74889abe262d6160f56578f6660a9bebf1a3b69ed"},
    {"v10-12x10-8bit-border-edges.erd",
     "1d048520583f891dcecfe10dd307051879b4ec44a7a9a28c2ca4a410533663c3",
     "b9bbfc59642a251deb75263874a93ee05d421062308bc8bc3fa00ac3daa562c4"},
    {"v11-8x22-8bit-near-budget.erd",
     "103901c9edb58373460d2e46aea2f23c0877ff628e72da7153cee14a04ad3e5e",
     "2ce167e898b2adf099f457be2d5af43974690231ccdbd6ae467ebbf9afdc97db"},
    {"v12-10x8-8bit-prev-wedge.erd",
     "f77490956a9faeb0e1da4dd0f3772237f0d0814b6f0847c2b257a5a80b0a55e8",
     "15cfddd4e03042301f906a617e9b7ba30ee7a691dde14e9b8de99a7d8ed1bb0f"},
    {"v13-16x12-8bit-junctions.erd",
     "2faef73d8f2868a274af17fa11f29811bdf26696aa352d619115d08c36963fd3",
     "fd3f8c222289e1538a50426c0445feffa58ddececf6099fa4fbdb05b990c3ef7"},
    {"v14-12x10-8bit-left-border.erd",
     "527838e6d63cd87d471863e9a2599c678a69fafcbe3146f34e685fa019d09810",
     "44b9d3672560994ef06f5fb57f0f1e9d943c7e3427f0a096989d2ebdb10506ea"},
    {"v15-12x9-16bit-extremes.erd",
     "886ee5cd9ca3fe27181e22e8ea429c66aad2040638521718ccf7968b46f7aae4",
     "259d58df47e831276bfe472cdb69760fcc9185d1a1fc17db83491bf8ad6c53b5"},
    /* format 1.1 */
    {"v16-52x37-8bit-q-grid-leak.erd",
     "185176275062e85baa049e62eeb21e89f8f49ffda22307fcb1987a08fd8b6400",
     "6aa5bae1938defd9efb9b40bb1d2b53171ef15f4e70818943f36b7aff13b038f"},
    /* format 1.2: RGB, RGBA, grey+alpha (rasters as PPM, PAM, PAM) */
    {"v17-48x36-8bit-rgb-q-grid.erd",
     "719d689151f62d3d67a7f2a8ea53d19024e0500ffb47395cf834952b1bcefee8",
     "f88ba64301a493dc73f2784c1c742d8b99e6f9bfb14027e01bbd384e6fdbd8a4"},
    {"v18-40x30-12bit-rgba-q.erd",
     "e29df5333971aefefc29c9202f305414ccacf4d197fcaabca78c82e841339575",
     "9be4a1d12b235c9e42b23a379dab65d3991c3d81a36d5c485907081f5663fc55"},
    {"v19-30x24-8bit-grey-alpha.erd",
     "8aefb3aa0ff014cdd2516083b8f434e420907cbd6427b9940dbbb6137801c77f",
     "3416b0c0a346f69734dd712a90a9c37ed587f7dca10955a529ba615046cd6ad9"},
};
#define NFROZEN (sizeof frozen / sizeof frozen[0])

#define FROZEN_MSG                                                                       \
    "formats 1.0, 1.1 and 1.2 are frozen (formats/erd.md 11): a change that breaks this file must not " \
    "land; change the format through the minor version or the flags instead"

static unsigned char *read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long len;
    if (f == NULL)
        return NULL;
    if (fseek(f, 0, SEEK_END) != 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    buf = malloc((size_t)len + 1);
    *n = buf != NULL ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
}

/* The raster of formats/erd.md 9, written here from the samples rather than
 * by liberd's Netpbm writer: grey "P5\n<W> <H>\n<maxval>\n", RGB
 * "P6\n<W> <H>\n<maxval>\n", grey+alpha and RGBA
 * "P7\nWIDTH <W>\nHEIGHT <H>\nDEPTH <C>\nMAXVAL <maxval>\nTUPLTYPE <T>\nENDHDR\n"
 * (T GRAYSCALE_ALPHA or RGB_ALPHA), then the interleaved samples in raster
 * order, 1 byte each up to 8 bits, else 2 bytes big-endian. */
static void pgm_hash(const erd_image *img, char hex[65])
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), bits = erd_image_bits(img);
    uint32_t ch = erd_image_channels(img), maxval = (1u << bits) - 1u;
    const uint16_t *px = erd_image_cdata(img);
    size_t count = (size_t)w * h * ch, bps = bits > 8 ? 2 : 1, i;
    unsigned char *buf = malloc(160 + count * bps), *p;
    int n;
    ck_assert_ptr_nonnull(buf);
    ck_assert(ch >= 1 && ch <= 4);
    if (ch == 1 || ch == 3)
        n = snprintf((char *)buf, 160, "P%c\n%u %u\n%u\n", ch == 1 ? '5' : '6', (unsigned)w,
                     (unsigned)h, (unsigned)maxval);
    else
        n = snprintf((char *)buf, 160,
                     "P7\nWIDTH %u\nHEIGHT %u\nDEPTH %u\nMAXVAL %u\nTUPLTYPE %s\nENDHDR\n",
                     (unsigned)w, (unsigned)h, (unsigned)ch, (unsigned)maxval,
                     ch == 2 ? "GRAYSCALE_ALPHA" : "RGB_ALPHA");
    ck_assert(n > 0 && n < 160);
    p = buf + n;
    for (i = 0; i < count; i++) {
        if (bps == 2)
            *p++ = (unsigned char)(px[i] >> 8);
        *p++ = (unsigned char)(px[i] & 0xFFu);
    }
    tu_sha256_hex(buf, (size_t)(p - buf), hex);
    free(buf);
}

START_TEST(frozen_vectors_are_unchanged_and_decode_to_their_images)
{
    const char *root = getenv("ERD_SOURCE_ROOT");
    size_t i;
    ck_assert_msg(root != NULL, "ERD_SOURCE_ROOT is not set");
    for (i = 0; i < NFROZEN; i++) {
        char path[1200], hex[65];
        unsigned char *data;
        size_t n = 0;
        erd_mesh *m = NULL;
        erd_image *img = NULL;
        erd_error e;
        erd_status st;
        snprintf(path, sizeof path, "%s/formats/vectors/%s", root, frozen[i].name);
        data = read_file(path, &n);
        ck_assert_msg(data != NULL, "%s is missing; " FROZEN_MSG, path);
        tu_sha256_hex(data, n, hex);
        ck_assert_msg(strcmp(hex, frozen[i].file_sha256) == 0,
                      "%s: SHA-256 %s, frozen as %s; " FROZEN_MSG, frozen[i].name, hex,
                      frozen[i].file_sha256);
        st = erd_decode(data, n, NULL, NULL, &m, &e);
        ck_assert_msg(st == ERD_OK, "%s no longer decodes (%s: %s); " FROZEN_MSG,
                      frozen[i].name, erd_status_name(st), e.message);
        ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
        pgm_hash(img, hex);
        ck_assert_msg(strcmp(hex, frozen[i].pgm_sha256) == 0,
                      "%s decodes to another image (raster SHA-256 %s, frozen as %s); " FROZEN_MSG,
                      frozen[i].name, hex, frozen[i].pgm_sha256);
        erd_image_destroy(img);
        erd_mesh_destroy(m);
        free(data);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("frozen");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, frozen_vectors_are_unchanged_and_decode_to_their_images);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
