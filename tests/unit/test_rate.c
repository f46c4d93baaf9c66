/* Rate control (erd_encode_image): size targets land in the window below
 * the target and never above it, PSNR targets are met, the report tells
 * the truth about the file, and impossible or contradictory targets are
 * refused. The issue's 12 cases (lena, peppers, bull at 2..16 kB) run in
 * the images suite. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "util/util.h"

static erd_image *sample(void)
{
    char path[4096];
    erd_image *img = NULL;
    ck_assert_ptr_nonnull(tu_source_file("tests/data/camera.png", path, sizeof path));
    ck_assert_status(erd_image_read_file(path, NULL, &img, NULL), ERD_OK);
    return img;
}

/* The file decodes to an image of the reported PSNR and point count. */
static void check_file(const erd_image *img, const erd_buffer *file, const erd_rate_report *r)
{
    erd_mesh *m = NULL;
    erd_image *out = NULL;
    erd_image_metrics met;
    ck_assert_uint_eq(file->size, r->bytes);
    ck_assert_status(erd_decode(file->data, file->size, NULL, NULL, &m, NULL), ERD_OK);
    ck_assert_uint_eq(erd_mesh_vertex_count(m), r->points);
    ck_assert_status(erd_mesh_render(m, &out), ERD_OK);
    erd_image_metrics_init(&met);
    ck_assert_status(erd_image_compare(img, out, &met, NULL), ERD_OK);
    ck_assert_msg(fabs(met.psnr - r->psnr) < 1e-9, "decoded %.4f dB, reported %.4f", met.psnr,
                  r->psnr);
    erd_image_destroy(out);
    erd_mesh_destroy(m);
}

static void size_case(const erd_image *img, uint64_t target, const char *what)
{
    erd_rate_options o;
    erd_rate_report r;
    erd_buffer b;
    erd_error err;
    erd_status st;
    erd_rate_options_init(&o);
    erd_rate_report_init(&r);
    o.max_bytes = target;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    st = erd_encode_image(img, NULL, &o, &b, NULL, &r, &err);
    ck_assert_msg(st == ERD_OK, "%s %llu: %s", what, (unsigned long long)target, err.message);
    ck_assert_msg(b.size <= target && (double)b.size >= 0.97 * (double)target,
                  "%s: %zu bytes for a target of %llu (%u trials)", what, b.size,
                  (unsigned long long)target, r.trials);
    ck_assert_int_eq(r.target_met, 1);
    ck_assert_uint_le(r.trials, 8);
    printf("%s %llu B: %zu B (%.2f %%), %u points, step %u, %.2f dB, %u trials\n", what,
           (unsigned long long)target, b.size, 100.0 * (double)b.size / (double)target, r.points,
           r.value_step, r.psnr, r.trials);
    check_file(img, &b, &r);
    { /* the reported options make the same file */
        erd_mesh *m = NULL;
        erd_buffer again;
        ck_assert_status(erd_generate(img, &r.options, &m, NULL), ERD_OK);
        tu_encode(m, 0, &again);
        ck_assert_uint_eq(again.size, b.size);
        ck_assert_int_eq(memcmp(again.data, b.data, b.size), 0);
        erd_buffer_free(&again);
        erd_mesh_destroy(m);
    }
    erd_buffer_free(&b);
}

START_TEST(size_targets_land_in_the_window_and_never_above)
{
    erd_image *img = sample();
    size_case(img, 1500, "camera");
    size_case(img, 3000, "camera");
    size_case(img, 6000, "camera");
    erd_image_destroy(img);
}
END_TEST

START_TEST(psnr_targets_are_met_with_few_bytes)
{
    erd_image *img = sample();
    erd_rate_options o;
    erd_rate_report r;
    erd_generate_options go;
    erd_buffer b, plain;
    erd_mesh *m = NULL;
    erd_error err;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erd_rate_options_init(&o);
    erd_rate_report_init(&r);
    o.min_psnr = 28.0;
    ck_assert_status(erd_encode_image(img, NULL, &o, &b, &m, &r, &err), ERD_OK);
    ck_assert_int_eq(r.target_met, 1);
    ck_assert(r.psnr >= 28.0);
    ck_assert_ptr_nonnull(m);
    ck_assert_uint_eq(erd_mesh_vertex_count(m), r.points);
    check_file(img, &b, &r);
    printf("camera >= 28 dB: %zu B, %u points, %.3f dB, %u trials\n", b.size, r.points, r.psnr,
           r.trials);
    /* the same settings with 5 % fewer points do not pass by much: the
     * search went close (PSNR wobbles by about 0.1 dB between neighbours) */
    go = r.options;
    go.points = (uint32_t)(0.95 * r.points);
    ck_assert_status(erd_buffer_init(&plain, NULL), ERD_OK);
    {
        erd_rate_options none;
        erd_rate_report pr;
        erd_rate_options_init(&none);
        erd_rate_report_init(&pr);
        ck_assert_status(erd_encode_image(img, &go, &none, &plain, NULL, &pr, &err), ERD_OK);
        ck_assert_msg(pr.psnr < 28.0 + 0.1, "%u points already give %.3f dB", go.points, pr.psnr);
    }
    erd_buffer_free(&plain);
    erd_mesh_destroy(m);
    erd_buffer_free(&b);
    erd_image_destroy(img);
}
END_TEST

