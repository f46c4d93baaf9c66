"""Shared fixtures. The tests need only the installed package; those that
compare with the C tools or use the repository's images skip, with the
reason, when they are absent (e.g. when run from an sdist):

- ERD_BUILD_DIR: a meson build of the repository (default: ../../build, the
  one .ci/run and the README's Quick start make), for tools/erd-encode;
- ERD_IMAGES: the benchmark images (default: ../shared/images beside the
  repository, as the C build's -Dshared_images).
"""
import os
import pathlib

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent.parent


def synthetic(width=64, height=48, bits=8, seed=0):
    """A deterministic image with edges (a disc and a bar on a ramp, a
    little noise), values in 0..2^bits - 1."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:height, 0:width]
    top = (1 << bits) - 1
    img = (x / max(width - 1, 1) * 0.6 + y / max(height - 1, 1) * 0.2) * top
    disc = (x - width * 0.55) ** 2 + (y - height * 0.5) ** 2 < (min(width, height) * 0.3) ** 2
    img[disc] = top * 0.9
    img[:, width // 5: width // 5 + max(width // 10, 1)] = top * 0.1
    img += rng.normal(0, top * 0.01, img.shape)
    img = np.clip(np.rint(img), 0, top)
    return img.astype(np.uint8 if bits <= 8 else np.uint16)


@pytest.fixture
def small():
    return synthetic()


@pytest.fixture(scope="session")
def camera_path():
    p = REPO / "tests" / "data" / "camera.png"
    if not p.is_file():
        pytest.skip(f"{p} absent (not a repository checkout)")
    return p


@pytest.fixture(scope="session")
def images_dir():
    d = pathlib.Path(os.environ.get("ERD_IMAGES", REPO.parent / "shared" / "images"))
    if not d.is_dir():
        pytest.skip(f"benchmark images absent ({d}; set ERD_IMAGES)")
    return d


@pytest.fixture(scope="session")
def tools_dir():
    d = pathlib.Path(os.environ.get("ERD_BUILD_DIR", REPO / "build")) / "tools"
    if not (d / "erd-encode").is_file():
        pytest.skip(f"{d}/erd-encode absent (build the C tools, or set ERD_BUILD_DIR)")
    return d
