"""What a scene's size costs the GL compiler: N different spheres (no instance set), rendered
once at 64x36 in a fresh process, for the budget in sdfray/program.py (MAX_SHADER_STEPS).
Reports the program's steps, the wall time (compile included) and the process's peak memory,
and the NumPy twin's for the largest as the peer that needs no compiler.

    python3 benchmarks/shader_budget.py [--counts 250,500,1000] [--numpy] [--beyond-budget]

Writes benchmarks/results/<machine>-shader-budget.md and .json."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = """\
import sdfray as sr
scene = sr.Scene(sr.union(*[sr.sphere(0.02 + 0.0001 * i)
                           .translate(x=(i % 50) * 0.05 - 1.25, y=(i // 50) * 0.05 - 1)
                           for i in range({n})]))
"""


def steps_of(n: int) -> int:
    sys.path.insert(0, str(ROOT))
    import sdfray as sr
    from sdfray.program import lower

    shapes = [sr.sphere(0.02 + 0.0001 * i).translate(x=(i % 50) * 0.05 - 1.25,
                                                     y=(i // 50) * 0.05 - 1) for i in range(n)]
    return len(lower(sr.union(*shapes)).sdf.steps)


def run_one(n: int, backend: str, folder: Path, budget: int) -> dict:
    scene = folder / f"spheres{n}.py"
    scene.write_text(SCENE.format(n=n))
    code = ("import resource, sys, time; import sdfray.program as pg; "
            f"pg.MAX_SHADER_STEPS = {budget}; "
            "from sdfray.cli import main; t = time.perf_counter(); "
            "rc = main(sys.argv[1:]); "
            "print('RESULT', rc, time.perf_counter() - t, "
            "resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, flush=True)")
    res = subprocess.run([sys.executable, "-c", code, "render", str(scene), "--size", "64x36",
                          "-q", "--backend", backend, "-o", str(folder / "out.png"),
                          "--set", "shading.max_steps=256"],
                         capture_output=True, text=True, cwd=ROOT)
    line = next((x for x in res.stdout.splitlines() if x.startswith("RESULT")), None)
    if line is None:
        return {"n": n, "backend": backend, "exit": res.returncode, "error": res.stderr[-300:]}
    _, rc, seconds, rss = line.split()
    return {"n": n, "backend": backend, "exit": int(rc), "seconds": float(seconds),
            "peak_mb": int(rss) / 1024, "error": res.stderr.strip()[-300:] or None}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", default="250,500,1000")
    ap.add_argument("--numpy", action="store_true", help="also the NumPy twin, largest count")
    ap.add_argument("--machine", default=None, help="results file prefix (default: from GL)")
    ap.add_argument("--beyond-budget", action="store_true",
                    help="lift sdfray's budget (program.MAX_SHADER_STEPS) in the measured "
                         "process, to see what a larger shader costs this GL compiler")
    args = ap.parse_args()
    counts = [int(c) for c in args.counts.split(",")]
    sys.path.insert(0, str(ROOT))
    from sdfray.render.gl import GLRenderer

    gl = GLRenderer.shared().info
    slug = "-".join(gl["renderer"].lower().replace("/", " ").split()[:4])
    machine = args.machine or (f"cpu-llvmpipe-{os.cpu_count()}core" if "llvmpipe" in slug
                               else slug)
    load_before = os.getloadavg()[0]
    from sdfray.program import MAX_SHADER_STEPS

    budget = 10**9 if args.beyond_budget else MAX_SHADER_STEPS
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in counts:
            t0 = time.perf_counter()
            row = run_one(n, "gl", Path(tmp), budget)
            row["steps"] = steps_of(n)
            rows.append(row)
            print(row, f"({time.perf_counter() - t0:.0f} s)", flush=True)
        if args.numpy:
            row = run_one(max(counts), "numpy", Path(tmp), budget)
            row["steps"] = steps_of(max(counts))
            rows.append(row)
            print(row, flush=True)
    out = ROOT / "benchmarks" / "results" / f"{machine}-shader-budget"
    load = (load_before, os.getloadavg()[0])
    out.with_suffix(".json").write_text(json.dumps({"renderer": gl["renderer"], "load": load,
                                                    "rows": rows}, indent=1) + "\n")
    lines = [f"# Shader budget: N different spheres at 64x36 ({gl['renderer']})", "",
             f"One fresh process per row (compile included). Load average {load[0]:.1f} before, "
             f"{load[1]:.1f} after ({os.cpu_count()} cores): on a shared machine the seconds "
             f"are upper bounds; the peak memory is the figure the budget rests on.", "",
             "| spheres | steps | backend | exit | seconds | peak memory (MB) |",
             "|---:|---:|---|---:|---:|---:|"]
    for r in rows:
        nan = float("nan")
        lines.append(f"| {r['n']} | {r['steps']} | {r['backend']} | {r['exit']} | "
                     f"{r.get('seconds', nan):.1f} | {r.get('peak_mb', nan):.0f} |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md")


if __name__ == "__main__":
    main()