/* No target: the one mesh the options describe, the same bytes as
 * erd_generate + erd_encode. */
START_TEST(without_a_target_it_is_generate_and_encode)
{
    erd_image *img = sample();
    erd_generate_options go;
    erd_rate_report r;
    erd_buffer a, b;
    erd_mesh *m = NULL;
    erd_generate_options_init_codec(&go);
    go.density = 0.01;
    ck_assert_status(erd_generate(img, &go, &m, NULL), ERD_OK);
    tu_encode(m, 0, &a);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erd_rate_report_init(&r);
    ck_assert_status(erd_encode_image(img, &go, NULL, &b, NULL, &r, NULL), ERD_OK);
    ck_assert_uint_eq(a.size, b.size);
    ck_assert_int_eq(memcmp(a.data, b.data, a.size), 0);
    ck_assert_uint_eq(r.trials, 1);
    ck_assert_uint_eq(r.points, erd_mesh_vertex_count(m));
    erd_buffer_free(&a);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
    erd_image_destroy(img);
}
END_TEST

START_TEST(impossible_and_contradictory_targets_are_refused)
{
    erd_image *img = sample();
    erd_rate_options o;
    erd_rate_report r;
    erd_buffer b;
    erd_error err;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erdp_buffer_append(&b, "keep", 4), ERD_OK);
    erd_rate_options_init(&o);
    erd_rate_report_init(&r);
    o.max_bytes = 20; /* below the 32 bytes of header and CRC */
    ck_assert_status(erd_encode_image(img, NULL, &o, &b, NULL, &r, &err), ERD_E_LIMIT);
    ck_assert_msg(strstr(err.message, "20 bytes") != NULL, "%s", err.message);
    ck_assert_uint_eq(b.size, 4); /* unchanged on error */
    o.min_psnr = 30.0;
    ck_assert_status(erd_encode_image(img, NULL, &o, &b, NULL, &r, &err), ERD_E_INVALID_ARG);
    o.max_bytes = 0;
    o.tolerance = 0.0;
    ck_assert_status(erd_encode_image(img, NULL, &o, &b, NULL, &r, &err), ERD_E_INVALID_ARG);
    erd_rate_options_init(&o);
    o.max_trials = 0;
    ck_assert_status(erd_encode_image(img, NULL, &o, &b, NULL, &r, &err), ERD_E_INVALID_ARG);
    ck_assert_status(erd_encode_image(NULL, NULL, NULL, &b, NULL, NULL, &err), ERD_E_INVALID_ARG);
    r.size = 0;
    ck_assert_status(erd_encode_image(img, NULL, NULL, &b, NULL, &r, &err), ERD_E_INVALID_ARG);
    /* one trial far from the target: never above it, said to be unmet */
    erd_rate_options_init(&o);
    erd_rate_report_init(&r);
    o.max_bytes = 2500;
    o.max_trials = 1;
    {
        erd_status st = erd_encode_image(img, NULL, &o, &b, NULL, &r, &err);
        ck_assert(st == ERD_OK || st == ERD_E_LIMIT);
        if (st == ERD_OK)
            ck_assert(b.size <= 2500 && (r.target_met == ((double)b.size >= 0.97 * 2500)));
    }
    erd_buffer_free(&b);
    erd_image_destroy(img);
}
END_TEST

/* Issue 15's targets: lena, peppers and bull at 2, 4, 8 and 16 kB land
 * within 3 % and never above. */
START_TEST(issue_targets_on_the_benchmark_images)
{
    static const char *const names[] = {"lena", "peppers", "bull"};
    static const uint64_t sizes[] = {2000, 4000, 8000, 16000};
    char path[4096];
    size_t i, k;
    for (i = 0; i < 3; i++) {
        erd_image *img = NULL;
        snprintf(path, sizeof path, "%s/%s.png", tu_shared_images(), names[i]);
        ck_assert_status(erd_image_read_file(path, NULL, &img, NULL), ERD_OK);
        for (k = 0; k < 4; k++)
            size_case(img, sizes[k], names[i]);
        erd_image_destroy(img);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("rate");
    TCase *tc = tcase_create("rate");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, size_targets_land_in_the_window_and_never_above);
    tcase_add_test(tc, psnr_targets_are_met_with_few_bytes);
    tcase_add_test(tc, without_a_target_it_is_generate_and_encode);
    tcase_add_test(tc, impossible_and_contradictory_targets_are_refused);
    suite_add_tcase(s, tc);
    {
        TCase *images = tu_images_case(s);
        tcase_set_timeout(images, 600);
        tu_add_image_test(images, issue_targets_on_the_benchmark_images);
    }
    return tu_run_suite(s);
}
