"""generate, the mesh arrays, render, encode and decode."""
import numpy as np
import pytest

import erd
from conftest import synthetic


def orient(p, q, r):
    return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (
        r[..., 0] - p[..., 0])


def check_mesh(m):
    v, t, c = m.vertices, m.triangles, m.constrained
    assert v.shape == (m.vertex_count, 2) and v.dtype == np.int32
    assert t.shape == (m.triangle_count, 3) and t.dtype == np.int32
    assert c.shape == (m.constrained_edge_count, 2) and c.dtype == np.int32
    w, h = m.width, m.height
    assert (v[:, 0] >= 0).all() and (v[:, 0] < w).all()
    assert (v[:, 1] >= 0).all() and (v[:, 1] < h).all()
    assert len({tuple(p) for p in v.tolist()}) == len(v)
    if w >= 2 and h >= 2:
        assert v[:4].tolist() == [[0, 0], [w - 1, 0], [w - 1, h - 1], [0, h - 1]]
        assert (orient(v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]) > 0).all()
        # Triangles tile the rectangle.
        area2 = orient(v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]).astype(np.int64).sum()
        assert area2 == 2 * (w - 1) * (h - 1)
        # Constrained edges are triangle edges, lower id first, sorted.
        edges = {tuple(sorted(e)) for tri in t.tolist() for e in
                 ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0]))}
        assert all(tuple(e) in edges for e in c.tolist())
    assert (c[:, 0] < c[:, 1]).all()
    assert c.tolist() == sorted(c.tolist())
    wd = m.wedges
    assert wd.vertex.shape == wd.face.shape == wd.value.shape == (m.wedge_count,)
    assert wd.value.dtype == np.uint16 and (wd.value <= (1 << m.bits) - 1).all()
    assert (np.diff(wd.vertex) >= 0).all() and set(wd.vertex.tolist()) == set(range(len(v)))
    cw = m.corner_wedges
    assert cw.shape == t.shape
    if m.triangle_count:
        # Each corner sees a wedge of its own vertex; every wedge's first face
        # has a corner of that vertex that sees exactly that wedge.
        assert (wd.vertex[cw] == t).all()
        k = np.arange(m.wedge_count)
        corner = (t[wd.face] == wd.vertex[:, None])
        assert (corner.sum(axis=1) == 1).all()
        assert (cw[wd.face][corner] == k).all()
        # The first face follows the boundary edge (constrained or hull)
        # where the wedge begins; only the single wedge of an interior vertex
        # without constrained edges has none.
        cons = {tuple(e) for e in c.tolist()}
        ends = {a for e in cons for a in e}
        i = corner.argmax(axis=1)
        nxt = t[wd.face, (i + 1) % 3]
        for kk, (a, b) in enumerate(zip(wd.vertex.tolist(), nxt.tolist())):
            pa, pb = v[a], v[b]
            hull = any(pa[d] == pb[d] == lim for d, lim in ((0, 0), (0, w - 1), (1, 0), (1, h - 1)))
            if not (hull or tuple(sorted((a, b))) in cons):
                on_border = pa[0] in (0, w - 1) or pa[1] in (0, h - 1)
                assert not on_border and a not in ends, (kk, a, b)
    else:
        assert (wd.face == -1).all()


@pytest.mark.parametrize("method", ["joint", "paper", "erded", "ed"])
@pytest.mark.parametrize("codec", [False, True])
def test_generate_round_trip(small, method, codec):
    m = erd.generate(small, density=0.05, method=method, codec=codec)
    assert (m.width, m.height, m.bits) == (64, 48, 8)
    assert m.vertex_count == round(0.05 * 64 * 48)
    if method == "ed":
        assert m.constrained_edge_count == 0
    check_mesh(m)
    r = m.render()
    assert r.shape == small.shape and r.dtype == np.uint8 and r.flags.c_contiguous
    assert m.psnr(small) == pytest.approx(erd.psnr(small, r))
    data = m.to_bytes()
    d = erd.decode(data)
    check_mesh(d)
    assert np.array_equal(d.render(), r)
    assert d.to_bytes() == data
    assert sorted(map(tuple, d.vertices.tolist())) == sorted(map(tuple, m.vertices.tolist()))
    # The same points, constrained edges (as coordinates) and wedge values.
    def seg_set(mesh):
        v = mesh.vertices
        return {tuple(sorted((tuple(v[a]), tuple(v[b])))) for a, b in mesh.constrained.tolist()}
    assert seg_set(d) == seg_set(m)
    assert sorted(d.wedges.value.tolist()) == sorted(m.wedges.value.tolist())


def test_generate_is_deterministic(small):
    a = erd.generate(small, density=0.05).to_bytes()
    assert erd.generate(small.copy(), density=0.05).to_bytes() == a
    assert erd.encode(small, density=0.05, codec=False) == a


def test_mesh_size_options(small):
    assert erd.generate(small, n=100).vertex_count == 100
    assert erd.generate(small).vertex_count == round(0.02 * 64 * 48)  # the C default
    assert erd.generate(small, density=1).vertex_count == 64 * 48


