"""The oracle: GL (Mesa llvmpipe here, a compute shader) against the NumPy twin on a corpus
of small scenes (tests/corpus/*.py, one idea each) covering every primitive, operator,
transform, domain operator, material case, light setup, feature toggle and view mode.

For each scene: the 160x90 picture (PSNR and per-pixel thresholds) and the distances and
material ids of sceneSDF at 10,000 random points in the scene's bounds (main_points.glsl vs
sdfray.library). A corpus file defines `scene`, and may define `bounds = (lo, hi)`.
"""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest
from _oracle import compare_distances, compare_images

from sdfray.scene.scene import Shading
from sdfray.scene.sdf import OPS
from sdfray.scene.settings import VIEWS

CORPUS_DIR = Path(__file__).parent / "corpus"
CORPUS = sorted(CORPUS_DIR.glob("*.py"))
NAMES = [p.stem for p in CORPUS]
_loaded: dict[str, tuple] = {}


def load(name: str):
    if name not in _loaded:
        ns = runpy.run_path(str(CORPUS_DIR / f"{name}.py"), run_name="__sdfray_scene__")
        _loaded[name] = (ns["scene"], ns.get("bounds"))
    return _loaded[name]


def test_corpus_is_large_enough_and_covers_everything():
    assert len(CORPUS) >= 24
    used, smooth, light_counts, kinds, off = set(), set(), set(), set(), set()
    limited, params = False, 0
    defaults = {t: getattr(Shading(), t) for t in Shading.TOGGLES}  # flipped = not the default
    for name in NAMES:
        scene, _ = load(name)
        for node in scene.sdf.walk():
            used.add(node.op)
            k = node.args.get("k") if node.spec.kind == "combine" else 0.0
            if not isinstance(k, float) or k > 0:
                smooth.add(node.op)
            limited |= node.op == "repeat" and node.args["count"] is not None
        light_counts.add(len(scene.lights))
        kinds |= {light.kind for light in scene.lights}
        off |= {t for t in Shading.TOGGLES if getattr(scene.shading, t) != defaults[t]}
        params += bool(scene.params())
    ops = {n for n, s in OPS.items() if s.kind in ("primitive", "combine", "domain")}
    assert ops - used == set(), f"no corpus scene uses {sorted(ops - used)}"
    assert smooth == {"union", "intersection", "difference"}, smooth
    assert limited, "no corpus scene uses a limited repeat"
    assert {1, 2, 3, 4} <= light_counts and kinds == {"point", "directional"}
    assert off == set(Shading.TOGGLES), f"toggles never flipped: {set(Shading.TOGGLES) - off}"
    assert params, "no corpus scene has a Param"
    # every view: test_view renders corpus/views.py in each of them


@pytest.mark.parametrize("name", NAMES)
def test_image(gl, name):
    scene, _ = load(name)
    compare_images(name, gl, scene)


@pytest.mark.parametrize("view", [v for v in VIEWS if v != "beauty"])
def test_view(gl, view):
    scene, _ = load("views")
    compare_images(f"views-{view}", gl, scene, view=view)


@pytest.mark.parametrize("name", NAMES)
def test_distances(gl, name):
    scene, bounds = load(name)
    compare_distances(name, gl, scene, bounds, seed=NAMES.index(name))
