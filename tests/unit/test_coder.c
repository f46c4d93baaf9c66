/* The .erd entropy-coding layer: CRC-32, the binary arithmetic coder, the
 * integer binarisations and the polyline ring geometry. */
#include <string.h>

#include "codec/binarise.h"
#include "codec/crc32.h"
#include "codec/contexts.h"
#include "encode/range_encoder.h"
#include "testutil.h"
#include "util/util.h"

START_TEST(crc32_check_value_and_bitwise_reference)
{
    static const char check[] = "123456789";
    uint8_t buf[300];
    uint64_t rng = 7;
    size_t i, n;
    ck_assert_uint_eq(erdp_crc32(0, check, 9), 0xCBF43926u);
    ck_assert_uint_eq(tu_crc32(check, 9), 0xCBF43926u); /* the reference itself */
    ck_assert_uint_eq(erdp_crc32(0, NULL, 0), 0u);
    for (i = 0; i < sizeof buf; i++)
        buf[i] = (uint8_t)tu_rand(&rng);
    for (n = 0; n <= sizeof buf; n += 37) {
        /* The bit-by-bit reference of the same CRC. */
        uint32_t ref = tu_crc32(buf, n);
        ck_assert_uint_eq(erdp_crc32(0, buf, n), ref);
        /* Continuation equals one pass. */
        ck_assert_uint_eq(erdp_crc32(erdp_crc32(0, buf, n / 2), buf + n / 2, n - n / 2), ref);
    }
}
END_TEST

/* Random decisions with random skew through 8 contexts, plus bypass bits. */
static void coder_roundtrip(uint64_t seed, size_t count, unsigned skew)
{
    erdp_bit em[8], dm[8];
    erd_buffer b;
    erdp_rc_enc e;
    erdp_rc_dec d;
    uint8_t *bits = malloc(count + 1), *kinds = malloc(count + 1);
    uint64_t rng = seed;
    size_t i;
    ck_assert_ptr_nonnull(bits);
    ck_assert_ptr_nonnull(kinds);
    erdp_bits_init(em, 8);
    erdp_bits_init(dm, 8);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erdp_rc_enc_init(&e, &b);
    for (i = 0; i < count; i++) {
        kinds[i] = (uint8_t)tu_rand_below(&rng, 9);
        /* Context k emits 1 with probability about k/(8+skew). */
        bits[i] = (uint8_t)(tu_rand_below(&rng, 8 + skew) < kinds[i]);
        if (kinds[i] == 8)
            erdp_rc_put_bypass(&e, bits[i]);
        else
            erdp_rc_put(&e, &em[kinds[i]], bits[i]);
    }
    ck_assert_status(erdp_rc_enc_finish(&e), ERD_OK);
    ck_assert_uint_ge(b.size, 1);
    erdp_rc_dec_init(&d, b.data, b.size);
    for (i = 0; i < count; i++) {
        int bit = kinds[i] == 8 ? erdp_rc_get_bypass(&d) : erdp_rc_get(&d, &dm[kinds[i]]);
        ck_assert_msg(bit == bits[i], "decision %zu of %zu differs (seed %llu)", i, count,
                      (unsigned long long)seed);
    }
    ck_assert_msg(erdp_rc_dec_exact(&d), "decoder read %zu bytes of a %zu-byte stream",
                  d.pos, b.size);
    ck_assert(!erdp_rc_dec_overrun(&d));
    for (i = 0; i < 8; i++)
        ck_assert_uint_eq(em[i].p, dm[i].p);
    erd_buffer_free(&b);
    free(bits);
    free(kinds);
}

START_TEST(coder_round_trips_random_decisions)
{
    uint64_t s;
    for (s = 1; s <= 40; s++)
        coder_roundtrip(s, (size_t)(s * s * 37), (unsigned)(s % 5) * 40);
    coder_roundtrip(99, 0, 0);
    coder_roundtrip(100, 1, 0);
}
END_TEST

