"""Large scenes: frame and compile time against the number of instances, three peers in one run.

    python -m benchmarks.instances                 # GPU sizes: 1920x1080, N = 10 .. 10^6
    python -m benchmarks.instances --cpu           # llvmpipe: 640x360, N = 10 .. 10^4

The scene is a sphere field over a floor with one point light and every technique of the
chapter on (normals, diffuse, specular, soft shadows, AO, fog), at constant density: the spheres
fill the same slab whatever N is, their radius shrinking as N^(-1/3). Anti-aliasing, which is
not one of the six, is off but for the pruned_aa peer.
  pruned   sdfray's instances: the uniform grid of candidate lists (sdfray/grid.py), one cell's
           list visited per distance evaluation, nearest first, until no copy can win
  pruned_aa  the same with the library's default anti-aliasing (aa 2: 2x2 samples at edges)
  bvh      the BVH that instance sets used before the grid (benchmarks/instances_bvh.py),
           searched per distance evaluation
  brute    the same data texture, every copy visited (no pruning)
  inline   the expression path: a union of N translated spheres (only where it compiles in
           reasonable time)
Frame time is the median GPU time of the compute shader (GL timer queries on NVIDIA, the wall
clock around glFinish on llvmpipe); compile time is the wall time of the first build and draw
less one frame's time (drivers may compile at the first dispatch; first_frame_s keeps the whole);
build is the grid's (or the BVH's) build and the lowering. PSNR is each peer's picture against
the pruned one.
Writes benchmarks/results/<machine>-instances.{json,md}, and a plot in docs/images/ where
matplotlib is installed.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np

# honest compile times: no driver shader caches between runs (the pruned shader is the same
# for every N, so a cache would time only the first)
os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
os.environ.setdefault("__GL_SHADER_DISK_CACHE", "0")

import sdfray as sr
from sdfray import codegen
from sdfray.bench import time_gl
from sdfray.render.gl import GLRenderer

from . import instances_bvh

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
IMAGES = ROOT / "docs" / "images"
SLAB = (12.0, 1.5, 12.0)  # the field's extent (x, y, z); the floor is at y = 0
FILL = 0.15  # fraction of the slab's volume inside spheres


def field(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-0.5, 0.5, (n, 3)) * SLAB + (0.0, SLAB[1] / 2 + 0.05, 0.0)
    r = (FILL * np.prod(SLAB) / n * 3 / (4 * np.pi)) ** (1 / 3)
    return pos, np.full(n, r)


def scene_of(tree, aa: int = 1) -> sr.Scene:
    """The benchmark's scene: the six techniques of the chapter on, anti-aliasing off (aa 1)
    unless asked for (the library's default is aa 2 at edges: the pruned_aa peer)."""
    return sr.Scene(tree | sr.plane(y=0).material(color="#b0b0b0"),
                    camera=sr.Camera(position=(0, 7, 13), target=(0, 0.5, 0), fov=50),
                    lights=[sr.PointLight(position=(6, 10, 6), intensity=1.2)],
                    fog=sr.Fog(0.02, (0.7, 0.75, 0.8)), shading=sr.Shading(aa=aa))  # fmt: skip


BRUTE_SEARCH = """vec2 sceneInstances0(vec3 p) {
    vec2 best = vec2(1e30, 0.0);
    for (int slot = ZERO; slot < BRUTE_COUNT; slot++) {
        vec4 a = fetchTexel(u_inst0Data, 2 * slot);
        vec4 b = fetchTexel(u_inst0Data, 2 * slot + 1);
        vec2 d = instanceShape0(instanceLocal(a, b, p));
        float dist = max(d.x * a.w, length(p - a.xyz) - a.w * u_inst0Radius);
        if (dist < best.x) best = vec2(dist, b.w < 0.0 ? d.y : b.w);
    }
    return best;
}
"""


# a peer's soft shadows read its own search: the step and the penumbra are both the distance
SHADOW_FROM_SEARCH = """vec2 sceneInstancesShadow0(vec3 p, float limit) {
    float d = sceneInstances0(p).x;
    return vec2(d, d);
}
"""


def with_search(compiled: codegen.CompiledScene, search: str) -> codegen.CompiledScene:
    """The scene's code with instance set 0's grid search, for the march and for the soft
    shadows, replaced by `search` (GLSL defining sceneInstances0)."""
    glsl = compiled.glsl
    for name in ("sceneInstances0(vec3 p)", "sceneInstancesShadow0(vec3 p, float limit)"):
        pattern = r"vec2 " + re.escape(name) + r" \{.*?\n\}\n"
        assert re.search(pattern, glsl, re.S), name
        glsl = re.sub(pattern, "", glsl, count=1, flags=re.S)
    shape = re.search(r"vec2 instanceShape0\(vec3 p\) \{.*?\n\}\n", glsl, re.S).group(0)
    glsl = glsl.replace(shape, shape + "\n" + search + "\n" + SHADOW_FROM_SEARCH)
    return codegen.CompiledScene(glsl, compiled.materials, compiled.params, compiled.program)


def brute(compiled: codegen.CompiledScene, n: int) -> codegen.CompiledScene:
    """The same scene with the grid's search replaced by a visit of every slot."""
    return with_search(compiled, f"const int BRUTE_COUNT = {n};\n" + BRUTE_SEARCH)


def measure(r: GLRenderer, scene, compiled, size, repeats, bvh=None) -> dict:
    w, h = size
    t0 = time.perf_counter()
    frame = r.prepare(scene, w, h, mode="compute", compiled=compiled)
    textures = [] if bvh is None else instances_bvh.bind(r, frame.prog, bvh)
    frame.draw(0)
    r.ctx.finish()
    first_frame_s = time.perf_counter() - t0
    times = [time_gl(r.ctx, lambda: frame.draw(0)) for _ in range(repeats)] or [1.0]
    # a frame of several seconds can make the driver's timer query read 0: no number then
    ms = statistics.median(times) if min(times) > 0 else None
    image = frame.read(0)[:, :, :3].copy()
    for t in textures:
        t.release()
    # a driver may finish compiling at the first dispatch: compile time is the time to the
    # first frame less one frame's time (at 10^4 copies on llvmpipe that frame is 2 s of it)
    compile_s = max(0.0, first_frame_s - (ms or 0.0) / 1e3) if repeats else first_frame_s
    return {"ms": ms, "compile_s": compile_s, "first_frame_s": first_frame_s, "image": image}


def run(ns, size, inline_max, brute_max, bvh_max, repeats, save=None) -> dict:
    """save(results) is called after each N: a run cut short keeps what it measured."""
    r = GLRenderer.shared()
    out = {"renderer": r.info["renderer"], "version": r.info["version"], "size": list(size),
           "runs": []}  # fmt: skip
    print(f"{out['renderer']}  {size[0]}x{size[1]}", flush=True)
    for n in ns:
        pos, rad = field(n)
        t0 = time.perf_counter()
        scene = scene_of(sr.spheres(pos, rad, inline=False))  # the data path, whatever N
        compiled = codegen.compile_sdf(scene.sdf)
        build_s = time.perf_counter() - t0
        (grid,) = [s.grid for s in compiled.program.instances]
        peers = {"pruned": (scene, compiled, None),
                 "pruned_aa": (scene_of(sr.spheres(pos, rad, inline=False), aa=2), None, None)}
        bvh_build = None
        if n <= bvh_max:
            t0 = time.perf_counter()
            tree = instances_bvh.build_bvh(grid.positions, grid.scales, 1.0)
            bvh_build = time.perf_counter() - t0
            peers["bvh"] = (scene, instances_bvh.compiled_with_bvh(compiled), tree)
        if n <= brute_max:
            peers["brute"] = (scene, brute(compiled, n), None)
        if n <= inline_max:
            tree = sr.union(*[sr.sphere(float(rr)).translate(tuple(map(float, p)))
                              for p, rr in zip(pos, rad)]) if n > 1 else sr.sphere(float(rad[0]))
            inline = scene_of(tree)
            peers["inline"] = (inline, codegen.compile_sdf(inline.sdf), None)
        images = {}
        for peer, (s, c, tree) in peers.items():
            m = measure(r, s, c, size, repeats, tree)
            images[peer] = m.pop("image")
            row = {"n": n, "peer": peer, **m,
                   "scene_build_s": {"pruned": build_s, "bvh": bvh_build}.get(peer)}
            if peer == "pruned":
                row["grid"] = {"dims": list(grid.dims), "cell": grid.cell,
                               "margin": grid.margin, "entries": int(grid.count.sum()),
                               "longest": int(grid.count.max())}  # fmt: skip
            if peer != "pruned":
                row["psnr_vs_pruned"] = _psnr(images["pruned"], images[peer])
            out["runs"].append(row)
            extra = f"  [{row['psnr_vs_pruned']:.1f} dB]" if "psnr_vs_pruned" in row else ""
            ms = "timer failed" if m["ms"] is None else f"{m['ms']:.2f} ms"
            print(f"  N={n:>8}  {peer:<7} {ms:>13}  compile {m['compile_s']:6.2f} s{extra}",
                  flush=True)  # fmt: skip
        if n == ns[-1] or n == 10_000:
            out.setdefault("pictures", {})[n] = images["pruned"]
        if save is not None:
            save(out)
    return out


def _psnr(a, b) -> float:
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse))


