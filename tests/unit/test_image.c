/* Image I/O and metrics: round trips in every format and depth, the shared
 * benchmark images, colour handling, malformed input, limits, leaks, PSNR. */
#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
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

static char tmpdir[256];

static const char *tmp_path(const char *name)
{
    static char buf[512];
    snprintf(buf, sizeof buf, "%s/%s", tmpdir, name);
    return buf;
}

static erd_image *random_image(uint32_t w, uint32_t h, uint32_t bits, uint64_t seed)
{
    erd_image *img = NULL;
    size_t i;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    for (i = 0; i < (size_t)w * h; i++)
        erd_image_data(img)[i] = (uint16_t)(tu_rand(&seed) & ((1u << bits) - 1u));
    /* Make sure the full range occurs, so depth detection is exercised. */
    erd_image_data(img)[0] = (uint16_t)((1u << bits) - 1u);
    return img;
}

static void assert_same_image(const erd_image *a, const erd_image *b, const char *what)
{
    size_t i, n;
    ck_assert_msg(erd_image_width(a) == erd_image_width(b) &&
                      erd_image_height(a) == erd_image_height(b),
                  "%s: size %ux%u, expected %ux%u", what, erd_image_width(b), erd_image_height(b),
                  erd_image_width(a), erd_image_height(a));
    ck_assert_msg(erd_image_bits(a) == erd_image_bits(b), "%s: %u bits, expected %u", what,
                  erd_image_bits(b), erd_image_bits(a));
    ck_assert_msg(erd_image_channels(a) == erd_image_channels(b), "%s: %u channels, expected %u",
                  what, erd_image_channels(b), erd_image_channels(a));
    n = (size_t)erd_image_width(a) * erd_image_height(a) * erd_image_channels(a);
    for (i = 0; i < n; i++)
        ck_assert_msg(erd_image_cdata(a)[i] == erd_image_cdata(b)[i],
                      "%s: sample %zu is %u, expected %u", what, i, erd_image_cdata(b)[i],
                      erd_image_cdata(a)[i]);
}

/* The image has `channels` channels, `bits` bits and these n samples. */
static void assert_samples(const erd_image *img, uint32_t channels, uint32_t bits,
                           const uint8_t *want, size_t n, const char *what)
{
    size_t i;
    ck_assert_msg(erd_image_channels(img) == channels && erd_image_bits(img) == bits,
                  "%s: %u channels of %u bits, expected %u of %u", what,
                  erd_image_channels(img), erd_image_bits(img), channels, bits);
    for (i = 0; i < n; i++)
        ck_assert_msg(erd_image_cdata(img)[i] == want[i], "%s: sample %zu is %u, expected %u",
                      what, i, erd_image_cdata(img)[i], want[i]);
}

static erd_status read_mem(const void *d, size_t n, uint32_t flags, erd_image **out,
                           erd_error *err)
{
    erd_read_options o;
    erd_read_options_init(&o);
    o.flags = flags;
    return erd_image_read_memory(d, n, &o, out, err);
}

/* Read with the counting allocator; the result is checked for leaks. */
static erd_status read_counted(const void *d, size_t n, uint32_t flags, erd_image **out)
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
    st = erd_image_read_memory(d, n, &o, &img, &err);
    if (st == ERD_OK) {
        ck_assert_ptr_nonnull(img);
        ck_assert_int_eq(c.live, 2); /* the image and its samples */
        if (out != NULL) { /* a copy on malloc, so the count can reach 0 */
            uint32_t ch = erd_image_channels(img);
            ck_assert_status(erd_image_create(erd_image_width(img), erd_image_height(img), ch,
                                              erd_image_bits(img), NULL, out),
                             ERD_OK);
            memcpy(erd_image_data(*out), erd_image_cdata(img),
                   (size_t)erd_image_width(img) * erd_image_height(img) * ch * sizeof(uint16_t));
        }
        erd_image_destroy(img);
    } else {
        ck_assert_ptr_null(img);
        ck_assert_msg(err.status == st && err.message[0] != '\0',
                      "status %s came without a message", erd_status_name(st));
    }
    ck_assert_msg(c.live == 0, "%ld blocks leaked (status %s)", c.live, erd_status_name(st));
    return st;
}

static void encode(const erd_image *img, erd_image_format f, erd_buffer *b)
{
    erd_error err;
    erd_status st;
    ck_assert_status(erd_buffer_init(b, NULL), ERD_OK);
    st = erd_image_write_buffer(img, f, b, &err);
    ck_assert_msg(st == ERD_OK, "writing format %d: %s: %s", (int)f, erd_status_name(st),
                  err.message);
}

static const erd_image_format all_formats[] = {
#if ERD_HAVE_PNG
    ERD_FORMAT_PNG,
#endif
#if ERD_HAVE_TIFF
    ERD_FORMAT_TIFF,
#endif
    ERD_FORMAT_PGM};
#define NFORMATS (sizeof all_formats / sizeof all_formats[0])
static const char *const ext_of[] = {"", "png", "tif", "pgm"};

static int load_file(const char *path, uint8_t **data, size_t *size)
{
    FILE *f = fopen(path, "rb");
    long n;
    if (f == NULL)
        return -1;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    *data = malloc((size_t)n + 1);
    *size = fread(*data, 1, (size_t)n, f);
    fclose(f);
    return *size == (size_t)n ? 0 : -1;
}

static void put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

/* A PNG made of the signature and an IHDR chunk with a valid CRC (and
 * nothing else): enough for the reader to judge the header. */
static size_t png_header_only(uint8_t *out, uint32_t w, uint32_t h, int depth, int ctype)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
    memcpy(out, sig, 8);
    put_be32(out + 8, 13);
    memcpy(out + 12, "IHDR", 4);
    put_be32(out + 16, w);
    put_be32(out + 20, h);
    out[24] = (uint8_t)depth;
    out[25] = (uint8_t)ctype;
    out[26] = out[27] = out[28] = 0;
    put_be32(out + 29, tu_crc32(out + 12, 17));
    return 33;
}

/* Recompute every PNG chunk CRC, so that damage reaches the decoder
 * instead of stopping at the checksum. */
static void png_fix_crcs(uint8_t *d, size_t n)
{
    size_t p = 8, len;
    if (n < 8 || memcmp(d, "\x89PNG", 4) != 0)
        return;
    while (n - p >= 12) {
        len = (size_t)d[p] << 24 | (size_t)d[p + 1] << 16 | (size_t)d[p + 2] << 8 | d[p + 3];
        if (len > n - p - 12)
            return;
        put_be32(d + p + 8 + len, tu_crc32(d + p + 4, len + 4));
        p += 12 + len;
    }
}

/* Random byte damage to a valid file: any status but a crash, a leak, an
 * unexpected status or a value beyond the image's depth. */
static void damage(const erd_buffer *file, const char *what)
{
    static uint64_t seed = 2024;
    size_t it, nbad = 0, nok = 0, iterations = 400;
    const char *env = getenv("ERD_TEST_DAMAGE_ITERATIONS"); /* deeper runs by hand */
    uint8_t *copy = malloc(file->size);
    if (env != NULL && atol(env) > 0)
        iterations = (size_t)atol(env);
    for (it = 0; it < iterations; it++) {
        size_t j, flips = 1 + tu_rand_below(&seed, 4);
        erd_image *out = NULL;
        erd_status st;
        memcpy(copy, file->data, file->size);
        for (j = 0; j < flips; j++)
            copy[tu_rand_below(&seed, (uint32_t)file->size)] ^=
                (uint8_t)(1 + tu_rand_below(&seed, 255));
        if (it % 2)
            png_fix_crcs(copy, file->size);
        /* as the file is (colour kept) on odd rounds of two, as grey otherwise */
        st = read_counted(copy, file->size, (it / 2) % 2 ? 0 : ERD_READ_TO_GREY, &out);
        ck_assert_msg(st == ERD_OK || st == ERD_E_FORMAT || st == ERD_E_UNSUPPORTED ||
                          st == ERD_E_LIMIT,
                      "damaged %s: %s", what, erd_status_name(st));
        if (st == ERD_OK) {
            ck_assert_uint_le(erdp_image_max_sample(out), erd_image_max_value(out));
            erd_image_destroy(out);
            nok++;
        } else {
            nbad++;
        }
    }
    free(copy);
    printf("damaged %s: %zu refused, %zu read (damage in samples or ancillary data)\n", what,
           nbad, nok);
}

/* ------------------------------------------------------- round trips */

static const uint32_t rt_bits[] = {1, 2, 3, 4, 5, 7, 8, 9, 12, 15, 16};
static const uint32_t rt_sizes[][2] = {{1, 1}, {13, 7}, {64, 33}, {3, 100}};

START_TEST(round_trip_in_memory)
{
    size_t f, b, s;
    uint64_t seed = 1;
    for (f = 0; f < NFORMATS; f++) {
        for (b = 0; b < sizeof rt_bits / sizeof rt_bits[0]; b++) {
            for (s = 0; s < sizeof rt_sizes / sizeof rt_sizes[0]; s++) {
                erd_image *img = random_image(rt_sizes[s][0], rt_sizes[s][1], rt_bits[b], seed++);
                erd_image *back = NULL;
                erd_buffer buf;
                char what[64];
                erd_image_format det;
                snprintf(what, sizeof what, "%s %ux%u %u-bit", ext_of[all_formats[f]],
                         rt_sizes[s][0], rt_sizes[s][1], rt_bits[b]);
                encode(img, all_formats[f], &buf);
                ck_assert_status(erd_image_detect_format(buf.data, buf.size, &det), ERD_OK);
                ck_assert_int_eq(det, all_formats[f]);
                ck_assert_status(read_counted(buf.data, buf.size, 0, &back), ERD_OK);
                assert_same_image(img, back, what);
                erd_image_destroy(back);
                erd_buffer_free(&buf);
                erd_image_destroy(img);
            }
        }
    }
}
END_TEST

