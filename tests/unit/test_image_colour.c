/* Colour image I/O: every writer's layouts and depths round-trip exactly,
 * the readers' colour models (PNG colour types and palettes, TIFF planes,
 * tiles, ExtraSamples and palettes, PPM and PAM), ERD_READ_TO_GREY on each,
 * limits counted with channels, malformed colour files, colour metrics and
 * the grey-only functions' refusal. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "erd_config.h"
#include "image/image_io.h"
#include "testutil.h"

#if ERD_HAVE_PNG
#include <png.h>
#include <setjmp.h>
#endif
#if ERD_HAVE_TIFF
#include <tiffio.h>
#endif

/* ------------------------------------------------------------- helpers */

static erd_image *random_image(uint32_t w, uint32_t h, uint32_t ch, uint32_t bits, uint64_t seed)
{
    erd_image *img = NULL;
    size_t i, n = (size_t)w * h * ch;
    uint32_t top = (1u << bits) - 1u;
    ck_assert_status(erd_image_create(w, h, ch, bits, NULL, &img), ERD_OK);
    for (i = 0; i < n; i++)
        erd_image_data(img)[i] = (uint16_t)(tu_rand(&seed) & top);
    /* both ends of the range in every channel, so depth detection and
     * scaling are exercised */
    for (i = 0; i < ch && i < n; i++) {
        erd_image_data(img)[i] = (uint16_t)top;
        erd_image_data(img)[n - 1 - i] = 0;
    }
    return img;
}

static void assert_same(const erd_image *a, const erd_image *b, const char *what)
{
    size_t i, n = (size_t)erd_image_width(a) * erd_image_height(a) * erd_image_channels(a);
    ck_assert_msg(erd_image_width(a) == erd_image_width(b) &&
                      erd_image_height(a) == erd_image_height(b) &&
                      erd_image_channels(a) == erd_image_channels(b) &&
                      erd_image_bits(a) == erd_image_bits(b),
                  "%s: %ux%u x%u %u-bit, expected %ux%u x%u %u-bit", what, erd_image_width(b),
                  erd_image_height(b), erd_image_channels(b), erd_image_bits(b),
                  erd_image_width(a), erd_image_height(a), erd_image_channels(a),
                  erd_image_bits(a));
    for (i = 0; i < n; i++)
        ck_assert_msg(erd_image_cdata(a)[i] == erd_image_cdata(b)[i],
                      "%s: sample %zu is %u, expected %u", what, i, erd_image_cdata(b)[i],
                      erd_image_cdata(a)[i]);
}

/* Read with a counting allocator: no leak, a message on every error, and
 * exactly the image's two blocks alive on success. The result is copied
 * to malloc so the count can reach zero. */
static erd_status read_checked(const void *d, size_t n, uint32_t flags, uint64_t max_bytes,
                               erd_image **out, erd_error *err_out)
{
    tu_alloc_counter c;
    erd_allocator a;
    erd_read_options o;
    erd_image *img = NULL;
    erd_error err;
    erd_status st;
    tu_alloc_counter_init(&c);
    a = tu_allocator(&c);
    erd_read_options_init(&o);
    o.flags = flags;
    o.alloc = &a;
    if (max_bytes != 0)
        o.max_bytes = max_bytes;
    err.message[0] = '\0';
    st = erd_image_read_memory(d, n, &o, &img, &err);
    if (st == ERD_OK) {
        ck_assert_int_eq(c.live, 2);
        if (out != NULL) {
            uint32_t ch = erd_image_channels(img);
            ck_assert_status(erd_image_create(erd_image_width(img), erd_image_height(img), ch,
                                              erd_image_bits(img), NULL, out),
                             ERD_OK);
            memcpy(erd_image_data(*out), erd_image_cdata(img),
                   (size_t)erd_image_width(img) * erd_image_height(img) * ch * 2u);
        }
        erd_image_destroy(img);
    } else {
        ck_assert_ptr_null(img);
        ck_assert_msg(err.status == st && err.message[0] != '\0', "%s came without a message",
                      erd_status_name(st));
    }
    ck_assert_msg(c.live == 0, "%ld blocks leaked (%s)", c.live, erd_status_name(st));
    if (err_out != NULL)
        *err_out = err;
    return st;
}

static erd_status read_plain(const void *d, size_t n, uint32_t flags, erd_image **out)
{
    return read_checked(d, n, flags, 0, out, NULL);
}

static void encode(const erd_image *img, erd_image_format f, erd_buffer *b)
{
    erd_error err;
    erd_status st;
    ck_assert_status(erd_buffer_init(b, NULL), ERD_OK);
    st = erd_image_write_buffer(img, f, b, &err);
    ck_assert_msg(st == ERD_OK, "format %d, %u channels, %u bits: %s: %s", (int)f,
                  erd_image_channels(img), erd_image_bits(img), erd_status_name(st), err.message);
}

