/* Colour meshes: the channels of a mesh, the colour transform, rendering,
 * fitting and generation of grey+alpha, RGB and RGBA images. */
#include <math.h>
#include <string.h>

#include "model/colour.h"
#include "testutil.h"

/* A smooth synthetic RGB(A) image with an edge: a disc of another colour
 * on a gradient; alpha (4 channels) is a sharp square mask, 2 channels are
 * grey and that mask. */
static erd_image *synth(uint32_t w, uint32_t h, uint32_t channels, uint32_t bits)
{
    erd_image *img;
    uint16_t *d;
    uint32_t x, y, maxv = (1u << bits) - 1u;
    ck_assert_status(erd_image_create(w, h, channels, bits, NULL, &img), ERD_OK);
    d = erd_image_data(img);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            double fx = (double)x / (w - 1), fy = (double)y / (h - 1);
            int disc = (fx - 0.45) * (fx - 0.45) + (fy - 0.5) * (fy - 0.5) < 0.09;
            double r = disc ? 0.85 : 0.2 + 0.5 * fx, g = disc ? 0.3 : 0.3 + 0.4 * fy;
            double b = disc ? 0.25 : 0.7 - 0.3 * fx;
            uint16_t *p = d + ((size_t)y * w + x) * channels;
            int mask = x >= w / 4 && x < 3 * w / 4 && y >= h / 5 && y < 4 * h / 5;
            if (channels <= 2) {
                p[0] = (uint16_t)lround((0.3 * r + 0.6 * g + 0.1 * b) * maxv);
                if (channels == 2)
                    p[1] = (uint16_t)(mask ? maxv : 0);
                continue;
            }
            p[0] = (uint16_t)lround(r * maxv);
            p[1] = (uint16_t)lround(g * maxv);
            p[2] = (uint16_t)lround(b * maxv);
            if (channels == 4)
                p[3] = (uint16_t)(mask ? maxv : 0);
        }
    return img;
}

/* The grey image as 3 equal channels. */
static erd_image *grey_as_rgb(const erd_image *grey)
{
    erd_image *img;
    uint32_t w = erd_image_width(grey), h = erd_image_height(grey), i, c;
    const uint16_t *s = erd_image_cdata(grey);
    ck_assert_status(erd_image_create(w, h, 3, erd_image_bits(grey), NULL, &img), ERD_OK);
    for (i = 0; i < w * h; i++)
        for (c = 0; c < 3; c++)
            erd_image_data(img)[3 * (size_t)i + c] = s[i];
    return img;
}

static int same_samples(const erd_image *a, const erd_image *b)
{
    size_t n = (size_t)erd_image_width(a) * erd_image_height(a) * erd_image_channels(a);
    return erd_image_channels(a) == erd_image_channels(b) &&
           erd_image_width(a) == erd_image_width(b) && erd_image_height(a) == erd_image_height(b) &&
           memcmp(erd_image_cdata(a), erd_image_cdata(b), n * sizeof(uint16_t)) == 0;
}

/* Forward then inverse is within one level of every 6-bit RGB triple (the
 * chroma planes hold halves and quarters rounded), and exact on grey, at
 * every depth. */
