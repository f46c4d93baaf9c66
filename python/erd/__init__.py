"""erd: ERD triangle-mesh image models (liberd) for Python.

An image becomes an ERD mesh -- a constrained Delaunay triangulation of
lattice points whose constrained edges follow the image's edges, with one
value per wedge and channel -- and back, and a mesh becomes a compact .erd
file::

    import erd
    image, bits = erd.read_image("lena.png")       # true depth (sBIT, maxval, ...)
    mesh = erd.generate(image, bits, density=0.02) # 2 % of the pixels
    data = mesh.to_bytes()                          # the .erd file
    back = erd.decode(data).render()                # bit-exact raster, a numpy array
    print(erd.psnr(image, back, bits))

``erd.encode(image, bits)`` is the short form of what the ``erd-encode`` tool
does (the codec preset), byte for byte.

This module is a thin layer over liberd's C API: every rule (depths, option
ranges and defaults, the format) is the library's; the module only checks
arguments, shapes the results as numpy arrays and maps errors to
``erd.Error`` subclasses. Every call that does real work (generate, decode,
encode, render, reading, writing and comparing images) releases the GIL, and
a Mesh may be shared by threads. A Mesh pickles as its .erd bytes.

Arrays: images are (H, W) arrays for grey and (H, W, C) arrays for C = 2,
3, 4 channels (grey and alpha; R, G, B; R, G, B and alpha, not
premultiplied), C-contiguous uint8 or uint16 arrays of the true sample
values (a 12-bit image holds 0..4095); an (H, W, 1) array is grey. Other
integer dtypes, other byte orders and non-contiguous views are converted (a
copy); floating point and other dtypes are refused with TypeError. Images
this module returns are uint8 for depths up to 8 bits and uint16 above,
(H, W) for grey and (H, W, C) otherwise.

Colour: a mesh has 1 to 4 value channels on one triangulation
(Mesh.channels), as its image: 1 grey; 2 grey and alpha; 3 Y, Co, Cg
(rendered as R, G, B); 4 Y, Co, Cg and alpha (rendered as RGBA).
"""
from __future__ import annotations

import collections
import difflib
import math
import numbers
import os

import numpy as np

from . import _erd

__all__ = [
    "Error", "Mesh", "Wedges", "OptionInfo",
    "read_image", "write_image", "encode_image", "image_formats",
    "generate", "encode", "decode", "psnr", "options",
    "__version__", "version",
]

#: The version of the liberd library compiled into this package.
__version__ = _erd.version()


def version() -> str:
    """The version string of the liberd library compiled in, e.g. "0.1.0"."""
    return _erd.version()


# ------------------------------------------------------------------ errors

class Error(Exception):
    """A liberd call failed.

    ``status`` is the library's status name (e.g. ``"ERD_E_FORMAT"``),
    ``code`` its number and ``message`` the library's detail message. Each
    status has its own subclass (``erd.FormatError``, ``erd.LimitError``,
    ...); a few also derive from the matching built-in exception
    (InvalidArgumentError from ValueError, NoMemoryError from MemoryError,
    IOError from OSError).
    """

    status: str = "ERD_E_UNKNOWN"
    code: int = 0

    def __init__(self, status: str, message: str) -> None:
        Exception.__init__(self, status, message)
        self.status = status
        self.message = message
        if isinstance(self, OSError):  # OSError's constructor read the args as errno
            self.errno = None
            self.strerror = message

    def __str__(self) -> str:
        return f"{self.message} ({self.status})"

    def __reduce__(self):
        return (type(self), (self.status, self.message))


# Class names for the status words whose plain title case reads badly, and
# the built-in exceptions some statuses also are.
_ERROR_WORDS = {"NOMEM": "NoMemory", "IO": "IO", "INVALID_ARG": "InvalidArgument"}
_ERROR_BUILTINS = {"NOMEM": MemoryError, "IO": OSError, "INVALID_ARG": ValueError}


def _make_error_classes():
    """One Error subclass per error status of the library, named from
    erd_status_name() ("ERD_E_FORMAT" -> FormatError)."""
    classes = {}
    for code in range(-1, -128, -1):
        name, description = _erd.status(code)
        if name == "ERD_E_UNKNOWN":
            continue
        word = name[len("ERD_E_"):]
        cls_name = _ERROR_WORDS.get(word, word.title().replace("_", "")) + "Error"
        bases = (Error,) + ((_ERROR_BUILTINS[word],) if word in _ERROR_BUILTINS else ())
        cls = type(cls_name, bases, {
            "__doc__": f"{name}: {description}.",
            "__module__": __name__,
            "status": name,
            "code": code,
        })
        classes[code] = cls
        globals()[cls_name] = cls
        if cls_name != "IOError":  # a star import must not shadow the built-in IOError
            __all__.append(cls_name)
    _erd.set_error_classes(classes, Error)
    return classes


