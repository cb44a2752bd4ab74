"""How good is each approximation? The chapter's soft shadow, the improved soft shadow (one- and
two-sided, the latter also with its k from the light's size) and the hard shadow against the
Monte Carlo visibility of a sphere light, and the chapter's 5-sample AO and the cone AO against
Monte Carlo AO, over a corpus of scenes.

    python -m benchmarks.approximations                  # the table on stdout
    python -m benchmarks.approximations --report         # and write the results, the error
        # images (docs/images/approximations-*.png) and the README table
    python -m benchmarks.approximations --report --size 960x540 --samples 2048   # on a GPU

Method. Each scene keeps its key light only (its first point light), made a sphere of radius
r; the reference (sdfray/render/montecarlo.py) is the visible fraction of that sphere from
each shaded point, and for AO the cosine-weighted open fraction of the hemisphere within
shading.reference_ao_distance. The approximations are the shadow and ao views, drawn on the
same GL renderer with one ray per pixel, under the chapter's preset (Shading.chapter(): k*h/t,
five AO samples) and under the library's defaults (improved soft shadow, cone AO), so the
picture is the one a user gets. Errors are over the pixels that hit a surface, and for shadows
only where that surface faces the light (elsewhere the shadow term multiplies zero).
RMSE is in units of visibility (0..1); PSNR = 20 log10(1 / RMSE).

k of the soft shadows is fitted: for each light radius r, the one k (searched on a log grid,
1..128) that minimises the corpus' mean squared error, for the chapter's and the improved
shadow separately; the k(r) relation is then fitted as k = a * r^-b. The table uses the k
fitted for TABLE_RADIUS.

The reference has noise: its RMSE against the truth is estimated per scene from the per-pixel
variance p(1-p)/N and reported ("noise"); PSNR above 20 log10(1/noise) is not resolved.
This is a benchmark, not a test: nothing here asserts.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import re
import sys
import time
from pathlib import Path

import numpy as np

import sdfray as sr
from sdfray.loader import load_scene
from sdfray.progress import progress_bar
from sdfray.render import render_scene
from sdfray.render.gl import GLRenderer
from sdfray.render.montecarlo import error_picture, monte_carlo

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
IMAGES = ROOT / "docs" / "images"
README = ROOT / "README.md"
BEGIN, END = "<!-- approximations-table:begin -->", "<!-- approximations-table:end -->"

#: (name, scene file; None = the default scene)
CORPUS = (
    ("chapter", "examples/chapter/07_full_lighting.py"),
    ("default", None),
    ("soft shadows", "examples/chapter/04_soft_shadows.py"),
    ("ambient occlusion", "examples/chapter/05_ambient_occlusion.py"),
    ("params blend", "examples/params_blend.py"),
    ("bracket", "examples/bracket.py"),
    ("contact", "benchmarks/corpus/contact.py"),
    ("long shadow", "benchmarks/corpus/long_shadow.py"),
    ("slats", "benchmarks/corpus/slats.py"),
    ("table", "benchmarks/corpus/table.py"),
)
#: scenes whose error images are written to docs/images
PICTURED = ("chapter", "contact", "long shadow", "slats")
RADII = (0.075, 0.15, 0.3, 0.6)
TABLE_RADIUS = 0.3
K_GRID = tuple(float(2.0 ** e) for e in np.arange(0.0, 9.01, 0.25))   # 1 .. 512
STRENGTH_GRID = tuple(float(v) for v in np.arange(0.25, 4.01, 0.25))  # the chapter AO's 3

#: the shadow approximations: (name, label, shading overrides, fitted k?)
SHADOWS = (
    ("chapter", "chapter soft k·h/t", "chapter", True),
    ("library", "k·h/t, library march", "library-khtt", True),
    ("improved", "improved soft (2018)", "improved", True),
    ("two-sided", "two-sided improved", "two-sided", True),
    ("sized", "two-sided, k from the light's size", "two-sided-sized", False),
    ("hard", "hard", "hard", False),
)
#: the AO approximations: (name, label, preset, fitted strength?)
AOS = (("chapter", "chapter 5-sample AO", "chapter", False),
       ("chapter-fit", "chapter AO, fitted strength", "chapter", True),
       ("cone", "cone AO", "library", False))


def shading_for(preset: str) -> sr.Shading:
    """The shading of one approximation; every term on, fog off (the views ignore it)."""
    on = dict(shadows=True, ao=True, fog=False, hard_shadows=False, aa=1)
    if preset == "chapter":
        return sr.Shading.chapter(**on)
    if preset == "library-khtt":   # the library's march fixes, the chapter's k*h/t formula
        return sr.Shading(**on, improved_shadows=False)
    if preset == "improved":  # iq's 2018 shadow alone: its penumbra ends at the edge
        return sr.Shading(**on, two_sided_shadows=False)
    if preset in ("two-sided", "two-sided-sized"):  # (sized: the light given its radius)
        return sr.Shading(**on, two_sided_shadows=True)
    if preset == "hard":
        return sr.Shading(**{**on, "hard_shadows": True})
    return sr.Shading(**on)


def corpus_scene(path: str | None) -> sr.Scene:
    """The scene with its key light only (its first point light, else its first light)."""
    scene = load_scene(None if path is None else str(ROOT / path))
    key = next((light for light in scene.lights if light.kind == "point"), scene.lights[0])
    scene.lights = [copy.deepcopy(key)]
    scene.validate()
    return scene


def variant(scene: sr.Scene, preset: str, k: float | None = None,
            radius: float = 0.0, ao_strength: float | None = None) -> sr.Scene:
    s = copy.copy(scene)
    s.shading = shading_for(preset)
    if ao_strength is not None:
        s.shading.ao_strength = ao_strength
    s.lights = [copy.deepcopy(scene.lights[0])]
    s.lights[0].radius = radius
    if k is not None:
        s.lights[0].shadow_k = k
    return s


def view_values(scene, size, view) -> np.ndarray:
    w, h = size
    return render_scene(scene, w, h, view=view, dtype="float32")[..., 0]


def mse(a, b, mask) -> float:
    d = (a[mask].astype(np.float64) - b[mask].astype(np.float64))
    return float(np.mean(d * d)) if d.size else 0.0


def noise_rmse(ref, mask, samples) -> float:
    """The reference's own RMSE against the truth: sqrt(mean p(1-p)/N) over the mask."""
    p = ref[mask].astype(np.float64)
    return float(math.sqrt(np.mean(p * (1.0 - p)) / samples)) if p.size else 0.0


