/* The .erd codec: round trips, golden vectors, hostile input, limits. */
#include <dirent.h>
#include <stddef.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "codec/binarise.h"
#include "codec/crc32.h"
#include "codec/value_predict.h"
#include "encode/range_encoder.h"
#include "meshgen.h"
#include "model/mesh_impl.h"
#include "sha256.h"
#include "testutil.h"
#include "util/util.h"
#include "vectors.h"

/* ------------------------------------------------------------ helpers */


static erd_file_info inspect_ok(const erd_buffer *b);

static erd_mesh *decode_ok(const erd_buffer *b)
{
    erd_mesh *m = NULL;
    erd_error e;
    erd_status st = erd_decode(b->data, b->size, NULL, NULL, &m, &e);
    ck_assert_msg(st == ERD_OK, "decode: %s: %s", erd_status_name(st), e.message);
    return m;
}

static void check_round_trip(const tu_mesh_recipe *r)
{
    erd_mesh *m = NULL, *d;
    erd_buffer b;
    const char *diff;
    erd_status st = tu_random_mesh(r, &m);
    ck_assert_msg(st == ERD_OK, "mesh for seed %llu: %s", (unsigned long long)r->seed,
                  erd_status_name(st));
    tu_encode(m, 1, &b);
    d = decode_ok(&b);
    diff = tu_mesh_diff(m, d);
    ck_assert_msg(diff == NULL, "%ux%u, %u bits, seed %llu: %s", (unsigned)r->width,
                  (unsigned)r->height, (unsigned)r->bits, (unsigned long long)r->seed, diff);
    erd_mesh_destroy(d);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
}

/* --------------------------------------------------------- round trips */

START_TEST(round_trip_of_random_meshes_is_exact)
{
    static const uint32_t sizes[][2] = {{1, 1}, {1, 9}, {13, 1}, {2, 2}, {3, 7}, {8, 8},
                                        {31, 17}, {64, 48}, {100, 100}, {257, 130}};
    uint64_t rng = 42;
    size_t i;
    int rep;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
        for (rep = 0; rep < 6; rep++) {
            tu_mesh_recipe r;
            uint64_t area = (uint64_t)sizes[i][0] * sizes[i][1];
            r.seed = tu_rand(&rng);
            r.width = sizes[i][0];
            r.height = sizes[i][1];
            r.bits = 1 + tu_rand_below(&rng, 16);
            r.points = (uint32_t)(area < 4 ? area : tu_rand_below(&rng, (uint32_t)(area / 4 + 1)));
            r.bands = tu_rand_below(&rng, 6);
            r.smooth = rep % 2;
            r.grid_log2 = rep >= 4 ? 2 + tu_rand_below(&rng, 5) : 0;
            check_round_trip(&r);
        }
}
END_TEST

START_TEST(round_trip_of_dense_and_extreme_meshes)
{
    tu_mesh_recipe r = {7, 40, 30, 8, 1200, 3, 1, 0, 0}; /* every site a vertex */
    check_round_trip(&r);
    r.seed = 8; r.width = 65535; r.height = 2; r.points = 300; r.bands = 0; r.bits = 16;
    check_round_trip(&r);
    r.seed = 9; r.width = 3; r.height = 5000; r.points = 2000; r.bands = 0; r.bits = 1;
    check_round_trip(&r);
    r.seed = 10; r.width = 600; r.height = 400; r.points = 3000; r.bands = 12; r.bits = 8;
    check_round_trip(&r);
}
END_TEST

START_TEST(quantised_values_reconstruct_as_specified)
{
    tu_mesh_recipe r = {11, 50, 40, 10, 100, 3, 0, 0, 0};
    erd_mesh *m = NULL, *d;
    erd_buffer b;
    uint32_t v, steps[] = {2, 5, 64, 1024}, s;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    for (s = 0; s < 4; s++) {
        uint32_t step = steps[s], maxv = 1023, qmax = (maxv + step / 2) / step;
        const uint16_t *za, *zb;
        tu_encode(m, step, &b);
        d = decode_ok(&b);
        za = erd_mesh_wedge_values(m);
        zb = erd_mesh_wedge_values(d);
        for (v = 0; v < erd_mesh_vertex_count(m); v++) {
            int32_t x, y;
            uint32_t fa, ca, fb, cb, j;
            erd_mesh_vertex(m, v, &x, &y);
            erd_mesh_vertex_wedges(m, v, &fa, &ca);
            erd_mesh_vertex_wedges(d, erd_cdt_find_vertex(erd_mesh_cdt(d), x, y), &fb, &cb);
            ck_assert_uint_eq(ca, cb);
            for (j = 0; j < ca; j++) {
                uint32_t q = (za[fa + j] + step / 2) / step, z;
                if (q > qmax)
                    q = qmax;
                z = q * step > maxv ? maxv : q * step;
                ck_assert_uint_eq(zb[fb + j], z);
            }
        }
        erd_mesh_destroy(d);
        erd_buffer_free(&b);
    }
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(headerless_payload_round_trips)
{
    tu_mesh_recipe r = {12, 70, 33, 8, 150, 4, 1, 0, 0};
    erd_mesh *m = NULL, *d = NULL;
    erd_buffer p, f;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    ck_assert_status(erd_buffer_init(&p, NULL), ERD_OK);
    ck_assert_status(erd_payload_encode(m, NULL, &p, NULL), ERD_OK);
    tu_encode(m, 1, &f);
    ck_assert_uint_eq(f.size, p.size + ERD_FILE_OVERHEAD);
    ck_assert_int_eq(memcmp(f.data + 28, p.data, p.size), 0);
    ck_assert_status(erd_payload_decode(p.data, p.size, 70, 33, 8, NULL, NULL, &d, NULL),
                     ERD_OK);
    ck_assert_ptr_null(tu_mesh_diff(m, d));
    erd_mesh_destroy(d);
    d = NULL;
    /* The wrong lattice is caught or decodes to something else, never a crash. */
    (void)erd_payload_decode(p.data, p.size, 69, 33, 8, NULL, NULL, &d, NULL);
    erd_mesh_destroy(d);
    ck_assert_status(erd_payload_decode(p.data, p.size, 0, 33, 8, NULL, NULL, &d, NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erd_payload_decode(p.data, p.size, 70, 33, 17, NULL, NULL, &d, NULL),
                     ERD_E_INVALID_ARG);
    erd_buffer_free(&p);
    erd_buffer_free(&f);
    erd_mesh_destroy(m);
}
END_TEST

/* value_step 0 picks the largest step that stores every value exactly: the
 * step of a mesh whose values lie on a grid, 1 for arbitrary values. */
static uint32_t coded_step(const erd_mesh *m, erd_mesh **back)
{
    erd_buffer b;
    erd_file_info info;
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erd_encode(m, NULL, &b, NULL), ERD_OK);
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &info, back, NULL), ERD_OK);
    erd_buffer_free(&b);
    return info.value_step;
}