START_TEST(round_trip_through_files)
{
    static const uint32_t bits[] = {1, 8, 12, 16};
    static const char *const names[] = {"", "rt.PNG", "rt.tiff", "rt.pgm"};
    size_t f, b;
    for (f = 0; f < NFORMATS; f++) {
        for (b = 0; b < 4; b++) {
            erd_image *img = random_image(29, 17, bits[b], 100 + b), *back = NULL;
            erd_error err;
            erd_status st;
            const char *path = tmp_path(names[all_formats[f]]);
            /* AUTO picks the format from the extension, whatever its case. */
            st = erd_image_write_file(img, path, ERD_FORMAT_AUTO, &err);
            ck_assert_msg(st == ERD_OK, "%s: %s", path, err.message);
            st = erd_image_read_file(path, NULL, &back, &err);
            ck_assert_msg(st == ERD_OK, "%s: %s", path, err.message);
            assert_same_image(img, back, path);
            erd_image_destroy(back);
            { /* The file holds exactly what the buffer writer produces. */
                erd_buffer mem;
                uint8_t *bytes = NULL;
                size_t nbytes = 0;
                encode(img, all_formats[f], &mem);
                ck_assert_int_eq(load_file(path, &bytes, &nbytes), 0);
                ck_assert_uint_eq(nbytes, mem.size);
                ck_assert_int_eq(memcmp(bytes, mem.data, nbytes), 0);
                free(bytes);
                erd_buffer_free(&mem);
            }
            /* An explicit format overrides the extension. */
            ck_assert_status(erd_image_write_file(img, tmp_path("rt.bin"), all_formats[f], NULL),
                             ERD_OK);
            ck_assert_status(erd_image_read_file(tmp_path("rt.bin"), NULL, &back, NULL), ERD_OK);
            assert_same_image(img, back, "explicit format");
            erd_image_destroy(back);
            remove(path);
            remove(tmp_path("rt.bin"));
            erd_image_destroy(img);
        }
    }
}
END_TEST

START_TEST(writers_append_to_the_buffer)
{
    size_t f;
    for (f = 0; f < NFORMATS; f++) {
        erd_image *img = random_image(10, 10, 8, 5), *back = NULL;
        erd_buffer b;
        ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
        ck_assert_status(erdp_buffer_append(&b, "abc", 3), ERD_OK);
        ck_assert_status(erd_image_write_buffer(img, all_formats[f], &b, NULL), ERD_OK);
        ck_assert_int_eq(memcmp(b.data, "abc", 3), 0);
        ck_assert_status(read_mem(b.data + 3, b.size - 3, 0, &back, NULL), ERD_OK);
        assert_same_image(img, back, "appended");
        erd_image_destroy(back);
        erd_buffer_free(&b);
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(writers_refuse_bad_images_and_keep_the_buffer)
{
    erd_image *img = random_image(4, 4, 8, 9), *rgb = NULL;
    erd_buffer b, raw;
    erd_error err;
    size_t f;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erdp_buffer_append(&b, "xy", 2), ERD_OK);
    ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_AUTO, &b, NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_write_buffer(img, (erd_image_format)9, &b, NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_write_buffer(NULL, ERD_FORMAT_PGM, &b, NULL), ERD_E_INVALID_ARG);
    memset(&raw, 0, sizeof raw);
    ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_PGM, &raw, NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_create(4, 4, 3, 8, NULL, &rgb), ERD_OK);
    erd_image_data(img)[5] = 256; /* does not fit 8 bits */
    for (f = 0; f < NFORMATS; f++) {
        ck_assert_status(erd_image_write_buffer(img, all_formats[f], &b, &err),
                         ERD_E_INVALID_ARG);
        ck_assert_msg(strstr(err.message, "256") != NULL, "message: %s", err.message);
        if (all_formats[f] == ERD_FORMAT_PGM) { /* colour goes to ERD_FORMAT_PPM */
            ck_assert_status(erd_image_write_buffer(rgb, all_formats[f], &b, &err),
                             ERD_E_UNSUPPORTED);
            ck_assert_msg(strstr(err.message, "ERD_FORMAT_PPM") != NULL, "%s", err.message);
        }
        ck_assert_uint_eq(b.size, 2);
    }
    erd_image_data(img)[5] = 0;
    ck_assert_status(erd_image_write_file(img, tmp_path("x.jpg"), ERD_FORMAT_AUTO, &err),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_write_file(img, tmp_path("no/such/dir.pgm"), ERD_FORMAT_AUTO, &err),
                     ERD_E_IO);
    ck_assert_int_ne(access(tmp_path("x.jpg"), F_OK), 0);
    erd_buffer_free(&b);
    erd_image_destroy(rgb);
    erd_image_destroy(img);
}
END_TEST

/* Entries of tmpdir other than "." and "..". */
static int tmpdir_entries(void)
{
    DIR *d = opendir(tmpdir);
    struct dirent *e;
    int n = 0;
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* erd_image_write_file and erd_encode_file replace a file only once it is
 * complete: a failed write (here the file size limit, as `ulimit -f`)
 * leaves the old file as it was and no temporary file; the old mode and a
 * symbolic link survive; devices are written in place. */
START_TEST(file_writers_never_leave_partial_files)
{
    char p[600];
    erd_image *small = random_image(8, 8, 8, 1), *big = random_image(300, 300, 8, 2), *back = NULL;
    erd_mesh *mesh = NULL;
    erd_mesh_desc d;
    struct rlimit old, lim;
    struct stat st;
    erd_error err;
    char target[600];
    int before;
    snprintf(p, sizeof p, "%s", tmp_path("keep.pgm"));
    ck_assert_status(erd_image_write_file(small, p, ERD_FORMAT_AUTO, NULL), ERD_OK);
    ck_assert_int_eq(chmod(p, 0640), 0);
    before = tmpdir_entries();
    ck_assert_int_eq(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 4096; /* the big image needs 90 kB */
    signal(SIGXFSZ, SIG_IGN); /* so that write() fails with EFBIG */
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
    ck_assert_status(erd_image_write_file(big, p, ERD_FORMAT_AUTO, &err), ERD_E_IO);
    ck_assert_msg(strstr(err.message, "write error") != NULL, "%s", err.message);
    erd_mesh_desc_init(&d);
    d.width = 2000;
    d.height = 2000;
    ck_assert_status(erd_mesh_create(&d, NULL, &mesh, NULL), ERD_OK);
    {
        /* an .erd file of many points would exceed it too; a tiny one does not */
        ck_assert_status(erd_encode_file(mesh, NULL, tmp_path("m.erd"), &err), ERD_OK);
        ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
        lim.rlim_cur = 10; /* below the 32 bytes of any .erd file */
        ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &lim), 0);
        ck_assert_status(erd_encode_file(mesh, NULL, tmp_path("m.erd"), &err), ERD_E_IO);
    }
    ck_assert_int_eq(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, SIG_DFL);
    ck_assert_int_eq(tmpdir_entries(), before + 1); /* m.erd from the first call, no temporaries */
    {
        erd_mesh *m2 = NULL; /* the file of the successful call is intact */
        ck_assert_status(erd_decode_file(tmp_path("m.erd"), NULL, NULL, &m2, NULL), ERD_OK);
        erd_mesh_destroy(m2);
    }
    ck_assert_status(erd_image_read_file(p, NULL, &back, NULL), ERD_OK);
    assert_same_image(small, back, "the old file");
    erd_image_destroy(back);
    /* the mode of the replaced file is kept */
    ck_assert_status(erd_image_write_file(big, p, ERD_FORMAT_AUTO, NULL), ERD_OK);
    ck_assert_int_eq(stat(p, &st), 0);
    ck_assert_uint_eq(st.st_mode & 0777, 0640);
    /* a symbolic link is followed and kept */
    snprintf(target, sizeof target, "%s", tmp_path("link.pgm"));
    ck_assert_int_eq(symlink("keep.pgm", target), 0);
    ck_assert_status(erd_image_write_file(small, target, ERD_FORMAT_AUTO, NULL), ERD_OK);
    ck_assert_int_eq(lstat(target, &st), 0);
    ck_assert(S_ISLNK(st.st_mode));
    ck_assert_status(erd_image_read_file(p, NULL, &back, NULL), ERD_OK);
    assert_same_image(small, back, "through the link");
    erd_image_destroy(back);
    /* a device is written in place, never replaced; a directory is refused */
    ck_assert_status(erd_image_write_file(small, "/dev/null", ERD_FORMAT_PGM, &err), ERD_OK);
    ck_assert_int_eq(stat("/dev/null", &st), 0);
    ck_assert(S_ISCHR(st.st_mode));
    ck_assert_status(erd_image_write_file(small, tmpdir, ERD_FORMAT_PGM, &err), ERD_E_IO);
    ck_assert_msg(strstr(err.message, "directory") != NULL, "%s", err.message);
    remove(target);
    remove(p);
    remove(tmp_path("m.erd"));
    erd_mesh_destroy(mesh);
    erd_image_destroy(small);
    erd_image_destroy(big);
}
END_TEST

