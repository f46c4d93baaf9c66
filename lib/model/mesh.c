/* erd_mesh: construction from points/segments or a CDT, flat face arrays,
 * accessors and wedge values. */
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/cdt_impl.h"
#include "model/colour.h"
#include "model/mesh_impl.h"
#include "model/wedges.h"

erd_status erdp_mesh_fail(erd_mesh *m, erd_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    erdp_vformat(m->last_error, sizeof m->last_error, fmt, ap);
    va_end(ap);
    return st;
}

int erdp_mesh_plane_ok(const erd_mesh *m, const erd_image *image)
{
    return image != NULL && erd_image_width(image) == m->width &&
           erd_image_height(image) == m->height && erd_image_channels(image) == 1;
}

int erdp_mesh_image_ok(const erd_mesh *m, const erd_image *image)
{
    return image != NULL && erd_image_width(image) == m->width &&
           erd_image_height(image) == m->height && erd_image_channels(image) == m->channels;
}

static void mesh_free_arrays(erd_mesh *m)
{
    const erd_allocator *a = &m->alloc;
    if (m->face_v != m->tri_v)
        erdp_free(a, m->face_v);
    if (m->face_w != NULL)
        erdp_free(a, m->face_w);
    erdp_free(a, m->vxy);
    erdp_free(a, m->tri_v);
    erdp_free(a, m->tri_cons);
    erdp_free(a, m->face_t);
    erdp_free(a, m->vert_wfirst);
    erdp_free(a, m->wedge_vert);
    erdp_free(a, m->wedge_from);
    erdp_free(a, m->wedge_to);
    erdp_free(a, m->values);
    erdp_free(a, m->span_first);
    erdp_free(a, m->spans);
    erdp_grid_free(&m->grid, a);
}

erd_status erdp_mesh_set_grid(erd_mesh *m, const erdp_grid *g)
{
    erdp_grid_free(&m->grid, &m->alloc);
    return erdp_grid_copy(&m->grid, g, &m->alloc);
}

const erdp_grid *erdp_mesh_grid(const erd_mesh *m)
{
    return m != NULL && m->grid.level != NULL ? &m->grid : NULL;
}

void erd_mesh_destroy(erd_mesh *mesh)
{
    erd_allocator a;
    if (mesh == NULL)
        return;
    a = mesh->alloc;
    mesh_free_arrays(mesh);
    erd_cdt_destroy(mesh->cdt);
    erdp_free(&a, mesh);
}

static int cmp_u64(const void *pa, const void *pb)
{
    uint64_t a = *(const uint64_t *)pa, b = *(const uint64_t *)pb;
    return (a > b) - (a < b);
}

/* 1-D faces: segments between consecutive vertices along the line. */
static erd_status build_line_faces(erd_mesh *m)
{
    const erd_allocator *a = &m->alloc;
    uint32_t n = m->nverts, nf, i;
    uint64_t *key;
    if (n == 0)
        return ERD_E_INVALID_ARG;
    nf = n == 1 ? 1 : n - 1;
    key = erdp_malloc_array(a, n, sizeof *key);
    m->face_v = erdp_malloc_array(a, (size_t)nf * 3, sizeof(uint32_t));
    m->face_w = erdp_malloc_array(a, (size_t)nf * 3, sizeof(uint32_t));
    m->face_t = erdp_malloc_array(a, (size_t)nf * 2, sizeof(int32_t));
    if (key == NULL || m->face_v == NULL || m->face_w == NULL || m->face_t == NULL) {
        erdp_free(a, key);
        return ERD_E_NOMEM;
    }
    for (i = 0; i < n; i++) {
        int32_t t = m->height == 1 ? m->vxy[2 * i] : m->vxy[2 * i + 1];
        if ((m->height == 1 && m->vxy[2 * i + 1] != 0) || (m->width == 1 && m->vxy[2 * i] != 0)) {
            erdp_free(a, key);
            return ERD_E_INVALID_ARG;
        }
        key[i] = ((uint64_t)(uint32_t)t << 32) | i;
    }
    qsort(key, n, sizeof *key, cmp_u64);
    for (i = 0; i < nf; i++) {
        uint32_t va = (uint32_t)key[i], vb = (uint32_t)key[n == 1 ? 0 : i + 1];
        m->face_v[3 * i] = va;
        m->face_v[3 * i + 1] = m->face_v[3 * i + 2] = vb;
        m->face_w[3 * i] = m->vert_wfirst[va];
        m->face_w[3 * i + 1] = m->face_w[3 * i + 2] = m->vert_wfirst[vb];
        m->face_t[2 * i] = (int32_t)(key[i] >> 32);
        m->face_t[2 * i + 1] = (int32_t)(key[n == 1 ? 0 : i + 1] >> 32);
        if (i > 0 && m->face_t[2 * i] == m->face_t[2 * i - 2]) {
            erdp_free(a, key);
            return ERD_E_INVALID_ARG; /* two vertices at one position */
        }
    }
    erdp_free(a, key);
    m->nfaces = nf;
    return ERD_OK;
}