START_TEST(transform_round_trip)
{
    uint32_t bits;
    for (bits = 1; bits <= 16; bits++) {
        uint32_t maxv = (1u << bits) - 1u, n = 0, i;
        uint16_t px[3 * 64 * 64], planes[3 * 64 * 64], back[3 * 64 * 64];
        uint32_t lv = maxv < 15 ? maxv + 1 : 16, r, g, b;
        for (r = 0; r < lv; r++)
            for (g = 0; g < lv; g++)
                for (b = 0; b < lv; b++) {
                    if (n >= 64 * 64)
                        break;
                    px[3 * n] = (uint16_t)(r * maxv / (lv - 1 ? lv - 1 : 1));
                    px[3 * n + 1] = (uint16_t)(g * maxv / (lv - 1 ? lv - 1 : 1));
                    px[3 * n + 2] = (uint16_t)(b * maxv / (lv - 1 ? lv - 1 : 1));
                    n++;
                }
        erdp_colour_forward(px, n, 3, bits, planes);
        erdp_colour_inverse(planes, n, 3, bits, back);
        /* formats/raster.md 6, written out here: the library's vector path
         * must give exactly this */
        for (i = 0; i < n; i++) {
            int32_t h = 1 << (bits - 1), M = (int32_t)maxv, y = planes[i];
            int32_t u = planes[n + i] - h, v = planes[2 * n + i] - h, rgb[3], c;
            rgb[1] = y + v;
            rgb[0] = y - v + u;
            rgb[2] = y - v - u;
            for (c = 0; c < 3; c++) {
                int32_t e = rgb[c] < 0 ? 0 : rgb[c] > M ? M : rgb[c];
                ck_assert_msg(back[3 * i + c] == e, "bits %u pixel %u channel %d: %u, expected %d",
                              bits, i, c, back[3 * i + c], e);
            }
        }
        for (i = 0; i < 3 * n; i++) {
            int d = (int)back[i] - (int)px[i];
            ck_assert_msg(d >= -1 && d <= 1, "bits %u sample %u: %u -> %u", bits, i, px[i],
                          back[i]);
        }
        for (i = 0; i < n; i++) {
            ck_assert_uint_le(planes[i], maxv);
            ck_assert_uint_le(planes[n + i], maxv);
            ck_assert_uint_le(planes[2 * n + i], maxv);
            if (px[3 * i] == px[3 * i + 1] && px[3 * i + 1] == px[3 * i + 2]) {
                ck_assert_uint_eq(planes[n + i], 1u << (bits - 1));
                ck_assert_uint_eq(planes[2 * n + i], 1u << (bits - 1));
                ck_assert_uint_eq(back[3 * i], px[3 * i]);
            }
        }
    }
}
END_TEST

static erd_mesh *small_mesh(uint32_t channels)
{
    static const int32_t xy[] = {5, 5, 20, 6, 12, 17, 3, 14, 25, 18};
    static const uint32_t seg[] = {0, 1, 1, 4};
    erd_mesh_desc d;
    erd_mesh *m;
    erd_mesh_desc_init(&d);
    d.width = 30;
    d.height = 24;
    d.npoints = 5;
    d.xy = xy;
    d.nsegments = 2;
    d.segments = seg;
    d.channels = channels;
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_OK);
    return m;
}

START_TEST(channels_and_neutral_values)
{
    erd_mesh *m = small_mesh(1);
    uint32_t k, K = erd_mesh_wedge_count(m);
    uint16_t *v = malloc(K * sizeof *v);
    for (k = 0; k < K; k++)
        v[k] = (uint16_t)(10 + 7 * k);
    ck_assert_status(erd_mesh_set_wedge_values(m, v, K), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(m), 1);
    ck_assert_ptr_null(erd_mesh_channel_values(m, 1));
    ck_assert_status(erd_mesh_set_channels(m, 0), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_set_channels(m, 5), ERD_E_INVALID_ARG);
    ck_assert_uint_eq(erd_mesh_channels(m), 1);
    /* 1 -> 4: luma kept, chroma neutral, alpha opaque */
    ck_assert_status(erd_mesh_set_channels(m, 4), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(m), 4);
    for (k = 0; k < K; k++) {
        ck_assert_uint_eq(erd_mesh_channel_values(m, 0)[k], v[k]);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 1)[k], 128);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 2)[k], 128);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 3)[k], 255);
    }
    /* a channel's values are checked like wedge values */
    v[0] = 256;
    ck_assert_status(erd_mesh_set_channel_values(m, 2, v, K), ERD_E_INVALID_ARG);
    ck_assert_str_ne(erd_mesh_last_error(m), "");
    v[0] = 3;
    ck_assert_status(erd_mesh_set_channel_values(m, 4, v, K), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_set_channel_values(m, 3, v, K - 1), ERD_E_INVALID_ARG);
    ck_assert_status(erd_mesh_set_channel_values(m, 3, v, K), ERD_OK);
    /* 4 -> 2 keeps luma and alpha; 2 -> 3 drops alpha, chroma neutral */
    ck_assert_status(erd_mesh_set_channels(m, 2), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channel_values(m, 1)[0], 3);
    ck_assert_uint_eq(erd_mesh_channel_values(m, 0)[1], v[1]);
    ck_assert_status(erd_mesh_set_channels(m, 3), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channel_values(m, 1)[0], 128);
    ck_assert_uint_eq(erd_mesh_channel_values(m, 0)[1], v[1]);
    free(v);
    erd_mesh_destroy(m);
}
END_TEST

