"""What the viewer page is made of: its static files and the scene payload (shader, controls,
uniforms, camera). The server sends them; `sdfray export --html` inlines them. Nothing here
needs starlette or uvicorn."""

from __future__ import annotations

from importlib import resources

from .. import codegen
from ..scene.animation import viewer_tracks
from ..scene.scene import Scene
from ..scene.settings import VIEWS
from ..viewfile import camera_dict
from .controls import build_controls


def static_text(name: str) -> str:
    """One of the page's files in sdfray/viewer/static."""
    return resources.files("sdfray.viewer").joinpath("static", name).read_text()


def scene_payload(
    scene: Scene, name: str, version: int = 1, compiled: codegen.CompiledScene | None = None
) -> dict:
    """Everything the page needs to draw the scene: the composed WebGL2 shader, the controls
    panel, the uniforms for the scene's values, the camera."""
    compiled = compiled or codegen.compile_sdf(scene.sdf)
    codegen.require_no_instances(compiled, "the viewer")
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
    }
