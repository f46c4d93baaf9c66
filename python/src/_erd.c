/*
 * _erd: the thin C layer of the Python package `erd` over liberd's C API.
 *
 * Everything pythonic (argument checks, dtypes, shapes, names) lives in
 * erd/__init__.py; this file only moves bytes between Python buffers and
 * liberd handles, maps erd_status to the Python exception classes that
 * erd/__init__.py registers, and releases the GIL around every liberd call
 * that does real work. Arrays cross through the buffer protocol only (no
 * numpy C API), so the module works with any numpy.
 *
 * Threads: liberd has no global state and calls on a const mesh never write
 * it, so the GIL is released around generate, decode, encode, render, image
 * reading, writing and comparing, and around the loops that copy samples or
 * fill mesh arrays. A MeshHandle is never mutated after creation, so threads
 * may share one.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <erd.h>

/* ------------------------------------------------------------- errors */

/* Set once by erd/__init__.py: {status code: exception class} and the base
 * class for codes it does not know. */
static PyObject *error_classes = NULL; /* dict */
static PyObject *error_base = NULL;

/* Raise the erd.Error subclass of `status` with the library's message (or
 * the status's own description when the message is empty). Returns NULL. */
static PyObject *raise_status(erd_status status, const char *message)
{
    PyObject *key, *cls = NULL, *exc, *msg;
    const char *name = erd_status_name(status);
    if (message == NULL || message[0] == '\0')
        message = erd_status_string(status);
    if (error_classes == NULL || error_base == NULL) {
        PyErr_Format(PyExc_RuntimeError, "%s: %s", name, message);
        return NULL;
    }
    key = PyLong_FromLong((long)status);
    if (key == NULL)
        return NULL;
    cls = PyDict_GetItemWithError(error_classes, key); /* borrowed */
    Py_DECREF(key);
    if (cls == NULL) {
        if (PyErr_Occurred())
            return NULL;
        cls = error_base;
    }
    /* The message may hold an OS error text in the locale's encoding. */
    msg = PyUnicode_DecodeUTF8(message, (Py_ssize_t)strlen(message), "replace");
    if (msg == NULL)
        return NULL;
    exc = PyObject_CallFunction(cls, "sO", name, msg);
    Py_DECREF(msg);
    if (exc == NULL)
        return NULL;
    PyErr_SetObject((PyObject *)Py_TYPE(exc), exc);
    Py_DECREF(exc);
    return NULL;
}

static PyObject *raise_err(erd_status status, const erd_error *err)
{
    return raise_status(status, err->message);
}

static void err_clear(erd_error *err)
{
    err->status = ERD_OK;
    err->message[0] = '\0';
}

/* ------------------------------------------------------------ buffers */

/* The element format of a buffer without byte-order prefixes that mean
 * native order ('@', '='; '<' on little-endian hosts). */
static char buffer_code(const Py_buffer *view)
{
    const char *f = view->format ? view->format : "B";
    const uint16_t one = 1;
    const int little = *(const uint8_t *)&one == 1;
    while (*f == '@' || *f == '=' || (little && *f == '<') || (!little && (*f == '>' || *f == '!')))
        f++;
    return f[0] != '\0' && f[1] == '\0' ? f[0] : '?';
}

/* A C-contiguous buffer of n items of one of the given codes ("BH", "i"),
 * writable if asked. On failure sets TypeError/ValueError, returns -1. */
static int get_items(PyObject *obj, Py_buffer *view, const char *codes, Py_ssize_t n,
                     int writable, const char *what)
{
    int flags = PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0);
    char code;
    if (PyObject_GetBuffer(obj, view, flags) != 0)
        return -1;
    code = buffer_code(view);
    if (strchr(codes, code) == NULL || code == '\0') {
        PyErr_Format(PyExc_TypeError, "%s: unexpected buffer format '%s'", what,
                     view->format ? view->format : "B");
        PyBuffer_Release(view);
        return -1;
    }
    if (view->len != n * view->itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd items, got %zd", what, n,
                     view->len / (view->itemsize ? view->itemsize : 1));
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------- images */

/* Copy a C-contiguous uint8 ('B') or uint16 ('H') buffer of
 * width*height*channels samples (rows, columns, channels interleaved) into a
 * new erd_image of `channels` and `bits`, refusing samples above
 * 2^bits - 1 (ValueError naming the first one). */