/* Same wedge values at every vertex position (vertex ids differ). */
static int same_values_by_position(const erd_mesh *a, const erd_mesh *b)
{
    const uint16_t *za = erd_mesh_wedge_values(a), *zb = erd_mesh_wedge_values(b);
    uint32_t v, j;
    for (v = 0; v < erd_mesh_vertex_count(a); v++) {
        int32_t x, y;
        uint32_t fa, ca, fb, cb;
        erd_mesh_vertex(a, v, &x, &y);
        erd_mesh_vertex_wedges(a, v, &fa, &ca);
        if (erd_mesh_vertex_wedges(b, erd_cdt_find_vertex(erd_mesh_cdt(b), x, y), &fb, &cb) !=
                ERD_OK ||
            ca != cb)
            return 0;
        for (j = 0; j < ca; j++)
            if (za[fa + j] != zb[fb + j])
                return 0;
    }
    return 1;
}

START_TEST(automatic_step_is_exact)
{
    tu_mesh_recipe r = {21, 40, 30, 8, 30, 0, 0, 0, 0};
    erd_mesh *m = NULL, *d = NULL;
    uint32_t K, k, s;
    uint16_t *v;
    uint64_t seed = 99;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    K = erd_mesh_wedge_count(m);
    v = malloc(sizeof *v * (K + 1));
    ck_assert_ptr_nonnull(v);
    for (k = 0; k < K; k++) /* the step-10 grid of 8 bits: 0, 10, .., 250, 255 */
        v[k] = (uint16_t)(k % 7 == 3 ? 255 : 10 * tu_rand_below(&seed, 26));
    v[0] = 30;
    v[1] = 50; /* the gcd of the values below the top stays 10 */
    ck_assert_status(erd_mesh_set_wedge_values(m, v, K), ERD_OK);
    s = coded_step(m, &d);
    ck_assert_msg(s == 10, "automatic step %u, expected 10", s);
    ck_assert_msg(same_values_by_position(m, d), "step-10 values must survive exactly");
    erd_mesh_destroy(d);
    d = NULL;
    v[2] = 13; /* off the grid: only step 1 is exact */
    ck_assert_status(erd_mesh_set_wedge_values(m, v, K), ERD_OK);
    s = coded_step(m, &d);
    ck_assert_uint_eq(s, 1);
    ck_assert_msg(same_values_by_position(m, d), "arbitrary values must survive exactly");
    erd_mesh_destroy(d);
    free(v);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(api_rejects_bad_arguments_and_keeps_outputs)
{
    tu_mesh_recipe r = {13, 20, 20, 8, 10, 0, 0, 0, 0};
    erd_mesh *m = NULL, *d = NULL;
    erd_buffer b;
    erd_encode_options o;
    erd_decode_limits l;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    ck_assert_status(erd_encode(NULL, NULL, &b, NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erd_encode(m, NULL, NULL, NULL), ERD_E_INVALID_ARG);
    erd_encode_options_init(&o);
    ck_assert_uint_eq(o.value_step, 0); /* automatic, exact */
    o.value_step = 257;
    ck_assert_status(erd_encode(m, &o, &b, NULL), ERD_E_INVALID_ARG);
    o.value_step = 256;
    ck_assert_status(erd_encode(m, &o, &b, NULL), ERD_OK);
    o.size = 3;
    ck_assert_status(erd_encode(m, &o, &b, NULL), ERD_E_INVALID_ARG);
    ck_assert_uint_gt(b.size, ERD_FILE_OVERHEAD); /* unchanged by the failures */
    ck_assert_status(erd_decode(NULL, 10, NULL, NULL, &d, NULL), ERD_E_INVALID_ARG);
    ck_assert_status(erd_decode(b.data, b.size, NULL, NULL, NULL, NULL), ERD_E_INVALID_ARG);
    erd_decode_limits_init(&l);
    l.size = 1;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_INVALID_ARG);
    ck_assert_ptr_null(d);
    erd_decode_limits_init(&l);
    ck_assert_uint_eq(l.max_pixels, 1u << 26);
    ck_assert_uint_eq(l.max_vertices, 1u << 22);
    l.max_vertices = 5;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_LIMIT);
    erd_decode_limits_init(&l);
    l.max_pixels = 399;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_LIMIT);
    erd_decode_limits_init(&l);
    l.max_memory = 1000;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_LIMIT);
    ck_assert_ptr_null(d);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(file_helpers_and_inspect)
{
    tu_mesh_recipe r = {14, 90, 60, 8, 200, 5, 1, 0, 0};
    erd_mesh *m = NULL, *d = NULL;
    erd_file_info info;
    erd_buffer b;
    char path[] = "/tmp/erd-test-XXXXXX";
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    ck_assert_status(erd_encode_file(m, NULL, path, NULL), ERD_OK);
    ck_assert_status(erd_decode_file(path, NULL, NULL, &d, NULL), ERD_OK);
    ck_assert_ptr_null(tu_mesh_diff(m, d));
    erd_mesh_destroy(d);
    ck_assert_status(erd_decode_file("/nonexistent/x.erd", NULL, NULL, &d, NULL), ERD_E_IO);
    tu_encode(m, 1, &b);
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &info, NULL, NULL), ERD_OK);
    ck_assert_uint_eq(info.width, 90);
    ck_assert_uint_eq(info.height, 60);
    ck_assert_uint_eq(info.bits, 8);
    ck_assert_uint_eq(info.vertices, erd_mesh_vertex_count(m));
    ck_assert_uint_eq(info.wedges, erd_mesh_wedge_count(m));
    ck_assert_uint_eq(info.constrained_edges, erd_mesh_constrained_edge_count(m));
    ck_assert_uint_gt(info.polylines, 0);
    ck_assert_uint_eq(info.file_bytes, b.size);
    ck_assert_uint_eq(info.crc_stored, info.crc_computed);
    ck_assert_uint_le(info.bytes_params + info.bytes_polylines + info.bytes_occupancy +
                          info.bytes_values, info.payload_bytes);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
    close(fd);
    remove(path);
}
END_TEST

