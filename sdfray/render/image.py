"""Image files, in the format the file name asks for, written atomically (a temporary file in
the same folder, then rename: the old file stays until the new one is complete).

    .png .jpg .jpeg .webp .tif .tiff .bmp   8-bit sRGB pictures, through Pillow
    .exr                                    float32 channels R, G, B (+ Z, N.X, N.Y, N.Z)
    .npy                                    float32 (height, width, 3)
    .npz                                    float32 arrays rgb (+ depth, normals)

The float formats hold linear values; what the layers mean is in render/output.py.
"""

from __future__ import annotations

import glob
import io
import os
import signal
import stat
import sys
import tempfile
import threading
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
    """The format's extension; `-` (stdout) is a PNG."""
    return ".png" if str(path) == "-" else Path(path).suffix.lower()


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

#: temporary files are named .<name>.sdfray-<pid>-<random>.tmp beside the file they become
TEMP_INFIX = ".sdfray-"


def output_target(path) -> Path:
    """The file a write to `path` replaces: `path` itself, or the file a symlink at `path`
    points to (the link stays a link). SceneError for a folder or for anything at the path
    that is not a regular file (a device, FIFO or socket: renaming over it would replace
    /dev/null with a picture), and for a name the file system cannot hold."""
    path = Path(path)
    try:
        target = Path(os.path.realpath(path)) if path.is_symlink() else path
        st = target.stat()
    except (FileNotFoundError, NotADirectoryError):   # a new file, a dangling link (written
        return target                                 # where it points), or a bad folder
    except OSError as e:   # a name too long, a loop of symlinks, no permission
        raise SceneError(f"cannot write: {e.strerror or e}", _short(path)) from None
    if stat.S_ISDIR(st.st_mode):
        raise SceneError("is a folder; give a file name like out.png", str(path))
    if not stat.S_ISREG(st.st_mode):
        raise SceneError("is not a regular file (a device, FIFO or socket); sdfray replaces "
                         "only files (-o - writes to stdout)", str(path))
    return target


def _short(path, limit: int = 120) -> str:
    text = str(path)
    return text if len(text) <= limit else f"{text[:limit // 2]}...{text[-limit // 2:]}"


def _temp_prefix(target: Path) -> str:
    """.<name>.sdfray-: the name cut so that the temporary name fits in 255 bytes."""
    name = target.name.encode()[:160].decode(errors="ignore")
    return f".{name}{TEMP_INFIX}"


def remove_stale_temps(target: Path) -> list[Path]:
    """Delete temporary files of earlier writes to `target` whose process is gone (killed
    between creating the temporary file and renaming it); returns those removed."""
    removed = []
    prefix = _temp_prefix(target)
    try:
        candidates = list(target.parent.glob(f"{glob.escape(prefix)}*.tmp"))
    except OSError:
        return removed
    for tmp in candidates:
        pid = tmp.name[len(prefix):].split("-", 1)[0]
        if not pid.isdigit() or _alive(int(pid)):
            continue
        try:
            tmp.unlink()
            removed.append(tmp)
        except OSError:
            pass
    return removed


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:   # another user's process
        return True
    return True


class _Terminated(SystemExit):
    """SIGTERM during a write: unwinds like Ctrl-C so the temporary file is removed."""


class _cleanup_on_sigterm:
    """While a temporary file exists, SIGTERM raises (main thread only; elsewhere signals
    cannot be caught) so that the `except` below deletes it; Ctrl-C already raises."""

    def __enter__(self):
        self.old = None
        if threading.current_thread() is threading.main_thread():
            def stop(signum, frame):
                raise _Terminated(128 + signum)
            self.old = signal.signal(signal.SIGTERM, stop)

    def __exit__(self, *exc):
        if self.old is not None:
            signal.signal(signal.SIGTERM, self.old)


def atomic_write(path, write: Callable[[str], None]) -> None:
    """Call write(temporary path), then rename it to `path`: `path` is either the old file or
    the complete new one, never half. The rules are those of atomic_write_all."""
    atomic_write_all([(path, write)])


