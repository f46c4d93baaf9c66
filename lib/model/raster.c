/* Rasteriser: the model (wedge values), the continuous model (vertex
 * values), and the paper's error image. */
#include <math.h>
#include <string.h>

#include "image/image_impl.h"
#include "model/colour.h"
#include "model/raster.h"
#include "util/threads.h"

typedef char erdp_chunk_table_is_8_wide[ERDP_CHUNK == 8 ? 1 : -1];

/* ------------------------------------------------- the pixel runs
 *
 * One run of `count` pixels of a face: q = floor(T / 4D) with T stepping by
 * tx (raster.h), eight pixels a chunk. The lanes of a chunk compute
 * double(T) + k double(tx), which is the exact double(T + k tx) (integers
 * below 2^53), times 1 / 4D: the same double as erdp_value_at's, so the
 * same q. For an owned pixel 0 <= q <= maxval (a convex combination of the
 * corner values, and T > 0), so no clamp is needed; lanes past the end of
 * the run are thrown away (the image keeps its samples there), whatever
 * they hold. SSE2 (every x86-64): two doubles a register, truncation that
 * is defined for any double, and 16-bit samples packed with a bias of
 * 32768 (the signed pack saturates at 32767). Elsewhere, erdp_value_chunk;
 * ERDP_RASTER_PORTABLE selects that path on x86-64 too, so that the unit
 * tests (raster-portable) check the code other machines run. */
#if defined(__SSE2__) && !defined(ERDP_RASTER_PORTABLE)
#include <emmintrin.h>

typedef struct run_face {
    __m128d off[4]; /* k * tx for the lane pairs (0, 1) .. (6, 7) */
    __m128d inv;    /* 1 / 4D */
    int64_t tx;
} run_face;

static inline void run_face_init(run_face *r, const erdp_value_face *v)
{
    double tdx = (double)v->tx;
    r->off[0] = _mm_set_pd(tdx, 0.0);
    r->off[1] = _mm_set_pd(3.0 * tdx, 2.0 * tdx);
    r->off[2] = _mm_set_pd(5.0 * tdx, 4.0 * tdx);
    r->off[3] = _mm_set_pd(7.0 * tdx, 6.0 * tdx);
    r->inv = _mm_set1_pd(v->inv);
    r->tx = v->tx;
}

/* The eight samples from T on, as 16-bit values in one register. */
static inline __m128i run_chunk(const run_face *r, int64_t t)
{
    __m128d td = _mm_set1_pd((double)t);
    __m128i q0 = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(td, r->off[0]), r->inv));
    __m128i q1 = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(td, r->off[1]), r->inv));
    __m128i q2 = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(td, r->off[2]), r->inv));
    __m128i q3 = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(td, r->off[3]), r->inv));
    __m128i bias = _mm_set1_epi32(32768);
    __m128i lo = _mm_sub_epi32(_mm_unpacklo_epi64(q0, q1), bias);
    __m128i hi = _mm_sub_epi32(_mm_unpacklo_epi64(q2, q3), bias);
    return _mm_xor_si128(_mm_packs_epi32(lo, hi), _mm_set1_epi16((short)0x8000));
}

/* Write the run p[0 .. count) from T, and nothing else: whole chunks, then
 * the last count % 8 samples by one store each of 4, 2 and 1 samples,
 * taken or sent to scratch by the bits of the count, without a branch.
 * Writing exactly the run never reads the image, so a run never waits for
 * the store of a neighbouring face's run to the same row (a chunk blended
 * with the image would load what that store just wrote, and a partial
 * overlap cannot be forwarded). */
static inline void run_put(const run_face *r, uint16_t *p, int64_t t, uint32_t count)
{
    uint16_t tmp[ERDP_CHUNK], junk[4];
    uint32_t o;
    __m128i q;
    while (count >= ERDP_CHUNK) {
        _mm_storeu_si128((__m128i *)(void *)p, run_chunk(r, t));
        p += ERDP_CHUNK;
        t += ERDP_CHUNK * r->tx;
        count -= ERDP_CHUNK;
    }
    q = run_chunk(r, t);
    _mm_storeu_si128((__m128i *)(void *)tmp, q);
    memcpy(count & 4 ? p : junk, tmp, 8);
    o = count & 4;
    memcpy(count & 2 ? p + o : junk, tmp + o, 4);
    o += count & 2;
    memcpy(count & 1 ? p + o : junk, tmp + o, 2);
}
#else
typedef struct run_face {
    const erdp_value_face *v;
} run_face;

