"""The notebook widget: `sdfray view`'s page, live in a notebook cell (an anywidget).

The browser side is `sdfray/viewer/static/widget.js`. It runs the viewer's own files (index.html,
style.css, viewer.js: the same GLSL library, panel and orbit as `sdfray view`) in an iframe of
their own, so the viewer's page-wide style and its one-page state stay theirs, and bridges the
viewer's state to this model:

- ``_payload``: the scene as the viewer's server sends it (shader, controls, uniforms, camera);
  a new one is a new scene (the page rebuilds its shader only when the shader changed);
- ``_values`` and ``_camera``: the panel's values ({setting path: value}, the view mode as
  "view") and the camera, both ways: a slider moved in the page lands here, `set` here moves
  the slider (a uniform: no recompile);
- custom messages: ``render`` (the page asks the kernel for a frame: server-rendered mode),
  ``frame`` (the kernel's answer, JPEG or PNG bytes), ``capture``/``captured`` (`screenshot`),
  ``ready`` (a view of the widget started, with the renderer it chose).
"""

from __future__ import annotations

import copy
import io
import itertools
import sys
import threading
import time
from pathlib import Path

import anywidget
import numpy as np
import traitlets

from .. import codegen
from ..scene.errors import SceneError
from ..scene.scene import Scene, as_scene
from ..scene.settings import VIEWS
from ..viewer.controls import build_controls, iter_controls
from ..viewer.payload import scene_payload, static_text
from ..viewfile import apply_values, camera_dict

STATIC = Path(__file__).resolve().parent.parent / "viewer" / "static"
HOST_PLACEHOLDER = "__SDFRAY_HOST__"   # widget.js puts the page's options here
RENDERERS = ("auto", "webgl", "server")
PREVIEW_QUALITY = 85   # JPEG quality of the kernel's frames while the picture is dragged


# In a cell the iframe is as wide as the picture and the panel: keep the panel beside the
# picture however narrow that is (style.css stacks them in a narrow window).
CELL_LAYOUT = (
    "@media (max-width: 720px) { body { grid-template-columns: 1fr var(--panel-width); "
    "grid-template-rows: 1fr; } body.no-panel { grid-template-columns: 1fr; } "
    "#panel { border-left: 1px solid var(--line); border-top: 0; } }"
)


def viewer_page() -> str:
    """index.html with style.css and viewer.js inlined and a slot for the host's options
    (`<script id="sdfray-host">`): the page widget.js loads into its iframe."""
    html, css, js = (static_text(n) for n in ("index.html", "style.css", "viewer.js"))
    if "</style" in css.lower() or "</script" in js.lower():
        raise codegen.ShaderComposeError("Cannot inline the viewer: a closing tag in its files")
    link = '<link rel="stylesheet" href="/static/style.css">'
    script = '<script type="module" src="/static/viewer.js"></script>'
    if link not in html or script not in html:
        raise codegen.ShaderComposeError("Cannot inline the viewer: index.html changed shape")
    html = html.replace(link, f"<style>\n{css}</style>\n<style>{CELL_LAYOUT}</style>")
    return html.replace(
        script,
        f'<script type="application/json" id="sdfray-host">{HOST_PLACEHOLDER}</script>\n'
        f'<script type="module">\n{js}</script>',
    )


def _size(size) -> list[int]:
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise SceneError(f"must be (width, height), got {size!r}", "size") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise SceneError(f"must be from 1 to 8192 pixels each, got {w}x{h}", "size")
    return [w, h]