_ERROR_CLASSES = _make_error_classes()

# ------------------------------------------------------------------ images

_MAX_DIMENSION = _erd.MAX_DIMENSION
_MAX_CHANNELS = 4
_FORMATS = {"png": _erd.FORMAT_PNG, "tiff": _erd.FORMAT_TIFF, "tif": _erd.FORMAT_TIFF,
            "pgm": _erd.FORMAT_PGM, "ppm": _erd.FORMAT_PPM, "pam": _erd.FORMAT_PPM}


def _dtype_for(bits: int) -> np.dtype:
    """The dtype of the images this module returns: uint8 up to 8 bits."""
    return np.dtype(np.uint8) if bits <= 8 else np.dtype(np.uint16)


def _image_shape(height: int, width: int, channels: int) -> tuple:
    """(H, W) for grey, (H, W, C) otherwise."""
    return (height, width) if channels == 1 else (height, width, channels)


def _new_image(height: int, width: int, channels: int, bits: int) -> np.ndarray:
    return np.empty(_image_shape(height, width, channels), _dtype_for(bits))


def _check_bits(bits, what: str = "bits") -> int:
    if isinstance(bits, (bool, np.bool_)) or not isinstance(bits, numbers.Integral):
        raise TypeError(f"{what} must be an integer in 1..16, not {type(bits).__name__}")
    bits = int(bits)
    if not 1 <= bits <= 16:
        raise ValueError(f"{what} must be in 1..16, not {bits}")
    return bits


def _as_image(array, bits, what: str = "image"):
    """(C-contiguous uint8/uint16 array, width, height, channels, bits) of
    an image argument: (H, W) or (H, W, C) with C in 1..4. The bits are
    required unless the dtype tells them (uint8: 8, bool: 1): a uint16 array
    may hold any depth from 9 to 16 bits, and guessing it silently changes
    the mesh. Samples above 2^bits - 1 are refused (the C layer checks
    uint8/uint16 ones as it copies)."""
    a = np.asarray(array)
    if not (a.ndim == 2 or (a.ndim == 3 and 1 <= a.shape[2] <= _MAX_CHANNELS)):
        raise ValueError(f"{what} must be (H, W) or (H, W, C) with C in 1..{_MAX_CHANNELS} "
                         f"(grey, grey+alpha, RGB, RGBA), got shape {a.shape}")
    height, width = a.shape[:2]
    channels = a.shape[2] if a.ndim == 3 else 1
    if not (1 <= width <= _MAX_DIMENSION and 1 <= height <= _MAX_DIMENSION):
        raise ValueError(f"{what}: width and height must be in 1..{_MAX_DIMENSION}, "
                         f"got {width} x {height}")
    dt = a.dtype
    if dt == np.bool_:
        bits = 1 if bits is None else _check_bits(bits)
        a = a.astype(np.uint8)
    elif dt.kind in "ui":
        if bits is None:
            if dt != np.uint8:
                raise ValueError(
                    f"{what}: bits is required for a {dt} array: its true depth (e.g. 12) "
                    "cannot be told from the dtype, and a wrong guess silently changes "
                    "the result (erd.read_image returns the depth with the array)")
            bits = 8
        bits = _check_bits(bits)
        if dt != np.uint8 and dt != np.uint16:
            # Signed, wider or non-native: check the range before narrowing.
            if a.size and (int(a.min()) < 0 or int(a.max()) > (1 << bits) - 1):
                raise ValueError(f"{what}: samples must be in 0..{(1 << bits) - 1} for "
                                 f"{bits} bits, got {int(a.min())}..{int(a.max())}")
            a = a.astype(np.uint8 if bits <= 8 else np.uint16)
    else:
        raise TypeError(
            f"{what}: dtype {dt} is not an integer image; liberd models integer samples "
            "(convert it first, e.g. np.rint(x * 255).astype(np.uint8))")
    return np.ascontiguousarray(a), width, height, channels, bits


def _is_bytes_like(obj) -> bool:
    return isinstance(obj, (bytes, bytearray, memoryview))


