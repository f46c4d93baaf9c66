/* Threads sharing const handles: calls that take a const mesh or
 * triangulation never write it, failing ones included, so two threads may
 * read, render, measure and encode one mesh at once and get what one thread
 * gets alone. (Before this was fixed, a failing const call wrote the
 * handle's last-error message: a data race.) */
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

typedef struct shared {
    const erd_mesh *mesh;
    const erd_image *image, *wrong_size;
    uint64_t se;              /* reference results of one thread */
    uint32_t render_crc, file_crc;
    size_t file_size;
    int failures;             /* per thread, written only by it */
} shared;

typedef struct job {
    const shared *s;
    int mismatches;
} job;

static void *worker(void *arg)
{
    job *j = arg;
    const shared *s = j->s;
    int it;
    for (it = 0; it < 200; it++) {
        erd_image *out = NULL;
        erd_buffer file;
        erd_error err;
        uint64_t se = 0;
        uint16_t bad[1] = {60000};
        int32_t x, y;
        /* failing const calls */
        j->mismatches += erd_mesh_vertex(s->mesh, 1u << 30, &x, &y) != ERD_E_INVALID_ARG;
        j->mismatches += erd_mesh_squared_error(s->mesh, s->wrong_size, &se) != ERD_E_INVALID_ARG;
        j->mismatches += erd_mesh_render_continuous(s->mesh, bad, &out) != ERD_E_INVALID_ARG;
        j->mismatches +=
            erd_cdt_locate(erd_mesh_cdt(s->mesh), -5, -5, ERD_NONE, NULL) == ERD_OK;
        /* succeeding const calls give the single-thread results */
        j->mismatches += erd_cdt_validate(erd_mesh_cdt(s->mesh), &err) != ERD_OK;
        j->mismatches += erd_mesh_squared_error(s->mesh, s->image, &se) != ERD_OK ||
                         se != s->se;
        if (erd_mesh_render(s->mesh, &out) == ERD_OK) {
            const uint16_t *d = erd_image_cdata(out);
            j->mismatches += tu_crc32(d, (size_t)erd_image_width(out) *
                                             erd_image_height(out) * sizeof *d) !=
                             s->render_crc;
            erd_image_destroy(out);
        } else {
            j->mismatches++;
        }
        erd_buffer_init(&file, NULL);
        j->mismatches += erd_encode(s->mesh, NULL, &file, NULL) != ERD_OK ||
                         file.size != s->file_size ||
                         tu_crc32(file.data, file.size) != s->file_crc;
        erd_buffer_free(&file);
    }
    return NULL;
}

START_TEST(two_threads_share_a_const_mesh)
{
    erd_image *img = NULL, *small = NULL, *out = NULL;
    erd_generate_options o;
    erd_mesh *mesh = NULL;
    erd_buffer file;
    shared s;
    job jobs[2];
    pthread_t th[2];
    uint16_t *d, one[1] = {0};
    uint32_t x, y;
    int i;
    ck_assert_status(erd_image_create(64, 48, 1, 8, NULL, &img), ERD_OK);
    ck_assert_status(erd_image_create(8, 8, 1, 8, NULL, &small), ERD_OK);
    d = erd_image_data(img);
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++)
            d[y * 64 + x] = (uint16_t)(x < 30 + y / 4 ? 30 + x : 200 - y);
    erd_generate_options_init(&o);
    o.points = 150;
    ck_assert_status(erd_generate(img, &o, &mesh, NULL), ERD_OK);
    /* a known message, which the const calls must leave alone */
    ck_assert_status(erd_mesh_set_wedge_values(mesh, one, 1), ERD_E_INVALID_ARG);
    {
        char before[256];
        snprintf(before, sizeof before, "%s", erd_mesh_last_error(mesh));
        ck_assert(strlen(before) > 0);
        memset(&s, 0, sizeof s);
        s.mesh = mesh;
        s.image = img;
        s.wrong_size = small;
        ck_assert_status(erd_mesh_squared_error(mesh, img, &s.se), ERD_OK);
        ck_assert_status(erd_mesh_render(mesh, &out), ERD_OK);
        s.render_crc = tu_crc32(erd_image_cdata(out), 64 * 48 * sizeof(uint16_t));
        erd_image_destroy(out);
        ck_assert_status(erd_buffer_init(&file, NULL), ERD_OK);
        ck_assert_status(erd_encode(mesh, NULL, &file, NULL), ERD_OK);
        s.file_size = file.size;
        s.file_crc = tu_crc32(file.data, file.size);
        erd_buffer_free(&file);
        for (i = 0; i < 2; i++) {
            jobs[i].s = &s;
            jobs[i].mismatches = 0;
            ck_assert_int_eq(pthread_create(&th[i], NULL, worker, &jobs[i]), 0);
        }
        for (i = 0; i < 2; i++)
            ck_assert_int_eq(pthread_join(th[i], NULL), 0);
        for (i = 0; i < 2; i++)
            ck_assert_msg(jobs[i].mismatches == 0, "thread %d: %d results differ", i,
                          jobs[i].mismatches);
        ck_assert_str_eq(erd_mesh_last_error(mesh), before);
        ck_assert_str_eq(erd_cdt_last_error(erd_mesh_cdt(mesh)), "");
    }
    erd_mesh_destroy(mesh);
    erd_image_destroy(small);
    erd_image_destroy(img);
}
END_TEST

/* The generator's `threads` option changes the speed, never the mesh: the
 * same .erd bytes for 1, 2, 3 and every core, with both presets (the codec's
 * makes its two point selections in parallel) and under rate control. */