START_TEST(coder_compresses_skewed_and_saturated_contexts)
{
    erdp_bit m, dm;
    erd_buffer b;
    erdp_rc_enc e;
    erdp_rc_dec d;
    int i;
    erdp_bits_init(&m, 1);
    erdp_bits_init(&dm, 1);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erdp_rc_enc_init(&e, &b);
    /* 100000 zeros then one 1 then zeros: p saturates near 0 and stays valid. */
    for (i = 0; i < 200001; i++)
        erdp_rc_put(&e, &m, i == 100000);
    ck_assert_uint_ge(m.p, 1);
    ck_assert_status(erdp_rc_enc_finish(&e), ERD_OK);
    ck_assert_msg(b.size < 400, "200001 skewed decisions took %zu bytes", b.size);
    erdp_rc_dec_init(&d, b.data, b.size);
    for (i = 0; i < 200001; i++)
        ck_assert_int_eq(erdp_rc_get(&d, &dm), i == 100000);
    ck_assert(erdp_rc_dec_exact(&d));
    /* The same stream with a byte missing or a byte extra is not exact. */
    erdp_bits_init(&dm, 1);
    erdp_rc_dec_init(&d, b.data, b.size - 1);
    for (i = 0; i < 200001; i++)
        (void)erdp_rc_get(&d, &dm);
    ck_assert(!erdp_rc_dec_exact(&d));
    erd_buffer_free(&b);
}
END_TEST

START_TEST(exp_golomb_and_signed_round_trip_and_bounds)
{
    static const uint32_t vals[] = {0, 1, 2, 3, 6, 7, 8, 255, 256, 65535, 1u << 20,
                                    (1u << 31) - 1, 1u << 31, UINT32_MAX - 1, UINT32_MAX};
    static const int32_t res[] = {0, 1, -1, 2, -2, 100, -100, 65535, -65535};
    size_t n = sizeof vals / sizeof vals[0], i;
    erdp_eg em, dm;
    erdp_signed es, ds;
    erd_buffer b;
    erdp_rc_enc e;
    erdp_rc_dec d;
    uint32_t v;
    int32_t r;
    erdp_eg_init(&em);
    erdp_eg_init(&dm);
    erdp_signed_init(&es);
    erdp_signed_init(&ds);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erdp_rc_enc_init(&e, &b);
    for (i = 0; i < n; i++)
        erdp_put_eg(&e, &em, vals[i]);
    for (i = 0; i < sizeof res / sizeof res[0]; i++)
        erdp_put_signed(&e, &es, res[i]);
    erdp_put_bits(&e, 0xABCDu, 16);
    erdp_put_eg(&e, &em, 1000); /* decoded below with max 999: refused */
    ck_assert_status(erdp_rc_enc_finish(&e), ERD_OK);
    erdp_rc_dec_init(&d, b.data, b.size);
    for (i = 0; i < n; i++) {
        ck_assert_int_eq(erdp_get_eg(&d, &dm, UINT32_MAX, &v), 0);
        ck_assert_uint_eq(v, vals[i]);
    }
    for (i = 0; i < sizeof res / sizeof res[0]; i++) {
        ck_assert_int_eq(erdp_get_signed(&d, &ds, -65535, 65535, &r), 0);
        ck_assert_int_eq(r, res[i]);
    }
    ck_assert_uint_eq(erdp_get_bits(&d, 16), 0xABCDu);
    ck_assert_int_eq(erdp_get_eg(&d, &dm, 999, &v), -1);
    erd_buffer_free(&b);
    ck_assert_uint_eq(erdp_bit_width(0), 0);
    ck_assert_uint_eq(erdp_bit_width(1), 1);
    ck_assert_uint_eq(erdp_bit_width(255), 8);
    ck_assert_uint_eq(erdp_bit_width(UINT32_MAX), 32);
}
END_TEST