class Widget(anywidget.AnyWidget):
    """A live view of a Scene (or bare shape) in a notebook: every slider and toggle of
    `sdfray view`, orbit, view modes. ``Widget(scene, size=(640, 360), renderer="auto")``.

    renderer: "webgl" draws in the browser (WebGL2), "server" renders each frame on the
    kernel's machine (the headless GL renderer) and streams it as JPEG/PNG, "auto" (the
    default) picks "webgl" where the browser has WebGL2, else "server"."""

    _esm = STATIC / "widget.js"
    _page = traitlets.Unicode("").tag(sync=True)
    _payload = traitlets.Dict().tag(sync=True)
    _values = traitlets.Dict().tag(sync=True)
    _camera = traitlets.Dict().tag(sync=True)
    size = traitlets.List([640, 360]).tag(sync=True)
    renderer = traitlets.Unicode("auto").tag(sync=True)
    panel = traitlets.Bool(True).tag(sync=True)
    #: the renderer the last view started with ("webgl" or "server"; "" before one started)
    active_renderer = traitlets.Unicode("").tag(sync=True)
    # a screenshot's request id: a state update, so the page applies the changes sent before it
    # first (a custom message can overtake them)
    _capture = traitlets.Unicode("").tag(sync=True)

    def __init__(self, scene, *, size=(640, 360), renderer: str = "auto", panel: bool = True,
                 name: str = "scene"):
        if renderer not in RENDERERS:
            raise SceneError(f"unknown renderer {renderer!r} (choose from "
                             f"{', '.join(RENDERERS)})", "renderer")
        super().__init__(size=_size(size), renderer=renderer, panel=bool(panel),
                         _page=viewer_page())
        self._name = name
        self._version = 0
        self._callbacks = []
        self._replies: dict[str, tuple[dict, list]] = {}
        self._waiting: dict[str, threading.Event] = {}
        self._ids = itertools.count(1)
        self._views = 0
        self._shown_in = None   # the execution count of the cell whose `show` displayed it
        self.on_msg(self._on_custom)
        self.scene = scene

    # ---- the scene --------------------------------------------------------------------------
    @property
    def scene(self) -> Scene:
        """A copy of the scene as the widget shows it now (the panel's values applied)."""
        return copy.deepcopy(self._scene)

    @scene.setter
    def scene(self, scene) -> None:
        """Show another scene in the same widget: a changed shape tree recompiles the page's
        shader; a scene that differs only in values keeps it (uniforms)."""
        scene = copy.deepcopy(as_scene(scene))
        compiled = codegen.compile_sdf(scene.sdf)
        self._version += 1
        payload = scene_payload(scene, self._name, self._version, compiled)
        values = self._panel_values(payload["controls"])
        self._scene, self._compiled = scene, compiled
        with self.hold_sync():
            self._payload = payload
            self._values = values
            self._camera = payload["camera"]

    def set(self, path: str, value) -> None:
        """Set one value by its setting path, as ``Scene.set`` and ``--set`` do
        (``lights[0].position``, ``shading.shadow_k``, ``materials[1].color``,
        ``camera.position``, ``params.radius``) or the view mode (``"view"``). The picture
        changes through uniforms, no recompile. A refused value raises SceneError."""
        if path == "view":
            if value not in VIEWS:
                raise SceneError(f"unknown view {value!r} (choose from {', '.join(VIEWS)})",
                                 "view")
            self._values = {**self._values, "view": value}
            return
        self._scene.set(path, tuple(value) if isinstance(value, list) else value)
        if path.startswith("camera."):
            self._camera = camera_dict(self._scene.camera)
            return
        self._values = self._panel_values(build_controls(self._scene, self._compiled))

    def _panel_values(self, controls: dict) -> dict:
        """{path: value} of every control of the panel, as the page's state holds them: the
        scene's values, and the page's own controls (view mode, preset) as they are now (the
        same keys as the page's, so the page sends only real changes)."""
        values = {c["path"]: copy.deepcopy(c["value"]) for c in iter_controls(controls)}
        for c in iter_controls(controls):
            if c.get("scene") is False and c["path"] in self._values:
                values[c["path"]] = self._values[c["path"]]
        return values

    @property
    def settings(self) -> dict:
        """What the panel shows now: {setting path: value, ..., "view": mode,
        "camera": {position, target, up, fov}} (slider moves in the page included)."""
        return {**copy.deepcopy(self._values), "camera": copy.deepcopy(self._camera)}

    def on_change(self, callback) -> None:
        """Call ``callback(settings)`` after each change of the values or the camera, from the
        page (a slider, a drag) or from Python."""
        if not callable(callback):
            raise SceneError(f"expected a function of the settings, got {callback!r}",
                             "on_change")
        self._callbacks.append(callback)

    def _kept(self) -> set[str]:
        """The panel's paths that the scene does not take from the page: the page's own
        controls (the view mode, a preset's choice) and the animated paths (the page plays
        them; the scene keeps the animation)."""
        own = {c["path"] for c in iter_controls(self._payload.get("controls") or {"sections": []})
               if c.get("scene") is False}
        return own | {"view"} | {tr["path"] for tr in
                                 (self._payload.get("animation") or {}).get("tracks", [])}

    @traitlets.observe("_values", "_camera")
    def _state_changed(self, change) -> None:
        if change["name"] == "_values":
            old, new = change["old"], change["new"]
            kept = self._kept()
            diff = {p: v for p, v in new.items() if p not in kept and p in old and old.get(p) != v}
            try:
                apply_values(self._scene, diff)
            except SceneError as e:   # the page clamps its values; say so if one slips by
                print(f"sdfray widget: {e}", file=sys.stderr)
        elif change["new"].get("position"):
            try:
                self._scene.set("camera.position", tuple(change["new"]["position"]))
                self._scene.set("camera.target", tuple(change["new"]["target"]))
                self._scene.set("camera.fov", change["new"]["fov"])
            except SceneError as e:
                print(f"sdfray widget: {e}", file=sys.stderr)
        for cb in list(self._callbacks):
            cb(self.settings)

    # ---- messages from the page -----------------------------------------------------------
    def _on_custom(self, _widget, content, buffers) -> None:
        kind = content.get("type")
        if kind == "ready":
            self._views += 1
            self.active_renderer = content.get("renderer", "")
        elif kind == "render":
            try:
                self._render_frame(content)
            except Exception as e:   # the page must hear of it, or it waits for the frame
                self.send({"type": "frame_error", "view": content.get("view"),
                           "message": f"the kernel could not render: {e}"})
                raise
        elif kind == "time":   # the values of the scene's Python functions of t, at t
            self.send({**_animated_at(self._scene, content.get("t")),
                       "view": content.get("view")})
        elif kind == "captured":   # the first view's answer (each view of the widget answers)
            done = self._waiting.get(content.get("id"))
            if done is not None and not done.is_set():
                self._replies[content["id"]] = (content, buffers)
                done.set()

    def _render_frame(self, req: dict, raise_errors: bool = False) -> np.ndarray | None:
        """Server-rendered mode: one frame of the page's state, sent to the page as JPEG (a
        preview while the picture is dragged, at half size) or PNG (the sharp frame); the
        picture is returned too."""
        from PIL import Image

        t0 = time.perf_counter()
        scene = copy.deepcopy(self._scene)
        values = req.get("values", {})
        view = values.get("view", "beauty")
        current, kept = self._values, self._kept()
        try:
            apply_values(scene, {p: v for p, v in values.items()
                                 if p not in kept and current.get(p) != v})
            cam = req.get("camera") or {}
            for key in ("position", "target", "up"):
                if key in cam:
                    scene.set(f"camera.{key}", tuple(cam[key]))
            if "fov" in cam:
                scene.set("camera.fov", cam["fov"])
        except SceneError as e:
            if raise_errors:
                raise
            self.send({"type": "frame_error", "view": req.get("view"), "message": str(e)})
            return None
        w, h = self.size
        final = bool(req.get("final", True))
        if not final:
            w, h = max(1, w // 2), max(1, h // 2)
        img = scene.render(w, h, view=view)
        buf = io.BytesIO()
        fmt = "png" if final else "jpeg"
        if final:
            Image.fromarray(img).save(buf, "PNG", compress_level=1)
        else:
            Image.fromarray(img).save(buf, "JPEG", quality=PREVIEW_QUALITY)
        ms = (time.perf_counter() - t0) * 1000.0
        self.send({"type": "frame", "view": req.get("view"), "id": req.get("id"), "format": fmt,
                   "width": w, "height": h, "final": final, "ms": ms}, [buf.getvalue()])
        return img

    # ---- the browser's frame ----------------------------------------------------------------
    def screenshot(self, timeout: float = 60.0) -> np.ndarray:
        """The frame the browser shows now, as uint8 (height, width, 3), row 0 at the top:
        the page draws its current state at full size and sends the pixels back (in
        server-rendered mode: the kernel's sharp frame of the page's state). Needs the widget
        shown in a notebook frontend; the cell waits for the page's answer."""
        rid = f"sdfray-capture-{next(self._ids)}-{id(self)}"
        content, buffers = self._ask(lambda: setattr(self, "_capture", rid), rid, timeout,
                                     "a screenshot")
        if content.get("error"):
            raise RuntimeError(f"sdfray widget: the page could not capture: {content['error']}")
        if "state" in content:   # server-rendered and the sharp frame is not there yet
            return self._render_frame({**content["state"], "view": content.get("view"),
                                       "final": True}, raise_errors=True)
        data = bytes(buffers[0])
        if content["format"] == "rgb":
            return np.frombuffer(data, np.uint8).reshape(content["height"], content["width"], 3)
        from PIL import Image

        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))

    def _ask(self, send, rid: str, timeout: float, what: str):
        """Ask the page (`send`) and wait for its answer (content ``id`` = rid).

        A cell that waits blocks the kernel's main shell, where the answer would be handled.
        ipykernel 7 routes a comm reply by its request id to a subshell (a thread of its own):
        the answer is handled there while this cell waits. Older kernels: jupyter_ui_poll
        handles the frontend's messages while waiting."""
        from IPython import get_ipython

        shell = get_ipython()
        kernel = getattr(shell, "kernel", None)
        if kernel is None or self.comm is None:
            raise RuntimeError(f"sdfray widget: {what} needs the widget shown in a notebook "
                               "(no Jupyter kernel here)")
        done = threading.Event()
        self._waiting[rid] = done
        subshell = _reply_subshell(kernel) if hasattr(self.comm, "_reply_subshell_ids") else None
        try:
            if subshell is not None:
                with self.comm._reply_subshell_lock:
                    self.comm._reply_subshell_ids[rid] = subshell
                send()
                done.wait(timeout)
            else:   # pragma: no cover - ipykernel < 7 (the tests run ipykernel 7)
                from jupyter_ui_poll import ui_events

                send()
                deadline = time.monotonic() + timeout
                with ui_events() as poll:
                    while not done.is_set() and time.monotonic() < deadline:
                        poll(10)
                        time.sleep(0.01)
        finally:
            self._waiting.pop(rid, None)
        if rid not in self._replies:
            shown = "" if self._views else (
                " (no view of it has started: display it in a notebook open in a browser; a "
                "kernel run without one, as nbclient runs it, has no page to draw it)")
            raise TimeoutError(f"sdfray widget: no answer from the page for {what} within "
                               f"{timeout:g} s{shown}")
        return self._replies.pop(rid)

    def _ipython_display_(self) -> None:
        """Display the widget, except once right after `show` displayed it in this cell (a
        cell ending in ``scene.show()`` would otherwise show it twice)."""
        from IPython import get_ipython
        from IPython.display import display

        count = getattr(get_ipython(), "execution_count", None)
        if self._shown_in is not None and self._shown_in == count:
            self._shown_in = None
            return
        data, meta = _bundle(self)
        display(data, metadata=meta, raw=True)

    def __repr__(self) -> str:
        w, h = self.size
        return f"<sdfray.Widget {self._name} {w}x{h} renderer={self.renderer}>"


