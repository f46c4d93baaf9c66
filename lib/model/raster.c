/* Rasteriser: the model (wedge values), the continuous model (vertex
 * values), and the paper's error image. */
#include <math.h>

#include "image/image_impl.h"
#include "model/raster.h"

typedef char erdp_chunk_table_is_8_wide[ERDP_CHUNK == 8 ? 1 : -1];

/* keep[n][k]: 0xffff where lane k of a chunk with n pixels of the run left
 * keeps the image's sample (k >= n) */
static const uint16_t keep[ERDP_CHUNK + 1][ERDP_CHUNK] = {
    {0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0xffff, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0xffff, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0xffff, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0, 0xffff, 0xffff},
    {0, 0, 0, 0, 0, 0, 0, 0xffff},
    {0, 0, 0, 0, 0, 0, 0, 0}};

void erdp_raster_faces(const erd_mesh *m, const uint16_t *wedge_values,
                       const uint16_t *vertex_values, uint16_t *out)
{
    size_t npix = (size_t)m->width * m->height;
    uint32_t f;
    for (f = 0; f < m->nfaces; f++) {
        erdp_face_walk wk;
        erdp_span s;
        erdp_value_face v;
        int64_t z[3];
        erdp_face_values(m, f, wedge_values, vertex_values, z);
        erdp_face_walk_init(&wk, m, f);
        erdp_value_face_init(&v, &wk.it, z, m->maxval);
        while (erdp_face_walk_next(&wk, &s)) {
            uint16_t *restrict p = out + s.start;
            int64_t t = erdp_value_run_start(&v, &s);
            uint32_t n, k;
            for (n = 0; n < s.count; n += ERDP_CHUNK, p += ERDP_CHUNK) {
                uint32_t left = s.count - n;
                uint16_t q[ERDP_CHUNK];
                const uint16_t *mk;
                if (s.start + n + ERDP_CHUNK > npix) {
                    /* the image's last pixels: exactly the run */
                    for (k = 0; k < left; k++)
                        p[k] = (uint16_t)erdp_value_at(&v, t + (int64_t)k * v.tx);
                    break;
                }
                /* a whole chunk; pixels past the run (other faces', still in
                 * the image) get their own value back */
                erdp_value_chunk(&v, t, q);
                mk = keep[left < ERDP_CHUNK ? left : ERDP_CHUNK];
                for (k = 0; k < ERDP_CHUNK; k++)
                    p[k] = (uint16_t)((q[k] & ~mk[k]) | (p[k] & mk[k]));
                t += ERDP_CHUNK * v.tx;
            }
        }
    }
}

erd_status erd_mesh_render_into(const erd_mesh *mesh, erd_image *dst)
{
    if (mesh == NULL || dst == NULL || !erdp_mesh_image_ok(mesh, dst) || dst->bits != mesh->bits)
        return ERD_E_INVALID_ARG;
    erdp_raster_faces(mesh, mesh->values, NULL, dst->data);
    return ERD_OK;
}

erd_status erd_mesh_render(const erd_mesh *mesh, erd_image **out)
{
    erd_image *img;
    erd_status st;
    if (mesh == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    st = erd_image_create(mesh->width, mesh->height, 1, mesh->bits, &mesh->alloc, &img);
    if (st != ERD_OK)
        return st;
    erdp_raster_faces(mesh, mesh->values, NULL, img->data);
    *out = img;
    return ERD_OK;
}

erd_status erd_mesh_render_continuous(const erd_mesh *mesh, const uint16_t *vertex_values,
                                      erd_image **out)
{
    erd_image *img;
    uint16_t *vv;
    uint32_t v;
    erd_status st;
    if (mesh == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    vv = erdp_malloc_array(&mesh->alloc, mesh->nverts, sizeof *vv);
    if (vv == NULL)
        return ERD_E_NOMEM;
    for (v = 0; v < mesh->nverts; v++) {
        vv[v] = vertex_values ? vertex_values[v] : mesh->values[mesh->vert_wfirst[v]];
        if (vv[v] > mesh->maxval) {
            erdp_free(&mesh->alloc, vv);
            return ERD_E_INVALID_ARG; /* a vertex value out of range */
        }
    }
    st = erd_image_create(mesh->width, mesh->height, 1, mesh->bits, &mesh->alloc, &img);
    if (st == ERD_OK) {
        erdp_raster_faces(mesh, mesh->values, vv, img->data);
        *out = img;
    }
    erdp_free(&mesh->alloc, vv);
    return st;
}
