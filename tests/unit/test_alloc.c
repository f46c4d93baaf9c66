/* Allocators honoured everywhere: every allocation of a public call goes
 * through the allocator it was given (the options', the handle's or the
 * buffer's), and failing each of them in turn gives ERD_E_NOMEM (or a
 * success that did without), leaves the outputs untouched and leaks
 * nothing.
 *
 * The first property is checked directly: this executable is linked with
 * --wrap for malloc, calloc and realloc, so every call the library's
 * objects make to the C library's allocator lands in the counters below
 * while a test has them armed. */
#include <stdlib.h>
#include <string.h>

#include "erd_config.h"
#include "testutil.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t n);

/* Counts of direct C-library allocations while armed (one thread: Check
 * runs each test in its own process). */
static int armed;
static long stray;

void *__wrap_malloc(size_t n)
{
    stray += armed;
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t size)
{
    stray += armed;
    return __real_calloc(n, size);
}

void *__wrap_realloc(void *p, size_t n)
{
    stray += armed;
    return __real_realloc(p, n);
}

/* The counting allocator of testutil, itself built on malloc: its own calls
 * to malloc are the allocator the library was given, not strays. */
static erd_allocator inner;

static void *guard_alloc(void *ud, size_t n)
{
    int was = armed;
    void *p;
    armed = 0;
    p = inner.alloc(ud, n);
    armed = was;
    return p;
}

static void *guard_realloc(void *ud, void *q, size_t n)
{
    int was = armed;
    void *p;
    armed = 0;
    p = inner.realloc(ud, q, n);
    armed = was;
    return p;
}

static void guard_free(void *ud, void *q)
{
    inner.free(ud, q);
}

/* tu_allocator(c), with its own use of malloc not counted. */
static erd_allocator counted(tu_alloc_counter *c)
{
    erd_allocator a;
    inner = tu_allocator(c);
    a = inner;
    a.alloc = guard_alloc;
    a.realloc = guard_realloc;
    a.free = guard_free;
    return a;
}

static void arm(void)
{
    stray = 0;
    armed = 1;
}

static long disarm(void)
{
    armed = 0;
    return stray;
}

/* Piecewise smooth test image with an edge, so that every stage runs. */
static erd_image *scene(uint32_t w, uint32_t h)
{
    erd_image *img = NULL;
    uint16_t *d;
    uint32_t x, y;
    ck_assert_status(erd_image_create(w, h, 1, 8, NULL, &img), ERD_OK);
    d = erd_image_data(img);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            int in = (x - w / 2.0) * (x - w / 2.0) + (y - h / 2.0) * (y - h / 2.0) < h * h / 9.0;
            d[(size_t)y * w + x] = (uint16_t)(in ? 200 - y : 40 + (x * 3) % 50);
        }
    return img;
}

/* erd_generate with the options' allocator failing at each call in turn. */
static void generate_under_failures(int codec)
{
    erd_image *img = scene(40, 30);
    erd_generate_options o;
    tu_alloc_counter c;
    erd_allocator a = counted(&c);
    long k, failed = 0, calls;
    int done = 0;
    if (codec)
        erd_generate_options_init_codec(&o);
    else
        erd_generate_options_init(&o);
    o.points = 60;
    o.alloc = &a;
    tu_alloc_counter_init(&c);
    {
        erd_mesh *m = NULL;
        erd_status st;
        arm();
        st = erd_generate(img, &o, &m, NULL);
        ck_assert_msg(disarm() == 0, "erd_generate called malloc directly %ld times", stray);
        ck_assert_status(st, ERD_OK);
        ck_assert_int_gt(c.live, 0); /* the mesh lives in the caller's allocator */
        erd_mesh_destroy(m);
        ck_assert_int_eq(c.live, 0);
        calls = c.calls;
    }
    for (k = 0; !done; k++) {
        erd_mesh *m = NULL;
        erd_error err;
        erd_status st;
        tu_alloc_counter_init(&c);
        c.fail_at = k;
        err.message[0] = '\0';
        st = erd_generate(img, &o, &m, &err);
        if (st == ERD_OK) {
            ck_assert_ptr_nonnull(m);
            erd_mesh_destroy(m);
            done = c.calls <= k; /* call k was never made: every call has failed once */
        } else {
            ck_assert_msg(st == ERD_E_NOMEM, "allocation %ld failed: %s: %s", k,
                          erd_status_name(st), err.message);
            ck_assert_ptr_null(m);
            failed++;
        }
        ck_assert_msg(c.live == 0, "allocation %ld failed: %ld blocks leaked", k, c.live);
        ck_assert_msg(k < 4 * calls + 100, "no end to the allocations");
    }
    ck_assert_int_gt(failed, calls / 2);
    erd_image_destroy(img);
}

START_TEST(generate_uses_the_options_allocator)
{
    generate_under_failures(0);
    generate_under_failures(1);
}
END_TEST

/* A mesh in allocator A encoded into a buffer of allocator B, and decoded
 * with allocator C: each failing in turn. */