START_TEST(format_names_and_detection)
{
    erd_image_format f;
    ck_assert_status(erd_image_format_from_path("a/b.PnG", &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_PNG);
    ck_assert_status(erd_image_format_from_path("x.tif", &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_TIFF);
    ck_assert_status(erd_image_format_from_path("x.TIFF", &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_TIFF);
    ck_assert_status(erd_image_format_from_path("x.pgm", &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_PGM);
    ck_assert_status(erd_image_format_from_path("x.jpg", &f), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_format_from_path("png", &f), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_format_from_path(NULL, &f), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_detect_format("MM\0*", 4, &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_TIFF);
    ck_assert_status(erd_image_detect_format("II*\0", 4, &f), ERD_OK);
    ck_assert_status(erd_image_detect_format("P5", 2, &f), ERD_OK);
    ck_assert_int_eq(f, ERD_FORMAT_PGM);
    ck_assert_status(erd_image_detect_format("GIF89a", 6, &f), ERD_E_FORMAT);
    ck_assert_status(erd_image_detect_format(NULL, 0, &f), ERD_E_FORMAT);
    ck_assert_status(erd_image_detect_format(NULL, 3, &f), ERD_E_INVALID_ARG);
}
END_TEST

/* ------------------------------------------------------ shared images */

typedef struct known_image {
    const char *file;
    uint32_t w, h, bits;
    int colour;
} known_image;

static const known_image shared_images[] = {
    {"barbara.png", 512, 512, 8, 0},   {"boat.png", 512, 512, 8, 0},
    {"bull.png", 1024, 768, 8, 0},     {"camera.png", 512, 512, 8, 0},
    {"cthead12.png", 512, 512, 12, 0}, {"lena.png", 512, 512, 8, 0},
    {"man.png", 1024, 1024, 8, 0},     {"mandrill.png", 512, 512, 8, 0},
    {"peppers.png", 512, 512, 8, 0},   {"wheel256.png", 256, 256, 8, 0},
    {"color/lena_color.png", 512, 512, 8, 1},
    {"color/mandrill_color.png", 512, 512, 8, 1},
    {"color/peppers_color.png", 512, 512, 8, 1},
};

static erd_image *read_shared(const char *dir, const char *file, uint32_t flags, erd_status want)
{
    char path[1024];
    erd_read_options o;
    erd_image *img = NULL;
    erd_error err;
    erd_status st;
    snprintf(path, sizeof path, "%s/%s", dir, file);
    erd_read_options_init(&o);
    o.flags = flags;
    err.message[0] = '\0';
    st = erd_image_read_file(path, &o, &img, &err);
    ck_assert_msg(st == want, "%s: %s (%s), expected %s", file, erd_status_name(st), err.message,
                  erd_status_name(want));
    return img;
}

START_TEST(shared_images_have_their_known_size_and_depth)
{
    const char *dir = tu_shared_images();
    size_t i;
#if !ERD_HAVE_PNG
    printf("built without PNG: shared images case skipped\n");
    return;
#endif
    for (i = 0; i < sizeof shared_images / sizeof shared_images[0]; i++) {
        const known_image *k = &shared_images[i];
        erd_image *img;
        if (k->colour) {
            /* RGB without the flag, grey with it: the grey is the luma of
             * the RGB, and the RGB survives every writer. */
            erd_image *grey = read_shared(dir, k->file, ERD_READ_TO_GREY, ERD_OK);
            erd_image_metrics m;
            size_t f;
            img = read_shared(dir, k->file, 0, ERD_OK);
            ck_assert_msg(erd_image_width(img) == k->w && erd_image_height(img) == k->h &&
                              erd_image_bits(img) == k->bits && erd_image_channels(img) == 3,
                          "%s: %ux%u %u-bit, %u channels", k->file, erd_image_width(img),
                          erd_image_height(img), erd_image_bits(img), erd_image_channels(img));
            for (f = 0; f < (size_t)k->w * k->h; f++) {
                const uint16_t *p = erd_image_cdata(img) + 3 * f;
                ck_assert_uint_eq(erd_image_cdata(grey)[f], erdp_luma709(p[0], p[1], p[2]));
            }
            for (f = 0; f < NFORMATS + 1; f++) {
                erd_image_format fmt = f < NFORMATS ? all_formats[f] : ERD_FORMAT_PPM;
                erd_image *back = NULL;
                erd_buffer b;
                if (fmt == ERD_FORMAT_PGM)
                    continue;
                encode(img, fmt, &b);
                ck_assert_status(read_counted(b.data, b.size, 0, &back), ERD_OK);
                erd_image_metrics_init(&m);
                ck_assert_status(erd_image_compare(img, back, &m, NULL), ERD_OK);
                ck_assert_msg(m.squared_error == 0 && m.channels == 3, "%s: format %d", k->file,
                              (int)fmt);
                erd_image_destroy(back);
                erd_buffer_free(&b);
            }
            erd_image_destroy(grey);
            erd_image_destroy(img);
        }
        img = read_shared(dir, k->file, k->colour ? ERD_READ_TO_GREY : 0, ERD_OK);
        ck_assert_msg(erd_image_width(img) == k->w && erd_image_height(img) == k->h &&
                          erd_image_bits(img) == k->bits && erd_image_channels(img) == 1,
                      "%s: %ux%u %u-bit, expected %ux%u %u-bit", k->file, erd_image_width(img),
                      erd_image_height(img), erd_image_bits(img), k->w, k->h, k->bits);
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(cthead12_keeps_its_true_values)
{
    const char *dir = tu_shared_images();
    erd_image *img;
    size_t i, odd = 0;
    if (!ERD_HAVE_PNG) {
        printf("built without PNG: case skipped\n");
        return;
    }
    img = read_shared(dir, "cthead12.png", 0, ERD_OK);
    /* SOURCES.md: stored values 0..2492 (HU + 1024), unscaled in 16 bits. */
    ck_assert_uint_eq(erdp_image_max_sample(img), 2492);
    for (i = 0; i < 512u * 512u; i++)
        odd += erd_image_cdata(img)[i] & 15u;
    ck_assert_msg(odd > 0, "low bits all zero: values were scaled");
    erd_image_destroy(img);
}
END_TEST

START_TEST(bt709_luma_reproduces_the_shared_grey_images)
{
    /* SOURCES.md: peppers.png and lena.png equal round(BT.709 luma) of the
     * colour originals at 99.77% and 99.68% of pixels, max difference 1. */
    static const char *const pairs[][2] = {{"color/peppers_color.png", "peppers.png"},
                                           {"color/lena_color.png", "lena.png"}};
    const char *dir = tu_shared_images();
    size_t p, i, same;
    uint32_t maxd;
    if (!ERD_HAVE_PNG) {
        printf("built without PNG: case skipped\n");
        return;
    }
    for (p = 0; p < 2; p++) {
        erd_image *c = read_shared(dir, pairs[p][0], ERD_READ_TO_GREY, ERD_OK);
        erd_image *g = read_shared(dir, pairs[p][1], 0, ERD_OK);
        erd_image_metrics m;
        same = 0;
        for (i = 0; i < 512u * 512u; i++)
            same += erd_image_cdata(c)[i] == erd_image_cdata(g)[i];
        erd_image_metrics_init(&m);
        ck_assert_status(erd_image_compare(g, c, &m, NULL), ERD_OK);
        maxd = m.max_abs_error;
        printf("%s: BT.709 luma equals %s at %.2f%% of pixels, max diff %u\n", pairs[p][0],
               pairs[p][1], 100.0 * (double)same / (512.0 * 512.0), maxd);
        ck_assert_msg(same * 1000 >= 512u * 512u * 995, "%s: only %zu pixels agree", pairs[p][0],
                      same);
        ck_assert_uint_le(maxd, 1);
        erd_image_destroy(c);
        erd_image_destroy(g);
    }
}
END_TEST

START_TEST(committed_sample_matches_the_shared_camera)
{
    const char *root = getenv("ERD_SOURCE_ROOT");
    char path[1024];
    erd_image *img = NULL;
    erd_error err;
    if (root == NULL || !ERD_HAVE_PNG) {
        printf("ERD_SOURCE_ROOT or PNG absent: case skipped\n");
        return;
    }
    snprintf(path, sizeof path, "%s/tests/data/camera.png", root);
    ck_assert_msg(erd_image_read_file(path, NULL, &img, &err) == ERD_OK, "%s", err.message);
    ck_assert_uint_eq(erd_image_width(img), 512);
    ck_assert_uint_eq(erd_image_height(img), 512);
    ck_assert_uint_eq(erd_image_bits(img), 8);
    erd_image_destroy(img);
}
END_TEST

/* ------------------------------------------------ PNG built by libpng */

#if ERD_HAVE_PNG
typedef struct png_spec {
    int ctype, depth, interlace, sbit; /* sbit 0: no chunk */
    int npalette;
    png_color palette[4];
} png_spec;

static void mem_write(png_structp p, png_bytep d, size_t n)
{
    ck_assert_status(erdp_buffer_append(png_get_io_ptr(p), d, n), ERD_OK);
}
static void mem_flush(png_structp p) { (void)p; }

/* Encode raw rows (already in PNG sample layout) with libpng itself. */
static void make_png(const png_spec *s, uint32_t w, uint32_t h, const uint8_t *raw,
                     size_t rowbytes, erd_buffer *out)
{
    png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(p);
    png_color_8 sig;
    uint32_t y;
    ck_assert_status(erd_buffer_init(out, NULL), ERD_OK);
    if (setjmp(png_jmpbuf(p)))
        ck_abort_msg("libpng failed to write the test PNG");
    png_set_write_fn(p, out, mem_write, mem_flush);
    png_set_IHDR(p, info, w, h, s->depth, s->ctype, s->interlace, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (s->npalette > 0)
        png_set_PLTE(p, info, s->palette, s->npalette);
    if (s->sbit > 0) {
        memset(&sig, 0, sizeof sig);
        sig.gray = sig.red = sig.green = sig.blue = (png_byte)s->sbit;
        png_set_sBIT(p, info, &sig);
    }
    png_write_info(p, info);
    if (s->interlace != PNG_INTERLACE_NONE) {
        png_bytep *rows = malloc(h * sizeof *rows);
        for (y = 0; y < h; y++)
            rows[y] = (png_bytep)raw + (size_t)y * rowbytes;
        png_write_image(p, rows);
        free(rows);
    } else {
        for (y = 0; y < h; y++)
            png_write_row(p, raw + (size_t)y * rowbytes);
    }
    png_write_end(p, NULL);
    png_destroy_write_struct(&p, &info);
}

START_TEST(png_colour_is_refused_or_converted)
{
    /* 2x2 RGB: red, green, blue, (10,20,30); luma 54, 182, 18, 19. */
    static const uint8_t rgb[] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    static const uint16_t luma[] = {54, 182, 18, 19};
    uint8_t rgba[16], ga[8], rgb16[24];
    png_spec s = {PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, 0, 0, {{0, 0, 0}}};
    erd_buffer b;
    erd_image *img = NULL;
    erd_error err;
    int i;

    make_png(&s, 2, 2, rgb, 6, &b);
    ck_assert_status(read_mem(b.data, b.size, 0, &img, &err), ERD_OK);
    assert_samples(img, 3, 8, rgb, 12, "RGB PNG");
    erd_image_destroy(img);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    for (i = 0; i < 4; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], luma[i]);
    ck_assert_uint_eq(erd_image_bits(img), 8);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    for (i = 0; i < 4; i++) { /* RGBA: alpha dropped */
        memcpy(rgba + 4 * i, rgb + 3 * i, 3);
        rgba[4 * i + 3] = (uint8_t)(i * 80);
    }
    s.ctype = PNG_COLOR_TYPE_RGB_ALPHA;
    make_png(&s, 2, 2, rgba, 8, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    assert_samples(img, 4, 8, rgba, 16, "RGBA PNG");
    erd_image_destroy(img);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    for (i = 0; i < 4; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], luma[i]);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    for (i = 0; i < 4; i++) { /* grey+alpha */
        ga[2 * i] = (uint8_t)(i * 60 + 7);
        ga[2 * i + 1] = 0;
    }
    s.ctype = PNG_COLOR_TYPE_GRAY_ALPHA;
    make_png(&s, 2, 2, ga, 4, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    assert_samples(img, 2, 8, ga, 8, "grey+alpha PNG");
    erd_image_destroy(img);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    for (i = 0; i < 4; i++)
        ck_assert_uint_eq(erd_image_cdata(img)[i], i * 60 + 7);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    for (i = 0; i < 12; i++) { /* 16-bit RGB: v*257 gives luma*257 */
        rgb16[2 * i] = rgb[i];
        rgb16[2 * i + 1] = rgb[i];
    }
    s.ctype = PNG_COLOR_TYPE_RGB;
    s.depth = 16;
    make_png(&s, 2, 2, rgb16, 12, &b);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 16);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 13933); /* round(0.2126*65535) */
    ck_assert_uint_eq(erd_image_cdata(img)[1], 46871); /* round(0.7152*65535) */
    ck_assert_uint_eq(erd_image_cdata(img)[2], 4732);  /* round(0.0722*65535) */
    erd_image_destroy(img);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(png_palettes)
{
    /* 2-bit palette image, 4x1, indices 0 1 2 3. */
    static const uint8_t idx[] = {0x1b};
    png_spec grey = {PNG_COLOR_TYPE_PALETTE, 2, PNG_INTERLACE_NONE, 0, 4,
                     {{0, 0, 0}, {9, 9, 9}, {100, 100, 100}, {255, 255, 255}}};
    png_spec colour = {PNG_COLOR_TYPE_PALETTE, 2, PNG_INTERLACE_NONE, 0, 3,
                       {{0, 0, 0}, {255, 0, 0}, {0, 0, 255}, {0, 0, 0}}};
    static const uint8_t bad_idx[] = {0x1b}; /* index 3 beyond 3 entries */
    static const uint8_t ok_idx[] = {0x18};  /* 0 1 2 0 */
    erd_buffer b;
    erd_image *img = NULL;

    make_png(&grey, 4, 1, idx, 1, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 8);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 0);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 9);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 100);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 255);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    make_png(&colour, 4, 1, ok_idx, 1, &b);
    {
        static const uint8_t want[] = {0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 0};
        ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
        assert_samples(img, 3, 8, want, 12, "palette PNG");
        erd_image_destroy(img);
    }
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 54);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 18);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 0);
    erd_image_destroy(img);
    damage(&b, "palette PNG");
    erd_buffer_free(&b);

    make_png(&colour, 4, 1, bad_idx, 1, &b);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, NULL), ERD_E_FORMAT);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(png_low_depths_interlace_and_sbit)
{
    uint8_t raw[64 * 2 * 40];
    png_spec s = {PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_ADAM7, 12, 0, {{0, 0, 0}}};
    erd_image *ref = random_image(37, 23, 12, 77), *img = NULL;
    erd_buffer b;
    uint32_t x, y, v;
    uint64_t seed = 3;

    /* Adam7, 16-bit, sBIT 12, unscaled values: read back as they are. */
    for (y = 0; y < 23; y++)
        for (x = 0; x < 37; x++) {
            v = erd_image_cdata(ref)[y * 37 + x];
            raw[y * 74 + 2 * x] = (uint8_t)(v >> 8);
            raw[y * 74 + 2 * x + 1] = (uint8_t)v;
        }
    make_png(&s, 37, 23, raw, 74, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    assert_same_image(ref, img, "interlaced 12-in-16");
    erd_image_destroy(img);
    damage(&b, "interlaced PNG");
    erd_buffer_free(&b);

    /* The PNG specification's convention: values scaled up (v << 4 with
     * bit replication) are shifted back to their true 12 bits. */
    for (y = 0; y < 23; y++)
        for (x = 0; x < 37; x++) {
            v = erd_image_cdata(ref)[y * 37 + x];
            v = (v << 4) | (v >> 8);
            raw[y * 74 + 2 * x] = (uint8_t)(v >> 8);
            raw[y * 74 + 2 * x + 1] = (uint8_t)v;
        }
    s.interlace = PNG_INTERLACE_NONE;
    make_png(&s, 37, 23, raw, 74, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    assert_same_image(ref, img, "scaled 12-in-16");
    erd_image_destroy(img);
    erd_buffer_free(&b);
    erd_image_destroy(ref);

    /* 4-bit grey, interlaced, no sBIT: 4 bits, values not scaled to 8. */
    ref = random_image(9, 5, 4, seed);
    memset(raw, 0, sizeof raw);
    for (y = 0; y < 5; y++)
        for (x = 0; x < 9; x++)
            raw[y * 5 + x / 2] |= (uint8_t)(erd_image_cdata(ref)[y * 9 + x] << (x % 2 ? 0 : 4));
    s.depth = 4;
    s.sbit = 0;
    s.interlace = PNG_INTERLACE_ADAM7;
    make_png(&s, 9, 5, raw, 5, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    assert_same_image(ref, img, "4-bit interlaced");
    erd_image_destroy(img);
    erd_buffer_free(&b);
    erd_image_destroy(ref);
}
END_TEST

typedef struct mem_reader {
    const uint8_t *d;
    size_t n, pos;
} mem_reader;

static void mem_read(png_structp p, png_bytep out, size_t n)
{
    mem_reader *m = png_get_io_ptr(p);
    if (m->n - m->pos < n)
        png_error(p, "truncated");
    memcpy(out, m->d + m->pos, n);
    m->pos += n;
}

/* The samples of a grey PNG as libpng stores them, unpacked but unscaled
 * (what a viewer that ignores sBIT shows); w*h values into out. */
static void raw_png_samples(const erd_buffer *b, uint32_t w, uint32_t h, uint32_t *out)
{
    png_structp p = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(p);
    mem_reader m = {b->data, b->size, 0};
    uint8_t row[2 * 4096];
    uint32_t x, y;
    int depth;
    if (setjmp(png_jmpbuf(p)))
        ck_abort_msg("libpng failed to read the PNG");
    png_set_read_fn(p, &m, mem_read);
    png_read_info(p, info);
    depth = png_get_bit_depth(p, info);
    if (depth < 8)
        png_set_packing(p);
    png_read_update_info(p, info);
    ck_assert_uint_le(png_get_rowbytes(p, info), sizeof row);
    for (y = 0; y < h; y++) {
        png_read_row(p, row, NULL);
        for (x = 0; x < w; x++)
            out[(size_t)y * w + x] = depth == 16 ? (uint32_t)row[2 * x] << 8 | row[2 * x + 1] : row[x];
    }
    png_destroy_read_struct(&p, &info, NULL);
}

/* Issue 15: 10-, 12- and 16-bit... outputs stored raw values in 16-bit
 * PNGs, which every viewer shows almost black. The writer scales to the
 * full range of the PNG depth by the exact rule round(v (2^d - 1) /
 * (2^bits - 1)), with sBIT; the reader gets every value back exactly, for
 * every depth, also for a dark image whose scaled samples all fit the true
 * depth (the case the reader must not take for unscaled data). */
START_TEST(png_writer_scales_to_the_full_range)
{
    uint32_t bits, raw[64 * 8];
    for (bits = 1; bits <= 16; bits++) {
        uint32_t d = bits <= 1 ? 1 : bits <= 2 ? 2 : bits <= 4 ? 4 : bits <= 8 ? 8 : 16;
        uint32_t M = (1u << bits) - 1u, top = (1u << d) - 1u, pass;
        for (pass = 0; pass < 3; pass++) {
            erd_image *img = random_image(64, 8, bits, 40 + bits), *back = NULL;
            uint16_t *px = erd_image_data(img);
            erd_buffer b;
            size_t i;
            if (pass == 1) /* dark: the scaled samples all fit `bits` bits */
                for (i = 0; i < 64 * 8; i++)
                    px[i] = (uint16_t)(px[i] >> (d - bits + 1));
            if (pass == 2) /* every value once, where they fit */
                for (i = 0; i < 64 * 8; i++)
                    px[i] = (uint16_t)(i <= M ? i : M - (i % (M + 1)));
            encode(img, ERD_FORMAT_PNG, &b);
            raw_png_samples(&b, 64, 8, raw);
            for (i = 0; i < 64 * 8; i++) {
                uint32_t want = (uint32_t)((2u * (uint64_t)px[i] * top + M) / (2u * M));
                ck_assert_msg(raw[i] == want, "%u bits: sample %zu (%u) stored as %u, expected %u",
                              bits, i, px[i], raw[i], want);
            }
            ck_assert_uint_eq(erdp_png_scale(M, bits, d), top); /* the maximum to the maximum */
            ck_assert_status(read_mem(b.data, b.size, 0, &back, NULL), ERD_OK);
            assert_same_image(img, back, "scaled PNG");
            erd_image_destroy(back);
            erd_buffer_free(&b);
            erd_image_destroy(img);
        }
    }
}
END_TEST

START_TEST(png_writer_uses_the_smallest_depth_and_sbit)
{
    static const struct { uint32_t bits; uint8_t depth, sbit; } cases[] = {
        {1, 1, 0}, {2, 2, 0}, {3, 4, 3}, {4, 4, 0}, {6, 8, 6},
        {8, 8, 0}, {10, 16, 10}, {12, 16, 12}, {16, 16, 0}};
    size_t i, p;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        erd_image *img = random_image(5, 3, cases[i].bits, i);
        erd_buffer b;
        int sbit = 0;
        encode(img, ERD_FORMAT_PNG, &b);
        ck_assert_uint_eq(b.data[24], cases[i].depth); /* IHDR bit depth */
        ck_assert_uint_eq(b.data[25], 0);              /* grey */
        for (p = 8; p + 8 < b.size; p += 12 + ((size_t)b.data[p] << 24 | (size_t)b.data[p + 1] << 16 |
                                              (size_t)b.data[p + 2] << 8 | b.data[p + 3]))
            if (memcmp(b.data + p + 4, "sBIT", 4) == 0)
                sbit = b.data[p + 8];
        ck_assert_msg(sbit == cases[i].sbit, "%u bits: sBIT %d, expected %u", cases[i].bits, sbit,
                      cases[i].sbit);
        erd_buffer_free(&b);
        erd_image_destroy(img);
    }
}
END_TEST
#endif /* ERD_HAVE_PNG */

/* ------------------------------------------------ TIFF built by libtiff */

#if ERD_HAVE_TIFF
typedef struct tiff_spec {
    uint16_t bps, spp, photometric, sampleformat;
    uint32_t tile; /* 0: strips */
    const char *mode;
    int maxsample; /* < 0: no tag */
} tiff_spec;

/* Write a TIFF with libtiff from samples (one uint16 per sample). */
static void make_tiff(const tiff_spec *s, uint32_t w, uint32_t h, const uint16_t *samples,
                      erd_buffer *out)
{
    const char *path = tmp_path("made.tif");
    TIFF *t = TIFFOpen(path, s->mode);
    size_t rowbytes;
    uint8_t *buf;
    uint8_t *data;
    size_t size;
    uint32_t x, y, k, y0, x0, tw, th;
    ck_assert_ptr_nonnull(t);
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, s->bps);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, s->spp);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, s->photometric);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, s->sampleformat);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    if (s->spp == 2) {
        uint16_t extra = EXTRASAMPLE_UNASSALPHA;
        TIFFSetField(t, TIFFTAG_EXTRASAMPLES, 1, &extra);
    }
    if (s->maxsample >= 0)
        TIFFSetField(t, TIFFTAG_MAXSAMPLEVALUE, (uint16_t)s->maxsample);
    if (s->tile) {
        TIFFSetField(t, TIFFTAG_TILEWIDTH, s->tile);
        TIFFSetField(t, TIFFTAG_TILELENGTH, s->tile);
    } else {
        TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 3);
    }
    tw = s->tile ? s->tile : w;
    th = s->tile ? s->tile : 1;
    rowbytes = ((size_t)tw * s->spp * s->bps + 7) / 8;
    buf = calloc(rowbytes * th, 1);
    for (y0 = 0; y0 < h; y0 += th) {
        for (x0 = 0; x0 < w; x0 += tw) {
            memset(buf, 0, rowbytes * th);
            for (y = 0; y < th && y0 + y < h; y++)
                for (x = 0; x < tw && x0 + x < w; x++)
                    for (k = 0; k < s->spp; k++) {
                        uint16_t v = samples[((size_t)(y0 + y) * w + x0 + x) * s->spp + k];
                        size_t idx = (size_t)x * s->spp + k;
                        uint8_t *row = buf + rowbytes * y;
                        if (s->bps == 16)
                            memcpy(row + 2 * idx, &v, 2);
                        else if (s->bps == 8)
                            row[idx] = (uint8_t)v;
                        else
                            row[idx * s->bps / 8] |=
                                (uint8_t)(v << (8 - s->bps - (idx * s->bps) % 8));
                    }
            if (s->tile)
                ck_assert_int_ge(TIFFWriteTile(t, buf, x0, y0, 0, 0), 0);
            else
                ck_assert_int_ge(TIFFWriteScanline(t, buf, y0, 0), 0);
        }
    }
    free(buf);
    TIFFClose(t);
    ck_assert_int_eq(load_file(path, &data, &size), 0);
    ck_assert_status(erd_buffer_init(out, NULL), ERD_OK);
    ck_assert_status(erdp_buffer_append(out, data, size), ERD_OK);
    free(data);
    remove(path);
}

