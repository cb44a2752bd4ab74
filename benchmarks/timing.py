"""Timing helpers: GL timer queries where the driver has them (NVIDIA), else the wall clock
around ctx.finish() (llvmpipe's timer queries read ~0)."""

from __future__ import annotations

import statistics
import time


def uses_timer_queries(ctx) -> bool:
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


def time_wall(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1e3


def summary(samples: list[float]) -> dict:
    s = sorted(samples)
    return {
        "median": statistics.median(s),
        "min": s[0],
        "max": s[-1],
        "p10": s[len(s) // 10],
        "p90": s[min(len(s) - 1, (9 * len(s)) // 10)],
        "n": len(s),
    }
