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

int main(void)
{
    Suite *s = suite_create("threads");
    TCase *tc = tcase_create("threads");
    tcase_add_test(tc, two_threads_share_a_const_mesh);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
