"""examples/batch_encode.py works, with threads and with processes."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import erd
from conftest import synthetic

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "batch_encode.py"


@pytest.mark.parametrize("mode", [[], ["--processes"]])
def test_batch_encode(tmp_path, mode):
    if not EXAMPLE.is_file():
        pytest.skip(f"{EXAMPLE} absent")
    src = tmp_path / "in"
    src.mkdir()
    imgs = {f"im{i}.pgm": synthetic(40 + i, 30, seed=i) for i in range(4)}
    imgs["rgb.ppm"] = np.stack([synthetic(36, 28, seed=s) for s in (7, 8, 9)], axis=-1)
    for name, img in imgs.items():
        erd.write_image(src / name, img)
    (src / "broken.png").write_bytes(b"not a png")
    (src / "notes.txt").write_text("ignored")
    p = subprocess.run([sys.executable, str(EXAMPLE), str(src), str(tmp_path / "out"),
                        "--density", "0.05", "--workers", "2"] + mode,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, p.stderr  # the broken image is reported
    assert "broken.png\tfailed:" in p.stderr
    assert "6/6" in p.stderr or "6it" in p.stderr
    for name, img in imgs.items():
        data = (tmp_path / "out" / (name[:-4] + ".erd")).read_bytes()
        assert data == erd.encode(img, 8, density=0.05)
        assert name in p.stdout