static inline void run_face_init(run_face *r, const erdp_value_face *v) { r->v = v; }

/* Whole chunks, then the first count % 8 lanes of one more: exactly the
 * run, never a neighbouring face's pixel (threads may draw those). */
static inline void run_put(const run_face *r, uint16_t *restrict p, int64_t t, uint32_t count)
{
    const erdp_value_face *v = r->v;
    uint16_t q[ERDP_CHUNK];
    while (count >= ERDP_CHUNK) {
        erdp_value_chunk(v, t, q);
        memcpy(p, q, sizeof q);
        p += ERDP_CHUNK;
        t += ERDP_CHUNK * v->tx;
        count -= ERDP_CHUNK;
    }
    if (count > 0) {
        erdp_value_chunk(v, t, q);
        memcpy(p, q, count * sizeof q[0]);
    }
}
#endif

/* ------------------------------------------------------- the faces */

/* Walker of the edge from (xa, ya) down to (xb, yb) on row ya (span.c's
 * edge_walk: the root is xa there; floor(dx / den) through a double
 * division, exact for |dx|, den < 2^16). */
static inline erdp_edge_walk walker(int32_t xa, int32_t ya, int32_t xb, int32_t yb)
{
    erdp_edge_walk e;
    int32_t dx = xb - xa, den = yb - ya + (int32_t)(yb == ya), q, r, neg;
    q = (int32_t)((double)dx / (double)den);
    r = dx - q * den;
    neg = -(int32_t)(r < 0);
    e.den = den;
    e.dq = q + neg;
    e.dr = r + (den & neg);
    e.q = xa;
    e.t = 0;
    return e;
}

#if defined(__GNUC__)
#define RS_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define RS_ALWAYS_INLINE inline
#endif

/* Rows y0..y1 of a face between the walkers *b0 (left bound) and *b1
 * (right bound), for `nch` channels: channel c's T of (0, y0) is trow[c],
 * its steps tx[c] and ty[c], its plane out + c * npix. `tie`: the face
 * reaches the last column, so its rule applies (span.h: a right bound
 * exactly at W-1 keeps the pixel). The walkers are left on row y1 + 1.
 * Constant nch and tie specialise the loop (one channel: the grey path). */
static RS_ALWAYS_INLINE void face_rows(const run_face *r, uint16_t *out, size_t npix, int32_t w,
                                       int32_t y0, int32_t y1, erdp_edge_walk *b0,
                                       erdp_edge_walk *b1, const int64_t *trow_in,
                                       const int64_t *tx, const int64_t *ty, const int nch,
                                       const int tie)
{
    int32_t yy, q0 = b0->q, t0 = b0->t, dq0 = b0->dq, dr0 = b0->dr, den0 = b0->den;
    int32_t q1 = b1->q, t1 = b1->t, dq1 = b1->dq, dr1 = b1->dr, den1 = b1->den;
    int64_t trow[ERD_IMAGE_MAX_CHANNELS];
    size_t row = (size_t)y0 * (size_t)w;
    int c;
    for (c = 0; c < nch; c++)
        trow[c] = trow_in[c];
    for (yy = y0; yy <= y1; yy++, row += (size_t)w) {
        int32_t lo = q0, hi = q1 - 1, cc;
        if (tie && hi == w - 2)
            hi += (int32_t)(t1 == 0);
        /* erdp_edge_step, both walkers */
        t0 += dr0;
        cc = -(int32_t)(t0 > 0);
        q0 += dq0 - cc;
        t0 -= den0 & cc;
        t1 += dr1;
        cc = -(int32_t)(t1 > 0);
        q1 += dq1 - cc;
        t1 -= den1 & cc;
        if (lo <= hi)
            for (c = 0; c < nch; c++)
                run_put(&r[c], out + (size_t)c * npix + row + (size_t)lo, trow[c] + tx[c] * lo,
                        (uint32_t)(hi - lo + 1));
        for (c = 0; c < nch; c++)
            trow[c] += ty[c];
    }
    b0->q = q0;
    b0->t = t0;
    b1->q = q1;
    b1->t = t1;
}

/* What the rows of one face need, set up ahead (face_setup_2d). */
typedef struct face_setup {
    /* per channel: T at (0, y0), its steps in x and y */
    int64_t trow[ERD_IMAGE_MAX_CHANNELS], tx[ERD_IMAGE_MAX_CHANNELS], ty[ERD_IMAGE_MAX_CHANNELS];
    double inv;           /* 1 / 4D */
    erdp_edge_walk b0, b1, nx; /* left and right bound on row y0; the edge below the middle corner */
    int32_t y0, ysw, y1;  /* rows y0..ysw-1, then (nx replacing the bound on its side) ysw..y1 */
    int32_t up, tie;      /* nx replaces b1 (else b0); the face reaches the last column */
} face_setup;