static uint16_t *random_samples(size_t n, uint32_t bits, uint64_t seed)
{
    uint16_t *s = malloc(n * sizeof *s);
    size_t i;
    for (i = 0; i < n; i++)
        s[i] = (uint16_t)(tu_rand(&seed) & ((1u << bits) - 1u));
    return s;
}

START_TEST(tiff_depths_strips_tiles_and_byte_orders)
{
    static const tiff_spec specs[] = {
        {8, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "w", -1},
        {16, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "wb", -1}, /* big-endian */
        {16, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "wl", -1},
        {8, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 16, "w", -1},  /* tiles */
        {16, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 16, "wb", -1},
        {4, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "w", -1},
        {2, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 16, "w", -1},
        {1, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "w", -1},
        {16, 1, PHOTOMETRIC_MINISBLACK, SAMPLEFORMAT_UINT, 0, "w", 4095},
    };
    size_t i, j, n = 37 * 23;
    for (i = 0; i < sizeof specs / sizeof specs[0]; i++) {
        uint32_t bits = specs[i].maxsample > 0 ? 12 : specs[i].bps;
        uint16_t *smp = random_samples(n, bits, i);
        erd_buffer b;
        erd_image *img = NULL;
        make_tiff(&specs[i], 37, 23, smp, &b);
        ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
        ck_assert_msg(erd_image_bits(img) == bits, "spec %zu: %u bits, expected %u", i,
                      erd_image_bits(img), bits);
        for (j = 0; j < n; j++)
            ck_assert_msg(erd_image_cdata(img)[j] == smp[j], "spec %zu sample %zu: %u, expected %u",
                          i, j, erd_image_cdata(img)[j], smp[j]);
        if (specs[i].tile)
            damage(&b, "tiled TIFF");
        erd_image_destroy(img);
        erd_buffer_free(&b);
        free(smp);
    }
}
END_TEST

