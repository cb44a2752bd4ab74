"""`sdfray view`: a small starlette app served by uvicorn.

- GET /             the page (static/index.html)
- GET /static/NAME  the page's own files, from a fixed list (anything else, traversal included: 404)
- GET /api/scene    the current scene payload (shader, controls, uniforms) as JSON
- WS  /ws           pushes {"type": "scene"} on connect and on every reload, followed by one
                    binary frame per instance texture the payload lists (payload.py
                    instance_frame: a 32-byte header, then the texels), {"type": "error"}
                    when the scene file is broken; takes {"type": "save"}, {"type": "ping"}
                    and {"type": "time", "t": seconds} (answered with {"type": "animated",
                    "values": {path: value}}: the scene's Python functions of t at t).

watchfiles watches the scene file and the local modules it imported; a change reloads the scene
in a worker thread (the loader's SceneError carries file:line), and the new payload goes to every
page. The server binds 127.0.0.1 unless told otherwise, checks the Host header (DNS rebinding) and
the websocket Origin, and validates every message. Each reload, scene error (file:line message)
and page connecting or leaving is one line of the `sdfray.viewer` logger; `sdfray view` prints
them on stderr.
"""

from __future__ import annotations

import asyncio
import contextlib
import copy
import dataclasses
import ipaddress
import json
import logging
import math
import socket
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from urllib.parse import urlsplit

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.responses import JSONResponse, PlainTextResponse, Response
from starlette.routing import Route, WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from .. import codegen, viewfile
from ..render.image import atomic_write_bytes
from ..scene.errors import SceneError, exception_text
from ..scene.scene import Scene
from ..scene.settings import VIEWS
from .payload import payload_and_frames, static_text

log = logging.getLogger("sdfray.viewer")

STATIC_FILES = {
    "index.html": "text/html; charset=utf-8",
    "viewer.js": "text/javascript; charset=utf-8",
    "style.css": "text/css; charset=utf-8",
}
MAX_MESSAGE = 64 * 1024  # bytes of one websocket message from the page
MAX_VALUES = 1024  # entries of a save message's values
MAX_PATH = 200  # characters of one path
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
HEADERS = {  # on every HTTP response
    "Content-Security-Policy": CSP,
    "X-Content-Type-Options": "nosniff",
    "Cache-Control": "no-store",
    "Referrer-Policy": "no-referrer",
}
LOOPBACK_HOSTS = ["127.0.0.1", "localhost", "::1", "[::1]"]  # Host headers a loopback bind takes