/* The mesh takes the wedge arrays of w; its faces are the ntris triangles
 * (2-D) or the segments between consecutive vertices (1-D). */
static erd_status take_wedges(erd_mesh *m, erdp_wedges *w, uint32_t ntris)
{
    m->nwedges = w->nwedges;
    m->nmulti = w->nmulti;
    m->vert_wfirst = w->vert_wfirst;
    m->wedge_vert = w->wedge_vert;
    m->wedge_from = w->wedge_from;
    m->wedge_to = w->wedge_to;
    if (m->one_d) {
        erdp_free(&m->alloc, w->corner_w);
        return build_line_faces(m);
    }
    m->nfaces = ntris;
    m->face_v = m->tri_v;
    m->face_w = w->corner_w;
    return ERD_OK;
}

erd_status erdp_mesh_build(uint32_t width, uint32_t height, uint32_t bits,
                           uint32_t nverts, const int32_t *xy, uint32_t ntris,
                           const uint32_t *tri_v, const uint32_t *tri_nbr,
                           const uint8_t *tri_cons, erd_cdt *cdt,
                           const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    erd_allocator a;
    erd_mesh *m;
    erdp_wedges w;
    uint32_t *nbr = NULL, i;
    size_t n3 = (size_t)ntris * 3;
    erd_status st;

    if (out == NULL || width == 0 || height == 0 || width > ERD_MAX_DIMENSION ||
        height > ERD_MAX_DIMENSION || bits < 1 || bits > 16 || nverts == 0 ||
        xy == NULL || (ntris > 0 && tri_v == NULL))
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: bad size, bit depth or arrays");
    if ((width == 1 || height == 1) != (ntris == 0))
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: triangles exist iff the domain is 2-D");
    st = erdp_allocator_resolve(alloc, &a);
    if (st != ERD_OK)
        return erdp_fail(err, st, "mesh: incomplete allocator");
    for (i = 0; i < nverts; i++)
        if (xy[2 * i] < 0 || xy[2 * i] >= (int32_t)width || xy[2 * i + 1] < 0 ||
            xy[2 * i + 1] >= (int32_t)height)
            return erdp_fail(err, ERD_E_OUT_OF_DOMAIN, "mesh: vertex %u outside the lattice", i);
    m = erdp_calloc(&a, 1, sizeof *m);
    if (m == NULL)
        return erdp_fail(err, ERD_E_NOMEM, "mesh: out of memory");
    m->alloc = a;
    m->width = width;
    m->height = height;
    m->bits = bits;
    m->maxval = (1u << bits) - 1u;
    m->one_d = ntris == 0;
    m->nverts = nverts;
    m->ntris = ntris;
    m->vxy = erdp_malloc_array(&a, nverts, 2 * sizeof(int32_t));
    m->tri_v = erdp_malloc_array(&a, n3 ? n3 : 1, sizeof(uint32_t));
    m->tri_cons = erdp_calloc(&a, ntris ? ntris : 1, 1);
    nbr = tri_nbr == NULL ? erdp_malloc_array(&a, n3 ? n3 : 1, sizeof(uint32_t)) : NULL;
    if (m->vxy == NULL || m->tri_v == NULL || m->tri_cons == NULL ||
        (tri_nbr == NULL && nbr == NULL)) {
        st = ERD_E_NOMEM;
        goto fail;
    }
    memcpy(m->vxy, xy, (size_t)nverts * 2 * sizeof(int32_t));
    if (n3)
        memcpy(m->tri_v, tri_v, n3 * sizeof(uint32_t));
    for (i = 0; i < ntris; i++) {
        const int32_t *p0, *p1, *p2;
        if (tri_v[3 * i] >= nverts || tri_v[3 * i + 1] >= nverts || tri_v[3 * i + 2] >= nverts) {
            st = ERD_E_INVALID_ARG;
            goto fail;
        }
        p0 = xy + 2 * tri_v[3 * i];
        p1 = xy + 2 * tri_v[3 * i + 1];
        p2 = xy + 2 * tri_v[3 * i + 2];
        if ((int64_t)(p1[0] - p0[0]) * (p2[1] - p0[1]) - (int64_t)(p1[1] - p0[1]) * (p2[0] - p0[0]) <= 0) {
            st = ERD_E_INVALID_ARG;
            goto fail;
        }
    }
    if (tri_nbr == NULL) {
        st = erdp_match_neighbours(nverts, ntris, tri_v, &a, nbr);
        if (st != ERD_OK)
            goto fail;
        tri_nbr = nbr;
    }
    /* constraint flags on both sides of every edge */
    if (tri_cons != NULL)
        for (i = 0; i < ntris; i++)
            m->tri_cons[i] = (uint8_t)(tri_cons[i] & 7u);
    for (i = 0; i < n3; i++) {
        uint32_t t = (uint32_t)(i / 3), k = (uint32_t)(i % 3), o = tri_nbr[i], j;
        if (!((m->tri_cons[t] >> k) & 1u) || o == ERD_NONE)
            continue;
        if (o >= ntris) {
            st = ERD_E_INVALID_ARG;
            goto fail;
        }
        for (j = 0; j < 3; j++)
            if (tri_v[3 * o + j] == tri_v[3 * t + (k + 1) % 3])
                m->tri_cons[o] |= (uint8_t)(1u << j);
    }
    for (i = 0; i < n3; i++) {
        uint32_t t = (uint32_t)(i / 3), k = (uint32_t)(i % 3), o = tri_nbr[i];
        /* count each constrained edge once: hull edges, or the side whose
         * triangle id is smaller */
        if (((m->tri_cons[t] >> k) & 1u) && (o == ERD_NONE || t < o))
            m->ncons++;
    }
    st = erdp_wedges_build(nverts, xy, ntris, tri_v, tri_nbr, m->tri_cons, &a, &w);
    if (st != ERD_OK)
        goto fail;
    st = take_wedges(m, &w, ntris);
    if (st != ERD_OK)
        goto fail;
    m->channels = 1;
    m->values = erdp_calloc(&a, m->nwedges, sizeof(uint16_t));
    if (m->values == NULL) {
        st = ERD_E_NOMEM;
        goto fail;
    }
    erdp_free(&a, nbr);
    m->cdt = cdt;
    *out = m;
    return ERD_OK;
fail:
    erdp_free(&a, nbr);
    mesh_free_arrays(m);
    erdp_free(&a, m);
    return erdp_fail(err, st, st == ERD_E_NOMEM ? "mesh: out of memory"
                              : st == ERD_E_INTERNAL ? "mesh: inconsistent vertex star"
                                                     : "mesh: invalid triangles");
}

