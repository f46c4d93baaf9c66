/* One pass over the owned pixels of every face (see fit_moments.h).
 *
 * Along a run the barycentric coordinates are affine in the pixel offset k,
 * so sum lambda_i lambda_j has a closed form per run; only sum phi and
 * sum k*phi (exact 64-bit integers) and sum phi^2 need the pixels. */
#include <string.h>

#include "fit/fit_moments.h"
#include "model/span.h"
#include "util/threads.h"

void erdp_moments_free(erdp_moments *mo, const erd_allocator *a)
{
    erdp_free(a, mo->m);
    erdp_free(a, mo->r);
    erdp_free(a, mo->s);
    erdp_free(a, mo->n);
    memset(mo, 0, sizeof *mo);
}

void erdp_span_moments_add(const erdp_face_iter *it, const erdp_span *s, const uint16_t *img,
                           double inv, const double de[3], double M[9], double R[3], double *S)
{
    const uint16_t *p = img + s->start;
    uint64_t s0 = 0, s1 = 0, s2 = 0, k;
    double n = (double)s->count, S1 = n * (n - 1.0) * 0.5,
           S2 = (n - 1.0) * n * (2.0 * n - 1.0) / 6.0, l[3];
    int64_t e[3];
    int i, j;
    for (k = 0; k < s->count; k++) {
        uint64_t v = p[k];
        s0 += v;
        s1 += k * v;
        s2 += v * v;
    }
    erdp_span_e(it, s, e);
    for (i = 0; i < 3; i++)
        l[i] = (double)e[i] * inv;
    for (i = 0; i < 3; i++) {
        for (j = i; j < 3; j++)
            M[3 * i + j] +=
                n * l[i] * l[j] + (l[i] * de[j] + l[j] * de[i]) * S1 + de[i] * de[j] * S2;
        R[i] += l[i] * (double)s0 + de[i] * (double)s1;
    }
    *S += (double)s2;
}

typedef struct moments_job {
    const erd_mesh *mesh;
    const uint16_t *img;
    erdp_moments *mo;
    uint32_t f0;
} moments_job;

static void moments_range(void *ctx, uint32_t t, uint32_t begin, uint32_t end)
{
    const moments_job *j = ctx;
    const erd_mesh *mesh = j->mesh;
    erdp_moments *mo = j->mo;
    uint32_t i0;
    (void)t;
    for (i0 = begin; i0 < end; i0++) {
        uint32_t f = j->f0 + i0;
        erdp_face_walk wk;
        erdp_span s;
        double M[9] = {0}, R[3] = {0}, S = 0.0, inv, de[3], *u = mo->m + 6 * (size_t)i0;
        uint64_t cnt = 0;
        int i;
        erdp_face_walk_init(&wk, mesh, f);
        inv = 1.0 / (double)wk.it.d;
        for (i = 0; i < 3; i++)
            de[i] = (double)wk.it.de[i] * inv;
        while (erdp_face_walk_next(&wk, &s)) {
            erdp_span_moments_add(&wk.it, &s, j->img, inv, de, M, R, &S);
            cnt += s.count;
        }
        erdp_moments_pack(M, u);
        memcpy(mo->r + 3 * (size_t)i0, R, sizeof R);
        mo->s[i0] = S;
        mo->n[i0] = cnt > UINT32_MAX ? UINT32_MAX : (uint32_t)cnt;
    }
}

erd_status erdp_moments_alloc(erdp_moments *mo, uint32_t cap, const erd_allocator *a)
{
    memset(mo, 0, sizeof *mo);
    mo->cap = cap;
    mo->m = erdp_malloc_array(a, (size_t)cap * 6 + 1, sizeof(double));
    mo->r = erdp_malloc_array(a, (size_t)cap * 3 + 1, sizeof(double));
    mo->s = erdp_malloc_array(a, (size_t)cap + 1, sizeof(double));
    mo->n = erdp_malloc_array(a, (size_t)cap + 1, sizeof(uint32_t));
    if (mo->m == NULL || mo->r == NULL || mo->s == NULL || mo->n == NULL) {
        erdp_moments_free(mo, a);
        return ERD_E_NOMEM;
    }
    return ERD_OK;
}

void erdp_moments_fill(const erd_mesh *mesh, const uint16_t *img, uint32_t threads, uint32_t f0,
                       uint32_t f1, erdp_moments *mo)
{
    moments_job j;
    j.mesh = mesh;
    j.img = img;
    j.mo = mo;
    j.f0 = f0;
    mo->base = f0;
    mo->nfaces = f1 - f0;
    (void)erdp_parallel_ranges(threads, f1 - f0, ERDP_FIT_FACES_PER_TASK, moments_range, &j);
}

erd_status erdp_moments_compute(const erd_mesh *mesh, const uint16_t *img,
                                const erd_allocator *a, uint32_t threads, erdp_moments *out)
{
    erd_status st = erdp_moments_alloc(out, mesh->nfaces, a);
    if (st != ERD_OK)
        return st;
    erdp_moments_fill(mesh, img, threads, 0, mesh->nfaces, out);
    return ERD_OK;
}

double erdp_moments_face_se(const erdp_moments *mo, uint32_t f, const double z[3])
{
    const double *r = erdp_moments_r(mo, f);
    double M[9], q = 0.0;
    int i, j;
    erdp_moments_m(mo, f, M);
    for (i = 0; i < 3; i++) {
        double row = 0.0;
        for (j = 0; j < 3; j++)
            row += M[3 * i + j] * z[j];
        q += z[i] * (row - 2.0 * r[i]);
    }
    return q + mo->s[f - mo->base];
}

double erdp_moments_total_se(const erd_mesh *mesh, const erdp_moments *mo, const double *u)
{
    double total = 0.0;
    uint32_t f;
    for (f = mo->base; f < mo->base + mo->nfaces; f++) {
        const uint32_t *w = mesh->face_w + 3 * (size_t)f;
        double z[3];
        z[0] = u[w[0]];
        z[1] = u[w[1]];
        z[2] = u[w[2]];
        total += erdp_moments_face_se(mo, f, z);
    }
    return total;
}