static int image_from_buffer(PyObject *obj, uint32_t width, uint32_t height, uint32_t channels,
                             uint32_t bits, erd_image **out)
{
    Py_buffer view;
    erd_image *img = NULL;
    erd_status st;
    size_t n = (size_t)width * height * channels, i, bad = (size_t)-1;
    uint32_t maxv;
    if (bits < 1 || bits > 16) {
        PyErr_SetString(PyExc_ValueError, "bits must be in 1..16");
        return -1;
    }
    if (channels < 1 || channels > ERD_IMAGE_MAX_CHANNELS) {
        PyErr_SetString(PyExc_ValueError, "channels must be in 1..4");
        return -1;
    }
    if (get_items(obj, &view, "BH", (Py_ssize_t)n, 0, "image") != 0)
        return -1;
    maxv = (1u << bits) - 1u;
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_create(width, height, channels, bits, NULL, &img);
    if (st == ERD_OK) {
        uint16_t *d = erd_image_data(img);
        if (view.itemsize == 1) {
            const uint8_t *s = (const uint8_t *)view.buf;
            for (i = 0; i < n; i++)
                d[i] = s[i];
        } else {
            memcpy(d, view.buf, n * sizeof(uint16_t));
        }
        if (maxv < (view.itemsize == 1 ? 255u : 65535u))
            for (i = 0; i < n; i++)
                if (d[i] > maxv) {
                    bad = i;
                    break;
                }
    }
    Py_END_ALLOW_THREADS
    if (st != ERD_OK) {
        PyBuffer_Release(&view);
        raise_status(st, "");
        return -1;
    }
    if (bad != (size_t)-1) {
        size_t pixel = bad / channels;
        if (channels == 1)
            PyErr_Format(PyExc_ValueError,
                         "sample %u at row %zu, column %zu exceeds %u, the largest %u-bit value",
                         (unsigned)erd_image_data(img)[bad], pixel / width, pixel % width,
                         (unsigned)maxv, (unsigned)bits);
        else
            PyErr_Format(PyExc_ValueError,
                         "sample %u at row %zu, column %zu, channel %zu exceeds %u, the "
                         "largest %u-bit value",
                         (unsigned)erd_image_data(img)[bad], pixel / width, pixel % width,
                         bad % channels, (unsigned)maxv, (unsigned)bits);
        erd_image_destroy(img);
        PyBuffer_Release(&view);
        return -1;
    }
    PyBuffer_Release(&view);
    *out = img;
    return 0;
}

/* Call alloc(height, width, channels, bits) for a writable C-contiguous
 * uint8/uint16 array of height*width*channels items ((H, W) or (H, W, C)
 * on the Python side) and copy the image into it. Returns the array (new
 * reference). */
static PyObject *image_to_array(const erd_image *img, PyObject *alloc)
{
    uint32_t w = erd_image_width(img), h = erd_image_height(img), bits = erd_image_bits(img);
    uint32_t channels = erd_image_channels(img);
    size_t n = (size_t)w * h * channels, i;
    Py_buffer view;
    PyObject *arr = PyObject_CallFunction(alloc, "IIII", (unsigned)h, (unsigned)w,
                                          (unsigned)channels, (unsigned)bits);
    if (arr == NULL)
        return NULL;
    if (get_items(arr, &view, "BH", (Py_ssize_t)n, 1, "image array") != 0) {
        Py_DECREF(arr);
        return NULL;
    }
    if (view.itemsize == 1 && bits > 8) {
        PyErr_SetString(PyExc_TypeError, "image array: uint8 cannot hold the samples");
        PyBuffer_Release(&view);
        Py_DECREF(arr);
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    {
        const uint16_t *s = erd_image_cdata(img);
        if (view.itemsize == 1) {
            uint8_t *d = (uint8_t *)view.buf;
            for (i = 0; i < n; i++)
                d[i] = (uint8_t)s[i];
        } else {
            memcpy(view.buf, s, n * sizeof(uint16_t));
        }
    }
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&view);
    return arr;
}

/* Read an image; returns (array, bits). */
static PyObject *finish_read(erd_status st, erd_image *img, const erd_error *err,
                             PyObject *alloc)
{
    PyObject *arr, *res;
    if (st != ERD_OK)
        return raise_err(st, err);
    arr = image_to_array(img, alloc);
    if (arr == NULL) {
        erd_image_destroy(img);
        return NULL;
    }
    res = Py_BuildValue("(NI)", arr, (unsigned)erd_image_bits(img));
    erd_image_destroy(img);
    return res;
}

static PyObject *py_read_image_file(PyObject *self, PyObject *args)
{
    PyObject *path, *alloc;
    unsigned int flags;
    unsigned long long max_pixels;
    erd_read_options ro;
    erd_image *img = NULL;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&IKO", PyUnicode_FSConverter, &path, &flags, &max_pixels,
                          &alloc))
        return NULL;
    erd_read_options_init(&ro);
    ro.flags = flags;
    if (max_pixels)
        ro.max_pixels = max_pixels;
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_read_file(PyBytes_AS_STRING(path), &ro, &img, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    return finish_read(st, img, &err, alloc);
}

static PyObject *py_read_image_memory(PyObject *self, PyObject *args)
{
    Py_buffer data;
    PyObject *alloc;
    unsigned int flags;
    unsigned long long max_pixels;
    erd_read_options ro;
    erd_image *img = NULL;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "y*IKO", &data, &flags, &max_pixels, &alloc))
        return NULL;
    erd_read_options_init(&ro);
    ro.flags = flags;
    if (max_pixels)
        ro.max_pixels = max_pixels;
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_read_memory(data.buf, (size_t)data.len, &ro, &img, &err);
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&data);
    return finish_read(st, img, &err, alloc);
}

