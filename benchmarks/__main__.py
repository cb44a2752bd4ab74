"""Benchmarks: sdfray against the hand-written chapter shader and the Python alternatives.

    python -m benchmarks            # quick: default scene, sdfray GL, 3 sizes
    python -m benchmarks --full     # every peer, size, cost-growth series and counted work;
                                    # writes benchmarks/results/<machine>.json and .md and
                                    # the plots in docs/images/

Every peer runs in its own process (benchmarks/peer.py). Times are medians over repeats after
a warm-up; GPU work is timed with GL timer queries on NVIDIA and with the wall clock around
glFinish on llvmpipe. This is not a test: nothing here asserts.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from sdfray.progress import progress_bar

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
IMAGES = ROOT / "docs" / "images"
SIZES = ("640x360", "1920x1080", "3840x2160")
GL_PEERS = (
    "sdfray-compute",
    "sdfray-compute-baked",
    "sdfray-fragment",
    "hand-compute",
    "hand-fragment",
)
CPU_PEERS = ("numpy", "numba", "sdfray-numpy")
# FP32 rates (FMA = 2 flops), NVIDIA's datasheets: H100 SXM 67 TFLOP/s, H100 PCIe 51, H200 67.
FP32_TFLOPS = {"H100 PCIe": 51.0, "H100": 67.0, "H200": 67.0}
# flops of one evaluation of the chapter sceneSDF, counted by hand from its GLSL (plane 6,
# unit sphere 7, translated box 22, translated small sphere 10, three unions 3, the point
# ro + rd*t 6): see README "Performance".
CHAPTER_FLOPS_PER_EVAL = 54


def run_peer(peer, size, scene="chapter", repeats=10, max_steps=None, image=None):
    cmd = [
        sys.executable,
        "-m",
        "benchmarks.peer",
        peer,
        size,
        "--scene",
        scene,
        "--repeats",
        str(repeats),
    ]
    if max_steps:
        cmd += ["--max-steps", str(max_steps)]
    if image:
        cmd += ["--image", str(image)]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        print(f"  {peer} {size}: failed: {p.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
        return None
    return json.loads(p.stdout.strip().splitlines()[-1])


def psnr(a, b):
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse))


def machine_name(renderer: str) -> str:
    if "llvmpipe" in renderer.lower():
        return f"cpu-llvmpipe-{os.cpu_count()}core"
    return re.sub(r"[^a-z0-9]+", "-", renderer.lower().split("/")[0]).strip("-")


def fp32_rate(renderer: str):
    for key in ("H100 PCIe", "H100", "H200"):
        if key in renderer:
            return key, FP32_TFLOPS[key]
    return None, None


def fmt_ms(x):
    return f"{x:.2f}" if x < 100 else f"{x:.0f}"


def quick(args):
    print("sdfray bench: default scene, median of GPU/render time (ms)")
    print(f"{'size':>10} {'compute':>10} {'fragment':>10} {'to host':>9}")
    sizes, peers = ("640x360", "1280x720", "1920x1080"), ("sdfray-compute", "sdfray-fragment")
    renderer = "? (every run failed)"
    with progress_bar("benchmarks", len(sizes) * len(peers), unit="run") as bar:
        for size in sizes:
            row = []
            for p in peers:
                row.append(run_peer(p, size, "default", args.repeats))
                bar.update()
            if None in row:
                continue
            renderer = row[0]["renderer"]
            bar.write(  # above the bar, on stdout
                f"{size:>10} {fmt_ms(row[0]['render_ms']['median']):>10} "
                f"{fmt_ms(row[1]['render_ms']['median']):>10} "
                f"{fmt_ms(row[0]['to_host_ms']['median']):>9}"
            )
    print(f"renderer: {renderer}")


def run_peers(args, sizes, peers, tmp: Path) -> list:
    """Every peer on the chapter scene and sdfray on the default scene, at every size; the
    chapter pictures are saved under tmp for the comparison with the hand-written shader."""
    default_peers = [
        p for p in ("sdfray-compute", "sdfray-fragment") if not args.peers or p in args.peers
    ]
    jobs = []
    for size in sizes:
        pixels = np.prod([int(v) for v in size.split("x")])
        jobs += [
            (size, p, "chapter")
            for p in peers
            if p not in CPU_PEERS or pixels <= args.cpu_max_pixels
        ]
        jobs += [(size, p, "default") for p in default_peers]
    runs = []
    with progress_bar("benchmarks", len(jobs), unit="run") as bar:
        for size, peer, scene in jobs:
            reps = max(1, args.repeats // 5) if peer in CPU_PEERS else args.repeats
            img = tmp / f"{peer}-{size}.npy" if scene == "chapter" else None
            r = run_peer(peer, size, scene, reps, image=img)
            bar.update()
            if r:
                if img:
                    r["image"] = str(img)
                runs.append(r)
                ms = fmt_ms(r["render_ms"]["median"])
                bar.write(f"  {scene} {size:>10} {peer:>16}: {ms} ms")  # above the bar
    return runs


def full(args):
    results = {
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "runs": [],
        "growth": {},
        "counted": {},
    }
    tmp = Path(tempfile.mkdtemp(prefix="sdfray-bench-"))
    sizes = args.sizes or SIZES
    peers = [p for p in GL_PEERS + CPU_PEERS if not args.peers or p in args.peers]
    results["runs"] += run_peers(args, sizes, peers, tmp)
    # every peer's picture against the hand-written compute shader's
    for r in results["runs"]:
        ref = tmp / f"hand-compute-{r['size']}.npy"
        if "image" in r and ref.exists():
            a, b = np.load(r.pop("image")), np.load(ref)
            r["vs_hand"] = {
                "mean_abs": float(np.abs(a.astype(int) - b).mean()),
                "psnr_db": psnr(a, b),
            }
        r.pop("image", None)
    renderer = next((r["renderer"] for r in results["runs"] if r["renderer"] != "cpu"), "?")
    results["renderer"] = renderer
    # cost growth
    growth_size = "640x360"
    results["growth"]["primitives"] = []
    for n in (1, 10, 100, 1000):
        r = run_peer("sdfray-compute", growth_size, f"field:{n}", max(3, args.repeats // 2))
        if r:
            results["growth"]["primitives"].append(
                {"n": n, "ms": r["render_ms"]["median"], "compile_ms": r["compile_ms"]}
            )
            print(f"  growth N={n}: {fmt_ms(r['render_ms']['median'])} ms", flush=True)
    results["growth"]["max_steps"] = []
    for steps in (32, 64, 128, 256, 512):
        r = run_peer(
            "sdfray-compute", growth_size, "chapter", max(3, args.repeats // 2), max_steps=steps
        )
        if r:
            results["growth"]["max_steps"].append(
                {"max_steps": steps, "ms": r["render_ms"]["median"]}
            )
            print(f"  growth steps={steps}: {fmt_ms(r['render_ms']['median'])} ms", flush=True)
    # counted work
    from .chapter_scene import chapter_scene
    from .count import count_evaluations

    card, tflops = fp32_rate(renderer)
    for size in sizes:
        w, h = (int(v) for v in size.split("x"))
        c = count_evaluations(chapter_scene(), w, h)
        run = next(
            (
                r
                for r in results["runs"]
                if r["peer"] == "sdfray-compute" and r["size"] == size and r["scene"] == "chapter"
            ),
            None,
        )
        if run:
            ms = run["render_ms"]["median"]
            c["evals_per_second"] = c["total"] / (ms / 1e3)
            c["measured_ms"] = ms
        c["flops_per_eval"] = CHAPTER_FLOPS_PER_EVAL
        if tflops:
            c["fp32_card"], c["fp32_tflops"] = card, tflops
            c["fp32_bound_ms"] = c["total"] * CHAPTER_FLOPS_PER_EVAL / (tflops * 1e12) * 1e3
        results["counted"][size] = c
    results["load_average_end"] = os.getloadavg()
    name = args.name or machine_name(renderer)
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / f"{name}.json").write_text(json.dumps(results, indent=2))
    table = report(results)
    (RESULTS / f"{name}.md").write_text(table)
    print(table)
    if not args.no_plot:
        plot(results, name)
    print(f"wrote {RESULTS / (name + '.json')}")


def _run(results, peer, size, scene="chapter"):
    return next(
        (
            r
            for r in results["runs"]
            if r["peer"] == peer and r["size"] == size and r["scene"] == scene
        ),
        None,
    )


def report(results) -> str:
    sizes = sorted({r["size"] for r in results["runs"]}, key=lambda s: int(s.split("x")[0]))
    lines = [
        f"Renderer: {results['renderer']}; {results['cpus']} CPUs; {results['platform']}",
        "",
        "Chapter scene, median ms (render / frame-to-host), PSNR vs hand-written compute:",
        "",
        "| peer | " + " | ".join(sizes) + " |",
        "|---|" + "---|" * len(sizes),
    ]
    peers = list(dict.fromkeys(r["peer"] for r in results["runs"] if r["scene"] == "chapter"))
    for peer in peers:
        cells = []
        for s in sizes:
            r = _run(results, peer, s)
            if not r:
                cells.append("–")
                continue
            cell = f"{fmt_ms(r['render_ms']['median'])}"
            if r["to_host_ms"]["median"] > 0:
                cell += f" / {r['to_host_ms']['median']:.2f}"
            if "vs_hand" in r and peer != "hand-compute":
                p = r["vs_hand"]["psnr_db"]
                cell += f" ({'∞' if p == float('inf') else f'{p:.0f}'} dB)"
            cells.append(cell)
        lines.append(f"| {peer} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Default scene, median ms:",
        "",
        "| peer | " + " | ".join(sizes) + " |",
        "|---|" + "---|" * len(sizes),
    ]
    for peer in ("sdfray-compute", "sdfray-fragment"):
        cells = [
            fmt_ms(r["render_ms"]["median"]) if (r := _run(results, peer, s, "default")) else "–"
            for s in sizes
        ]
        lines.append(f"| {peer} | " + " | ".join(cells) + " |")
    lines += ["", "Targets (ratios in this run, chapter scene, 1920x1080):", ""]
    s = "1920x1080"
    sc, hc = _run(results, "sdfray-compute", s), _run(results, "hand-compute", s)
    nb, npy = _run(results, "numba", s), _run(results, "numpy", s)
    sb = _run(results, "sdfray-compute-baked", s)
    if sc and hc:
        ratio = sc["render_ms"]["median"] / hc["render_ms"]["median"]
        lines.append(f"- sdfray compute / hand-written compute = {ratio:.2f} (target <= 1.10)")
    if sb and hc:
        ratio = sb["render_ms"]["median"] / hc["render_ms"]["median"]
        lines.append(f"- sdfray compute, specialised / hand-written compute = {ratio:.2f}")
    if sc:
        lines.append(
            f"- sdfray frame-to-host = {sc['to_host_ms']['median']:.2f} ms "
            "(target <= 1.0 ms on the GPU)"
        )
    if sc and nb:
        lines.append(
            f"- Numba / sdfray GL = {nb['render_ms']['median'] / sc['render_ms']['median']:.1f}x "
            "(target >= 5x on llvmpipe)"
        )
    if sc and npy:
        lines.append(
            f"- NumPy / sdfray GL = {npy['render_ms']['median'] / sc['render_ms']['median']:.1f}x "
            "(target >= 20x on llvmpipe)"
        )
    lines += [
        "",
        "Cost growth (sdfray compute, 640x360):",
        "",
        "| primitives | ms | compile ms |",
        "|---|---|---|",
    ]
    lines += [
        f"| {g['n']} | {fmt_ms(g['ms'])} | {g['compile_ms']:.0f} |"
        for g in results["growth"].get("primitives", [])
    ]
    lines += ["", "| max steps | ms |", "|---|---|"]
    lines += [
        f"| {g['max_steps']} | {fmt_ms(g['ms'])} |" for g in results["growth"].get("max_steps", [])
    ]
    lines += [
        "",
        "Counted work (SDF evaluations per pixel: march / normal / shadow / AO):",
        "",
        "| size | per pixel | evals/s | measured ms | FP32-bound ms |",
        "|---|---|---|---|---|",
    ]
    for size, c in results["counted"].items():
        pp = c["per_pixel"]
        split = " / ".join(f"{pp[k]:.1f}" for k in ("march", "normal", "shadow", "ao"))
        eps = f"{c['evals_per_second'] / 1e9:.2f} G" if "evals_per_second" in c else "–"
        bound = f"{c['fp32_bound_ms']:.3f} ({c['fp32_card']})" if "fp32_bound_ms" in c else "–"
        meas = fmt_ms(c["measured_ms"]) if "measured_ms" in c else "–"
        lines.append(f"| {size} | {pp['total']:.1f} ({split}) | {eps} | {meas} | {bound} |")
    return "\n".join(lines) + "\n"


def plot(results, name):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    sizes = sorted({r["size"] for r in results["runs"]}, key=lambda s: int(s.split("x")[0]))
    px = [int(s.split("x")[0]) * int(s.split("x")[1]) / 1e6 for s in sizes]
    for peer in dict.fromkeys(r["peer"] for r in results["runs"] if r["scene"] == "chapter"):
        pts = [
            (p, r["render_ms"]["median"])
            for p, s in zip(px, sizes)
            if (r := _run(results, peer, s))
        ]
        if pts:
            axes[0].plot(*zip(*pts), marker="o", label=peer)
    axes[0].set(
        xscale="log",
        yscale="log",
        xlabel="image size",
        ylabel="ms",
        title="Chapter scene: time vs resolution",
    )
    axes[0].set_xticks(px, sizes, fontsize=7)
    axes[0].minorticks_off()
    axes[0].legend(fontsize=7)
    g = results["growth"].get("primitives", [])
    if g:
        axes[1].plot([x["n"] for x in g], [x["ms"] for x in g], marker="o")
        axes[1].set(
            xscale="log",
            yscale="log",
            xlabel="primitives",
            ylabel="ms",
            title="sdfray compute, 640x360: primitives",
        )
    g = results["growth"].get("max_steps", [])
    if g:
        axes[2].plot([x["max_steps"] for x in g], [x["ms"] for x in g], marker="o")
        axes[2].set(
            xscale="log",
            xlabel="march step cap",
            ylabel="ms",
            title="sdfray compute, 640x360: step cap",
        )
        axes[2].set_xticks([x["max_steps"] for x in g], [str(x["max_steps"]) for x in g])
        axes[2].minorticks_off()
    fig.suptitle(results["renderer"], fontsize=9)
    fig.tight_layout()
    IMAGES.mkdir(parents=True, exist_ok=True)
    fig.savefig(IMAGES / f"benchmark-{name}.png", dpi=90)


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="python -m benchmarks",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--full", action="store_true", help="every peer, size and series")
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--sizes", nargs="*")
    ap.add_argument("--peers", nargs="*")
    ap.add_argument(
        "--cpu-max-pixels",
        type=int,
        default=1920 * 1080,
        help="skip CPU peers above this many pixels (default: 1080p)",
    )
    ap.add_argument("--name", help="results file name (default: from the GL renderer)")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--report", metavar="JSON", help="rewrite the table and plot of a results file")
    args = ap.parse_args(argv)
    if args.report:
        path = Path(args.report)
        results = json.loads(path.read_text())
        path.with_suffix(".md").write_text(report(results))
        plot(results, path.stem)
        print(report(results))
        return
    full(args) if args.full else quick(args)


if __name__ == "__main__":
    main()
