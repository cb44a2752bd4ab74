"""Load a scene from a .py file (module-level `scene`) or a .json file, with errors that say
where: ``scene.py:12: NameError: name 'sphre' is not defined``."""

from __future__ import annotations

import runpy
import site
import sys
import sysconfig
import traceback
from pathlib import Path

from .scene.errors import SceneError
from .scene.scene import Scene, as_scene
from .scene.sdf import SDF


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


def _forget_shadowing_modules(folder: Path) -> None:
    """A scene imports its neighbours by name: a module of the same name imported earlier from
    elsewhere (another scene's helpers.py, in the same process) would stand in for them."""
    for f in folder.glob("*.py"):
        mod = sys.modules.get(f.stem)
        mod_file = getattr(mod, "__file__", None)
        if mod is not None and (mod_file is None or Path(mod_file).resolve() != f.resolve()):
            del sys.modules[f.stem]


def _load_python(p: Path) -> Scene:
    folder = str(p.resolve().parent)
    _forget_shadowing_modules(Path(folder))
    sys.path.insert(0, folder)  # let a scene import its neighbours
    try:
        namespace = runpy.run_path(str(p), run_name="__sdfray_scene__")
    except SceneError as e:
        raise SceneError(str(e), _user_frame(e, p)) from None
    except SyntaxError as e:   # in the scene file, or in a module it imports
        where = f"{p if e.filename is None else _shown(e.filename, p)}:{e.lineno}"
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
    if not isinstance(scene, (Scene, SDF)):
        raise SceneError(f"`scene` is a {type(scene).__name__}, expected sdfray.Scene", str(p))
    return as_scene(scene)   # a bare shape gets the default camera and light


def _user_frame(exc: BaseException, p: Path) -> str:
    """file:line of the innermost frame in the user's code: the scene file or a module of
    theirs that it imports (not sdfray, the standard library or an installed package)."""
    where = str(p)
    for frame in traceback.extract_tb(exc.__traceback__):
        if _is_user_file(frame.filename):
            where = f"{_shown(frame.filename, p)}:{frame.lineno}"
    return where


def _not_user_folders() -> list[Path]:
    paths = sysconfig.get_paths()
    folders = [paths[k] for k in ("stdlib", "platstdlib", "purelib", "platlib") if k in paths]
    folders += site.getsitepackages() + [site.getusersitepackages()]
    return [Path(__file__).resolve().parent] + [Path(f).resolve() for f in folders]


def _is_user_file(filename: str) -> bool:
    if filename.startswith("<"):   # <frozen importlib._bootstrap>, <string>
        return False
    path = Path(filename).resolve()
    return not any(path.is_relative_to(folder) for folder in _not_user_folders())


def _shown(filename: str, p: Path) -> str:
    """A file as the message names it: the scene file as given, another file relative to the
    working folder when it is inside it."""
    path = Path(filename).resolve()
    if path == p.resolve():
        return str(p)
    try:
        return str(path.relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)
