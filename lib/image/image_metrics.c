/* Image metrics: exact integer squared error, then MSE and PSNR from it. */
#include <math.h>
#include <string.h>

#include "image/image_io.h"

void erd_image_metrics_init(erd_image_metrics *metrics)
{
    if (metrics == NULL)
        return;
    memset(metrics, 0, sizeof *metrics);
    metrics->size = sizeof *metrics;
}

erd_status erd_image_compare(const erd_image *reference, const erd_image *test,
                             erd_image_metrics *metrics, erd_error *err)
{
    const erd_image *a = reference, *b = test;
    erd_image_metrics m;
    uint64_t se = 0;
    uint32_t maxerr = 0, d;
    size_t i, n;
    double peak;

    if (a == NULL || b == NULL || metrics == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "NULL image or metrics");
    if (metrics->size < sizeof *metrics) /* the 0.1 layout is the smallest */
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
    /* Each term is below 2^32 and n below 2^34, so only an image of tens of
     * gigabytes at near-maximal error could overflow uint64: saturate. */
    n = (size_t)a->width * a->height * a->channels;
    for (i = 0; i < n; i++) {
        d = a->data[i] > b->data[i] ? (uint32_t)(a->data[i] - b->data[i])
                                    : (uint32_t)(b->data[i] - a->data[i]);
        if (d > maxerr)
            maxerr = d;
        if (se > UINT64_MAX - (uint64_t)d * d)
            se = UINT64_MAX;
        else
            se += (uint64_t)d * d;
    }
    peak = (double)((1u << a->bits) - 1u);
    erd_image_metrics_init(&m);
    m.samples = n;
    m.squared_error = se;
    m.max_abs_error = maxerr;
    m.mse = (double)se / (double)n;
    m.psnr = se == 0 ? (double)INFINITY : 10.0 * log10(peak * peak / m.mse);
    /* A caller built against a newer header passes a larger struct: fill
     * what this version knows and leave the rest to the caller. */
    return erdp_output_write(metrics, &m, sizeof m, sizeof m);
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