static PyObject *py_write_image(PyObject *self, PyObject *args)
{
    PyObject *path, *obj;
    unsigned int w, h, c, bits, format;
    erd_image *img = NULL;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&OIIIII", PyUnicode_FSConverter, &path, &obj, &w, &h, &c,
                          &bits, &format))
        return NULL;
    if (image_from_buffer(obj, w, h, c, bits, &img) != 0) {
        Py_DECREF(path);
        return NULL;
    }
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_write_file(img, PyBytes_AS_STRING(path), (erd_image_format)format, &err);
    erd_image_destroy(img);
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    if (st != ERD_OK)
        return raise_err(st, &err);
    Py_RETURN_NONE;
}

static PyObject *py_encode_image(PyObject *self, PyObject *args)
{
    PyObject *obj, *res;
    unsigned int w, h, c, bits, format;
    erd_image *img = NULL;
    erd_buffer buf;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "OIIIII", &obj, &w, &h, &c, &bits, &format))
        return NULL;
    if (image_from_buffer(obj, w, h, c, bits, &img) != 0)
        return NULL;
    err_clear(&err);
    erd_buffer_init(&buf, NULL);
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_write_buffer(img, (erd_image_format)format, &buf, &err);
    erd_image_destroy(img);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK) {
        erd_buffer_free(&buf);
        return raise_err(st, &err);
    }
    res = PyBytes_FromStringAndSize((const char *)buf.data, (Py_ssize_t)buf.size);
    erd_buffer_free(&buf);
    return res;
}

static PyObject *py_psnr(PyObject *self, PyObject *args)
{
    PyObject *a, *b;
    unsigned int w, h, c, bits;
    erd_image *ia = NULL, *ib = NULL;
    erd_image_metrics m;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOIIII", &a, &b, &w, &h, &c, &bits))
        return NULL;
    if (image_from_buffer(a, w, h, c, bits, &ia) != 0)
        return NULL;
    if (image_from_buffer(b, w, h, c, bits, &ib) != 0) {
        erd_image_destroy(ia);
        return NULL;
    }
    erd_image_metrics_init(&m);
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_compare(ia, ib, &m, &err);
    erd_image_destroy(ia);
    erd_image_destroy(ib);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK)
        return raise_err(st, &err);
    return PyFloat_FromDouble(m.psnr);
}

/* ----------------------------------------------------------- the mesh */

typedef struct {
    PyObject_HEAD
    erd_mesh *mesh; /* never NULL, never mutated */
} MeshHandle;

static PyTypeObject MeshHandle_Type;

static PyObject *wrap_mesh(erd_mesh *mesh)
{
    MeshHandle *h = PyObject_New(MeshHandle, &MeshHandle_Type);
    if (h == NULL) {
        erd_mesh_destroy(mesh);
        return NULL;
    }
    h->mesh = mesh;
    return (PyObject *)h;
}

static void MeshHandle_dealloc(MeshHandle *self)
{
    erd_mesh_destroy(self->mesh);
    PyObject_Free(self);
}

/* (width, height, bits, vertices, triangles, constrained edges, wedges,
 *  channels) */
static PyObject *mh_info(MeshHandle *self, PyObject *unused)
{
    const erd_mesh *m = self->mesh;
    (void)unused;
    return Py_BuildValue("(IIIIIIII)", (unsigned)erd_mesh_width(m),
                         (unsigned)erd_mesh_height(m), (unsigned)erd_mesh_bits(m),
                         (unsigned)erd_mesh_vertex_count(m),
                         (unsigned)erd_mesh_triangle_count(m),
                         (unsigned)erd_mesh_constrained_edge_count(m),
                         (unsigned)erd_mesh_wedge_count(m), (unsigned)erd_mesh_channels(m));
}

/* channel_values(channel, out): copy the K wedge values of one channel into
 * a uint16 buffer of K items. */
static PyObject *mh_channel_values(MeshHandle *self, PyObject *args)
{
    const erd_mesh *m = self->mesh;
    uint32_t nk = erd_mesh_wedge_count(m);
    unsigned int channel;
    const uint16_t *values;
    PyObject *obj;
    Py_buffer view;
    if (!PyArg_ParseTuple(args, "IO", &channel, &obj))
        return NULL;
    values = erd_mesh_channel_values(m, channel);
    if (values == NULL) {
        PyErr_Format(PyExc_IndexError, "channel %u: the mesh has %u", channel,
                     (unsigned)erd_mesh_channels(m));
        return NULL;
    }
    if (get_items(obj, &view, "H", nk, 1, "channel values") != 0)
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    if (nk)
        memcpy(view.buf, values, (size_t)nk * sizeof(uint16_t));
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&view);
    Py_RETURN_NONE;
}

/* A deep copy of the handle's mesh, for the calls that make a changed mesh
 * (the handle itself never changes); NULL with an exception set. */
static erd_mesh *clone_mesh(const MeshHandle *self)
{
    erd_mesh *copy = NULL;
    erd_status st;
    Py_BEGIN_ALLOW_THREADS
    st = erd_mesh_clone(self->mesh, &copy);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK) {
        raise_status(st, "");
        return NULL;
    }
    return copy;
}