START_TEST(chains_go_on_through_junctions)
{
    /* A "+" of four arms meeting at (10, 10) and a T: arm (10, 10)-(10, 18)
     * meets (4, 18)-(16, 18) at (10, 18). Walking straight on through the
     * junctions needs 3 polylines (vertical line, horizontal arm pair, the
     * bar of the T), not the 6 of chains that stop at junctions. */
    static const int32_t xy[] = {0, 0, 20, 0, 20, 24, 0, 24, 10, 10, 4, 10, 16, 10,
                                 10, 4, 10, 18, 4, 18, 16, 18};
    static const uint32_t seg[] = {4, 5, 4, 6, 4, 7, 4, 8, 8, 9, 8, 10};
    erd_mesh *m = NULL, *d;
    erd_file_info info;
    erd_buffer b;
    uint32_t i, nw;
    uint16_t vals[64];
    ck_assert_status(tu_mesh_create(21, 25, 8, 11, xy, 6, seg, NULL, &m, NULL), ERD_OK);
    nw = erd_mesh_wedge_count(m);
    ck_assert_uint_le(nw, 64);
    for (i = 0; i < nw; i++)
        vals[i] = (uint16_t)((37 * i + 3) % 256);
    ck_assert_status(erd_mesh_set_wedge_values(m, vals, nw), ERD_OK);
    tu_encode(m, 1, &b);
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &info, NULL, NULL), ERD_OK);
    ck_assert_uint_eq(info.polyline_segments, 6);
    ck_assert_msg(info.polylines == 3, "%u polylines, want 3", (unsigned)info.polylines);
    { /* a caller of the older, shorter layout gets its part; bad sizes are refused */
        erd_file_info old;
        memset(&old, 0xA5, sizeof old);
        old.size = offsetof(erd_file_info, points_mode);
        ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &old, NULL, NULL), ERD_OK);
        ck_assert_uint_eq(old.size, offsetof(erd_file_info, points_mode));
        ck_assert_uint_eq(old.polyline_segments, 6);
        ck_assert_uint_eq(old.bytes_values, info.bytes_values);
        ck_assert_uint_eq(old.points_mode, 0xA5A5A5A5u); /* beyond its size: untouched */
        old.size = offsetof(erd_file_info, points_mode) - 1;
        ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &old, NULL, NULL),
                         ERD_E_INVALID_ARG);
        old.size = sizeof old + 8;
        ck_assert_status(erd_inspect(b.data, b.size, NULL, NULL, &old, NULL, NULL),
                         ERD_E_INVALID_ARG);
    }
    d = decode_ok(&b);
    ck_assert_ptr_null(tu_mesh_diff(m, d));
    erd_mesh_destroy(d);
    erd_mesh_destroy(m);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(predictor_is_the_specified_weighted_mean)
{
    /* Vertex (1, 1) inside the square of corners, joined to (4, 0) by a
     * constrained edge, after (0, 0) (q 10, residual 4, L1 distance 2) and
     * both wedges of the hull corner (4, 0) (q 40 and 70, residuals -8 and
     * 2, distance 4, along the constrained edge): weights 2 * 2^19 and
     * 3 * 2^18 twice, W = 2621440, Z = 96993280, so pred = (Z + W/2) / W =
     * 37 (the plain mean would be 40); a = (14 + 1) / 3 = 5, spread 60,
     * m = (15 + 60) / 4 = 18: class 5. */
    static const int32_t xy[] = {0, 0, 4, 0, 4, 4, 0, 4, 1, 1};
    static const uint32_t seg[] = {4, 1};
    erd_mesh *m = NULL;
    erdp_pred p;
    erd_allocator a;
    uint32_t first, count, pred, f0, f1, n0, n1;
    int cls;
    ck_assert_status(erdp_allocator_resolve(NULL, &a), ERD_OK);
    ck_assert_status(tu_mesh_create(5, 5, 8, 5, xy, 1, seg, NULL, &m, NULL), ERD_OK);
    ck_assert_status(erd_mesh_vertex_wedges(m, 0, &f0, &n0), ERD_OK);
    ck_assert_status(erd_mesh_vertex_wedges(m, 1, &f1, &n1), ERD_OK);
    ck_assert_uint_eq(n0, 1);
    ck_assert_uint_eq(n1, 2);
    ck_assert_status(erdp_pred_init(&p, m, 128, &a), ERD_OK);
    erdp_pred_store(&p, f0, 10, 4);
    erdp_pred_store(&p, f1, 40, -8);
    erdp_pred_store(&p, f1 + 1, 70, 2);
    ck_assert_status(erd_mesh_vertex_wedges(m, 4, &first, &count), ERD_OK);
    ck_assert_uint_eq(count, 1);
    ck_assert_status(erdp_pred_wedge(&p, &a, 4, first, 0, &pred, &cls),
                     ERD_OK);
    ck_assert_msg(pred == 37 && cls == 5, "pred %u class %d, want 37 and 5", (unsigned)pred,
                  cls);
    erdp_pred_free(&p, &a);
    erd_mesh_destroy(m);
}
END_TEST

/* Every .png of `dir` as a generated mesh, with the per-vertex defaults
 * (points stored as a map) and the codec's (as a grid), round-trips exactly. */