/* The mesh of a finished triangulation, read from its own arrays (a CDT is
 * consistent by construction, so nothing is re-validated): vertices,
 * triangles with their constrained-edge masks, and the wedges walked along
 * its half-edges. Face ids are the CDT's triangle ids. */
erd_status erd_mesh_adopt_cdt(erd_cdt *cdt, uint32_t bits, const erd_allocator *alloc,
                              erd_mesh **out, erd_error *err)
{
    erd_allocator a;
    erd_mesh *m;
    erdp_wedges w;
    uint32_t nv, nt, v, t;
    size_t n3;
    erd_status st;

    if (cdt == NULL || out == NULL)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: NULL triangulation or output");
    if (bits < 1 || bits > 16)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: bad size, bit depth or arrays");
    st = erdp_allocator_resolve(alloc, &a);
    if (st != ERD_OK)
        return erdp_fail(err, st, "mesh: incomplete allocator");
    nv = cdt->nv;
    nt = cdt->degenerate ? 0 : cdt->nt;
    n3 = (size_t)nt * 3;
    erdp_cdt_shrink(cdt); /* the mesh keeps it for as long as it lives */
    if (nv == 0)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: bad size, bit depth or arrays");
    m = erdp_calloc(&a, 1, sizeof *m);
    if (m == NULL)
        return erdp_fail(err, ERD_E_NOMEM, "mesh: out of memory");
    m->alloc = a;
    m->width = cdt->w;
    m->height = cdt->h;
    m->bits = bits;
    m->maxval = (1u << bits) - 1u;
    m->one_d = nt == 0;
    m->nverts = nv;
    m->ntris = nt;
    m->ncons = cdt->degenerate ? 0 : cdt->ncons;
    m->vxy = erdp_malloc_array(&a, nv, 2 * sizeof(int32_t));
    m->tri_v = erdp_malloc_array(&a, n3 ? n3 : 1, sizeof(uint32_t));
    m->tri_cons = erdp_calloc(&a, nt ? nt : 1, 1);
    if (m->vxy == NULL || m->tri_v == NULL || m->tri_cons == NULL) {
        st = ERD_E_NOMEM;
        goto fail;
    }
    for (v = 0; v < nv; v++) {
        m->vxy[2 * (size_t)v] = cdt->vxy[v].x;
        m->vxy[2 * (size_t)v + 1] = cdt->vxy[v].y;
    }
    for (t = 0; t < nt; t++) {
        const uint32_t *p = cdt->tri + 6u * (size_t)t;
        m->tri_v[3 * (size_t)t] = p[0];
        m->tri_v[3 * (size_t)t + 1] = p[1];
        m->tri_v[3 * (size_t)t + 2] = p[2];
        m->tri_cons[t] = (uint8_t)((p[3] >> 31) | ((p[4] >> 31) << 1) | ((p[5] >> 31) << 2));
    }
    st = erdp_wedges_from_cdt(cdt, m->vxy, &a, &w);
    if (st != ERD_OK)
        goto fail;
    st = take_wedges(m, &w, nt);
    if (st != ERD_OK)
        goto fail;
    m->channels = 1;
    m->values = erdp_calloc(&a, m->nwedges ? m->nwedges : 1, sizeof(uint16_t));
    if (m->values == NULL) {
        st = ERD_E_NOMEM;
        goto fail;
    }
    m->cdt = cdt;
    *out = m;
    return ERD_OK;
fail:
    mesh_free_arrays(m);
    erdp_free(&a, m);
    return erdp_fail(err, st, st == ERD_E_NOMEM ? "mesh: out of memory"
                              : st == ERD_E_INTERNAL ? "mesh: inconsistent vertex star"
                                                     : "mesh: invalid triangles");
}