START_TEST(create_with_channel_values)
{
    static const int32_t xy[] = {4, 4, 9, 3};
    erd_mesh_desc d;
    erd_mesh *m, *c;
    uint16_t vals[3 * 5];
    uint32_t k;
    erd_mesh_desc_init(&d);
    ck_assert_uint_eq(d.channels, 1);
    d.width = 12;
    d.height = 8;
    d.npoints = 2;
    d.xy = xy;
    d.channels = 3;
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_OK);
    ck_assert_uint_eq(erd_mesh_wedge_count(m), 6); /* 4 corners + 2 points */
    erd_mesh_destroy(m);
    d.nvalues = 5; /* wrong count */
    d.values = vals;
    memset(vals, 0, sizeof vals);
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_E_INVALID_ARG);
    d.npoints = 1;
    for (k = 0; k < 15; k++)
        vals[k] = (uint16_t)(k * 10);
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_OK);
    for (k = 0; k < 5; k++) {
        ck_assert_uint_eq(erd_mesh_channel_values(m, 0)[k], k * 10);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 2)[k], (10 + k) * 10);
    }
    ck_assert_status(erd_mesh_clone(m, &c), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(c), 3);
    ck_assert_mem_eq(erd_mesh_channel_values(c, 1), erd_mesh_channel_values(m, 1), 10);
    erd_mesh_destroy(c);
    erd_mesh_destroy(m);
    d.channels = 0;
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_E_INVALID_ARG);
    d.channels = 5;
    ck_assert_status(erd_mesh_create(&d, NULL, &m, NULL), ERD_E_INVALID_ARG);
}
END_TEST

/* Every channel is the grey model of its plane, and the colour image is
 * the inverse transform of those planes, pixel by pixel. */
START_TEST(render_is_planes_then_inverse)
{
    uint32_t nch;
    for (nch = 2; nch <= 4; nch++) {
        erd_mesh *m = small_mesh(nch), *g = small_mesh(1);
        erd_image *img, *plane, *scaled;
        uint32_t K = erd_mesh_wedge_count(m), k, c, i, npix = 30 * 24;
        uint16_t *v = malloc(K * sizeof *v), *planes = malloc((size_t)nch * npix * 2);
        uint16_t *expect = malloc((size_t)nch * npix * 2);
        uint64_t seed = nch, se, se2 = 0;
        for (c = 0; c < nch; c++) {
            for (k = 0; k < K; k++)
                v[k] = (uint16_t)tu_rand_below(&seed, 256);
            ck_assert_status(erd_mesh_set_channel_values(m, c, v, K), ERD_OK);
            ck_assert_status(erd_mesh_set_wedge_values(g, v, K), ERD_OK);
            ck_assert_status(erd_mesh_render(g, &plane), ERD_OK);
            memcpy(planes + (size_t)c * npix, erd_image_cdata(plane), npix * 2);
            erd_image_destroy(plane);
        }
        erdp_colour_inverse(planes, npix, nch, 8, expect);
        ck_assert_status(erd_mesh_render(m, &img), ERD_OK);
        ck_assert_uint_eq(erd_image_channels(img), nch);
        ck_assert_mem_eq(erd_image_cdata(img), expect, (size_t)nch * npix * 2);
        /* render_scaled at the mesh's own size is render */
        ck_assert_status(erd_mesh_render_scaled(m, 30, 24, &scaled), ERD_OK);
        ck_assert(same_samples(img, scaled));
        erd_image_destroy(scaled);
        ck_assert_status(erd_mesh_render_scaled(m, 61, 13, &scaled), ERD_OK);
        ck_assert_uint_eq(erd_image_channels(scaled), nch);
        erd_image_destroy(scaled);
        /* the error of the colour model counts every sample */
        ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
        ck_assert_uint_eq(se, 0);
        erd_image_data(img)[5] ^= 3;
        erd_image_data(img)[nch * 100 + nch - 1] ^= 1;
        for (i = 0; i < nch * npix; i++) {
            int64_t dd = (int64_t)erd_image_cdata(img)[i] - expect[i];
            se2 += (uint64_t)(dd * dd);
        }
        ck_assert_status(erd_mesh_squared_error(m, img, &se), ERD_OK);
        ck_assert_uint_eq(se, se2);
        /* a grey image does not fit a colour mesh */
        ck_assert_status(erd_mesh_render_into(m, NULL), ERD_E_INVALID_ARG);
        ck_assert_status(erd_image_create(30, 24, 1, 8, NULL, &plane), ERD_OK);
        ck_assert_status(erd_mesh_render_into(m, plane), ERD_E_INVALID_ARG);
        ck_assert_status(erd_mesh_squared_error(m, plane, &se), ERD_E_INVALID_ARG);
        ck_assert_status(erd_mesh_fit(m, plane, NULL), ERD_E_INVALID_ARG);
        ck_assert_status(erd_mesh_render_continuous(m, NULL, &scaled), ERD_E_UNSUPPORTED);
        erd_image_destroy(plane);
        erd_image_destroy(img);
        free(v);
        free(planes);
        free(expect);
        erd_mesh_destroy(m);
        erd_mesh_destroy(g);
    }
}
END_TEST