static void round_trip_dir(const char *dir)
{
    DIR *d;
    struct dirent *e;
    int done = 0;
    d = opendir(dir);
    ck_assert_ptr_nonnull(d);
    while ((e = readdir(d)) != NULL) {
        char path[2048];
        size_t n = strlen(e->d_name);
        erd_read_options ro;
        erd_generate_options go;
        erd_image *img = NULL;
        erd_mesh *m = NULL, *dm;
        erd_buffer b;
        erd_error err;
        const char *diff;
        uint32_t mode;
        int pass;
        if (n < 5 || strcmp(e->d_name + n - 4, ".png") != 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        erd_read_options_init(&ro);
        ro.flags = ERD_READ_TO_GREY;
        ck_assert_status(erd_image_read_file(path, &ro, &img, NULL), ERD_OK);
        /* per-vertex defaults (points as a map), the codec's with the grid's
         * error diffusion (as a grid), the codec's (either) */
        for (pass = 0; pass < 3; pass++) {
            if (pass == 0)
                erd_generate_options_init(&go);
            else
                erd_generate_options_init_codec(&go);
            if (pass == 1)
                tu_set_option(&go, "point_selection", 1);
            go.density = 0.02;
            ck_assert_msg(erd_generate(img, &go, &m, &err) == ERD_OK, "%s: %s", path,
                          err.message);
            tu_encode(m, pass == 0 ? 1 : 0, &b);
            mode = inspect_ok(&b).points_mode;
            if (pass < 2)
                ck_assert_msg(mode == (uint32_t)pass, "%s: points mode %u", e->d_name, mode);
            dm = decode_ok(&b);
            diff = tu_mesh_diff(m, dm);
            ck_assert_msg(diff == NULL, "%s (pass %d): %s", e->d_name, pass, diff);
            erd_mesh_destroy(dm);
            erd_mesh_destroy(m);
            erd_buffer_free(&b);
        }
        erd_image_destroy(img);
        done++;
    }
    closedir(d);
    ck_assert_int_gt(done, 0);
}

START_TEST(round_trip_of_generated_meshes_of_committed_images)
{
    char dir[1024];
    ck_assert_ptr_nonnull(tu_source_file("tests/data", dir, sizeof dir));
    round_trip_dir(dir);
}
END_TEST

START_TEST(round_trip_of_generated_meshes_of_shared_images)
{
    round_trip_dir(tu_shared_images());
}
END_TEST

/* ------------------------------------------------------ golden vectors */

/* The vectors themselves are made in vectors.c. */

/* The raster of formats/erd.md 9: PGM for grey, PPM (P6) for RGB, PAM
 * for grey+alpha and RGBA, as liberd's Netpbm writer makes them; listed in
 * SHA256SUMS under the file's name with the matching suffix. */
static const char *raster_suffix(const erd_mesh *m)
{
    static const char *const sfx[] = {".pgm", ".pgm", ".pam", ".ppm", ".pam"};
    return sfx[erd_mesh_channels(m)];
}

static void pgm_sha(const erd_mesh *m, char hex[65])
{
    erd_image *img = NULL;
    erd_buffer pgm;
    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
    ck_assert_status(erd_buffer_init(&pgm, NULL), ERD_OK);
    ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_PPM, &pgm, NULL), ERD_OK);
    tu_sha256_hex(pgm.data, pgm.size, hex);
    erd_buffer_free(&pgm);
    erd_image_destroy(img);
}

static char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long len;
    if (f == NULL)
        return NULL;
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)len + 1);
    *n = fread(buf, 1, (size_t)len, f);
    buf[*n] = 0;
    fclose(f);
    return buf;
}

/* Hash listed for `name` in SHA256SUMS, or NULL. */
static int listed_hash(const char *sums, const char *name, char out[65])
{
    const char *p = sums;
    size_t nl = strlen(name);
    while (p != NULL && *p) {
        if (strlen(p) > 66 + nl && strncmp(p + 66, name, nl) == 0 &&
            (p[66 + nl] == '\n' || p[66 + nl] == 0)) {
            memcpy(out, p, 64);
            out[64] = 0;
            return 1;
        }
        p = strchr(p, '\n');
        if (p != NULL)
            p++;
    }
    return 0;
}

START_TEST(golden_vectors_decode_to_their_hashes)
{
    const char *root = getenv("ERD_SOURCE_ROOT"), *regen = getenv("ERD_WRITE_VECTORS");
    char dir[1024], path[1200], name[64], hex[65], want[65], *sums;
    size_t i, n;
    FILE *out = NULL;
    if (regen != NULL) {
        snprintf(path, sizeof path, "%s/SHA256SUMS", regen);
        out = fopen(path, "w");
        ck_assert_ptr_nonnull(out);
    }
    ck_assert_ptr_nonnull(root);
    snprintf(dir, sizeof dir, "%s/formats/vectors", root);
    snprintf(path, sizeof path, "%s/SHA256SUMS", dir);
    sums = regen ? NULL : read_all(path, &n);
    ck_assert_msg(regen || sums != NULL, "missing %s", path);
    for (i = 0; i < tu_vector_count(); i++) {
        erd_buffer b;
        erd_mesh *m;
        char *file;
        size_t fn;
        tu_vector_name(i, name, sizeof name);
        tu_vector_make(i, &b);
        if (out != NULL) {
            FILE *vf;
            snprintf(path, sizeof path, "%s/%s", regen, name);
            vf = fopen(path, "wb");
            ck_assert_ptr_nonnull(vf);
            fwrite(b.data, 1, b.size, vf);
            fclose(vf);
            tu_sha256_hex(b.data, b.size, hex);
            fprintf(out, "%s  %s\n", hex, name);
            m = decode_ok(&b);
            tu_vector_check_path(i, m);
            pgm_sha(m, hex);
            fprintf(out, "%s  %s%s\n", hex, name, raster_suffix(m));
            erd_mesh_destroy(m);
            erd_buffer_free(&b);
            continue;
        }
        snprintf(path, sizeof path, "%s/%s", dir, name);
        file = read_all(path, &fn);
        ck_assert_msg(file != NULL, "missing vector %s", path);
        tu_sha256_hex(file, fn, hex);
        ck_assert_msg(listed_hash(sums, name, want), "%s not in SHA256SUMS", name);
        ck_assert_msg(strcmp(hex, want) == 0, "%s: file hash %s, listed %s", name, hex, want);
        /* The encoder still writes exactly this file. */
        ck_assert_msg(fn == b.size && memcmp(file, b.data, fn) == 0,
                      "%s: the encoder output changed", name);
        {
            erd_buffer fb = b;
            fb.data = (uint8_t *)file;
            fb.size = fn;
            m = decode_ok(&fb);
        }
        /* v9 and later: the vector still takes the path it is there for */
        tu_vector_check_path(i, m);
        pgm_sha(m, hex);
        snprintf(path, sizeof path, "%s%s", name, raster_suffix(m));
        ck_assert_msg(listed_hash(sums, path, want), "%s not in SHA256SUMS", path);
        ck_assert_msg(strcmp(hex, want) == 0, "%s: decoded image hash %s, listed %s", name,
                      hex, want);
        erd_mesh_destroy(m);
        erd_buffer_free(&b);
        free(file);
    }
    if (out != NULL)
        fclose(out);
    free(sums);
}
END_TEST

/* Points mode of an encoded buffer (erd_inspect). */
static erd_file_info inspect_ok(const erd_buffer *b)
{
    erd_file_info fi;
    memset(&fi, 0, sizeof fi);
    fi.size = sizeof fi;
    ck_assert_status(erd_inspect(b->data, b->size, NULL, NULL, &fi, NULL, NULL), ERD_OK);
    return fi;
}

