"""Picture-quality techniques: the time of each technique and option as a ratio against its peer
measured in the same run, their pictures' PSNR against that peer, march steps saved by
over-relaxation, and isolated-pixel (speckle) counts of every example.

    python -m benchmarks.techniques            # the same command on llvmpipe and on a GPU
    python -m benchmarks.techniques --quick    # 640x360 frames, fewer examples (a smoke run)

The frame is the default scene (every technique on) at 1920x1080 through the compute shader
with uniforms (not specialised): one frame per toggle flipped from the library's defaults.
  aa          4x (aa=2, 2x2 rotated grid) refined at edges, 4x on every pixel, 16x (aa=4) at
              edges, against one ray per pixel (aa=1); target: 4x at edges <= 2x the time.
              Each with the outlier pass (on by default), and the pass against none at aa 2
  relax       march_relax 1.6 against 1.0 (plain sphere tracing): the steps come from the NumPy
              twin of the same loop at 480x270 (identical arithmetic), the time and PSNR from GL;
              target: >= 25% fewer steps at >= 45 dB
  normals     tetrahedral (4 taps) against central differences (6)
  shadow      the improved soft shadow against the chapter's k*h/t
  ao          the cone AO against the chapter's 5 samples
  preset      Shading.chapter() against the library's defaults
Frame time is the least of N frames, each frame and its peer drawn in turn (GL timer queries on
NVIDIA, the wall clock around glFinish on llvmpipe, where other work on the machine only adds).
Speckle: pixels differing from all 8 neighbours by more than 24/255 where a 16-sample render
(aa=4 on every pixel) of the same frame is smooth, at 1280x720 with each example's own settings
(the chapter's examples, and the animated ones built on them, use Shading.chapter()); the raw
count without that mask too.
Writes benchmarks/results/<machine>-techniques.{json,md}.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from sdfray.bench import time_gl
from sdfray.default_scene import default_scene
from sdfray.library import evaluate
from sdfray.library import march as M
from sdfray.loader import load_scene
from sdfray.render.gl import GLRenderer
from sdfray.render.image import speckle_count
from sdfray.scene.scene import PRESETS

from .__main__ import machine_name, psnr

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"

#: (row name, shading values of the frame, shading values of its peer)
COMPARISONS = (
    ("aa 4x (2x2) at edges", dict(aa=2), dict(aa=1)),
    ("aa 4x (2x2) every pixel", dict(aa=2, aa_edges=False), dict(aa=1)),
    ("aa 16x (4x4) at edges", dict(aa=4), dict(aa=1)),
    ("outlier pass (4x4)", dict(aa=2), dict(aa=2, aa_outliers=False)),
    ("over-relaxed march 1.6", dict(aa=1, march_relax=1.6), dict(aa=1, march_relax=1.0)),
    ("tetrahedral normals", dict(aa=1, tetra_normals=True), dict(aa=1, tetra_normals=False)),
    ("improved soft shadow", dict(aa=1, improved_shadows=True, two_sided_shadows=False),
     dict(aa=1, improved_shadows=False)),
    ("two-sided penumbra", dict(aa=1, two_sided_shadows=True),
     dict(aa=1, two_sided_shadows=False)),
    ("cone AO", dict(aa=1, cone_ao=True), dict(aa=1, cone_ao=False)),
    ("library defaults", dict(), dict(chapter=True)),
)


def scene_with(values: dict):
    s = default_scene()
    if values.get("chapter"):
        s.shading.use_preset("chapter")
    for k, v in values.items():
        if k != "chapter":
            setattr(s.shading, k, v)
    return s


def pair_ms(r: GLRenderer, a, b, size, repeats) -> tuple[float, float, np.ndarray, np.ndarray]:
    """The least frame time of each of two scenes, their draws interleaved (a, b, a, b, ...) so
    that a change in the machine's load falls on both alike."""
    frames = [r.prepare(s, *size, mode="compute") for s in (a, b)]
    for f in frames:  # compile and warm
        f.draw(0)
    times: list[list[float]] = [[], []]
    for _ in range(repeats):
        for i, s in enumerate((a, b)):
            f = r.prepare(s, *size, mode="compute")  # the program is cached: uniforms only
            times[i].append(time_gl(r.ctx, lambda f=f: f.draw(0)))
    images = []
    for s in (a, b):
        f = r.prepare(s, *size, mode="compute")
        f.draw(0)
        images.append(f.read(0)[:, :, :3].copy())
    return min(times[0]), min(times[1]), images[0], images[1]


