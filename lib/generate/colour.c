/*
 * Colour and alpha: one triangulation for every channel, then every
 * channel fitted on it (docs/algorithms.md 14).
 *
 * The generator runs on a one-channel "geometry plane": luma (the Y of Y,
 * Co, Cg) for RGB, the mean of luma and alpha with alpha, so that the edges
 * of a mask get constraints and points where luma does not change. The
 * plane carries the colour image and its planes, and the stages that can
 * follow every channel read them (the colour gradient, greedy insertion's
 * error, the density: the colour_* options). A grey image given as RGB
 * (R = G = B) gets exactly the mesh of its grey version, with neutral
 * chroma that the file codes for almost nothing. Luma and alpha keep the
 * generator's value step, chroma takes the chroma_step_ratio grid and the
 * rate-distortion rounding (docs/tuning.md 8).
 */
#include <string.h>

#include "fit/fit.h"
#include "generate/colour.h"
#include "generate/generate_impl.h"
#include "generate/options.h"
#include "generate/value_rdo.h"
#include "image/image_impl.h"
#include "model/colour.h"
#include "model/mesh_impl.h"
#include "model/span.h"

/* The largest power of two at most ratio * step, at least 1 and at most
 * 2^bits: 2^(bits-1), the neutral chroma, is then on the grid. */
static uint32_t chroma_step(double ratio, uint32_t step, uint32_t bits)
{
    double want = ratio * (double)step;
    uint32_t s = 1;
    while (s < (1u << bits) && (double)(2 * s) <= want)
        s *= 2;
    return s;
}

erd_status erdp_generate_colour(const erd_image *image, const erd_generate_options *o,
                                erd_mesh **out, erd_generate_report *report, erd_error *err)
{
    erdp_gen_config cfg;
    erd_generate_report rep;
    erd_fit_options fo;
    erdp_fit_cache cache = {NULL, NULL};
    erd_image *geo = NULL, plane;
    erd_mesh *mesh = NULL;
    uint16_t *planes = NULL;
    uint32_t nch = image->channels, c, first;
    size_t npix = (size_t)image->width * image->height, i;
    erd_status st;

    st = erdp_gen_config_resolve(o, &cfg, err);
    if (st != ERD_OK)
        return st;
    planes = erdp_malloc_array(&cfg.alloc, npix, (size_t)nch * sizeof *planes);
    if (planes == NULL)
        return erdp_fail(err, ERD_E_NOMEM, "out of memory");
    erdp_colour_forward(image->data, npix, nch, image->bits, planes);
    st = erd_image_create(image->width, image->height, 1, image->bits, &cfg.alloc, &geo);
    if (st != ERD_OK) {
        erdp_fail(err, st, "out of memory");
        goto done;
    }
    if (nch == 3) {
        memcpy(geo->data, planes, npix * sizeof *planes);
    } else {
        const uint16_t *alpha = planes + (size_t)(nch - 1) * npix;
        for (i = 0; i < npix; i++)
            geo->data[i] = (uint16_t)(((uint32_t)planes[i] + alpha[i] + 1) >> 1);
    }
    geo->colour_source = image;
    geo->colour_planes = planes;
    erd_generate_report_init(&rep);
    st = erd_generate_with_report(geo, o, &mesh, &rep, err);
    if (st != ERD_OK)
        goto done;
    st = erd_mesh_set_channels(mesh, nch);
    if (st != ERD_OK) {
        erdp_fail(err, st, "%s", erd_mesh_last_error(mesh));
        goto done;
    }
    erd_fit_options_init(&fo);
    fo.method = erdp_generate_wedge_method(cfg.method);
    fo.all_free = cfg.joint_all_free != 0;
    fo.value_step = rep.value_step;
    fo.threads = cfg.threads;
    /* RGB: channel 0 is the geometry plane itself, fitted already */
    first = nch == 3 ? 1 : 0;
    plane = *geo;
    for (c = first; st == ERD_OK && c < nch; c++) {
        erd_fit_options oc = fo;
        int chroma = nch >= 3 && (c == 1 || c == 2);
        if (chroma)
            oc.value_step = chroma_step(cfg.chroma_step_ratio, rep.value_step, image->bits);
        plane.data = planes + (size_t)c * npix;
        st = erdp_mesh_fit_core(mesh, &plane, c, &oc, NULL, NULL, ERDP_FIT_VALUES_ONLY, &cache,
                                NULL);
        if (st != ERD_OK)
            erdp_fail(err, st, "wedge values: %s", erd_mesh_last_error(mesh));
    }
    if (st == ERD_OK && nch >= 3 && cfg.chroma_rdo > 0.0 &&
        (st = erdp_values_rdo(mesh, 1, 3, planes,
                              chroma_step(cfg.chroma_step_ratio, rep.value_step, image->bits),
                              cfg.chroma_rdo, &cfg.alloc)) != ERD_OK)
        erdp_fail(err, st, "out of memory");
    if (st != ERD_OK)
        goto done;
    erdp_mesh_drop_spans(mesh);
    if (report != NULL)
        (void)erdp_output_write(report, &rep, sizeof rep, sizeof rep);
    *out = mesh;
    mesh = NULL;
done:
    erdp_fit_cache_free(&cache, &cfg.alloc);
    erd_mesh_destroy(mesh);
    erd_image_destroy(geo);
    erdp_free(&cfg.alloc, planes);
    return st;
}