def psnr(rmse: float) -> float:
    return float("inf") if rmse == 0 else 20.0 * math.log10(1.0 / rmse)


def machine_name(renderer: str) -> str:
    if "llvmpipe" in renderer.lower():
        return f"cpu-llvmpipe-{os.cpu_count()}core"
    return re.sub(r"[^a-z0-9]+", "-", renderer.lower().split("/")[0]).strip("-")


def measure(size, samples, progress=True) -> dict:
    """Every reference, every approximation, the k fits and the table's numbers."""
    w, h = size
    scenes = [(name, corpus_scene(path)) for name, path in CORPUS]
    steps = len(scenes) * (len(RADII) + 1 + len(K_GRID) * 3 + 4)
    out = {"size": f"{w}x{h}", "samples": samples, "radii": list(RADII),
           "table_radius": TABLE_RADIUS, "k_grid": list(K_GRID), "scenes": {}}
    per_scene = {}
    t_ref = 0.0
    with progress_bar("approximations", steps, enabled=progress) as bar:
        for name, scene in scenes:
            lib = variant(scene, "library")
            facing = view_values(lib, size, "diffuse") > 0.0
            refs = {}
            for r in RADII:
                t0 = time.perf_counter()
                refs[r] = monte_carlo(variant(scene, "library", radius=r), w, h,
                                      samples=samples, layers=("shadow",))
                t_ref += time.perf_counter() - t0
                bar.update()
            t0 = time.perf_counter()
            ao_ref = monte_carlo(lib, w, h, samples=samples, layers=("ao",))
            t_ref += time.perf_counter() - t0
            bar.update()
            hit = ao_ref["hit"]
            lit = hit & facing
            # the soft shadows' MSE for every k and r (an image does not depend on r)
            k_mse = {}
            for key, _label, preset, fitted in SHADOWS:
                if not fitted:
                    continue
                k_mse[key] = np.zeros((len(K_GRID), len(RADII)))
                for i, k in enumerate(K_GRID):
                    approx = view_values(variant(scene, preset, k), size, "shadow")
                    for j, r in enumerate(RADII):
                        k_mse[key][i, j] = mse(approx, refs[r]["shadow"], lit)
                    bar.update()
            strength_mse = np.array([
                mse(view_values(variant(scene, "chapter", ao_strength=v), size, "ao"),
                    ao_ref["ao"], hit) for v in STRENGTH_GRID])
            per_scene[name] = dict(scene=scene, refs=refs, ao_ref=ao_ref, lit=lit, hit=hit,
                                   k_mse=k_mse, strength_mse=strength_mse)
            bar.update(4)
    # one k per r for the whole corpus: the least mean MSE over the scenes
    fits = {}
    for key, _label, _preset, fitted in SHADOWS:
        if not fitted:
            continue
        total = sum(s["k_mse"][key] for s in per_scene.values()) / len(per_scene)
        best = [K_GRID[int(np.argmin(total[:, j]))] for j in range(len(RADII))]
        slope, intercept = np.polyfit(np.log(RADII), np.log(best), 1)
        fits[key] = {"k_best": dict(zip(map(str, RADII), best)),
                     "a": float(math.exp(intercept)), "b": float(-slope),
                     "per_scene_k_best_at_table_radius": {
                         n: K_GRID[int(np.argmin(s["k_mse"][key][:, RADII.index(TABLE_RADIUS)]))]
                         for n, s in per_scene.items()}}
    out["k_fit"] = fits
    strength_total = sum(s["strength_mse"] for s in per_scene.values()) / len(per_scene)
    strength = STRENGTH_GRID[int(np.argmin(strength_total))]
    out["ao_strength_fit"] = {"best": strength, "per_scene": {
        n: STRENGTH_GRID[int(np.argmin(s["strength_mse"]))] for n, s in per_scene.items()}}
    # the table at TABLE_RADIUS with the fitted k
    j = RADII.index(TABLE_RADIUS)
    images = {}
    for name, s in per_scene.items():
        scene, ref = s["scene"], s["refs"][TABLE_RADIUS]["shadow"]
        row = {"shadow": {}, "ao": {}, "noise": {}}
        errors = {}
        for key, _label, preset, fitted in SHADOWS:
            k = fits[key]["k_best"][str(TABLE_RADIUS)] if fitted else None
            radius = TABLE_RADIUS if preset == "two-sided-sized" else 0.0
            approx = view_values(variant(scene, preset, k, radius=radius), size, "shadow")
            rmse = math.sqrt(mse(approx, ref, s["lit"]))
            row["shadow"][key] = {"rmse": rmse, "psnr": psnr(rmse), "k": k}
            errors[f"shadow-{key}"] = np.where(s["lit"], approx - ref, 0.0)
        for key, _label, preset, fitted in AOS:
            approx = view_values(variant(scene, preset, ao_strength=strength if fitted else None),
                                 size, "ao")
            rmse = math.sqrt(mse(approx, s["ao_ref"]["ao"], s["hit"]))
            row["ao"][key] = {"rmse": rmse, "psnr": psnr(rmse)}
            errors[f"ao-{key}"] = np.where(s["hit"], approx - s["ao_ref"]["ao"], 0.0)
        row["noise"] = {"shadow": noise_rmse(ref, s["lit"], samples),
                        "ao": noise_rmse(s["ao_ref"]["ao"], s["hit"], samples)}
        row["lit_fraction"] = float(s["lit"].mean())
        out["scenes"][name] = row
        images[name] = dict(errors=errors, ref=ref, ao_ref=s["ao_ref"]["ao"], lit=s["lit"],
                            hit=s["hit"], scene=scene)
    out["mean_psnr"] = {
        "shadow": {key: float(np.mean([r["shadow"][key]["psnr"] for r in out["scenes"].values()]))
                   for key, *_ in SHADOWS},
        "ao": {key: float(np.mean([r["ao"][key]["psnr"] for r in out["scenes"].values()]))
               for key, *_ in AOS},
    }
    out["reference_seconds"] = t_ref
    out["reference_rays"] = len(scenes) * (len(RADII) + 1) * w * h * samples
    return out, images


