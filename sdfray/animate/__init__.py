"""Animations: render frames 0 .. duration * fps of a scene whose values move with time, into a
frame folder, and encode them (.mp4, .webm, .gif, or a PNG sequence).

    plan      every frame's time t = n / fps and key (frames.frame_key): what a frame is
    frames    the frame folder: a frame whose key is logged there already is not rendered again
    render    here (one GL context, one compiled program, uniforms per frame) or on Ray
              (animate/ray.py: workers that each hold a context)
    store     the sink process writes each new frame's PNG and log line (sink.py)
    encode    and feeds the encoder (encoders.py) in frame order

Rendering, storing and encoding run at the same time, the last two in a process of their own
(sink.py: GL calls hold Python's GIL), so the film is ready about when the last frame is.
Ctrl-C stops the rendering, and the frames done so far are encoded into a playable file. A
scene value that fails at a frame's time (a function raising at t = 1.3 s) stops at that
frame: the frames before it are rendered and kept, the output is left as it was, and the
error names the frame.
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import codegen
from ..scene.errors import SceneError
from ..scene.settings import VIEWS
from .encoders import check_video_output
from .frames import PATTERN, FrameStore, frame_key, scene_hash, sequence_pattern
from .sink import QUEUE_FRAMES, STORE_THREADS, FrameSink  # noqa: F401 (benchmarks read them)


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during an animation; `result` says what was written."""

    def __init__(self, result):
        super().__init__("interrupted")
        self.result = result


@dataclass
class Result:
    output: Path | None          # the file (or frame folder) written; None if no frame was
    frame_dir: Path
    first: int
    last: int                    # frames first .. last - 1 were asked for
    rendered: int = 0            # frames rendered in this run
    reused: int = 0              # frames found in the frame folder
    written: int = 0             # frames in the output
    seconds: float = 0.0
    interrupted: bool = False
    workers: list = field(default_factory=list)   # Ray workers: one line each


@dataclass
class Plan:
    """Frames first .. last - 1: each one's key; `error` stops it at the frame that fails."""

    compiled: codegen.CompiledScene
    keys: list                   # (n, key) in order
    error: SceneError | None = None


def frame_time(n: int, fps: float) -> float:
    """Frame n shows time n / fps (seconds)."""
    return n / fps


def parse_frames(text: str) -> tuple[int | None, int | None]:
    """--frames A:B (B excluded, either may be left out) -> (A, B)."""
    try:
        a, b = text.split(":")
        return (int(a) if a.strip() else None, int(b) if b.strip() else None)
    except ValueError:
        raise SceneError(f"must look like A:B (frames A to B - 1), got {text!r}",
                         "--frames") from None


def check_request(scene, duration, fps, size, frames):
    """(duration, fps, width, height, first, last), each checked, before anything renders."""
    from ..scene.animation import duration as natural

    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) \
            or fps <= 0 or fps > 1000:
        raise SceneError(f"must be a number of frames per second from 0 to 1000, got {fps!r}",
                         "--fps")
    if duration is None:
        duration = natural(scene)
        if duration is None:
            raise SceneError("the scene's animation has no length of its own (functions of t): "
                             "give one, e.g. --duration 4", "--duration")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or \
            not math.isfinite(duration) or duration <= 0:
        raise SceneError(f"must be a positive number of seconds, got {duration!r}",
                         "--duration")
    width, height = size
    for name, v in (("width", width), ("height", height)):
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= 16384:
            raise SceneError(f"{name} must be a whole number from 1 to 16384, got {v!r}",
                             "--size")
    total = max(1, round(duration * fps))
    first, last = frames if frames is not None else (None, None)
    first = 0 if first is None else first
    last = total if last is None else last
    if not 0 <= first < last <= total:
        raise SceneError(f"must lie within 0:{total} ({duration:g} s at {fps:g} frames/s) "
                         f"with A < B, got {first}:{last}", "--frames")
    return float(duration), float(fps), width, height, first, last


def plan_frames(scene, fps, width, height, first, last, view, backend) -> Plan:
    """Every frame's key (evaluating each animated value at its time, as the render will)."""
    from ..scene.animation import instance_digest

    compiled = codegen.compile_sdf(scene.sdf)
    source = scene_hash(compiled)
    keys = []
    for n in range(first, last):
        try:
            s = scene.at(frame_time(n, fps))
        except SceneError as e:
            return Plan(compiled, keys, SceneError(f"frame {n} (t={frame_time(n, fps):g} s): "
                                                   f"{e}"))
        uniforms = codegen.scene_uniforms(s, compiled, width, height, view)
        # moving instance arrays are data, not uniforms: their digest joins the key
        keys.append((n, frame_key(uniforms, source + instance_digest(s.sdf), view, backend)))
    return Plan(compiled, keys)


class FrameRenderer:
    """Renders frame n of a scene: one GL context and one compiled program for every frame
    (only uniforms change), or the NumPy backend. Ray workers hold one each."""

    def __init__(self, scene, compiled, width, height, view="beauty", backend="gl",
                 fps=30.0, device_index=None):
        self.scene, self.compiled = scene, compiled
        self.size, self.view, self.backend, self.fps = (width, height), view, backend, fps
        self.gl = None
        if backend != "numpy":
            from ..render.gl import GLRenderer

            self.gl = (GLRenderer.shared() if device_index is None
                       else GLRenderer(device_index=device_index))
            self.mode = {"gl": "auto", "auto": "auto", "gl-compute": "compute",
                         "gl-fragment": "fragment"}[backend]

    def render(self, n: int):
        import numpy as np

        from ..scene.animation import has_moving_instances

        s = self.scene.at(frame_time(n, self.fps))
        w, h = self.size
        if self.gl is None:
            from ..library import render_reference

            return render_reference(s, w, h, view=self.view)
        # moving instances: the frame's own arrays (the same shader source: no compile)
        compiled = codegen.compile_sdf(s.sdf) if has_moving_instances(s.sdf) else self.compiled
        image = self.gl.render(s, w, h, view=self.view, mode=self.mode, compiled=compiled)
        return np.ascontiguousarray(image)


