"""Module surface: version, error classes, tuning options, stubs."""
import ast
import pathlib

import pytest

import erd
from erd import _erd


def test_version_matches_library_and_package():
    assert erd.__version__ == erd.version() == _erd.version()
    meson = (pathlib.Path(__file__).resolve().parent.parent / "meson.build")
    if meson.is_file():  # the package version is written there
        assert f"version: '{erd.__version__}'" in meson.read_text()


EXPECTED_ERRORS = {
    "NoMemoryError": ("ERD_E_NOMEM", -1, MemoryError),
    "InvalidArgumentError": ("ERD_E_INVALID_ARG", -2, ValueError),
    "IOError": ("ERD_E_IO", -3, OSError),
    "FormatError": ("ERD_E_FORMAT", -4, None),
    "UnsupportedError": ("ERD_E_UNSUPPORTED", -5, None),
    "LimitError": ("ERD_E_LIMIT", -6, None),
    "OutOfDomainError": ("ERD_E_OUT_OF_DOMAIN", -7, None),
    "CrossingError": ("ERD_E_CROSSING", -8, None),
    "ChecksumError": ("ERD_E_CHECKSUM", -9, None),
    "InternalError": ("ERD_E_INTERNAL", -10, None),
    "BufferTooSmallError": ("ERD_E_BUFFER_TOO_SMALL", -11, None),
}


@pytest.mark.parametrize("name", sorted(EXPECTED_ERRORS))
def test_error_classes(name):
    status, code, builtin = EXPECTED_ERRORS[name]
    cls = getattr(erd, name)
    assert issubclass(cls, erd.Error)
    assert (name in erd.__all__) == (name != "IOError")  # never shadow the built-in
    assert cls.status == status and cls.code == code
    if builtin is not None:
        assert issubclass(cls, builtin)
    e = cls(status, "the library's message")
    assert e.status == status and e.message == "the library's message"
    assert str(e) == f"the library's message ({status})"
    import pickle
    e2 = pickle.loads(pickle.dumps(e))
    assert type(e2) is cls and e2.status == status and e2.message == e.message


def test_every_library_status_has_a_class():
    n = 0
    for code in range(-1, -128, -1):
        name, _ = _erd.status(code)
        if name != "ERD_E_UNKNOWN":
            n += 1
            assert any(getattr(erd, c).status == name for c in EXPECTED_ERRORS)
    assert n == len(EXPECTED_ERRORS)


def test_options_come_from_the_library():
    opts = erd.options()
    assert len(opts) == len(_erd.option_infos()) > 0
    for name, info in opts.items():
        assert info.name == name and info.description
        assert info.kind in ("real", "integer", "boolean")
        assert info.min <= info.max
    assert "edge_high" in opts and opts["edge_high"].kind == "real"
    opts.clear()  # a copy
    assert erd.options()


def test_stub_names_match_module():
    stub = pathlib.Path(erd.__file__).with_name("__init__.pyi")
    assert pathlib.Path(erd.__file__).with_name("py.typed").is_file()
    tree = ast.parse(stub.read_text())
    names = set()
    mesh_members = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef) and node.name == "Mesh":
            mesh_members = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
        if isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    public = set(erd.__all__)
    assert public - {"__version__"} <= names | {"__version__"}
    real_mesh = {n for n in dir(erd.Mesh) if not n.startswith("_")}
    assert real_mesh <= mesh_members, real_mesh - mesh_members


def test_stubs_agree_with_the_module():
    """mypy's stubtest compares erd/__init__.pyi with the runtime module
    (skipped when mypy is not installed; .ci/run installs it)."""
    pytest.importorskip("mypy.stubtest")
    import subprocess
    import sys
    p = subprocess.run([sys.executable, "-m", "mypy.stubtest", "erd"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr


USAGE = """
import pickle
import numpy as np
import erd

img, bits = erd.read_image("x.png")
m: erd.Mesh = erd.generate(img, bits, density=0.02, method="paper", edge_high=0.06)
v: np.ndarray = m.vertices
face: np.ndarray = m.wedges.face
data: bytes = erd.encode(img, bits, n=300, value_step="auto")
r = erd.decode(data, max_pixels=1 << 20).render()
p: float = erd.psnr(img, r, bits) + m.psnr(img)
lo: float = erd.options()["edge_high"].min
try:
    erd.decode(b"")
except erd.FormatError as e:
    s: str = e.status + e.message
m2 = pickle.loads(pickle.dumps(m))
rgb: erd.Mesh = erd.generate(np.zeros((8, 8, 3), np.uint8)).with_channels(4)
n: int = rgb.channels
co: np.ndarray = rgb.channel_values(1)
m3: erd.Mesh = rgb.with_channel_values(1, co).with_channel_values(2, [128] * rgb.wedge_count)
erd.write_image("x.ppm", m3.render(), 8, format="pam")
"""


def test_stubs_type_check_typical_use(tmp_path):
    pytest.importorskip("mypy")
    import subprocess
    import sys
    f = tmp_path / "usage.py"
    f.write_text(USAGE)
    p = subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(f)],
                       capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
