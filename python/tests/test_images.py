"""Reading and writing images with liberd's true-depth rules."""
import zlib
import struct

import numpy as np
import pytest

import erd
from conftest import synthetic

FORMATS = sorted(erd.image_formats())


def test_formats():
    assert {"pgm", "ppm"} <= erd.image_formats() <= {"png", "tiff", "pgm", "ppm"}


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("bits", [1, 2, 4, 7, 8, 10, 12, 16])
def test_write_read_round_trip(tmp_path, fmt, bits):
    img = synthetic(37, 23, bits, seed=bits)
    path = tmp_path / f"x.{fmt}"
    erd.write_image(path, img, bits)
    back, b = erd.read_image(path)
    assert b == bits
    assert back.dtype == (np.uint8 if bits <= 8 else np.uint16)
    assert back.flags.c_contiguous and back.flags.writeable
    np.testing.assert_array_equal(back, img)
    data = erd.encode_image(img, bits, format=fmt)
    assert data == path.read_bytes()
    back2, b2 = erd.read_image(data)
    assert b2 == bits and np.array_equal(back2, img)
    back3, _ = erd.read_image(bytearray(data))
    back4, _ = erd.read_image(memoryview(data))
    assert np.array_equal(back3, img) and np.array_equal(back4, img)


def test_read_path_types(tmp_path):
    img = synthetic(8, 8)
    p = tmp_path / "a.pgm"
    erd.write_image(str(p), img)
    for src in (p, str(p)):
        back, bits = erd.read_image(src)
        assert bits == 8 and np.array_equal(back, img)


def _png(width, height, depth, samples, sbit=None, colour=False):
    """A minimal grey (or RGB: samples (h, w, 3)) PNG, made here so that the
    reader's rules are tested on files our writer did not make."""
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(
            ">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    rows = b"".join(b"\0" + r.astype(">u2" if depth == 16 else "u1").tobytes() for r in samples)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth,
                                                               2 if colour else 0, 0, 0, 0))
    if sbit is not None:
        out += chunk(b"sBIT", bytes([sbit]))
    return out + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


@pytest.mark.skipif("png" not in erd.image_formats(), reason="built without libpng")
def test_true_depth_from_sbit_12_in_16():
    """The issue's trap: PIL does not expose sBIT; the binding reads it."""
    img = synthetic(20, 10, 12)
    back, bits = erd.read_image(_png(20, 10, 16, img, sbit=12))
    assert bits == 12 and back.dtype == np.uint16 and np.array_equal(back, img)
    # Scaled convention (values use the top bits): shifted back down.
    back, bits = erd.read_image(_png(20, 10, 16, img.astype(np.uint16) << 4, sbit=12))
    assert bits == 12 and np.array_equal(back, img)
    # No sBIT: the PNG depth.
    back, bits = erd.read_image(_png(20, 10, 16, img))
    assert bits == 16 and np.array_equal(back, img)


def test_cthead12_true_depth(images_dir):
    img, bits = erd.read_image(images_dir / "cthead12.png")
    assert bits == 12 and img.dtype == np.uint16 and int(img.max()) <= 4095


def test_pgm_maxval_depth():
    data = b"P5\n3 2\n4095\n" + np.array([[0, 1, 4095], [7, 8, 9]], ">u2").tobytes()
    img, bits = erd.read_image(data)
    assert bits == 12 and img.tolist() == [[0, 1, 4095], [7, 8, 9]]
    img, bits = erd.read_image(b"P2 2 1 100 3 100")
    assert bits == 7 and img.tolist() == [[3, 100]]


@pytest.mark.skipif("png" not in erd.image_formats(), reason="built without libpng")
def test_colour_is_read_as_colour_or_as_luma():
    rgb = np.zeros((3, 4, 3), np.uint8)
    rgb[..., 0], rgb[..., 1], rgb[..., 2] = 200, 100, 50
    rgb[0, 0] = (7, 7, 7)
    colour = _png(4, 3, 8, rgb.reshape(3, 12), colour=True)
    img, bits = erd.read_image(colour)
    assert bits == 8 and img.shape == (3, 4, 3) and img.dtype == np.uint8
    assert np.array_equal(img, rgb)
    img, bits = erd.read_image(colour, grey=True)
    assert bits == 8 and img.shape == (3, 4)
    # BT.709, integer-exact (include/erd/image.h): grey stays grey.
    assert img[0, 0] == 7 and img[1, 1] == (2126 * 200 + 7152 * 100 + 722 * 50 + 5000) // 10000


def test_colour_benchmark_image(images_dir):
    img, bits = erd.read_image(images_dir / "color" / "lena_color.png", grey=True)
    assert bits == 8 and img.shape == (512, 512)


def test_read_errors(tmp_path):
    with pytest.raises(erd.IOError) as e:
        erd.read_image(tmp_path / "missing.png")
    assert isinstance(e.value, OSError) and e.value.status == "ERD_E_IO"
    with pytest.raises(erd.FormatError):
        erd.read_image(b"not an image at all")
    with pytest.raises(erd.FormatError):
        erd.read_image(b"")
    with pytest.raises(erd.FormatError):
        erd.read_image(b"P5\n3 2\n255\n\x00")  # truncated
    with pytest.raises(erd.LimitError):
        erd.read_image(b"P5\n3 2\n255\n\x00\x00\x00\x00\x00\x00", max_pixels=5)
    with pytest.raises(TypeError):
        erd.read_image(12)
    with pytest.raises(TypeError):
        erd.read_image(b"P2 1 1 1 1", grey=1)
    with pytest.raises(ValueError):
        erd.read_image(b"P2 1 1 1 1", max_pixels=0)


def test_write_errors(tmp_path):
    img = synthetic(8, 8)
    with pytest.raises(erd.InvalidArgumentError) as e:  # unknown extension
        erd.write_image(tmp_path / "x.bmp", img)
    assert isinstance(e.value, ValueError)
    with pytest.raises(erd.IOError):
        erd.write_image(tmp_path / "no" / "such" / "dir.pgm", img)
    with pytest.raises(ValueError):
        erd.write_image(tmp_path / "x.pgm", img, format="bmp")
    with pytest.raises(TypeError):
        erd.write_image(tmp_path / "x.pgm", img, format=3)
    with pytest.raises(TypeError):
        erd.write_image(3, img)
    with pytest.raises(ValueError):  # sample above 2^bits - 1
        erd.write_image(tmp_path / "x.pgm", img, 4)
    erd.write_image(tmp_path / "x.img", img, format="pgm")
    assert erd.read_image(tmp_path / "x.img")[1] == 8