def animate(scene, output, *, duration=None, fps: float = 30.0, size=(640, 360), frames=None,
            frame_dir=None, view: str = "beauty", backend: str = "gl", ray=None,
            workers: int | None = None, gpus: float = 0, preset: str = "medium",
            crf: int | None = None, progress: bool | None = None, log=None,
            paths=()) -> Result:
    """Render and encode an animation (see the module's docstring). `ray`: None (render here),
    True or "local" (start a local Ray), or a cluster address; `paths`: folders Ray workers put
    on sys.path (a scene file's folder, for the modules it imports). Raises SceneError for a bad
    request (before rendering) or a frame that fails (after keeping the frames before it),
    Interrupted on Ctrl-C (after writing the frames done)."""
    from ..progress import progress_bar

    t0 = time.perf_counter()
    if view not in VIEWS:
        raise SceneError(f"unknown view {view!r} (choose from {', '.join(VIEWS)})", "--view")
    duration, fps, width, height, first, last = check_request(scene, duration, fps, size, frames)
    output = str(output)
    kind = check_video_output(output, width, height)
    out_path = Path(output)
    if not out_path.parent.exists() and kind != "png":
        raise SceneError(f"folder {str(out_path.parent)!r} does not exist", output)
    seq = sequence_pattern(output)
    if seq is not None:
        folder, pattern = seq
    else:
        folder = Path(frame_dir) if frame_dir else out_path.with_name(out_path.name + ".frames")
        pattern = PATTERN
    store = FrameStore(folder, pattern)
    if kind in (".mp4", ".webm"):
        spec = ("video", output, width, height, fps, preset, crf)
    elif kind == ".gif":
        spec = ("gif", output, fps)
    else:
        spec = ("sequence",)
    bar = progress_bar(f"animate {out_path.name}", last - first, unit="frame", enabled=progress)
    source = sink = None
    try:
        # the frame writer starts first: its Python comes up while the frames are planned
        sink = FrameSink(store.folder, pattern, spec, width, height,
                         encoded=lambda n: bar.update())
        plan = plan_frames(scene, fps, width, height, first, last, view, backend)
        store.write_manifest({
            "sdfray": "animation frames", "scene_hash": scene_hash(plan.compiled),
            "size": [width, height], "fps": fps, "duration": duration, "view": view,
            "backend": backend, "frames": [first, last], "pattern": pattern,
            "time": "frame n shows t = n / fps seconds"})
        todo = [(n, key) for n, key in plan.keys if not store.has(n, key)]
        result = Result(None, store.folder, first, last, reused=len(plan.keys) - len(todo))
        if ray is not None and ray is not False and todo:
            from .ray import RayFrames

            source = RayFrames(scene, plan.compiled, width, height, view, backend, fps,
                               address=None if ray in (True, "local") else ray,
                               workers=workers, gpus=gpus, paths=paths, log=log)
            result.workers = source.workers
        try:
            _run(plan.keys, {n for n, _ in todo}, source, scene, plan.compiled,
                 (width, height), view, backend, fps, sink, result)
        except KeyboardInterrupt:
            result.interrupted = True
        # a frame that failed leaves the output as it was; Ctrl-C leaves a film of the frames
        # done
        output, result.written = sink.finish(keep=plan.error is None or result.interrupted)
    except BaseException:   # a failed write, a worker lost: no half film left behind
        if sink is not None:
            sink.abort()
        raise
    finally:
        bar.close()
        store.close()
        if source is not None:
            source.close()
    if plan.error is not None and not result.interrupted:
        raise plan.error
    result.output = output
    result.seconds = time.perf_counter() - t0
    if result.interrupted:
        raise Interrupted(result)
    return result


def _run(keys, todo, source, scene, compiled, size, view, backend, fps, sink, result):
    """Render (here, or take from `source`) every frame of `keys` in order and hand it to the
    sink, which stores and encodes it, counting result.rendered; frames not in `todo` come from
    the frame folder. The sink's error, if it has one, is raised at the next frame."""
    renderer = None
    frames = source.frames(keys, todo) if source is not None else None
    for n, key in keys:
        if n not in todo:
            sink.put(n, key, None)
            continue
        if frames is not None:
            m, pixels = next(frames)
            assert m == n, (m, n)
        else:
            if renderer is None:
                renderer = FrameRenderer(scene, compiled, *size, view, backend, fps)
            pixels = renderer.render(n)
        sink.put(n, key, pixels)
        result.rendered += 1


def describe(result: Result) -> str:
    """`wrote out.mp4 (120 frames, 96 rendered, 24 from out.mp4.frames, 12.3 s)`."""
    what = result.output if result.output is not None else "nothing"
    parts = [f"{result.written} frames", f"{result.rendered} rendered"]
    if result.reused:
        parts.append(f"{result.reused} from {result.frame_dir}")
    parts.append(f"{result.seconds:.1f} s")
    return f"wrote {what} ({', '.join(parts)})"


def log_line(text: str) -> None:
    print(f"sdfray: {text}", file=sys.stderr)