/* Face f of a 2-D mesh: erdp_face_iter's ownership rule (span.h, span.c:
 * the same walkers, switch and tie rules), set up for the renderer alone,
 * for the corner values z[3c..3c+2] of each of nch channels. T is taken
 * relative to the top corner, where the barycentric numerators are
 * (D, 0, 0): T = (4 z_top + 2) D + 1 there, the same affine function as
 * erdp_value_face_init's. */
static inline void face_setup_2d(const erd_mesh *m, uint32_t f, const int64_t *z, int nch,
                                 face_setup *fs)
{
    const uint32_t *fv = m->face_v + 3 * (size_t)f;
    const int32_t *p0 = m->vxy + 2 * (size_t)fv[0], *p1 = m->vxy + 2 * (size_t)fv[1];
    const int32_t *p2 = m->vxy + 2 * (size_t)fv[2];
    int32_t x[3], y[3], xt, yt, xa, ya, xc, yc, ymid, ymax, xu, xl, up, yy, y_end;
    int32_t w = (int32_t)m->width, h = (int32_t)m->height, pointed;
    int64_t d;
    int top, ia, ic, c;
    x[0] = p0[0];
    y[0] = p0[1];
    x[1] = p1[0];
    y[1] = p1[1];
    x[2] = p2[0];
    y[2] = p2[1];
    d = ((int64_t)x[1] - x[0]) * ((int64_t)y[2] - y[0]) - ((int64_t)y[1] - y[0]) * ((int64_t)x[2] - x[0]);
    for (c = 0; c < nch; c++) {
        const int64_t *zc = z + 3 * c;
        fs->tx[c] = 4 * (zc[0] * (y[1] - y[2]) + zc[1] * (y[2] - y[0]) + zc[2] * (y[0] - y[1]));
        fs->ty[c] = 4 * (zc[0] * (x[2] - x[1]) + zc[1] * (x[0] - x[2]) + zc[2] * (x[1] - x[0]));
    }
    fs->inv = 1.0 / (4.0 * (double)d);
    /* the top corner (the first of the lowest rows), then the next corner
     * in orient-positive order (A, right chain) and the one after (C) */
    {
        /* masks, not branches: the shapes vary from face to face */
        int32_t m1 = -(int32_t)(y[1] < y[0]), y01 = (y[1] & m1) | (y[0] & ~m1), m2, mu;
        m2 = -(int32_t)(y[2] < y01);
        top = (int)((2 & m2) | (1 & m1 & ~m2));
        /* A = (top + 1) % 3, C = (top + 2) % 3, by arithmetic */
        ia = top + 1 - 3 * (top >> 1);
        ic = top + 2 - 3 * ((top + 1) >> 1);
        xt = x[top];
        yt = y[top];
        xa = x[ia];
        ya = y[ia];
        xc = x[ic];
        yc = y[ic];
        up = ya < yc;
        mu = -up;
        ymid = (ya & mu) | (yc & ~mu);
        ymax = (yc & mu) | (ya & ~mu);
        xu = (xa & mu) | (xc & ~mu);
        xl = (xc & mu) | (xa & ~mu);
    }
    fs->tie = (x[0] == w - 1) | (x[1] == w - 1) | (x[2] == w - 1);
    fs->b0 = walker(xt, yt, xc, yc);
    fs->b1 = walker(xt, yt, xa, ya);
    fs->nx = walker(xu, ymid, xl, ymax);
    /* a flat top keeps its row, a pointed top's row is empty */
    pointed = ymid > yt;
    if (pointed) {
        erdp_edge_step(&fs->b0);
        erdp_edge_step(&fs->b1);
    }
    /* a bottom edge keeps its row only on the last image row; the switch
     * comes on the middle row (never for a flat bottom) */
    y_end = ya == yc && ymax == h - 1 ? ymax : ymax - 1;
    yy = yt + pointed;
    fs->y0 = yy;
    fs->y1 = y_end;
    fs->ysw = ya == yc ? y_end + 1 : ymid;
    fs->up = up;
    for (c = 0; c < nch; c++)
        fs->trow[c] = (4 * z[3 * c + top] + 2) * d + 1 + fs->ty[c] * (yy - yt) - fs->tx[c] * xt;
}

/* The rows of a face set up by face_setup_2d, in two loops (above and
 * below the switch). */
