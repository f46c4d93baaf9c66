/* Image metrics: exact integer squared errors (all samples, each channel,
 * the luma), then MSE and PSNR from them. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "image/image_io.h"

void erd_image_metrics_init(erd_image_metrics *metrics)
{
    if (metrics == NULL)
        return;
    memset(metrics, 0, sizeof *metrics);
    metrics->size = sizeof *metrics;
}

/* Each term is below 2^32 and a count below 2^34, so only an image of tens
 * of gigabytes at near-maximal error could overflow uint64: saturate. */
static void add_square(uint64_t *se, uint32_t d)
{
    uint64_t sq = (uint64_t)d * d;
    *se = *se > UINT64_MAX - sq ? UINT64_MAX : *se + sq;
}

static uint32_t abs_diff(uint32_t a, uint32_t b)
{
    return a > b ? a - b : b - a;
}

static double psnr_of(double mse, double peak)
{
    return mse == 0.0 ? (double)INFINITY : 10.0 * log10(peak * peak / mse);
}

/* The grey of pixel p: BT.709 luma of RGB, else the first channel. */
static uint32_t luma_at(const erd_image *img, size_t p)
{
    const uint16_t *s = img->data + p * img->channels;
    return img->channels >= 3 ? erdp_luma709(s[0], s[1], s[2]) : s[0];
}

erd_status erd_image_compare(const erd_image *reference, const erd_image *test,
                             erd_image_metrics *metrics, erd_error *err)
{
    const erd_image *a = reference, *b = test;
    erd_image_metrics m;
    uint64_t se = 0, cse[ERD_IMAGE_MAX_CHANNELS] = {0, 0, 0, 0}, lse = 0, colour_se = 0;
    uint32_t maxerr = 0, d, c, ncolour;
    size_t i, p, n, npix;
    double peak;

    if (a == NULL || b == NULL || metrics == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL image or metrics");
    if (metrics->size < offsetof(erd_image_metrics, channel_mse)) /* the 0.1 layout */
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "erd_image_metrics.size is %zu; call erd_image_metrics_init()",
                         metrics->size);
    if (a->width != b->width || a->height != b->height)
        return erdp_fail(err, ERD_E_INVALID_ARG, "sizes differ: %ux%u and %ux%u", a->width,
                         a->height, b->width, b->height);
    if (a->channels != b->channels)
        return erdp_fail(err, ERD_E_INVALID_ARG, "channel counts differ: %u and %u",
                         a->channels, b->channels);
    if (a->bits != b->bits)
        return erdp_fail(err, ERD_E_INVALID_ARG, "bit depths differ: %u and %u", a->bits,
                         b->bits);
    erd_image_metrics_init(&m);
    npix = (size_t)a->width * a->height;
    n = npix * a->channels;
    for (p = 0, i = 0; p < npix; p++) {
        for (c = 0; c < a->channels; c++, i++) {
            d = abs_diff(a->data[i], b->data[i]);
            if (d > m.channel_max_abs_error[c])
                m.channel_max_abs_error[c] = d;
            add_square(&cse[c], d);
        }
        add_square(&lse, abs_diff(luma_at(a, p), luma_at(b, p)));
    }
    peak = (double)((1u << a->bits) - 1u);
    ncolour = a->channels >= 3 ? 3 : 1;
    for (c = 0; c < a->channels; c++) {
        se = se > UINT64_MAX - cse[c] ? UINT64_MAX : se + cse[c];
        if (c < ncolour)
            colour_se = colour_se > UINT64_MAX - cse[c] ? UINT64_MAX : colour_se + cse[c];
        if (m.channel_max_abs_error[c] > maxerr)
            maxerr = m.channel_max_abs_error[c];
        m.channel_mse[c] = (double)cse[c] / (double)npix;
        m.channel_psnr[c] = psnr_of(m.channel_mse[c], peak);
    }
    m.samples = n;
    m.squared_error = se;
    m.max_abs_error = maxerr;
    m.mse = (double)se / (double)n;
    m.psnr = se == 0 ? (double)INFINITY : 10.0 * log10(peak * peak / m.mse);
    m.channels = a->channels;
    m.colour_psnr = psnr_of((double)colour_se / ((double)npix * ncolour), peak);
    m.luma_mse = (double)lse / (double)npix;
    m.luma_psnr = psnr_of(m.luma_mse, peak);
    /* A caller built against an older header passes a smaller struct and
     * gets the fields it knows; one built against a newer header a larger
     * struct, whose extra fields this version leaves to the caller. */
    return erdp_output_write(metrics, &m, sizeof m, offsetof(erd_image_metrics, channel_mse));
}

erd_status erd_image_error_map(const erd_image *a, const erd_image *b, double scale, erd_image **out)
{
    erd_image *img;
    size_t n, i;
    uint32_t maxv;
    erd_status st;
    if (a == NULL || b == NULL || out == NULL || !(scale >= 0.0) || a->width != b->width ||
        a->height != b->height || a->channels != b->channels)
        return ERD_E_INVALID_ARG;
    st = erd_image_create(a->width, a->height, a->channels, a->bits, &a->alloc, &img);
    if (st != ERD_OK)
        return st;
    maxv = (1u << a->bits) - 1u;
    n = (size_t)a->width * a->height * a->channels;
    for (i = 0; i < n; i++) {
        int32_t d = (int32_t)a->data[i] - (int32_t)b->data[i];
        double e = floor(scale * (double)(d < 0 ? -d : d) + 0.5);
        uint32_t ei = e >= (double)maxv ? maxv : (uint32_t)e;
        img->data[i] = (uint16_t)(maxv - ei);
    }
    *out = img;
    return ERD_OK;
}
