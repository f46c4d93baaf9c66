"""Colour and alpha: (H, W, C) images in and out, colour meshes and their
channels."""
import copy
import pickle

import numpy as np
import pytest

import erd
from conftest import synthetic

COLOUR_FORMATS = sorted(erd.image_formats() - {"pgm"})
LAYOUTS = {2: "grey+alpha", 3: "RGB", 4: "RGBA"}

def colour_image(channels, width=40, height=30, bits=8, seed=0):
    """Synthetic (H, W, C) samples: each channel a different synthetic image."""
    planes = [synthetic(width, height, bits, seed=seed + c) for c in range(channels)]
    planes[1:] = [np.flip(p, axis=c % 2) for c, p in enumerate(planes[1:])]
    return np.ascontiguousarray(np.stack(planes, axis=-1))


def smooth_rgb(width=64, height=48, bits=8):
    """A smooth colour image: three ramps and a soft blob."""
    y, x = np.mgrid[0:height, 0:width] / np.array([height - 1, width - 1])[:, None, None]
    blob = np.exp(-((x - 0.6) ** 2 + (y - 0.4) ** 2) * 8)
    rgb = np.stack([0.2 + 0.6 * x, 0.1 + 0.5 * y + 0.3 * blob, 0.8 - 0.5 * x * y], axis=-1)
    top = (1 << bits) - 1
    return np.rint(rgb * top).astype(np.uint8 if bits <= 8 else np.uint16)


# ------------------------------------------------------------------ images

@pytest.mark.parametrize("fmt", COLOUR_FORMATS)
@pytest.mark.parametrize("channels", sorted(LAYOUTS))
@pytest.mark.parametrize("bits", [8, 16, 12, 4])
def test_write_read_round_trip(tmp_path, fmt, channels, bits):
    img = colour_image(channels, 37, 23, bits, seed=bits)
    assert img.shape == (23, 37, channels)
    path = tmp_path / f"x.{fmt}"
    erd.write_image(path, img, bits)
    back, b = erd.read_image(path)
    assert b == bits
    assert back.shape == img.shape
    assert back.dtype == (np.uint8 if bits <= 8 else np.uint16)
    assert back.flags.c_contiguous and back.flags.writeable
    np.testing.assert_array_equal(back, img)
    data = erd.encode_image(img, bits, format=fmt)
    assert data == path.read_bytes()
    back2, b2 = erd.read_image(data)
    assert b2 == bits and np.array_equal(back2, img)


@pytest.mark.parametrize("channels", sorted(LAYOUTS))
def test_netpbm_kinds(tmp_path, channels):
    img = colour_image(channels, 5, 4)
    data = erd.encode_image(img, format="ppm")
    assert data[:2] == (b"P6" if channels == 3 else b"P7")
    assert erd.encode_image(img, format="pam") == data
    erd.write_image(tmp_path / "x.pam", img)
    assert (tmp_path / "x.pam").read_bytes() == data
    assert erd.encode_image(img[..., 0], format="ppm")[:2] == b"P5"  # grey as PGM


def test_grey_with_a_channel_axis_is_grey(tmp_path):
    img = synthetic(9, 7)
    assert erd.encode_image(img[..., None], format="pgm") == erd.encode_image(img, format="pgm")
    back, _ = erd.read_image(erd.encode_image(img[..., None], format="ppm"))
    assert back.shape == (7, 9) and np.array_equal(back, img)