def _animated_at(scene: Scene, t) -> dict:
    """The answer to the page's {"type": "time"}: as `sdfray view`'s server gives it."""
    from ..scene.animation import values_at

    try:
        t = float(t)
        return {"type": "animated", "t": t, "values": values_at(scene, t)}
    except (TypeError, ValueError, SceneError) as e:
        return {"type": "animated", "t": t, "values": {}, "error": f"time: {e}"}


_SUBSHELLS: dict[int, str | None] = {}   # kernel -> the subshell that takes page answers


def _reply_subshell(kernel) -> str | None:
    """A kernel subshell (ipykernel 7: a thread with its own loop) for answers from the page,
    created once per kernel on the shell channel's thread (where ipykernel creates them)."""
    key = id(kernel)
    if key not in _SUBSHELLS:
        thread = getattr(kernel, "shell_channel_thread", None)
        manager = getattr(thread, "manager", None)
        if manager is None or not hasattr(manager, "_create_subshell"):
            _SUBSHELLS[key] = None
        else:
            made, box = threading.Event(), []

            def create():
                try:
                    box.append(manager._create_subshell())
                finally:
                    made.set()

            manager._shell_channel_io_loop.add_callback(create)
            made.wait(10)
            _SUBSHELLS[key] = box[0] if box else None
    return _SUBSHELLS[key]