/* The constraints of a mesh description: segment s joins points
 * segments[2s] and segments[2s + 1] (of n), whose CDT vertices are ids[]. */
static erd_status insert_segments(erd_cdt *cdt, const uint32_t *ids, uint32_t n,
                                  const uint32_t *segments, uint32_t nsegments, erd_error *err)
{
    uint32_t s;
    for (s = 0; s < nsegments; s++) {
        uint32_t i0 = segments[2 * (size_t)s], i1 = segments[2 * (size_t)s + 1];
        erd_status st;
        if (i0 >= n || i1 >= n || ids[i0] == ids[i1])
            return erdp_fail(err, ERD_E_INVALID_ARG,
                             "mesh: segment %u has a bad or zero-length index pair", s);
        st = erd_cdt_insert_constraint(cdt, ids[i0], ids[i1]);
        if (st != ERD_OK)
            return erdp_fail(err, st, "mesh: segment %u: %s", s, erd_cdt_last_error(cdt));
    }
    return ERD_OK;
}

/* The resolved allocator and an empty triangulation of the lattice, for
 * the two constructions from points. */
static erd_status empty_cdt(uint32_t width, uint32_t height, const erd_allocator *alloc,
                            erd_allocator *a, erd_cdt **cdt, erd_error *err)
{
    erd_status st = erdp_allocator_resolve(alloc, a);
    if (st != ERD_OK)
        return erdp_fail(err, st, "mesh: incomplete allocator");
    st = erd_cdt_create(width, height, a, cdt);
    if (st != ERD_OK)
        return erdp_fail(err, st, "mesh: cannot create the triangulation (%ux%u)", width, height);
    return ERD_OK;
}

