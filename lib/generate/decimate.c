/*
 * Decimation of an over-complete point set (decimate.h).
 *
 * Why: error diffusion spends points in proportion to a density, including
 * where the fitted mesh turns out not to need them (a locally planar
 * surface); dithering some more points than wanted and dropping those the
 * fit shows to be nearly collinear with their neighbours leaves the points
 * where the surface bends. Scored on one fit per batch; the generator
 * calls it in two rounds (generate.c, DECIMATE_FIRST_SHARE); measured on the
 * tuning images (docs/tuning.md 5).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "generate/decimate.h"

/* How much of a point's neighbourhood may go in the same batch before it
 * cannot: a dropped neighbour counts once per face it shares with the point
 * (the neighbour lists below hold it once per face), so twice across an
 * interior edge, and 4 lets a point go while at most two interior
 * neighbours have gone. A point's significance assumes its neighbours stay;
 * without a bound, the runs of nearly coplanar points error diffusion lays
 * along the image border went all at once on bull, which no tuning image
 * showed (docs/tuning.md 5.3). */
#define DECIMATE_NEIGHBOURS 4u

/* Per vertex: the sums of the least-squares plane through its neighbours'
 * corner values, in coordinates relative to the vertex, the star area and
 * the vertex's own value. */
typedef struct star_sums {
    double s1, sx, sy, sxx, sxy, syy, sz, sxz, syz;
    double area, z;
    int blocked;
} star_sums;

typedef struct ranked {
    double sig;
    uint32_t idx;
} ranked;

/* Least significant first; ties: the later point first. */
static int rank_cmp(const void *pa, const void *pb)
{
    const ranked *a = pa, *b = pb;
    if (a->sig != b->sig)
        return a->sig < b->sig ? -1 : 1;
    return a->idx > b->idx ? -1 : a->idx < b->idx ? 1 : 0;
}

/* Value at the vertex of the plane fitted to its neighbours; 0 when the
 * normal equations are singular (collinear neighbours). */
static int plane_at_vertex(const star_sums *s, double *z0)
{
    const double a = s->s1, b = s->sx, c = s->sy, d = s->sxx, e = s->sxy, f = s->syy;
    const double det = a * (d * f - e * e) - b * (b * f - e * c) + c * (b * e - d * c);
    if (!(fabs(det) > 1e-9 * (1.0 + a * d * f)))
        return 0;
    *z0 = (s->sz * (d * f - e * e) - b * (s->sxz * f - e * s->syz) +
           c * (s->sxz * e - d * s->syz)) / det;
    return 1;
}

static double significance(const star_sums *s)
{
    double z0, r;
    if (s->blocked || s->s1 < 3.0 || !plane_at_vertex(s, &z0))
        return HUGE_VAL;
    r = s->z - z0;
    return r * r * s->area / 6.0;
}

