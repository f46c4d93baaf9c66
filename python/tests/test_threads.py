"""The GIL is released during real work, and threads may share a mesh."""
import concurrent.futures
import sys
import threading
import time

import numpy as np

import erd
from conftest import synthetic


def _ticks_during(fn):
    """How often the main thread ran Python code while fn (one call into
    liberd) ran in another thread. Forced GIL switches are off (a huge
    switch interval), and the main thread gives the GIL back at every tick
    (sleep(0)), so it can run only while the worker has released the GIL:
    a call that held it throughout would give no ticks at all."""
    started = threading.Event()
    done = threading.Event()

    def worker():
        started.set()
        fn()
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        started.wait()
        ticks = 0
        while not done.is_set():
            ticks += 1
            time.sleep(0)
        t.join()
    finally:
        sys.setswitchinterval(old)
    return ticks


def test_gil_released_in_every_call_that_works(tmp_path):
    img = synthetic(1024, 1024)
    mesh = erd.generate(img, density=0.02)
    data = mesh.to_bytes()
    big = np.tile(img, (4, 4))
    pgm = erd.encode_image(big, format="pgm")
    (tmp_path / "big.pgm").write_bytes(pgm)
    (tmp_path / "m.erd").write_bytes(data)
    calls = {
        "generate": lambda: erd.generate(img, density=0.02),
        "encode": lambda: mesh.to_bytes(),
        "decode": lambda: erd.decode(data),
        "decode file": lambda: erd.decode(tmp_path / "m.erd"),
        "render": lambda: mesh.render(),
        "mesh.psnr": lambda: mesh.psnr(img),
        "wedges": lambda: mesh.wedges,
        "read_image bytes": lambda: erd.read_image(pgm),
        "read_image file": lambda: erd.read_image(tmp_path / "big.pgm"),
        "write_image": lambda: erd.write_image(tmp_path / "out.pgm", big),
        "encode_image": lambda: erd.encode_image(big, format="pgm"),
        "psnr": lambda: erd.psnr(big, big),
    }
    # One tick proves the release (a held GIL gives none, see the control
    # below). A short call on a busy machine may end before the kernel
    # schedules the main thread at all, so each call has a few tries.
    for name, fn in calls.items():
        ticks = [_ticks_during(fn) for _ in range(2)]
        while max(ticks) == 0 and len(ticks) < 12:
            ticks.append(_ticks_during(fn))
        assert max(ticks) >= 1, (name, ticks)


def test_the_tick_counter_sees_a_held_gil():
    # The method's controls: a C loop that keeps the GIL (sum over a range)
    # and pure Python work give no ticks.
    assert _ticks_during(lambda: sum(range(20_000_000))) <= 2

    def busy():
        x = 0
        for i in range(2_000_000):
            x += i
        return x
    assert _ticks_during(busy) <= 2


def test_threads_give_the_serial_results():
    imgs = [synthetic(96, 80, seed=s) for s in range(8)]
    serial = [erd.encode(a, density=0.05) for a in imgs]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda a: erd.encode(a, density=0.05), imgs))
    assert parallel == serial


def test_threads_share_one_mesh():
    img = synthetic(128, 96)
    mesh = erd.generate(img, density=0.05)
    expected = (mesh.render(), mesh.to_bytes(), mesh.vertices, mesh.wedges.face)

    def use(_):
        r = mesh.render()
        return (np.array_equal(r, expected[0]) and mesh.to_bytes() == expected[1]
                and np.array_equal(mesh.vertices, expected[2])
                and np.array_equal(mesh.wedges.face, expected[3]))

    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        assert all(pool.map(use, range(32)))