/* The grey an ERD_READ_TO_GREY reader makes of `img` once `format`
 * stored it (0: as read from memory). The luma is of the samples as the
 * file holds them: a TIFF's at BitsPerSample, whose MaxSampleValue is not
 * applied to a converted image, as before liberd read colour. (A PNG's
 * colour samples are scaled to 8 or 16 bits and the luma of those goes
 * through the sBIT rule, which keeps a dark luma unshifted: not modelled
 * here, so NULL for RGB PNGs of other depths.) */
static erd_image *luma_of(const erd_image *img, erd_image_format format)
{
    erd_image *g = NULL;
    size_t p, n = (size_t)erd_image_width(img) * erd_image_height(img);
    uint32_t ch = erd_image_channels(img), bits = erd_image_bits(img), d = bits, k;
    const uint16_t *s = erd_image_cdata(img);
    if (ch > 1 && format == ERD_FORMAT_PNG)
        d = bits <= 8 ? 8 : 16;
    if (ch >= 3 && d != bits)
        return NULL;
    ck_assert_status(erd_image_create(erd_image_width(img), erd_image_height(img), 1,
                                      ch > 1 && format == ERD_FORMAT_TIFF ? (bits <= 8 ? 8 : 16)
                                                                          : bits,
                                      NULL, &g),
                     ERD_OK);
    for (p = 0; p < n; p++, s += ch) {
        uint32_t v[3];
        for (k = 0; k < 3 && k < ch; k++)
            v[k] = erdp_png_scale(s[k], bits, d);
        erd_image_data(g)[p] =
            (uint16_t)((ch >= 3 ? erdp_luma709(v[0], v[1], v[2]) : v[0]) >> (d - bits));
    }
    return g;
}

/* Every proper prefix of a valid file of `img` is refused cleanly (a
 * status with a message, nothing leaked), or, when what is cut off is not
 * needed (a TIFF's last directory bytes), gives the image itself; step > 1
 * samples the prefixes. */
static void truncations_fail(const erd_buffer *b, const erd_image *img, size_t step,
                             const char *what)
{
    size_t k;
    for (k = 0; k < b->size; k += step) {
        erd_image *back = NULL;
        if (read_plain(b->data, k, 0, &back) == ERD_OK) {
            assert_same(img, back, what);
            erd_image_destroy(back);
        }
    }
}

static const erd_image_format colour_formats[] = {
#if ERD_HAVE_PNG
    ERD_FORMAT_PNG,
#endif
#if ERD_HAVE_TIFF
    ERD_FORMAT_TIFF,
#endif
    ERD_FORMAT_PPM};
#define NCOLOUR_FORMATS (sizeof colour_formats / sizeof colour_formats[0])

/* ---------------------------------------------------------- round trips */

START_TEST(every_layout_and_depth_round_trips)
{
    static const uint32_t bits[] = {1, 2, 3, 5, 7, 8, 9, 12, 15, 16};
    static const uint32_t sizes[][2] = {{37, 23}, {1, 1}, {5, 3}};
    size_t f, b, z;
    uint32_t ch;
    uint64_t seed = 1;
    for (f = 0; f < NCOLOUR_FORMATS; f++)
        for (ch = 1; ch <= 4; ch++)
            for (b = 0; b < sizeof bits / sizeof bits[0]; b++)
                for (z = 0; z < 3; z++) {
                    erd_image *img = random_image(sizes[z][0], sizes[z][1], ch, bits[b], seed++);
                    erd_image *back = NULL, *grey = NULL, *want = NULL;
                    erd_buffer buf;
                    char what[96];
                    snprintf(what, sizeof what, "format %d, %u channels, %u bits, %ux%u",
                             (int)colour_formats[f], ch, bits[b], sizes[z][0], sizes[z][1]);
                    encode(img, colour_formats[f], &buf);
                    ck_assert_status(read_plain(buf.data, buf.size, 0, &back), ERD_OK);
                    assert_same(img, back, what);
                    /* the grey conversion of the written file is the luma */
                    ck_assert_status(read_plain(buf.data, buf.size, ERD_READ_TO_GREY, &grey),
                                     ERD_OK);
                    want = luma_of(img, colour_formats[f]);
                    if (want != NULL)
                        assert_same(want, grey, what);
                    else
                        ck_assert_uint_eq(erd_image_channels(grey), 1);
                    erd_image_destroy(want);
                    erd_image_destroy(grey);
                    erd_image_destroy(back);
                    erd_buffer_free(&buf);
                    erd_image_destroy(img);
                }
}
END_TEST