START_TEST(tiff_photometric_and_colour)
{
    tiff_spec s = {8, 1, PHOTOMETRIC_MINISWHITE, SAMPLEFORMAT_UINT, 0, "w", -1};
    uint16_t grey[4] = {0, 10, 200, 255}, rgb[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    uint16_t ga[8] = {5, 0, 6, 0, 7, 0, 8, 0}, big[4] = {0, 1, 2, 300};
    erd_buffer b;
    erd_image *img = NULL;
    erd_error err;

    make_tiff(&s, 2, 2, grey, &b); /* MinIsWhite: inverted */
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 255);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 55);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    s.photometric = PHOTOMETRIC_RGB;
    s.spp = 3;
    make_tiff(&s, 2, 2, rgb, &b);
    ck_assert_status(read_mem(b.data, b.size, 0, &img, &err), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 3);
    ck_assert_int_eq(memcmp(erd_image_cdata(img), rgb, sizeof rgb), 0);
    erd_image_destroy(img);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 54);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 182);
    ck_assert_uint_eq(erd_image_cdata(img)[2], 18);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 19);
    erd_image_destroy(img);
    damage(&b, "RGB TIFF");
    erd_buffer_free(&b);

    s.photometric = PHOTOMETRIC_MINISBLACK;
    s.spp = 2;
    make_tiff(&s, 2, 2, ga, &b); /* ExtraSamples: unassociated alpha */
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_channels(img), 2);
    ck_assert_int_eq(memcmp(erd_image_cdata(img), ga, sizeof ga), 0);
    erd_image_destroy(img);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 8);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    s.spp = 1;
    s.sampleformat = SAMPLEFORMAT_INT;
    make_tiff(&s, 2, 2, grey, &b);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, NULL), ERD_E_UNSUPPORTED);
    erd_buffer_free(&b);

    /* MaxSampleValue that the data break is ignored: 16 bits kept. */
    s.sampleformat = SAMPLEFORMAT_UINT;
    s.bps = 16;
    s.maxsample = 255;
    make_tiff(&s, 2, 2, big, &b);
    ck_assert_status(read_counted(b.data, b.size, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 16);
    ck_assert_uint_eq(erd_image_cdata(img)[3], 300);
    erd_image_destroy(img);
    erd_buffer_free(&b);

    s.bps = 8;
    s.maxsample = -1;
    s.photometric = PHOTOMETRIC_SEPARATED; /* CMYK-like: not read */
    make_tiff(&s, 2, 2, grey, &b);
    ck_assert_status(read_counted(b.data, b.size, ERD_READ_TO_GREY, NULL), ERD_E_UNSUPPORTED);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(tiff_writer_records_the_depth)
{
    static const uint32_t bits[] = {1, 5, 8, 12, 16};
    size_t i;
    for (i = 0; i < 5; i++) {
        erd_image *img = random_image(300, 301, bits[i], i), *back = NULL;
        erd_buffer b;
        encode(img, ERD_FORMAT_TIFF, &b);
        ck_assert_status(read_counted(b.data, b.size, 0, &back), ERD_OK);
        assert_same_image(img, back, "TIFF with several strips");
        erd_image_destroy(back);
        erd_buffer_free(&b);
        erd_image_destroy(img);
    }
}
END_TEST

/* Minimal little-endian TIFF: header and one IFD of 8 entries, strip data
 * claimed at offset 8 (the file holds none). */
static size_t tiff_header_only(uint8_t *out, uint32_t w, uint32_t h)
{
    static const uint16_t tags[8] = {256, 257, 258, 259, 262, 273, 278, 279};
    uint32_t vals[8];
    size_t p = 0, i;
    vals[0] = w;
    vals[1] = h;
    vals[2] = 8;
    vals[3] = 1;
    vals[4] = 1;
    vals[5] = 100000; /* strip offset: beyond the end of the file */
    vals[6] = h;
    vals[7] = w * h;
    memcpy(out, "II*\0", 4);
    out[4] = 8, out[5] = out[6] = out[7] = 0;
    p = 8;
    out[p++] = 8, out[p++] = 0;
    for (i = 0; i < 8; i++) {
        out[p++] = (uint8_t)tags[i], out[p++] = (uint8_t)(tags[i] >> 8);
        out[p++] = 4, out[p++] = 0; /* LONG */
        out[p++] = 1, out[p++] = 0, out[p++] = 0, out[p++] = 0;
        out[p++] = (uint8_t)vals[i], out[p++] = (uint8_t)(vals[i] >> 8);
        out[p++] = (uint8_t)(vals[i] >> 16), out[p++] = (uint8_t)(vals[i] >> 24);
    }
    out[p++] = 0, out[p++] = 0, out[p++] = 0, out[p++] = 0;
    return p;
}
#endif /* ERD_HAVE_TIFF */

/* --------------------------------------------------- malformed input */

/* Truncate a valid file at every offset (or every `step` bytes): strict
 * formats must say ERD_E_FORMAT; TIFF may also succeed when the missing
 * bytes were not needed, but then the image must be exact. Never a leak. */
static void truncations(const erd_buffer *file, const erd_image *ref, size_t step, int strict,
                        const char *what)
{
    size_t k, accepted = 0;
    for (k = 0; k < file->size; k += (k < 64 ? 1 : step)) {
        erd_image *img = NULL;
        erd_status st = read_counted(file->data, k, 0, &img);
        if (st == ERD_OK) {
            ck_assert_msg(!strict, "%s truncated to %zu of %zu bytes was accepted", what, k,
                          file->size);
            assert_same_image(ref, img, what);
            accepted++;
            erd_image_destroy(img);
        } else {
            ck_assert_msg(st == ERD_E_FORMAT, "%s truncated to %zu bytes: %s", what, k,
                          erd_status_name(st));
        }
    }
    if (accepted)
        printf("%s: %zu truncations only lost bytes that were not needed\n", what, accepted);
}

START_TEST(truncated_files_are_refused)
{
    static const uint32_t bits[] = {8, 12, 1};
    size_t f, b;
    for (f = 0; f < NFORMATS; f++) {
        for (b = 0; b < 3; b++) {
            erd_image *img = random_image(41, 19, bits[b], 11 + b);
            erd_buffer buf;
            char what[64];
            snprintf(what, sizeof what, "%s %u-bit", ext_of[all_formats[f]], bits[b]);
            encode(img, all_formats[f], &buf);
            truncations(&buf, img, 7, all_formats[f] != ERD_FORMAT_TIFF, what);
            erd_buffer_free(&buf);
            erd_image_destroy(img);
        }
    }
}
END_TEST

START_TEST(truncated_plain_pgm_is_refused)
{
    static const char pgm[] = "P2\n# comment\n3 2\n# another\n1000\n0 1 2\n999 1000 7\n";
    size_t k, last = sizeof pgm - 1 - 2; /* the final "7\n" */
    erd_image *img = NULL;
    ck_assert_status(read_counted(pgm, sizeof pgm - 1, 0, &img), ERD_OK);
    ck_assert_uint_eq(erd_image_bits(img), 10);
    ck_assert_uint_eq(erd_image_cdata(img)[4], 1000);
    erd_image_destroy(img);
    for (k = 0; k < last; k++)
        ck_assert_msg(read_counted(pgm, k, 0, NULL) == ERD_E_FORMAT, "P2 cut at %zu accepted", k);
}
END_TEST

START_TEST(corrupted_files_are_handled)
{
    size_t f, i;
    uint64_t seed = 11;
    for (f = 0; f < NFORMATS; f++) {
        erd_image *img = random_image(33, 21, 12, f);
        erd_buffer buf;
        encode(img, all_formats[f], &buf);
        damage(&buf, ext_of[all_formats[f]]);
        erd_buffer_free(&buf);
        erd_image_destroy(img);
    }
    /* RGBA in every colour writer's layout (PGM takes grey only: PAM) */
    for (f = 0; f < NFORMATS; f++) {
        erd_image_format fmt = all_formats[f] == ERD_FORMAT_PGM ? ERD_FORMAT_PPM : all_formats[f];
        erd_image *img = NULL;
        erd_buffer buf;
        char what[32];
        ck_assert_status(erd_image_create(19, 13, 4, 10, NULL, &img), ERD_OK);
        for (i = 0; i < 19u * 13u * 4u; i++)
            erd_image_data(img)[i] = (uint16_t)(tu_rand(&seed) & 1023u);
        encode(img, fmt, &buf);
        snprintf(what, sizeof what, "RGBA %s", fmt == ERD_FORMAT_PPM ? "pam" : ext_of[fmt]);
        damage(&buf, what);
        erd_buffer_free(&buf);
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(libraries_print_nothing_on_bad_input)
{
    /* Redirect stderr and stdout to a file while reading damaged files. */
    const char *path = tmp_path("stderr.txt");
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600), saved_err, saved_out;
    size_t f, k;
    struct stat sb;
    ck_assert_int_ge(fd, 0);
    fflush(stdout);
    fflush(stderr);
    saved_err = dup(2);
    saved_out = dup(1);
    dup2(fd, 2);
    dup2(fd, 1);
    for (f = 0; f < NFORMATS; f++) {
        erd_image *img = random_image(20, 20, 8, f);
        erd_buffer buf;
        encode(img, all_formats[f], &buf);
        for (k = 0; k < buf.size; k += 3) {
            erd_image *out = NULL;
            buf.data[k] ^= 0x5a;
            if (erd_image_read_memory(buf.data, buf.size, NULL, &out, NULL) == ERD_OK)
                erd_image_destroy(out);
            if (erd_image_read_memory(buf.data, k, NULL, &out, NULL) == ERD_OK)
                erd_image_destroy(out);
            buf.data[k] ^= 0x5a;
        }
        erd_buffer_free(&buf);
        erd_image_destroy(img);
    }
    fflush(stdout);
    fflush(stderr);
    dup2(saved_err, 2);
    dup2(saved_out, 1);
    close(saved_err);
    close(saved_out);
    close(fd);
    ck_assert_int_eq(stat(path, &sb), 0);
    ck_assert_msg(sb.st_size == 0, "%lld bytes were printed while reading bad files",
                  (long long)sb.st_size);
    remove(path);
}
END_TEST

START_TEST(wrong_magic_is_a_format_error)
{
    static const char *const junk[] = {"GIF89a\1\0\1\0", "\x89PNX\r\n\x1a\n0000000000",
                                       "II*", "MM\0", "P", "P8 1 1 1\n\0", "hello world",
                                       "\xff\xd8\xff\xe0"};
    erd_image *img = NULL;
    erd_error err;
    size_t i;
    for (i = 0; i < sizeof junk / sizeof junk[0]; i++) {
        /* "II*" plus its NUL is a TIFF signature with no header behind it. */
        erd_status want = i == 2 && !ERD_HAVE_TIFF ? ERD_E_UNSUPPORTED : ERD_E_FORMAT;
        ck_assert_msg(read_counted(junk[i], strlen(junk[i]) + 1, 0, NULL) == want,
                      "junk %zu: wrong status", i);
    }
    ck_assert_status(read_mem("", 0, 0, &img, &err), ERD_E_FORMAT);
    ck_assert_status(read_mem(NULL, 5, 0, &img, &err), ERD_E_INVALID_ARG);
    ck_assert_status(read_mem("P5", 2, 0, NULL, &err), ERD_E_INVALID_ARG);
    /* PBM is recognised but not read. */
    ck_assert_status(read_counted("P4\n8 1\n\xff", 8, 0, NULL), ERD_E_UNSUPPORTED);
    ck_assert_status(read_counted("P1\n1 1\n1\n", 9, 0, NULL), ERD_E_UNSUPPORTED);
    ck_assert_status(erd_image_read_file(tmp_path("does-not-exist.png"), NULL, &img, &err),
                     ERD_E_IO);
    ck_assert_ptr_null(img);
}
END_TEST

START_TEST(absurd_dimensions_are_refused_before_allocating)
{
    uint8_t hdr[160];
    size_t n;
    tu_alloc_counter c;
    erd_allocator a;
    erd_read_options o;
    erd_image *img = NULL;
    erd_error err;

    tu_alloc_counter_init(&c);
    a = tu_allocator(&c);
    erd_read_options_init(&o);
    o.alloc = &a;
#if ERD_HAVE_PNG
    n = png_header_only(hdr, 100000, 100000, 8, 0);
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_LIMIT);
    ck_assert_msg(strstr(err.message, "100000x100000") != NULL, "%s", err.message);
    n = png_header_only(hdr, 65535, 65535, 16, 0); /* within ERD_MAX_DIMENSION, > 2^28 px */
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_LIMIT);
    n = png_header_only(hdr, 0, 5, 8, 0);
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_FORMAT);
    n = png_header_only(hdr, 5, 5, 8, 7); /* colour type 7 does not exist */
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_FORMAT);
    n = png_header_only(hdr, 5, 5, 8, 0); /* valid header, no image data */
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_FORMAT);
    {
        /* found by fuzz_image: a 2 x 2 palette image whose next chunk, sPLT,
         * declares 1,929,401,606 bytes in a 41-byte file; libpng sized its
         * buffer from that (the largest-allocation check below) */
        static const uint8_t splt[41] = {
            0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
            0x44, 0x52, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x03, 0x00, 0x00,
            0x00, 0x45, 0x68, 0xfd, 0x16, 0x73, 0x00, 0x55, 0x06, 0x73, 0x50, 0x4c, 0x54};
        ck_assert_status(erd_image_read_memory(splt, sizeof splt, &o, &img, &err),
                         ERD_E_FORMAT);
    }
