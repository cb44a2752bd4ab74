"""Image files, in the format the file name asks for, written atomically (a temporary file in
the same folder, then rename: the old file stays until the new one is complete).

    .png .jpg .jpeg .webp .tif .tiff .bmp   8-bit sRGB pictures, through Pillow
    .exr                                    float32 channels R, G, B (+ Z, N.X, N.Y, N.Z)
    .npy                                    float32 (height, width, 3)
    .npz                                    float32 arrays rgb (+ depth, normals)

The float formats hold linear values; what the layers mean is in render/output.py.
"""

from __future__ import annotations

import io
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image

from ..scene.errors import SceneError

#: 8-bit formats: extension -> Pillow format
PILLOW_FORMATS = {".png": "PNG", ".jpg": "JPEG", ".jpeg": "JPEG", ".webp": "WEBP",
                  ".tif": "TIFF", ".tiff": "TIFF", ".bmp": "BMP"}
#: Pillow's defaults are 75 (JPEG) and 80 (WebP): visible blocking on smooth shading
SAVE_OPTIONS = {"JPEG": {"quality": 95}, "WEBP": {"quality": 95}}
#: formats of linear float values, which can hold extra layers (except .npy: one array)
FLOAT_FORMATS = (".exr", ".npy", ".npz")
#: extra layers a float file can hold besides the colour
AOVS = ("depth", "normals")


def _extension(path) -> str:
    return Path(path).suffix.lower()


def is_float_format(path) -> bool:
    return _extension(path) in FLOAT_FORMATS


def check_format(path, *, aovs=(), floats: bool = True) -> str:
    """The extension of `path` when sdfray can write it with these layers, else SceneError
    (one line naming the file). floats=False: 8-bit pictures only (contact sheets)."""
    ext = _extension(path)
    known = [*PILLOW_FORMATS, *(FLOAT_FORMATS if floats else ())]
    if ext in FLOAT_FORMATS and not floats:
        raise SceneError(f"float formats are for renders; this is an 8-bit picture "
                         f"(use {', '.join(known)})", str(path))
    if ext not in known:
        raise SceneError(f"unknown image format (use {', '.join(known)})", str(path))
    for a in aovs:
        if a not in AOVS:
            raise SceneError(f"unknown layer {a!r} (choose from {', '.join(AOVS)})", "aovs")
    if aovs and ext not in (".exr", ".npz"):
        raise SceneError(f"holds one picture; write {' and '.join(aovs)} to .exr or .npz",
                         str(path))
    return ext


# ---- writing -------------------------------------------------------------------------------

def atomic_write(path, write: Callable[[str], None]) -> None:
    """Call write(temporary path), then rename it to `path`: `path` is either the old file or
    the complete new one, never half."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent or ".")
    try:
        os.close(fd)
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_bytes(path, data: bytes) -> None:
    """Write bytes so that `path` is either the old file or the complete new one, never half."""
    atomic_write(path, lambda tmp: Path(tmp).write_bytes(data))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def image_bytes(image: np.ndarray, ext: str = ".png") -> bytes:
    """uint8 (height, width, 3) encoded in the 8-bit format of extension `ext`."""
    fmt = PILLOW_FORMATS[ext]
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buf, format=fmt,
                                                       **SAVE_OPTIONS.get(fmt, {}))
    return buf.getvalue()


def png_bytes(image: np.ndarray) -> bytes:
    return image_bytes(image, ".png")


def write_png(path, image: np.ndarray) -> None:
    atomic_write_bytes(path, png_bytes(image))


def write_image(path, image) -> None:
    """Write `image` in the format of `path`'s extension, atomically: a uint8 (height, width,
    3) picture for the 8-bit formats, a dict of float32 layers ("rgb" and any of "depth",
    "normals") for .exr, .npy (rgb only) and .npz."""
    ext = check_format(path, aovs=[k for k in image if k != "rgb"] if isinstance(image, dict)
                       else ())
    if ext in PILLOW_FORMATS:
        if isinstance(image, dict) or image.dtype != np.uint8:
            raise TypeError(f"{ext} holds a uint8 picture; render it with dtype=np.uint8")
        atomic_write_bytes(path, image_bytes(image, ext))
        return
    if not isinstance(image, dict):
        raise TypeError(f"{ext} holds float layers: pass a dict like {{'rgb': array}}")
    layers = {k: np.asarray(v, np.float32) for k, v in image.items()}
    if ext == ".exr":
        atomic_write(path, lambda tmp: _write_exr(tmp, layers))
    else:
        buf = io.BytesIO()
        if ext == ".npy":
            np.save(buf, layers["rgb"])
        else:
            np.savez(buf, **layers)
        atomic_write_bytes(path, buf.getvalue())


#: EXR channel names of each layer: Z is OpenEXR's name for depth
EXR_CHANNELS = {"rgb": ("R", "G", "B"), "depth": ("Z",), "normals": ("N.X", "N.Y", "N.Z")}


def _write_exr(path: str, layers: dict) -> None:
    import OpenEXR

    channels = {}
    for name, pixels in layers.items():
        planes = pixels[..., None] if pixels.ndim == 2 else pixels
        for i, channel in enumerate(EXR_CHANNELS[name]):
            channels[channel] = np.ascontiguousarray(planes[..., i])
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    try:
        with OpenEXR.File(header, channels) as f:
            f.write(path)
    except RuntimeError as e:   # OpenEXR's I/O errors (a full disk): an OSError like the rest
        raise OSError(str(e)) from None


# ---- reading -------------------------------------------------------------------------------

def read_png(path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def read_exr(path) -> dict:
    """An EXR file's channels by name, each float32 (height, width)."""
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as f:
        return {name: np.asarray(c.pixels) for name, c in f.channels().items()}