START_TEST(larger_images_round_trip_through_files)
{
    static const char *const names[] = {"c.png", "c.tif", "c.ppm", "c.pam"};
    char dir[] = "/tmp/erd-colour-XXXXXX", path[128];
    size_t i;
    uint32_t ch;
    ck_assert_ptr_nonnull(mkdtemp(dir));
    for (i = 0; i < 4; i++) {
        erd_image_format f;
        if ((i == 0 && !ERD_HAVE_PNG) || (i == 1 && !ERD_HAVE_TIFF))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        ck_assert_status(erd_image_format_from_path(path, &f), ERD_OK);
        ck_assert_int_eq(f, i == 0 ? ERD_FORMAT_PNG : i == 1 ? ERD_FORMAT_TIFF : ERD_FORMAT_PPM);
        for (ch = 2; ch <= 4; ch++) {
            /* several TIFF strips, several PNG IDAT chunks */
            erd_image *img = random_image(301, 257, ch, ch == 3 ? 8 : 16, 40 + ch), *back = NULL;
            erd_error err;
            ck_assert_msg(erd_image_write_file(img, path, ERD_FORMAT_AUTO, &err) == ERD_OK, "%s",
                          err.message);
            ck_assert_msg(erd_image_read_file(path, NULL, &back, &err) == ERD_OK, "%s",
                          err.message);
            assert_same(img, back, path);
            erd_image_destroy(back);
            erd_image_destroy(img);
        }
        remove(path);
    }
    rmdir(dir);
}
END_TEST

START_TEST(netpbm_writers_choose_p5_p6_or_p7)
{
    erd_image *rgb = random_image(2, 1, 3, 8, 1), *rgba = random_image(2, 1, 4, 12, 2);
    erd_image *ga = random_image(2, 1, 2, 8, 3), *g = random_image(2, 1, 1, 8, 4);
    erd_buffer b;
    encode(rgb, ERD_FORMAT_PPM, &b);
    ck_assert_int_eq(memcmp(b.data, "P6\n2 1\n255\n", 11), 0);
    ck_assert_uint_eq(b.size, 11 + 6);
    erd_buffer_free(&b);
    encode(rgba, ERD_FORMAT_PPM, &b);
    {
        static const char pam[] =
            "P7\nWIDTH 2\nHEIGHT 1\nDEPTH 4\nMAXVAL 4095\nTUPLTYPE RGB_ALPHA\nENDHDR\n";
        ck_assert_int_eq(memcmp(b.data, pam, sizeof pam - 1), 0);
        ck_assert_uint_eq(b.size, sizeof pam - 1 + 16);
    }
    erd_buffer_free(&b);
    encode(ga, ERD_FORMAT_PPM, &b);
    ck_assert_ptr_nonnull(strstr((const char *)b.data, "TUPLTYPE GRAYSCALE_ALPHA\n"));
    erd_buffer_free(&b);
    encode(g, ERD_FORMAT_PPM, &b); /* grey: PGM, which PPM readers take */
    ck_assert_int_eq(memcmp(b.data, "P5\n2 1\n255\n", 11), 0);
    erd_buffer_free(&b);
    erd_image_destroy(rgb);
    erd_image_destroy(rgba);
    erd_image_destroy(ga);
    erd_image_destroy(g);
}
END_TEST

/* ------------------------------------------------------- PPM and PAM */

START_TEST(ppm_and_pam_readers)
{
    static const char p3[] = "P3\n# plain\n2 1\n15\n1 2 3 15 0 7\n";
    static const char p6_16[] = "P6 1 1 1023\n\x03\xff\x00\x01\x02\x00";
    static const char pam_ga[] =
        "P7\nWIDTH 2\nHEIGHT 1\n# c\nDEPTH 2\nMAXVAL 255\nTUPLTYPE GRAYSCALE_ALPHA\nENDHDR\n"
        "\x01\x02\x03\x04";
    static const char pam_notype[] = "P7\nWIDTH 1\nHEIGHT 1\nDEPTH 4\nMAXVAL 3\nENDHDR\n\1\2\3\0";
    erd_image *img = NULL;
    erd_image_format f;

    ck_assert_status(read_plain(p3, sizeof p3 - 1, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 3);
    ck_assert_uint_eq(erd_image_bits(img), 4);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 15);
    ck_assert_uint_eq(erd_image_cdata(img)[5], 7);
    erd_image_destroy(img);
    ck_assert_status(read_plain(p3, sizeof p3 - 1, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 1);
    ck_assert_uint_eq(erd_image_cdata(img)[0], erdp_luma709(1, 2, 3));
    ck_assert_uint_eq(erd_image_cdata(img)[1], erdp_luma709(15, 0, 7));
    erd_image_destroy(img);

    ck_assert_status(erd_image_detect_format(p6_16, sizeof p6_16 - 1, &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_PPM);
    ck_assert_status(read_plain(p6_16, sizeof p6_16 - 1, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 10);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 1023);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 1);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 512);
    erd_image_destroy(img);

    ck_assert_status(read_plain(pam_ga, sizeof pam_ga - 1, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 2);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 3);
    erd_image_destroy(img);
    ck_assert_status(read_plain(pam_ga, sizeof pam_ga - 1, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 1);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 3); /* alpha dropped */
    erd_image_destroy(img);

    ck_assert_status(read_plain(pam_notype, sizeof pam_notype - 1, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 4);
    ck_assert_uint_eq(erd_image_bits(img), 2);
    erd_image_destroy(img);
}
END_TEST

START_TEST(malformed_ppm_and_pam_are_refused)
{
    static const struct {
        const char *data;
        erd_status want;
    } cases[] = {
        {"P6\n2 2\n255\n\1\2\3", ERD_E_FORMAT},                    /* raster truncated */
        {"P3\n1 1\n255\n1 2\n", ERD_E_FORMAT},                    /* a sample missing */
        {"P3\n1 1\n7\n1 2 9\n", ERD_E_FORMAT},                    /* above maxval */
        {"P6\n1 1\n0\n\0\0\0", ERD_E_FORMAT},                     /* maxval 0 */
        {"P6\n0 1\n255\n", ERD_E_FORMAT},                         /* zero width */
        {"P6\n1 1\n255", ERD_E_FORMAT},                           /* header truncated */
        {"P6\n100000 1\n255\n", ERD_E_LIMIT},                     /* beyond the largest size */
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 3\nMAXVAL 255\n", ERD_E_FORMAT}, /* no ENDHDR */
        {"P7\nWIDTH 1\nHEIGHT 1\nMAXVAL 255\nENDHDR\n\1", ERD_E_FORMAT}, /* no DEPTH */
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 3\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n\1\2\3\4",
         ERD_E_FORMAT},                                           /* depth and type disagree */
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 4\nMAXVAL 255\nTUPLTYPE CMYK\nENDHDR\n\1\2\3\4",
         ERD_E_UNSUPPORTED},                                      /* unknown tuple type */
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 5\nMAXVAL 255\nENDHDR\n\1\2\3\4\5", ERD_E_UNSUPPORTED},
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nCOLOUR 3\nENDHDR\n\1", ERD_E_FORMAT},
        {"P7\nWIDTH x\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nENDHDR\n\1", ERD_E_FORMAT},
        {"P7 WIDTH 1\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nENDHDR\n\1", ERD_E_FORMAT},
        {"P7\nWIDTH 1\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nENDHDR x\n\1", ERD_E_FORMAT},
        {"P7\nWIDTH 2\nHEIGHT 2\nDEPTH 3\nMAXVAL 65535\nTUPLTYPE RGB\nENDHDR\n\1\2", ERD_E_FORMAT},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        /* strlen stops at the first NUL: the cases keep their NULs last */
        erd_status st = read_plain(cases[i].data, strlen(cases[i].data), 0, NULL);
        ck_assert_msg(st == cases[i].want, "case %zu: %s, expected %s", i, erd_status_name(st),
                      erd_status_name(cases[i].want));
    }
}
END_TEST

