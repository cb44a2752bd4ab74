"""What the viewer page is made of: its static files and the scene payload (shader, controls,
uniforms, camera). The server sends them; `sdfray export --html` inlines them. Nothing here
needs starlette or uvicorn."""

from __future__ import annotations

import base64
import gzip
import hashlib
import struct
from importlib import resources

import numpy as np

from .. import codegen
from ..scene.animation import viewer_tracks
from ..scene.scene import Scene
from ..scene.settings import VIEWS
from ..viewfile import camera_dict
from .controls import build_controls


def static_text(name: str) -> str:
    """One of the page's files in sdfray/viewer/static."""
    return resources.files("sdfray.viewer").joinpath("static", name).read_text()


# Instance data (sdfray/grid.py Grid.textures) in the page: per instance set j, textures
# k = 0, 1, 2 (data, cells, list). The payload lists them; the bytes come inline, gzipped, as
# base64 (the HTML export, the notebook widget) or as one binary websocket frame each (the
# server).
TEXTURE_NAMES = ("Data", "Cells", "List")
TEXTURE_FORMATS = ("rgba32f", "rgba32i", "r32i")   # the frame header's format code is the index
FRAME_MAGIC = b"SDFI"
# magic, then little-endian uint32: scene version, set, texture, width, height, format code,
# byte length; 32 bytes, so the texels that follow start 4-byte aligned for a typed array
FRAME_HEADER = struct.Struct("<4s7I")


def instance_textures(compiled: codegen.CompiledScene) -> list[tuple[dict, np.ndarray]]:
    """(description, image) for every instance texture: description {set, texture, unit,
    format, width, height, bytes, digest}, image a C-order array rows x width x channels."""
    uniforms = codegen.instance_uniforms(compiled.program)
    out = []
    for s in compiled.program.instances:
        for k, img in enumerate(s.grid.textures()):
            img = np.ascontiguousarray(img)
            want = np.float32 if k == 0 else np.int32
            if img.dtype != want or img.shape[2] != (1 if k == 2 else 4):
                raise codegen.ShaderComposeError(
                    f"instance set {s.index}: texture {k} is {img.dtype} x {img.shape[2]}, "
                    f"not the {TEXTURE_FORMATS[k]} the page uploads")
            raw = img.astype(img.dtype.newbyteorder("<"), copy=False).tobytes()
            out.append(({
                "set": s.index, "texture": k, "unit": int(uniforms[f"u_inst{s.index}"
                                                                   f"{TEXTURE_NAMES[k]}"]),
                "format": TEXTURE_FORMATS[k], "width": int(img.shape[1]),
                "height": int(img.shape[0]), "bytes": len(raw),
                "digest": hashlib.sha256(raw).hexdigest()[:16],
            }, raw))
    return out


def instance_frame(version: int, desc: dict, raw: bytes) -> bytes:
    """One binary websocket frame: the header, then the texture's texels."""
    return FRAME_HEADER.pack(FRAME_MAGIC, version, desc["set"], desc["texture"], desc["width"],
                             desc["height"], TEXTURE_FORMATS.index(desc["format"]),
                             len(raw)) + raw


def scene_payload(
    scene: Scene, name: str, version: int = 1, compiled: codegen.CompiledScene | None = None
) -> dict:
    """Everything the page needs to draw the scene: the composed WebGL2 shader, the controls
    panel, the uniforms for the scene's values, the camera, and the instance textures with
    their bytes gzipped as base64 (the HTML export, the notebook widget)."""
    compiled = compiled or codegen.compile_sdf(scene.sdf)
    textures = instance_textures(compiled)
    for desc, raw in textures:
        # gzip first: the grid's textures are mostly zeros (a particle field's 13.9 MB of
        # texels take 3.4 MB); level 1 is within 10% of level 6 at a quarter of the time, and
        # mtime=0 keeps an export's bytes the same from run to run
        desc["encoding"] = "gzip"
        desc["base64"] = base64.b64encode(gzip.compress(raw, 1, mtime=0)).decode("ascii")
    return _payload(scene, name, version, compiled, [d for d, _ in textures])


def payload_and_frames(
    scene: Scene, name: str, version: int, compiled: codegen.CompiledScene
) -> tuple[dict, list[bytes]]:
    """The server's form: the payload lists the instance textures without their bytes, and
    each comes as one binary websocket frame (instance_frame) after it."""
    textures = instance_textures(compiled)
    payload = _payload(scene, name, version, compiled, [d for d, _ in textures])
    return payload, [instance_frame(version, d, raw) for d, raw in textures]


def _payload(scene, name, version, compiled, textures) -> dict:
    shader = codegen.compose(compiled, "webgl")
    return {
        "type": "scene",
        "version": version,
        "name": name,
        "shader": shader,
        "hash": codegen.source_hash(shader),
        "controls": build_controls(scene, compiled),
        "uniforms": codegen.scene_uniforms(scene, compiled, 1, 1),
        "camera": camera_dict(scene.camera),
        "views": list(VIEWS),
        "animation": viewer_tracks(scene),   # played by the page's time controls
        "instances": textures,
    }
