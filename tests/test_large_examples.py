"""The large-scene examples (examples/large/): each loads as `sdfray render` loads it, holds the
copies it promises as instance sets, and draws a picture in which the copies show; the
million-sphere sheet compiles to the very shader of ten spheres."""

from __future__ import annotations

import runpy
from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np
import pytest

import sdfray as sr
from sdfray import codegen
from sdfray.loader import load_scene

LARGE = Path(__file__).resolve().parents[1] / "examples" / "large"
# each example, the fewest copies it must hold and whether they are exactly that many
COUNTS = {"particles": (1_000, False), "forest": (100_000, True), "stress": (1_000_000, True)}
SLOW = {"stress"}   # building the grid of a million copies takes seconds on 2 cores


def each(names):
    return pytest.mark.parametrize("name", [
        pytest.param(n, marks=[pytest.mark.slow] if n in SLOW else []) for n in names])


@cache
def module(name: str) -> dict:
    """The example's globals (run once per session: the 1M one takes seconds)."""
    return runpy.run_path(str(LARGE / f"{name}.py"))


def instance_sets(tree: sr.SDF) -> list:
    """Every instances node in the tree."""
    found, todo = [], [tree]
    while todo:
        node = todo.pop()
        if node.op == "instances":
            found.append(node)
        todo.extend(node.children)
    return found


def without_instances(tree: sr.SDF) -> sr.SDF | None:
    """The tree with the union members that hold instances left out (the floor and props)."""
    if tree.op != "union":
        return None if instance_sets(tree) else tree
    kept = [k for k in map(without_instances, tree.children) if k is not None]
    return sr.union(*kept) if len(kept) > 1 else (kept[0] if kept else None)


def test_every_large_example_is_covered():
    assert {p.stem for p in LARGE.glob("*.py")} >= set(COUNTS) | {"molecule"}


@each(COUNTS)
def test_example_loads_with_its_instance_count(name):
    scene = load_scene(str(LARGE / f"{name}.py"))
    assert isinstance(scene, sr.Scene)
    sets = instance_sets(scene.sdf)
    total = sum(len(s.args["data"]) for s in sets)
    least, exact = COUNTS[name]
    assert (total == least) if exact else (total >= least), total
    assert len(sets) == 1  # one template shape, however many copies
    (data,) = codegen.compile_sdf(scene.sdf).program.instances  # data, not code
    np.testing.assert_array_equal(np.sort(data.grid.index), np.arange(total))  # each copy once


@pytest.mark.gl
@each(COUNTS)
def test_example_draws_its_copies(gl, name):
    scene = module(name)["scene"]
    picture = gl.render(scene, 64, 36)
    assert picture.std() > 10, picture.std()  # a picture, not a blank frame
    assert 20 < picture.mean() < 235, picture.mean()  # neither black nor blown out
    bare = gl.render(replace(scene, sdf=without_instances(scene.sdf)), 64, 36)
    changed = (np.abs(picture.astype(int) - bare).max(axis=2) > 24).mean()
    assert changed > 0.2, changed  # the copies cover a good part of the frame


def test_particles_come_from_a_deterministic_simulation():
    g = module("particles")
    again, speeds = g["simulate"]()
    np.testing.assert_array_equal(again, g["positions"])
    assert (again[:, 1] >= g["RADIUS"] - 1e-12).all()  # the floor stops them
    assert 2.0 < again[:, 1].max() < 4.0  # the jet rises, gravity brings it back
    assert speeds.min() < 0.5 < 3.0 < speeds.max()  # some at rest, some still fast


def test_forest_trees_stand_on_the_ground():
    g = module("forest")
    pos, scales = g["positions"], g["scales"]
    base = pos[:, 1] - g["MID"] * scales
    np.testing.assert_allclose(base, g["ground_height"](pos[:, 0], pos[:, 2]), atol=1e-9)
    assert (base > 0.5).mean() > 0.1  # some stand on the hills
    q = g["rotations"]
    assert np.allclose(q[:, [0, 2]], 0) and q[:, 1].std() > 0.3  # turns about y, all different
    assert 4 <= len(np.unique(g["colours"], axis=0)) <= 8


@pytest.mark.slow
def test_a_million_spheres_compile_to_the_shader_of_a_few():
    """The copies are data: the sheet's shader is byte for byte that of one sphere of each of
    its colours (the number of distinct colours sizes the material table, so it is kept)."""
    g = module("stress")
    million = g["scene"]
    assert len(instance_sets(million.sdf)[0].args["data"]) == 1_000_000
    _, rows = np.unique(g["colours"], axis=0, return_index=True)
    assert len(rows) == 32
    few = g["ripple"](g["centres"][rows], g["colours"][rows], inline=False)
    assert codegen.compose(codegen.compile_sdf(million.sdf), "compute") == codegen.compose(
        codegen.compile_sdf(few.sdf), "compute")