START_TEST(grid_meshes_are_stored_as_their_grid_and_keep_it)
{
    /* the last one is too small for its grid to pay: stored as a map */
    static const tu_mesh_recipe rs[] = {
        {201, 64, 64, 8, 300, 3, 1, 3, 0}, {202, 100, 37, 8, 300, 2, 0, 4, 0},
        {203, 9, 130, 12, 40, 0, 1, 6, 0}, {205, 200, 150, 8, 2000, 5, 1, 4, 0},
        {204, 5, 5, 8, 6, 0, 0, 2, 0},
    };
    const size_t nr = sizeof rs / sizeof rs[0];
    size_t i;
    for (i = 0; i < nr; i++) {
        erd_mesh *m = NULL, *d, *d2;
        erd_buffer b, b2, plain;
        erd_file_info fi;
        const char *diff;
        ck_assert_status(tu_random_mesh(&rs[i], &m), ERD_OK);
        ck_assert_msg(erdp_mesh_grid(m) != NULL, "recipe %zu: no grid", i);
        tu_encode(m, 1, &b);
        fi = inspect_ok(&b);
        if (i + 1 < nr) {
            ck_assert_msg(fi.points_mode == 1 && fi.grid_block == 1u << rs[i].grid_log2,
                          "recipe %zu: mode %u, block %u", i, fi.points_mode, fi.grid_block);
            ck_assert_msg(fi.grid_added == 2 && fi.grid_removed > 0,
                          "recipe %zu: %u added, %u removed", i, fi.grid_added,
                          fi.grid_removed);
        } else {
            ck_assert_uint_eq(fi.points_mode, 0);
        }
        d = decode_ok(&b);
        diff = tu_mesh_diff(m, d);
        ck_assert_msg(diff == NULL, "recipe %zu: %s", i, diff);
        /* the decoded mesh keeps the grid: re-encoding gives the same bytes */
        ck_assert_status(erd_mesh_clone(d, &d2), ERD_OK);
        tu_encode(d2, 1, &b2);
        ck_assert_msg(b2.size == b.size && memcmp(b2.data, b.data, b.size) == 0,
                      "recipe %zu: re-encoded decoded mesh differs", i);
        /* without its grid the same mesh is stored as a map, and decodes the same */
        {
            erd_mesh *p = NULL, *pd;
            ck_assert_status(erd_mesh_clone(m, &p), ERD_OK);
            erdp_grid_free(&p->grid, &p->alloc);
            tu_encode(p, 1, &plain);
            ck_assert_uint_eq(inspect_ok(&plain).points_mode, 0);
            pd = decode_ok(&plain);
            diff = tu_mesh_diff(m, pd);
            ck_assert_msg(diff == NULL, "recipe %zu as a map: %s", i, diff);
            erd_mesh_destroy(pd);
            erd_mesh_destroy(p);
            erd_buffer_free(&plain);
        }
        erd_mesh_destroy(m);
        erd_mesh_destroy(d);
        erd_mesh_destroy(d2);
        erd_buffer_free(&b);
        erd_buffer_free(&b2);
    }
}
END_TEST

/* ------------------------------------------------------- hostile input */

START_TEST(every_truncation_is_a_clean_error)
{
    size_t i, n;
    for (i = 0; i < tu_vector_count(); i++) {
        erd_buffer b;
        tu_vector_make(i, &b);
        for (n = 0; n < b.size; n++) {
            erd_mesh *m = NULL;
            erd_decode_limits l;
            erd_status st;
            st = erd_decode(b.data, n, NULL, NULL, &m, NULL);
            ck_assert_msg(st == ERD_E_FORMAT, "vector %zu cut to %zu bytes: %s", i + 1, n,
                          erd_status_name(st));
            /* Without the CRC, and with the length field patched to match. */
            erd_decode_limits_init(&l);
            l.flags = ERD_DECODE_IGNORE_CRC;
            if (n >= ERD_FILE_OVERHEAD) {
                uint8_t *c = malloc(n);
                uint32_t pl = (uint32_t)(n - ERD_FILE_OVERHEAD);
                memcpy(c, b.data, n);
                c[24] = (uint8_t)(pl >> 24);
                c[25] = (uint8_t)(pl >> 16);
                c[26] = (uint8_t)(pl >> 8);
                c[27] = (uint8_t)pl;
                st = erd_decode(c, n, &l, NULL, &m, NULL);
                ck_assert_msg(st != ERD_OK || m != NULL, "status OK without a mesh");
                if (st == ERD_OK) {
                    erd_image *img = NULL;
                    ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
                    erd_image_destroy(img);
                    erd_mesh_destroy(m);
                    m = NULL;
                }
                free(c);
            }
            ck_assert_ptr_null(m);
        }
        erd_buffer_free(&b);
    }
}
END_TEST

START_TEST(every_bit_flip_is_caught_by_the_crc_or_decodes_cleanly)
{
    size_t i, bit;
    for (i = 0; i < tu_vector_count(); i++) {
        erd_buffer b;
        tu_vector_make(i, &b);
        for (bit = 0; bit < 8 * b.size; bit++) {
            erd_mesh *m = NULL;
            erd_decode_limits l;
            erd_status st;
            b.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            st = erd_decode(b.data, b.size, NULL, NULL, &m, NULL);
            ck_assert_msg(st == ERD_E_CHECKSUM || st == ERD_E_FORMAT,
                          "vector %zu, bit %zu flipped: %s", i + 1, bit, erd_status_name(st));
            erd_decode_limits_init(&l);
            l.flags = ERD_DECODE_IGNORE_CRC;
            st = erd_decode(b.data, b.size, &l, NULL, &m, NULL);
            if (st == ERD_OK) {
                erd_image *img = NULL;
                ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
                erd_image_destroy(img);
                erd_mesh_destroy(m);
            } else {
                ck_assert_ptr_null(m);
            }
            b.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        }
        erd_buffer_free(&b);
    }
}
END_TEST

/* A file with the given header fields and a payload coding `vertices`
 * (minus corners) and nothing else; correct CRC. */