START_TEST(limits_count_every_channel)
{
    /* 64 x 64 RGB: 24576 bytes as an RGB image, 8192 as grey (plus a
     * TIFF strip of 12288). */
    erd_image *img = random_image(64, 64, 3, 8, 9), *back = NULL;
    erd_buffer b;
    size_t f;
    for (f = 0; f < NCOLOUR_FORMATS; f++) {
        erd_error err;
        encode(img, colour_formats[f], &b);
        ck_assert_status(read_checked(b.data, b.size, 0, 24575, NULL, &err), ERD_E_LIMIT);
        ck_assert_msg(strstr(err.message, "max_bytes") != NULL, "%s", err.message);
        ck_assert_status(read_checked(b.data, b.size, ERD_READ_TO_GREY, 24575, &back, NULL),
                         ERD_OK);
        erd_image_destroy(back);
        erd_buffer_free(&b);
    }
    erd_image_destroy(img);
}
END_TEST

START_TEST(truncated_colour_files_are_refused)
{
    size_t f;
    uint32_t ch;
    for (f = 0; f < NCOLOUR_FORMATS; f++)
        for (ch = 2; ch <= 4; ch++) {
            erd_image *img = random_image(9, 7, ch, 8 + 4 * (ch & 1u), ch);
            erd_buffer b;
            char what[48];
            snprintf(what, sizeof what, "format %d, %u channels", (int)colour_formats[f], ch);
            encode(img, colour_formats[f], &b);
            truncations_fail(&b, img, 1, what);
            erd_buffer_free(&b);
            erd_image_destroy(img);
        }
}
END_TEST

/* ------------------------------------------------------------------ PNG */

#if ERD_HAVE_PNG
typedef struct png_made {
    int ctype, depth, interlace;
    png_color_8 sbit; /* all 0: no chunk */
    int npalette, ntrans;
    png_color palette[4];
    png_byte trans[4];
} png_made;

static void mem_write(png_structp p, png_bytep d, size_t n)
{
    ck_assert_status(erdp_buffer_append(png_get_io_ptr(p), d, n), ERD_OK);
}
static void mem_flush(png_structp p) { (void)p; }

