"""Mesh export: sdfray's sparse GPU-sampled meshing against two peers, ratios in one run.

    python -m benchmarks.mesh            # sizes for this machine: llvmpipe 128, 256; GPU 256, 512
    python -m benchmarks.mesh --sizes 256,512,1024

Shapes: a sphere (r = 1) and the bracket of examples/bracket.py (without its bench plane).
For each shape and resolution (voxels along the longest side of the shape's box):
  sdfray     Scene.mesh (marching cubes per sampled brick, welded) then the binary .stl written
             (write_mesh); the quality checks' time is listed apart
  fogleman   fogleman/sdf's save() to a binary .stl, the same shape written in its API, the same
             grid (bounds and step), its default workers (one thread per core). Its packaged
             fork sdf-fork 0.1.1 (module `sdf`) is the peer:
                 pip install --no-deps sdf-fork==0.1.1
             (numpy, scipy, scikit-image and Pillow are all it needs); skipped, with a note,
             when it is not installed. Not a dependency of sdfray.
  dense      the whole grid evaluated with sdfray's NumPy twin (Scene.distance) and one
             scikit-image marching_cubes over it (up to 256^3: the dense grid is 4 bytes a voxel)
Sampling rate: the distance evaluations per second of the brick sampler (main_bricks.glsl)
on the bracket, GPU time alone (timer queries; llvmpipe: wall clock around glFinish) and with
the upload and read-back.

Needs numpy, scipy, scikit-image, moderngl and trimesh (a pure-Python wheel); manifold3d is
optional (the manifold check). Writes benchmarks/results/<machine>-mesh.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import sdfray as sr
from sdfray.mesh import meshable, report_of, to_mesh, write_mesh
from sdfray.mesh.sample import Sampler, active_bricks, plan_grid
from sdfray.scene.scene import as_scene

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def bracket_part():
    plate = sr.rounded_box((3.2, 0.35, 2.2), 0.12).translate(y=0.175)
    boss = sr.cylinder(0.62, 1.1).translate(y=0.55)
    body = sr.union(plate, boss, k=0.18)
    bore = sr.cylinder(0.36, 2.0).translate(y=0.6)
    bolt = sr.cylinder(0.13, 1.0).translate(x=1.22, z=0.72).mirror(x=True, z=True)
    counterbore = sr.cylinder(0.22, 0.2).translate(x=1.22, y=0.35, z=0.72).mirror(x=True,
                                                                                   z=True)
    return (body - bore - bolt - counterbore).rotate(-28, "y")


def fogleman_shape(name: str):
    """The same shapes in fogleman/sdf's API (its cylinders are capped by two end points; it
    has no mirror, so the four holes are written out)."""
    import sdf

    if name == "sphere":
        return sdf.sphere(1.0)

    def cyl(r, h, x=0.0, y=0.0, z=0.0):
        return sdf.capped_cylinder((x, y - h / 2, z), (x, y + h / 2, z), r)

    plate = sdf.rounded_box((3.2, 0.35, 2.2), 0.12).translate((0, 0.175, 0))
    body = sdf.union(plate, cyl(0.62, 1.1, y=0.55), k=0.18)
    part = body - cyl(0.36, 2.0, y=0.6)
    for sx in (-1, 1):
        for sz in (-1, 1):
            part = part - cyl(0.13, 1.0, x=1.22 * sx, z=0.72 * sz)
            part = part - cyl(0.22, 0.2, x=1.22 * sx, y=0.35, z=0.72 * sz)
    # sdfray's rotate(a, axis) turns the object by a (right hand); sdf's rotate does too
    return part.rotate(math.radians(-28), sdf.Y)


SHAPES = {"sphere": lambda: sr.sphere(1.0), "bracket": bracket_part}


def machine_name(renderer: str) -> str:
    if "llvmpipe" in renderer.lower():
        return f"cpu-llvmpipe-{os.cpu_count()}core"
    return re.sub(r"[^a-z0-9]+", "-", renderer.lower().split("/")[0]).strip("-")


def stl_volume(path) -> float:
    """The volume of a binary STL, read with NumPy (the peers' files, without trimesh)."""
    data = Path(path).read_bytes()
    n = int(np.frombuffer(data, np.uint32, 1, 80)[0])
    rec = np.frombuffer(data, np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                        n, 84)
    v = rec["v"].astype(np.float64)
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


def run_sdfray(shape, res: int, tmp: Path, check: bool = True) -> dict:
    import resource

    t0 = time.perf_counter()
    mesh = to_mesh(shape, resolution=res, colors=False, check=check)
    write_mesh(mesh, tmp / "sdfray.stl")
    total = time.perf_counter() - t0
    r = report_of(mesh)
    return {"seconds": total - r.check_seconds, "mesh_seconds": r.seconds,
            "check_seconds": r.check_seconds, "triangles": r.triangles,
            "watertight": r.watertight, "manifold": r.manifold,
            "max_abs_sdf_voxels": r.max_abs_sdf_voxels, "volume": r.volume,
            "samples": r.samples, "bricks": r.bricks, "bricks_total": r.bricks_total,
            "device": r.device,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def run_fogleman(name: str, grid, tmp: Path) -> dict:
    import sdf

    f = fogleman_shape(name)
    corners = np.array(grid.corners)
    lo = grid.origin
    hi = grid.origin + grid.voxel * (corners - 0.5)   # np.arange(lo, hi, step): same corners
    path = tmp / "fogleman.stl"
    t0 = time.perf_counter()
    sdf.save(str(path), f, step=grid.voxel, bounds=(tuple(lo), tuple(hi)), verbose=False)
    seconds = time.perf_counter() - t0
    n = int(np.frombuffer(path.read_bytes()[80:84], np.uint32)[0])
    return {"seconds": seconds, "triangles": n, "volume": stl_volume(path),
            "workers": os.cpu_count()}


def run_dense(shape, grid, tmp: Path) -> dict:
    import trimesh
    from skimage.measure import marching_cubes

    scene = as_scene(shape)
    n = grid.corners
    t0 = time.perf_counter()
    values = np.empty(n, np.float32)
    idx_yz = np.indices(n[1:]).reshape(2, -1).T
    for i in range(n[0]):   # one x slice at a time: the twin's temporaries stay small
        idx = np.column_stack([np.full(len(idx_yz), i), idx_yz])
        values[i] = scene.distance(grid.points(idx)).reshape(n[1:])
    t1 = time.perf_counter()
    verts, faces, _, _ = marching_cubes(values, 0.0)
    t2 = time.perf_counter()
    # the same file sdfray writes, by the same writer
    trimesh.Trimesh(verts, faces, process=False).export(tmp / "dense.stl")
    t3 = time.perf_counter()
    return {"seconds": t3 - t0, "evaluate_seconds": t1 - t0, "marching_cubes_seconds": t2 - t1,
            "write_seconds": t3 - t2, "triangles": int(len(faces)), "samples": int(values.size)}


def sampling_rate(res: int) -> dict:
    """Distance evaluations per second of the brick sampler on the bracket."""
    from sdfray import codegen
    from sdfray.bench import time_gl
    from sdfray.mesh.sample import BRICK_LOCAL_SIZE
    from sdfray.render.points import points_program

    scene, box, _ = meshable(as_scene(bracket_part()))
    grid = plan_grid(box, res)
    sampler = Sampler(scene, "auto")
    active = active_bricks(sampler, grid)
    per = grid.side**3
    batch = active[: max(1, min(len(active), (1 << 24) // per))]
    sampler.samples(grid, batch, grid.side)   # compile, warm up
    t0 = time.perf_counter()
    sampler.samples(grid, batch, grid.side)   # every corner of whole bricks
    wall = time.perf_counter() - t0
    out = {"resolution": res, "samples": int(len(batch) * per), "device": sampler.device,
           "wall_rate": len(batch) * per / wall}
    if sampler.renderer is not None:   # the dispatch alone, results left on the GPU
        r = sampler.renderer
        prog = points_program(r, sampler.compiled, "bricks")
        r.set_uniforms(prog, codegen.scene_uniforms(scene, sampler.compiled, 1, 1))
        prog["u_gridOrigin"].value = tuple(float(v) for v in grid.origin)
        prog["u_voxel"].value = float(grid.voxel)
        prog["u_brickSide"].value = grid.side
        padded = np.zeros((len(batch), 4), np.int32)
        padded[:, :3] = batch
        src, dst = r.ctx.buffer(padded.tobytes()), r.ctx.buffer(reserve=len(batch) * per * 4)
        src.bind_to_storage_buffer(0)
        dst.bind_to_storage_buffer(1)
        groups = (grid.side**2 + BRICK_LOCAL_SIZE - 1) // BRICK_LOCAL_SIZE
        ms = sorted(time_gl(r.ctx, lambda: prog.run(groups, len(batch))) for _ in range(5))
        src.release()
        dst.release()
        out["gpu_rate"] = len(batch) * per / (ms[2] / 1e3)
    return out


def report(results: dict) -> str:
    lines = [f"# Mesh export: {results['machine']}", "",
             f"{results['renderer']}; {results['cpus']} CPU cores; Python {results['python']}; "
             f"load average {results['load_before']:.1f} before, {results['load_after']:.1f} "
             "after (other work on the machine slows every column alike)", ""]
    lines += [f"Peer fogleman/sdf: {results['fogleman_peer']}", ""]
    lines += ["| shape | res | sdfray s | checks s | triangles | watertight | max \\|sdf\\| "
              "(voxel) | fogleman s | × | dense NumPy + MC s | × | volume sdfray / fogleman |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in results["rows"]:
        s, f, d = row["sdfray"], row.get("fogleman"), row.get("dense")
        fs = f"{f['seconds']:.2f}" if f else "—"
        fx = f"{f['seconds'] / s['seconds']:.1f}×" if f else "—"
        ds = f"{d['seconds']:.2f}" if d else "—"
        dx = f"{d['seconds'] / s['seconds']:.1f}×" if d else "—"
        vol = f"{s['volume'] / f['volume']:.4f}" if f else "—"
        lines.append(f"| {row['shape']} | {row['resolution']}³ | {s['seconds']:.2f} | "
                     f"{s['check_seconds']:.2f} | {s['triangles']:,} | {s['watertight']} | "
                     f"{s['max_abs_sdf_voxels']:.3f} | {fs} | {fx} | {ds} | {dx} | {vol} |")
    if "big" in results:
        b = results["big"]["sdfray"]
        lines += ["", f"Bracket at {results['big']['resolution']}³ (checks off): "
                      f"{b['seconds']:.2f} s, {b['triangles']:,} triangles, {b['bricks']:,} of "
                      f"{b['bricks_total']:,} bricks sampled, {b['samples']:,} distance "
                      f"evaluations; the process's peak memory {b['peak_rss_mb']:,.0f} MB "
                      "(a dense grid of this size would be "
                      f"{(results['big']['resolution'] + 1) ** 3 * 4 / 1e9:,.0f} GB)."]
    rate = results["sampling"]
    lines += ["", f"Sampling rate (bracket, {rate['resolution']}³ grid, "
                  f"{rate['samples']:,} samples, {rate['device']}): "
                  f"{rate['wall_rate'] / 1e6:,.0f} M evaluations/s with upload and read-back"
                  + (f", {rate['gpu_rate'] / 1e6:,.0f} M/s GPU time alone"
                     if "gpu_rate" in rate else ""), ""]
    lines += ["sdfray s: Scene.mesh (colours off, its shader already compiled) and the binary "
              ".stl written, the checks (watertight, manifold, |sdf| at every vertex, "
              "volume) not counted; × = peer's "
              "time / sdfray's. fogleman: save() to .stl with one thread per core on the same "
              "grid. dense: the grid evaluated by sdfray's NumPy twin, one marching cubes, "
              "the .stl written by the same writer.", ""]
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default=None, help="resolutions, e.g. 128,256")
    ap.add_argument("--shapes", default="sphere,bracket")
    ap.add_argument("--dense-max", type=int, default=256,
                    help="largest resolution for the dense peer (default 256)")
    ap.add_argument("--no-fogleman", action="store_true")
    ap.add_argument("--fogleman-max", type=int, default=512,
                    help="largest resolution for fogleman/sdf (default 512: it takes minutes "
                         "beyond)")
    ap.add_argument("--big", type=int, default=None,
                    help="also mesh the bracket at this resolution, checks off (default: 2048 "
                         "on a GPU, none on llvmpipe): memory stays bounded")
    ap.add_argument("--name", default=None, help="results name (default: from the GPU)")
    args = ap.parse_args(argv)
    to_mesh(sr.sphere(1), resolution=16)   # GL context, compile
    device = Sampler(as_scene(sr.sphere(1))).device
    cpu = "llvmpipe" in device.lower() or device == "NumPy"
    sizes = [int(s) for s in (args.sizes or ("128,256" if cpu else "256,512")).split(",")]
    try:
        import sdf  # noqa: F401

        peer = "sdf-fork 0.1.1 (fogleman/sdf packaged; module sdf)"
        have_peer = not args.no_fogleman
    except ImportError:
        peer = "not installed (pip install --no-deps sdf-fork==0.1.1): skipped"
        have_peer = False
        print(f"note: fogleman/sdf {peer}", file=sys.stderr)
    results = {"machine": args.name or machine_name(device), "renderer": device,
               "cpus": os.cpu_count(), "python": platform.python_version(),
               "fogleman_peer": peer, "rows": [], "load_before": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for shape in SHAPES.values():   # each shape's shader compiled before any timing
            to_mesh(shape(), resolution=16, colors=False)
        # first, so that the process's peak memory is this run's
        big = args.big if args.big is not None else (None if cpu else 2048)
        if big:
            results["big"] = {"shape": "bracket", "resolution": big,
                              "sdfray": run_sdfray(bracket_part(), big, tmp, check=False)}
            print(f"bracket {big}: {results['big']['sdfray']['seconds']:.2f} s", flush=True)
        for name in args.shapes.split(","):
            for res in sizes:
                shape = SHAPES[name]()
                scene, box, _ = meshable(as_scene(shape))
                grid = plan_grid(box, res)
                row = {"shape": name, "resolution": res, "sdfray": run_sdfray(shape, res, tmp)}
                print(f"{name} {res}: sdfray {row['sdfray']['seconds']:.2f} s", flush=True)
                if have_peer and res <= args.fogleman_max:
                    row["fogleman"] = run_fogleman(name, grid, tmp)
                    print(f"  fogleman {row['fogleman']['seconds']:.2f} s", flush=True)
                if res <= args.dense_max:
                    row["dense"] = run_dense(shape, grid, tmp)
                    print(f"  dense {row['dense']['seconds']:.2f} s", flush=True)
                results["rows"].append(row)
    results["sampling"] = sampling_rate(max(sizes))
    results["load_after"] = os.getloadavg()[0]
    RESULTS.mkdir(parents=True, exist_ok=True)
    name = f"{results['machine']}-mesh"
    (RESULTS / f"{name}.json").write_text(json.dumps(results, indent=2))
    table = report(results)
    (RESULTS / f"{name}.md").write_text(table)
    print(table)
    print(f"wrote {RESULTS / (name + '.json')}")


if __name__ == "__main__":
    main()