static void hostile_file(uint32_t w, uint32_t h, uint32_t vcode, erd_buffer *b)
{
    static const uint8_t sig[8] = {0x8A, 'E', 'R', 'D', 0x0D, 0x0A, 0x1A, 0x0A};
    erdp_rc_enc e;
    erdp_eg m;
    uint32_t crc, n;
    uint8_t hdr[28] = {0};
    ck_assert_status(erd_buffer_init(b, NULL), ERD_OK);
    memcpy(hdr, sig, 8);
    hdr[8] = 1;
    hdr[12] = (uint8_t)(w >> 24); hdr[13] = (uint8_t)(w >> 16); hdr[14] = (uint8_t)(w >> 8); hdr[15] = (uint8_t)w;
    hdr[16] = (uint8_t)(h >> 24); hdr[17] = (uint8_t)(h >> 16); hdr[18] = (uint8_t)(h >> 8); hdr[19] = (uint8_t)h;
    hdr[20] = 1;
    hdr[21] = 8;
    ck_assert_status(erdp_buffer_append(b, hdr, 28), ERD_OK);
    erdp_eg_init(&m);
    erdp_rc_enc_init(&e, b);
    erdp_put_eg(&e, &m, vcode);
    ck_assert_status(erdp_rc_enc_finish(&e), ERD_OK);
    n = (uint32_t)(b->size - 28);
    b->data[24] = (uint8_t)(n >> 24); b->data[25] = (uint8_t)(n >> 16);
    b->data[26] = (uint8_t)(n >> 8); b->data[27] = (uint8_t)n;
    crc = erdp_crc32(0, b->data, b->size);
    hdr[0] = (uint8_t)(crc >> 24); hdr[1] = (uint8_t)(crc >> 16);
    hdr[2] = (uint8_t)(crc >> 8); hdr[3] = (uint8_t)crc;
    ck_assert_status(erdp_buffer_append(b, hdr, 4), ERD_OK);
}

START_TEST(huge_claims_are_refused_before_allocating)
{
    tu_alloc_counter c;
    erd_allocator a;
    erd_mesh *m = NULL;
    erd_buffer b;
    erd_decode_limits l;
    tu_alloc_counter_init(&c);
    a = tu_allocator(&c);
    /* 65535 x 65535 pixels: over the default pixel limit. */
    hostile_file(65535, 65535, 10, &b);
    ck_assert_status(erd_decode(b.data, b.size, NULL, &a, &m, NULL), ERD_E_LIMIT);
    ck_assert_uint_eq(c.peak_bytes, 0);
    erd_buffer_free(&b);
    /* 8000 x 8000 (allowed) claiming 40 million vertices: over the vertex limit. */
    hostile_file(8000, 8000, 40000000, &b);
    ck_assert_status(erd_decode(b.data, b.size, NULL, &a, &m, NULL), ERD_E_LIMIT);
    ck_assert_uint_eq(c.peak_bytes, 0);
    erd_buffer_free(&b);
    /* 4 million vertices of 8000 x 8000: within the counts, over the memory cap. */
    hostile_file(8000, 8000, 4000000, &b);
    ck_assert_status(erd_decode(b.data, b.size, NULL, &a, &m, NULL), ERD_E_LIMIT);
    ck_assert_uint_eq(c.peak_bytes, 0);
    /* With the limits raised it is a truncated payload: allocations stay
     * within the estimate and nothing leaks. */
    erd_decode_limits_init(&l);
    l.max_memory = (uint64_t)2 << 30;
    ck_assert_status(erd_decode(b.data, b.size, &l, &a, &m, NULL), ERD_E_FORMAT);
    ck_assert_uint_le(c.peak_bytes, (uint64_t)8000 * 8000 + 32 * 8000 + 320ull * 4000000);
    ck_assert_uint_eq(c.live_bytes, 0);
    ck_assert_int_eq(c.live, 0);
    erd_buffer_free(&b);
    /* More vertices than sites. */
    hostile_file(10, 10, 97, &b);
    ck_assert_status(erd_decode(b.data, b.size, NULL, &a, &m, NULL), ERD_E_FORMAT);
    erd_buffer_free(&b);
    ck_assert_ptr_null(m);
}
END_TEST

START_TEST(header_fields_are_validated)
{
    tu_mesh_recipe r = {15, 12, 10, 8, 10, 0, 0, 0, 0};
    erd_mesh *m = NULL, *d = NULL;
    erd_buffer b;
    erd_decode_limits l;
    struct { size_t off; uint8_t val; erd_status want; } cases[] = {
        {0, 0x89, ERD_E_FORMAT}, {8, 2, ERD_E_UNSUPPORTED}, {10, 1, ERD_E_UNSUPPORTED},
        {11, 0x80, ERD_E_UNSUPPORTED}, {12, 1, ERD_E_FORMAT}, {20, 3, ERD_E_UNSUPPORTED},
        {21, 0, ERD_E_FORMAT}, {21, 17, ERD_E_FORMAT}, {22, 1, ERD_E_UNSUPPORTED},
        {23, 1, ERD_E_FORMAT}, {27, 0, ERD_E_FORMAT}};
    size_t i;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    tu_encode(m, 1, &b);
    erd_decode_limits_init(&l);
    l.flags = ERD_DECODE_IGNORE_CRC;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        uint8_t old = b.data[cases[i].off];
        b.data[cases[i].off] = cases[i].val;
        ck_assert_msg(erd_decode(b.data, b.size, &l, NULL, &d, NULL) == cases[i].want,
                      "byte %zu = %u", cases[i].off, (unsigned)cases[i].val);
        ck_assert_status(erd_decode(b.data, b.size, NULL, NULL, &d, NULL),
                         cases[i].off == 0 || cases[i].off == 27 ? ERD_E_FORMAT
                                                                 : ERD_E_CHECKSUM);
        b.data[cases[i].off] = old;
    }
    /* Minor versions are accepted (with a matching CRC). */
    b.data[9] = 7;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_OK);
    erd_mesh_destroy(d);
    /* Trailing bytes are refused. */
    b.data[9] = 0;
    ck_assert_status(erdp_buffer_append(&b, "x", 1), ERD_OK);
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_FORMAT);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
}
END_TEST


/* ------------------------------------------------------------ channels */

/* A file with the header bytes at `off` set as given and the CRC redone. */
static erd_status decode_patched(const erd_buffer *b, const size_t *off, const uint8_t *val,
                                 size_t n)
{
    uint8_t *c = malloc(b->size);
    erd_mesh *d = NULL;
    erd_status st;
    uint32_t crc;
    size_t i;
    ck_assert_ptr_nonnull(c);
    memcpy(c, b->data, b->size);
    for (i = 0; i < n; i++)
        c[off[i]] = val[i];
    crc = erdp_crc32(0, c, b->size - 4);
    c[b->size - 4] = (uint8_t)(crc >> 24);
    c[b->size - 3] = (uint8_t)(crc >> 16);
    c[b->size - 2] = (uint8_t)(crc >> 8);
    c[b->size - 1] = (uint8_t)crc;
    st = erd_decode(c, b->size, NULL, NULL, &d, NULL);
    if (st == ERD_OK)
        erd_mesh_destroy(d);
    else
        ck_assert_ptr_null(d);
    free(c);
    return st;
}