class Viewer:
    """The state behind the server: the last good scene and payload, the current error, the
    connected pages and the files to watch. Thread-safe loading; async broadcasting."""

    def __init__(self, scene_path: str | None, load: Callable[[], Scene] | None = None):
        from ..loader import load_scene

        self.scene_path = Path(scene_path) if scene_path else None
        self._load = load or (lambda: load_scene(scene_path))
        self.name = self.scene_path.name if self.scene_path else "default scene"
        self.version = 0
        self.scene: Scene | None = None
        self.payload: dict | None = None
        self.frames: list[bytes] = []   # the payload's instance textures, as binary frames
        self.error: str | None = None
        self.clients: set = set()
        self.watched: set[str] = set()
        self._local_modules: set[str] = set()
        self._lock = threading.Lock()
        self.reloads = 0
        if self.scene_path:
            self.watched.add(str(self.scene_path.resolve()))

    # ---- loading -------------------------------------------------------------------------
    def load(self) -> bool:
        """(Re)load the scene; True on success. A failure keeps the last good payload."""
        with self._lock:
            for mod in self._local_modules:  # a scene's helpers are re-imported fresh
                sys.modules.pop(mod, None)
            before = dict(sys.modules)  # by identity: the loader may replace a module by name
            try:
                scene = self._load()
                compiled = codegen.compile_sdf(scene.sdf)
                payload, frames = payload_and_frames(scene, self.name, self.version + 1,
                                                     compiled)
            except SceneError as e:
                self.error = str(e)
                log.warning("%s", self.error)  # file:line: message
                return False
            except Exception as e:  # a bug, or a scene mistake the loader let through
                self.error = f"{self.name}: {exception_text(e)}"
                log.error("%s", self.error)
                log.debug("loading %s failed", self.name, exc_info=True)
                return False
            finally:
                self._track_modules({n for n, m in list(sys.modules.items())
                                     if before.get(n) is not m})
            self.version += 1
            self.reloads += 1
            payload["version"] = self.version
            payload["watching"] = self.scene_path is not None
            self.scene, self.payload, self.frames, self.error = scene, payload, frames, None
            return True

    def values_at(self, t: float) -> dict:
        """The reply to {"type": "time"}: the streamed animated values at t."""
        from ..scene.animation import values_at

        scene = self.scene
        try:
            values = {} if scene is None else values_at(scene, t)
        except SceneError as e:
            return {"type": "animated", "t": t, "values": {}, "error": str(e)}
        return {"type": "animated", "t": t, "values": values}

    def _track_modules(self, new: set[str]) -> None:
        """Remember modules the scene imported from its own folder; watch their files."""
        if not self.scene_path:
            return
        folder = self.scene_path.resolve().parent
        package = Path(__file__).resolve().parents[1]
        for name in new:
            f = getattr(sys.modules.get(name), "__file__", None)
            if not f:
                continue
            path = Path(f).resolve()
            if path.suffix != ".py" or package in path.parents:
                continue
            if folder == path.parent or folder in path.parents:
                if "site-packages" in path.parts:
                    continue
                self._local_modules.add(name)
                self.watched.add(str(path))

    def close(self) -> None:
        """Forget the scene's modules, so that another scene's imports of the same names
        find their own files."""
        with self._lock:
            for mod in self._local_modules:
                sys.modules.pop(mod, None)
            self._local_modules.clear()

    def scene_messages(self) -> list:
        """The payload and its binary frames, together (a reload swaps both at once)."""
        payload, frames = self.payload, self.frames
        return [payload, *frames] if payload else []

    def current_messages(self) -> list:
        msgs = self.scene_messages()
        if self.error:
            msgs.append({"type": "error", "message": self.error})
        return msgs

    # ---- pushing -------------------------------------------------------------------------
    async def broadcast(self, messages: list) -> None:
        """Send to every page: dicts as JSON text frames, bytes as binary frames."""
        texts = [m if isinstance(m, bytes) else json.dumps(m) for m in messages]
        for ws in list(self.clients):
            try:
                await send_all(ws, texts)
            except Exception:
                self.clients.discard(ws)

    async def reload(self) -> None:
        ok = await off_loop(self.load)
        if ok:
            log.info("reloaded %s (version %d)", self.name, self.version)
            await self.broadcast([*self.scene_messages(), {"type": "ok"}])
        else:
            await self.broadcast([{"type": "error", "message": self.error}])

    async def watch(self, stop: asyncio.Event) -> None:
        """Reload on every change of a watched file until `stop` is set."""
        from watchfiles import awatch

        while not stop.is_set() and self.watched:
            dirs = sorted({str(Path(p).parent) for p in self.watched})
            restart = asyncio.Event()
            watching = set(dirs)

            def only_watched(_change, path: str) -> bool:
                return str(Path(path).resolve()) in self.watched

            async def stop_or_restart(restart=restart):
                await stop.wait()
                restart.set()

            waiter = asyncio.ensure_future(stop_or_restart())
            try:
                async for _changes in awatch(
                    *dirs,
                    watch_filter=only_watched,
                    debounce=400,
                    step=40,
                    stop_event=restart,
                    recursive=False,
                ):
                    await self.reload()
                    if {str(Path(p).parent) for p in self.watched} != watching:
                        break  # a new local module in another folder: watch it too
            finally:
                waiter.cancel()

    # ---- saving --------------------------------------------------------------------------
    def save(self, values: dict, camera: dict, view: str) -> Path:
        """Validate the page's state against the scene, then write <scene>.view.json."""
        if self.scene is None:
            raise SceneError("the scene has not loaded yet; nothing to save")
        doc = viewfile.view_document(
            values, camera, view, self.scene_path.name if self.scene_path else None
        )
        viewfile.apply_view_document(copy_scene(self.scene), doc)
        out = viewfile.view_file_for(self.scene_path)
        atomic_write_bytes(out, viewfile.view_json(doc).encode())
        return out