/* Wrap `copy` after a change, or raise the library's error and free it. */
static PyObject *finish_change(erd_mesh *copy, erd_status st)
{
    if (st != ERD_OK) {
        PyObject *res = raise_status(st, erd_mesh_last_error(copy));
        erd_mesh_destroy(copy);
        return res;
    }
    return wrap_mesh(copy);
}

/* with_channel_values(channel, values) -> a new handle: a copy of the mesh
 * with one channel's K wedge values replaced (uint16 buffer of K items). */
static PyObject *mh_with_channel_values(MeshHandle *self, PyObject *args)
{
    unsigned int channel;
    PyObject *obj;
    Py_buffer view;
    erd_mesh *copy;
    erd_status st;
    if (!PyArg_ParseTuple(args, "IO", &channel, &obj))
        return NULL;
    if (get_items(obj, &view, "H", erd_mesh_wedge_count(self->mesh), 0, "channel values") != 0)
        return NULL;
    copy = clone_mesh(self);
    if (copy == NULL) {
        PyBuffer_Release(&view);
        return NULL;
    }
    Py_BEGIN_ALLOW_THREADS
    st = erd_mesh_set_channel_values(copy, channel, (const uint16_t *)view.buf,
                                     erd_mesh_wedge_count(copy));
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&view);
    return finish_change(copy, st);
}

/* with_channels(channels) -> a new handle: a copy of the mesh with that many
 * value channels (erd_mesh_set_channels: new ones neutral). */
static PyObject *mh_with_channels(MeshHandle *self, PyObject *args)
{
    unsigned int channels;
    erd_mesh *copy;
    erd_status st;
    if (!PyArg_ParseTuple(args, "I", &channels))
        return NULL;
    copy = clone_mesh(self);
    if (copy == NULL)
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = erd_mesh_set_channels(copy, channels);
    Py_END_ALLOW_THREADS
    return finish_change(copy, st);
}

/* The fills below write int32 arrays the Python side allocated with the
 * right shape; ids fit: liberd's CDT stays below 2^31 vertices and
 * triangles. A liberd error here would be a bug (the ids are in range). */
#define FILL_BEGIN(obj, n, view)                                                      \
    if (get_items((obj), &(view), "i", (Py_ssize_t)(n), 1, "mesh array") != 0)       \
        return NULL;                                                                  \
    if ((view).itemsize != 4) {                                                       \
        PyBuffer_Release(&(view));                                                    \
        PyErr_SetString(PyExc_TypeError, "mesh array: expected int32 items");         \
        return NULL;                                                                  \
    }

static PyObject *fill_end(Py_buffer *view, erd_status st)
{
    PyBuffer_Release(view);
    if (st != ERD_OK)
        return raise_status(st, "mesh query failed");
    Py_RETURN_NONE;
}

static PyObject *mh_vertices(MeshHandle *self, PyObject *obj)
{
    const erd_mesh *m = self->mesh;
    uint32_t n = erd_mesh_vertex_count(m), v;
    erd_status st = ERD_OK;
    Py_buffer view;
    FILL_BEGIN(obj, 2 * (size_t)n, view)
    Py_BEGIN_ALLOW_THREADS
    {
        int32_t *d = (int32_t *)view.buf;
        for (v = 0; v < n && st == ERD_OK; v++)
            st = erd_mesh_vertex(m, v, &d[2 * (size_t)v], &d[2 * (size_t)v + 1]);
    }
    Py_END_ALLOW_THREADS
    return fill_end(&view, st);
}

static PyObject *mh_triangles(MeshHandle *self, PyObject *obj)
{
    const erd_mesh *m = self->mesh;
    uint32_t n = erd_mesh_triangle_count(m), t, v[3];
    erd_status st = ERD_OK;
    Py_buffer view;
    FILL_BEGIN(obj, 3 * (size_t)n, view)
    Py_BEGIN_ALLOW_THREADS
    {
        int32_t *d = (int32_t *)view.buf;
        for (t = 0; t < n && st == ERD_OK; t++) {
            st = erd_mesh_triangle(m, t, v, NULL);
            d[3 * (size_t)t] = (int32_t)v[0];
            d[3 * (size_t)t + 1] = (int32_t)v[1];
            d[3 * (size_t)t + 2] = (int32_t)v[2];
        }
    }
    Py_END_ALLOW_THREADS
    return fill_end(&view, st);
}

static PyObject *mh_constrained(MeshHandle *self, PyObject *obj)
{
    const erd_mesh *m = self->mesh;
    uint32_t n = erd_mesh_constrained_edge_count(m), count = 0;
    erd_status st;
    Py_buffer view;
    FILL_BEGIN(obj, 2 * (size_t)n, view)
    Py_BEGIN_ALLOW_THREADS
    st = n == 0 ? ERD_OK
                : erd_cdt_constrained_edges(erd_mesh_cdt(m), (uint32_t *)view.buf, n, &count);
    Py_END_ALLOW_THREADS
    if (st == ERD_OK && count != n)
        st = ERD_E_INTERNAL;
    return fill_end(&view, st);
}

