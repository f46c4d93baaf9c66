/* Exact squared error and PSNR of the model against an image, evaluated
 * face by face with the rasteriser's own ownership and value routines, so
 * no raster is materialised. */
#include <math.h>

#include "image/image_impl.h"
#include "model/raster.h"

uint64_t erdp_face_squared_error(const erd_mesh *m, const uint16_t *wedge_values,
                                 const uint16_t *img, uint32_t f)
{
    erdp_face_walk wk;
    erdp_span s;
    erdp_value_face v;
    int64_t z[3];
    uint64_t se = 0;
    erdp_face_values(m, f, wedge_values, NULL, z);
    erdp_face_walk_init(&wk, m, f);
    erdp_value_face_init(&v, &wk.it, z, m->maxval);
    while (erdp_face_walk_next(&wk, &s)) {
        const uint16_t *p = img + s.start;
        int64_t t = erdp_value_run_start(&v, &s);
        uint32_t n;
        for (n = 0; n < s.count; n++) {
            int64_t d = (int64_t)erdp_value_at(&v, t) - p[n];
            se += (uint64_t)(d * d);
            t += v.tx;
        }
    }
    return se;
}

uint64_t erdp_squared_error(const erd_mesh *m, const uint16_t *wedge_values,
                            const uint16_t *img, uint64_t *face_se)
{
    uint64_t total = 0;
    uint32_t f;
    for (f = 0; f < m->nfaces; f++) {
        uint64_t se = erdp_face_squared_error(m, wedge_values, img, f);
        if (face_se != NULL)
            face_se[f] = se;
        total += se;
    }
    return total;
}

erd_status erd_mesh_squared_error(const erd_mesh *mesh, const erd_image *image, uint64_t *se)
{
    uint16_t *raster;
    size_t n, i;
    uint64_t sum = 0;
    erd_status st;
    if (mesh == NULL || se == NULL || !erdp_mesh_image_ok(mesh, image))
        return ERD_E_INVALID_ARG;
    if (mesh->channels == 1) {
        *se = erdp_squared_error(mesh, mesh->values, image->data, NULL);
        return ERD_OK;
    }
    /* colour: the inverse transform mixes the planes, so compare samples */
    n = (size_t)mesh->width * mesh->height * mesh->channels;
    raster = erdp_malloc_array(&mesh->alloc, n, sizeof *raster);
    if (raster == NULL)
        return ERD_E_NOMEM;
    st = erdp_render_channels(mesh, raster);
    for (i = 0; st == ERD_OK && i < n; i++) {
        int64_t d = (int64_t)raster[i] - image->data[i];
        sum += (uint64_t)(d * d);
    }
    erdp_free(&mesh->alloc, raster);
    if (st == ERD_OK)
        *se = sum;
    return st;
}

erd_status erd_mesh_psnr(const erd_mesh *mesh, const erd_image *image, double *psnr)
{
    uint64_t se;
    double peak;
    erd_status st;
    if (psnr == NULL)
        return ERD_E_INVALID_ARG;
    st = erd_mesh_squared_error(mesh, image, &se);
    if (st != ERD_OK)
        return st;
    peak = (double)mesh->maxval;
    *psnr = se == 0 ? INFINITY
                    : 10.0 * log10(peak * peak * (double)mesh->width * (double)mesh->height *
                                   (double)mesh->channels / (double)se);
    return ERD_OK;
}