async def send_all(ws, messages) -> None:
    for m in messages:
        if isinstance(m, bytes):
            await ws.send_bytes(m)
        else:
            await ws.send_text(m)


async def off_loop(fn):
    """fn() on a daemon thread of its own, awaited. Not asyncio.to_thread: a scene still
    loading (up to its timeout) would hold up the executor's shutdown, and Ctrl-C with it."""
    loop = asyncio.get_running_loop()
    done = loop.create_future()

    def settle(result, error):
        if not done.done():
            done.set_exception(error) if error is not None else done.set_result(result)

    def run():
        try:
            result, error = fn(), None
        except BaseException as e:   # handed to the awaiting task
            result, error = None, e
        try:
            loop.call_soon_threadsafe(settle, result, error)
        except RuntimeError:   # the loop closed meanwhile (the server stopped)
            pass

    threading.Thread(target=run, name="sdfray-view-load", daemon=True).start()
    return await done


def copy_scene(scene: Scene) -> Scene:
    """A copy whose settings can change without touching `scene` (the SDF tree is shared:
    applying values builds new nodes, it never edits them)."""
    return dataclasses.replace(
        scene,
        camera=copy.copy(scene.camera),
        lights=[copy.copy(x) for x in scene.lights],
        fog=copy.copy(scene.fog),
        shading=copy.copy(scene.shading),
        param_values=dict(scene.param_values),
    )


# ---- message validation -------------------------------------------------------------------


class BadMessage(ValueError):
    pass


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_value(path, v):
    if v is None or isinstance(v, bool) or _is_number(v):
        return
    if isinstance(v, list) and 1 <= len(v) <= 4 and all(_is_number(x) for x in v):
        return
    raise BadMessage(f"{path}: a value must be a number, true/false, null or 1-4 numbers")


def parse_message(text) -> dict:
    """The page's message as a dict, or BadMessage saying what is wrong with it."""
    if not isinstance(text, str):
        raise BadMessage("messages must be text (JSON)")
    if len(text.encode()) > MAX_MESSAGE:
        raise BadMessage(f"message over {MAX_MESSAGE} bytes")
    try:
        msg = json.loads(text)
    except (json.JSONDecodeError, RecursionError):
        raise BadMessage("not valid JSON") from None
    if not isinstance(msg, dict) or not isinstance(msg.get("type"), str):
        raise BadMessage('expected an object with a "type"')
    kind = msg["type"]
    if kind == "ping":
        return msg
    if kind == "time":   # the values of the scene's Python functions of t, at t
        if set(msg) - {"type", "t"} or not _is_number(msg.get("t")):
            raise BadMessage('"time" takes one number "t" (seconds)')
        return msg
    if kind != "save":
        raise BadMessage(f"unknown message type {kind[:40]!r}")
    allowed = {"type", "values", "camera", "view"}
    extra = sorted(set(msg) - allowed)
    if extra:
        raise BadMessage(f"unexpected field {extra[0][:40]!r}")
    values = msg.get("values")
    if not isinstance(values, dict) or len(values) > MAX_VALUES:
        raise BadMessage(f'"values" must be an object of at most {MAX_VALUES} paths')
    for path, v in values.items():
        if len(path) > MAX_PATH:
            raise BadMessage("path too long")
        _check_value(path, v)
    cam = msg.get("camera")
    if not isinstance(cam, dict) or set(cam) - {"position", "target", "up", "fov"}:
        raise BadMessage('"camera" must be an object of position, target, up, fov')
    for k in ("position", "target", "up"):
        if k in cam and not (
            isinstance(cam[k], list) and len(cam[k]) == 3 and all(_is_number(x) for x in cam[k])
        ):
            raise BadMessage(f"camera.{k} must be 3 numbers")
    if "fov" in cam and not _is_number(cam["fov"]):
        raise BadMessage("camera.fov must be a number")
    view = msg.get("view", "beauty")
    if view not in VIEWS:
        raise BadMessage(f"view must be one of {', '.join(VIEWS)}")
    msg["view"] = view
    return msg


