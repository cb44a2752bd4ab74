"""``<scene>.view.json``: the viewer's Save, read back by ``sdfray render --params``.

    {"schema": "sdfray.view", "version": 1, "scene": "still_life.py", "view": "beauty",
     "camera": {"position": [...], "target": [...], "up": [...], "fov": 45.0},
     "values": {"lights[0].position": [3, 5, -2], "materials[1].shininess": 32, ...}}

The values are setting paths (sdfray/scene/paths.py) applied with `Scene.set`. This module needs
no viewer: the CLI reads view files without importing starlette.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from .scene.camera import Camera
from .scene.errors import SceneError
from .scene.scene import Scene
from .scene.serialize import check_fields, check_numbers, parse_json

VIEW_SCHEMA = "sdfray.view"
VIEW_VERSION = 1


def apply_values(scene: Scene, values: dict, where: str | None = None) -> None:
    """Apply a {Scene.set path: value} mapping in place (``materials[i].field`` included).
    Errors name the file (`where`) and the path."""
    if not isinstance(values, dict):
        raise SceneError("values must be an object of path: value", where)
    try:
        for path, value in values.items():
            if not isinstance(path, str):
                raise SceneError("paths must be strings", where)
            scene.set(path, tuple(value) if isinstance(value, list) else value)
    except SceneError as e:
        if where:
            raise SceneError(str(e), where) from None
        raise


def view_file_for(scene_path: str | Path | None) -> Path:
    """Where Save writes: beside the scene (``still_life.py`` -> ``still_life.view.json``)."""
    if scene_path is None:
        return Path("default_scene.view.json")
    p = Path(scene_path)
    return p.with_name(p.stem + ".view.json")


def view_document(
    values: dict, camera: dict, view: str = "beauty", scene_name: str | None = None
) -> dict:
    doc = {"schema": VIEW_SCHEMA, "version": VIEW_VERSION}
    if scene_name:
        doc["scene"] = scene_name
    doc.update({"view": view, "camera": camera, "values": values})
    return doc


def view_json(doc: dict) -> str:
    return json.dumps(doc, indent=2) + "\n"


def camera_dict(camera: Camera) -> dict:
    return {
        k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(camera).items()
    }


def apply_view_document(scene: Scene, doc, where: str | None = None) -> None:
    """Apply a parsed view document (camera + values) to the scene in place."""
    if not isinstance(doc, dict) or doc.get("schema") != VIEW_SCHEMA:
        raise SceneError(f'not an sdfray view file (expected "schema": "{VIEW_SCHEMA}")', where)
    if type(doc.get("version")) is not int or doc["version"] != VIEW_VERSION:   # not true
        raise SceneError(
            f"view file version {doc.get('version')!r} is not supported "
            f"(this sdfray reads version {VIEW_VERSION})",
            where,
        )
    cam = doc.get("camera")
    if cam is not None:
        scene.camera = _camera_from(scene.camera, cam, where)
    apply_values(scene, doc.get("values", {}), where)


def _camera_from(camera: Camera, cam, where: str | None) -> Camera:
    """`camera` with the fields a view document gives, validated."""
    check_fields(Camera, cam, f"{where}: camera" if where else "camera")
    fields = dataclasses.asdict(camera)
    fields.update({k: tuple(v) if isinstance(v, list) else v for k, v in cam.items()})
    try:
        new = Camera(**fields)
        new.validate()
    except SceneError as e:
        raise SceneError(str(e), where) from None
    except TypeError as e:
        raise SceneError(f"camera: {e}", where) from None
    return new


def load_view_file(path) -> dict:
    p = Path(path)
    if p.exists() and not p.is_file():   # a folder; a FIFO would block the read for ever
        raise SceneError("is not a regular file; give a .view.json file", str(path))
    try:
        text = p.read_text()
    except FileNotFoundError:
        raise SceneError("no such file", str(path)) from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(f"cannot read: {e}", str(path)) from None
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneError(f"invalid JSON: {e.msg}", f"{path}:{e.lineno}") from None
    except (RecursionError, ValueError):   # nested too deep; an integer of 5,000 digits
        try:
            parse_json(text)
        except SceneError as e:
            raise SceneError(str(e), str(path)) from None
    try:
        check_numbers(doc)   # 1e39 or a 400-digit integer: beyond a float32 uniform
    except SceneError as e:
        raise SceneError(str(e), str(path)) from None
    return doc


def apply_view_file(scene: Scene, path) -> None:
    """``sdfray render --params FILE``: the browser's saved camera and values."""
    apply_view_document(scene, load_view_file(path), str(path))
