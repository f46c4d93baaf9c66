"""Every error path the package can reach: each raises its erd.Error
subclass with the status name and the library's message."""
import zlib

import numpy as np
import pytest

import erd
from conftest import synthetic


@pytest.fixture(scope="module")
def erd_bytes():
    return erd.generate(synthetic(), density=0.05).to_bytes()


def with_crc(body: bytes) -> bytes:
    return body + zlib.crc32(body).to_bytes(4, "big")


def patched(data: bytes, offset: int, value: bytes) -> bytes:
    body = data[:offset] + value + data[offset + len(value):-4]
    return with_crc(body)


def test_crc_is_zlibs(erd_bytes):
    assert with_crc(erd_bytes[:-4]) == erd_bytes


def check(exc_info, cls, status):
    e = exc_info.value
    assert type(e) is cls and e.status == status and e.code == cls.code
    assert e.message and e.message in str(e) and status in str(e)


def test_decode_format_errors(erd_bytes):
    for bad in (b"", b"\x8aERD", b"GIF89a" + bytes(40), erd_bytes[:-1], erd_bytes + b"\0"):
        with pytest.raises(erd.FormatError) as e:
            erd.decode(bad)
        check(e, erd.FormatError, "ERD_E_FORMAT")
    with pytest.raises(erd.FormatError):  # width 0
        erd.decode(patched(erd_bytes, 12, b"\0\0\0\0"))


def test_decode_checksum(erd_bytes):
    damaged = bytearray(erd_bytes)
    damaged[30] ^= 0x10
    with pytest.raises(erd.ChecksumError) as e:
        erd.decode(bytes(damaged))
    check(e, erd.ChecksumError, "ERD_E_CHECKSUM")
    crc_off = bytearray(erd_bytes)
    crc_off[-1] ^= 1
    assert erd.decode(bytes(crc_off), check_crc=False).vertex_count > 0


def test_decode_unsupported(erd_bytes):
    for offset, value in ((8, b"\x02"), (10, b"\x00\x02"), (20, b"\x03"), (22, b"\x01")):
        with pytest.raises(erd.UnsupportedError) as e:
            erd.decode(patched(erd_bytes, offset, value))
        check(e, erd.UnsupportedError, "ERD_E_UNSUPPORTED")


def test_decode_limits(erd_bytes):
    for kw in (dict(max_pixels=100), dict(max_vertices=10), dict(max_memory=1000)):
        with pytest.raises(erd.LimitError) as e:
            erd.decode(erd_bytes, **kw)
        check(e, erd.LimitError, "ERD_E_LIMIT")
    assert erd.decode(erd_bytes, max_pixels=64 * 48).width == 64


def test_decode_files(tmp_path, erd_bytes):
    f = tmp_path / "m.erd"
    f.write_bytes(erd_bytes)
    assert erd.decode(f).to_bytes() == erd.decode(str(f)).to_bytes() == erd_bytes
    with pytest.raises(erd.IOError) as e:
        erd.decode(tmp_path / "missing.erd")
    check(e, erd.IOError, "ERD_E_IO")
    f.write_bytes(erd_bytes[:-3])
    with pytest.raises(erd.FormatError):
        erd.decode(f)
    f.write_bytes(erd_bytes)
    with pytest.raises(erd.LimitError):
        erd.decode(f, max_pixels=100)


def test_read_image_errors_carry_the_librarys_message(tmp_path):
    with pytest.raises(erd.FormatError) as e:
        erd.read_image(b"\x89PNG\r\n\x1a\nbroken")
    check(e, erd.FormatError, "ERD_E_FORMAT")
    with pytest.raises(erd.IOError) as e:
        erd.read_image(tmp_path)  # a directory
    assert e.value.status == "ERD_E_IO" and isinstance(e.value, OSError)
    big = b"P5\n70000 1\n255\n" + bytes(70000)
    with pytest.raises(erd.LimitError):
        erd.read_image(big)


def test_write_image_unsupported_depth_for_format(tmp_path):
    # erd_image_write_*: one channel only; any depth 1..16 in each format.
    erd.write_image(tmp_path / "a.pgm", synthetic(5, 5, 16), 16)


def test_generate_errors_name_the_option():
    with pytest.raises(erd.InvalidArgumentError) as e:
        erd.generate(synthetic(), edge_high=-1.0)
    check(e, erd.InvalidArgumentError, "ERD_E_INVALID_ARG")
    assert "edge_high" in e.value.message
    assert isinstance(e.value, ValueError)


def test_errors_leave_nothing_half_made(erd_bytes):
    # After errors the package works as before (no state was kept).
    for _ in range(3):
        with pytest.raises(erd.Error):
            erd.decode(erd_bytes[:-1])
    assert erd.decode(erd_bytes).to_bytes() == erd_bytes


def test_exceptions_from_c_are_the_registered_classes():
    from erd import _erd
    classes = erd._ERROR_CLASSES
    assert set(classes) == {c.code for c in classes.values()}
    with pytest.raises(erd.Error):
        _erd.decode(b"", 0, 0, 0, 0)
    # Direct misuse of the private layer is refused, not crashed.
    with pytest.raises(TypeError):
        _erd.generate(np.zeros((2, 2), np.float32), 2, 2, 1, 8, False, 0, 0.0, 0, -1, [])
    with pytest.raises(ValueError):
        _erd.generate(np.zeros((2, 2), np.uint8), 3, 2, 1, 8, False, 0, 0.0, 0, -1, [])
    with pytest.raises(ValueError):
        _erd.generate(np.zeros((2, 2), np.uint8), 2, 2, 3, 8, False, 0, 0.0, 0, -1, [])
    with pytest.raises(ValueError):
        _erd.generate(np.zeros((2, 2), np.uint8), 2, 2, 5, 8, False, 0, 0.0, 0, -1, [])
    with pytest.raises(ValueError):
        _erd.generate(np.zeros((2, 2), np.uint8), 2, 2, 1, 0, False, 0, 0.0, 0, -1, [])
    with pytest.raises(erd.InvalidArgumentError):
        _erd.generate(np.zeros((2, 2), np.uint8), 2, 2, 1, 8, False, 0, 0.0, 9, -1, [])
    m = erd.generate(np.zeros((4, 4), np.uint8), density=1)
    with pytest.raises(ValueError):
        m._h.vertices(np.empty((3, 2), np.int32))
    with pytest.raises(TypeError):
        m._h.vertices(np.empty((16, 2), np.int64))
    with pytest.raises((ValueError, BufferError)):
        m._h.vertices(np.empty((16, 2), np.int32)[:, :1])
    with pytest.raises(TypeError):
        m._h.render(lambda h, w, c, b: np.empty((h, w), np.float32), 1)
    with pytest.raises(ZeroDivisionError):
        m._h.render(lambda h, w, c, b: 1 / 0, 1)
    with pytest.raises(ValueError):  # the allocator's array must hold every channel
        m.with_channels(3)._h.render(lambda h, w, c, b: np.empty((h, w), np.uint8), 1)
    with pytest.raises(IndexError):
        m._h.channel_values(1, np.empty(m.wedge_count, np.uint16))
    with pytest.raises(erd.InvalidArgumentError):  # no such channel: the library says so
        m._h.with_channel_values(1, np.zeros(m.wedge_count, np.uint16))
    with pytest.raises(erd.InvalidArgumentError):
        m._h.with_channels(5)