def read_image(source, *, grey: bool = False, max_pixels: int | None = None):
    """Read a PNG, TIFF, PGM, PPM or PAM image (chosen by content) with liberd's own rules.

    ``source`` is a path (str or os.PathLike) or the file's content
    (bytes, bytearray or memoryview). Returns ``(array, bits)``: a uint8
    (up to 8 bits) or uint16 array of the true sample values, and the true
    depth -- from PNG sBIT, Netpbm maxval or TIFF MaxSampleValue, so a 12-bit
    PNG gives bits 12 and values 0..4095 (see erd_image_read_memory() in
    include/erd/image.h for the rules). The array is (H, W) for a grey file
    and (H, W, C) for grey+alpha (C = 2), RGB (3) and RGBA (4); palettes
    are expanded. ``grey=True`` converts colour to one grey channel with
    integer BT.709 luma (alpha dropped), an (H, W) array.
    ``max_pixels`` (default 2^28) refuses larger images with LimitError.
    """
    flags = _erd.READ_TO_GREY if _check_flag(grey, "grey") else 0
    limit = _check_limit(max_pixels, "max_pixels")
    if _is_bytes_like(source):
        return _erd.read_image_memory(source, flags, limit, _new_image)
    if isinstance(source, (str, os.PathLike)):
        return _erd.read_image_file(source, flags, limit, _new_image)
    raise TypeError("read_image() needs a path (str or os.PathLike) or the file's bytes, "
                    f"not {type(source).__name__}")


_FORMAT_NAMES = "'png', 'tiff', 'pgm', 'ppm' or 'pam'"


def _format_code(fmt, allow_auto: bool) -> int:
    if fmt is None and allow_auto:
        return _erd.FORMAT_AUTO
    if not isinstance(fmt, str):
        raise TypeError(f"format must be {_FORMAT_NAMES}, not {type(fmt).__name__}")
    code = _FORMATS.get(fmt.lower().lstrip("."))
    if code is None:
        raise ValueError(f"format must be {_FORMAT_NAMES}, not {fmt!r}")
    return code


def _check_writable(code: int, path, channels: int) -> None:
    """PGM holds grey only: say so, and what holds the image, before the
    library's UnsupportedError would."""
    if channels == 1:
        return
    pgm = code == _erd.FORMAT_PGM or (
        code == _erd.FORMAT_AUTO and os.fsdecode(path).lower().endswith(".pgm"))
    if pgm:
        raise ValueError(f"PGM holds grey images only, and this image has {channels} "
                         "channels: write it as PNG, TIFF, PPM or PAM (format='png', "
                         "'tiff' or 'ppm'), or pass its first channel, array[..., 0]")


def write_image(path, array, bits: int | None = None, *, format: str | None = None) -> None:
    """Write an image -- (H, W) grey, (H, W, C) grey+alpha, RGB or RGBA --
    as PNG, TIFF, PGM or PPM/PAM.

    The format is ``format`` ('png', 'tiff', 'pgm', or 'ppm' / 'pam', the
    one Netpbm writer: P5 for grey, P6 for RGB, P7 PAM for alpha) or else
    the path's extension (.png, .tif, .tiff, .pgm, .ppm, .pam). PGM holds
    grey only (ValueError otherwise). The file records the true depth (PNG
    sBIT, TIFF MaxSampleValue, Netpbm maxval), so read_image() gives back
    the same array and bits. ``bits`` is required for uint16 arrays (see
    generate()).
    """
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be str or os.PathLike, not {type(path).__name__}")
    code = _format_code(format, True)
    a, w, h, c, bits = _as_image(array, bits)
    _check_writable(code, path, c)
    _erd.write_image(path, a, w, h, c, bits, code)


def encode_image(array, bits: int | None = None, *, format: str = "png") -> bytes:
    """The bytes of write_image() for an in-memory file ('png', 'tiff',
    'pgm', 'ppm' or 'pam')."""
    code = _format_code(format, False)
    a, w, h, c, bits = _as_image(array, bits)
    _check_writable(code, "", c)
    return _erd.encode_image(a, w, h, c, bits, code)


_image_formats = None


def image_formats() -> frozenset:
    """The image formats this build reads and writes: 'pgm' and 'ppm'
    (Netpbm: PGM, PPM and PAM) always, 'png' and 'tiff' when libpng and
    libtiff were found at build time."""
    global _image_formats
    if _image_formats is None:
        found = set()
        one = np.zeros((1, 1), np.uint8)
        for name in ("png", "tiff", "pgm", "ppm"):
            try:
                encode_image(one, 8, format=name)
                found.add(name)
            except UnsupportedError:  # noqa: F821 (made by _make_error_classes)
                pass
        _image_formats = frozenset(found)
    return _image_formats


