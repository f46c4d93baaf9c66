/* Exact model value along an owned run (formats/raster.md, "Value and
 * rounding"): q = floor((2*num + D) / (2*D)), num = sum_i e_i*z_i.
 *
 * With N = 2*num + D, q = floor(N / 2D) = floor((2N + 1) / 4D): adding 1/2
 * to an integer numerator cannot cross a multiple of the integer 2D, and it
 * keeps the quotient at least 1/(4D) away from every integer. T = 2N + 1 is
 * affine in the pixel position, so an int64 accumulator steps it by a
 * constant along a run, and q = (int)(T * (1/4D)) in double precision is
 * exact: T is an integer below 2^50 (D < 2^32, num <= D*M, M < 2^16), hence
 * an exact double, and the two roundings (of 1/4D and of the product) move
 * T/4D by at most T/4D * 2^-52 * (1 + 2^-52) < 2^-2 / 4D, less than its
 * distance 1/4D to the next integer. So the inner loop has no division, no
 * branch and no loop-carried dependency but one integer add. The clamp to
 * [0, M] is a no-op for in-range corner values (it keeps the conversion
 * defined whatever they are). */
#ifndef ERDP_MODEL_RASTER_H
#define ERDP_MODEL_RASTER_H

#include "model/span.h"

typedef struct erdp_value_face {
    int64_t t0, tx, ty; /* T(x, y) = t0 + tx*x + ty*y */
    double inv;         /* 1 / (4D) */
    double maxv;
} erdp_value_face;

static inline void erdp_value_face_init(erdp_value_face *v, const erdp_face_iter *it,
                                        const int64_t z[3], uint32_t maxval)
{
    v->tx = 4 * (it->de[0] * z[0] + it->de[1] * z[1] + it->de[2] * z[2]);
    v->ty = 4 * (it->dy[0] * z[0] + it->dy[1] * z[1] + it->dy[2] * z[2]);
    v->t0 = 4 * (it->e0[0] * z[0] + it->e0[1] * z[1] + it->e0[2] * z[2]) + 2 * it->d + 1;
    v->inv = 1.0 / (4.0 * (double)it->d);
    v->maxv = (double)maxval;
}

/* T at the first pixel of run s. */
static inline int64_t erdp_value_run_start(const erdp_value_face *v, const erdp_span *s)
{
    return v->t0 + v->tx * s->x + v->ty * s->y;
}

/* q for the accumulator value t. */
static inline int32_t erdp_value_at(const erdp_value_face *v, int64_t t)
{
    double q = (double)t * v->inv;
    q = q > 0.0 ? q : 0.0;
    q = q < v->maxv ? q : v->maxv;
    return (int32_t)q;
}

/* Runs are evaluated in chunks of ERDP_CHUNK pixels without a branch per
 * pixel: a run is 1 to ~20 pixels long, so a per-pixel loop exit would be
 * mispredicted about once a run, which costs more than the pixels. */
#define ERDP_CHUNK 8

/* q at t, t + tx, ..., t + (ERDP_CHUNK-1)*tx. Lane k computes T + k*tx in
 * double, exactly (integers below 2^53) for the pixels of the run: the same
 * double as (double)(t + k*tx), so the same q as erdp_value_at. Lanes past
 * the end of the run are meaningless but defined (clamped). */
static inline void erdp_value_chunk(const erdp_value_face *v, int64_t t, uint16_t q[ERDP_CHUNK])
{
    double td = (double)t, tdx = (double)v->tx;
    int k;
    for (k = 0; k < ERDP_CHUNK; k++) {
        double x = (td + (double)k * tdx) * v->inv;
        x = x > 0.0 ? x : 0.0;
        x = x < v->maxv ? x : v->maxv;
        q[k] = (uint16_t)(int32_t)x;
    }
}

/* Corner values of face f from the wedge values (or, when vertex_values is
 * not NULL, from one value per vertex: the continuous model). */
static inline void erdp_face_values(const erd_mesh *m, uint32_t f, const uint16_t *wedge_values,
                                    const uint16_t *vertex_values, int64_t z[3])
{
    int k;
    for (k = 0; k < 3; k++)
        z[k] = vertex_values != NULL ? vertex_values[m->face_v[3 * (size_t)f + k]]
                                     : wedge_values[m->face_w[3 * (size_t)f + k]];
}

/* Rasterise all faces with the given values into out (W*H samples). The
 * values are clamped to [0, maxval] (a no-op for in-range corner values:
 * the result is a convex combination). */
void erdp_raster_faces(const erd_mesh *m, const uint16_t *wedge_values,
                       const uint16_t *vertex_values, uint16_t *out);

/* Render every channel of m into dst (W*H*channels samples, interleaved,
 * after the colour inverse). ERD_OK or ERD_E_NOMEM (colour scratch). */
erd_status erdp_render_channels(const erd_mesh *m, uint16_t *dst);

/* Exact squared error of the model with these wedge values against img
 * (W*H samples), without a raster. Per-face errors go to face_se when it is
 * not NULL. */
uint64_t erdp_squared_error(const erd_mesh *m, const uint16_t *wedge_values,
                            const uint16_t *img, uint64_t *face_se);

/* Exact squared error of face f alone. */
uint64_t erdp_face_squared_error(const erd_mesh *m, const uint16_t *wedge_values,
                                 const uint16_t *img, uint32_t f);

#endif