/* Encode raw rows (in PNG sample layout) with libpng itself. */
static void make_png(const png_made *s, uint32_t w, uint32_t h, const uint8_t *raw,
                     size_t rowbytes, erd_buffer *out)
{
    static const png_color_8 none;
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(p);
    png_bytep *rows = malloc(h * sizeof *rows);
    uint32_t y;
    ck_assert_status(erd_buffer_init(out, NULL), ERD_OK);
    if (setjmp(png_jmpbuf(p)))
        ck_abort_msg("libpng failed to write the test PNG");
    png_set_write_fn(p, out, mem_write, mem_flush);
    png_set_IHDR(p, info, w, h, s->depth, s->ctype, s->interlace, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (s->npalette > 0)
        png_set_PLTE(p, info, s->palette, s->npalette);
    if (s->ntrans > 0)
        png_set_tRNS(p, info, s->trans, s->ntrans, NULL);
    if (memcmp(&s->sbit, &none, sizeof none) != 0)
        png_set_sBIT(p, info, &s->sbit);
    png_write_info(p, info);
    for (y = 0; y < h; y++)
        rows[y] = (png_bytep)raw + (size_t)y * rowbytes;
    png_write_image(p, rows);
    png_write_end(p, NULL);
    png_destroy_write_struct(&p, &info);
    free(rows);
}

START_TEST(png_palettes_with_transparency)
{
    static const uint8_t idx[] = {0x1b}; /* 2-bit indices 0 1 2 3 */
    png_made colour = {PNG_COLOR_TYPE_PALETTE, 2, PNG_INTERLACE_NONE, {0, 0, 0, 0, 0}, 4, 2,
                       {{10, 20, 30}, {255, 0, 0}, {0, 0, 255}, {1, 2, 3}}, {0, 128, 0, 0}};
    png_made grey = colour;
    static const uint16_t rgba[] = {10, 20, 30, 0,   255, 0, 0, 128,
                                    0,  0,  255, 255, 1,  2, 3, 255};
    erd_image *img = NULL;
    erd_buffer b;
    size_t i;

    make_png(&colour, 4, 1, idx, 1, &b);
    ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 4);
    ck_assert_uint_eq(erd_image_bits(img), 8);
    for (i = 0; i < 16; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], rgba[i]);
    erd_image_destroy(img);
    ck_assert_status(read_plain(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 1);
    ck_assert_uint_eq(erd_image_cdata(img)[0], erdp_luma709(10, 20, 30));
    erd_image_destroy(img);
    erd_buffer_free(&b);

    for (i = 0; i < 4; i++)
        grey.palette[i].red = grey.palette[i].green = grey.palette[i].blue = (png_byte)(i * 80);
    make_png(&grey, 4, 1, idx, 1, &b); /* grey entries with tRNS: grey+alpha */
    ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 2);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 80);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 128);
    ck_assert_uint_eq(erd_image_cdata(img)[7], 255);
    erd_image_destroy(img);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(png_colour_sbit_and_interlace)
{
    /* RGB 565 shifted left into 8 bits, Adam7: true depth 6 (the largest
     * sBIT), values v >> 2. */
    png_made s = {PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_ADAM7, {5, 6, 5, 0, 0}, 0, 0,
                  {{0, 0, 0}}, {0}};
    uint8_t raw[11 * 9 * 3];
    erd_image *img = NULL;
    erd_buffer b;
    uint64_t seed = 5;
    size_t i;
    for (i = 0; i < sizeof raw; i++) {
        uint32_t bits = i % 3 == 1 ? 6 : 5;
        raw[i] = (uint8_t)((tu_rand(&seed) & ((1u << bits) - 1u)) << (8 - bits));
    }
    make_png(&s, 11, 9, raw, 33, &b);
    ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 6);
    for (i = 0; i < sizeof raw; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], raw[i] >> 2);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    /* RGBA 16-bit with a 10-bit alpha sBIT above 8-bit colour: 10 bits. */
    {
        png_made a = {PNG_COLOR_TYPE_RGB_ALPHA, 16, PNG_INTERLACE_NONE, {8, 8, 8, 0, 10}, 0, 0,
                      {{0, 0, 0}}, {0}};
        uint8_t px[3 * 8];
        for (i = 0; i < 12; i++) {
            uint32_t v = (uint32_t)(i * 37 % (i % 4 == 3 ? 1024 : 256)) << (i % 4 == 3 ? 6 : 8);
            px[2 * i] = (uint8_t)(v >> 8);
            px[2 * i + 1] = (uint8_t)v;
        }
        make_png(&a, 3, 1, px, 24, &b);
        ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_bits(img), 10);
        ck_assert_uint_eq(erd_image_cdata(img)[3], 3u * 37u % 1024u);
        ck_assert_uint_eq(erd_image_cdata(img)[1], (37u % 256u) << 2);
        erd_image_destroy(img);
        erd_buffer_free(&b);
    }
}
END_TEST
#endif

/* ----------------------------------------------------------------- TIFF */

#if ERD_HAVE_TIFF
typedef struct tiff_made {
    uint16_t bps, spp, photometric, planar;
    uint32_t tile;     /* 0: strips of 2 rows */
    int extra;         /* ExtraSamples type of the sample after the colour, -1: none */
    const uint16_t *map; /* palette: 3 * 2^bps entries (R..., G..., B...) */
} tiff_made;

static void put_sample(uint8_t *row, size_t i, uint16_t bps, uint16_t v)
{
    if (bps == 16)
        memcpy(row + 2 * i, &v, 2);
    else if (bps == 8)
        row[i] = (uint8_t)v;
    else
        row[i * bps / 8] |= (uint8_t)(v << (8 - bps - (i * bps) % 8));
}