static PyObject *mh_corner_wedges(MeshHandle *self, PyObject *obj)
{
    const erd_mesh *m = self->mesh;
    uint32_t n = erd_mesh_triangle_count(m), t, c, w = 0;
    erd_status st = ERD_OK;
    Py_buffer view;
    FILL_BEGIN(obj, 3 * (size_t)n, view)
    Py_BEGIN_ALLOW_THREADS
    {
        int32_t *d = (int32_t *)view.buf;
        for (t = 0; t < n && st == ERD_OK; t++)
            for (c = 0; c < 3 && st == ERD_OK; c++) {
                st = erd_mesh_corner_wedge(m, t, c, &w);
                d[3 * (size_t)t + c] = (int32_t)w;
            }
    }
    Py_END_ALLOW_THREADS
    return fill_end(&view, st);
}

/* wedges(vertex_out, face_out, value_out): per wedge k, its vertex, its
 * first face and its value. The first face is the triangle that follows the
 * wedge's beginning boundary edge in CCW order (formats/raster.md 2): the
 * star triangle whose edge leaving the vertex is constrained or on the hull.
 * A wedge without one (a single wedge at an interior vertex with no
 * constrained edge) takes the first triangle of erd_cdt_vertex_star's list;
 * on a 1-D domain (no triangles) every face is -1. */
static PyObject *mh_wedges(MeshHandle *self, PyObject *args)
{
    const erd_mesh *m = self->mesh;
    const erd_cdt *cdt = erd_mesh_cdt(m);
    uint32_t nk = erd_mesh_wedge_count(m), nv = erd_mesh_vertex_count(m);
    uint32_t nt = erd_mesh_triangle_count(m);
    PyObject *ov, *of, *oval;
    Py_buffer bv, bf, bval;
    erd_status st = ERD_OK;
    int nomem = 0;
    if (!PyArg_ParseTuple(args, "OOO", &ov, &of, &oval))
        return NULL;
    if (get_items(ov, &bv, "i", nk, 1, "wedge vertices") != 0)
        return NULL;
    if (get_items(of, &bf, "i", nk, 1, "wedge faces") != 0) {
        PyBuffer_Release(&bv);
        return NULL;
    }
    if (get_items(oval, &bval, "H", nk, 1, "wedge values") != 0) {
        PyBuffer_Release(&bv);
        PyBuffer_Release(&bf);
        return NULL;
    }
    if (bv.itemsize != 4 || bf.itemsize != 4) {
        PyErr_SetString(PyExc_TypeError, "wedge arrays: expected int32 ids");
        goto fail;
    }
    Py_BEGIN_ALLOW_THREADS
    {
        int32_t *vert = (int32_t *)bv.buf, *face = (int32_t *)bf.buf;
        uint32_t k, v, j, first, count, cap = 64, n = 0, w;
        uint32_t *star = NULL;
        const uint16_t *values = erd_mesh_wedge_values(m);
        if (nk)
            memcpy(bval.buf, values, (size_t)nk * sizeof(uint16_t));
        for (k = 0; k < nk; k++)
            face[k] = -1;
        for (v = 0; v < nv && st == ERD_OK; v++) {
            st = erd_mesh_vertex_wedges(m, v, &first, &count);
            for (k = first; st == ERD_OK && k < first + count && k < nk; k++)
                vert[k] = (int32_t)v;
        }
        if (nt > 0 && st == ERD_OK) {
            star = (uint32_t *)malloc(cap * sizeof *star);
            nomem = star == NULL;
        }
        for (v = 0; nt > 0 && v < nv && st == ERD_OK && !nomem; v++) {
            st = erd_cdt_vertex_star(cdt, v, star, cap, &n);
            if (st == ERD_E_BUFFER_TOO_SMALL) {
                uint32_t *bigger = (uint32_t *)realloc(star, (size_t)n * sizeof *star);
                if (bigger == NULL) {
                    nomem = 1;
                    break;
                }
                star = bigger;
                cap = n;
                st = erd_cdt_vertex_star(cdt, v, star, cap, &n);
            }
            for (j = 0; j < n && st == ERD_OK; j++) {
                uint32_t t = star[j] / 3, i = star[j] % 3, nbr[3];
                uint8_t cmask = 0;
                st = erd_cdt_triangle(cdt, t, NULL, nbr, &cmask);
                if (st == ERD_OK && (((cmask >> i) & 1u) || nbr[i] == ERD_NONE)) {
                    st = erd_mesh_corner_wedge(m, t, i, &w);
                    if (st == ERD_OK && w < nk && face[w] < 0)
                        face[w] = (int32_t)t;
                }
            }
            if (st == ERD_OK && n > 0) {
                st = erd_mesh_vertex_wedges(m, v, &first, &count);
                for (k = first; st == ERD_OK && k < first + count && k < nk; k++)
                    if (face[k] < 0)
                        face[k] = (int32_t)(star[0] / 3);
            }
        }
        free(star);
    }
    Py_END_ALLOW_THREADS
    if (nomem) {
        PyErr_NoMemory();
        goto fail;
    }
    PyBuffer_Release(&bv);
    PyBuffer_Release(&bf);
    PyBuffer_Release(&bval);
    if (st != ERD_OK)
        return raise_status(st, "mesh query failed");
    Py_RETURN_NONE;
fail:
    PyBuffer_Release(&bv);
    PyBuffer_Release(&bf);
    PyBuffer_Release(&bval);
    return NULL;
}