void erd_mesh_desc_init(erd_mesh_desc *d)
{
    if (d == NULL)
        return;
    memset(d, 0, sizeof *d);
    d->size = sizeof *d;
    d->bits = 8;
    d->channels = 1;
}

erd_status erd_mesh_create(const erd_mesh_desc *desc, const erd_allocator *alloc,
                           erd_mesh **out, erd_error *err)
{
    erd_mesh_desc d;
    erd_allocator a;
    erd_cdt *cdt = NULL;
    erd_mesh *m = NULL;
    uint32_t *ids = NULL, width, height, bits, npoints, nsegments;
    const int32_t *xy;
    const uint32_t *segments;
    erd_status st;

    erd_mesh_desc_init(&d);
    if (desc == NULL || out == NULL ||
        erdp_options_read(&d, sizeof d, desc, offsetof(erd_mesh_desc, channels)) != ERD_OK)
        return erdp_fail(err, ERD_E_INVALID_ARG,
                         "mesh: NULL description or output, or a description not set up by "
                         "erd_mesh_desc_init");
    width = d.width;
    height = d.height;
    bits = d.bits;
    npoints = d.npoints;
    xy = d.xy;
    nsegments = d.nsegments;
    segments = d.segments;
    if (bits < 1 || bits > 16 || (npoints > 0 && xy == NULL) ||
        (nsegments > 0 && segments == NULL))
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: NULL array or bad bit depth");
    if (d.channels < 1 || d.channels > ERD_IMAGE_MAX_CHANNELS)
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: %u channels (1..4)", d.channels);
    if (nsegments > 0 && (width == 1 || height == 1))
        return erdp_fail(err, ERD_E_UNSUPPORTED, "mesh: constraints on a 1-D domain");
    if ((st = empty_cdt(width, height, alloc, &a, &cdt, err)) != ERD_OK)
        return st;
    ids = erdp_malloc_array(&a, npoints ? npoints : 1, sizeof *ids);
    if (ids == NULL) {
        st = erdp_fail(err, ERD_E_NOMEM, "mesh: out of memory");
        goto fail;
    }
    if (npoints > 0) {
        st = erd_cdt_insert_points(cdt, npoints, xy, ids);
        if (st != ERD_OK && st != ERD_DUPLICATE) {
            st = erdp_fail(err, st, "mesh: point insertion failed: %s", erd_cdt_last_error(cdt));
            goto fail;
        }
    }
    if ((st = insert_segments(cdt, ids, npoints, segments, nsegments, err)) != ERD_OK)
        goto fail;
    erdp_free(&a, ids);
    ids = NULL;
    st = erd_mesh_adopt_cdt(cdt, bits, &a, &m, err);
    if (st != ERD_OK)
        goto fail;
    st = erd_mesh_set_channels(m, d.channels);
    if (st == ERD_OK && d.values != NULL) {
        uint32_t c;
        if (d.nvalues != m->nwedges)
            st = erdp_mesh_fail(m, ERD_E_INVALID_ARG,
                                "mesh: %u wedge values given, the mesh has %u", d.nvalues,
                                m->nwedges);
        for (c = 0; st == ERD_OK && c < d.channels; c++)
            st = erd_mesh_set_channel_values(m, c, d.values + (size_t)c * m->nwedges, d.nvalues);
    }
    if (st != ERD_OK) {
        erdp_fail(err, st, "%s", m->last_error);
        erd_mesh_destroy(m);
        return st;
    }
    *out = m;
    return ERD_OK;
fail:
    erdp_free(&a, ids);
    erd_cdt_destroy(cdt);
    return st;
}