# ---- the app --------------------------------------------------------------------------------


def _is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def _origin_ok(ws: WebSocket) -> bool:
    """Only the page this server sent may open the websocket: its Origin must be this host
    (another site's page, open in the same browser, has its own Origin)."""
    origin = ws.headers.get("origin")
    host_header = ws.headers.get("host")
    if not origin or not host_header:
        return False
    parts = urlsplit(origin)
    return parts.scheme in ("http", "https") and parts.netloc.lower() == host_header.lower()


def _client_name(ws: WebSocket) -> str:
    return f"{ws.client.host}:{ws.client.port}" if ws.client else "?"


def _not_found() -> Response:
    return PlainTextResponse("not found", status_code=404, headers=HEADERS)


def _page_file(name: str) -> Response:
    return Response(static_text(name), media_type=STATIC_FILES[name], headers=HEADERS)


class _Handlers:
    """The app's routes and lifespan, for one Viewer."""

    def __init__(self, viewer: Viewer, watch: bool):
        self.viewer = viewer
        self.watch = watch
        self.meshes = None   # sdfray.mesh.worker.MeshWorker, made on the first mesh asked for

    async def index(self, request):
        return _page_file("index.html")

    async def static(self, request):
        name = request.path_params["name"]
        if name not in STATIC_FILES or name == "index.html":
            return _not_found()
        return _page_file(name)

    async def api_scene(self, request):
        if self.viewer.payload is None:
            return JSONResponse(
                {"type": "error", "message": self.viewer.error}, status_code=503, headers=HEADERS
            )
        return JSONResponse(self.viewer.payload, headers=HEADERS)

    async def api_mesh(self, request):
        """POST {values, camera, view, format, resolution}: the shape with the page's values,
        as a closed mesh file to download (the page's "mesh" button)."""
        from ..mesh import FORMATS
        from ..mesh.worker import MAX_VIEWER_RESOLUTION, MeshWorker

        def refuse(message, status=400):
            return JSONResponse({"type": "mesh_failed", "message": message},
                                status_code=status, headers=HEADERS)

        origin = request.headers.get("origin")
        if origin and urlsplit(origin).netloc.lower() != request.headers.get("host", "").lower():
            return refuse("origin not allowed", 403)
        body = await request.body()
        try:
            msg = json.loads(body) if len(body) <= MAX_MESSAGE else None
            ext = "." + str(msg.pop("format", "stl")).lower()
            resolution = msg.pop("resolution", 256)
            msg = parse_message(json.dumps({"type": "save", **msg}))
        except (BadMessage, ValueError, TypeError, AttributeError, RecursionError) as e:
            return refuse(str(e) if isinstance(e, BadMessage) else
                          f"expected a JSON object of at most {MAX_MESSAGE} bytes")
        if ext not in FORMATS:
            return refuse(f"unknown mesh format {ext!r} (use {', '.join(FORMATS)})")
        if (not isinstance(resolution, int) or isinstance(resolution, bool)
                or not 8 <= resolution <= MAX_VIEWER_RESOLUTION):
            return refuse(f"resolution must be a whole number 8..{MAX_VIEWER_RESOLUTION}")
        if self.viewer.scene is None:
            return refuse("the scene has not loaded yet", 503)
        scene = copy_scene(self.viewer.scene)
        try:
            viewfile.apply_view_document(scene, viewfile.view_document(
                msg["values"], msg["camera"], msg["view"]))
            if self.meshes is None:
                self.meshes = MeshWorker()
            data, report = await self.meshes.file(scene, ext, resolution)
        except SceneError as e:
            return refuse(str(e), 422)
        stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in
                       Path(self.viewer.name).stem) or "scene"
        name = f"{stem}{ext}"
        log.info("mesh %s: %s", name, report.summary())
        return Response(data, media_type="application/octet-stream", headers={
            **HEADERS, "Content-Disposition": f'attachment; filename="{name}"',
            "X-Sdfray-Mesh": report.summary()})

    async def fallback(self, request):
        return _not_found()

    async def websocket(self, ws: WebSocket):
        if not _origin_ok(ws):
            await ws.close(code=1008, reason="origin not allowed")
            return
        await ws.accept()
        self.viewer.clients.add(ws)
        page = _client_name(ws)
        log.info("page %s connected (%d open)", page, len(self.viewer.clients))
        try:
            await send_all(ws, [m if isinstance(m, bytes) else json.dumps(m)
                                for m in self.viewer.current_messages()])
            while True:
                message = await ws.receive()
                if message["type"] == "websocket.disconnect":
                    break
                text = message.get("text")
                if text is None:
                    text = message.get("bytes")
                await ws.send_text(json.dumps(await self.answer(text)))
        except WebSocketDisconnect:
            pass
        finally:
            self.viewer.clients.discard(ws)
            log.info("page %s disconnected (%d open)", page, len(self.viewer.clients))

    async def answer(self, text) -> dict:
        """The reply to one message from the page."""
        try:
            msg = parse_message(text)
        except BadMessage as e:
            return {"type": "rejected", "message": str(e)}
        if msg["type"] == "ping":
            return {"type": "pong"}
        if msg["type"] == "time":
            return await asyncio.to_thread(self.viewer.values_at, float(msg["t"]))
        try:
            out = await asyncio.to_thread(
                self.viewer.save, msg["values"], msg["camera"], msg["view"]
            )
        except SceneError as e:
            return {"type": "save_failed", "message": str(e)}
        except OSError as e:
            return {"type": "save_failed", "message": f"cannot write: {e}"}
        return {"type": "saved", "path": str(out), "name": out.name}

    @contextlib.asynccontextmanager
    async def lifespan(self, app):
        stop = asyncio.Event()
        if self.viewer.payload is None and self.viewer.error is None:
            await off_loop(self.viewer.load)
        task = asyncio.ensure_future(self.viewer.watch(stop)) if self.watch else None
        try:
            yield
        finally:
            stop.set()
            if task:
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await asyncio.wait_for(task, 3)


