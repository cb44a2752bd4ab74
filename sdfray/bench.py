"""`sdfray bench`: a quick table of render times on this machine (the default scene, GL compute
and fragment, plain and specialised; two small sizes, or three up to 1080p with --full). The
full comparison against the hand-written shader and the Python peers is
`python -m benchmarks --full` in the repository."""

from __future__ import annotations

import statistics
import time

from .default_scene import default_scene
from .render.gl import GLRenderer

# (sizes, frames timed per cell): the quick form stays within seconds on a 2-core llvmpipe
QUICK = (((320, 180), (640, 360)), 3)
FULL = (((640, 360), (1280, 720), (1920, 1080)), 5)


def uses_timer_queries(ctx) -> bool:
    """GL timer queries work on real GPUs; llvmpipe's read ~0, so it gets the wall clock."""
    return "llvmpipe" not in ctx.info["GL_RENDERER"].lower()


def time_gl(ctx, fn) -> float:
    """Milliseconds of GPU work issued by fn()."""
    if uses_timer_queries(ctx):
        q = ctx.query(time=True)
        with q:
            fn()
        ctx.finish()
        return q.elapsed / 1e6
    ctx.finish()
    t0 = time.perf_counter()
    fn()
    ctx.finish()
    return (time.perf_counter() - t0) * 1e3


def _median_ms(renderer: GLRenderer, frame, repeats: int) -> tuple[float, float]:
    draws, reads = [], []
    for _ in range(repeats):
        draws.append(time_gl(renderer.ctx, lambda: frame.draw(0)))
        t0 = time.perf_counter()
        frame.read(0)
        reads.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(draws), statistics.median(reads)


def run_bench(repeats: int = QUICK[1], sizes=QUICK[0], out=print) -> list[dict]:
    renderer = GLRenderer.shared()
    scene = default_scene()
    modes = (("compute", False), ("compute", True), ("fragment", False))
    if not renderer.has_compute:
        modes = (("fragment", False),)
    clock = "GPU time" if uses_timer_queries(renderer.ctx) else "wall time to glFinish"
    out(
        f"sdfray bench: default scene on {renderer.info['renderer']}; median of {repeats} "
        f"(ms, {clock}; read = frame to host)"
    )
    names = [f"{m}{' baked' if s else ''}" for m, s in modes]
    out(f"{'size':>10} " + " ".join(f"{n:>15}" for n in names) + f" {'read':>7}")
    rows = []
    for w, h in sizes:
        row = {"size": f"{w}x{h}"}
        read = 0.0
        for (mode, specialize), name in zip(modes, names):
            frame = renderer.prepare(scene, w, h, mode=mode, specialize=specialize)
            frame.draw(0)  # warm-up (and compile)
            row[name], r = _median_ms(renderer, frame, repeats)
            read = read or r
        row["read"] = read
        rows.append(row)
        out(f"{row['size']:>10} " + " ".join(f"{row[n]:>15.2f}" for n in names) + f" {read:>7.2f}")
    return rows
