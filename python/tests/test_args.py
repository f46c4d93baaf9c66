"""dtypes, strides and argument checks: converted or refused before any C call."""
import numpy as np
import pytest

import erd
from conftest import synthetic


@pytest.fixture
def ref(small):
    return small, erd.generate(small, density=0.05).to_bytes()


def same(a, bits, ref_bytes):
    return erd.generate(a, bits, density=0.05).to_bytes() == ref_bytes


@pytest.mark.parametrize("dtype", ["u1", "<u2", ">u2", "i2", "<i4", ">i8", "u8"])
def test_integer_dtypes_are_converted(ref, dtype):
    img, data = ref
    a = img.astype(dtype)
    assert same(a, 8, data)


def test_uint8_infers_8_bits_uint16_needs_bits(ref):
    img, data = ref
    assert same(img, None, data)
    with pytest.raises(ValueError, match="bits is required"):
        erd.generate(img.astype(np.uint16))
    with pytest.raises(ValueError, match="bits is required"):
        erd.psnr(img.astype(np.uint16), img.astype(np.uint16))
    with pytest.raises(ValueError, match="bits is required"):
        erd.write_image("x.pgm", img.astype(np.int32))


def test_bool_is_one_bit():
    a = synthetic(30, 20) > 128
    m = erd.generate(a, density=0.1)
    assert m.bits == 1
    assert m.to_bytes() == erd.generate(a.astype(np.uint8), 1, density=0.1).to_bytes()


@pytest.mark.parametrize("view", [
    lambda a: a[:, ::2],
    lambda a: a[::-1],
    lambda a: a[::2, ::3],
    lambda a: np.asfortranarray(a),
    lambda a: a.T,
    lambda a: np.lib.stride_tricks.as_strided(a, a.shape, (a.strides[0], a.strides[1])),
])
def test_strided_views_are_copied(small, view):
    a = view(small)
    expected = erd.generate(np.ascontiguousarray(a), density=0.05).to_bytes()
    assert erd.generate(a, density=0.05).to_bytes() == expected
    assert erd.psnr(a, np.ascontiguousarray(a)) == float("inf")


def test_nested_lists_and_buffers():
    rows = [[0, 10, 20], [30, 40, 50]]
    m = erd.generate(rows, 8, density=1)
    assert m.render().tolist() == rows
    m2 = erd.generate(np.array(rows, np.uint8), density=1)
    assert m2.to_bytes() == m.to_bytes()


@pytest.mark.parametrize("dtype", ["f4", "f8", "c8", "O", "U3", "M8[s]"])
def test_non_integer_dtypes_are_refused(dtype):
    a = np.zeros((4, 4), dtype)
    with pytest.raises(TypeError, match="not an integer image"):
        erd.generate(a, 8)


def test_out_of_range_samples():
    a = np.full((4, 4), 16, np.uint8)
    with pytest.raises(ValueError, match="exceeds 15"):
        erd.generate(a, 4)
    a = np.zeros((4, 4), np.uint16)
    a[2, 3] = 4096
    with pytest.raises(ValueError, match="row 2, column 3"):
        erd.generate(a, 12)
    with pytest.raises(ValueError, match="0..255"):
        erd.generate(np.full((4, 4), -1, np.int32), 8)
    with pytest.raises(ValueError, match="0..4095"):
        erd.generate(np.full((4, 4), 5000, np.int64), 12)


@pytest.mark.parametrize("shape", [(), (5,), (4, 4, 5), (4, 4, 0), (2, 2, 2, 2), (0, 4), (4, 0),
                                   (65536, 1), (0, 4, 3)])
def test_bad_shapes(shape):
    a = np.zeros(shape, np.uint8)
    with pytest.raises(ValueError):
        erd.generate(a)


@pytest.mark.parametrize("shape", [(5,), (4, 4, 5), (2, 2, 2, 2)])
def test_bad_shape_message_names_the_layouts(shape):
    a = np.zeros(shape, np.uint8)
    layouts = r"image must be \(H, W\) or \(H, W, C\) with C in 1..4"
    with pytest.raises(ValueError, match=layouts):
        erd.generate(a)
    with pytest.raises(ValueError, match=layouts):
        erd.write_image("x.png", a)
    with pytest.raises(ValueError, match=r"a must be \(H, W\) or"):
        erd.psnr(a, a)