def table(res: dict) -> str:
    """The markdown table of the README section and the results file."""
    r = res["table_radius"]
    k = {key: res["k_fit"][key]["k_best"][str(r)] for key, *_ in SHADOWS if key in res["k_fit"]}
    head = ("| scene | " + " | ".join(
        f"{label}" + (f" (k={k[key]:.3g})" if key in k else "") for key, label, *_ in SHADOWS)
        + " | " + " | ".join(label + (f" ({res['ao_strength_fit']['best']:g})" if fitted else "")
                             for _, label, _, fitted in AOS)
        + " | noise floor (shadow / AO) |")
    lines = [
        f"PSNR in dB (RMSE) against the Monte Carlo reference: a light of radius {r:g}, "
        f"{res['samples']} samples per pixel, {res['size']}; AO within "
        f"{sr.Shading().reference_ao_distance:g} units. Higher is better.",
        "",
        head,
        "|" + "---|" * (2 + len(SHADOWS) + len(AOS)),
    ]
    for name, row in res["scenes"].items():
        cells = [f"{row['shadow'][key]['psnr']:.1f} ({row['shadow'][key]['rmse']:.3f})"
                 for key, *_ in SHADOWS]
        cells += [f"{row['ao'][key]['psnr']:.1f} ({row['ao'][key]['rmse']:.3f})"
                  for key, *_ in AOS]
        noise = row["noise"]
        cells.append(f"{psnr(noise['shadow']):.0f} / {psnr(noise['ao']):.0f} dB")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    m = res["mean_psnr"]
    lines.append("| **mean** | " + " | ".join(f"**{m['shadow'][key]:.1f}**" for key, *_ in SHADOWS)
                 + " | " + " | ".join(f"**{m['ao'][key]:.1f}**" for key, *_ in AOS) + " | |")
    lines += ["", "The k that fits a light of radius r best (one k for the whole corpus):", "",
              "| r | " + " | ".join(f"{label}" for key, label, *_ in SHADOWS
                                    if key in res["k_fit"]) + " |",
              "|---|" + "---|" * len(res["k_fit"])]
    for radius in res["radii"]:
        lines.append(f"| {radius:g} | " + " | ".join(
            f"{res['k_fit'][key]['k_best'][str(radius)]:.3g}" for key in res["k_fit"]) + " |")
    lines.append("| fit | " + " | ".join(
        f"k = {f['a']:.2f} r^-{f['b']:.2f}" for f in res["k_fit"].values()) + " |")
    gain = m["shadow"]["improved"] - m["shadow"]["chapter"]
    gain2 = m["shadow"]["two-sided"] - m["shadow"]["chapter"]
    gain3 = m["shadow"]["sized"] - m["shadow"]["chapter"]
    lines += ["", f"Against the chapter's soft shadow, corpus mean: the improved soft shadow "
              f"{gain:+.1f} dB, the two-sided improved shadow (two_sided_shadows) "
              f"{gain2:+.1f} dB with the fitted k, {gain3:+.1f} dB with k from the light's size "
              f"(nothing fitted). "
              f"Machine: {res['machine']}; the references took {res['reference_seconds']:.1f} s "
              f"({res['reference_rays'] / max(res['reference_seconds'], 1e-9) / 1e6:.0f} M "
              f"pixel-samples/s)."]
    return "\n".join(lines) + "\n"