def live_display(on: bool = True, shell=None, **options) -> None:
    """Make a Scene or bare shape that ends a cell show the live widget (``Widget(thing,
    **options)``) instead of its PNG; ``live_display(False)`` brings the PNG back. The PNG
    stays the default: it needs no kernel to look at later (a saved notebook, nbconvert)."""
    from ..scene.sdf import SDF

    if shell is None:
        from IPython import get_ipython

        shell = get_ipython()
    if shell is None:
        raise RuntimeError("sdfray: live_display needs IPython (a notebook or the IPython shell)")
    formatter = shell.display_formatter.ipython_display_formatter
    for cls in (Scene, SDF):
        if on:
            formatter.for_type(cls, lambda thing: shell.display_pub.publish(
                *_bundle(Widget(thing, **options))) or True)
        else:
            formatter.pop(cls, None)


def _bundle(w: Widget) -> tuple[dict, dict]:
    bundle = w._repr_mimebundle_()
    return bundle if isinstance(bundle, tuple) else (bundle, {})


def show(scene, **kwargs) -> Widget:
    """A Widget of the scene (or bare shape), displayed now when a notebook runs this;
    returns it, so ``w = scene.show()`` keeps a handle (``w.set``, ``w.settings``)."""
    w = Widget(scene, **kwargs)
    try:
        from IPython import get_ipython
    except ImportError:   # pragma: no cover - IPython comes with ipywidgets
        return w
    shell = get_ipython()
    if shell is not None and hasattr(shell, "kernel"):
        from IPython.display import display

        display(w)
        w._shown_in = shell.execution_count
    return w


__all__ = ["Widget", "live_display", "show", "viewer_page"]