def atomic_write_all(jobs) -> None:
    """Write several files so that either all are replaced or none: every write(temporary
    path) runs first, and only when all succeeded are the temporary files renamed over their
    paths (`jobs`: (path, write) pairs). Each file:

    - a symlink is followed: its target is replaced and the link stays;
    - anything but a regular file is refused (output_target); a hard link gets a new file
      (the other names keep the old contents: a rename cannot keep a link);
    - an existing file keeps its permission bits; a new one gets 0666 less the umask;
    - the data and the folder entry are fsync'ed before the call returns;
    - the temporary file is removed on any failure, Ctrl-C and SIGTERM; one left by a
      killed process (SIGKILL) is removed by the next write of the same file."""
    done = []   # (temporary path, target)
    try:
        with _cleanup_on_sigterm():
            for path, write in jobs:
                target = output_target(path)
                try:
                    remove_stale_temps(target)
                    mode = _mode_for(target)
                    fd, tmp = tempfile.mkstemp(prefix=f"{_temp_prefix(target)}{os.getpid()}-",
                                               suffix=".tmp", dir=target.parent)
                    done.append((tmp, target))
                    os.close(fd)
                    write(tmp)
                    os.chmod(tmp, mode)
                    _fsync(tmp)
                except OSError as e:   # named by the file asked for, not the temporary one
                    e.filename = str(path)
                    raise
            for tmp, target in done:
                os.replace(tmp, target)
            for folder in {target.parent for _, target in done}:
                _fsync_folder(folder)
    except BaseException:
        for tmp, _ in done:
            try:
                os.unlink(tmp)
            except FileNotFoundError:   # renamed already, or never made
                pass
        raise


def _mode_for(target: Path) -> int:
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        return 0o666 & ~_umask()   # mkstemp makes 0600; give the usual permissions


def _fsync(path: str) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_folder(folder: Path) -> None:
    """The rename is durable once the folder is synced (where the system lets us open one)."""
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_bytes(path, data: bytes) -> None:
    """Write bytes so that `path` is either the old file or the complete new one, never half;
    `-` writes them to stdout."""
    if str(path) == "-":
        sys.stdout.buffer.write(data)
        sys.stdout.buffer.flush()
        return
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


# ---- picture quality -------------------------------------------------------------------------

#: a speckle differs from every one of its 8 neighbours by more than this (of 255), in some
#: channel: an isolated dot that no smooth shading makes
SPECKLE_THRESHOLD = 24


def _neighbour_range(a: np.ndarray) -> np.ndarray:
    """max - min over each pixel's 3x3 neighbourhood (the most varying channel), int16 (h-2,
    w-2): how far from smooth the picture is there."""
    h, w = a.shape[:2]
    windows = [a[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx] for dy in (-1, 0, 1)
               for dx in (-1, 0, 1)]  # fmt: skip
    return (np.max(windows, axis=0) - np.min(windows, axis=0)).max(axis=-1)


def speckle_mask(image: np.ndarray, threshold: int = SPECKLE_THRESHOLD,
                 reference: np.ndarray | None = None) -> np.ndarray:
    """Where the isolated pixels are: True at each pixel (not on the border) that differs from
    all 8 of its neighbours by more than `threshold` (of 255) in its most different channel.
    With a `reference` picture of the same view (a better-sampled render), only where the
    reference is smooth there: its 3x3 neighbourhood varies by at most 2 * threshold (an
    anti-aliased high-contrast edge or a hard shadow edge changes by more than the threshold
    from pixel to pixel along its length, but it is an edge, not a speckle), and its pixel is
    not isolated itself (then the detail is the scene's, a sphere or a gap as wide as a pixel,
    which the image shows as the reference does).
    `image` is uint8 (height, width, 3) or (height, width)."""
    a = _channels(image)
    h, w = a.shape[:2]
    mask = np.zeros((h, w), bool)
    if h < 3 or w < 3:
        return mask
    isolated = _isolated(a, threshold)
    if reference is not None:
        ref = _channels(reference)
        if ref.shape[:2] != (h, w):
            raise ValueError(f"reference is {ref.shape[:2]}, the image {(h, w)}")
        isolated &= (_neighbour_range(ref) <= 2 * threshold) & ~_isolated(ref, threshold)
    mask[1:-1, 1:-1] = isolated
    return mask


def _channels(image) -> np.ndarray:
    a = np.asarray(image).astype(np.int16)
    return a if a.ndim == 3 else a[..., None]


def _isolated(a: np.ndarray, threshold: int) -> np.ndarray:
    """(h-2, w-2): the inner pixels that differ from all 8 neighbours by more than threshold
    in their most different channel."""
    h, w = a.shape[:2]
    centre = a[1:-1, 1:-1]
    isolated = np.ones((h - 2, w - 2), bool)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dy or dx:
                neighbour = a[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx]
                isolated &= np.abs(centre - neighbour).max(axis=-1) > threshold
    return isolated


def speckle_count(image: np.ndarray, threshold: int = SPECKLE_THRESHOLD,
                  reference: np.ndarray | None = None) -> int:
    """The number of isolated pixels (see speckle_mask)."""
    return int(speckle_mask(image, threshold, reference).sum())


# ---- reading -------------------------------------------------------------------------------

def read_png(path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def read_exr(path) -> dict:
    """An EXR file's channels by name, each float32 (height, width)."""
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as f:
        return {name: np.asarray(c.pixels) for name, c in f.channels().items()}
