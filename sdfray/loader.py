"""Load a scene from a .py file (module-level `scene`) or a .json file, with errors that say
where: ``scene.py:12: NameError: name 'sphre' is not defined``.

A scene file is the user's own Python and may hang (an endless loop, a wait for input): it runs
on a loader thread and the caller waits at most `timeout` seconds for it. The thread cannot be
stopped; it is a daemon, left behind, and a later load starts a new one. (A child process could
be killed, but would have to hand back the scene by pickling, which closures and the modules a
scene imports, tracked by the viewer for live reload, do not survive; and it would add an
interpreter start to every load.)"""

from __future__ import annotations

import functools
import os
import runpy
import site
import stat
import sys
import sysconfig
import threading
import traceback
from pathlib import Path

from .scene.errors import SceneError, exception_text
from .scene.scene import Scene, as_scene
from .scene.sdf import SDF

#: seconds a scene file may take to load (`--load-timeout`)
LOAD_TIMEOUT = 30.0


def load_scene(path: str | None, timeout: float | None = LOAD_TIMEOUT) -> Scene:
    """The scene in `path`; None gives the built-in default scene. A load that takes longer
    than `timeout` seconds raises SceneError (None: wait for ever)."""
    if path is None:
        from .default_scene import default_scene

        return default_scene()
    if timeout is None:
        return _load_file(path)
    return _with_timeout(lambda: _load_file(path), timeout, str(path))


def _with_timeout(load, timeout: float, where: str):
    """load() on a daemon thread; its result or exception, or SceneError after `timeout` s."""
    result: dict = {}

    def run():
        try:
            result["scene"] = load()
        except BaseException as e:   # handed to the waiting caller, raised there
            result["error"] = e

    thread = threading.Thread(target=run, name="sdfray-load-scene", daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        raise SceneError(f"still loading after {timeout:g} s (an endless loop, or waiting for "
                         f"input?); fix the file, or allow longer with --load-timeout", where)
    if "error" in result:
        raise result["error"]
    return result["scene"]


def _load_file(path: str) -> Scene:
    p = Path(path)
    try:
        mode = p.stat().st_mode
    except FileNotFoundError:
        raise SceneError("no such file", str(path)) from None
    except OSError as e:   # a name too long, a loop of symlinks, no permission
        raise SceneError(f"cannot open: {e.strerror or e}", _short(path)) from None
    if stat.S_ISDIR(mode):
        raise SceneError("is a folder, expected a .py or .json scene file", str(path))
    if not stat.S_ISREG(mode):   # a FIFO would block the read for ever
        raise SceneError("is not a regular file (a FIFO, device or socket); give a .py or "
                         ".json scene file", str(path))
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
        with _no_os_exit():
            namespace = runpy.run_path(str(p), run_name="__sdfray_scene__")
    except SceneError as e:
        raise SceneError(str(e), _user_frame(e, p)) from None
    except SyntaxError as e:   # in the scene file, or in a module it imports
        where = f"{p if e.filename is None else _shown(e.filename, p)}"
        where += f":{e.lineno}" if e.lineno else ""   # a NUL byte has no line
        raise SceneError(f"{type(e).__name__}: {e.msg}", where) from None
    except (SystemExit, _ExitCalled) as e:
        called = "os._exit()" if isinstance(e, _ExitCalled) else "exit()"
        raise SceneError(f"the scene file called {called}", _user_frame(e, p)) from None
    except KeyboardInterrupt:
        raise
    except BaseException as e:   # GeneratorExit and other BaseExceptions too: a scene mistake
        raise SceneError(exception_text(e), _user_frame(e, p)) from None
    finally:
        if sys.path and sys.path[0] == folder:
            sys.path.pop(0)
    scene = namespace.get("scene")
    if scene is None:
        raise SceneError("defines no module-level `scene` (scene = sdfray.Scene(...))", str(p))
    if not isinstance(scene, (Scene, SDF)):
        raise SceneError(f"`scene` is {_a(type(scene).__name__)} ({_short(repr(scene), 40)}), "
                         "expected an sdfray.Scene or a shape", str(p))
    try:   # a bare shape gets the default camera and light, and is checked as a whole
        scene = as_scene(scene)   # (two different Params of one name)
        scene.sdf.params()
    except SceneError as e:
        raise SceneError(str(e), str(p)) from None
    return scene


class _ExitCalled(Exception):
    """os._exit() called by a scene while it loads: it would end the process without a word."""


_loading: set[int] = set()   # threads running a scene file now
_exit_guard = threading.Lock()
_real_exit = os._exit


class _no_os_exit:
    """os._exit raises _ExitCalled in a thread loading a scene (the scene is the user's code: a
    stray os._exit(0) would make `sdfray render` exit 0 without writing anything). Other
    threads' os._exit is the real one, also while a hung scene's thread is left behind."""

    def __enter__(self):
        with _exit_guard:
            os._exit = _exit_unless_loading
            _loading.add(threading.get_ident())

    def __exit__(self, *exc):
        with _exit_guard:
            _loading.discard(threading.get_ident())
            if not _loading:
                os._exit = _real_exit


def _exit_unless_loading(status=0):
    if threading.get_ident() in _loading:
        raise _ExitCalled(status)
    _real_exit(status)


def _a(noun: str) -> str:
    return f"{'an' if noun[:1].lower() in 'aeiou' else 'a'} {noun}"


def _short(path: str, limit: int = 120) -> str:
    """A file name as a message shows it: long ones cut in the middle."""
    return path if len(path) <= limit else f"{path[:limit // 2]}...{path[-limit // 2:]}"


def _user_frame(exc: BaseException, p: Path) -> str:
    """file:line of the innermost frame in the user's code: the scene file or a module of
    theirs that it imports (not sdfray, the standard library or an installed package)."""
    where = str(p)
    for frame in traceback.extract_tb(exc.__traceback__):
        if _is_user_file(frame.filename):
            where = f"{_shown(frame.filename, p)}:{frame.lineno}"
    return where


@functools.cache
def _not_user_folders() -> list[Path]:
    paths = sysconfig.get_paths()
    folders = [paths[k] for k in ("stdlib", "platstdlib", "purelib", "platlib") if k in paths]
    folders += site.getsitepackages() + [site.getusersitepackages()]
    return [Path(__file__).resolve().parent] + [Path(f).resolve() for f in folders]


@functools.lru_cache(maxsize=1024)   # a RecursionError's traceback has 1,000 frames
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