def _slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def write_images(res: dict, images: dict) -> list[Path]:
    """Per pictured scene: the scene, the references and each approximation's signed error,
    captioned, in one PNG."""
    from PIL import Image, ImageDraw

    from sdfray.library import quantize

    written = []
    size = tuple(int(v) for v in res["size"].split("x"))
    for name in PICTURED:
        im = images[name]
        scene = im["scene"]
        beauty = render_scene(variant(scene, "library", radius=TABLE_RADIUS), *size)
        grey = lambda v: quantize(np.repeat(v[..., None], 3, axis=-1))  # noqa: E731
        k = {key: res["k_fit"][key]["k_best"][str(TABLE_RADIUS)] for key in res["k_fit"]}
        rng = 0.5
        tiles = [
            [(beauty, "scene"), (grey(im["ref"]), f"Monte Carlo shadow, r={TABLE_RADIUS:g}")]
            + [(error_picture(im["errors"][f"shadow-{key}"], im["hit"], rng, im["lit"]),
                f"{label}" + (f", k={k[key]:.3g}" if key in k else ""))
               for key, label, *_ in SHADOWS],
            [(grey(im["ao_ref"]), "Monte Carlo AO")]
            + [(error_picture(im["errors"][f"ao-{key}"], im["hit"], rng), label)
               for key, label, *_ in AOS],
        ]
        # small (CPU) runs are shown at twice their size, pixel for pixel
        zoom = 2 if size[0] < 320 else 1
        tiles = [[(np.repeat(np.repeat(t, zoom, 0), zoom, 1), c) for t, c in row] for row in tiles]
        w, h = size[0] * zoom, size[1] * zoom
        cap = 16
        cols = max(len(row) for row in tiles)
        sheet = Image.new("RGB", (cols * w, len(tiles) * (h + cap) + cap), (24, 24, 24))
        draw = ImageDraw.Draw(sheet)
        for y, row in enumerate(tiles):
            for x, (tile, caption) in enumerate(row):
                sheet.paste(Image.fromarray(tile), (x * w, y * (h + cap) + cap))
                draw.text((x * w + 4, y * (h + cap) + 2), caption, fill=(230, 230, 230))
        draw.text((4, len(tiles) * (h + cap) + 2),
                  f"{name}: approximation minus reference; blue = too dark, red = too bright, "
                  f"full colour at +-{rng:g} (bar: -{rng:g} bottom, +{rng:g} top); grey: "
                  f"facing away from the light (not counted)",
                  fill=(230, 230, 230))
        path = IMAGES / f"approximations-{_slug(name)}.png"
        IMAGES.mkdir(parents=True, exist_ok=True)
        sheet.save(path)
        written.append(path)
    return written


