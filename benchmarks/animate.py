"""Animation throughput: rendering, storing and encoding overlap, and frames on Ray.

The default scene on a turntable with its light orbiting (every frame differs), measured in one
run on this machine:

  render     FrameRenderer.render alone: uniforms, dispatch, readback (frames/s)
  store      the frame folder's PNG writes alone (zlib level 1, on STORE_THREADS threads)
  encode     libx264 (preset medium, crf 18, yuv420p) through PyAV alone, frames in memory
  end-to-end sdfray's animate() into a fresh frame folder and an .mp4: planning, rendering,
             storing and encoding, as `sdfray animate` runs them
  ratio      end-to-end / the slower of render and encode (target >= 0.9)
  ray        Ray workers rendering the same frames, each with its own share of the cores
             (LP_NUM_THREADS = cores / 2 for both runs): 1 worker, then 2; scaling efficiency
             = fps(2) / (2 fps(1)) (target >= 0.85); Ray's overhead per frame: 1 worker with
             every core against render-alone here

    python -m benchmarks.animate                 # 640x360 on llvmpipe, 1920x1080 on a GPU
    python -m benchmarks.animate --size 1920x1080 --frames 120 --no-ray
    python -m benchmarks.animate --gpus 1,2,4,8 --frames 600   # several GPUs, one per worker

Writes benchmarks/results/<machine>-animate.{json,md}.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import shutil
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
RESULTS = ROOT / "benchmarks" / "results"

import sdfray as sr  # noqa: E402
from sdfray import codegen  # noqa: E402
from sdfray.animate import STORE_THREADS, FrameRenderer, animate, plan_frames  # noqa: E402
from sdfray.animate.frames import FrameStore, png_encode  # noqa: E402
from sdfray.default_scene import default_scene  # noqa: E402

PRESET, CRF = "medium", 18
FPS = 30.0


def moving_scene() -> sr.Scene:
    s = default_scene()
    s.camera = sr.turntable(s.camera, period=8)
    s.lights[0].position = sr.orbit(radius=6, height=6, period=4)
    s.validate()
    return s


def rate(frames: int, seconds: float) -> float:
    return frames / seconds if seconds > 0 else float("inf")


def measure_local(scene, size, frames, tmp: Path) -> dict:
    w, h = size
    compiled = codegen.compile_sdf(scene.sdf)
    r = FrameRenderer(scene, compiled, w, h, fps=FPS)
    r.render(0)   # compile and warm up
    t0 = time.perf_counter()
    pictures = [r.render(n) for n in range(frames)]
    t_render = time.perf_counter() - t0
    store = FrameStore(tmp / "store")
    t0 = time.perf_counter()   # as the store stage does it: compressed on STORE_THREADS threads
    with ThreadPoolExecutor(STORE_THREADS) as pool:
        for n, data in enumerate(pool.map(png_encode, pictures)):
            store.write_png(n, "bench", data)
    t_store = time.perf_counter() - t0
    store.close()
    from sdfray.animate.encoders import VideoEncoder

    enc = VideoEncoder(tmp / "alone.mp4", w, h, FPS, preset=PRESET, crf=CRF)
    t0 = time.perf_counter()
    for n, p in enumerate(pictures):
        enc.add(n, p)
    t_flush = time.perf_counter()
    enc.close()
    t_flush = time.perf_counter() - t_flush
    t_encode = time.perf_counter() - t0
    # the frame writer's fixed cost: its Python starting, one frame, its encoder closing
    from sdfray.animate.sink import FrameSink

    t0 = time.perf_counter()
    sink = FrameSink(tmp / "sink", "%05d.png", ("video", str(tmp / "one.mp4"), w, h, FPS,
                                                PRESET, CRF), w, h)
    sink.put(0, "bench", pictures[0])
    sink.finish()
    t_sink = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = animate(scene, tmp / "film.mp4", duration=frames / FPS, fps=FPS, size=size,
                  frame_dir=tmp / "film.frames", encoder_preset=PRESET, crf=CRF, progress=False)
    t_end = time.perf_counter() - t0
    assert res.rendered == frames, res
    out = {"render_fps": rate(frames, t_render), "store_fps": rate(frames, t_store),
           "encode_fps": rate(frames, t_encode), "end_to_end_fps": rate(frames, t_end),
           "render_ms": t_render / frames * 1e3, "renderer": r.gl.info["renderer"],
           "encoder_flush_s": t_flush, "writer_one_frame_s": t_sink,
           "end_to_end_s": t_end, "render_s": t_render,
           "version": r.gl.info["version"]}
    out["ratio"] = out["end_to_end_fps"] / min(out["render_fps"], out["encode_fps"])
    out["ratio_incl_store"] = out["end_to_end_fps"] / min(out["render_fps"], out["encode_fps"],
                                                          out["store_fps"])
    return out


def ray_run(scene, size, frames, workers, lp_threads=None, gpus=0) -> dict:
    """Frames rendered on Ray workers, timed after the workers started (startup apart)."""
    from sdfray.animate.ray import RayFrames

    w, h = size
    plan = plan_frames(scene, FPS, w, h, 0, frames, "beauty", "gl")
    t0 = time.perf_counter()
    src = RayFrames(scene, plan.compiled, w, h, "beauty", "gl", FPS, workers=workers,
                    gpus=gpus, lp_threads=lp_threads)
    t_start = time.perf_counter() - t0
    try:
        src.warm_up()   # each worker compiles its program once, before the clock
        t0 = time.perf_counter()
        digests = {}
        for n, pixels in src.frames(plan.keys, {n for n, _ in plan.keys}):
            digests[n] = hashlib.sha256(pixels.tobytes()).hexdigest()
        t = time.perf_counter() - t0
    finally:
        src.close()
    return {"workers": workers, "lp_threads": lp_threads, "gpus": gpus,
            "fps": rate(frames, t), "seconds": t, "startup_s": t_start,
            "worker_lines": src.workers, "digest": hashlib.sha256(
                "".join(digests[n] for n in sorted(digests)).encode()).hexdigest()}


def measure_ray(scene, size, frames, local_render_fps) -> dict:
    import ray

    cores = os.cpu_count() or 2
    ray.init(num_cpus=cores, include_dashboard=False, log_to_driver=False)
    try:
        share = max(1, cores // 2)
        one = ray_run(scene, size, frames, 1, lp_threads=share)
        two = ray_run(scene, size, frames, 2, lp_threads=share)
        every = ray_run(scene, size, frames, 1, lp_threads=cores)
    finally:
        ray.shutdown()
    return {"cores": cores, "share": share, "one": one, "two": two, "one_all_cores": every,
            "efficiency": two["fps"] / (2 * one["fps"]),
            "same_frames": one["digest"] == two["digest"] == every["digest"],
            "overhead_ms_per_frame": (1e3 / every["fps"]) - (1e3 / local_render_fps)}


def measure_gpus(scene, size, frames, counts) -> dict:
    import ray

    ray.init(include_dashboard=False, log_to_driver=False)
    try:
        runs = [ray_run(scene, size, frames, n, gpus=1) for n in counts]
    finally:
        ray.shutdown()
    base = runs[0]["fps"] / counts[0]
    for r in runs:
        r["efficiency"] = r["fps"] / (base * r["workers"])
        r["same_frames_as_first"] = r["digest"] == runs[0]["digest"]
    return {"runs": runs}


def table(res: dict) -> str:
    L = res["local"]
    w, h = res["size"]
    lines = [f"# Animation: {L['renderer']}", "",
             f"{L['version']}; default scene on a turntable, light orbiting; {w}x{h}, "
             f"{res['frames']} frames; libx264 preset {PRESET}, crf {CRF}, yuv420p "
             f"(PyAV {res['av']}); {res['cpus']} CPUs, load average {res['load_before']:.1f} "
             f"before the run and {res['load_after']:.1f} after (other work on the machine "
             "takes cores from every measurement: above the core count, the Ray rows say "
             "little)", "",
             "| stage | frames/s |", "|---|---|",
             f"| render alone (uniforms, dispatch, readback) | {L['render_fps']:.1f} |",
             f"| store alone (frame PNGs, zlib 1, {res.get('store_threads', 1)} threads) | "
             f"{L['store_fps']:.1f} |",
             f"| encode alone (H.264) | {L['encode_fps']:.1f} |",
             f"| end to end (`animate`: render, store, encode overlapped) | "
             f"{L['end_to_end_fps']:.1f} |", "",
             f"End to end / slower of render and encode: **{L['ratio']:.2f}** (target >= 0.9); "
             f"/ slowest of render, store and encode: {L['ratio_incl_store']:.2f}.", ""]
    if "encoder_flush_s" in L:
        lines += [f"Fixed costs inside the end-to-end {L['end_to_end_s']:.2f} s (rendering "
                  f"alone took {L['render_s']:.2f} s): the encoder's flush of the frames it "
                  f"holds back (lookahead) {L['encoder_flush_s']:.2f} s; the frame writer "
                  f"process started, given one frame and closed: "
                  f"{L['writer_one_frame_s']:.2f} s.", ""]
    R = res.get("ray")
    if R:
        lines += ["| Ray | workers | LP_NUM_THREADS | frames/s |", "|---|---|---|---|",
                  f"| 1 worker, its share | 1 | {R['one']['lp_threads']} | "
                  f"{R['one']['fps']:.2f} |",
                  f"| 2 workers, a share each | 2 | {R['two']['lp_threads']} | "
                  f"{R['two']['fps']:.2f} |",
                  f"| 1 worker, every core | 1 | {R['one_all_cores']['lp_threads']} | "
                  f"{R['one_all_cores']['fps']:.2f} |", "",
                  f"Scaling efficiency 1 -> 2 workers: **{R['efficiency']:.0%}** (target >= 85%). "
                  f"Ray's overhead per frame (1 worker with every core vs render alone here): "
                  f"{R['overhead_ms_per_frame']:.1f} ms. Worker start-up (apart): "
                  f"{R['two']['startup_s']:.1f} s for 2. Frames identical across runs: "
                  f"{R['same_frames']}.", ""]
    G = res.get("gpus")
    if G:
        lines += ["| GPUs (one worker each) | frames/s | efficiency | same frames as the first |",
                  "|---|---|---|---|"]
        for r in G["runs"]:
            lines.append(f"| {r['workers']} | {r['fps']:.2f} | {r['efficiency']:.0%} | "
                         f"{r['same_frames_as_first']} |")
        lines += ["", "Workers' EGL devices:", ""]
        for r in G["runs"]:
            lines += [f"- {r['workers']} GPUs: " + "; ".join(r["worker_lines"])]
        lines.append("")
    return "\n".join(lines)


def machine_name(renderer: str) -> str:
    if "llvmpipe" in renderer:
        return f"cpu-llvmpipe-{os.cpu_count()}core"
    return re.sub(r"[^a-z0-9]+", "-", renderer.lower().split("/")[0]).strip("-")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default=None, help="WxH (default: 640x360 on llvmpipe, else "
                                                 "1920x1080)")
    ap.add_argument("--frames", type=int, default=None,
                    help="frames per measurement (default: 48 on llvmpipe, else 240)")
    ap.add_argument("--no-ray", action="store_true", help="skip the Ray measurements")
    ap.add_argument("--gpus", default=None, metavar="1,2,4",
                    help="only Ray across GPUs: these numbers of workers, one GPU each")
    args = ap.parse_args(argv)
    import av

    from sdfray.render.gl import GLRenderer

    renderer = GLRenderer.shared().info["renderer"]
    cpu = "llvmpipe" in renderer
    size = tuple(int(v) for v in (args.size or ("640x360" if cpu else "1920x1080")).split("x"))
    frames = args.frames or (48 if cpu else 240)
    scene = moving_scene()
    name = machine_name(renderer)
    res = {"size": list(size), "frames": frames, "av": av.__version__, "cpus": os.cpu_count(),
           "preset": PRESET, "crf": CRF, "load_before": os.getloadavg()[0],
           "store_threads": STORE_THREADS}
    tmp = Path(tempfile.mkdtemp(prefix="sdfray-bench-animate-"))
    try:
        if args.gpus:
            counts = [int(c) for c in args.gpus.split(",")]
            res["gpus"] = measure_gpus(scene, size, frames, counts)
            res["local"] = measure_local(scene, size, min(frames, 60), tmp)
            out = RESULTS / f"{name}-animate-gpus"
        else:
            res["local"] = measure_local(scene, size, frames, tmp)
            if not args.no_ray:
                res["ray"] = measure_ray(scene, size, max(8, frames // 2),
                                         res["local"]["render_fps"])
            out = RESULTS / f"{name}-animate"
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    res["load_after"] = os.getloadavg()[0]
    RESULTS.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(res, indent=1) + "\n")
    out.with_suffix(".md").write_text(table(res))
    print(table(res))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