/* Write a TIFF with libtiff from interleaved samples (spp a pixel). */
static void make_tiff(const tiff_made *s, uint32_t w, uint32_t h, const uint16_t *smp,
                      erd_buffer *out)
{
    char path[] = "/tmp/erd-colour-tiff-XXXXXX";
    int fd = mkstemp(path);
    TIFF *t;
    uint32_t tw = s->tile ? s->tile : w, th = s->tile ? s->tile : 2, x0, y0, x, y, k;
    uint32_t planes = s->planar == PLANARCONFIG_SEPARATE ? s->spp : 1;
    uint32_t per = s->planar == PLANARCONFIG_SEPARATE ? 1 : s->spp, p;
    size_t rowbytes = ((size_t)tw * per * s->bps + 7) / 8;
    uint8_t *buf = malloc(rowbytes * th), *data = NULL;
    FILE *f;
    long n;
    ck_assert_int_ge(fd, 0);
    close(fd);
    t = TIFFOpen(path, "w");
    ck_assert_ptr_nonnull(t);
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, s->bps);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, s->spp);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, s->photometric);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, s->planar);
    TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    if (s->extra >= 0) {
        uint16_t e = (uint16_t)s->extra;
        TIFFSetField(t, TIFFTAG_EXTRASAMPLES, 1, &e);
    }
    if (s->map != NULL) {
        uint32_t nmap = 1u << s->bps;
        TIFFSetField(t, TIFFTAG_COLORMAP, s->map, s->map + nmap, s->map + 2 * nmap);
    }
    if (s->tile) {
        TIFFSetField(t, TIFFTAG_TILEWIDTH, s->tile);
        TIFFSetField(t, TIFFTAG_TILELENGTH, s->tile);
    } else {
        TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, th);
    }
    for (p = 0; p < planes; p++)
        for (y0 = 0; y0 < h; y0 += th)
            for (x0 = 0; x0 < w; x0 += tw) {
                memset(buf, 0, rowbytes * th);
                for (y = 0; y < th && y0 + y < h; y++)
                    for (x = 0; x < tw && x0 + x < w; x++)
                        for (k = 0; k < per; k++) {
                            uint32_t c = planes > 1 ? p : k;
                            put_sample(buf + rowbytes * y, (size_t)x * per + k, s->bps,
                                       smp[((size_t)(y0 + y) * w + x0 + x) * s->spp + c]);
                        }
                if (s->tile)
                    ck_assert_int_ge(TIFFWriteTile(t, buf, x0, y0, 0, (uint16_t)p), 0);
                else
                    ck_assert_int_ge(
                        TIFFWriteEncodedStrip(t, TIFFComputeStrip(t, y0, (uint16_t)p), buf,
                                              (tmsize_t)(rowbytes * (h - y0 < th ? h - y0 : th))),
                        0);
            }
    TIFFClose(t);
    free(buf);
    f = fopen(path, "rb");
    ck_assert_ptr_nonnull(f);
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    data = malloc((size_t)n);
    ck_assert_uint_eq(fread(data, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    remove(path);
    ck_assert_status(erd_buffer_init(out, NULL), ERD_OK);
    ck_assert_status(erdp_buffer_append(out, data, (size_t)n), ERD_OK);
    free(data);
}

START_TEST(tiff_planes_tiles_and_extra_samples)
{
    static const struct {
        uint16_t bps, spp, planar;
        uint32_t tile;
        int extra;
        uint32_t want; /* channels read */
    } cases[] = {
        {8, 3, PLANARCONFIG_CONTIG, 0, -1, 3},
        {16, 3, PLANARCONFIG_CONTIG, 16, -1, 3},
        {8, 4, PLANARCONFIG_CONTIG, 16, EXTRASAMPLE_UNASSALPHA, 4},
        {16, 4, PLANARCONFIG_CONTIG, 0, EXTRASAMPLE_ASSOCALPHA, 4},
        {8, 4, PLANARCONFIG_CONTIG, 0, EXTRASAMPLE_UNSPECIFIED, 3},
        {8, 3, PLANARCONFIG_SEPARATE, 0, -1, 3},
        {16, 3, PLANARCONFIG_SEPARATE, 16, -1, 3},
        {8, 4, PLANARCONFIG_SEPARATE, 16, EXTRASAMPLE_UNASSALPHA, 4},
        {16, 4, PLANARCONFIG_SEPARATE, 0, EXTRASAMPLE_ASSOCALPHA, 4},
    };
    const uint32_t w = 37, h = 21;
    size_t i, j;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        tiff_made s = {cases[i].bps, cases[i].spp, PHOTOMETRIC_RGB, cases[i].planar,
                       cases[i].tile, cases[i].extra, NULL};
        erd_image *src = random_image(w, h, cases[i].spp, cases[i].bps, 100 + i);
        erd_image *img = NULL, *grey = NULL, *want = NULL, *kept = NULL;
        erd_buffer b;
        char what[64];
        snprintf(what, sizeof what, "TIFF case %zu", i);
        make_tiff(&s, w, h, erd_image_cdata(src), &b);
        ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
        /* the expected image: the colour samples, then alpha when kept */
        ck_assert_status(erd_image_create(w, h, cases[i].want, cases[i].bps, NULL, &kept),
                         ERD_OK);
        for (j = 0; j < (size_t)w * h * cases[i].want; j++)
            erd_image_data(kept)[j] =
                erd_image_cdata(src)[(j / cases[i].want) * cases[i].spp + j % cases[i].want];
        assert_same(kept, img, what);
        ck_assert_status(read_plain(b.data, b.size, ERD_READ_TO_GREY, &grey), ERD_OK);
        want = luma_of(kept, 0);
        assert_same(want, grey, what);
        if (i == 2 || i == 7) {
            truncations_fail(&b, kept, 7, what);
        }
        erd_image_destroy(want);
        erd_image_destroy(grey);
        erd_image_destroy(kept);
        erd_image_destroy(img);
        erd_image_destroy(src);
        erd_buffer_free(&b);
    }
}
END_TEST