START_TEST(signed_residual_outside_range_is_refused)
{
    erdp_signed es, ds;
    erd_buffer b;
    erdp_rc_enc e;
    erdp_rc_dec d;
    int32_t r;
    erdp_signed_init(&es);
    erdp_signed_init(&ds);
    ck_assert_status(erd_buffer_init(&b, NULL), ERD_OK);
    erdp_rc_enc_init(&e, &b);
    erdp_put_signed(&e, &es, -5);
    ck_assert_status(erdp_rc_enc_finish(&e), ERD_OK);
    erdp_rc_dec_init(&d, b.data, b.size);
    ck_assert_int_eq(erdp_get_signed(&d, &ds, -4, 10, &r), -1);
    erdp_signed_init(&ds);
    erdp_rc_dec_init(&d, b.data, b.size);
    ck_assert_int_eq(erdp_get_signed(&d, &ds, 0, 10, &r), -1);
    erd_buffer_free(&b);
}
END_TEST

START_TEST(ring_positions_are_a_bijection_and_predictions_lie_on_the_ring)
{
    uint32_t len, r;
    for (len = 1; len <= 40; len++) {
        uint32_t n = 8 * len;
        uint8_t seen[8 * 40];
        memset(seen, 0, sizeof seen);
        for (r = 0; r < n; r++) {
            int32_t dx, dy;
            erdp_ring_point(len, r, &dx, &dy);
            ck_assert_int_eq(abs(dx) > abs(dy) ? abs(dx) : abs(dy), (int32_t)len);
            ck_assert_uint_eq(erdp_ring_index(dx, dy, len), r);
            ck_assert(!seen[r]);
            seen[r] = 1;
        }
        for (r = 0; r < n; r++) {
            uint32_t p = (r * 7 + 3) % n;
            int32_t off = erdp_ring_offset(r, p, n);
            ck_assert_int_le(off, (int32_t)(n / 2));
            ck_assert_int_ge(off, -(int32_t)(n / 2 - 1));
            ck_assert_uint_eq(erdp_ring_apply(p, off, n), r);
        }
    }
    /* Straight continuation predicts offset 0; (0,0) (chain start) predicts +y. */
    ck_assert_uint_eq(erdp_ring_predict(3, -2, 6), erdp_ring_index(6, -4, 6));
    ck_assert_uint_eq(erdp_ring_predict(-1, 1, 5), erdp_ring_index(-5, 5, 5));
    ck_assert_uint_eq(erdp_ring_predict(0, 0, 2), erdp_ring_index(0, 2, 2));
    ck_assert_uint_eq(erdp_ring_predict(65535, 1, 65535), erdp_ring_index(65535, 1, 65535));
    /* Ring-offset length classes of formats/erd.md §5.2: 1, 2, 3..4, 5..8, 9+. */
    {
        static const struct { uint32_t len; int cls; } rc[] = {
            {1, 0}, {2, 1}, {3, 2}, {4, 2}, {5, 3}, {8, 3}, {9, 4}, {65535, 4}};
        size_t k;
        for (k = 0; k < sizeof rc / sizeof rc[0]; k++)
            ck_assert_msg(erdp_ring_class(rc[k].len) == rc[k].cls,
                          "ringclass(%u) = %d, spec says %d", (unsigned)rc[k].len,
                          erdp_ring_class(rc[k].len), rc[k].cls);
        ck_assert_int_eq(ERDP_RING_CLASSES, 5);
    }
}
END_TEST

START_TEST(near_marking_respects_its_budget)
{
    uint8_t map[20 * 10];
    uint64_t budget = 10;
    size_t i, marked = 0;
    memset(map, 0, sizeof map);
    erdp_mark_near(map, 20, 10, 0, 0, 19, 9, &budget); /* needs 20 steps: refused */
    ck_assert_uint_eq(budget, 0);
    for (i = 0; i < sizeof map; i++)
        marked += map[i] != 0;
    ck_assert_uint_eq(marked, 0);
    budget = 100;
    erdp_mark_near(map, 20, 10, 0, 0, 19, 9, &budget);
    ck_assert_uint_eq(budget, 80);
    ck_assert(map[0] & ERDP_SITE_NEAR);
    ck_assert(map[9 * 20 + 19] & ERDP_SITE_NEAR);
    ck_assert(!(map[9 * 20 + 0] & ERDP_SITE_NEAR));
    ck_assert(map[0] & ERDP_SITE_NEAR1);
    /* (0, 4) is 3 from the nearest point (3, 1): within 5, not within 2. */
    ck_assert(map[4 * 20 + 0] & ERDP_SITE_NEAR);
    ck_assert(!(map[4 * 20 + 0] & ERDP_SITE_NEAR1));
}
END_TEST