START_TEST(colour_and_alpha_meshes_round_trip)
{
    static const tu_mesh_recipe rs[] = {
        {301, 40, 30, 8, 60, 2, 1, 0, 0}, {302, 64, 48, 10, 200, 3, 0, 3, 1},
        {303, 17, 1, 8, 5, 0, 1, 0, 0},   {304, 1, 1, 16, 0, 0, 0, 0, 0},
        {305, 33, 20, 1, 40, 2, 0, 0, 0}, {306, 50, 40, 16, 90, 2, 1, 0, 0},
    };
    static const uint32_t steps[][3] = {{1, 1, 1}, {1, 3, 2}, {2, 5, 7}};
    size_t i, j;
    uint32_t ch;
    for (i = 0; i < sizeof rs / sizeof rs[0]; i++)
        for (ch = 2; ch <= 4; ch++)
            for (j = 0; j < 3; j++) {
                erd_mesh *m = NULL, *d;
                erd_buffer b, p;
                erd_file_info fi;
                const char *diff;
                uint32_t st[3];
                memcpy(st, steps[j], sizeof st);
                if (rs[i].bits == 1)
                    st[0] = st[1] = st[2] = 1;
                ck_assert_status(tu_random_mesh(&rs[i], &m), ERD_OK);
                ck_assert_status(tu_colour_channels(m, ch, rs[i].seed + ch, st), ERD_OK);
                /* default options: each group's exact step is found */
                tu_encode(m, 0, &b);
                fi = inspect_ok(&b);
                ck_assert_uint_eq(fi.channels, ch);
                ck_assert_uint_eq(fi.version_minor, 2);
                ck_assert_uint_eq(fi.colour_tag, ch >= 3 ? 1 : 0);
                ck_assert_uint_ne(fi.chroma_value_step == 0, ch >= 3);
                ck_assert_uint_ne(fi.alpha_value_step == 0, ch % 2 == 0);
                ck_assert_uint_eq(fi.bytes_values,
                                  fi.bytes_values_channel[0] + fi.bytes_values_channel[1] +
                                      fi.bytes_values_channel[2] + fi.bytes_values_channel[3]);
                d = decode_ok(&b);
                diff = tu_mesh_diff(m, d);
                ck_assert_msg(diff == NULL, "recipe %zu, %u channels, steps %zu: %s", i, ch, j,
                              diff);
                erd_mesh_destroy(d);
                /* headerless */
                ck_assert_status(erd_buffer_init(&p, NULL), ERD_OK);
                ck_assert_status(erd_payload_encode(m, NULL, &p, NULL), ERD_OK);
                ck_assert_uint_eq(p.size + ERD_FILE_OVERHEAD, b.size);
                ck_assert_status(erd_payload_decode_channels(p.data, p.size, rs[i].width,
                                                             rs[i].height, rs[i].bits, ch,
                                                             NULL, NULL, &d, NULL),
                                 ERD_OK);
                diff = tu_mesh_diff(m, d);
                ck_assert_msg(diff == NULL, "payload: %s", diff);
                erd_mesh_destroy(d);
                d = NULL;
                /* the wrong channel count never crashes */
                if (erd_payload_decode(p.data, p.size, rs[i].width, rs[i].height, rs[i].bits,
                                       NULL, NULL, &d, NULL) == ERD_OK)
                    erd_mesh_destroy(d);
                erd_buffer_free(&p);
                erd_buffer_free(&b);
                erd_mesh_destroy(m);
            }
}
END_TEST