static RS_ALWAYS_INLINE void face_draw_2d(const face_setup *fs, uint16_t *out, size_t npix,
                                          int32_t w, uint32_t maxval, const int nch)
{
    erdp_value_face v;
    run_face r[ERD_IMAGE_MAX_CHANNELS];
    erdp_edge_walk b0 = fs->b0, b1 = fs->b1;
    int32_t yy = fs->y0, y1;
    int64_t trow[ERD_IMAGE_MAX_CHANNELS];
    int c;
    v.t0 = 0; /* unused: the runs take T from trow */
    v.inv = fs->inv;
    v.maxv = (double)maxval;
    for (c = 0; c < nch; c++) {
        v.tx = fs->tx[c];
        v.ty = fs->ty[c];
        run_face_init(&r[c], &v);
        trow[c] = fs->trow[c];
    }
    y1 = fs->ysw - 1 < fs->y1 ? fs->ysw - 1 : fs->y1;
    if (y1 >= yy) {
        if (fs->tie)
            face_rows(r, out, npix, w, yy, y1, &b0, &b1, trow, fs->tx, fs->ty, nch, 1);
        else
            face_rows(r, out, npix, w, yy, y1, &b0, &b1, trow, fs->tx, fs->ty, nch, 0);
        for (c = 0; c < nch; c++)
            trow[c] += fs->ty[c] * (y1 + 1 - yy);
        yy = y1 + 1;
    }
    if (yy > fs->y1)
        return;
    if (fs->up)
        b1 = fs->nx;
    else
        b0 = fs->nx;
    if (fs->tie)
        face_rows(r, out, npix, w, yy, fs->y1, &b0, &b1, trow, fs->tx, fs->ty, nch, 1);
    else
        face_rows(r, out, npix, w, yy, fs->y1, &b0, &b1, trow, fs->tx, fs->ty, nch, 0);
}

/* Faces are set up a block at a time, then drawn: the set-up of one face
 * (divisions among it) does not wait behind the loops of the one before,
 * whose exits the branch predictor often misses. */
#define SETUP_BLOCK 32

/* Planes of nch channels (values[c] each) into out + c * npix, every face
 * set up once for all of them: faces f0 .. f1-1. */
static RS_ALWAYS_INLINE void raster_blocks(const erd_mesh *m, const uint16_t *const *values,
                                           const uint16_t *vertex_values, uint16_t *out,
                                           const int nch, uint32_t f0, uint32_t f1)
{
    size_t npix = (size_t)m->width * m->height;
    face_setup fs[SETUP_BLOCK];
    uint32_t f;
    for (f = f0; f < f1; f += SETUP_BLOCK) {
        uint32_t n = f1 - f < SETUP_BLOCK ? f1 - f : SETUP_BLOCK, k;
        for (k = 0; k < n; k++) {
            int64_t z[3 * ERD_IMAGE_MAX_CHANNELS];
            int c;
            for (c = 0; c < nch; c++)
                erdp_face_values(m, f + k, values[c], vertex_values, z + 3 * c);
            face_setup_2d(m, f + k, z, nch, &fs[k]);
        }
        for (k = 0; k < n; k++)
            face_draw_2d(&fs[k], out, npix, (int32_t)m->width, m->maxval, nch);
    }
}

/* The general path (1-D meshes, or a mesh with a span cache): the faces'
 * runs from the span walker, one channel at a time. */
static void raster_walk(const erd_mesh *m, const uint16_t *wedge_values,
                        const uint16_t *vertex_values, uint16_t *out, uint32_t f0, uint32_t f1)
{
    uint32_t f;
    for (f = f0; f < f1; f++) {
        erdp_face_walk wk;
        erdp_span s;
        erdp_value_face v;
        run_face r;
        int64_t z[3];
        erdp_face_values(m, f, wedge_values, vertex_values, z);
        erdp_face_walk_init(&wk, m, f);
        erdp_value_face_init(&v, &wk.it, z, m->maxval);
        run_face_init(&r, &v);
        while (erdp_face_walk_next(&wk, &s))
            run_put(&r, out + s.start, erdp_value_run_start(&v, &s), s.count);
    }
}

/* One drawing of planes: the faces f0 .. f1-1 of every channel. */
typedef struct draw_job {
    const erd_mesh *m;
    const uint16_t *vals[ERD_IMAGE_MAX_CHANNELS]; /* nch planes of wedge values */
    const uint16_t *vertex_values;                /* or one of vertex values */
    uint16_t *out;
    uint32_t nch;
} draw_job;

