"""The frame folder: one PNG per frame, a manifest, and a log of which frame holds what.

A frame's key is a hash of everything that decides its pixels: the shader's source (the shape
tree's structure), every uniform's value at that frame's time (camera, lights, materials,
Params, settings, u_time, the size), the view and the backend. A frame whose file exists and
whose logged key equals the key it would have now is not rendered again; a changed scene
changes the keys of exactly the frames it changes. The log (frames.jsonl) is append-only, one
line per frame written, so a run killed at any point leaves it readable (a torn last line is
ignored); the last line of a frame wins.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
from pathlib import Path

import numpy as np
from PIL import Image

from .. import codegen
from ..scene.errors import SceneError

MANIFEST = "manifest.json"
LOG = "frames.jsonl"
PATTERN = "%05d.png"   # frame file names in a frame folder
#: zlib level of frame PNGs: 1 is ~4x faster than 6 at 1080p and ~1.5x larger (a cache)
PNG_LEVEL = 1

_PRINTF = re.compile(r"%0?(\d*)d")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"   # the empty IEND chunk every PNG ends with


def sequence_pattern(output: str) -> tuple[Path, str] | None:
    """(folder, file pattern) of a PNG-sequence output like 'frames/%05d.png', else None."""
    p = Path(output)
    if "%" not in p.name:
        return None
    if len(_PRINTF.findall(p.name)) != 1 or "%" in _PRINTF.sub("", p.name, count=1) or \
            p.suffix.lower() != ".png":
        raise SceneError("a frame sequence is a PNG name with one %d, like frames/%05d.png",
                         output)
    return p.parent, p.name


def frame_key(uniforms: dict, source_hash: str, view: str, backend: str) -> str:
    """The hash of what decides a frame's pixels."""
    text = json.dumps([source_hash, view, backend, uniforms], sort_keys=True,
                      default=_plain, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _plain(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(f"cannot hash {type(x).__name__}")


def scene_hash(compiled: codegen.CompiledScene) -> str:
    """The shape tree's structure: the compute shader's source hash."""
    return codegen.source_hash(codegen.compose(compiled, "compute"))


def png_encode(pixels: np.ndarray) -> bytes:
    """Deterministic PNG bytes of a uint8 (h, w, 3) frame: the same pixels, the same bytes."""
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(pixels)).save(buf, format="PNG",
                                                       compress_level=PNG_LEVEL)
    return buf.getvalue()


def _whole_png(path: Path) -> bool:
    """A file that starts and ends as a PNG does (no decoding: this runs for every frame)."""
    try:
        with open(path, "rb") as f:
            if f.read(8) != PNG_SIGNATURE:
                return False
            f.seek(-len(PNG_END), os.SEEK_END)
            return f.read() == PNG_END
    except OSError:   # missing, or shorter than a PNG's ends
        return False


class FrameStore:
    """A frame folder. `pattern` names the frame files (printf style, one %d)."""

    def __init__(self, folder, pattern: str = PATTERN):
        self.folder = Path(folder)
        self.pattern = pattern
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise SceneError(f"cannot make the frame folder: {e.strerror or e}",
                             str(self.folder)) from None
        if not self.folder.is_dir():
            raise SceneError("is not a folder", str(self.folder))
        self.keys: dict[int, str] = {}
        log = self.folder / LOG
        if log.exists():
            for line in log.read_text(errors="replace").splitlines():
                try:
                    entry = json.loads(line)
                    self.keys[int(entry["frame"])] = str(entry["key"])
                except (ValueError, KeyError, TypeError):
                    continue   # a line torn by a kill
        self._log = None

    def path(self, n: int) -> Path:
        return self.folder / (self.pattern % n)

    def has(self, n: int, key: str) -> bool:
        """Frame n is done: its logged key is `key` and its file is a whole PNG (an emptied or
        cut-off file is rendered again)."""
        return self.keys.get(n) == key and _whole_png(self.path(n))

    def write(self, n: int, key: str, pixels: np.ndarray) -> None:
        """The frame's PNG (written to a temporary name, then renamed), then its log line."""
        self.write_png(n, key, png_encode(pixels))

    def write_png(self, n: int, key: str, data: bytes) -> None:
        """write() with the PNG already encoded (png_encode, on any thread)."""
        target = self.path(n)
        tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        tmp.write_bytes(data)
        os.replace(tmp, target)
        if self._log is None:
            self._log = open(self.folder / LOG, "a")
        self._log.write(json.dumps({"frame": n, "key": key}) + "\n")
        self._log.flush()
        self.keys[n] = key

    def read(self, n: int) -> np.ndarray:
        try:
            with Image.open(self.path(n)) as im:
                return np.asarray(im.convert("RGB"))
        except (OSError, SyntaxError, ValueError) as e:   # Pillow's errors of a damaged file
            raise SceneError(f"frame {n} cannot be read ({e}): delete it and run the same "
                             "command again to render it anew", str(self.path(n))) from None

    def write_manifest(self, info: dict) -> None:
        """What the frames are of (scene, size, fps, range): for people and for tools."""
        target = self.folder / MANIFEST
        tmp = target.with_name(f".{MANIFEST}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(info, indent=2) + "\n")
        os.replace(tmp, target)

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None