erd_status erdp_mesh_create_sorted(uint32_t width, uint32_t height, uint32_t bits, uint32_t n,
                                   const int32_t *xy, uint32_t nsegments, const uint32_t *segments,
                                   const erd_allocator *alloc, erd_mesh **out, erd_error *err)
{
    erd_allocator a;
    erd_cdt *cdt = NULL;
    erd_mesh *m = NULL;
    uint32_t *ids = NULL, i, ncorner = 0;
    erd_status st;
    if (width == 1 || height == 1) {
        erd_mesh_desc d;
        erd_mesh_desc_init(&d);
        d.width = width;
        d.height = height;
        d.bits = bits;
        d.npoints = n;
        d.xy = xy;
        d.nsegments = nsegments;
        d.segments = segments;
        return erd_mesh_create(&d, alloc, out, err);
    }
    if (out == NULL || bits < 1 || bits > 16 || (n > 0 && xy == NULL) ||
        (nsegments > 0 && segments == NULL))
        return erdp_fail(err, ERD_E_INVALID_ARG, "mesh: NULL array or bad bit depth");
    if ((st = empty_cdt(width, height, alloc, &a, &cdt, err)) != ERD_OK)
        return st;
    st = erdp_cdt_build_sorted(cdt, n, xy, NULL);
    if (st != ERD_OK) {
        st = erdp_fail(err, st, "mesh: point insertion failed: %s", erd_cdt_last_error(cdt));
        goto fail;
    }
    if (nsegments > 0) {
        /* the ids erdp_cdt_build_sorted gave: corners 0..3, the others 4..
         * in order */
        ids = erdp_malloc_array(&a, n ? n : 1, sizeof *ids);
        if (ids == NULL) {
            st = erdp_fail(err, ERD_E_NOMEM, "mesh: out of memory");
            goto fail;
        }
        for (i = 0; i < n; i++) {
            int32_t x = xy[2 * (size_t)i], y = xy[2 * (size_t)i + 1];
            int cx = x == 0 ? 0 : (uint32_t)x == width - 1 ? 1 : -1;
            int cy = y == 0 ? 0 : (uint32_t)y == height - 1 ? 1 : -1;
            if (cx >= 0 && cy >= 0) {
                ids[i] = cy == 0 ? (uint32_t)cx : cx == 1 ? 2u : 3u;
                ncorner++;
            } else
                ids[i] = 4u + i - ncorner;
        }
    }
    if ((st = insert_segments(cdt, ids, n, segments, nsegments, err)) != ERD_OK)
        goto fail;
    erdp_free(&a, ids);
    ids = NULL;
    st = erd_mesh_adopt_cdt(cdt, bits, &a, &m, err);
    if (st != ERD_OK)
        goto fail;
    *out = m;
    return ERD_OK;
fail:
    erdp_free(&a, ids);
    erd_cdt_destroy(cdt);
    return st;
}

static void *dup_array(const erd_allocator *a, const void *src, size_t n, size_t elem, int *fail)
{
    void *p;
    if (src == NULL)
        return NULL;
    p = erdp_malloc_array(a, n ? n : 1, elem);
    if (p == NULL) {
        *fail = 1;
        return NULL;
    }
    memcpy(p, src, n * elem);
    return p;
}

erd_status erd_mesh_clone(const erd_mesh *mesh, erd_mesh **out)
{
    const erd_allocator *a;
    erd_mesh *m;
    int fail = 0;
    size_t n3;
    if (mesh == NULL || out == NULL)
        return ERD_E_INVALID_ARG;
    a = &mesh->alloc;
    m = erdp_malloc(a, sizeof *m);
    if (m == NULL)
        return ERD_E_NOMEM;
    *m = *mesh;
    m->span_first = NULL;
    m->spans = NULL;
    m->cdt = NULL;
    m->grid.level = NULL;
    if (mesh->grid.level != NULL && erdp_grid_copy(&m->grid, &mesh->grid, a) != ERD_OK)
        fail = 1;
    n3 = (size_t)mesh->ntris * 3;
    m->vxy = dup_array(a, mesh->vxy, (size_t)mesh->nverts * 2, sizeof(int32_t), &fail);
    m->tri_v = dup_array(a, mesh->tri_v, n3, sizeof(uint32_t), &fail);
    m->tri_cons = dup_array(a, mesh->tri_cons, mesh->ntris, 1, &fail);
    m->face_v = mesh->face_v == mesh->tri_v
                    ? m->tri_v
                    : dup_array(a, mesh->face_v, (size_t)mesh->nfaces * 3, sizeof(uint32_t), &fail);
    m->face_w = dup_array(a, mesh->face_w, (size_t)mesh->nfaces * 3, sizeof(uint32_t), &fail);
    m->face_t = mesh->face_t ? dup_array(a, mesh->face_t, (size_t)mesh->nfaces * 2, sizeof(int32_t), &fail) : NULL;
    m->vert_wfirst = dup_array(a, mesh->vert_wfirst, (size_t)mesh->nverts + 1, sizeof(uint32_t), &fail);
    m->wedge_vert = dup_array(a, mesh->wedge_vert, mesh->nwedges, sizeof(uint32_t), &fail);
    m->wedge_from = dup_array(a, mesh->wedge_from, mesh->nwedges, sizeof(uint32_t), &fail);
    m->wedge_to = dup_array(a, mesh->wedge_to, mesh->nwedges, sizeof(uint32_t), &fail);
    m->values = dup_array(a, mesh->values, (size_t)mesh->nwedges * mesh->channels,
                          sizeof(uint16_t), &fail);
    if (!fail && mesh->cdt != NULL && erd_cdt_clone(mesh->cdt, &m->cdt) != ERD_OK)
        fail = 1;
    if (fail) {
        erd_mesh_destroy(m);
        return ERD_E_NOMEM;
    }
    m->last_error[0] = '\0';
    *out = m;
    return ERD_OK;
}

