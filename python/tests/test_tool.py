"""erd.encode gives the bytes of the erd-encode tool, and the tools read
what the package writes."""
import subprocess

import numpy as np
import pytest

import erd
from conftest import synthetic

# (erd-encode arguments, erd.encode keywords)
CASES = [
    (["-d", "2"], dict(density=0.02)),
    ([], {}),  # both default to 2 %
    (["-d", "1"], dict(density=0.01)),
    (["-n", "3000"], dict(n=3000)),
    (["-d", "2", "--method", "paper"], dict(density=0.02, method="paper")),
    (["-d", "2", "--method", "erded"], dict(density=0.02, method="erded")),
    (["-d", "2", "--step", "1"], dict(density=0.02, value_step=1)),
    (["-d", "2", "--step", "6"], dict(density=0.02, value_step=6)),
    (["-d", "2", "--set", "edge_high=0.06", "--set", "ed_refine_passes=0"],
     dict(density=0.02, edge_high=0.06, ed_refine_passes=0)),
]


def tool_bytes(tools_dir, tmp_path, image_path, args):
    out = tmp_path / "tool.erd"
    subprocess.run([str(tools_dir / "erd-encode"), str(image_path), "-o", str(out)] + args,
                   check=True)
    return out.read_bytes()


@pytest.mark.parametrize("args,kw", CASES, ids=[" ".join(a) or "default" for a, _ in CASES])
def test_encode_equals_erd_encode(tools_dir, camera_path, tmp_path, args, kw):
    img, bits = erd.read_image(camera_path)
    assert erd.encode(img, bits, codec=True, **kw) == tool_bytes(tools_dir, tmp_path,
                                                                 camera_path, args)


def test_encode_defaults_are_the_tools(tools_dir, camera_path, tmp_path):
    img, bits = erd.read_image(camera_path)
    assert erd.encode(img, bits) == tool_bytes(tools_dir, tmp_path, camera_path, ["-d", "2"])


@pytest.mark.parametrize("name", ["lena.png", "peppers.png", "cthead12.png"])
def test_encode_equals_erd_encode_benchmarks(tools_dir, images_dir, tmp_path, name):
    path = images_dir / name
    img, bits = erd.read_image(path)
    assert erd.encode(img, bits, density=0.02, codec=True) == tool_bytes(
        tools_dir, tmp_path, path, ["-d", "2"])


def test_tools_decode_what_python_writes(tools_dir, tmp_path):
    img = synthetic(50, 40, 12, seed=3)
    m = erd.generate(img, 12, density=0.05)
    (tmp_path / "m.erd").write_bytes(m.to_bytes())
    subprocess.run([str(tools_dir / "erd-decode"), str(tmp_path / "m.erd"), "-o",
                    str(tmp_path / "m.pgm")], check=True)
    back, bits = erd.read_image(tmp_path / "m.pgm")
    assert bits == 12 and np.array_equal(back, m.render())


def _rgb_file(tmp_path):
    rgb = np.stack([synthetic(60, 44, seed=s) for s in (1, 2, 3)], axis=-1)
    path = tmp_path / "rgb.ppm"
    erd.write_image(path, rgb)
    return rgb, path


def test_encode_equals_erd_encode_colour(tools_dir, tmp_path):
    rgb, path = _rgb_file(tmp_path)
    assert erd.encode(rgb, density=0.05) == tool_bytes(tools_dir, tmp_path, path, ["-d", "5"])
    grey, bits = erd.read_image(path, grey=True)
    assert erd.encode(grey, bits, density=0.05) == tool_bytes(
        tools_dir, tmp_path, path, ["-d", "5", "--grey"])


def test_tools_decode_colour_as_python_does(tools_dir, tmp_path):
    rgb, _ = _rgb_file(tmp_path)
    data = erd.encode(rgb, density=0.05)
    (tmp_path / "m.erd").write_bytes(data)
    subprocess.run([str(tools_dir / "erd-decode"), str(tmp_path / "m.erd"), "-o",
                    str(tmp_path / "m.ppm")], check=True)
    back, bits = erd.read_image(tmp_path / "m.ppm")
    assert bits == 8 and np.array_equal(back, erd.decode(data).render())
