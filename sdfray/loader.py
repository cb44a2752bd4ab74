"""Load a scene from a .py file (module-level `scene`) or a .json file, with errors that say
where: ``scene.py:12: NameError: name 'sphre' is not defined``."""

from __future__ import annotations

import runpy
import sys
import traceback
from pathlib import Path

from .scene.errors import SceneError
from .scene.scene import Scene


def load_scene(path: str | None) -> Scene:
    """The scene in `path`; None gives the built-in default scene."""
    if path is None:
        from .default_scene import default_scene

        return default_scene()
    p = Path(path)
    if not p.exists():
        raise SceneError("no such file", str(path))
    if p.is_dir():
        raise SceneError("is a folder, expected a .py or .json scene file", str(path))
    if p.suffix == ".json":
        try:
            text = p.read_text()
        except (OSError, UnicodeDecodeError) as e:
            raise SceneError(f"cannot read: {e}", str(path)) from None
        try:
            return Scene.from_json(text)
        except SceneError as e:
            raise SceneError(str(e), str(path)) from None
    if p.suffix != ".py":
        raise SceneError("expected a .py or .json scene file", str(path))
    return _load_python(p)


def _load_python(p: Path) -> Scene:
    folder = str(p.resolve().parent)
    sys.path.insert(0, folder)  # let a scene import its neighbours
    try:
        namespace = runpy.run_path(str(p), run_name="__sdfray_scene__")
    except SceneError as e:
        raise SceneError(str(e), _user_frame(e, p)) from None
    except SyntaxError as e:   # in the scene file, or in a module it imports
        same = e.filename is None or Path(e.filename).resolve() == p.resolve()
        where = f"{p if same else e.filename}:{e.lineno}"
        raise SceneError(f"{type(e).__name__}: {e.msg}", where) from None
    except SystemExit:
        raise SceneError("the scene file called exit()", str(p)) from None
    except Exception as e:
        raise SceneError(f"{type(e).__name__}: {e}", _user_frame(e, p)) from None
    finally:
        if sys.path and sys.path[0] == folder:
            sys.path.pop(0)
    scene = namespace.get("scene")
    if scene is None:
        raise SceneError("defines no module-level `scene` (scene = sdfray.Scene(...))", str(p))
    if not isinstance(scene, Scene):
        from .scene.sdf import SDF

        if isinstance(scene, SDF):  # a bare shape gets the default camera and light
            return Scene(scene)
        raise SceneError(f"`scene` is a {type(scene).__name__}, expected sdfray.Scene", str(p))
    return scene


def _user_frame(exc: BaseException, p: Path) -> str:
    """file:line of the deepest frame in the user's scene file."""
    where = str(p)
    target = str(p.resolve())
    for frame in traceback.extract_tb(exc.__traceback__):
        if str(Path(frame.filename).resolve()) == target:
            where = f"{p}:{frame.lineno}"
    return where