START_TEST(encode_and_decode_use_their_allocators)
{
    erd_image *img = scene(40, 30);
    erd_generate_options o;
    tu_alloc_counter cm, cb, cd;
    erd_allocator am = counted(&cm), ab = counted(&cb), ad = counted(&cd);
    erd_mesh *mesh = NULL;
    erd_buffer file;
    long k;
    int done;
    tu_alloc_counter_init(&cm);
    tu_alloc_counter_init(&cb);
    tu_alloc_counter_init(&cd);
    erd_generate_options_init_codec(&o);
    o.points = 80;
    o.alloc = &am;
    ck_assert_status(erd_generate(img, &o, &mesh, NULL), ERD_OK);
    ck_assert_status(erd_buffer_init(&file, &ab), ERD_OK);
    {
        erd_status st;
        arm();
        st = erd_encode(mesh, NULL, &file, NULL);
        ck_assert_msg(disarm() == 0, "erd_encode called malloc directly %ld times", stray);
        ck_assert_status(st, ERD_OK);
    }
    for (k = 0, done = 0; !done; k++) {
        erd_buffer b;
        erd_status st;
        ck_assert_status(erd_buffer_init(&b, &ab), ERD_OK);
        cb.fail_at = cb.calls + k;
        st = erd_encode(mesh, NULL, &b, NULL);
        if (st == ERD_OK) {
            ck_assert_uint_eq(b.size, file.size);
            ck_assert(memcmp(b.data, file.data, b.size) == 0);
            done = cb.calls <= cb.fail_at;
        } else {
            ck_assert_status(st, ERD_E_NOMEM);
            ck_assert_uint_eq(b.size, 0);
        }
        erd_buffer_free(&b);
        ck_assert_int_eq(cb.live, 1); /* `file` only */
    }
    cb.fail_at = -1;
    {
        erd_mesh *back = NULL;
        erd_status st;
        arm();
        st = erd_decode(file.data, file.size, NULL, &ad, &back, NULL);
        ck_assert_msg(disarm() == 0, "erd_decode called malloc directly %ld times", stray);
        ck_assert_status(st, ERD_OK);
        erd_mesh_destroy(back);
        ck_assert_int_eq(cd.live, 0);
    }
    for (k = 0, done = 0; !done; k++) {
        erd_mesh *back = NULL;
        erd_status st;
        tu_alloc_counter_init(&cd);
        cd.fail_at = k;
        st = erd_decode(file.data, file.size, NULL, &ad, &back, NULL);
        if (st == ERD_OK) {
            ck_assert_uint_eq(erd_mesh_vertex_count(back), 80);
            erd_mesh_destroy(back);
            done = cd.calls <= k;
        } else {
            ck_assert_msg(st == ERD_E_NOMEM, "decode, allocation %ld: %s", k,
                          erd_status_name(st));
            ck_assert_ptr_null(back);
        }
        ck_assert_msg(cd.live == 0, "decode, allocation %ld failed: %ld blocks leaked", k,
                      cd.live);
    }
    erd_buffer_free(&file);
    erd_mesh_destroy(mesh);
    ck_assert_int_eq(cm.live, 0);
    erd_image_destroy(img);
}
END_TEST

/* Rendering, fitting and image files: the mesh's, the image's and the
 * reader's allocators. */
START_TEST(model_and_image_calls_use_their_allocators)
{
    erd_image *img = scene(40, 30), *out = NULL, *back = NULL;
    tu_alloc_counter c;
    erd_allocator a = counted(&c);
    erd_generate_options o;
    erd_read_options ro;
    erd_fit_options fo;
    erd_mesh *mesh = NULL;
    erd_buffer png;
    uint64_t se;
    tu_alloc_counter_init(&c);
    erd_generate_options_init(&o);
    o.points = 70;
    o.alloc = &a;
    ck_assert_status(erd_generate(img, &o, &mesh, NULL), ERD_OK);
    erd_fit_options_init(&fo);
    ck_assert_status(erd_buffer_init(&png, &a), ERD_OK);
    erd_read_options_init(&ro);
    ro.alloc = &a;
    {
        erd_status st[6];
        int i;
        for (i = 0; i < 6; i++)
            st[i] = ERD_OK;
        arm();
        st[0] = erd_mesh_fit(mesh, img, &fo);
        st[1] = erd_mesh_render(mesh, &out);
        st[2] = erd_mesh_squared_error(mesh, img, &se);
        st[3] = erd_image_write_buffer(out, ERD_FORMAT_PGM, &png, NULL);
#if ERD_HAVE_PNG
        png.size = 0;
        st[4] = erd_image_write_buffer(out, ERD_FORMAT_PNG, &png, NULL);
#endif
        st[5] = erd_image_read_memory(png.data, png.size, &ro, &back, NULL);
        ck_assert_msg(disarm() == 0, "model or image calls called malloc directly %ld times",
                      stray);
        for (i = 0; i < 6; i++)
            ck_assert_msg(st[i] == ERD_OK, "call %d: %s", i, erd_status_name(st[i]));
    }
    erd_image_destroy(back);
    erd_image_destroy(out);
    erd_buffer_free(&png);
    erd_mesh_destroy(mesh);
    ck_assert_int_eq(c.live, 0);
    erd_image_destroy(img);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("alloc");
    TCase *tc = tcase_create("alloc");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, generate_uses_the_options_allocator);
    tcase_add_test(tc, encode_and_decode_use_their_allocators);
    tcase_add_test(tc, model_and_image_calls_use_their_allocators);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