def march_steps(relax: float, size=(480, 270)) -> tuple[float, np.ndarray]:
    """Mean steps per camera ray of the default scene (the NumPy twin of march.glsl)."""
    w, h = size
    scene = default_scene()
    scene.shading.march_relax = relax
    g = evaluate.scene_globals(scene, width=w, height=h)
    ys, xs = np.mgrid[0:h, 0:w]
    frag = np.stack([xs.ravel() + 0.5, h - ys.ravel() - 0.5], -1).astype(np.float32)
    hit = M.march(g, g.u_camPos, M.cameraRay(g, frag))
    return float(hit[:, 1].mean()), hit[:, 0]


def examples(quick: bool) -> list[str]:
    """The default scene and every example file."""
    files = sorted((ROOT / "examples").rglob("*.py"))
    if quick:
        files = [f for f in files if f.parent.name in ("examples", "chapter")][:5]
    return ["default"] + [str(f.relative_to(ROOT)) for f in files]


def uses_chapter_preset(shading) -> bool:
    """Whether a scene's shading has the chapter preset's values (examples/chapter/ and the
    scenes built on them)."""
    return all(getattr(shading, k) == v for k, v in PRESETS["chapter"].items())


def speckles(name: str, size) -> dict:
    def load():
        return default_scene() if name == "default" else load_scene(str(ROOT / name))

    t0 = time.perf_counter()
    scene = load()
    img = scene.render(*size)
    seconds = time.perf_counter() - t0
    ref_scene = load()
    ref_scene.shading.aa, ref_scene.shading.aa_edges = 4, False
    ref = ref_scene.render(*size)
    return {"scene": name, "chapter_preset": uses_chapter_preset(scene.shading),
            "speckles": speckle_count(img, reference=ref), "raw": speckle_count(img),
            "render_s": seconds}


def run(size, repeats, quick, save, keep_speckle=None) -> dict:
    r = GLRenderer.shared()
    out = {"renderer": r.info["renderer"], "version": r.info["version"], "size": list(size),
           "repeats": repeats, "rows": []}  # fmt: skip
    print(f"{out['renderer']}  {size[0]}x{size[1]}", flush=True)
    for name, values, peer in COMPARISONS:
        ms, peer_ms, img, peer_img = pair_ms(r, scene_with(values), scene_with(peer), size,
                                             repeats)
        row = {"name": name, "values": values, "peer": peer, "ms": ms, "peer_ms": peer_ms,
               "ratio": ms / peer_ms, "psnr_vs_peer": psnr(img, peer_img)}
        out["rows"].append(row)
        print(f"  {name:<28} {ms:9.1f} ms  peer {peer_ms:9.1f} ms  x{row['ratio']:.2f}  "
              f"{row['psnr_vs_peer']:.1f} dB", flush=True)
        save(out)
    plain, t_plain = march_steps(1.0)
    relaxed, t_relaxed = march_steps(1.6)
    both = (t_plain > 0) & (t_relaxed > 0)
    out["steps"] = {"plain": plain, "relaxed": relaxed, "saved": 1.0 - relaxed / plain,
                    "hit_mismatch": int(np.sum((t_plain > 0) != (t_relaxed > 0))),
                    "median_dt": float(np.median(np.abs(t_plain - t_relaxed)[both]))}
    print(f"  march steps: {plain:.1f} plain, {relaxed:.1f} relaxed "
          f"({100 * out['steps']['saved']:.1f}% saved)", flush=True)
    save(out)
    if keep_speckle is not None:  # --no-speckle: the results file's counts as they were, if any
        if keep_speckle.get("speckle"):
            out["speckle_size"] = keep_speckle["speckle_size"]
            out["speckle"] = keep_speckle["speckle"]
        return out
    out["speckle_size"] = [1280, 720] if not quick else [640, 360]
    out["speckle"] = []
    for name in examples(quick):
        row = speckles(name, tuple(out["speckle_size"]))
        out["speckle"].append(row)
        print(f"  speckle {name:<42} {row['speckles']:>4} (raw {row['raw']})", flush=True)
        save(out)
    return out