def table(results) -> str:
    lines = [f"# Instances: {results['renderer']}", "",
             f"{results['version']}; {results['size'][0]}x{results['size'][1]}, sphere field, "
             "all six techniques on, no anti-aliasing (pruned, aa 2: the library's default "
             "anti-aliasing too); ms of GPU time per frame (compile s)", "",
             "| N | pruned (grid) | pruned, aa 2 | BVH | brute force | inline | "
             "grid build + lowering | BVH build | PSNR of inline against pruned |",
             "|---|---|---|---|---|---|---|---|---|"]
    by = {(x["n"], x["peer"]): x for x in results["runs"]}
    for n in sorted({x["n"] for x in results["runs"]}):
        cells = []
        for peer in ("pruned", "pruned_aa", "bvh", "brute", "inline"):
            x = by.get((n, peer))
            if x is None:
                cells.append("–")
            else:
                ms = "timer failed" if x["ms"] is None else f"{x['ms']:.2f}"
                cells.append(f"{ms} ({x['compile_s']:.2f} s)")
        cells.append(f"{by[(n, 'pruned')]['scene_build_s'] * 1e3:.0f} ms")
        bvh = by.get((n, "bvh"))
        cells.append("–" if bvh is None else f"{bvh['scene_build_s'] * 1e3:.0f} ms")
        inline = by.get((n, "inline"))
        cells.append("–" if inline is None else f"{inline['psnr_vs_pruned']:.1f} dB")
        lines.append(f"| {n:,} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def plot(results, name) -> None:
    try:
        import matplotlib
    except ImportError:
        return
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for peer in ("pruned", "pruned_aa", "bvh", "brute", "inline"):
        pts = [(x["n"], x["ms"], x["compile_s"]) for x in results["runs"]
               if x["peer"] == peer and x["ms"] is not None]  # fmt: skip
        if pts:
            ns, ms, cs = zip(*pts)
            axes[0].plot(ns, ms, marker="o", label=peer)
            axes[1].plot(ns, cs, marker="o", label=peer)
    axes[0].set(xscale="log", yscale="log", xlabel="instances", ylabel="ms per frame",
                title=f"frame time, {results['size'][0]}x{results['size'][1]}")
    axes[1].set(xscale="log", yscale="log", xlabel="instances", ylabel="s",
                title="compile time (first frame less a frame)")
    for ax in axes:
        ax.legend(fontsize=8)
    fig.suptitle(results["renderer"], fontsize=9)
    fig.tight_layout()
    IMAGES.mkdir(parents=True, exist_ok=True)
    fig.savefig(IMAGES / f"instances-{name}.png", dpi=90)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cpu", action="store_true",
                    help="llvmpipe sizes: 640x360, N <= 10^4 (BVH <= 10^3, inline <= 100, brute "
                         "<= 10)")
    ap.add_argument("--repeats", type=int, default=None,
                    help="frames timed per cell (default 5 on a GPU, 2 with --cpu)")
    ap.add_argument("--report", metavar="JSON", help="rewrite the table and plot of a results file")
    args = ap.parse_args(argv)
    if args.report:
        path = Path(args.report)
        results = json.loads(path.read_text())
        path.with_suffix(".md").write_text(table(results))
        plot(results, path.stem.removesuffix("-instances"))
        print(table(results))
        return 0
    if args.cpu:
        results = run([10, 100, 1000, 10_000], (640, 360), 100, 10, 1000,
                      args.repeats or 2, save)  # fmt: skip
    else:
        results = run([10, 100, 1000, 10_000, 100_000, 1_000_000], (1920, 1080), 1000, 10_000,
                      1_000_000, args.repeats or 5, save)  # fmt: skip
    plot(results, machine(results))
    print(table(results))
    return 0


def machine(results) -> str:
    name = re.sub(r"[^a-z0-9]+", "-", results["renderer"].lower().split("/")[0]).strip("-")
    return "cpu-llvmpipe-2core" if "llvmpipe" in name else name


def save(results) -> None:
    """Write the results so far: json, table, the pictures of the pruned path."""
    from PIL import Image

    name = machine(results)
    RESULTS.mkdir(parents=True, exist_ok=True)
    for n, picture in results.get("pictures", {}).items():
        Image.fromarray(picture).save(RESULTS / f"{name}-instances-{n}.png")
    plain = {k: v for k, v in results.items() if k != "pictures"}
    (RESULTS / f"{name}-instances.json").write_text(json.dumps(plain, indent=1))
    (RESULTS / f"{name}-instances.md").write_text(table(results))


if __name__ == "__main__":
    sys.exit(main())