/* A colour image whose channels are equal fits to the grey values with
 * neutral chroma, and renders the grey image in every channel. */
START_TEST(fit_of_grey_as_rgb)
{
    erd_image *grey = synth(30, 24, 1, 8), *rgb = grey_as_rgb(grey), *rg, *rc;
    erd_mesh *g = small_mesh(1), *c = small_mesh(3);
    uint32_t K = erd_mesh_wedge_count(g), k, i;
    double pg, pc;
    ck_assert_status(erd_mesh_fit(g, grey, NULL), ERD_OK);
    ck_assert_status(erd_mesh_fit(c, rgb, NULL), ERD_OK);
    for (k = 0; k < K; k++) {
        ck_assert_uint_eq(erd_mesh_channel_values(c, 0)[k], erd_mesh_wedge_values(g)[k]);
        ck_assert_uint_eq(erd_mesh_channel_values(c, 1)[k], 128);
        ck_assert_uint_eq(erd_mesh_channel_values(c, 2)[k], 128);
    }
    ck_assert_status(erd_mesh_render(g, &rg), ERD_OK);
    ck_assert_status(erd_mesh_render(c, &rc), ERD_OK);
    for (i = 0; i < 30 * 24; i++) {
        ck_assert_uint_eq(erd_image_cdata(rc)[3 * i], erd_image_cdata(rg)[i]);
        ck_assert_uint_eq(erd_image_cdata(rc)[3 * i + 2], erd_image_cdata(rg)[i]);
    }
    ck_assert_status(erd_mesh_psnr(g, grey, &pg), ERD_OK);
    ck_assert_status(erd_mesh_psnr(c, rgb, &pc), ERD_OK);
    ck_assert_double_eq_tol(pg, pc, 1e-9);
    erd_image_destroy(rg);
    erd_image_destroy(rc);
    erd_image_destroy(grey);
    erd_image_destroy(rgb);
    erd_mesh_destroy(g);
    erd_mesh_destroy(c);
}
END_TEST

/* The chroma grid step applies to Co and Cg only; a failed fit (a bad
 * step) changes nothing. */
START_TEST(fit_chroma_step)
{
    erd_image *rgb = synth(30, 24, 3, 8);
    erd_mesh *m = small_mesh(3);
    erd_fit_options fo;
    erd_fit_report rep;
    uint32_t K = erd_mesh_wedge_count(m), k;
    uint16_t before[64];
    erd_fit_options_init(&fo);
    ck_assert_uint_eq(fo.chroma_value_step, 0);
    fo.value_step = 3;
    fo.chroma_value_step = 8;
    erd_fit_report_init(&rep);
    ck_assert_status(erd_mesh_fit_report(m, rgb, &fo, &rep), ERD_OK);
    for (k = 0; k < K; k++) {
        uint16_t y = erd_mesh_channel_values(m, 0)[k];
        ck_assert_msg(y % 3 == 0 || y == 255, "luma %u off the grid", y);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 1)[k] % 8, 0);
        ck_assert_uint_eq(erd_mesh_channel_values(m, 2)[k] % 8, 0);
    }
    ck_assert_uint_gt(rep.se_final, 0);
    ck_assert(K <= 64);
    memcpy(before, erd_mesh_channel_values(m, 1), K * 2);
    fo.chroma_value_step = 257;
    ck_assert_status(erd_mesh_fit(m, rgb, &fo), ERD_E_INVALID_ARG);
    ck_assert_mem_eq(before, erd_mesh_channel_values(m, 1), K * 2);
    erd_image_destroy(rgb);
    erd_mesh_destroy(m);
}
END_TEST

/* Generation: grey given as RGB has the grey mesh's geometry and luma, with
 * neutral chroma; a colour image gets a colour mesh close to its colours. */
