"""Frames on Ray: actors that each hold one GL context and one compiled program, fed ranges
of frame numbers; the driver gets the pixels back and stores and encodes them in frame order,
as a render here does, so the frames are byte for byte those of a render here.

A worker that asks for a GPU (gpus=1) is given one by Ray and renders on the EGL device of
that index (EGL lists every GPU of the host to every process, whatever CUDA_VISIBLE_DEVICES
says, so the device is picked by index); each worker says which device it used. CPU workers
(llvmpipe) split the machine's cores between them (LP_NUM_THREADS).
"""

from __future__ import annotations

import logging
import os
import sys
from collections import deque
from pathlib import Path

from ..scene.errors import SceneError

CHUNK = 4          # frames per task: a few, so that one slow frame holds up little
IN_FLIGHT = 2      # tasks queued per worker: the next is ready when one finishes


def _ray():
    try:
        import ray
    except ImportError:
        raise SceneError("--ray needs Ray: pip install ray", "--ray") from None
    return ray


class FrameWorker:
    """A Ray actor: one FrameRenderer (GL context + program) for its whole life."""

    def __init__(self, scene, compiled, width, height, view, backend, fps, lp_threads,
                 gpus, paths):
        if lp_threads:   # before the first GL context of this process: llvmpipe reads it once
            os.environ["LP_NUM_THREADS"] = str(lp_threads)
        for p in paths:   # a scene's neighbour modules, which its functions may name
            if p not in sys.path:
                sys.path.insert(0, p)
        device = None
        if gpus:
            import ray

            ids = ray.get_gpu_ids()
            device = int(ids[0]) if ids else None
        from . import FrameRenderer

        self.renderer = FrameRenderer(scene, compiled, width, height, view, backend, fps,
                                      device_index=device)
        gl = self.renderer.gl
        renderer = gl.info["renderer"] if gl is not None else "NumPy"
        self.line = (f"worker pid {os.getpid()}: EGL device "
                     f"{'default' if device is None else device}, {renderer}"
                     + (f", LP_NUM_THREADS={lp_threads}" if lp_threads else ""))
        print(f"sdfray: {self.line}", flush=True)

    def describe(self) -> str:
        return self.line

    def render(self, numbers):
        return [(n, self.renderer.render(n)) for n in numbers]


class RayFrames:
    """The frames of a plan, rendered on Ray workers, handed back in frame order."""

    def __init__(self, scene, compiled, width, height, view, backend, fps, *, address=None,
                 workers=None, gpus=0, lp_threads=None, paths=(), log=None):
        ray = _ray()
        self.ray = ray
        self.started = False
        if not ray.is_initialized():
            try:
                # workers' own output stays in Ray's logs: the driver prints their lines
                quiet = dict(log_to_driver=False, logging_level=logging.WARNING)
                if address is None:
                    ray.init(include_dashboard=False, **quiet)
                else:
                    ray.init(address=address, **quiet)
            except Exception as e:   # a wrong address, no cluster there
                first = str(e).splitlines()[0] if str(e) else type(e).__name__
                raise SceneError(f"cannot start or join Ray: {first}", "--ray") from None
            self.started = True
        resources = ray.cluster_resources()
        if workers is None:
            workers = (int(resources.get("GPU", 0) // gpus) if gpus
                       else max(1, int(resources.get("CPU", 1)) // 2))
        if workers < 1:
            raise SceneError(f"the Ray cluster has {resources.get('GPU', 0):g} GPUs: none for "
                             f"a worker that asks for {gpus:g}", "--gpus")
        if lp_threads is None and not gpus and address is None:
            lp_threads = max(1, (os.cpu_count() or 1) // workers)
        paths = [str(Path(p).resolve()) for p in paths]
        actor = ray.remote(num_cpus=0 if gpus else 1, num_gpus=gpus)(FrameWorker)
        ref = ray.put(scene)
        self.actors = [actor.remote(ref, compiled, width, height, view, backend, fps,
                                    lp_threads, gpus, paths) for _ in range(workers)]
        try:
            self.workers = ray.get([a.describe.remote() for a in self.actors])
        except Exception as e:
            raise SceneError(f"a Ray worker failed to start: {_first_line(e)}",
                             "--ray") from None
        if log is not None:
            for line in self.workers:
                log(f"ray {line}")

    def warm_up(self) -> None:
        """One frame on every worker (each compiles its program): for timing the rest."""
        self.ray.get([a.render.remote([0]) for a in self.actors])

    def frames(self, keys, todo):
        """(n, pixels) for every n of `keys` in `todo`, in the order of `keys`."""
        ray = self.ray
        wanted = [n for n, _ in keys if n in todo]
        chunks = deque(wanted[i:i + CHUNK] for i in range(0, len(wanted), CHUNK))
        running = {}   # object ref -> actor index
        done = {}
        idle = deque(i for i in range(len(self.actors)) for _ in range(IN_FLIGHT))

        def submit():
            while chunks and idle:
                i = idle.popleft()
                running[self.actors[i].render.remote(chunks.popleft())] = i

        submit()
        for n in wanted:
            while n not in done:
                ready, _ = ray.wait(list(running), num_returns=1)
                i = running.pop(ready[0])
                try:
                    for m, pixels in ray.get(ready[0]):
                        done[m] = pixels
                except Exception as e:
                    raise SceneError(f"a Ray worker failed: {_first_line(e)}",
                                     "--ray") from None
                idle.append(i)
                submit()
            yield n, done.pop(n)

    def close(self) -> None:
        for a in getattr(self, "actors", ()):
            try:
                self.ray.kill(a)
            except Exception:
                pass
        if self.started:
            self.ray.shutdown()


def _first_line(e: BaseException) -> str:
    cause = getattr(e, "cause", None) or e
    text = str(cause).strip().splitlines()
    return text[-1] if text else type(cause).__name__
