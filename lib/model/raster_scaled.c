/* Rendering at another resolution (formats/resample.md): every output
 * sample takes the model's value at its source position, a point of the
 * 2^-16 sub-pixel lattice, from the face that owns that point by the
 * ownership rule of formats/raster.md section 3. So constrained edges stay
 * as sharp as the output's sampling allows, and the mesh's own size gives
 * erd_mesh_render() exactly (the positions are then the pixels).
 *
 * Each face visits the output samples in its bounding box (the source
 * positions are monotone in the output index, so the box's index range is
 * two binary searches) and keeps those it owns; every sample has exactly
 * one owner. Integers only: orientations are below 2^50, the interpolation
 * numerator below 2^64 (unsigned). */
#include <string.h>

#include "image/image_impl.h"
#include "model/colour.h"
#include "model/mesh_impl.h"

#define FRAC 16
#define ONE ((int64_t)1 << FRAC)

/* Source position of output index i of n_out along an axis of n_src
 * lattice points, in units of 2^-FRAC: round half up of
 * 2^FRAC ((2i + 1) n_src - n_out) / (2 n_out), clamped to [0, (n_src-1) ONE]. */
static int64_t source_position(uint32_t i, uint32_t n_src, uint32_t n_out)
{
    int64_t num = (((int64_t)2 * i + 1) * n_src - n_out) * ONE + n_out;
    int64_t top = ((int64_t)n_src - 1) * ONE, x;
    if (num <= 0)
        return 0;
    x = num / (2 * (int64_t)n_out);
    return x > top ? top : x;
}