def psnr(a, b, bits: int | None = None) -> float:
    """PSNR in dB of image ``b`` against reference ``a`` (same shape, grey
    or colour), with peak 2^bits - 1, over every sample of every channel
    (for RGB the mean of the three channels' MSE, alpha counted when
    present); +inf when they are equal. ``bits`` as in generate()."""
    a, w, h, c, bits_a = _as_image(a, bits, "a")
    b, w2, h2, c2, bits_b = _as_image(b, bits, "b")
    if (h, w, c) != (h2, w2, c2):
        raise ValueError(f"psnr(): shapes differ, {_image_shape(h, w, c)} and "
                         f"{_image_shape(h2, w2, c2)}")
    if bits_a != bits_b:
        raise ValueError(f"psnr(): bit depths differ, {bits_a} and {bits_b}; pass bits=")
    return _erd.psnr(a, b, w, h, c, bits_a)


# ------------------------------------------------------- tuning options

OptionInfo = collections.namedtuple("OptionInfo", [
    "name", "description", "kind", "min", "max", "min_exclusive", "max_exclusive",
    "constraint", "default_mesh", "default_codec"])
OptionInfo.__doc__ = """A tuning option of generate(), as liberd describes it
(erd_generate_option_info): kind is 'real', 'integer' or 'boolean'; the
range is min..max (each end excluded when its flag is set), with
``constraint`` the range in words when it is more than that (e.g. 'odd');
default_mesh and default_codec are the defaults of codec=False and True."""

_KINDS = {_erd.OPTION_REAL: "real", _erd.OPTION_INTEGER: "integer",
          _erd.OPTION_BOOLEAN: "boolean"}


def _load_options():
    out = {}
    for (name, description, kind, lo, hi, flags, constraint, d_mesh,
         d_codec) in _erd.option_infos():
        kind = _KINDS.get(kind, "real")
        conv = (lambda v: v) if kind == "real" else (
            (lambda v: int(v)) if kind == "integer" else (lambda v: bool(v)))
        out[name] = OptionInfo(name, description, kind, lo, hi,
                               bool(flags & _erd.OPTION_MIN_EXCLUSIVE),
                               bool(flags & _erd.OPTION_MAX_EXCLUSIVE),
                               constraint, conv(d_mesh), conv(d_codec))
    return out


_OPTIONS = _load_options()


def options() -> dict:
    """The tuning options generate() takes by keyword, with their kind,
    range and the defaults of both presets: {name: OptionInfo}."""
    return dict(_OPTIONS)


