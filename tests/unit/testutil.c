#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "testutil.h"

uint32_t tu_crc32(const void *p, size_t n)
{
    const uint8_t *b = p;
    uint32_t c = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= b[i];
        for (k = 0; k < 8; k++)
            c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return ~c;
}

const char *tu_shared_images(void)
{
    struct stat sb;
    const char *dir = getenv("ERD_SHARED_IMAGES");
    if (dir == NULL || stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return NULL;
    return dir;
}

const char *tu_source_file(const char *rel, char *buf, size_t cap)
{
    const char *root = getenv("ERD_SOURCE_ROOT");
    if (root == NULL)
        return NULL;
    snprintf(buf, cap, "%s/%s", root, rel);
    return buf;
}

/* Cases tagged "images" in this process (one suite per executable). */
static unsigned image_cases;

TCase *tu_images_case(Suite *s)
{
    TCase *tc = tcase_create("images");
    tcase_set_tags(tc, "images");
    tcase_set_timeout(tc, 600);
    suite_add_tcase(s, tc);
    return tc;
}

void tu_add_image_test(TCase *tc, const TTest *t)
{
    image_cases++;
    tcase_add_test(tc, t);
}

int tu_run_suite(Suite *s)
{
    const char *only = getenv("ERD_TEST_IMAGES");
    SRunner *sr = srunner_create(s);
    int failed;
    if (only != NULL && strcmp(only, "1") == 0) {
        if (tu_shared_images() == NULL) {
            const char *dir = getenv("ERD_SHARED_IMAGES");
            printf("SKIP: %u case%s need%s the benchmark images, which are absent (%s)\n",
                   image_cases, image_cases == 1 ? "" : "s", image_cases == 1 ? "s" : "",
                   dir != NULL ? dir : "ERD_SHARED_IMAGES is not set");
            srunner_free(sr);
            return 77;
        }
        srunner_run_tagged(sr, NULL, NULL, "images", NULL, CK_NORMAL);
    } else {
        srunner_run_tagged(sr, NULL, NULL, NULL, "images", CK_NORMAL);
    }
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* ------------------------------------------------ counting allocator */

/* The header in front of every block: the requested size, padded so the
 * user pointer keeps the alignment malloc gives. */
typedef union tu_block_header {
    size_t size;
    long double ld;
    long long ll;
    void *p;
    void (*fp)(void);
} tu_block_header;

void tu_alloc_counter_init(tu_alloc_counter *c)
{
    memset(c, 0, sizeof *c);
    c->fail_at = -1;
}

void tu_alloc_fail_after(tu_alloc_counter *c, long n, int sticky)
{
    c->fail_at = c->calls + n;
    c->fail_sticky = sticky;
}

/* Count one alloc/realloc call of `n` bytes; 1 when it must fail. */
static int tu_call_fails(tu_alloc_counter *c, size_t n)
{
    long index = c->calls++;
    if (n > c->largest)
        c->largest = n;
    if (c->max_request != 0 && n > c->max_request)
        return 1;
    if (c->fail_at < 0)
        return 0;
    return c->fail_sticky ? index >= c->fail_at : index == c->fail_at;
}

static void tu_note_size(tu_alloc_counter *c, size_t old_size, size_t new_size)
{
    c->live_bytes = c->live_bytes - old_size + new_size;
    if (c->live_bytes > c->peak_bytes)
        c->peak_bytes = c->live_bytes;
}

static void *tu_alloc(void *ud, size_t n)
{
    tu_alloc_counter *c = ud;
    tu_block_header *h;
    if (tu_call_fails(c, n) || n > SIZE_MAX - sizeof *h)
        return NULL;
    h = malloc(sizeof *h + n);
    if (h == NULL)
        return NULL;
    h->size = n;
    c->live++;
    c->allocs++;
    tu_note_size(c, 0, n);
    return h + 1;
}

static void *tu_realloc(void *ud, void *ptr, size_t n)
{
    tu_alloc_counter *c = ud;
    tu_block_header *h = ptr != NULL ? (tu_block_header *)ptr - 1 : NULL, *q;
    size_t old = h != NULL ? h->size : 0;
    if (tu_call_fails(c, n) || n > SIZE_MAX - sizeof *q)
        return NULL;
    q = realloc(h, sizeof *q + n);
    if (q == NULL)
        return NULL;
    q->size = n;
    if (h == NULL) {
        c->live++;
        c->allocs++;
    }
    tu_note_size(c, old, n);
    return q + 1;
}

static void tu_free(void *ud, void *ptr)
{
    tu_alloc_counter *c = ud;
    tu_block_header *h;
    if (ptr == NULL)
        return;
    h = (tu_block_header *)ptr - 1;
    c->live--;
    c->frees++;
    c->live_bytes -= h->size;
    free(h);
}

erd_allocator tu_allocator(tu_alloc_counter *c)
{
    erd_allocator a;
    a.alloc = tu_alloc;
    a.realloc = tu_realloc;
    a.free = tu_free;
    a.ud = c;
    return a;
}

erd_status tu_mesh_create_with_values(uint32_t width, uint32_t height, uint32_t bits,
                                      uint32_t npoints, const int32_t *xy, uint32_t nsegments,
                                      const uint32_t *segments, const uint16_t *values,
                                      uint32_t nvalues, const erd_allocator *alloc,
                                      erd_mesh **out, erd_error *err)
{
    erd_mesh_desc d;
    erd_mesh_desc_init(&d);
    d.width = width;
    d.height = height;
    d.bits = bits;
    d.npoints = npoints;
    d.xy = xy;
    d.nsegments = nsegments;
    d.segments = segments;
    d.nvalues = nvalues;
    d.values = values;
    return erd_mesh_create(&d, alloc, out, err);
}

erd_status tu_mesh_create(uint32_t width, uint32_t height, uint32_t bits, uint32_t npoints,
                          const int32_t *xy, uint32_t nsegments, const uint32_t *segments,
                          const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    return tu_mesh_create_with_values(width, height, bits, npoints, xy, nsegments, segments,
                                      NULL, 0, alloc, out, err);
}

void tu_encode(const erd_mesh *m, uint32_t step, erd_buffer *b)
{
    erd_encode_options o;
    erd_error e;
    erd_status st;
    erd_encode_options_init(&o);
    o.value_step = step;
    ck_assert_status(erd_buffer_init(b, NULL), ERD_OK);
    st = erd_encode(m, &o, b, &e);
    ck_assert_msg(st == ERD_OK, "encode: %s: %s", erd_status_name(st), e.message);
}

void tu_set_option(erd_generate_options *o, const char *name, double v)
{
    erd_error err;
    err.message[0] = '\0';
    ck_assert_msg(erd_generate_options_set_number(o, name, v, &err) == ERD_OK, "%s = %g: %s",
                  name, v, err.message);
}