/* First index k in [0, n) with pos[k] >= v (n if none); pos is sorted. */
static uint32_t lower_bound(const int64_t *pos, uint32_t n, int64_t v)
{
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (pos[mid] < v)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* q = floor((2 num + d) / (2 d)) for num < 2^64, d < 2^48: the quotient,
 * plus one when the remainder is at least half of d. */
static uint16_t round_quotient(uint64_t num, uint64_t d, uint32_t maxval)
{
    uint64_t q = num / d, r = num % d;
    q += 2 * r >= d;
    return (uint16_t)(q > maxval ? maxval : q);
}

static int sign64(int64_t v)
{
    return (v > 0) - (v < 0);
}

static void render_2d(const erd_mesh *m, const uint16_t *values, const int64_t *xs,
                      const int64_t *ys, uint32_t ow, uint32_t oh, uint16_t *out)
{
    const int64_t xlast = ((int64_t)m->width - 1) * ONE, ylast = ((int64_t)m->height - 1) * ONE;
    uint32_t f;
    for (f = 0; f < m->nfaces; f++) {
        const uint32_t *fv = m->face_v + 3 * (size_t)f;
        int64_t px[3], py[3], gx[3], gy[3], c0[3], d;
        uint64_t z[3];
        int64_t xmin, xmax, ymin, ymax;
        uint32_t i0, i1, j0, j1, i, j;
        int k;
        for (k = 0; k < 3; k++) {
            px[k] = m->vxy[2 * (size_t)fv[k]];
            py[k] = m->vxy[2 * (size_t)fv[k] + 1];
            z[k] = values[m->face_w[3 * (size_t)f + k]];
        }
        d = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
        for (k = 0; k < 3; k++) {
            /* edge k, P_k -> P_k+1: E = gx (X - x_k ONE) + gy (Y - y_k ONE),
             * the weight of corner k+2 (2^FRAC orient(P_k, P_k+1, p)) */
            int a = k, b = (k + 1) % 3;
            gx[k] = py[a] - py[b];
            gy[k] = px[b] - px[a];
            c0[k] = -(gx[k] * px[a] + gy[k] * py[a]) * ONE;
        }
        xmin = px[0] < px[1] ? px[0] : px[1];
        xmin = px[2] < xmin ? px[2] : xmin;
        xmax = px[0] > px[1] ? px[0] : px[1];
        xmax = px[2] > xmax ? px[2] : xmax;
        ymin = py[0] < py[1] ? py[0] : py[1];
        ymin = py[2] < ymin ? py[2] : ymin;
        ymax = py[0] > py[1] ? py[0] : py[1];
        ymax = py[2] > ymax ? py[2] : ymax;
        i0 = lower_bound(xs, ow, xmin * ONE);
        i1 = lower_bound(xs, ow, xmax * ONE + 1);
        j0 = lower_bound(ys, oh, ymin * ONE);
        j1 = lower_bound(ys, oh, ymax * ONE + 1);
        for (j = j0; j < j1; j++) {
            int64_t Y = ys[j];
            int sy = Y < ylast ? 1 : -1, inside = 0;
            uint16_t *row = out + (size_t)j * ow;
            for (i = i0; i < i1; i++) {
                int64_t X = xs[i], e[3];
                int sx = X < xlast ? 1 : -1, owned = 1;
                for (k = 0; k < 3 && owned; k++) {
                    int side;
                    e[k] = c0[k] + gx[k] * X + gy[k] * Y;
                    side = sign64(e[k]);
                    if (side == 0)
                        side = gx[k] != 0 ? sign64(gx[k]) * sx : sign64(gy[k]) * sy;
                    owned = side > 0;
                }
                if (!owned) {
                    if (inside)
                        break; /* the owned samples of a row are consecutive */
                    continue;
                }
                inside = 1;
                /* e[k] >= 0 here: the weights of corners 2, 0, 1 */
                row[i] = round_quotient((uint64_t)e[0] * z[2] + (uint64_t)e[1] * z[0] +
                                            (uint64_t)e[2] * z[1],
                                        (uint64_t)d * (uint64_t)ONE, m->maxval);
            }
        }
    }
}

/* 1-D: the source positions along the line, t (xs or ys), and the value of
 * the segment that contains each (at a vertex both neighbours give that
 * vertex's value). Every output row (or column) across the line is the
 * same. */
static void render_1d(const erd_mesh *m, const uint16_t *values, const int64_t *ts, uint32_t n,
                      uint16_t *line)
{
    uint32_t f, i;
    for (f = 0; f < m->nfaces; f++) {
        int64_t ta = (int64_t)m->face_t[2 * (size_t)f] * ONE;
        int64_t tb = (int64_t)m->face_t[2 * (size_t)f + 1] * ONE;
        uint64_t za = values[m->face_w[3 * (size_t)f]];
        uint64_t zb = values[m->face_w[3 * (size_t)f + 1]];
        uint32_t i0 = lower_bound(ts, n, ta), i1 = lower_bound(ts, n, tb + 1);
        for (i = i0; i < i1; i++) {
            if (ta == tb) {
                line[i] = (uint16_t)za;
                continue;
            }
            line[i] = round_quotient((uint64_t)(tb - ts[i]) * za + (uint64_t)(ts[i] - ta) * zb,
                                     (uint64_t)(tb - ta), m->maxval);
        }
    }
}

/* One channel's plane, width x height, into out. */
static erd_status render_plane(const erd_mesh *mesh, const uint16_t *values, const int64_t *xs,
                               const int64_t *ys, uint32_t width, uint32_t height, uint16_t *out)
{
    uint32_t i, j;
    if (!mesh->one_d) {
        render_2d(mesh, values, xs, ys, width, height, out);
    } else if (mesh->height == 1) { /* along x; every row the same */
        render_1d(mesh, values, xs, width, out);
        for (j = 1; j < height; j++)
            memcpy(out + (size_t)j * width, out, (size_t)width * sizeof *out);
    } else { /* along y (width 1); every column the same */
        uint16_t *line = erdp_malloc_array(&mesh->alloc, height, sizeof *line);
        if (line == NULL)
            return ERD_E_NOMEM;
        render_1d(mesh, values, ys, height, line);
        for (j = 0; j < height; j++)
            for (i = 0; i < width; i++)
                out[(size_t)j * width + i] = line[j];
        erdp_free(&mesh->alloc, line);
    }
    return ERD_OK;
}

erd_status erd_mesh_render_scaled(const erd_mesh *mesh, uint32_t width, uint32_t height,
                                  erd_image **out)
{
    erd_image *img = NULL;
    int64_t *xs, *ys;
    uint16_t *planes = NULL;
    size_t npix = (size_t)width * height;
    uint32_t i, j, c;
    erd_status st;
    if (mesh == NULL || out == NULL || width == 0 || height == 0 ||
        width > ERD_MAX_DIMENSION || height > ERD_MAX_DIMENSION)
        return ERD_E_INVALID_ARG;
    xs = erdp_malloc_array(&mesh->alloc, width, sizeof *xs);
    ys = erdp_malloc_array(&mesh->alloc, height, sizeof *ys);
    st = xs == NULL || ys == NULL ? ERD_E_NOMEM : ERD_OK;
    if (st == ERD_OK)
        st = erd_image_create(width, height, mesh->channels, mesh->bits, &mesh->alloc, &img);
    if (st == ERD_OK && mesh->channels > 1) {
        planes = erdp_malloc_array(&mesh->alloc, npix, (size_t)mesh->channels * sizeof *planes);
        if (planes == NULL)
            st = ERD_E_NOMEM;
    }
    if (st == ERD_OK) {
        for (i = 0; i < width; i++)
            xs[i] = source_position(i, mesh->width, width);
        for (j = 0; j < height; j++)
            ys[j] = source_position(j, mesh->height, height);
        for (c = 0; st == ERD_OK && c < mesh->channels; c++)
            st = render_plane(mesh, erdp_mesh_plane(mesh, c), xs, ys, width, height,
                              planes != NULL ? planes + c * npix : img->data);
        if (st == ERD_OK && planes != NULL)
            erdp_colour_inverse(planes, npix, mesh->channels, mesh->bits, img->data);
    }
    if (st == ERD_OK)
        *out = img;
    else
        erd_image_destroy(img);
    erdp_free(&mesh->alloc, planes);
    erdp_free(&mesh->alloc, xs);
    erdp_free(&mesh->alloc, ys);
    return st;
}