START_TEST(generate_grey_as_rgb)
{
    erd_image *grey = synth(48, 40, 1, 8), *rgb = grey_as_rgb(grey);
    erd_generate_options o;
    erd_mesh *g, *c;
    uint32_t v, K;
    erd_generate_options_init_codec(&o);
    o.density = 0.06;
    ck_assert_status(erd_generate(grey, &o, &g, NULL), ERD_OK);
    ck_assert_status(erd_generate(rgb, &o, &c, NULL), ERD_OK);
    ck_assert_uint_eq(erd_mesh_channels(c), 3);
    ck_assert_uint_eq(erd_mesh_vertex_count(c), erd_mesh_vertex_count(g));
    ck_assert_uint_eq(erd_mesh_constrained_edge_count(c), erd_mesh_constrained_edge_count(g));
    for (v = 0; v < erd_mesh_vertex_count(g); v++) {
        int32_t x0, y0, x1, y1;
        erd_mesh_vertex(g, v, &x0, &y0);
        erd_mesh_vertex(c, v, &x1, &y1);
        ck_assert(x0 == x1 && y0 == y1);
    }
    K = erd_mesh_wedge_count(g);
    ck_assert_mem_eq(erd_mesh_channel_values(c, 0), erd_mesh_wedge_values(g), K * 2);
    for (v = 0; v < K; v++) {
        ck_assert_uint_eq(erd_mesh_channel_values(c, 1)[v], 128);
        ck_assert_uint_eq(erd_mesh_channel_values(c, 2)[v], 128);
    }
    erd_mesh_destroy(g);
    erd_mesh_destroy(c);
    erd_image_destroy(grey);
    erd_image_destroy(rgb);
}
END_TEST

START_TEST(generate_colour_and_alpha)
{
    uint32_t nch;
    for (nch = 2; nch <= 4; nch++) {
        erd_image *img = synth(64, 48, nch, 8), *out;
        erd_generate_options o;
        erd_image_metrics im;
        erd_mesh *m;
        erd_generate_options_init(&o);
        o.density = 0.05;
        ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
        ck_assert_uint_eq(erd_mesh_channels(m), nch);
        ck_assert_uint_gt(erd_mesh_constrained_edge_count(m), 0);
        ck_assert_status(erd_mesh_render(m, &out), ERD_OK);
        erd_image_metrics_init(&im);
        ck_assert_status(erd_image_compare(img, out, &im, NULL), ERD_OK);
        /* the synthetic image is piecewise smooth: every channel fits well,
         * the alpha mask's edges included */
        ck_assert_msg(im.psnr > 30.0, "%u channels: PSNR %.2f", nch, im.psnr);
        ck_assert_msg(im.channel_psnr[nch - 1] > 25.0, "%u channels: last channel %.2f dB", nch,
                      im.channel_psnr[nch - 1]);
        erd_image_destroy(out);
        erd_image_destroy(img);
        erd_mesh_destroy(m);
    }
}
END_TEST

/* An edge between two colours of the same luma is invisible in the
 * geometry plane: only the colour gradient finds it. */
START_TEST(isoluminant_edge)
{
    erd_image *img;
    erd_generate_options o;
    erd_mesh *m;
    uint32_t x, y, with, without;
    ck_assert_status(erd_image_create(48, 40, 3, 8, NULL, &img), ERD_OK);
    for (y = 0; y < 40; y++)
        for (x = 0; x < 48; x++) {
            uint16_t *p = erd_image_data(img) + 3 * ((size_t)y * 48 + x);
            /* Y = (R + 2G + B) / 4 = 120 on both sides */
            int left = x * 3 < 48 + y;
            p[0] = (uint16_t)(left ? 200 : 40);
            p[1] = 120;
            p[2] = (uint16_t)(left ? 40 : 200);
        }
    erd_generate_options_init(&o);
    o.density = 0.05;
    tu_set_option(&o, "colour_edges", 1);
    ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
    with = erd_mesh_constrained_edge_count(m);
    erd_mesh_destroy(m);
    tu_set_option(&o, "colour_edges", 0);
    ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
    without = erd_mesh_constrained_edge_count(m);
    erd_mesh_destroy(m);
    ck_assert_msg(with > 0 && without == 0, "constrained edges: %u with colour edges, %u without",
                  with, without);
    erd_image_destroy(img);
}
END_TEST

/* Colour that luma does not see (a chroma blob on constant luma): greedy
 * insertion that follows every channel's error puts points there and fits
 * the colour far better than greedy insertion on luma alone. */