/* ------------------------------------------------------------- accessors */

const char *erd_mesh_last_error(const erd_mesh *mesh)
{
    return mesh == NULL ? "" : mesh->last_error;
}
const erd_cdt *erd_mesh_cdt(const erd_mesh *mesh) { return mesh ? mesh->cdt : NULL; }
uint32_t erd_mesh_width(const erd_mesh *mesh) { return mesh ? mesh->width : 0; }
uint32_t erd_mesh_height(const erd_mesh *mesh) { return mesh ? mesh->height : 0; }
uint32_t erd_mesh_bits(const erd_mesh *mesh) { return mesh ? mesh->bits : 0; }
uint32_t erd_mesh_vertex_count(const erd_mesh *mesh) { return mesh ? mesh->nverts : 0; }
uint32_t erd_mesh_triangle_count(const erd_mesh *mesh) { return mesh ? mesh->ntris : 0; }
uint32_t erd_mesh_constrained_edge_count(const erd_mesh *mesh) { return mesh ? mesh->ncons : 0; }
uint32_t erd_mesh_wedge_count(const erd_mesh *mesh) { return mesh ? mesh->nwedges : 0; }
uint32_t erd_mesh_multi_wedge_vertex_count(const erd_mesh *mesh) { return mesh ? mesh->nmulti : 0; }

erd_status erd_mesh_vertex(const erd_mesh *mesh, uint32_t v, int32_t *x, int32_t *y)
{
    if (mesh == NULL || v >= mesh->nverts)
        return ERD_E_INVALID_ARG;
    if (x)
        *x = mesh->vxy[2 * v];
    if (y)
        *y = mesh->vxy[2 * v + 1];
    return ERD_OK;
}

erd_status erd_mesh_triangle(const erd_mesh *mesh, uint32_t t, uint32_t v[3], uint8_t *constrained)
{
    if (mesh == NULL || t >= mesh->ntris)
        return ERD_E_INVALID_ARG;
    if (v)
        memcpy(v, mesh->tri_v + 3 * (size_t)t, 3 * sizeof(uint32_t));
    if (constrained)
        *constrained = mesh->tri_cons[t];
    return ERD_OK;
}

erd_status erd_mesh_vertex_wedges(const erd_mesh *mesh, uint32_t v, uint32_t *first, uint32_t *count)
{
    if (mesh == NULL || v >= mesh->nverts)
        return ERD_E_INVALID_ARG;
    if (first)
        *first = mesh->vert_wfirst[v];
    if (count)
        *count = mesh->vert_wfirst[v + 1] - mesh->vert_wfirst[v];
    return ERD_OK;
}

erd_status erd_mesh_wedge_vertex(const erd_mesh *mesh, uint32_t wedge, uint32_t *vertex)
{
    if (mesh == NULL || wedge >= mesh->nwedges || vertex == NULL)
        return ERD_E_INVALID_ARG;
    *vertex = mesh->wedge_vert[wedge];
    return ERD_OK;
}

erd_status erd_mesh_corner_wedge(const erd_mesh *mesh, uint32_t triangle, uint32_t corner,
                                 uint32_t *wedge)
{
    if (mesh == NULL || mesh->one_d || triangle >= mesh->ntris || corner > 2 || wedge == NULL)
        return ERD_E_INVALID_ARG;
    *wedge = mesh->face_w[3 * (size_t)triangle + corner];
    return ERD_OK;
}