/* Reference for the near marking: the full squares of both radii around
 * every point ax + round(dx * i / L), halves away from zero, i = 0..L. */
static int32_t ref_scale(int32_t a, int32_t i, int32_t len)
{
    int32_t m = a < 0 ? -a : a, q = (2 * m * i + len) / (2 * len);
    return a < 0 ? -q : q;
}

static void ref_mark(uint8_t *map, int32_t w, int32_t h, int32_t ax, int32_t ay, int32_t bx,
                     int32_t by)
{
    int32_t dx = bx - ax, dy = by - ay, adx = dx < 0 ? -dx : dx, ady = dy < 0 ? -dy : dy;
    int32_t len = adx > ady ? adx : ady, i, x, y;
    for (i = 0; i <= len; i++) {
        int32_t cx = ax + (len ? ref_scale(dx, i, len) : 0);
        int32_t cy = ay + (len ? ref_scale(dy, i, len) : 0);
        for (y = cy - ERDP_NEAR_RADIUS; y <= cy + ERDP_NEAR_RADIUS; y++)
            for (x = cx - ERDP_NEAR_RADIUS; x <= cx + ERDP_NEAR_RADIUS; x++)
                if (x >= 0 && y >= 0 && x < w && y < h) {
                    map[y * w + x] |= ERDP_SITE_NEAR;
                    if (x - cx <= ERDP_NEAR1_RADIUS && cx - x <= ERDP_NEAR1_RADIUS &&
                        y - cy <= ERDP_NEAR1_RADIUS && cy - y <= ERDP_NEAR1_RADIUS)
                        map[y * w + x] |= ERDP_SITE_NEAR1;
                }
    }
}

START_TEST(near_marking_equals_the_union_of_squares)
{
    enum { W = 23, H = 17 };
    uint8_t got[W * H], want[W * H];
    uint64_t rng = 606;
    int k, i;
    for (k = 0; k < 2000; k++) {
        int32_t ax = (int32_t)(tu_rand(&rng) % W), ay = (int32_t)(tu_rand(&rng) % H);
        int32_t bx = (int32_t)(tu_rand(&rng) % W), by = (int32_t)(tu_rand(&rng) % H);
        uint64_t budget = 1000;
        memset(got, 0, sizeof got);
        memset(want, 0, sizeof want);
        erdp_mark_near(got, W, H, ax, ay, bx, by, &budget);
        ref_mark(want, W, H, ax, ay, bx, by);
        for (i = 0; i < W * H; i++)
            ck_assert_msg(got[i] == want[i],
                          "segment (%d,%d)-(%d,%d): site (%d,%d) marked %d, expected %d",
                          (int)ax, (int)ay, (int)bx, (int)by, i % W, i / W, (int)got[i],
                          (int)want[i]);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("coder");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, crc32_check_value_and_bitwise_reference);
    tcase_add_test(tc, coder_round_trips_random_decisions);
    tcase_add_test(tc, coder_compresses_skewed_and_saturated_contexts);
    tcase_add_test(tc, exp_golomb_and_signed_round_trip_and_bounds);
    tcase_add_test(tc, signed_residual_outside_range_is_refused);
    tcase_add_test(tc, ring_positions_are_a_bijection_and_predictions_lie_on_the_ring);
    tcase_add_test(tc, near_marking_respects_its_budget);
    tcase_add_test(tc, near_marking_equals_the_union_of_squares);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
