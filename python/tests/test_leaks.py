"""Reference counts and memory: nothing is kept after a call, on success
or on error, and RSS stays flat over 10,000 generate/decode cycles."""
import gc
import os
import pickle
import sys
import weakref

import numpy as np
import pytest

import erd
from conftest import synthetic


def rss_bytes():
    """Resident set size now (Linux), else the peak (which can only show
    growth, never hide it)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        import resource
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return peak if sys.platform == "darwin" else peak * 1024


@pytest.mark.skipif(not hasattr(sys, "getrefcount"), reason="needs sys.getrefcount")
def test_reference_counts_of_arguments(tmp_path):
    img = synthetic(32, 24)
    mesh = erd.generate(img, density=0.1)
    data = mesh.to_bytes()
    bad = data[:-1]
    objs = [img, data, bad, erd._new_image]
    before = [sys.getrefcount(o) for o in objs]
    for _ in range(50):
        erd.generate(img, density=0.1)
        erd.encode(img, density=0.1, codec=True)
        erd.decode(data).render()
        erd.psnr(img, img)
        mesh.psnr(img)
        erd.read_image(erd.encode_image(img, format="pgm"))
        erd.write_image(tmp_path / "x.pgm", img)
        for call in (lambda: erd.decode(bad), lambda: erd.generate(img, 4),
                     lambda: erd.generate(img, edge_high=-1.0),
                     lambda: erd.read_image(tmp_path / "missing.pgm")):
            try:
                call()
            except (erd.Error, ValueError):
                pass
    gc.collect()
    assert [sys.getrefcount(o) for o in objs] == before


def test_meshes_are_freed():
    img = synthetic(32, 24)
    m = erd.generate(img, density=0.1)
    h = m._h
    r = weakref.ref(m)
    handle_refs = sys.getrefcount(h) if hasattr(sys, "getrefcount") else None
    _ = (m.vertices, m.triangles, m.wedges, m.render(), pickle.dumps(m))
    if handle_refs is not None:
        assert sys.getrefcount(h) == handle_refs
    del m, _
    assert r() is None  # no cycle keeps a Mesh alive


def test_memory_flat_over_10000_cycles():
    img = synthetic(24, 24, seed=1)
    data0 = erd.generate(img, density=0.1).to_bytes()

    def cycle():
        m = erd.generate(img, density=0.1)
        d = erd.decode(m.to_bytes())
        d.render()
        d.vertices, d.triangles, d.constrained, d.wedges, d.corner_wedges
        try:
            erd.decode(data0[:-2])
        except erd.FormatError:
            pass

    for _ in range(500):  # warm-up: allocator pools, caches
        cycle()
    gc.collect()
    start = rss_bytes()
    for _ in range(10_000):
        cycle()
    gc.collect()
    growth = rss_bytes() - start
    print(f"RSS growth over 10,000 cycles: {growth / 1e6:.2f} MB")
    assert growth < 5e6, f"RSS grew by {growth / 1e6:.1f} MB over 10,000 cycles"


def test_colour_calls_keep_nothing(tmp_path):
    """The colour paths (images of 2..4 channels, channel values, the
    with_* copies and their errors) keep no reference and no memory."""
    rgb = np.stack([synthetic(24, 20, seed=s) for s in (1, 2, 3)], axis=-1)
    m = erd.generate(rgb, density=0.1)
    vals = m.channel_values(1)
    bad_vals = np.full(m.wedge_count, 300, np.uint16)

    def cycle():
        c = erd.generate(rgb, density=0.1)
        c.render(), c.render(1.5), c.psnr(rgb), erd.psnr(rgb, rgb)
        c.with_channel_values(2, vals).with_channels(4).channel_values(3)
        erd.read_image(erd.encode_image(rgb, format="ppm"))
        for call in (lambda: m._h.with_channel_values(1, bad_vals),  # library refuses
                     lambda: m._h.with_channels(0), lambda: c.channel_values(3),
                     lambda: erd.write_image(tmp_path / "x.pgm", rgb)):
            try:
                call()
            except (erd.Error, ValueError, IndexError):
                pass

    objs = [rgb, vals, bad_vals, m._h, erd._new_image]
    for _ in range(200):
        cycle()
    gc.collect()
    before = [sys.getrefcount(o) for o in objs] if hasattr(sys, "getrefcount") else None
    start = rss_bytes()
    for _ in range(2000):
        cycle()
    gc.collect()
    if before is not None:
        assert [sys.getrefcount(o) for o in objs] == before
    growth = rss_bytes() - start
    assert growth < 5e6, f"RSS grew by {growth / 1e6:.1f} MB over 2,000 colour cycles"