START_TEST(greedy_follows_colour)
{
    erd_image *img;
    erd_generate_options o;
    erd_mesh *m;
    double p_colour, p_luma;
    uint32_t x, y;
    ck_assert_status(erd_image_create(64, 48, 3, 8, NULL, &img), ERD_OK);
    for (y = 0; y < 48; y++)
        for (x = 0; x < 64; x++) {
            double fx = x / 63.0 - 0.6, fy = y / 47.0 - 0.4;
            double blob = 90.0 * exp(-(fx * fx + fy * fy) * 30.0);
            uint16_t *p = erd_image_data(img) + 3 * ((size_t)y * 64 + x);
            /* R + 2G + B constant: luma 128 everywhere */
            p[0] = (uint16_t)lround(128 + blob);
            p[1] = 128;
            p[2] = (uint16_t)lround(128 - blob);
        }
    erd_generate_options_init(&o);
    o.points = 40;
    tu_set_option(&o, "point_selection", 2);
    ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
    ck_assert_status(erd_mesh_psnr(m, img, &p_colour), ERD_OK);
    erd_mesh_destroy(m);
    tu_set_option(&o, "greedy_colour", 0);
    ck_assert_status(erd_generate(img, &o, &m, NULL), ERD_OK);
    ck_assert_status(erd_mesh_psnr(m, img, &p_luma), ERD_OK);
    erd_mesh_destroy(m);
    ck_assert_msg(p_colour > p_luma + 3.0, "RGB PSNR %.2f dB following colour, %.2f on luma",
                  p_colour, p_luma);
    erd_image_destroy(img);
}
END_TEST

/* A smooth image whose error-diffusion file is far smaller than the greedy
 * one at a coarse value step: the codec's per-byte comparison probes error
 * diffusion at larger sizes, and once asked for every pixel (which the
 * dither cannot make) and failed the whole call. */
START_TEST(codec_choice_on_a_smooth_image)
{
    erd_image *img;
    erd_generate_options o;
    erd_mesh *m;
    erd_error err;
    uint32_t x, y, step, grey;
    for (grey = 0; grey <= 1; grey++) {
        ck_assert_status(erd_image_create(64, 48, 3, 8, NULL, &img), ERD_OK);
        for (y = 0; y < 48; y++)
            for (x = 0; x < 64; x++) {
                double fx = x / 63.0, fy = y / 47.0;
                double blob = exp(-((fx - 0.6) * (fx - 0.6) + (fy - 0.4) * (fy - 0.4)) * 8);
                uint16_t *p = erd_image_data(img) + 3 * ((size_t)y * 64 + x);
                p[0] = (uint16_t)lround(255 * (0.2 + 0.6 * fx));
                p[1] = (uint16_t)lround(255 * (0.1 + 0.5 * fy + 0.3 * blob));
                p[2] = (uint16_t)lround(255 * (0.8 - 0.5 * fx * fy));
            }
        if (grey) { /* its luma, as erd-encode --grey */
            erd_image *g;
            erd_buffer b;
            erd_read_options ro;
            erd_buffer_init(&b, NULL);
            ck_assert_status(erd_image_write_buffer(img, ERD_FORMAT_PPM, &b, NULL), ERD_OK);
            erd_read_options_init(&ro);
            ro.flags = ERD_READ_TO_GREY;
            ck_assert_status(erd_image_read_memory(b.data, b.size, &ro, &g, NULL), ERD_OK);
            erd_buffer_free(&b);
            erd_image_destroy(img);
            img = g;
        }
        for (step = 4; step <= 32; step *= 2) {
            erd_generate_options_init_codec(&o);
            o.density = 0.05;
            o.value_step = step;
            err.message[0] = '\0';
            ck_assert_msg(erd_generate(img, &o, &m, &err) == ERD_OK, "%s, step %u: %s",
                          grey ? "grey" : "RGB", step, err.message);
            erd_mesh_destroy(m);
        }
        erd_image_destroy(img);
    }
}
END_TEST

static Suite *colour_suite(void)
{
    Suite *s = suite_create("colour");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, transform_round_trip);
    tcase_add_test(tc, channels_and_neutral_values);
    tcase_add_test(tc, create_with_channel_values);
    tcase_add_test(tc, render_is_planes_then_inverse);
    tcase_add_test(tc, fit_of_grey_as_rgb);
    tcase_add_test(tc, fit_chroma_step);
    tcase_add_test(tc, generate_grey_as_rgb);
    tcase_add_test(tc, generate_colour_and_alpha);
    tcase_add_test(tc, isoluminant_edge);
    tcase_add_test(tc, codec_choice_on_a_smooth_image);
    tcase_add_test(tc, greedy_follows_colour);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return tu_run_suite(colour_suite());
}