#endif
#if ERD_HAVE_TIFF
    n = tiff_header_only(hdr, 100000, 100000);
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_LIMIT);
    n = tiff_header_only(hdr, 60000, 60000);
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_LIMIT);
    n = tiff_header_only(hdr, 0, 7);
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_FORMAT);
    n = tiff_header_only(hdr, 4, 4); /* strip beyond the end of the file */
    ck_assert_status(erd_image_read_memory(hdr, n, &o, &img, &err), ERD_E_FORMAT);
#endif
    ck_assert_status(erd_image_read_memory("P5 100000 100000 255\n", 21, &o, &img, &err),
                     ERD_E_LIMIT);
    ck_assert_status(erd_image_read_memory("P2 99999999999999999999 1 255\n", 30, &o, &img, &err),
                     ERD_E_LIMIT);
    ck_assert_status(erd_image_read_memory("P5 0 10 255\n", 12, &o, &img, &err), ERD_E_FORMAT);
    ck_assert_status(erd_image_read_memory("P5 10 0 255\n", 12, &o, &img, &err), ERD_E_FORMAT);
    /* A caller-chosen limit. */
    o.max_pixels = 99;
    ck_assert_status(erd_image_read_memory("P5 10 10 255\n", 13, &o, &img, &err), ERD_E_LIMIT);
    ck_assert_ptr_null(img);
    ck_assert_int_eq(c.live, 0);
    ck_assert_msg(c.largest < (1u << 20), "largest allocation %zu bytes", c.largest);
    (void)hdr;
    (void)n;
}
END_TEST

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Issue 15: a 69-byte PNG whose header claims 16000 x 16000 at 16 bits took
 * 2.7 s and 504 MB before it was refused. Its 12 bytes of IDAT cannot hold
 * 512 MB of samples (deflate expands at most 1032 times): refused from the
 * header, in well under 10 ms, with under 1 MiB allocated. The same for a
 * TIFF strip and a PGM raster; a memory limit of the caller's is met
 * before allocating too. */