/* render(alloc, threads): the bit-exact raster drawn on `threads` threads
 * (0: every core), copied into alloc(h, w, channels, bits). */
static PyObject *mh_render(MeshHandle *self, PyObject *args)
{
    erd_image *img = NULL;
    erd_render_options ro;
    erd_status st;
    unsigned int threads;
    PyObject *alloc, *arr;
    if (!PyArg_ParseTuple(args, "OI", &alloc, &threads))
        return NULL;
    erd_render_options_init(&ro);
    ro.threads = threads;
    Py_BEGIN_ALLOW_THREADS
    st = erd_image_create(erd_mesh_width(self->mesh), erd_mesh_height(self->mesh),
                          erd_mesh_channels(self->mesh), erd_mesh_bits(self->mesh), NULL, &img);
    if (st == ERD_OK)
        st = erd_mesh_render_with(self->mesh, img, &ro);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK) {
        erd_image_destroy(img);
        return raise_status(st, "");
    }
    arr = image_to_array(img, alloc);
    erd_image_destroy(img);
    return arr;
}

/* render_scaled(alloc, width, height): the raster at another size
 * (formats/resample.md), copied into alloc(height, width, channels, bits). */
static PyObject *mh_render_scaled(MeshHandle *self, PyObject *args)
{
    erd_image *img = NULL;
    unsigned int w, h;
    erd_status st;
    PyObject *alloc, *arr;
    if (!PyArg_ParseTuple(args, "OII", &alloc, &w, &h))
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = erd_mesh_render_scaled(self->mesh, w, h, &img);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK)
        return raise_status(st, "");
    arr = image_to_array(img, alloc);
    erd_image_destroy(img);
    return arr;
}

/* encode(value_step) -> bytes of the .erd file */
static PyObject *mh_encode(MeshHandle *self, PyObject *args)
{
    unsigned int step;
    erd_encode_options eo;
    erd_buffer buf;
    erd_error err;
    erd_status st;
    PyObject *res;
    if (!PyArg_ParseTuple(args, "I", &step))
        return NULL;
    erd_encode_options_init(&eo);
    eo.value_step = step;
    erd_buffer_init(&buf, NULL);
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_encode(self->mesh, &eo, &buf, &err);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK) {
        erd_buffer_free(&buf);
        return raise_err(st, &err);
    }
    res = PyBytes_FromStringAndSize((const char *)buf.data, (Py_ssize_t)buf.size);
    erd_buffer_free(&buf);
    return res;
}

/* psnr(image, bits): the exact PSNR of the model against an image of the
 * mesh's size and channels (grey meshes: without rendering it). */
static PyObject *mh_psnr(MeshHandle *self, PyObject *args)
{
    PyObject *obj;
    unsigned int bits;
    erd_image *img = NULL;
    erd_status st;
    double psnr = 0;
    if (!PyArg_ParseTuple(args, "OI", &obj, &bits))
        return NULL;
    if (image_from_buffer(obj, erd_mesh_width(self->mesh), erd_mesh_height(self->mesh),
                          erd_mesh_channels(self->mesh), bits, &img) != 0)
        return NULL;
    Py_BEGIN_ALLOW_THREADS
    st = erd_mesh_psnr(self->mesh, img, &psnr);
    erd_image_destroy(img);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK)
        return raise_status(st, "");
    return PyFloat_FromDouble(psnr);
}

static PyMethodDef MeshHandle_methods[] = {
    {"info", (PyCFunction)mh_info, METH_NOARGS, NULL},
    {"vertices", (PyCFunction)mh_vertices, METH_O, NULL},
    {"triangles", (PyCFunction)mh_triangles, METH_O, NULL},
    {"constrained", (PyCFunction)mh_constrained, METH_O, NULL},
    {"corner_wedges", (PyCFunction)mh_corner_wedges, METH_O, NULL},
    {"wedges", (PyCFunction)mh_wedges, METH_VARARGS, NULL},
    {"channel_values", (PyCFunction)mh_channel_values, METH_VARARGS, NULL},
    {"with_channel_values", (PyCFunction)mh_with_channel_values, METH_VARARGS, NULL},
    {"with_channels", (PyCFunction)mh_with_channels, METH_VARARGS, NULL},
    {"render", (PyCFunction)mh_render, METH_VARARGS, NULL},
    {"render_scaled", (PyCFunction)mh_render_scaled, METH_VARARGS, NULL},
    {"encode", (PyCFunction)mh_encode, METH_VARARGS, NULL},
    {"psnr", (PyCFunction)mh_psnr, METH_VARARGS, NULL},
    {NULL, NULL, 0, NULL}};