def table(res) -> str:
    w, h = res["size"]
    lines = [f"# Picture-quality techniques: {res['renderer']}", "",
             f"{res['version']}; the default scene at {w}x{h}, compute shader with uniforms, "
             f"least of {res['repeats']} frames drawn in turn with the peer's; each row against "
             "its peer in the same run.", "",
             "| technique | ms | peer | peer ms | time ratio | PSNR vs peer |",
             "|---|---|---|---|---|---|"]
    for x in res["rows"]:
        peer = ", ".join(f"{k}={v}" for k, v in x["peer"].items()) or "defaults"
        lines.append(f"| {x['name']} | {x['ms']:.1f} | {peer} | {x['peer_ms']:.1f} | "
                     f"{x['ratio']:.2f} | {x['psnr_vs_peer']:.1f} dB |")
    if "steps" in res:
        s = res["steps"]
        lines += ["", f"Over-relaxed sphere tracing (omega 1.6, NumPy twin of the same loop, "
                  f"480x270): {s['plain']:.1f} steps per ray plain, {s['relaxed']:.1f} relaxed, "
                  f"**{100 * s['saved']:.1f}% saved**; {s['hit_mismatch']} rays hit in one and "
                  f"miss in the other; median |t difference| {s['median_dt']:.2g}."]
    if res.get("speckle"):
        sw, sh = res["speckle_size"]
        lines += ["", f"Isolated pixels (> 24/255 from all 8 neighbours, where a 16-sample render "
                      f"is smooth; raw: without that mask), {sw}x{sh}, each scene's own settings:",
                  "", "| scene | settings | speckles | raw |", "|---|---|---|---|"]
        for x in res["speckle"]:
            what = "Shading.chapter()" if x["chapter_preset"] else "defaults"
            lines.append(f"| {x['scene']} | {what} | {x['speckles']} | {x['raw']} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="640x360 frames, 5 examples")
    ap.add_argument("--repeats", type=int, default=None,
                    help="frames timed per cell (default 7 on a GPU, 3 on llvmpipe)")
    ap.add_argument("--report", metavar="JSON", help="rewrite the table of a results file")
    ap.add_argument("--no-speckle", action="store_true",
                    help="time the techniques again and keep the results file's speckle counts, "
                         "if it has any (they take most of the run; a change that keeps every "
                         "picture's bytes keeps them)")
    args = ap.parse_args(argv)
    if args.report:
        res = json.loads(Path(args.report).read_text())
        Path(args.report).with_suffix(".md").write_text(table(res))
        return 0
    r = GLRenderer.shared()
    cpu = "llvmpipe" in r.info["renderer"].lower()
    repeats = args.repeats or (3 if cpu else 7)
    size = (640, 360) if args.quick else (1920, 1080)
    name = machine_name(r.info["renderer"]) + ("-quick" if args.quick else "")
    RESULTS.mkdir(parents=True, exist_ok=True)
    path = RESULTS / f"{name}-techniques.json"

    def save(res):
        path.write_text(json.dumps(res, indent=1))
        path.with_suffix(".md").write_text(table(res))

    keep = None
    if args.no_speckle:
        keep = json.loads(path.read_text()) if path.exists() else {}
    save(run(size, repeats, args.quick, save, keep))
    print(f"wrote {path} and {path.with_suffix('.md').name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
