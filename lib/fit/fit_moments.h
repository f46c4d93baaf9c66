/* Per-face least-squares moments over the pixels each face owns
 * (docs/algorithms.md 8.4), gathered in one pass with the shared ownership
 * iterator: M_f = sum lambda lambda^T, r_f = sum lambda phi, s_f = sum phi^2,
 * n_f = pixel count. They give every face's quadratic error in O(1):
 * SE_f(z) = z^T M_f z - 2 r_f^T z + s_f. */
#ifndef ERDP_FIT_MOMENTS_H
#define ERDP_FIT_MOMENTS_H

#include "model/mesh_impl.h"
#include "model/span.h"

/* The moments of the faces base .. base + nfaces - 1 (all of a mesh's, or
 * a block of them when a fit streams them: erdp_moments_fill). */
typedef struct erdp_moments {
    uint32_t base, nfaces, cap;
    double *m;   /* 6 per face: the upper triangle of M row by row (erdp_moments_m) */
    double *r;   /* 3 per face */
    double *s;   /* 1 per face */
    uint32_t *n; /* 1 per face */
} erdp_moments;

/* Add the moments of run s of a face (its iterator it, inv = 1 / it->d,
 * de[i] = it->de[i] * inv) into the upper triangle of M, R and S. Each run
 * is summed in closed form over its pixels k = 0 .. n-1, along which the
 * barycentric coordinates are l + k de. */
void erdp_span_moments_add(const erdp_face_iter *it, const erdp_span *s, const uint16_t *img,
                           double inv, const double de[3], double M[9], double R[3], double *S);

/* The faces a thread of a fit's pixel loops takes at least: below that,
 * starting it costs more than it saves. */
#define ERDP_FIT_FACES_PER_TASK 2048u

/* Every face's moments, the faces split over up to `threads` threads
 * (erdp_thread_count's rules; the same values for every count). */
erd_status erdp_moments_compute(const erd_mesh *mesh, const uint16_t *img,
                                const erd_allocator *a, uint32_t threads, erdp_moments *out);
/* Room for the moments of `cap` faces (none held yet); ERD_E_NOMEM. */
erd_status erdp_moments_alloc(erdp_moments *mo, uint32_t cap, const erd_allocator *a);
/* The moments of faces f0 .. f1 - 1 (f1 - f0 <= mo->cap) into mo, as
 * erdp_moments_compute gives them. */
void erdp_moments_fill(const erd_mesh *mesh, const uint16_t *img, uint32_t threads, uint32_t f0,
                       uint32_t f1, erdp_moments *mo);
void erdp_moments_free(erdp_moments *mo, const erd_allocator *a);

/* The upper triangle of a symmetric 3x3 M (row-major), row by row, into u:
 * how the moments store M_f (and greedy insertion its face records). */
static inline void erdp_moments_pack(const double M[9], double u[6])
{
    u[0] = M[0];
    u[1] = M[1];
    u[2] = M[2];
    u[3] = M[4];
    u[4] = M[5];
    u[5] = M[8];
}

/* M_f of face f (one mo holds) in full, row-major, into M. */
static inline void erdp_moments_m(const erdp_moments *mo, uint32_t f, double M[9])
{
    const double *u = mo->m + 6 * (size_t)(f - mo->base);
    M[0] = u[0];
    M[1] = M[3] = u[1];
    M[2] = M[6] = u[2];
    M[4] = u[3];
    M[5] = M[7] = u[4];
    M[8] = u[5];
}

/* r_f and n_f of face f (one mo holds). */
static inline const double *erdp_moments_r(const erdp_moments *mo, uint32_t f)
{
    return mo->r + 3 * (size_t)(f - mo->base);
}

static inline uint32_t erdp_moments_n(const erdp_moments *mo, uint32_t f)
{
    return mo->n[f - mo->base];
}

/* Quadratic-model squared error of face f with corner values z. */
double erdp_moments_face_se(const erdp_moments *mo, uint32_t f, const double z[3]);

/* Quadratic-model total squared error of real wedge values u (mo holds
 * every face). */
double erdp_moments_total_se(const erd_mesh *mesh, const erdp_moments *mo, const double *u);

#endif