START_TEST(grey_files_are_unchanged_and_neutral_chroma_is_nearly_free)
{
    tu_mesh_recipe r = {311, 80, 60, 8, 300, 3, 1, 0, 0};
    erd_mesh *m = NULL, *c = NULL, *d;
    erd_buffer g, p, col;
    erd_file_info fi;
    const char *diff;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    tu_encode(m, 1, &g);
    /* a grey file: version 1.0, 1 channel, tag 0, and the payload alone
     * equals the file's */
    ck_assert_uint_eq(g.data[9], 0);
    ck_assert_uint_eq(g.data[20], 1);
    ck_assert_uint_eq(g.data[22], 0);
    ck_assert_status(erd_buffer_init(&p, NULL), ERD_OK);
    ck_assert_status(erd_payload_encode(m, NULL, &p, NULL), ERD_OK);
    ck_assert(p.size + ERD_FILE_OVERHEAD == g.size &&
              memcmp(p.data, g.data + 28, p.size) == 0);
    /* the colour mesh of the same grey: Co = Cg = 2^(bits-1) */
    ck_assert_status(erd_mesh_clone(m, &c), ERD_OK);
    ck_assert_status(erd_mesh_set_channels(c, 3), ERD_OK);
    tu_encode(c, 1, &col);
    fi = inspect_ok(&col);
    ck_assert_uint_eq(fi.chroma_value_step, 128);
    ck_assert_msg(col.size <= g.size + 8, "neutral chroma costs %zu bytes over grey %zu",
                  col.size - g.size, g.size);
    d = decode_ok(&col);
    diff = tu_mesh_diff(c, d);
    ck_assert_msg(diff == NULL, "%s", diff);
    erd_mesh_destroy(d);
    /* back to one channel: the grey file again, byte for byte */
    ck_assert_status(erd_mesh_set_channels(c, 1), ERD_OK);
    erd_buffer_free(&p);
    tu_encode(c, 1, &p);
    ck_assert(p.size == g.size && memcmp(p.data, g.data, g.size) == 0);
    erd_buffer_free(&p);
    erd_buffer_free(&col);
    erd_buffer_free(&g);
    erd_mesh_destroy(c);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(malformed_colour_headers_and_payloads_are_refused)
{
    tu_mesh_recipe r = {321, 30, 20, 8, 40, 2, 1, 0, 0};
    static const uint32_t steps[3] = {1, 2, 3};
    erd_mesh *m = NULL, *g = NULL, *d = NULL;
    erd_buffer b, gb, p;
    const size_t off2[2] = {20, 22};
    size_t n;
    uint8_t v2[2];
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    ck_assert_status(erd_mesh_clone(m, &g), ERD_OK);
    tu_encode(g, 1, &gb);
    ck_assert_status(tu_colour_channels(m, 3, 9, steps), ERD_OK);
    tu_encode(m, 0, &b);
    /* channel counts and tags: only 1/0, 2/0, 3/1, 4/1 */
    v2[0] = 5; v2[1] = 1;
    ck_assert_status(decode_patched(&b, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 0; v2[1] = 0;
    ck_assert_status(decode_patched(&b, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 3; v2[1] = 2;
    ck_assert_status(decode_patched(&b, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 3; v2[1] = 0;
    ck_assert_status(decode_patched(&b, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 1; v2[1] = 1;
    ck_assert_status(decode_patched(&gb, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 2; v2[1] = 1;
    ck_assert_status(decode_patched(&gb, off2, v2, 2), ERD_E_UNSUPPORTED);
    v2[0] = 4; v2[1] = 0;
    ck_assert_status(decode_patched(&b, off2, v2, 2), ERD_E_UNSUPPORTED);
    /* a grey payload read as colour, a colour one as grey or RGBA: a clean
     * error (or a mesh), never a crash */
    v2[0] = 3; v2[1] = 1;
    {
        erd_status st = decode_patched(&gb, off2, v2, 2);
        ck_assert(st == ERD_E_FORMAT || st == ERD_OK);
        v2[0] = 4;
        st = decode_patched(&b, off2, v2, 2);
        ck_assert(st == ERD_E_FORMAT || st == ERD_OK);
    }
    /* every truncation of the colour file is a format error; of the bare
     * payload too, or (the pad can happen to end a shorter stream exactly,
     * formats/erd.md 4.1: only a container's length and CRC are sure) a
     * mesh that renders */
    for (n = 0; n < b.size; n++) {
        ck_assert_status(erd_decode(b.data, n, NULL, NULL, &d, NULL), ERD_E_FORMAT);
        ck_assert_ptr_null(d);
    }
    ck_assert_status(erd_buffer_init(&p, NULL), ERD_OK);
    ck_assert_status(erd_payload_encode(m, NULL, &p, NULL), ERD_OK);
    for (n = 0; n < p.size; n++) {
        erd_status st = erd_payload_decode_channels(p.data, n, 30, 20, 8, 3, NULL, NULL, &d,
                                                    NULL);
        ck_assert_msg(st == ERD_E_FORMAT || st == ERD_OK, "cut to %zu of %zu: %s", n, p.size,
                      erd_status_name(st));
        if (st == ERD_OK) {
            erd_image *img = NULL;
            ck_assert_status(erd_mesh_render(d, &img), ERD_OK);
            erd_image_destroy(img);
            erd_mesh_destroy(d);
            d = NULL;
        }
        ck_assert_ptr_null(d);
    }
    ck_assert_status(erd_payload_decode_channels(p.data, p.size, 30, 20, 8, 5, NULL, NULL, &d,
                                                 NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_status(erd_payload_decode_channels(p.data, p.size, 30, 20, 8, 0, NULL, NULL, &d,
                                                 NULL),
                     ERD_E_INVALID_ARG);
    ck_assert_ptr_null(d);
    /* steps out of range */
    {
        erd_encode_options o;
        erd_buffer x;
        erd_encode_options_init(&o);
        o.chroma_value_step = 257;
        ck_assert_status(erd_buffer_init(&x, NULL), ERD_OK);
        ck_assert_status(erd_encode(m, &o, &x, NULL), ERD_E_INVALID_ARG);
        o.chroma_value_step = 0;
        o.alpha_value_step = 257;
        ck_assert_status(erd_encode(m, &o, &x, NULL), ERD_E_INVALID_ARG);
        ck_assert_uint_eq(x.size, 0);
        erd_buffer_free(&x);
    }
    erd_buffer_free(&p);
    erd_buffer_free(&b);
    erd_buffer_free(&gb);
    erd_mesh_destroy(g);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(colour_memory_estimate_is_checked_before_allocating)
{
    tu_mesh_recipe r = {331, 64, 64, 8, 400, 2, 1, 0, 0};
    static const uint32_t steps[3] = {1, 1, 1};
    erd_mesh *m = NULL, *d = NULL;
    erd_buffer b;
    erd_decode_limits l;
    erd_file_info fi;
    uint64_t grey;
    ck_assert_status(tu_random_mesh(&r, &m), ERD_OK);
    ck_assert_status(tu_colour_channels(m, 4, 1, steps), ERD_OK);
    tu_encode(m, 0, &b);
    fi = inspect_ok(&b);
    /* formats/erd.md 7: P + 64W + (320 + 64 (C - 1)) V */
    grey = 64 * 64 + 64 * 64 + 320ull * fi.vertices;
    erd_decode_limits_init(&l);
    l.max_memory = grey + 64ull * 3 * fi.vertices - 1;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_E_LIMIT);
    ck_assert_ptr_null(d);
    l.max_memory = grey + 64ull * 3 * fi.vertices;
    ck_assert_status(erd_decode(b.data, b.size, &l, NULL, &d, NULL), ERD_OK);
    erd_mesh_destroy(d);
    erd_buffer_free(&b);
    erd_mesh_destroy(m);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("codec");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 600);
    tcase_add_test(tc, round_trip_of_random_meshes_is_exact);
    tcase_add_test(tc, round_trip_of_dense_and_extreme_meshes);
    tcase_add_test(tc, quantised_values_reconstruct_as_specified);
    tcase_add_test(tc, headerless_payload_round_trips);
    tcase_add_test(tc, api_rejects_bad_arguments_and_keeps_outputs);
    tcase_add_test(tc, automatic_step_is_exact);
    tcase_add_test(tc, file_helpers_and_inspect);
    tcase_add_test(tc, round_trip_of_generated_meshes_of_committed_images);
    tcase_add_test(tc, chains_go_on_through_junctions);
    tcase_add_test(tc, predictor_is_the_specified_weighted_mean);
    tcase_add_test(tc, grid_meshes_are_stored_as_their_grid_and_keep_it);
    tcase_add_test(tc, golden_vectors_decode_to_their_hashes);
    tcase_add_test(tc, every_truncation_is_a_clean_error);
    tcase_add_test(tc, every_bit_flip_is_caught_by_the_crc_or_decodes_cleanly);
    tcase_add_test(tc, huge_claims_are_refused_before_allocating);
    tcase_add_test(tc, header_fields_are_validated);
    tcase_add_test(tc, colour_and_alpha_meshes_round_trip);
    tcase_add_test(tc, grey_files_are_unchanged_and_neutral_chroma_is_nearly_free);
    tcase_add_test(tc, malformed_colour_headers_and_payloads_are_refused);
    tcase_add_test(tc, colour_memory_estimate_is_checked_before_allocating);
    suite_add_tcase(s, tc);
    tu_add_image_test(tu_images_case(s), round_trip_of_generated_meshes_of_shared_images);
    return tu_run_suite(s);
}