static PyTypeObject MeshHandle_Type = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "erd._erd.MeshHandle",
    .tp_basicsize = sizeof(MeshHandle),
    .tp_dealloc = (destructor)MeshHandle_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "An erd_mesh owned by Python (made by generate, decode or the with_* copies).",
    .tp_methods = MeshHandle_methods,
};

/* ------------------------------------------------- generate and decode */

/* generate(image, width, height, channels, bits, codec, points, density, method,
 *          value_step (-1: the preset's), [(name, value), ...]) */
static PyObject *py_generate(PyObject *self, PyObject *args)
{
    PyObject *obj, *tuning, *seq;
    unsigned int w, h, c, bits, points, method;
    int codec, step;
    double density;
    erd_generate_options o;
    erd_image *img = NULL;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_status st;
    Py_ssize_t i, n;
    (void)self;
    if (!PyArg_ParseTuple(args, "OIIIIpIdIiO", &obj, &w, &h, &c, &bits, &codec, &points,
                          &density, &method, &step, &tuning))
        return NULL;
    if (codec)
        erd_generate_options_init_codec(&o);
    else
        erd_generate_options_init(&o);
    o.points = points;
    if (density > 0)
        o.density = density;
    o.method = (erd_generate_method)method;
    if (step >= 0)
        o.value_step = (uint32_t)step;
    seq = PySequence_Fast(tuning, "tuning options must be a sequence");
    if (seq == NULL)
        return NULL;
    n = PySequence_Fast_GET_SIZE(seq);
    for (i = 0; i < n; i++) {
        const char *name;
        double value;
        if (!PyArg_ParseTuple(PySequence_Fast_GET_ITEM(seq, i), "sd", &name, &value)) {
            Py_DECREF(seq);
            return NULL;
        }
        err_clear(&err);
        st = erd_generate_options_set_number(&o, name, value, &err);
        if (st != ERD_OK) {
            Py_DECREF(seq);
            return raise_err(st, &err);
        }
    }
    Py_DECREF(seq);
    if (image_from_buffer(obj, w, h, c, bits, &img) != 0)
        return NULL;
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_generate(img, &o, &mesh, &err);
    erd_image_destroy(img);
    Py_END_ALLOW_THREADS
    if (st != ERD_OK)
        return raise_err(st, &err);
    return wrap_mesh(mesh);
}

/* decode(data, max_pixels, max_vertices, max_memory, flags); 0: default */
static PyObject *py_decode(PyObject *self, PyObject *args)
{
    Py_buffer data;
    unsigned long long max_pixels, max_memory;
    unsigned int max_vertices, flags;
    erd_decode_limits lim;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "y*KIKI", &data, &max_pixels, &max_vertices, &max_memory, &flags))
        return NULL;
    erd_decode_limits_init(&lim);
    if (max_pixels)
        lim.max_pixels = max_pixels;
    if (max_vertices)
        lim.max_vertices = max_vertices;
    if (max_memory)
        lim.max_memory = max_memory;
    lim.flags = flags;
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_decode(data.buf, (size_t)data.len, &lim, NULL, &mesh, &err);
    Py_END_ALLOW_THREADS
    PyBuffer_Release(&data);
    if (st != ERD_OK)
        return raise_err(st, &err);
    return wrap_mesh(mesh);
}