@pytest.mark.parametrize("bits,exc", [(0, ValueError), (17, ValueError), (8.0, TypeError),
                                      (True, TypeError), ("8", TypeError)])
def test_bad_bits(small, bits, exc):
    with pytest.raises(exc):
        erd.generate(small, bits)


@pytest.mark.parametrize("kw,exc", [
    (dict(density=0), ValueError),
    (dict(density=1.5), ValueError),
    (dict(density=-0.1), ValueError),
    (dict(density="2%"), TypeError),
    (dict(density=True), TypeError),
    (dict(n=0), ValueError),
    (dict(n=64 * 48 + 1), ValueError),
    (dict(n=2.5), TypeError),
    (dict(n=100, density=0.1), ValueError),
    (dict(method="best"), ValueError),
    (dict(method=0), TypeError),
    (dict(codec="yes"), TypeError),
    (dict(value_step=-1), ValueError),
    (dict(value_step=1.5), TypeError),
    (dict(value_step="fine"), TypeError),
    (dict(edge_hihg=0.06), TypeError),  # misspelt: unknown option
    (dict(edge_high="0.06"), TypeError),
    (dict(edge_high=True), TypeError),
])
def test_bad_generate_arguments(small, kw, exc):
    with pytest.raises(exc):
        erd.generate(small, **kw)
    with pytest.raises(exc):
        erd.encode(small, **kw)


def test_unknown_option_suggests_a_name(small):
    with pytest.raises(TypeError, match="did you mean 'edge_high'"):
        erd.generate(small, edge_hihg=0.06)


def test_option_kinds_and_ranges_are_the_librarys(small):
    opts = erd.options()
    for name, info in opts.items():
        if info.kind == "integer":
            with pytest.raises(TypeError):
                erd.generate(small, **{name: 1.5})
        if info.kind == "boolean":
            with pytest.raises(TypeError):
                erd.generate(small, **{name: 0.5})
        # Past the top of the range: the library refuses it, naming the option.
        if info.kind != "boolean" and info.max < 1e300:
            bad = info.max + 1 if info.kind == "integer" else info.max * 2 + 1
            with pytest.raises(erd.InvalidArgumentError, match=name) as e:
                erd.generate(small, **{name: int(bad) if info.kind == "integer" else bad})
            assert isinstance(e.value, ValueError)
    with pytest.raises(erd.InvalidArgumentError):
        erd.generate(small, value_step=257)  # above 2^bits


def test_n_below_the_corners_is_the_librarys_error():
    with pytest.raises(erd.InvalidArgumentError):
        erd.generate(np.zeros((8, 8), np.uint8), n=2)


def test_decode_arguments(small):
    data = erd.generate(small, density=0.05).to_bytes()
    assert erd.decode(bytearray(data)).vertex_count == erd.decode(memoryview(data)).vertex_count
    assert erd.decode(np.frombuffer(data, np.uint8)).vertex_count > 0
    with pytest.raises(TypeError):
        erd.decode(12)
    with pytest.raises(TypeError):
        erd.decode(data, max_pixels=1.5)
    with pytest.raises(ValueError):
        erd.decode(data, max_vertices=0)
    with pytest.raises(ValueError):
        erd.decode(data, max_vertices=1 << 32)
    with pytest.raises(TypeError):
        erd.decode(data, check_crc=0)


def test_psnr_arguments(small):
    assert erd.psnr(small, small) == float("inf")
    with pytest.raises(ValueError, match="shapes differ"):
        erd.psnr(small, small[:10])
    with pytest.raises(ValueError, match="bit depths differ"):
        erd.psnr(small, small > 100)
    b = small.copy()
    b[0, 0] ^= 1
    assert erd.psnr(small, b) == pytest.approx(10 * np.log10(255 ** 2 * small.size))
    m = erd.generate(small, density=0.05)
    with pytest.raises(ValueError):
        m.psnr(small[:10])
    assert m.psnr(small.astype(np.uint16)) == m.psnr(small)  # bits default to the mesh's
    with pytest.raises(TypeError):
        m.to_bytes(value_step="x")