def _tuning(opts: dict, caller: str):
    """(name, value) pairs for the C layer: names known and values of the
    option's kind here; ranges are checked by liberd (InvalidArgumentError,
    a ValueError, naming the option and its range) before any work."""
    out = []
    for name, value in opts.items():
        info = _OPTIONS.get(name)
        if info is None:
            close = difflib.get_close_matches(name, list(_OPTIONS), 1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TypeError(f"{caller}() got an unexpected keyword argument {name!r}{hint}; "
                            "erd.options() lists the tuning options")
        is_bool = isinstance(value, (bool, np.bool_))
        if info.kind == "boolean":
            if not (is_bool or (isinstance(value, numbers.Integral) and value in (0, 1))):
                raise TypeError(f"{name} is a boolean option, not {type(value).__name__}")
        elif info.kind == "integer":
            if is_bool or not isinstance(value, numbers.Integral):
                raise TypeError(f"{name} is an integer option, not {type(value).__name__}")
        elif is_bool or not isinstance(value, numbers.Real):
            raise TypeError(f"{name} is a real option, not {type(value).__name__}")
        out.append((name, float(value)))
    return out


# ---------------------------------------------------------------- the mesh

_METHODS = {"joint": _erd.METHOD_JOINT, "paper": _erd.METHOD_PAPER,
            "erded": _erd.METHOD_ERDED, "ed": _erd.METHOD_ED}

Wedges = collections.namedtuple("Wedges", ["vertex", "face", "value"])
Wedges.__doc__ = """The wedges of a mesh, indexed by wedge id k (0..K-1):

- vertex[k] (int32): the vertex the wedge belongs to; a vertex v owns the
  contiguous ids of its wedges, numbered counter-clockwise (the positive
  orient sense: clockwise on screen, y pointing down) as formats/raster.md
  defines, and ids are ordered by vertex id;
- face[k] (int32): the wedge's first face, the triangle that follows the
  constrained or hull edge where the wedge's fan begins; for a wedge with no
  such edge (the single wedge of an interior vertex without constrained
  edges) the first triangle of erd_cdt_vertex_star()'s list; -1 on a 1-D
  domain, which has no triangles;
- value[k] (uint16): the wedge's value in channel 0 (grey, or Y of a
  colour mesh), in sample units; Mesh.channel_values(c) gives every
  channel's.

Mesh.corner_wedges gives the wedge each triangle corner sees, so
``w.value[mesh.corner_wedges]`` are the (M, 3) corner values."""


def _check_flag(value, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, not {type(value).__name__}")
    return bool(value)


def _check_limit(value, name: str) -> int:
    """A positive integer limit, or None for liberd's default (passed as 0)."""
    if value is None:
        return 0
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be a positive integer or None, not {type(value).__name__}")
    if not 1 <= int(value) < (1 << 64):
        raise ValueError(f"{name} must be a positive integer, not {value}")
    return int(value)


# What a mesh of each channel count models (its render's layout).
_CHANNEL_NAMES = {1: "grey", 2: "grey+alpha", 3: "RGB", 4: "RGBA"}


def _as_values(values, count: int, bits: int) -> np.ndarray:
    """A C-contiguous uint16 array of ``count`` wedge values in 0..2^bits - 1."""
    a = np.asarray(values)
    if a.shape != (count,):
        raise ValueError(f"values must be a 1-D array of the mesh's {count} wedge values "
                         f"(mesh.wedge_count), got shape {a.shape}")
    if a.dtype == np.bool_ or a.dtype.kind not in "ui":
        raise TypeError(f"values must be integers, not {a.dtype}")
    top = (1 << bits) - 1
    if a.size and (int(a.min()) < 0 or int(a.max()) > top):
        raise ValueError(f"values must be in 0..{top} for {bits} bits, "
                         f"got {int(a.min())}..{int(a.max())}")
    return np.ascontiguousarray(a, np.uint16)


class Mesh:
    """An ERD mesh: made by erd.generate() or erd.decode(), never changed
    (with_channel_values() and with_channels() make changed copies).

    Properties: ``width``, ``height``, ``bits`` and ``channels`` of the
    modelled image; the counts; and as fresh numpy arrays: ``vertices``
    (N, 2) int32 (x, y) lattice points (x the column, y the row, pointing
    down), ``triangles`` (M, 3) int32 vertex ids (positive orientation),
    ``constrained`` (K, 2) int32 vertex-id pairs of the constrained edges
    (lower id first, sorted), ``wedges`` (see erd.Wedges) and
    ``corner_wedges`` (M, 3) int32.

    Channels: one triangulation and its wedges serve 1 to 4 value channels,
    as many as the image had: 1 grey; 2 grey and alpha; 3 Y, Co, Cg,
    rendered as R, G, B (formats/raster.md, "Channels"); 4 Y, Co, Cg and
    alpha, rendered as RGBA. channel_values(c) reads the K wedge values of
    channel c (Co and Cg are offset by 2^(bits-1): that value is no colour).

    A Mesh pickles as its .erd bytes (to_bytes()); unpickling decodes them,
    which gives the same points, constrained edges, wedge values and raster
    (vertex ids follow the decoder's order), whatever the mesh's size: the
    decoder's limits for untrusted files do not apply to a pickle, which is
    trusted data by nature. copy.copy() and copy.deepcopy() give the same
    mesh, ids and all, without encoding. Threads may share a Mesh.
    """

    __slots__ = ("_h", "_info", "__weakref__")

    def __init__(self, *args, **kwargs) -> None:
        raise TypeError("erd.Mesh objects are made by erd.generate() or erd.decode()")

    @classmethod
    def _wrap(cls, handle) -> Mesh:
        self = object.__new__(cls)
        self._h = handle
        self._info = handle.info()
        return self

    width = property(lambda self: self._info[0], doc="Image width (columns).")
    height = property(lambda self: self._info[1], doc="Image height (rows).")
    bits = property(lambda self: self._info[2], doc="Bits per sample of the modelled image.")
    vertex_count = property(lambda self: self._info[3], doc="N, corners included.")
    triangle_count = property(lambda self: self._info[4], doc="M (0 on a 1-D domain).")
    constrained_edge_count = property(lambda self: self._info[5],
                                      doc="Number of constrained edges.")
    wedge_count = property(lambda self: self._info[6], doc="K, the number of wedge values.")
    channels = property(lambda self: self._info[7],
                        doc="Value channels, 1..4: grey, grey+alpha, Y Co Cg (RGB), "
                            "Y Co Cg alpha (RGBA).")

    @property
    def vertices(self) -> np.ndarray:
        """(N, 2) int32: the (x, y) of each vertex; vertices 0-3 are the corners."""
        out = np.empty((self.vertex_count, 2), np.int32)
        self._h.vertices(out)
        return out

    @property
    def triangles(self) -> np.ndarray:
        """(M, 3) int32 vertex ids, each triangle positively oriented."""
        out = np.empty((self.triangle_count, 3), np.int32)
        self._h.triangles(out)
        return out

    @property
    def constrained(self) -> np.ndarray:
        """(K, 2) int32 vertex ids of the constrained edges, lower id first, sorted."""
        out = np.empty((self.constrained_edge_count, 2), np.int32)
        self._h.constrained(out)
        return out

    @property
    def wedges(self) -> Wedges:
        """Vertex, first face and value of every wedge (see erd.Wedges)."""
        k = self.wedge_count
        w = Wedges(np.empty(k, np.int32), np.empty(k, np.int32), np.empty(k, np.uint16))
        self._h.wedges(w.vertex, w.face, w.value)
        return w

    @property
    def corner_wedges(self) -> np.ndarray:
        """(M, 3) int32: the wedge id each triangle corner sees."""
        out = np.empty((self.triangle_count, 3), np.int32)
        self._h.corner_wedges(out)
        return out

    def _channel(self, channel) -> int:
        if isinstance(channel, (bool, np.bool_)) or not isinstance(channel, numbers.Integral):
            raise TypeError(f"channel must be an integer, not {type(channel).__name__}")
        if not 0 <= int(channel) < self.channels:
            raise IndexError(f"channel must be in 0..{self.channels - 1} (the mesh has "
                             f"{self.channels}: {_CHANNEL_NAMES[self.channels]}), "
                             f"not {channel}")
        return int(channel)

    def channel_values(self, channel: int) -> np.ndarray:
        """(K,) uint16: the wedge values of one channel (0..channels-1), in
        wedge-id order (see erd.Wedges); channel 0 is ``wedges.value``."""
        c = self._channel(channel)
        out = np.empty(self.wedge_count, np.uint16)
        self._h.channel_values(c, out)
        return out

    def with_channel_values(self, channel: int, values) -> Mesh:
        """A new Mesh, this one with the wedge values of ``channel`` replaced
        by ``values`` ((K,) integers in 0..2^bits - 1, K = wedge_count);
        this mesh is unchanged."""
        c = self._channel(channel)
        v = _as_values(values, self.wedge_count, self.bits)
        return Mesh._wrap(self._h.with_channel_values(c, v))

    def with_channels(self, channels: int) -> Mesh:
        """A new Mesh of the same geometry with ``channels`` (1..4) value
        channels: the channels both counts have keep their values, new ones
        start neutral (Co, Cg 2^(bits-1): no colour; alpha 2^bits - 1:
        opaque). So with_channels(3) of a grey mesh renders its grey as RGB,
        and with_channels(1) of a colour mesh keeps its luma."""
        if isinstance(channels, (bool, np.bool_)) or not isinstance(channels, numbers.Integral):
            raise TypeError(f"channels must be an integer, not {type(channels).__name__}")
        if not 1 <= int(channels) <= _MAX_CHANNELS:
            raise ValueError(f"channels must be in 1..{_MAX_CHANNELS}, not {channels}")
        return Mesh._wrap(self._h.with_channels(int(channels)))

    def render(self, scale=1, *, threads: int = 1) -> np.ndarray:
        """The image the model represents, bit-exact (formats/raster.md): a
        (height, width) array for a grey mesh, (height, width, channels) for
        the others (R, G, B after the inverse colour transform, then alpha);
        uint8 up to 8 bits, uint16 above.

        With ``scale`` != 1, the mesh rendered at round(scale * width) x
        round(scale * height) samples (formats/resample.md, as
        ``erd-decode --scale``): constrained edges stay sharp where an
        upscaled image would blur them.

        ``threads`` (scale 1): the faces are drawn on that many threads (0:
        every core, at most 64 used); the image is the same for every
        count."""
        if isinstance(scale, (bool, np.bool_)) or not isinstance(scale, numbers.Real):
            raise TypeError(f"scale must be a number, not {type(scale).__name__}")
        if not (math.isfinite(scale) and scale > 0):
            raise ValueError(f"scale must be a positive finite number, not {scale}")
        if isinstance(threads, (bool, np.bool_)) or not isinstance(threads, numbers.Integral):
            raise TypeError(f"threads must be an integer, not {type(threads).__name__}")
        if not 0 <= int(threads) <= 64:
            raise ValueError(f"threads must be 0 (every core) or 1..64, not {threads}")
        if scale == 1:
            return self._h.render(_new_image, int(threads))
        return _render_scaled(self, scale)

    def psnr(self, image, bits: int | None = None) -> float:
        """Exact PSNR in dB of the model against ``image`` (the mesh's size
        and channels), with peak 2^mesh.bits - 1, over every sample (as
        erd.psnr(image, mesh.render())); a grey mesh computes it without
        rendering. ``bits`` is the image's depth, by default the mesh's."""
        a, w, h, c, bits = _as_image(image, self.bits if bits is None else bits)
        if (w, h) != (self.width, self.height):
            raise ValueError(f"image is {w} x {h}, the mesh {self.width} x {self.height}")
        if c != self.channels:
            raise ValueError(f"image has {c} channel{'s' * (c > 1)}, the mesh "
                             f"{self.channels} ({_CHANNEL_NAMES[self.channels]})")
        return self._h.psnr(a, bits)

    def to_bytes(self, value_step: int = 0) -> bytes:
        """The .erd file of the mesh. ``value_step`` 0 (default) stores every
        wedge value exactly with the largest step that can; a larger step
        quantises the values (lossy unless they lie on its grid)."""
        step = _check_step(value_step, allow_none=False)
        return self._h.encode(step)

    def __reduce__(self):
        return (_unpickle_mesh, (self.to_bytes(),))

    def __copy__(self) -> Mesh:
        return Mesh._wrap(self._h)  # the handle never changes: share it

    def __deepcopy__(self, memo) -> Mesh:
        return Mesh._wrap(self._h)

    def __repr__(self) -> str:
        kind = "" if self.channels == 1 else " " + _CHANNEL_NAMES[self.channels]
        return (f"<erd.Mesh {self.width}x{self.height} {self.bits}-bit{kind}: "
                f"{self.vertex_count} vertices, {self.triangle_count} triangles, "
                f"{self.constrained_edge_count} constrained edges, {self.wedge_count} wedges>")


def _render_scaled(mesh: Mesh, scale) -> np.ndarray:
    # the sizes erd-decode --scale renders (tools/erd-decode.c)
    w = math.floor(scale * mesh.width + 0.5)
    h = math.floor(scale * mesh.height + 0.5)
    if not (1 <= w <= 65535 and 1 <= h <= 65535):
        raise ValueError(f"scale {scale} gives a {w} x {h} image, outside 1..65535")
    return mesh._h.render_scaled(_new_image, w, h)


def _check_step(value, allow_none: bool) -> int:
    if value is None and allow_none:
        return -1
    if value == "auto":
        return 0
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"value_step must be an integer or 'auto', not {type(value).__name__}")
    if not 0 <= int(value) <= 65536:
        raise ValueError(f"value_step must be in 0..65536 (at most 2^bits), not {value}")
    return int(value)


def _generate(caller, array, bits, density, n, method, codec, value_step, opts):
    a, w, h, c, bits = _as_image(array, bits)
    if not isinstance(method, str):
        raise TypeError(f"method must be a str, not {type(method).__name__}")
    m = _METHODS.get(method)
    if m is None:
        raise ValueError(f"method must be one of {', '.join(map(repr, _METHODS))}, "
                         f"not {method!r}")
    codec = _check_flag(codec, "codec")
    if density is not None and n is not None:
        raise ValueError(f"{caller}(): give density or n, not both")
    points = 0
    dens = 0.0
    if n is not None:
        if isinstance(n, (bool, np.bool_)) or not isinstance(n, numbers.Integral):
            raise TypeError(f"n must be an integer, not {type(n).__name__}")
        if not 1 <= int(n) <= w * h:
            raise ValueError(f"n must be in 1..{w * h} (the pixels), not {n}")
        points = int(n)
    elif density is not None:
        if isinstance(density, (bool, np.bool_)) or not isinstance(density, numbers.Real):
            raise TypeError(f"density must be a number, not {type(density).__name__}")
        if not 0 < float(density) <= 1:
            raise ValueError(f"density must be in (0, 1] (a fraction of the pixels: "
                             f"0.02 is 2 %), not {density}")
        dens = float(density)
    step = _check_step(value_step, allow_none=True)
    tuning = _tuning(opts, caller)
    return _erd.generate(a, w, h, c, bits, codec, points, dens, m, step, tuning)


def generate(array, bits: int | None = None, *, density: float | None = None,
             n: int | None = None, method: str = "joint", codec: bool = False,
             value_step=None, **options) -> Mesh:
    """Generate the ERD mesh of an image.

    ``array``: the image's true sample values, (H, W) grey or (H, W, C)
    grey+alpha, RGB or RGBA; ``bits``: its depth, required unless the dtype
    tells it (uint8: 8, bool: 1) -- use the bits read_image() returns. A
    colour or alpha image makes one geometry (from its luma, and alpha) and
    a mesh of as many channels (Y, Co, Cg for RGB; see Mesh). ``density`` (a fraction of the pixels, default
    0.02) or ``n`` (vertices, corners included) sets the mesh size.
    ``method``: 'joint' (joint least squares, default), 'paper' (Mostafavian
    and Adams), 'erded' (Tu and Adams) or 'ed' (error diffusion only, no
    constraints). ``codec=True`` uses the compression preset (what
    erd-encode uses: the best mesh per byte once encoded) instead of the best
    mesh per vertex. ``value_step``: wedge values on that quantiser grid (1:
    every integer, 'auto' or 0: chosen from the mesh's error), by default the
    preset's. Further keywords are liberd's tuning options (erd.options()
    lists them with their ranges and defaults), e.g. ``edge_high=0.06``.
    """
    return Mesh._wrap(_generate("generate", array, bits, density, n, method, codec,
                                value_step, options))


def encode(array, bits: int | None = None, *, density: float | None = None,
           n: int | None = None, method: str = "joint", codec: bool = True,
           value_step=None, **options) -> bytes:
    """generate(...).to_bytes() with the compression preset by default:
    the bytes ``erd-encode IN -o OUT -d 2`` writes for the same image and
    options (a colour image as colour, as erd-encode without --grey; the
    luma of read_image(path, grey=True) is what erd-encode --grey
    encodes)."""
    h = _generate("encode", array, bits, density, n, method, codec, value_step, options)
    return h.encode(0)


def decode(source, *, max_pixels: int | None = None, max_vertices: int | None = None,
           max_memory: int | None = None, check_crc: bool = True) -> Mesh:
    """Decode an .erd file into a Mesh: ``source`` is its content
    (bytes-like) or a path (str or os.PathLike).

    The limits (default 2^26 pixels, 2^22 vertices, 2^30 bytes of decoder
    memory) refuse larger files with LimitError before allocating for them;
    ``check_crc=False`` skips the CRC-32 (to salvage a damaged file)."""
    flags = 0 if _check_flag(check_crc, "check_crc") else _erd.DECODE_IGNORE_CRC
    mv = _check_limit(max_vertices, "max_vertices")
    if mv >= 1 << 32:
        raise ValueError(f"max_vertices must be below 2^32, not {mv}")
    limits = (_check_limit(max_pixels, "max_pixels"), mv,
              _check_limit(max_memory, "max_memory"), flags)
    if isinstance(source, (str, os.PathLike)):
        return Mesh._wrap(_erd.decode_file(source, *limits))
    if not _is_bytes_like(source):
        try:
            source = memoryview(source)
        except TypeError:
            raise TypeError("decode() needs the file's bytes or a path, not "
                            f"{type(source).__name__}") from None
    return Mesh._wrap(_erd.decode(source, *limits))


# Limits no mesh liberd can make exceeds (65535 x 65535 lattice points).
_NO_LIMITS = dict(max_pixels=_MAX_DIMENSION * _MAX_DIMENSION, max_vertices=(1 << 32) - 1,
                  max_memory=(1 << 63))


def _unpickle_mesh(data) -> Mesh:
    """Mesh.__reduce__'s reconstructor (pickles name it: keep its name).
    decode() without its limits for untrusted input: a pickle is trusted
    (it can run any code anyway), and a mesh generated from a large image
    would exceed them."""
    return decode(data, **_NO_LIMITS)