const uint32_t *erdp_mesh_corner_wedges(const erd_mesh *m)
{
    return m == NULL || m->one_d || m->ntris == 0 ? NULL : m->face_w;
}

erd_status erd_mesh_get_wedge_values(const erd_mesh *mesh, uint16_t *values, uint32_t cap)
{
    if (mesh == NULL || (values == NULL && cap > 0))
        return ERD_E_INVALID_ARG;
    if (cap < mesh->nwedges)
        return ERD_E_BUFFER_TOO_SMALL;
    memcpy(values, mesh->values, (size_t)mesh->nwedges * sizeof(uint16_t));
    return ERD_OK;
}

const uint16_t *erd_mesh_wedge_values(const erd_mesh *mesh)
{
    return mesh ? mesh->values : NULL;
}

erd_status erd_mesh_set_wedge_values(erd_mesh *mesh, const uint16_t *values, uint32_t count)
{
    return erd_mesh_set_channel_values(mesh, 0, values, count);
}

uint32_t erd_mesh_channels(const erd_mesh *mesh) { return mesh ? mesh->channels : 0; }

const uint16_t *erd_mesh_channel_values(const erd_mesh *mesh, uint32_t channel)
{
    return mesh != NULL && channel < mesh->channels ? erdp_mesh_plane(mesh, channel) : NULL;
}

erd_status erd_mesh_set_channels(erd_mesh *mesh, uint32_t channels)
{
    uint16_t *nv;
    uint32_t c, k;
    if (mesh == NULL)
        return ERD_E_INVALID_ARG;
    if (channels < 1 || channels > ERD_IMAGE_MAX_CHANNELS)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "mesh: %u channels (1..4)", channels);
    if (channels == mesh->channels)
        return ERD_OK;
    nv = erdp_malloc_array(&mesh->alloc, (size_t)mesh->nwedges * channels + 1, sizeof *nv);
    if (nv == NULL)
        return erdp_mesh_fail(mesh, ERD_E_NOMEM, "mesh: out of memory");
    /* grey and luma are channel 0 in every model, Co and Cg 1 and 2 of the
     * colour ones; alpha is the last channel */
    for (c = 0; c < channels; c++) {
        uint16_t *dst = nv + (size_t)c * mesh->nwedges;
        uint32_t from = ERD_NONE;
        if (c == 0)
            from = 0;
        else if (c == channels - 1 && (channels == 2 || channels == 4) &&
                 (mesh->channels == 2 || mesh->channels == 4))
            from = mesh->channels - 1;              /* alpha to alpha */
        else if (c <= 2 && channels >= 3 && mesh->channels >= 3)
            from = c;                               /* Co, Cg */
        if (from != ERD_NONE) {
            memcpy(dst, erdp_mesh_plane(mesh, from), (size_t)mesh->nwedges * sizeof *dst);
        } else {
            uint16_t n = erdp_colour_neutral(channels, c, mesh->bits);
            for (k = 0; k < mesh->nwedges; k++)
                dst[k] = n;
        }
    }
    erdp_free(&mesh->alloc, mesh->values);
    mesh->values = nv;
    mesh->channels = channels;
    return ERD_OK;
}

erd_status erd_mesh_set_channel_values(erd_mesh *mesh, uint32_t channel, const uint16_t *values,
                                       uint32_t count)
{
    uint32_t k;
    if (mesh == NULL || values == NULL)
        return ERD_E_INVALID_ARG;
    if (channel >= mesh->channels)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "mesh: channel %u of %u", channel,
                              mesh->channels);
    if (count != mesh->nwedges)
        return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG, "mesh: %u wedge values given, the mesh has %u",
                              count, mesh->nwedges);
    for (k = 0; k < count; k++)
        if (values[k] > mesh->maxval)
            return erdp_mesh_fail(mesh, ERD_E_INVALID_ARG,
                                  "mesh: wedge value %u (= %u) exceeds 2^%u - 1", k,
                                  (unsigned)values[k], mesh->bits);
    memcpy(erdp_mesh_plane(mesh, channel), values, (size_t)count * sizeof(uint16_t));
    return ERD_OK;
}