START_TEST(tiff_palettes)
{
    /* 2-bit maps: 8-bit colours scaled by 257, 8-bit colours as they are,
     * 16-bit colours, and grey entries. */
    static const uint16_t scaled[12] = {0, 257 * 10, 257 * 255, 257 * 3, 0, 257 * 20, 0, 257 * 4,
                                        0, 257 * 30, 0, 257 * 5};
    static const uint16_t small[12] = {0, 10, 255, 3, 0, 20, 0, 4, 0, 30, 0, 5};
    static const uint16_t wide[12] = {0, 1000, 65535, 3, 0, 2000, 0, 4, 0, 3000, 0, 5};
    static const uint16_t grey[12] = {0, 257 * 9, 257 * 99, 65535, 0, 257 * 9, 257 * 99, 65535,
                                      0, 257 * 9, 257 * 99, 65535};
    static const uint16_t idx[4] = {0, 1, 2, 3};
    const uint16_t *maps[4] = {scaled, small, wide, grey};
    size_t m;
    for (m = 0; m < 4; m++) {
        tiff_made s = {2, 1, PHOTOMETRIC_PALETTE, PLANARCONFIG_CONTIG, 0, -1, maps[m]};
        erd_image *img = NULL;
        erd_buffer b;
        uint32_t k, c;
        make_tiff(&s, 4, 1, idx, &b);
        ck_assert_status(read_plain(b.data, b.size, 0, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_channels(img), m == 3 ? 1 : 3);
        ck_assert_uint_eq(erd_image_bits(img), m == 2 ? 16 : 8);
        for (k = 0; k < 4; k++)
            for (c = 0; c < erd_image_channels(img); c++) {
                uint32_t v = maps[m][c * 4 + k];
                ck_assert_uint_eq(erd_image_cdata(img)[k * erd_image_channels(img) + c],
                                  m == 0 || m == 3 ? v / 257 : v);
            }
        erd_image_destroy(img);
        ck_assert_status(read_plain(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_channels(img), 1);
        if (m == 0)
            ck_assert_uint_eq(erd_image_cdata(img)[2], erdp_luma709(255, 0, 0));
        erd_image_destroy(img);
        erd_buffer_free(&b);
    }
}
END_TEST
#endif

/* -------------------------------------------------------------- metrics */

START_TEST(colour_metrics)
{
    /* 2 pixels RGB, errors (3,0,0) and (0,4,0): channel SE 9, 16, 0. */
    static const uint16_t a[6] = {10, 20, 30, 40, 50, 60}, b[6] = {13, 20, 30, 40, 54, 60};
    erd_image *x = NULL, *y = NULL;
    erd_image_metrics m;
    int32_t la[2], lb[2];
    double lmse;
    size_t i;
    ck_assert_status(erd_image_create(2, 1, 3, 8, NULL, &x), ERD_OK);
    ck_assert_status(erd_image_create(2, 1, 3, 8, NULL, &y), ERD_OK);
    memcpy(erd_image_data(x), a, sizeof a);
    memcpy(erd_image_data(y), b, sizeof b);
    erd_image_metrics_init(&m);
    ck_assert_status(erd_image_compare(x, y, &m, NULL), ERD_OK);
    ck_assert_uint_eq(m.samples, 6);
    ck_assert_uint_eq(m.squared_error, 25);
    ck_assert_uint_eq(m.channels, 3);
    ck_assert_double_eq_tol(m.channel_mse[0], 4.5, 1e-12);
    ck_assert_double_eq_tol(m.channel_mse[1], 8.0, 1e-12);
    ck_assert_double_eq_tol(m.channel_mse[2], 0.0, 1e-12);
    ck_assert(isinf(m.channel_psnr[2]));
    ck_assert_uint_eq(m.channel_max_abs_error[1], 4);
    /* RGB PSNR: the mean of the channels' MSE */
    ck_assert_double_eq_tol(m.psnr, 10 * log10(255.0 * 255.0 / (12.5 / 3)), 1e-9);
    ck_assert_double_eq_tol(m.colour_psnr, m.psnr, 1e-12);
    for (i = 0; i < 2; i++) {
        la[i] = erdp_luma709(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
        lb[i] = erdp_luma709(b[3 * i], b[3 * i + 1], b[3 * i + 2]);
    }
    lmse = ((double)(la[0] - lb[0]) * (la[0] - lb[0]) +
            (double)(la[1] - lb[1]) * (la[1] - lb[1])) / 2;
    ck_assert_double_eq_tol(m.luma_mse, lmse, 1e-12);
    erd_image_destroy(x);
    erd_image_destroy(y);

    /* RGBA: alpha counts in psnr, not in colour_psnr. */
    ck_assert_status(erd_image_create(1, 1, 4, 8, NULL, &x), ERD_OK);
    ck_assert_status(erd_image_create(1, 1, 4, 8, NULL, &y), ERD_OK);
    erd_image_data(y)[0] = 2;
    erd_image_data(y)[3] = 4;
    ck_assert_status(erd_image_compare(x, y, &m, NULL), ERD_OK);
    ck_assert_double_eq_tol(m.mse, 5.0, 1e-12);
    ck_assert_double_eq_tol(m.colour_psnr, 10 * log10(255.0 * 255.0 / (4.0 / 3)), 1e-9);
    ck_assert_double_eq_tol(m.channel_mse[3], 16.0, 1e-12);
    erd_image_destroy(x);
    erd_image_destroy(y);
}
END_TEST

START_TEST(metrics_of_the_first_layout_still_work)
{
    /* A caller built against 0.1 passes the struct up to max_abs_error:
     * it gets those fields, and nothing past its size is written. */
    unsigned char raw[sizeof(erd_image_metrics)];
    erd_image_metrics *m = (erd_image_metrics *)(void *)raw;
    size_t old = offsetof(erd_image_metrics, channel_mse), i;
    erd_image *x = random_image(3, 2, 1, 8, 1), *y = random_image(3, 2, 1, 8, 2);
    erd_image_metrics full;
    memset(raw, 0xa5, sizeof raw);
    m->size = old;
    ck_assert_status(erd_image_compare(x, y, m, NULL), ERD_OK);
    for (i = old; i < sizeof raw; i++)
        ck_assert_uint_eq(raw[i], 0xa5);
    erd_image_metrics_init(&full);
    ck_assert_status(erd_image_compare(x, y, &full, NULL), ERD_OK);
    ck_assert_uint_eq(m->squared_error, full.squared_error);
    ck_assert_double_eq(m->psnr, full.psnr);
    /* grey: the new figures agree with the old */
    ck_assert_uint_eq(full.channels, 1);
    ck_assert_double_eq(full.channel_psnr[0], full.psnr);
    ck_assert_double_eq(full.luma_psnr, full.psnr);
    ck_assert_double_eq(full.colour_psnr, full.psnr);
    m->size = old - 1;
    ck_assert_status(erd_image_compare(x, y, m, NULL), ERD_E_INVALID_ARG);
    erd_image_destroy(x);
    erd_image_destroy(y);
}
END_TEST

/* ------------------------------------------- colour through the codec */

/* A colour image is generated and encoded in its channels (test_colour.c
 * has the model's own tests): the file decodes to a mesh of 3 channels that
 * renders RGB. */
START_TEST(colour_images_are_encoded)
{
    erd_image *img = random_image(16, 16, 3, 8, 7), *out;
    erd_mesh *mesh = NULL, *back = NULL;
    erd_buffer b;
    erd_error err;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erd_encode_image(img, NULL, NULL, &b, &mesh, NULL, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(mesh), 3);
    ck_assert_status(erd_decode(b.data, b.size, NULL, NULL, &back, &err), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(back), 3);
    ck_assert_status(erd_mesh_render(back, &out), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(out), 3);
    erd_image_destroy(out);
    erd_mesh_destroy(back);
    erd_mesh_destroy(mesh);
    erd_buffer_free(&b);
    erd_image_destroy(img);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("image_colour");
    TCase *io = tcase_create("io"), *rd = tcase_create("readers"), *met = tcase_create("metrics");
    tcase_add_test(io, every_layout_and_depth_round_trips);
    tcase_add_test(io, larger_images_round_trip_through_files);
    tcase_add_test(io, netpbm_writers_choose_p5_p6_or_p7);
    tcase_add_test(rd, ppm_and_pam_readers);
    tcase_add_test(rd, malformed_ppm_and_pam_are_refused);
    tcase_add_test(rd, limits_count_every_channel);
    tcase_add_test(rd, truncated_colour_files_are_refused);
#if ERD_HAVE_PNG
    tcase_add_test(rd, png_palettes_with_transparency);
    tcase_add_test(rd, png_colour_sbit_and_interlace);
#endif
#if ERD_HAVE_TIFF
    tcase_add_test(rd, tiff_planes_tiles_and_extra_samples);
    tcase_add_test(rd, tiff_palettes);
#endif
    tcase_add_test(met, colour_metrics);
    tcase_add_test(met, metrics_of_the_first_layout_still_work);
    tcase_add_test(met, colour_images_are_encoded);
    suite_add_tcase(s, io);
    suite_add_tcase(s, rd);
    suite_add_tcase(s, met);
    return tu_run_suite(s);
}
