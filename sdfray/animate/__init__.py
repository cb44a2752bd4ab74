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
from .encoders import check_encoder_options, check_video_output
from .frames import PATTERN, FrameStore, frame_key, scene_hash, sequence_pattern
from .sink import QUEUE_FRAMES, STORE_THREADS, FrameSink  # noqa: F401 (benchmarks read them)


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during an animation; `result` says what was written."""

    def __init__(self, result):
        super().__init__("interrupted")
        self.result = result


@dataclass
class Result:
    output: Path | None          # the file (or a sequence's pattern) written, or None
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
    from ..scene.animation import tracks

    if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not math.isfinite(fps) \
            or fps <= 0 or fps > 1000:
        raise SceneError(f"must be more than 0 and at most 1000 frames per second, got {fps!r}",
                         "--fps")
    if duration is None:
        duration = natural(scene)
        if duration is None and not tracks(scene):
            raise SceneError("nothing in the scene moves, so it has no length of its own: give "
                             "one to film it still (e.g. --duration 4), or animate a value "
                             "(README 'Animation')", "--duration")
        if duration is None:
            raise SceneError("the scene's animation has no length of its own (functions of t): "
                             "give one, e.g. --duration 4", "--duration")
    if isinstance(duration, bool) or not isinstance(duration, (int, float)) or \
            not math.isfinite(duration) or duration <= 0:
        raise SceneError(f"must be a positive number of seconds, got {duration!r}",
                         "--duration")
    try:
        width, height = size
    except (TypeError, ValueError):
        raise SceneError(f"must be (width, height), got {size!r}", "--size") from None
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


def frame_states(scene, compiled, fps, width, height, first, last, view, backend):
    """(n, the scene at frame n's time, frame n's key) for frames first .. last - 1, one at a
    time (evaluating each animated value at its time, as the render will). A value that fails
    raises SceneError naming the frame."""
    from ..scene.animation import instance_digest

    source = scene_hash(compiled)
    for n in range(first, last):
        try:
            s = scene.at(frame_time(n, fps))
        except SceneError as e:
            raise SceneError(f"frame {n} (t={frame_time(n, fps):g} s): {e}") from None
        uniforms = codegen.scene_uniforms(s, compiled, width, height, view)
        # moving instance arrays are data, not uniforms: their digest joins the key
        yield n, s, frame_key(uniforms, source + instance_digest(s.sdf), view, backend)


def plan_frames(scene, fps, width, height, first, last, view, backend) -> Plan:
    """Every frame's key, before any renders (Ray's workers are handed their frames)."""
    compiled = codegen.compile_sdf(scene.sdf)
    keys = []
    try:
        for n, _, key in frame_states(scene, compiled, fps, width, height, first, last, view,
                                      backend):
            keys.append((n, key))
    except SceneError as e:
        return Plan(compiled, keys, e)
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

    def render(self, n: int, at=None, contiguous: bool = True, out=None):
        """Frame n's pixels, uint8 (h, w, 3); `at`: the scene at its time, if known already.
        contiguous=False may return a view of the GL read-back, or of `out` (an RGBA
        (h, w, 4) uint8 array the read-back may go into)."""
        import numpy as np

        from ..scene.animation import has_moving_instances

        s = self.scene.at(frame_time(n, self.fps)) if at is None else at
        w, h = self.size
        if self.gl is None:
            from ..library import render_reference

            return render_reference(s, w, h, view=self.view)
        # moving instances: the frame's own arrays (the same shader source: no compile)
        compiled = codegen.compile_sdf(s.sdf) if has_moving_instances(s.sdf) else self.compiled
        image = self.gl.render(s, w, h, view=self.view, mode=self.mode, compiled=compiled,
                               out=out)
        return np.ascontiguousarray(image) if contiguous else image


def animate(scene, output, *, duration=None, fps: float = 30.0, size=(640, 360), frames=None,
            frame_dir=None, view: str = "beauty", backend: str = "gl", ray=None,
            workers: int | None = None, gpus: float = 0, encoder_preset: str | None = None,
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
    output = requested = str(output)
    kind = check_video_output(output, width, height)
    check_encoder_options(kind, encoder_preset, crf)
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
        spec = ("video", output, width, height, fps, encoder_preset, crf)
    elif kind == ".gif":
        spec = ("gif", output, fps)
    else:
        spec = ("sequence",)
    bar = progress_bar(f"animate {out_path.name}", last - first, unit="frame", enabled=progress)
    source = sink = None
    try:
        # the frame writer starts first: its Python comes up while the shader compiles
        sink = FrameSink(store.folder, pattern, spec, width, height,
                         encoded=lambda n: bar.update())
        compiled = codegen.compile_sdf(scene.sdf)
        store.write_manifest({
            "sdfray": "animation frames", "scene_hash": scene_hash(compiled),
            "size": [width, height], "fps": fps, "duration": duration, "view": view,
            "backend": backend, "frames": [first, last], "pattern": pattern,
            "time": "frame n shows t = n / fps seconds"})
        result = Result(None, store.folder, first, last)
        error = rendered_elsewhere = None
        if ray is not None and ray is not False:
            # Ray's workers are handed their frames: every key first
            plan = plan_frames(scene, fps, width, height, first, last, view, backend)
            error = plan.error
            todo = {n for n, key in plan.keys if not store.has(n, key)}
            if todo:
                from .ray import RayFrames

                source = RayFrames(scene, compiled, width, height, view, backend, fps,
                                   address=None if ray in (True, "local") else ray,
                                   workers=workers, gpus=gpus, paths=paths, log=log)
                result.workers = source.workers
                rendered_elsewhere = source.frames(plan.keys, todo)
            states = iter([(n, None, key) for n, key in plan.keys])
        else:   # each frame's state once, as it comes: for its key and for its render
            states = frame_states(scene, compiled, fps, width, height, first, last, view,
                                  backend)
        try:
            error = _run(states, store, rendered_elsewhere, scene, compiled, (width, height),
                         view, backend, fps, sink, result) or error
        except KeyboardInterrupt:
            result.interrupted = True
        # a frame that failed leaves the output as it was; Ctrl-C leaves a film of the frames
        # done
        output, result.written = sink.finish(keep=error is None or result.interrupted)
    except BaseException:   # a failed write, a worker lost: no half film left behind
        if sink is not None:
            sink.abort()
        raise
    finally:
        bar.close()
        store.close()
        if source is not None:
            source.close()
    if error is not None and not result.interrupted:
        raise error
    # a sequence's output is its folder; it is named by its pattern, as it was asked for
    result.output = Path(requested) if kind == "png" and output is not None else output
    result.seconds = time.perf_counter() - t0
    if result.interrupted:
        raise Interrupted(result)
    return result


def _run(states, store, rendered_elsewhere, scene, compiled, size, view, backend, fps, sink,
         result):
    """Hand every frame of `states` ((n, scene at its time or None, key), in order) to the
    sink, which stores and encodes it: from the frame folder where its key is logged, else
    rendered here or taken from `rendered_elsewhere` (Ray's frames, in order). Counts
    result.rendered and result.reused. Returns the SceneError of a frame whose state failed
    (the frames before it are handed on), else None; the sink's error is raised."""
    renderer = None
    while True:
        try:
            n, at, key = next(states)
        except StopIteration:
            return None
        except SceneError as e:
            return e
        if store.has(n, key):
            sink.put(n, key, None)
            result.reused += 1
            continue
        if rendered_elsewhere is not None:
            m, pixels = next(rendered_elsewhere)
            assert m == n, (m, n)
        else:
            if renderer is None:
                renderer = FrameRenderer(scene, compiled, *size, view, backend, fps)
            # read back straight into the writer's shared memory where a slot is free
            into = sink.buffer()
            pixels = renderer.render(n, at, contiguous=False, out=into)
        sink.put(n, key, pixels)
        result.rendered += 1


def describe(result: Result) -> str:
    """`wrote out.mp4 (120 frames, 96 rendered, 24 from out.mp4.frames, 12.3 s)`."""
    what = result.output if result.output is not None else "nothing"
    parts = [f"{result.written} frame{'s' * (result.written != 1)}",
             f"{result.rendered} rendered"]
    if result.reused:
        parts.append(f"{result.reused} from {result.frame_dir}")
    parts.append(f"{result.seconds:.1f} s")
    return f"wrote {what} ({', '.join(parts)})"


def log_line(text: str) -> None:
    print(f"sdfray: {text}", file=sys.stderr)