static void draw_range(void *ctx, uint32_t t, uint32_t f0, uint32_t f1)
{
    const draw_job *j = ctx;
    const erd_mesh *m = j->m;
    size_t npix = (size_t)m->width * m->height;
    uint32_t c, nch = j->nch;
    (void)t;
    if (m->one_d || m->span_first != NULL) {
        for (c = 0; c < nch; c++)
            raster_walk(m, j->vals[c], j->vertex_values, j->out + c * npix, f0, f1);
    } else if (nch == 1) {
        raster_blocks(m, j->vals, j->vertex_values, j->out, 1, f0, f1);
    } else if (nch == 2) {
        raster_blocks(m, j->vals, NULL, j->out, 2, f0, f1);
    } else if (nch == 3) {
        raster_blocks(m, j->vals, NULL, j->out, 3, f0, f1);
    } else {
        raster_blocks(m, j->vals, NULL, j->out, 4, f0, f1);
    }
}

/* The faces a drawing thread takes at least (a thread costs about as much
 * as drawing this many small faces). */
#define DRAW_FACES_PER_TASK 4096u

/* Every channel's plane into out + c * npix, the faces split over
 * `threads` threads: they write only the pixels they own, so the planes
 * are the same for every count. */
static void draw_planes(const erd_mesh *m, uint16_t *out, uint32_t threads)
{
    draw_job j;
    uint32_t c;
    memset(&j, 0, sizeof j);
    j.m = m;
    for (c = 0; c < m->channels; c++)
        j.vals[c] = erdp_mesh_plane(m, c);
    j.out = out;
    j.nch = m->channels;
    (void)erdp_parallel_ranges(threads, m->nfaces, DRAW_FACES_PER_TASK, draw_range, &j);
}

void erdp_raster_faces(const erd_mesh *m, const uint16_t *wedge_values,
                       const uint16_t *vertex_values, uint16_t *out)
{
    draw_job j;
    memset(&j, 0, sizeof j);
    j.m = m;
    j.vals[0] = wedge_values;
    j.vertex_values = vertex_values;
    j.out = out;
    j.nch = 1;
    draw_range(&j, 0, 0, m->nfaces);
}

/* Every channel into dst (the mesh's lattice, channels and bits): a
 * 1-channel mesh straight into it, others plane by plane into scratch, then
 * the colour inverse (formats/raster.md, "Channels"). */
static erd_status render_channels(const erd_mesh *m, uint16_t *dst, uint32_t threads)
{
    size_t npix = (size_t)m->width * m->height;
    uint16_t *planes;
    if (m->channels == 1) {
        draw_planes(m, dst, threads);
        return ERD_OK;
    }
    planes = erdp_malloc_array(&m->alloc, npix, (size_t)m->channels * sizeof *planes);
    if (planes == NULL)
        return ERD_E_NOMEM;
    draw_planes(m, planes, threads);
    erdp_colour_inverse(planes, npix, m->channels, m->bits, dst);
    erdp_free(&m->alloc, planes);
    return ERD_OK;
}

erd_status erdp_render_channels(const erd_mesh *m, uint16_t *dst)
{
    return render_channels(m, dst, 1);
}

erd_status erd_mesh_render_into(const erd_mesh *mesh, erd_image *dst)
{
    return erd_mesh_render_with(mesh, dst, NULL);
}

void erd_render_options_init(erd_render_options *o)
{
    if (o == NULL)
        return;
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    o->threads = 1;
}

erd_status erd_mesh_render_with(const erd_mesh *mesh, erd_image *dst,
                                const erd_render_options *o)
{
    erd_render_options use;
    erd_render_options_init(&use);
    if (mesh == NULL || dst == NULL || !erdp_mesh_image_ok(mesh, dst) || dst->bits != mesh->bits)
        return ERD_E_INVALID_ARG;
    if (o != NULL && erdp_options_read(&use, sizeof use, o, sizeof use) != ERD_OK)
        return ERD_E_INVALID_ARG;
    return render_channels(mesh, dst->data, use.threads);
}

erd_status erd_mesh_render(const erd_mesh *mesh, erd_image **out)
{
    erd_image *img;
    erd_status st;
    if (mesh == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    st = erd_image_create(mesh->width, mesh->height, mesh->channels, mesh->bits, &mesh->alloc,
                          &img);
    if (st != ERD_OK)
        return st;
    st = erdp_render_channels(mesh, img->data);
    if (st != ERD_OK) {
        erd_image_destroy(img);
        return st;
    }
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
    if (mesh->channels != 1)
        return ERD_E_UNSUPPORTED;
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