def update_readme(text: str) -> bool:
    """Put the table between the README's marker comments; False when the markers are
    missing."""
    readme = README.read_text()
    if BEGIN not in readme or END not in readme:
        return False
    before, rest = readme.split(BEGIN, 1)
    _, after = rest.split(END, 1)
    README.write_text(f"{before}{BEGIN}\n{text}{END}{after}")
    return True


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.approximations",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--size", default="160x90", help="image size (default: 160x90)")
    p.add_argument("--samples", type=int, default=128,
                   help="reference samples per pixel (default: 128)")
    p.add_argument("--report", action="store_true",
                   help="write benchmarks/results/<machine>-approximations.{json,md}, the error "
                        "images in docs/images and the README table")
    p.add_argument("--name", default=None, help="machine name for the results files")
    args = p.parse_args(argv)
    size = tuple(int(v) for v in args.size.lower().split("x"))
    renderer = GLRenderer.shared().info["renderer"]
    t0 = time.perf_counter()
    res, images = measure(size, args.samples, progress=sys.stderr.isatty())
    res["machine"] = args.name or machine_name(renderer)
    res["renderer"] = renderer
    res["seconds"] = time.perf_counter() - t0
    text = table(res)
    print(text)
    if args.report:
        RESULTS.mkdir(parents=True, exist_ok=True)
        stem = RESULTS / f"{res['machine']}-approximations"
        stem.with_suffix(".json").write_text(json.dumps(res, indent=2) + "\n")
        stem.with_suffix(".md").write_text(
            f"# Approximations against the Monte Carlo reference ({res['machine']})\n\n"
            f"`python -m benchmarks.approximations --report --size {res['size']} --samples "
            f"{res['samples']}` on {renderer}, {res['seconds']:.0f} s.\n\n{text}")
        for path in write_images(res, images):
            print(f"wrote {path.relative_to(ROOT)}")
        print("README table updated" if update_readme(text)
              else "README: no approximations-table markers, table not written")
        print(f"wrote {stem.relative_to(ROOT)}.json and .md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
