"""NumPy backend vs GL on the default scene, in one run (not a test: run it on demand).

    .venv/bin/python benchmarks/numpy_backend.py [--sizes 320x180,1280x720] [--repeats 3]

For each size: the NumPy backend's wall time (sdfray.library.render_reference, every pixel)
and the GL backend's (GLRenderer.render, compile excluded: one warm-up render first; the
read-back makes the wall clock honest on llvmpipe, whose timer queries read ~0). Prints a
table with the machine, the GL renderer and the agreement (PSNR) of the two pictures.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sdfray.default_scene import default_scene  # noqa: E402
from sdfray.library import render_reference  # noqa: E402


def _best(fn, repeats: int) -> tuple[float, np.ndarray]:
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _psnr(a, b) -> float:
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else 10.0 * np.log10(255.0**2 / mse)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="320x180,1280x720")
    ap.add_argument("--repeats", type=int, default=3, help="best of N (NumPy at 1280x720: 1)")
    args = ap.parse_args(argv)
    sizes = [tuple(int(v) for v in s.split("x")) for s in args.sizes.split(",")]
    scene = default_scene()

    from sdfray.render.gl import GLRenderer, GLUnavailable

    try:
        gl = GLRenderer.shared()
        renderer = gl.info["renderer"]
    except GLUnavailable as e:
        gl, renderer = None, f"unavailable ({e})"
    print(
        f"default scene; {platform.processor() or platform.machine()}, "
        f"{os.cpu_count()} CPUs (load {os.getloadavg()[0]:.1f}); numpy {np.__version__}; "
        f"GL: {renderer}"
    )
    rows = []
    for w, h in sizes:
        np_repeats = 1 if w * h > 400_000 else args.repeats
        t_np, img_np = _best(lambda w=w, h=h: render_reference(scene, w, h), np_repeats)
        t_gl, quality = float("nan"), ""
        if gl is not None:
            gl.render(scene, w, h)  # compile + warm-up
            t_gl, img_gl = _best(lambda w=w, h=h: gl.render(scene, w, h), args.repeats)
            quality = f"{_psnr(img_gl, img_np):.1f}"
        rows.append((f"{w}x{h}", t_np, t_gl, t_np / t_gl, quality))
    print(f"{'size':>10} {'numpy (s)':>10} {'gl (s)':>10} {'numpy/gl':>9} {'PSNR dB':>8}")
    for size, t_np, t_gl, ratio, quality in rows:
        print(f"{size:>10} {t_np:10.3f} {t_gl:10.4f} {ratio:9.1f} {quality:>8}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