erd_status erdp_decimate_points(const erd_mesh *mesh, const int32_t *xy, uint32_t n,
                                uint32_t nfixed, uint32_t k, const erd_allocator *a,
                                int32_t *out, uint32_t *removed)
{
    const uint16_t *val = erd_mesh_wedge_values(mesh);
    uint32_t nt = erd_mesh_triangle_count(mesh), t, i, nfree, o, done_k = 0, skipped = 0;
    star_sums *st = NULL;
    ranked *rk = NULL;
    uint8_t *mark = NULL; /* 1: dropped; else 0, or 1 + its dropped neighbours */
    uint32_t *nb_start = NULL, *nb = NULL;
    erd_status status = ERD_OK;
    if (mesh == NULL || xy == NULL || out == NULL || a == NULL || val == NULL ||
        removed == NULL || nfixed > n || k > n - nfixed || erd_mesh_vertex_count(mesh) != n)
        return ERD_E_INVALID_ARG;
    *removed = 0;
    if (k == 0) {
        memcpy(out, xy, (size_t)n * 2 * sizeof *out);
        return ERD_OK;
    }
    for (i = 0; i < n; i++) {
        int32_t x, y;
        if (erd_mesh_vertex(mesh, i, &x, &y) != ERD_OK || x != xy[2 * i] || y != xy[2 * i + 1])
            return ERD_E_INVALID_ARG;
    }
    if ((size_t)nt * 6 > UINT32_MAX)
        return ERD_E_LIMIT;
    nfree = n - nfixed;
    st = erdp_calloc(a, n, sizeof *st);
    rk = erdp_malloc_array(a, nfree, sizeof *rk);
    mark = erdp_calloc(a, n, 1);
    nb_start = erdp_calloc(a, (size_t)n + 1, sizeof *nb_start);
    nb = erdp_malloc_array(a, (size_t)nt * 6 + 1, sizeof *nb);
    if (st == NULL || rk == NULL || mark == NULL || nb_start == NULL || nb == NULL) {
        status = ERD_E_NOMEM;
        goto done;
    }
    for (t = 0; t < nt; t++) {
        uint32_t v[3], wd[3], c;
        uint8_t cons;
        double area;
        if (erd_mesh_triangle(mesh, t, v, &cons) != ERD_OK) {
            status = ERD_E_INVALID_ARG;
            goto done;
        }
        for (c = 0; c < 3; c++)
            if (erd_mesh_corner_wedge(mesh, t, c, &wd[c]) != ERD_OK) {
                status = ERD_E_INVALID_ARG;
                goto done;
            }
        area = 0.5 * fabs((double)(xy[2 * v[1]] - xy[2 * v[0]]) *
                              (double)(xy[2 * v[2] + 1] - xy[2 * v[0] + 1]) -
                          (double)(xy[2 * v[2]] - xy[2 * v[0]]) *
                              (double)(xy[2 * v[1] + 1] - xy[2 * v[0] + 1]));
        for (c = 0; c < 3; c++) {
            star_sums *s = &st[v[c]];
            uint32_t j;
            nb_start[v[c] + 1] += 2;
            /* edges c -> c+1 (bit c) and c+2 -> c (bit c+2) touch corner c */
            s->blocked |= (cons >> c & 1u) | (cons >> ((c + 2) % 3) & 1u);
            s->area += area;
            s->z = (double)val[wd[c]];
            /* each neighbour appears in two faces of an interior star: equal
             * weights, so the plane is the same */
            for (j = 1; j <= 2; j++) {
                uint32_t q = v[(c + j) % 3];
                double dx = (double)(xy[2 * q] - xy[2 * v[c]]);
                double dy = (double)(xy[2 * q + 1] - xy[2 * v[c] + 1]);
                double z = (double)val[wd[(c + j) % 3]];
                s->s1 += 1.0;
                s->sx += dx;
                s->sy += dy;
                s->sxx += dx * dx;
                s->sxy += dx * dy;
                s->syy += dy * dy;
                s->sz += z;
                s->sxz += z * dx;
                s->syz += z * dy;
            }
        }
    }
    /* neighbour lists (a neighbour is listed once per face it shares):
     * nb_start[v + 1] counted 2 per corner above; prefix sums give the
     * starts, and filling moves each start to the end of its list, so a
     * shift by one entry restores them */
    for (i = 0; i < n; i++)
        nb_start[i + 1] += nb_start[i];
    for (t = 0; t < nt; t++) {
        uint32_t v[3], c;
        (void)erd_mesh_triangle(mesh, t, v, NULL);
        for (c = 0; c < 3; c++) {
            nb[nb_start[v[c]]++] = v[(c + 1) % 3];
            nb[nb_start[v[c]]++] = v[(c + 2) % 3];
        }
    }
    memmove(nb_start + 1, nb_start, (size_t)n * sizeof *nb_start);
    nb_start[0] = 0;
    for (i = 0; i < nfree; i++) {
        rk[i].idx = nfixed + i;
        rk[i].sig = significance(&st[nfixed + i]);
    }
    qsort(rk, nfree, sizeof *rk, rank_cmp);
    /* least significant first; a point is dropped only while at most
     * DECIMATE_NEIGHBOURS face-sharings with dropped neighbours have been
     * counted in this batch (mark: 1 dropped, else 0 or 1 + that count) */
    for (i = 0; i < nfree && done_k < k; i++) {
        uint32_t v = rk[i].idx, j;
        if (mark[v] == 1 || mark[v] > DECIMATE_NEIGHBOURS + 1) {
            skipped += rk[i].sig != HUGE_VAL;
            continue;
        }
        if (rk[i].sig == HUGE_VAL && skipped > 0)
            break; /* the skipped ones come first, in a later call */
        mark[v] = 1;
        done_k++;
        for (j = nb_start[v]; j < nb_start[v + 1]; j++) {
            uint8_t *q = &mark[nb[j]];
            if (*q != 1 && *q <= DECIMATE_NEIGHBOURS + 1)
                *q = *q == 0 ? 2 : (uint8_t)(*q + 1);
        }
    }
    for (i = 0, o = 0; i < n; i++)
        if (mark[i] != 1) {
            out[2 * o] = xy[2 * i];
            out[2 * o + 1] = xy[2 * i + 1];
            o++;
        }
    *removed = done_k;
done:
    erdp_free(a, st);
    erdp_free(a, rk);
    erdp_free(a, mark);
    erdp_free(a, nb_start);
    erdp_free(a, nb);
    return status;
}
