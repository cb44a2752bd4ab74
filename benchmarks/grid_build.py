"""The instances grid's build: NumPy (sdfray/grid.py) against compute shaders (sdfray/grid_gpu.py).

    python -m benchmarks.grid_build          # N = 10^3 .. 10^6 on a GPU, .. 10^5 on llvmpipe

The copies are benchmarks/instances.py's sphere field (solid spheres at constant density over
a slab, the radius shrinking as N^(-1/3)). Per N: the NumPy build; the GPU build up to its
cells and lists in the textures the renderer binds (glFinish; the few integers read back per
cell size tried are part of it), the same with the copies' data texture uploaded (all the
renderer needs), and with the read-back of the cells and lists into the Grid's arrays; the
outer grid found on the GPU (brute force) and by the k-d tree on the CPU; the time of each
pass (each run alone, a glFinish around it: a little slower than the build, which overlaps
them); and the ratios.
Times are medians of wall-clock repeats after a warm-up (which compiles the passes). Writes
benchmarks/results/<machine>-grid-build.{json,md}. This is not a test: nothing here asserts.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

from sdfray import grid_gpu
from sdfray.grid import build_grid
from sdfray.render.gl import GLRenderer

from .instances import RESULTS, field, machine

GPU_SIZES = (1_000, 10_000, 100_000, 1_000_000)
CPU_SIZES = (1_000, 10_000, 100_000)  # llvmpipe: the GPU build runs on the same two cores
BRUTE_LIMIT_CPU = 2_000  # llvmpipe: the outer brute force beyond this takes minutes


def _median(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def measure(ctx, n: int, outer: str) -> dict:
    pos, rad = field(n)
    row: dict = {"n": n, "outer": outer}
    repeats = 1 if n >= 1_000_000 else 3

    def gpu_only():
        b = grid_gpu.start_grid_gpu(ctx, pos, rad, 1.0, solid=True, outer=outer)
        ctx.finish()
        return b

    grid = gpu_only()  # warm-up: compiles the passes, sizes the buffers
    if grid is None:
        row["fallback"] = True
        return row
    row.update(cells=len(grid.count), entries=len(grid.candidates), cell=grid.cell,
               longest=int(grid.count.max()))  # fmt: skip
    del grid
    row["gpu_ms"] = _median(gpu_only, repeats)

    def textures():  # what the renderer binds: the grid's own textures and the copies' data
        gpu_only().gl_textures(ctx)
        ctx.finish()

    row["gpu_textures_ms"] = _median(textures, repeats)
    row["gpu_readback_ms"] = _median(lambda: gpu_only().count, repeats)
    builder = grid_gpu._builder(ctx)
    builder.profile = {}
    gpu_only()
    row["passes_ms"] = {k: round(v * 1e3, 3) for k, v in builder.profile.items()}
    builder.profile = None
    return row


def run(out=print) -> dict:
    renderer = GLRenderer.shared()
    ctx = renderer.ctx
    software = grid_gpu._software(ctx)
    results = {"renderer": renderer.info["renderer"], "version": renderer.info["version"],
               "rows": []}  # fmt: skip
    for n in CPU_SIZES if software else GPU_SIZES:
        pos, rad = field(n)
        build_grid(pos[:100], rad[:100], 1.0, solid=True)  # imports, caches
        numpy_ms = _median(lambda p=pos, r=rad: build_grid(p, r, 1.0, solid=True),
                           1 if n >= 10**5 else 3)  # fmt: skip
        outers = ["numpy"] + ([] if software and n > BRUTE_LIMIT_CPU else ["gpu"])
        for outer in outers:
            row = measure(ctx, n, outer)
            row["numpy_ms"] = numpy_ms
            if "gpu_ms" in row:
                row["speedup"] = numpy_ms / row["gpu_ms"]
                row["speedup_readback"] = numpy_ms / row["gpu_readback_ms"]
            results["rows"].append(row)
            out(_line(row))
            save(results)  # what is done so far, should a later size run out of time
    return results


def _line(r: dict) -> str:
    if r.get("fallback"):
        return f"N={r['n']:>9,} outer={r['outer']:<5} fell back to the NumPy build"
    return (f"N={r['n']:>9,} outer={r['outer']:<5} numpy {r['numpy_ms']:9.1f} ms  gpu "
            f"{r['gpu_ms']:8.1f} ms (x{r['speedup']:.1f})  +data {r['gpu_textures_ms']:7.1f} ms  "
            f"+readback {r['gpu_readback_ms']:8.1f} "
            f"ms (x{r['speedup_readback']:.1f})")


def table(results: dict) -> str:
    lines = [f"# Grid build: NumPy vs compute shaders ({results['renderer']}, "
             f"{results['version']})", "",
             "| N | outer lists | NumPy ms | GPU ms | GPU + data texture ms | GPU + readback ms "
             "| NumPy / GPU | NumPy / (GPU + readback) | entries | slowest passes (ms, each "
             "alone) |", "|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in results["rows"]:
        if r.get("fallback"):
            lines.append(f"| {r['n']:,} | {r['outer']} | {r['numpy_ms']:.1f} | fell back | | | "
                         "| | | |")  # fmt: skip
            continue
        top = sorted(r["passes_ms"].items(), key=lambda kv: -kv[1])[:3]
        passes = ", ".join(f"{k} {v:.1f}" for k, v in top)
        lines.append(f"| {r['n']:,} | {'GPU brute force' if r['outer'] == 'gpu' else 'k-d tree'}"
                     f" | {r['numpy_ms']:.1f} | {r['gpu_ms']:.1f} | {r['gpu_textures_ms']:.1f} "
                     f"| {r['gpu_readback_ms']:.1f} "
                     f"| {r['speedup']:.1f} | {r['speedup_readback']:.1f} | {r['entries']:,} "
                     f"| {passes} |")  # fmt: skip
    return "\n".join(lines) + "\n"


def save(results: dict) -> None:
    name = machine(results)
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{name}-grid-build.json").write_text(json.dumps(results, indent=1))
    (RESULTS / f"{name}-grid-build.md").write_text(table(results))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m benchmarks.grid_build",
                                 description=__doc__.splitlines()[0])
    ap.parse_args(argv)  # no options: --help says what runs, rather than running it
    results = run()
    print(table(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