START_TEST(header_claims_beyond_the_data_are_refused_before_allocating)
{
    uint8_t f[160];
    size_t n = 0;
    tu_alloc_counter c;
    erd_allocator a;
    erd_read_options o;
    erd_image *img = NULL;
    erd_error err;
    double t0, ms;
    int i;
    tu_alloc_counter_init(&c);
    a = tu_allocator(&c);
    erd_read_options_init(&o);
    o.alloc = &a;
#if ERD_HAVE_PNG
    n = png_header_only(f, 16000, 16000, 16, 0);
    put_be32(f + n, 12);
    memcpy(f + n + 4, "IDAT", 4);
    memcpy(f + n + 8, "\x78\x9c\xed\xc1\x01\x0d\x00\x00\x00\xc2\xa0\xf7", 12);
    put_be32(f + n + 20, tu_crc32(f + n + 4, 16));
    n += 24;
    put_be32(f + n, 0);
    memcpy(f + n + 4, "IEND", 4);
    put_be32(f + n + 8, tu_crc32(f + n + 4, 4));
    n += 12;
    ck_assert_uint_eq(n, 69);
    t0 = now_seconds();
    for (i = 0; i < 10; i++)
        ck_assert_status(erd_image_read_memory(f, n, &o, &img, &err), ERD_E_FORMAT);
    ms = (now_seconds() - t0) * 100.0; /* per call */
    ck_assert_msg(strstr(err.message, "truncated") != NULL, "%s", err.message);
    ck_assert_msg(ms < 10.0, "%.3f ms", ms);
    ck_assert_msg(c.peak_bytes < (1u << 20), "%zu bytes allocated", c.peak_bytes);
    printf("16000x16000 16-bit PNG claim in 69 bytes: refused in %.3f ms, peak %zu bytes\n", ms,
           c.peak_bytes);
    {
        FILE *fp = fopen(tmp_path("claim.png"), "wb");
        ck_assert_ptr_nonnull(fp);
        ck_assert_uint_eq(fwrite(f, 1, n, fp), n);
        ck_assert_int_eq(fclose(fp), 0);
        ck_assert_status(erd_image_read_file(tmp_path("claim.png"), &o, &img, &err), ERD_E_FORMAT);
        remove(tmp_path("claim.png"));
    }
    /* A real size within the pixel limit but above the caller's memory limit. */
    n = png_header_only(f, 3000, 3000, 8, 0);
    o.max_bytes = 1000000;
    ck_assert_status(erd_image_read_memory(f, n, &o, &img, &err), ERD_E_LIMIT);
    ck_assert_msg(strstr(err.message, "max_bytes") != NULL, "%s", err.message);
    o.max_bytes = ERD_READ_DEFAULT_MAX_BYTES;
#endif
#if ERD_HAVE_TIFF
    n = tiff_header_only(f, 16000, 16000);
    ck_assert_status(erd_image_read_memory(f, n, &o, &img, &err), ERD_E_FORMAT);
#endif
    ck_assert_status(erd_image_read_memory("P5 16000 16000 65535\n\1\2", 23, &o, &img, &err),
                     ERD_E_FORMAT);
    ck_assert_status(erd_image_read_memory("P2 16000 16000 255\n1 2 3", 24, &o, &img, &err),
                     ERD_E_FORMAT);
    o.max_bytes = 100;
    ck_assert_status(erd_image_read_memory("P5 10 10 255\n", 13, &o, &img, &err), ERD_E_LIMIT);
    o.max_bytes = 0;
    ck_assert_status(erd_image_read_memory("P5 1 1 255\n\1", 12, &o, &img, &err),
                     ERD_E_INVALID_ARG);
    ck_assert_ptr_null(img);
    ck_assert_int_eq(c.live, 0);
    ck_assert_msg(c.peak_bytes < (1u << 20), "%zu bytes allocated", c.peak_bytes);
    (void)n;
}
END_TEST

START_TEST(bad_options_are_refused)
{
    erd_read_options o;
    tu_alloc_counter c;
    erd_allocator half;
    erd_image *img = NULL;
    tu_alloc_counter_init(&c);
    half = tu_allocator(&c); /* alloc only: incomplete */
    half.realloc = NULL;
    half.free = NULL;
    erd_read_options_init(&o);
    o.size = 4;
    ck_assert_status(erd_image_read_memory("P2 1 1 1 1", 10, &o, &img, NULL), ERD_E_INVALID_ARG);
    erd_read_options_init(&o);
    o.flags = 0x80;
    ck_assert_status(erd_image_read_memory("P2 1 1 1 1", 10, &o, &img, NULL), ERD_E_INVALID_ARG);
    erd_read_options_init(&o);
    o.max_pixels = 0;
    ck_assert_status(erd_image_read_memory("P2 1 1 1 1", 10, &o, &img, NULL), ERD_E_INVALID_ARG);
    erd_read_options_init(&o);
    o.alloc = &half;
    ck_assert_status(erd_image_read_memory("P2 1 1 1 1", 10, &o, &img, NULL), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(img);
    erd_read_options_init(NULL);
}
END_TEST

/* Fail each allocation in turn: NOMEM (or success once past the last),
 * never a leak, also through libpng's longjmp. */
START_TEST(allocation_failures_leak_nothing)
{
    size_t f;
    for (f = 0; f < NFORMATS; f++) {
        erd_image *img = random_image(50, 40, 12, 3), *back = NULL;
        erd_buffer file;
        long k;
        int reached_ok = 0, read_untouched = 0, write_untouched = 0;
        encode(img, all_formats[f], &file);
        /* Until call k is past the last call of both the read and the write
         * (a recovered failure does not end it). */
        for (k = 0; k < 2000 && !(read_untouched && write_untouched); k++) {
            tu_alloc_counter c;
            erd_allocator a;
            erd_read_options o;
            erd_buffer out;
            erd_status st;
            tu_alloc_counter_init(&c);
            c.fail_at = k; /* only call k fails */
            a = tu_allocator(&c);
            erd_read_options_init(&o);
            o.alloc = &a;
            st = erd_image_read_memory(file.data, file.size, &o, &back, NULL);
            ck_assert_msg(st == ERD_OK || st == ERD_E_NOMEM, "%s read, failing allocation %ld: %s",
                          ext_of[all_formats[f]], k, erd_status_name(st));
            if (st == ERD_OK) {
                reached_ok = 1;
                erd_image_destroy(back);
            }
            ck_assert_msg(c.live == 0, "%s read: %ld blocks leaked", ext_of[all_formats[f]], c.live);
            read_untouched = c.calls <= k;
            /* Writers: an image and a buffer on the failing allocator. */
            c.fail_at = -1;
            back = NULL;
            ck_assert_status(erd_image_create(50, 40, 1, 12, &a, &back), ERD_OK);
            memcpy(erd_image_data(back), erd_image_cdata(img), 50 * 40 * 2);
            ck_assert_status(erd_buffer_init(&out, &a), ERD_OK);
            c.calls = 0;
            c.fail_at = k;
            st = erd_image_write_buffer(back, all_formats[f], &out, NULL);
            write_untouched = c.calls <= k;
            ck_assert_msg(st == ERD_OK || st == ERD_E_NOMEM, "%s write, failing allocation %ld: %s",
                          ext_of[all_formats[f]], k, erd_status_name(st));
            if (st != ERD_OK)
                ck_assert_uint_eq(out.size, 0);
            erd_buffer_free(&out);
            erd_image_destroy(back);
            back = NULL;
            ck_assert_msg(c.live == 0, "%s write: %ld blocks leaked", ext_of[all_formats[f]], c.live);
        }
        ck_assert_msg(reached_ok && read_untouched && write_untouched,
                      "%s: still failing after %ld allocations", ext_of[all_formats[f]], k);
        erd_buffer_free(&file);
        erd_image_destroy(img);
    }
}
END_TEST

#if !ERD_HAVE_PNG || !ERD_HAVE_TIFF
START_TEST(missing_libraries_are_reported)
{
    erd_image *img = random_image(3, 3, 8, 1), *out = NULL;
    erd_buffer b;
    erd_error err;
    uint8_t hdr[160];
    size_t n = png_header_only(hdr, 3, 3, 8, 0);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
#if !ERD_HAVE_PNG
    ck_assert_status(erd_image_read_memory(hdr, n, NULL, &out, &err), ERD_E_UNSUPPORTED);
    ck_assert_msg(strstr(err.message, "PNG") != NULL, "%s", err.message);
    ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_PNG, &b, &err), ERD_E_UNSUPPORTED);
#endif
#if !ERD_HAVE_TIFF
    ck_assert_status(erd_image_read_memory("II*\0\10\0\0\0", 8, NULL, &out, &err),
                     ERD_E_UNSUPPORTED);
    ck_assert_msg(strstr(err.message, "TIFF") != NULL, "%s", err.message);
    ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_TIFF, &b, &err), ERD_E_UNSUPPORTED);
#endif
    ck_assert_uint_eq(b.size, 0);
    printf("PNG %s, TIFF %s in this build\n", ERD_HAVE_PNG ? "on" : "off",
           ERD_HAVE_TIFF ? "on" : "off");
    (void)n;
    (void)err;
    (void)out;
    (void)hdr;
    erd_buffer_free(&b);
    erd_image_destroy(img);
}
END_TEST
#endif

/* ------------------------------------------------------------ PGM edges */

START_TEST(pgm_maxval_gives_the_depth)
{
    static const struct { uint32_t maxval, bits; } cases[] = {
        {1, 1}, {2, 2}, {3, 2}, {4, 3}, {7, 3}, {255, 8}, {256, 9}, {1000, 10},
        {4095, 12}, {4096, 13}, {65535, 16}};
    size_t i;
    char text[128];
    uint8_t bin[64];
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        erd_image *img = NULL;
        uint32_t m = cases[i].maxval;
        int n = snprintf(text, sizeof text, "P2\n2 1\n%u\n0 %u\n", m, m);
        size_t hn;
        ck_assert_status(read_counted(text, (size_t)n, 0, &img), ERD_OK);
        ck_assert_msg(erd_image_bits(img) == cases[i].bits, "maxval %u: %u bits", m,
                      erd_image_bits(img));
        ck_assert_uint_eq(erd_image_cdata(img)[1], m); /* kept, not rescaled */
        erd_image_destroy(img);
        /* P5: one byte per sample up to 255, two big-endian bytes above. */
        hn = (size_t)snprintf((char *)bin, sizeof bin, "P5\n2 1\n%u\n", m);
        if (m < 256) {
            bin[hn] = 0, bin[hn + 1] = (uint8_t)m;
            hn += 2;
        } else {
            bin[hn] = 0, bin[hn + 1] = 0, bin[hn + 2] = (uint8_t)(m >> 8), bin[hn + 3] = (uint8_t)m;
            hn += 4;
        }
        ck_assert_status(read_counted(bin, hn, 0, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_bits(img), cases[i].bits);
        ck_assert_uint_eq(erd_image_cdata(img)[1], m);
        erd_image_destroy(img);
    }
}
END_TEST