/* decode_file(path, max_pixels, max_vertices, max_memory, flags) */
static PyObject *py_decode_file(PyObject *self, PyObject *args)
{
    PyObject *path;
    unsigned long long max_pixels, max_memory;
    unsigned int max_vertices, flags;
    erd_decode_limits lim;
    erd_mesh *mesh = NULL;
    erd_error err;
    erd_status st;
    (void)self;
    if (!PyArg_ParseTuple(args, "O&KIKI", PyUnicode_FSConverter, &path, &max_pixels,
                          &max_vertices, &max_memory, &flags))
        return NULL;
    erd_decode_limits_init(&lim);
    if (max_pixels)
        lim.max_pixels = max_pixels;
    if (max_vertices)
        lim.max_vertices = max_vertices;
    if (max_memory)
        lim.max_memory = max_memory;
    lim.flags = flags;
    err_clear(&err);
    Py_BEGIN_ALLOW_THREADS
    st = erd_decode_file(PyBytes_AS_STRING(path), &lim, NULL, &mesh, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    if (st != ERD_OK)
        return raise_err(st, &err);
    return wrap_mesh(mesh);
}

/* ------------------------------------------------------ introspection */

static PyObject *py_version(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return PyUnicode_FromString(erd_version_string());
}

/* status(code) -> (name, description) */
static PyObject *py_status(PyObject *self, PyObject *args)
{
    int code;
    (void)self;
    if (!PyArg_ParseTuple(args, "i", &code))
        return NULL;
    return Py_BuildValue("(ss)", erd_status_name((erd_status)code),
                         erd_status_string((erd_status)code));
}

static PyObject *py_set_error_classes(PyObject *self, PyObject *args)
{
    PyObject *classes, *base;
    (void)self;
    if (!PyArg_ParseTuple(args, "O!O", &PyDict_Type, &classes, &base))
        return NULL;
    Py_INCREF(classes);
    Py_INCREF(base);
    Py_XSETREF(error_classes, classes);
    Py_XSETREF(error_base, base);
    Py_RETURN_NONE;
}

/* option_infos() -> [(name, description, kind, min, max, flags, constraint,
 *                     default_mesh, default_codec), ...] */
static PyObject *py_option_infos(PyObject *self, PyObject *unused)
{
    uint32_t i, n = erd_generate_option_count();
    PyObject *list = PyList_New(n);
    (void)self;
    (void)unused;
    if (list == NULL)
        return NULL;
    for (i = 0; i < n; i++) {
        erd_option_info info;
        erd_status st;
        PyObject *item;
        memset(&info, 0, sizeof info);
        info.size = sizeof info;
        st = erd_generate_option_info(i, &info);
        if (st != ERD_OK) {
            Py_DECREF(list);
            return raise_status(st, "");
        }
        item = Py_BuildValue("(ssiddIsdd)", info.name, info.description, (int)info.kind,
                             info.min, info.max, (unsigned)info.flags,
                             info.constraint ? info.constraint : "", info.default_mesh,
                             info.default_codec);
        if (item == NULL) {
            Py_DECREF(list);
            return NULL;
        }
        PyList_SET_ITEM(list, i, item);
    }
    return list;
}

static PyMethodDef module_methods[] = {
    {"version", py_version, METH_NOARGS, NULL},
    {"status", py_status, METH_VARARGS, NULL},
    {"set_error_classes", py_set_error_classes, METH_VARARGS, NULL},
    {"option_infos", py_option_infos, METH_NOARGS, NULL},
    {"read_image_file", py_read_image_file, METH_VARARGS, NULL},
    {"read_image_memory", py_read_image_memory, METH_VARARGS, NULL},
    {"write_image", py_write_image, METH_VARARGS, NULL},
    {"encode_image", py_encode_image, METH_VARARGS, NULL},
    {"psnr", py_psnr, METH_VARARGS, NULL},
    {"generate", py_generate, METH_VARARGS, NULL},
    {"decode", py_decode, METH_VARARGS, NULL},
    {"decode_file", py_decode_file, METH_VARARGS, NULL},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "_erd",
    "Thin C layer of the erd package over liberd (see erd/__init__.py).", -1, module_methods,
    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__erd(void)
{
    PyObject *m;
    if (PyType_Ready(&MeshHandle_Type) < 0)
        return NULL;
    m = PyModule_Create(&module_def);
    if (m == NULL)
        return NULL;
    Py_INCREF(&MeshHandle_Type);
    if (PyModule_AddObject(m, "MeshHandle", (PyObject *)&MeshHandle_Type) < 0) {
        Py_DECREF(&MeshHandle_Type);
        Py_DECREF(m);
        return NULL;
    }
    if (PyModule_AddIntConstant(m, "READ_TO_GREY", ERD_READ_TO_GREY) < 0 ||
        PyModule_AddIntConstant(m, "DECODE_IGNORE_CRC", ERD_DECODE_IGNORE_CRC) < 0 ||
        PyModule_AddIntConstant(m, "FORMAT_AUTO", ERD_FORMAT_AUTO) < 0 ||
        PyModule_AddIntConstant(m, "FORMAT_PNG", ERD_FORMAT_PNG) < 0 ||
        PyModule_AddIntConstant(m, "FORMAT_TIFF", ERD_FORMAT_TIFF) < 0 ||
        PyModule_AddIntConstant(m, "FORMAT_PGM", ERD_FORMAT_PGM) < 0 ||
        PyModule_AddIntConstant(m, "FORMAT_PPM", ERD_FORMAT_PPM) < 0 ||
        PyModule_AddIntConstant(m, "METHOD_JOINT", ERD_METHOD_JOINT) < 0 ||
        PyModule_AddIntConstant(m, "METHOD_PAPER", ERD_METHOD_PAPER) < 0 ||
        PyModule_AddIntConstant(m, "METHOD_ERDED", ERD_METHOD_ERDED) < 0 ||
        PyModule_AddIntConstant(m, "METHOD_ED", ERD_METHOD_ED) < 0 ||
        PyModule_AddIntConstant(m, "OPTION_REAL", ERD_OPTION_REAL) < 0 ||
        PyModule_AddIntConstant(m, "OPTION_INTEGER", ERD_OPTION_INTEGER) < 0 ||
        PyModule_AddIntConstant(m, "OPTION_BOOLEAN", ERD_OPTION_BOOLEAN) < 0 ||
        PyModule_AddIntConstant(m, "OPTION_MIN_EXCLUSIVE", ERD_OPTION_MIN_EXCLUSIVE) < 0 ||
        PyModule_AddIntConstant(m, "OPTION_MAX_EXCLUSIVE", ERD_OPTION_MAX_EXCLUSIVE) < 0 ||
        PyModule_AddIntConstant(m, "MAX_DIMENSION", ERD_MAX_DIMENSION) < 0 ||
        PyModule_AddIntConstant(m, "VERSION_NUMBER", ERD_VERSION_NUMBER) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
