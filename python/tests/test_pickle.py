"""A Mesh pickles as its .erd bytes, so it travels between processes."""
import concurrent.futures
import copy
import multiprocessing
import pickle

import numpy as np
import pytest

import erd
from conftest import synthetic


def test_pickle_is_the_erd_bytes(small):
    m = erd.generate(small, density=0.05)
    data = m.to_bytes()
    for proto in range(pickle.HIGHEST_PROTOCOL + 1):
        p = pickle.dumps(m, protocol=proto)
        assert data in p or proto < 3  # protocols 0-2 escape bytes
        back = pickle.loads(p)
        assert isinstance(back, erd.Mesh)
        assert back.to_bytes() == data
        assert np.array_equal(back.render(), m.render())
    assert len(pickle.dumps(m, protocol=pickle.HIGHEST_PROTOCOL)) < len(data) + 100


def test_unpickling_has_no_decoder_limits(small):
    # A mesh generated from a large image can exceed decode()'s default
    # limits for untrusted files; a pickle is trusted and must load anyway.
    m = erd.generate(small, density=0.05)
    reconstruct, args = m.__reduce__()
    assert reconstruct is erd._unpickle_mesh and args == (m.to_bytes(),)
    with pytest.raises(erd.LimitError):
        erd.decode(args[0], max_pixels=100, max_vertices=10)
    assert erd._unpickle_mesh(args[0]).to_bytes() == args[0]


def test_copy(small):
    m = erd.generate(small, density=0.05)
    for c in (copy.copy(m), copy.deepcopy(m)):
        assert c is not m and c.to_bytes() == m.to_bytes()


def test_pickle_list_of_meshes(small):
    ms = [erd.generate(small, density=d) for d in (0.02, 0.05, 0.1)]
    back = pickle.loads(pickle.dumps(ms))
    assert [b.vertex_count for b in back] == [m.vertex_count for m in ms]


def _make_mesh(seed):
    return erd.generate(synthetic(48, 40, seed=seed), density=0.05)


def _mesh_psnr(mesh, seed):
    return mesh.psnr(synthetic(48, 40, seed=seed))


def test_meshes_cross_processes():
    ctx = multiprocessing.get_context("spawn")  # a fresh interpreter, as Dask/Ray workers
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=ctx) as pool:
        made = list(pool.map(_make_mesh, range(3)))
        scores = list(pool.map(_mesh_psnr, made, range(3)))
    for seed, m, s in zip(range(3), made, scores):
        local = _make_mesh(seed)
        assert m.to_bytes() == local.to_bytes()
        assert s == pytest.approx(_mesh_psnr(local, seed))