def create_app(viewer: Viewer, host: str = "127.0.0.1", watch: bool = True) -> Starlette:
    """The starlette app. Bound to loopback, it takes only loopback Host headers, so a page
    of another site cannot reach it by pointing its own name at 127.0.0.1 (DNS rebinding)."""
    h = _Handlers(viewer, watch)
    routes = [
        Route("/", h.index),
        Route("/index.html", h.index),
        Route("/static/{name}", h.static),
        Route("/api/scene", h.api_scene),
        Route("/api/mesh", h.api_mesh, methods=["POST"]),
        WebSocketRoute("/ws", h.websocket),
        Route("/{rest:path}", h.fallback),
    ]
    allowed_hosts = LOOPBACK_HOSTS if _is_loopback(host) else ["*"]
    return Starlette(
        routes=routes,
        lifespan=h.lifespan,
        middleware=[Middleware(TrustedHostMiddleware, allowed_hosts=allowed_hosts)],
    )


# ---- running ----------------------------------------------------------------------------------


def bind_socket(host: str, port: int) -> socket.socket:
    """A listening socket, so 'port in use' is a clear error before anything starts."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host.strip("[]"), port))
    except OSError as e:
        sock.close()
        hint = f"; try --port {port + 1}" if e.errno == 98 else ""
        # a port in use or not allowed is the port's fault; anything else (a name that does
        # not resolve, an address not on this machine) the host's
        option = "--port" if e.errno in (98, 13) else "--host"
        raise SceneError(f"cannot listen on {host}:{port}: {e.strerror}{hint}", option) from None
    sock.listen(128)
    sock.set_inheritable(True)
    return sock


def make_server(viewer: Viewer, host: str = "127.0.0.1", watch: bool = True):
    """uvicorn with the defences of guard.py: a deadline for request headers, a connection
    limit, resource errors logged once per interval; a page that stops answering pings for
    20 s is dropped."""
    import uvicorn

    from .guard import GuardedH11Protocol, GuardedServer

    config = uvicorn.Config(
        create_app(viewer, host, watch),
        http=GuardedH11Protocol,
        log_level="warning",
        ws_max_size=4 * MAX_MESSAGE,
        ws_ping_interval=20,
        ws_ping_timeout=20,
        timeout_keep_alive=5,
        lifespan="on",
        timeout_graceful_shutdown=2,
        access_log=False,
    )
    return GuardedServer(config)


@dataclasses.dataclass
class RunningServer:
    """A server on a background thread (tests, the screenshot script)."""

    viewer: Viewer
    server: object
    thread: threading.Thread
    port: int
    host: str = "127.0.0.1"

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}/"

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(10)
        self.viewer.close()


def start_in_thread(
    viewer: Viewer, host: str = "127.0.0.1", port: int = 0, watch: bool = True
) -> RunningServer:
    sock = bind_socket(host, port)
    server = make_server(viewer, host, watch)
    thread = threading.Thread(
        target=lambda: asyncio.run(server.serve(sockets=[sock])), name="sdfray-view", daemon=True
    )
    thread.start()
    while not server.started and thread.is_alive():
        threading.Event().wait(0.01)
    if not thread.is_alive():
        raise RuntimeError("the viewer server did not start")
    return RunningServer(viewer, server, thread, sock.getsockname()[1], host)


def log_to_terminal() -> None:
    """The viewer's INFO lines (reloads, scene errors, pages connecting) on stderr, once."""
    if not log.handlers:
        handler = logging.StreamHandler(sys.stderr)
        handler.setFormatter(logging.Formatter("%(asctime)s %(message)s", "%H:%M:%S"))
        log.addHandler(handler)
    log.setLevel(logging.INFO)
    log.propagate = False  # one line each, whatever the root logger does


def serve(
    scene_path: str | None,
    load: Callable[[], Scene],
    *,
    host: str = "127.0.0.1",
    port: int = 8800,
    open_browser: bool = True,
) -> None:
    """`sdfray view`: serve until Ctrl-C."""
    log_to_terminal()
    viewer = Viewer(scene_path, load)
    if not viewer.load():  # the error is logged
        print("sdfray view: fix the file; the page will update", file=sys.stderr)
    sock = bind_socket(host, port)   # first: a host it cannot bind is the one line shown
    if not _is_loopback(host):
        print(
            f"sdfray view: warning: listening on {host}: anyone who can reach this machine "
            f"can see the scene and save {viewfile.view_file_for(scene_path).name}",
            file=sys.stderr,
        )
    shown = host if ":" not in host else f"[{host}]"
    if host in ("0.0.0.0", "::"):
        shown = "127.0.0.1"
    url = f"http://{shown}:{sock.getsockname()[1]}/"
    print(f"sdfray view: {viewer.name} at {url} (Ctrl-C to stop)")
    server = make_server(viewer, host)
    if open_browser:
        import webbrowser

        threading.Timer(0.3, webbrowser.open, args=(url,)).start()
    server.run(sockets=[sock])