def test_read_as_luma():
    rgb = colour_image(3, 8, 6)
    grey, bits = erd.read_image(erd.encode_image(rgb, format="ppm"), grey=True)
    assert bits == 8 and grey.shape == (6, 8)
    r, g, b = (rgb[..., i].astype(np.int64) for i in range(3))
    assert np.array_equal(grey, (2126 * r + 7152 * g + 722 * b + 5000) // 10000)


def test_pgm_refuses_colour_clearly(tmp_path):
    rgb = colour_image(3, 4, 4)
    for call in (lambda: erd.write_image(tmp_path / "x.pgm", rgb),
                 lambda: erd.write_image(tmp_path / "x.img", rgb, format="pgm"),
                 lambda: erd.encode_image(rgb, format="pgm")):
        with pytest.raises(ValueError, match="PGM holds grey images only.*3 channels"):
            call()
    assert not (tmp_path / "x.pgm").exists()


@pytest.mark.parametrize("view", [
    lambda a: a[:, ::2],
    lambda a: a[::-1, :, ::-1],
    lambda a: np.asfortranarray(a),
    lambda a: np.moveaxis(np.ascontiguousarray(np.moveaxis(a, -1, 0)), 0, -1),
    lambda a: a.astype(">u2"),
    lambda a: a.astype(np.int32),
])
def test_strided_and_converted_colour_input(view):
    a = view(colour_image(3))
    expected = np.ascontiguousarray(a).astype(np.uint8)
    data = erd.encode_image(a, 8, format="ppm")
    assert data == erd.encode_image(expected, format="ppm")
    assert erd.generate(a, 8, density=0.05).render().shape == expected.shape
    assert erd.psnr(a, expected, 8) == float("inf")


def test_out_of_range_colour_sample_names_the_channel():
    a = np.zeros((4, 5, 3), np.uint16)
    a[2, 3, 1] = 4096
    with pytest.raises(ValueError, match="row 2, column 3, channel 1 exceeds 4095"):
        erd.generate(a, 12)
    with pytest.raises(ValueError, match="0..255"):
        erd.write_image("x.png", np.full((2, 2, 3), 256, np.int32), 8)


@pytest.mark.parametrize("shape", [(4, 4, 5), (4, 4, 0), (2, 2, 2, 2), (0, 4, 3), (4, 0, 3)])
def test_bad_shapes(tmp_path, shape):
    a = np.zeros(shape, np.uint8)
    for call in (lambda: erd.generate(a), lambda: erd.encode(a),
                 lambda: erd.write_image(tmp_path / "x.png", a),
                 lambda: erd.encode_image(a), lambda: erd.psnr(a, a)):
        with pytest.raises(ValueError):
            call()


def test_psnr_counts_every_sample():
    a = colour_image(3)
    b = a.copy()
    b[0, 0, 2] ^= 4
    assert erd.psnr(a, b) == pytest.approx(10 * np.log10(255 ** 2 * a.size / 16))
    with pytest.raises(ValueError, match="shapes differ"):
        erd.psnr(a, a[..., :2])
    with pytest.raises(ValueError, match="shapes differ"):
        erd.psnr(a, a[..., 0])


# ----------------------------------------------------------- colour meshes

@pytest.mark.parametrize("bits", [8, 16])
def test_generate_and_render_rgb(bits):
    img = smooth_rgb(bits=bits)
    m = erd.generate(img, bits, density=0.05)
    assert (m.width, m.height, m.bits, m.channels) == (64, 48, bits, 3)
    assert repr(m).startswith(f"<erd.Mesh 64x48 {bits}-bit RGB:")
    r = m.render()
    assert r.shape == img.shape and r.flags.c_contiguous
    assert r.dtype == (np.uint8 if bits <= 8 else np.uint16)
    p = erd.psnr(img, r, bits)
    assert p > 35  # a smooth image: far above 25 dB
    assert m.psnr(img) == pytest.approx(p)
    big = m.render(2)
    assert big.shape == (96, 128, 3) and big.dtype == r.dtype
    half = m.render(0.5)
    assert half.shape == (24, 32, 3)


@pytest.mark.parametrize("channels", sorted(LAYOUTS))
def test_generate_every_layout(channels):
    img = colour_image(channels, 48, 40)
    m = erd.generate(img, density=0.05)
    assert m.channels == channels
    r = m.render()
    assert r.shape == img.shape and r.dtype == np.uint8
    assert m.psnr(img) == pytest.approx(erd.psnr(img, r))
    for c in range(channels):
        v = m.channel_values(c)
        assert v.shape == (m.wedge_count,) and v.dtype == np.uint16
    assert np.array_equal(m.channel_values(0), m.wedges.value)


@pytest.mark.parametrize("bits", [8, 12])
def test_equal_rgb_is_grey(bits):
    grey = synthetic(64, 48, bits, seed=5)
    rgb = np.repeat(grey[..., None], 3, axis=-1)
    mg = erd.generate(grey, bits, density=0.05)
    mc = erd.generate(rgb, bits, density=0.05)
    assert mc.channels == 3 and mg.channels == 1
    assert np.array_equal(mc.vertices, mg.vertices)
    assert np.array_equal(mc.triangles, mg.triangles)
    assert np.array_equal(mc.constrained, mg.constrained)
    neutral = 1 << (bits - 1)
    assert (mc.channel_values(1) == neutral).all()
    assert (mc.channel_values(2) == neutral).all()
    assert np.array_equal(mc.channel_values(0), mg.channel_values(0))
    r = mc.render()
    assert np.array_equal(r, np.repeat(mg.render()[..., None], 3, axis=-1))


def test_encode_colour(tmp_path):
    img = smooth_rgb()
    data = erd.encode(img, density=0.05)
    assert data == erd.generate(img, density=0.05, codec=True).to_bytes()
    assert erd.encode(img, density=0.05, value_step="auto") == data
    coarse = erd.decode(erd.encode(img, density=0.05, value_step=32))
    v = coarse.wedges.value.astype(int)  # Y on the value grid
    assert ((v % 32 == 0) | (v == 255)).all()
    fine = erd.generate(img, density=0.05, codec=True, value_step=1)
    assert erd.encode(img, density=0.05, value_step=1) == fine.to_bytes()


# ---------------------------------------------------------------- channels

def test_channel_values_accessors():
    m = erd.generate(colour_image(3), density=0.05)
    with pytest.raises(IndexError, match=r"channel must be in 0..2 \(the mesh has 3: RGB\)"):
        m.channel_values(3)
    with pytest.raises(IndexError, match="not -1"):
        m.channel_values(-1)
    with pytest.raises(TypeError):
        m.channel_values(1.0)
    with pytest.raises(TypeError):
        m.channel_values(True)
    grey = erd.generate(synthetic(), density=0.05)
    assert grey.channels == 1
    assert np.array_equal(grey.channel_values(0), grey.wedges.value)
    with pytest.raises(IndexError, match=r"0..0 \(the mesh has 1: grey\)"):
        grey.channel_values(1)
    v = m.channel_values(1)
    v[:] = 0  # a fresh copy
    assert m.channel_values(1).any()


def test_with_channel_values():
    img = colour_image(3)
    m = erd.generate(img, density=0.05)
    before = m.render()
    k = m.wedge_count
    flat = np.full(k, 128, np.uint16)
    m2 = m.with_channel_values(1, flat).with_channel_values(2, flat.astype(np.int64))
    assert m2 is not m and np.array_equal(m.render(), before)  # m unchanged
    assert (m2.channel_values(1) == 128).all() and (m2.channel_values(2) == 128).all()
    assert np.array_equal(m2.channel_values(0), m.channel_values(0))
    assert np.array_equal(m2.vertices, m.vertices)
    r = m2.render()  # no chroma: every pixel grey
    assert np.array_equal(r[..., 0], r[..., 1]) and np.array_equal(r[..., 1], r[..., 2])
    back = m2.with_channel_values(1, m.channel_values(1)).with_channel_values(
        2, m.channel_values(2).tolist())
    assert np.array_equal(back.render(), before)
    with pytest.raises(IndexError):
        m.with_channel_values(3, flat)
    with pytest.raises(ValueError, match=f"{k} wedge values"):
        m.with_channel_values(0, flat[:-1])
    with pytest.raises(ValueError, match="0..255"):
        m.with_channel_values(0, flat + 200)
    with pytest.raises(ValueError, match="0..255"):
        m.with_channel_values(0, flat.astype(np.int32) - 200)
    with pytest.raises(TypeError):
        m.with_channel_values(0, flat.astype(np.float64))


def test_with_channels():
    grey = synthetic(bits=10)
    mg = erd.generate(grey, 10, density=0.05)
    rgb = mg.with_channels(3)
    assert rgb.channels == 3 and mg.channels == 1
    assert (rgb.channel_values(1) == 512).all()
    assert np.array_equal(rgb.render(), np.repeat(mg.render()[..., None], 3, axis=-1))
    assert rgb.psnr(np.repeat(grey[..., None], 3, axis=-1)) == pytest.approx(mg.psnr(grey))
    rgba = mg.with_channels(4)
    assert (rgba.channel_values(3) == 1023).all()  # opaque
    assert (rgba.render()[..., 3] == 1023).all()
    ga = mg.with_channels(2)
    assert ga.render().shape == grey.shape + (2,)
    assert np.array_equal(rgb.with_channels(1).render(), mg.render())
    for bad, exc in ((0, ValueError), (5, ValueError), (2.0, TypeError), (True, TypeError)):
        with pytest.raises(exc):
            mg.with_channels(bad)


def test_mesh_psnr_needs_the_meshs_channels():
    img = colour_image(3)
    m = erd.generate(img, density=0.05)
    with pytest.raises(ValueError, match="image has 1 channel, the mesh 3"):
        m.psnr(img[..., 0])
    with pytest.raises(ValueError, match="image has 4 channels, the mesh 3"):
        m.psnr(colour_image(4))
    grey = erd.generate(img[..., 0], density=0.05)
    with pytest.raises(ValueError, match="image has 3 channels, the mesh 1"):
        grey.psnr(img)


def test_copy_keeps_channels():
    m = erd.generate(colour_image(4), density=0.05)
    for c in (copy.copy(m), copy.deepcopy(m)):
        assert c is not m and c.channels == 4
        assert np.array_equal(c.render(), m.render())
        assert np.array_equal(c.vertices, m.vertices)


# -------------------------------------------- .erd files of colour meshes

@pytest.mark.parametrize("channels", sorted(LAYOUTS))
def test_colour_file_round_trip(channels):
    m = erd.generate(colour_image(channels), density=0.05)
    d = erd.decode(m.to_bytes())
    assert d.channels == channels
    assert np.array_equal(d.render(), m.render())
    assert d.to_bytes() == m.to_bytes()


def test_colour_pickle_keeps_channels():
    m = erd.generate(smooth_rgb(), density=0.05)
    back = pickle.loads(pickle.dumps(m))
    assert back.channels == 3
    assert np.array_equal(back.render(), m.render())


def test_colour_benchmark_image(images_dir):
    rgb, bits = erd.read_image(images_dir / "color" / "lena_color.png")
    assert bits == 8 and rgb.shape == (512, 512, 3) and rgb.dtype == np.uint8
    m = erd.generate(rgb, bits, density=0.02)
    assert m.channels == 3 and m.render().shape == rgb.shape
    assert m.psnr(rgb) > 25
