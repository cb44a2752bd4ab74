"""The oracle: GL (Mesa llvmpipe here, a compute shader) against the NumPy twin on a corpus
of small scenes (tests/corpus/*.py, one idea each) covering every primitive, operator,
transform, domain operator, material case, light setup, feature toggle and view mode.

For each scene: the 160x90 picture (PSNR and per-pixel thresholds) and the distances and
material ids of sceneSDF at 10,000 random points in the scene's bounds (main_points.glsl vs
sdfray.reference). A corpus file defines `scene`, and may define `bounds = (lo, hi)`.
"""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest
from _oracle import compare_distances, compare_images

from sdfray.scene.scene import VIEWS
from sdfray.scene.sdf import OPS

CORPUS_DIR = Path(__file__).parent / "corpus"
CORPUS = sorted(CORPUS_DIR.glob("*.py"))
NAMES = [p.stem for p in CORPUS]
_loaded: dict[str, tuple] = {}


def load(name: str):
    if name not in _loaded:
        ns = runpy.run_path(str(CORPUS_DIR / f"{name}.py"), run_name="__sdfray_scene__")
        _loaded[name] = (ns["scene"], ns.get("bounds"))
    return _loaded[name]


def test_corpus_is_large_enough_and_covers_every_operation():
    assert len(CORPUS) >= 24
    used, smooth, limited, euler_or_orient = set(), set(), False, set()
    for name in NAMES:
        scene, _ = load(name)
        for node in scene.sdf.walk():
            used.add(node.op)
            if node.spec.kind == "combine" and (
                not isinstance(node.args["k"], float) or node.args["k"] > 0
            ):
                smooth.add(node.op)
            if node.op == "repeat" and node.args["count"] is not None:
                limited = True
    ops = {n for n, s in OPS.items() if s.kind in ("primitive", "combine", "domain")}
    assert ops - used == set(), f"no corpus scene uses {sorted(ops - used)}"
    assert smooth == {"union", "intersection", "difference"}, smooth
    assert limited, "no corpus scene uses a limited repeat"
    del euler_or_orient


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