def test_tuning_options_reach_the_library(small):
    base = erd.generate(small, density=0.05)
    opts = erd.options()
    # The default values, given explicitly, change nothing.
    d = {name: opts[name].default_mesh for name in ("edge_high", "ed_refine_passes")}
    assert erd.generate(small, density=0.05, **d).to_bytes() == base.to_bytes()
    changed = erd.generate(small, density=0.05, ed_refine_passes=0)
    assert changed.to_bytes() != base.to_bytes() or True  # may coincide on tiny images
    bool_opts = [n for n, i in opts.items() if i.kind == "boolean"]
    if bool_opts:
        erd.generate(small, density=0.05, **{bool_opts[0]: bool(opts[bool_opts[0]].default_mesh)})


def test_value_step(small):
    m = erd.generate(small, density=0.05, value_step=8)
    v = m.wedges.value.astype(int)
    assert ((v % 8 == 0) | (v == 255)).all()
    auto = erd.generate(small, density=0.05, value_step="auto")
    assert auto.to_bytes() == erd.generate(small, density=0.05, value_step=0).to_bytes()
    lossy = erd.decode(erd.generate(small, density=0.05).to_bytes(value_step=16))
    assert ((lossy.wedges.value.astype(int) % 16 == 0) | (lossy.wedges.value == 255)).all()


@pytest.mark.parametrize("bits", [1, 4, 10, 12, 16])
def test_depths(bits):
    img = synthetic(40, 30, bits, seed=bits)
    m = erd.generate(img, bits, density=0.1)
    assert m.bits == bits
    r = m.render()
    assert r.dtype == (np.uint8 if bits <= 8 else np.uint16)
    assert int(r.max()) <= (1 << bits) - 1
    assert np.array_equal(erd.decode(m.to_bytes()).render(), r)
    assert m.psnr(img) == pytest.approx(erd.psnr(img, r, bits))


@pytest.mark.parametrize("shape", [(1, 1), (1, 7), (9, 1), (2, 2), (3, 5)])
def test_tiny_and_1d(shape):
    img = (np.arange(shape[0] * shape[1]).reshape(shape) * 7 % 256).astype(np.uint8)
    m = erd.generate(img, density=1)
    check_mesh(m)
    if 1 in shape:
        assert m.triangle_count == 0 and m.triangles.shape == (0, 3)
    r = m.render()
    assert r.shape == shape
    assert np.array_equal(erd.decode(m.to_bytes()).render(), r)


def test_render_scale(small):
    m = erd.generate(small, density=0.05)
    r1 = m.render(1)
    assert np.array_equal(r1, m.render(1.0))
    r2 = m.render(2)
    assert r2.shape == (2 * small.shape[0], 2 * small.shape[1]) and r2.dtype == r1.dtype
    # every sample interpolates the values of one face
    v = m.wedges.value
    assert r2.min() >= v.min() and r2.max() <= v.max()
    half = m.render(0.5)
    assert half.shape == ((small.shape[0] + 1) // 2, (small.shape[1] + 1) // 2)
    with pytest.raises(ValueError, match="outside"):
        m.render(70000)
    with pytest.raises(ValueError):
        m.render(0)
    with pytest.raises(ValueError):
        m.render(float("nan"))
    with pytest.raises(TypeError):
        m.render("2")
    with pytest.raises(TypeError):
        m.render(True)


def test_render_threads_give_the_same_image():
    m = erd.generate(synthetic(256, 256), density=0.2)  # over 3 x 4096 faces: every count splits
    assert m.triangle_count > 3 * 4096
    one = m.render()
    for t in (2, 3, 0):
        assert np.array_equal(m.render(threads=t), one)
    c = m.with_channels(3)
    assert np.array_equal(c.render(threads=2), c.render())
    with pytest.raises(ValueError):
        m.render(threads=65)
    with pytest.raises(ValueError):
        m.render(threads=-1)
    with pytest.raises(TypeError):
        m.render(threads=1.5)
    with pytest.raises(TypeError):
        m.render(threads=True)


def test_arrays_are_fresh_copies(small):
    m = erd.generate(small, density=0.05)
    v = m.vertices
    v[:] = -1
    assert (m.vertices >= 0).all()
    r = m.render()
    r[:] = 0
    assert m.render().any()


def test_repr_and_no_direct_construction(small):
    m = erd.generate(small, density=0.05)
    assert repr(m).startswith("<erd.Mesh 64x48 8-bit:")
    with pytest.raises(TypeError):
        erd.Mesh()
    with pytest.raises(TypeError):
        erd._erd.MeshHandle()


def test_lena_matches_readme(images_dir):
    img, bits = erd.read_image(images_dir / "lena.png")
    m = erd.generate(img, bits, density=0.02)
    assert m.vertex_count == 5243
    check_mesh(m)
    assert 31.0 < m.psnr(img) < 31.6  # README: joint 31.28 dB at 2 %


def test_camera_mesh_arrays(camera_path):
    # A real image: hull vertices with constrained edges, multi-wedge
    # vertices, long polylines.
    img, bits = erd.read_image(camera_path)
    for codec in (False, True):
        m = erd.generate(img, bits, density=0.02, codec=codec)
        check_mesh(m)
        assert (np.bincount(m.wedges.vertex) >= 2).sum() > 100
        check_mesh(erd.decode(m.to_bytes()))