START_TEST(pgm_malformed_headers_and_samples)
{
    erd_image *img = NULL;
    ck_assert_status(read_counted("P5\n1 1\n0\n\0", 10, 0, NULL), ERD_E_FORMAT);     /* maxval 0 */
    ck_assert_status(read_counted("P5\n1 1\n65536\n\0\0", 15, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P2\n2 1\n10\n3 11\n", 15, 0, NULL), ERD_E_FORMAT); /* > maxval */
    ck_assert_status(read_counted("P5\n1 1\n10\n\13", 11, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P5\n1 1\n300\n\1\55", 13, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P2\n2 1\n10\n3 -1\n", 15, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P2\n2 1\n10\n3 4x\n", 15, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P5\n1 1\n255", 10, 0, NULL), ERD_E_FORMAT); /* no separator */
    ck_assert_status(read_counted("P5 1 1 255\n", 11, 0, NULL), ERD_E_FORMAT); /* no raster */
    ck_assert_status(read_counted("P51 1 255\n\0", 11, 0, NULL), ERD_E_FORMAT);
    ck_assert_status(read_counted("P5\n1x 1 255\n\0", 13, 0, NULL), ERD_E_FORMAT);
    /* Big-endian 16-bit samples, comments, trailing data (next image). */
    ck_assert_status(read_counted("P5 #c\n2 #d\n1\n65535\n\x12\x34\xff\xfeP5 more", 28, 0, &img),
                     ERD_OK);
    ck_assert_uint_eq(erd_image_cdata(img)[0], 0x1234);
    ck_assert_uint_eq(erd_image_cdata(img)[1], 0xfffe);
    ck_assert_uint_eq(erd_image_bits(img), 16);
    erd_image_destroy(img);
}
END_TEST

/* -------------------------------------------------------------- metrics */

static erd_image *from_values(uint32_t w, uint32_t h, uint32_t bits, const uint16_t *v)
{
    erd_image *img = NULL;
    ck_assert_status(erd_image_create(w, h, 1, bits, NULL, &img), ERD_OK);
    memcpy(erd_image_data(img), v, (size_t)w * h * sizeof *v);
    return img;
}

static erd_image_metrics compare(const erd_image *a, const erd_image *b)
{
    erd_image_metrics m;
    erd_error err;
    erd_status st;
    erd_image_metrics_init(&m);
    st = erd_image_compare(a, b, &m, &err);
    ck_assert_msg(st == ERD_OK, "compare: %s", err.message);
    return m;
}

START_TEST(psnr_on_hand_computed_cases)
{
    static const uint16_t a8[] = {0, 1, 2, 3}, b8[] = {0, 1, 2, 13};
    static const uint16_t a12[] = {0, 0}, b12[] = {4095, 0};
    static const uint16_t a16[] = {100}, b16[] = {101};
    static const uint16_t a1[] = {0, 1, 0, 1}, b1[] = {1, 1, 0, 1};
    erd_image *x = from_values(2, 2, 8, a8), *y = from_values(2, 2, 8, b8);
    erd_image_metrics m = compare(x, x);
    ck_assert_uint_eq(m.squared_error, 0);
    ck_assert_uint_eq(m.max_abs_error, 0);
    ck_assert(isinf(m.psnr) && m.psnr > 0);
    ck_assert_double_eq(m.mse, 0.0);
    m = compare(x, y); /* se 100, mse 25, psnr 10 log10(255^2/25) */
    ck_assert_uint_eq(m.squared_error, 100);
    ck_assert_uint_eq(m.samples, 4);
    ck_assert_double_eq(m.mse, 25.0);
    ck_assert_double_eq_tol(m.psnr, 34.151403521958726, 1e-9);
    ck_assert_uint_eq(m.max_abs_error, 10);
    m = compare(y, x); /* symmetric */
    ck_assert_uint_eq(m.squared_error, 100);
    erd_image_destroy(x);
    erd_image_destroy(y);

    x = from_values(2, 1, 12, a12); /* peak 4095: mse 4095^2/2 -> 10 log10 2 */
    y = from_values(2, 1, 12, b12);
    m = compare(x, y);
    ck_assert_uint_eq(m.squared_error, 4095u * 4095u);
    ck_assert_uint_eq(m.max_abs_error, 4095);
    ck_assert_double_eq_tol(m.psnr, 3.010299956639812, 1e-9);
    erd_image_destroy(x);
    erd_image_destroy(y);

    x = from_values(1, 1, 16, a16); /* 20 log10 65535 */
    y = from_values(1, 1, 16, b16);
    ck_assert_double_eq_tol(compare(x, y).psnr, 96.32946607, 1e-6);
    erd_image_destroy(x);
    erd_image_destroy(y);

    x = from_values(4, 1, 1, a1); /* peak 1, mse 1/4 */
    y = from_values(4, 1, 1, b1);
    ck_assert_double_eq_tol(compare(x, y).psnr, 6.020599913279624, 1e-9);
    erd_image_destroy(x);
    erd_image_destroy(y);
}
END_TEST

START_TEST(compare_refuses_mismatched_images)
{
    erd_image *a = random_image(4, 3, 8, 1), *b = NULL;
    erd_image_metrics m;
    erd_error err;
    erd_image_metrics_init(&m);
    ck_assert_status(erd_image_create(3, 4, 1, 8, NULL, &b), ERD_OK);
    ck_assert_status(erd_image_compare(a, b, &m, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "4x3") && strstr(err.message, "3x4"), "%s", err.message);
    erd_image_destroy(b);
    ck_assert_status(erd_image_create(4, 3, 1, 12, NULL, &b), ERD_OK);
    ck_assert_status(erd_image_compare(a, b, &m, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "bit depths") != NULL, "%s", err.message);
    erd_image_destroy(b);
    ck_assert_status(erd_image_create(4, 3, 3, 8, NULL, &b), ERD_OK);
    ck_assert_status(erd_image_compare(a, b, &m, &err), ERD_E_INVALID_ARG);
    ck_assert_msg(strstr(err.message, "channel") != NULL, "%s", err.message);
    ck_assert_status(erd_image_compare(a, NULL, &m, &err), ERD_E_INVALID_ARG);
    ck_assert_status(erd_image_compare(a, a, NULL, &err), ERD_E_INVALID_ARG);
    m.size = 0;
    ck_assert_status(erd_image_compare(a, a, &m, &err), ERD_E_INVALID_ARG);
    erd_image_destroy(b);
    erd_image_destroy(a);
}
END_TEST

/* ----------------------------------------------------------------- main */

static void remove_tmpdir(void)
{
    DIR *d = opendir(tmpdir);
    struct dirent *e;
    if (d != NULL) {
        while ((e = readdir(d)) != NULL)
            if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
                remove(tmp_path(e->d_name));
        closedir(d);
    }
    rmdir(tmpdir);
}

int main(void)
{
    Suite *s = suite_create("image");
    TCase *io = tcase_create("io"), *bad = tcase_create("malformed"), *met = tcase_create("metrics");
    const char *t = getenv("TMPDIR");
    int rc;
    snprintf(tmpdir, sizeof tmpdir, "%s/erd-test-image-XXXXXX", t && *t ? t : "/tmp");
    if (mkdtemp(tmpdir) == NULL) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    tcase_add_test(io, round_trip_in_memory);
    tcase_add_test(io, round_trip_through_files);
    tcase_add_test(io, writers_append_to_the_buffer);
    tcase_add_test(io, writers_refuse_bad_images_and_keep_the_buffer);
    tcase_add_test(io, format_names_and_detection);
    tcase_add_test(io, file_writers_never_leave_partial_files);
    tcase_add_test(io, committed_sample_matches_the_shared_camera);
#if ERD_HAVE_PNG
    tcase_add_test(io, png_colour_is_refused_or_converted);
    tcase_add_test(io, png_palettes);
    tcase_add_test(io, png_low_depths_interlace_and_sbit);
    tcase_add_test(io, png_writer_uses_the_smallest_depth_and_sbit);
    tcase_add_test(io, png_writer_scales_to_the_full_range);
#endif
#if ERD_HAVE_TIFF
    tcase_add_test(io, tiff_depths_strips_tiles_and_byte_orders);
    tcase_add_test(io, tiff_photometric_and_colour);
    tcase_add_test(io, tiff_writer_records_the_depth);
#endif
#if !ERD_HAVE_PNG || !ERD_HAVE_TIFF
    tcase_add_test(io, missing_libraries_are_reported);
#endif
    tcase_add_test(io, pgm_maxval_gives_the_depth);
    tcase_add_test(bad, truncated_files_are_refused);
    tcase_add_test(bad, truncated_plain_pgm_is_refused);
    tcase_add_test(bad, corrupted_files_are_handled);
    tcase_add_test(bad, libraries_print_nothing_on_bad_input);
    tcase_add_test(bad, wrong_magic_is_a_format_error);
    tcase_add_test(bad, absurd_dimensions_are_refused_before_allocating);
    tcase_add_test(bad, header_claims_beyond_the_data_are_refused_before_allocating);
    tcase_add_test(bad, bad_options_are_refused);
    tcase_add_test(bad, allocation_failures_leak_nothing);
    tcase_add_test(bad, pgm_malformed_headers_and_samples);
    tcase_add_test(met, psnr_on_hand_computed_cases);
    tcase_add_test(met, compare_refuses_mismatched_images);
    suite_add_tcase(s, io);
    suite_add_tcase(s, bad);
    suite_add_tcase(s, met);
    {
        TCase *images = tu_images_case(s);
        tu_add_image_test(images, shared_images_have_their_known_size_and_depth);
        tu_add_image_test(images, cthead12_keeps_its_true_values);
        tu_add_image_test(images, bt709_luma_reproduces_the_shared_grey_images);
    }
    rc = tu_run_suite(s);
    remove_tmpdir();
    return rc;
}