static void generated_bytes(const erd_image *img, int codec, uint32_t threads, uint32_t n,
                            erd_buffer *b)
{
    erd_generate_options o;
    erd_mesh *m = NULL;
    erd_error err;
    if (codec)
        erd_generate_options_init_codec(&o);
    else
        erd_generate_options_init(&o);
    o.points = n;
    tu_set_option(&o, "threads", (double)threads);
    ck_assert_msg(erd_generate(img, &o, &m, &err) == ERD_OK, "%s", err.message);
    tu_encode(m, 0, b);
    erd_mesh_destroy(m);
}

START_TEST(thread_count_never_changes_the_mesh)
{
    static const uint32_t counts[] = {2, 3, 0};
    char path[2048];
    erd_image *img = NULL;
    erd_read_options ro;
    int codec;
    size_t k;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    ck_assert_ptr_nonnull(tu_source_file("tests/data/camera.png", path, sizeof path));
    ck_assert_status(erd_image_read_file(path, &ro, &img, NULL), ERD_OK);
    for (codec = 0; codec < 2; codec++) {
        erd_buffer one;
        generated_bytes(img, codec, 1, 1500, &one);
        for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
            erd_buffer more;
            generated_bytes(img, codec, counts[k], 1500, &more);
            ck_assert_msg(more.size == one.size && memcmp(more.data, one.data, one.size) == 0,
                          "%s preset: %u threads give %zu bytes, 1 thread %zu",
                          codec ? "codec" : "mesh", (unsigned)counts[k], more.size, one.size);
            erd_buffer_free(&more);
        }
        erd_buffer_free(&one);
    }
    {
        erd_rate_options r;
        erd_generate_options o;
        erd_buffer b[2];
        int i;
        for (i = 0; i < 2; i++) {
            erd_generate_options_init_codec(&o);
            tu_set_option(&o, "threads", i == 0 ? 1.0 : 2.0);
            erd_rate_options_init(&r);
            r.max_bytes = 3000;
            ck_assert_status(erd_buffer_init(&b[i], NULL), ERD_OK);
            ck_assert_status(erd_encode_image(img, &o, &r, &b[i], NULL, NULL, NULL), ERD_OK);
        }
        ck_assert_msg(b[0].size == b[1].size && memcmp(b[0].data, b[1].data, b[0].size) == 0,
                      "rate control: 2 threads give %zu bytes, 1 thread %zu", b[1].size,
                      b[0].size);
        erd_buffer_free(&b[0]);
        erd_buffer_free(&b[1]);
    }
    erd_image_destroy(img);
}
END_TEST

/* The fit's pixel loops split the faces over threads: the values and the
 * report must not depend on the count. 6000 points give about 12000
 * faces, enough for every count here to split them. */
START_TEST(thread_count_never_changes_the_fit)
{
    static const uint32_t counts[] = {2, 3, 0};
    static const erd_wedge_method methods[] = {ERD_WEDGES_FACE_LS, ERD_WEDGES_JOINT_LS};
    char path[2048];
    erd_image *img = NULL;
    erd_read_options ro;
    erd_generate_options go;
    erd_mesh *m = NULL;
    erd_error err;
    size_t k, mi;
    uint32_t nw;
    uint16_t *want;
    erd_read_options_init(&ro);
    ro.flags = ERD_READ_TO_GREY;
    ck_assert_ptr_nonnull(tu_source_file("tests/data/camera.png", path, sizeof path));
    ck_assert_status(erd_image_read_file(path, &ro, &img, NULL), ERD_OK);
    erd_generate_options_init(&go);
    go.points = 6000;
    ck_assert_msg(erd_generate(img, &go, &m, &err) == ERD_OK, "%s", err.message);
    ck_assert_uint_ge(erd_mesh_triangle_count(m), 3 * 2048); /* 3 threads split them */
    nw = erd_mesh_wedge_count(m);
    want = malloc(nw * sizeof *want);
    ck_assert_ptr_nonnull(want);
    for (mi = 0; mi < sizeof methods / sizeof methods[0]; mi++) {
        erd_fit_options fo;
        erd_fit_report r1, rk;
        erd_fit_options_init(&fo);
        ck_assert_uint_eq(fo.threads, 1);
        fo.method = methods[mi];
        fo.value_step = 3;
        erd_fit_report_init(&r1);
        ck_assert_status(erd_mesh_fit_report(m, img, &fo, &r1), ERD_OK);
        memcpy(want, erd_mesh_wedge_values(m), nw * sizeof *want);
        for (k = 0; k < sizeof counts / sizeof counts[0]; k++) {
            fo.threads = counts[k];
            erd_fit_report_init(&rk);
            ck_assert_status(erd_mesh_fit_report(m, img, &fo, &rk), ERD_OK);
            ck_assert_msg(memcmp(want, erd_mesh_wedge_values(m), nw * sizeof *want) == 0,
                          "method %d: %u threads change the values", (int)methods[mi],
                          (unsigned)counts[k]);
            ck_assert_msg(rk.se_final == r1.se_final && rk.se_rounded == r1.se_rounded &&
                              rk.se_unrounded == r1.se_unrounded && rk.refined == r1.refined,
                          "method %d: %u threads: se %llu, 1 thread %llu", (int)methods[mi],
                          (unsigned)counts[k], (unsigned long long)rk.se_final,
                          (unsigned long long)r1.se_final);
        }
    }
    free(want);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("threads");
    TCase *tc = tcase_create("threads");
    tcase_add_test(tc, two_threads_share_a_const_mesh);
    tcase_add_test(tc, thread_count_never_changes_the_mesh);
    tcase_add_test(tc, thread_count_never_changes_the_fit);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
