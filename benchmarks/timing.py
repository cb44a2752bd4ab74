"""Timing helpers. GPU time comes from sdfray.bench.time_gl (GL timer queries where the driver
has them, else the wall clock around ctx.finish()), so `sdfray bench` and the full suite time
frames the same way."""

from __future__ import annotations

import statistics
import time

from sdfray.bench import time_gl, uses_timer_queries  # noqa: F401 - one implementation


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
