import os
from typing import Any, ClassVar, Literal, NamedTuple, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, os.PathLike]
_BytesLike = Union[bytes, bytearray, memoryview]
_Image = npt.ArrayLike
_Method = Literal["joint", "paper", "erded", "ed"]
_Format = Literal["png", "tiff", "tif", "pgm"]
_Step = Union[int, Literal["auto"]]

__version__: str
__all__ = [
    "Error", "Mesh", "Wedges", "OptionInfo",
    "read_image", "write_image", "encode_image", "image_formats",
    "generate", "encode", "decode", "psnr", "options",
    "__version__", "version",
    "NoMemoryError", "InvalidArgumentError", "FormatError", "UnsupportedError", "LimitError",
    "OutOfDomainError", "CrossingError", "ChecksumError", "InternalError",
    "BufferTooSmallError",
]  # erd.IOError is public but left out, so that a star import keeps the built-in

def version() -> str: ...

class Error(Exception):
    status: str
    code: ClassVar[int]
    message: str
    def __init__(self, status: str, message: str) -> None: ...

class NoMemoryError(Error, MemoryError): ...
class InvalidArgumentError(Error, ValueError): ...
class IOError(Error, OSError): ...
class FormatError(Error): ...
class UnsupportedError(Error): ...
class LimitError(Error): ...
class OutOfDomainError(Error): ...
class CrossingError(Error): ...
class ChecksumError(Error): ...
class InternalError(Error): ...
class BufferTooSmallError(Error): ...

def read_image(
    source: Union[_Path, _BytesLike], *, grey: bool = ..., max_pixels: Optional[int] = ...
) -> Tuple[np.ndarray, int]: ...
def write_image(
    path: _Path, array: _Image, bits: Optional[int] = ..., *, format: Optional[_Format] = ...
) -> None: ...
def encode_image(array: _Image, bits: Optional[int] = ..., *, format: _Format = ...) -> bytes: ...
def image_formats() -> frozenset: ...
def psnr(a: _Image, b: _Image, bits: Optional[int] = ...) -> float: ...

class OptionInfo(NamedTuple):
    name: str
    description: str
    kind: Literal["real", "integer", "boolean"]
    min: float
    max: float
    min_exclusive: bool
    max_exclusive: bool
    constraint: str
    default_mesh: Union[float, int, bool]
    default_codec: Union[float, int, bool]

def options() -> dict[str, OptionInfo]: ...

class Wedges(NamedTuple):
    vertex: npt.NDArray[np.int32]
    face: npt.NDArray[np.int32]
    value: npt.NDArray[np.uint16]

class Mesh:
    def __init__(self, *args: Any, **kwargs: Any) -> None: ...  # raises TypeError
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def bits(self) -> int: ...
    @property
    def vertex_count(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...
    @property
    def constrained_edge_count(self) -> int: ...
    @property
    def wedge_count(self) -> int: ...
    @property
    def vertices(self) -> npt.NDArray[np.int32]: ...
    @property
    def triangles(self) -> npt.NDArray[np.int32]: ...
    @property
    def constrained(self) -> npt.NDArray[np.int32]: ...
    @property
    def wedges(self) -> Wedges: ...
    @property
    def corner_wedges(self) -> npt.NDArray[np.int32]: ...
    def render(self, scale: float = ...) -> np.ndarray: ...
    def psnr(self, image: _Image, bits: Optional[int] = ...) -> float: ...
    def to_bytes(self, value_step: int = ...) -> bytes: ...
    def __reduce__(self) -> Tuple[Any, Tuple[bytes]]: ...

def generate(
    array: _Image,
    bits: Optional[int] = ...,
    *,
    density: Optional[float] = ...,
    n: Optional[int] = ...,
    method: _Method = ...,
    codec: bool = ...,
    value_step: Optional[_Step] = ...,
    **options: Union[float, int, bool],
) -> Mesh: ...
def encode(
    array: _Image,
    bits: Optional[int] = ...,
    *,
    density: Optional[float] = ...,
    n: Optional[int] = ...,
    method: _Method = ...,
    codec: bool = ...,
    value_step: Optional[_Step] = ...,
    **options: Union[float, int, bool],
) -> bytes: ...
def decode(
    source: Union[_BytesLike, _Path],
    *,
    max_pixels: Optional[int] = ...,
    max_vertices: Optional[int] = ...,
    max_memory: Optional[int] = ...,
    check_crc: bool = ...,
) -> Mesh: ...
