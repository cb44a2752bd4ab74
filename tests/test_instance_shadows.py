"""Soft shadows near instance sets: sceneShadowSDF(p, limit) = vec2(step, penumbra). The step
is sceneSDF's distance (a lower bound: the grid cell's bound where no listed copy is nearer),
the penumbra the nearest copy found or, in empty cells far from the lists, an estimate
(sdfray/codegen.py, INSTANCE_SHADOW_SEARCH): close to the true distance where the bound reads
far below it. The library's improved and two-sided shadow loops read the step from .x and the
penumbra from .y; with them the particle heap's shadows match the exact distances' while every
step stays a lower bound."""

from __future__ import annotations

import runpy
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from _util import glslang_check

import sdfray as sr
from sdfray import codegen
from sdfray.library import evaluate
from sdfray.library import instances as I
from sdfray.library import march as M
from sdfray.library import shading as S

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SIZE = (1280, 720)
F32 = np.float32
#: the improved shadows look for a copy wherever the step is below LIMIT times the distance
#: k*h/t needs to darken (the closest approach between two samples can read a little less)
LIMIT = 1.0


@cache
def particles():
    """The particle heap's scene, program and ball set (one solid set of equal balls)."""
    scene = runpy.run_path(str(EXAMPLES / "large/particles.py"))["scene"]
    compiled = codegen.compile_sdf(scene.sdf)
    (s,) = compiled.program.instances
    centres = np.asarray(s.grid.positions, np.float64)
    radii = np.asarray(s.grid.scales, np.float64) * s.radius
    assert s.solid and np.ptp(radii) == 0.0  # equal balls: the nearest centre is the nearest
    return scene, compiled, centres, float(radii[0])


def nearest_ball(centres, radius):
    """The exact distance to a set of equal balls (a k-d tree of the centres)."""
    from scipy.spatial import cKDTree

    tree = cKDTree(centres)

    def exact(p):
        q = np.asarray(p, np.float64).reshape(-1, 3)
        out = np.zeros((len(q), 2), F32)
        out[:, 0] = tree.query(q, workers=-1)[0] - radius
        return out.reshape(np.shape(p)[:-1] + (2,))

    return exact


def heap_shadow_rays():
    """Globals and shadow rays of 200-odd hit points of the particle frame: the heap on the
    floor, left of the nozzle (the speckle test's pixels)."""
    scene, compiled, centres, radius = particles()
    g = evaluate.scene_globals(scene, compiled, width=SIZE[0], height=SIZE[1])
    ys, xs = np.mgrid[500:580:8, 300:460:8]
    frag = np.stack([xs.ravel() + 0.5, SIZE[1] - ys.ravel() - 0.5], -1).astype(F32)
    rd = M.cameraRay(g, frag)
    t = M.march(g, g.u_camPos, rd)[:, 0]
    p = (g.u_camPos + rd * t[:, None])[t > 0]
    ro = p + S.getNormal(g, p) * (g.u_shadowOffset * g.u_hitEps)
    light = np.asarray(S.lightDirection(g, 0, p))
    assert len(p) > 100
    return g, ro, light


def exact_scene(g):
    """The particle scene's sceneSDF with the instance set's exact distance."""
    scene, compiled, centres, radius = particles()
    saved = dict(g.instanceSets)
    g.instanceSets["sceneInstances0"] = nearest_ball(centres, radius)
    sdf = evaluate._executable(compiled.program.sdf, g)
    g.instanceSets.clear()
    g.instanceSets.update(saved)
    return lambda q: sdf(evaluate._soa(q))


@pytest.mark.parametrize("loop, k", [(S.softShadowImproved, 8.0), (S.softShadowImproved, 4.0),
                                     (S.softShadowTwoSided, 8.0), (S.softShadowTwoSided, 4.0)])
def test_the_heaps_soft_shadows_read_true_distances(loop, k):
    """With the step for the penumbra too the heap's shadows are darker than with exact
    distances (the defect: 0.1 on average at k 8, 0.2 at k 4); with the penumbra from
    sceneShadowSDF, as the library's loops read it, they are within 0.02 of them."""
    g, ro, light = heap_shadow_rays()
    exact = exact_scene(g)
    wired = g.sceneShadowSDF

    def run(fn):
        g.sceneShadowSDF = fn
        return loop(g, ro, light[:, :3], F32(g.u_shadowMint), light[:, 3], F32(k))

    def twice(fn):  # one distance for both: the loop as it would read sceneSDF
        return lambda q, limit: np.repeat(fn(q)[:, :1], 2, axis=1)

    exact_shadow = run(twice(exact))
    assert np.mean(exact_shadow - run(twice(g.sceneSDF))) > 0.03  # the defect is there
    assert np.mean(np.abs(exact_shadow - run(wired))) < 0.02


def test_the_shadow_step_is_scene_sdfs_lower_bound_near_the_heap():
    """At points around the balls (in them, in the gaps, out in the open next to them) the
    step is sceneSDF's distance, bitwise, and below the true distance, so no step passes a
    surface; the penumbra is never below the step and nearer the true distance."""
    scene, compiled, centres, radius = particles()
    g = evaluate.scene_globals(scene, compiled, width=64, height=36)
    rng = np.random.default_rng(3)
    pick = rng.integers(0, len(centres), 30_000)
    q = (centres[pick] + rng.normal(0.0, 0.25, (30_000, 3))).astype(F32)
    pair = I.shadow_scene(compiled.program, g)(q)
    np.testing.assert_array_equal(pair[:, 0], g.sceneSDF(q)[:, 0])
    s = compiled.program.instances[0]
    inst = I._shadow_set(s, g, evaluate)(q)
    true = nearest_ball(centres, radius)(q)[:, 0]
    assert (inst[:, 0] <= true + 1e-5).all(), (inst[:, 0] - true).max()
    assert (inst[:, 1] >= inst[:, 0]).all() and (pair[:, 1] >= pair[:, 0]).all()
    assert_penumbra(s.grid, q, inst, true)


def listed(grid, q) -> np.ndarray:
    """Whether each point lies in a cell of the inner grid that lists copies."""
    c = np.floor((q - grid.lo) / grid.cell).astype(np.int64)
    inner = ((c >= 0) & (c < np.asarray(grid.dims))).all(axis=1)
    nx, ny, _ = grid.dims
    flat = np.where(inner, c[:, 0] + nx * (c[:, 1] + ny * c[:, 2]), 0)
    return inner & (grid.count[flat] > 0)


def assert_penumbra(grid, q, pair, true, atol=1e-5):
    """In a cell that lists copies the penumbra is one's distance (never below the true one);
    off the surfaces, where the bound is read, it is nearer the truth than the step, in empty
    cells too (where it is an estimate)."""
    full = listed(grid, q)
    assert (pair[full, 1] >= true[full] - atol).all()
    off = true > 0.05
    assert (pair[off, 1] > pair[off, 0]).mean() > 0.2  # many read more than the bound
    err_step, err_pen = np.abs(pair[:, 0] - true), np.abs(pair[:, 1] - true)
    assert err_pen[off].mean() < 0.5 * err_step[off].mean()
    empty = off & ~full
    assert empty.sum() > 100 and err_pen[empty].mean() < 0.5 * err_step[empty].mean()


def tori(n=60, seed=4, spread=2.0):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-spread, spread, (n, 3))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return pos, q


def test_a_shape_sets_penumbra_is_a_copys_distance_and_its_step_a_lower_bound():
    """Copies of a turned torus (not their balls), enough for margin lists: the step is the
    set's distance, a lower bound of the inline union's; the penumbra a copy's distance where
    the cell lists copies, and nearer the union's than the step."""
    pos, rot = tori(3000, spread=6.0)
    shape = sr.torus(0.5, 0.12)
    tree = sr.instances(shape, pos, rotations=rot, scales=0.15, inline=False)
    inline = sr.instances(shape, pos, rotations=rot, scales=0.15, inline=True)
    scene = sr.Scene(tree | sr.plane(y=-7))
    compiled = codegen.compile_sdf(scene.sdf)
    (s,) = compiled.program.instances
    assert not s.solid and (s.grid.count == 0).any()  # margin lists: empty cells
    g = evaluate.scene_globals(scene, compiled)
    rng = np.random.default_rng(5)
    q = (pos[rng.integers(0, len(pos), 3000)] + rng.normal(0.0, 0.3, (3000, 3))).astype(F32)
    inst = I._shadow_set(s, g, evaluate)(q)
    true = sr.Scene(inline).distance(q).astype(np.float64)
    assert (inst[:, 0] <= true + 1e-4).all(), (inst[:, 0] - true).max()
    assert (inst[:, 1] >= inst[:, 0]).all()
    assert_penumbra(s.grid, q, inst, true, atol=1e-4)
    pair = I.shadow_scene(compiled.program, g)(q)
    np.testing.assert_array_equal(pair[:, 0], g.sceneSDF(q)[:, 0])


def test_without_instances_and_for_smooth_sets_the_penumbra_is_the_step():
    plain = codegen.compile_sdf(sr.sphere(1.0) | sr.box(0.5))
    assert "vec2 sceneShadowSDF(vec3 p, float limit) {\n    return vec2(sceneSDF(p).x);\n}" \
        in plain.glsl
    scene = sr.Scene(sr.sphere(1.0) | sr.box(0.5))
    g = evaluate.scene_globals(scene, plain)
    q = np.random.default_rng(0).normal(0.0, 2.0, (500, 3)).astype(F32)
    pair = I.shadow_scene(plain.program, g)(q)
    np.testing.assert_array_equal(pair[:, 0], g.sceneSDF(q)[:, 0])
    np.testing.assert_array_equal(pair[:, 1], pair[:, 0])
    pos, _ = tori(200)
    smooth = sr.Scene(sr.spheres(pos, 0.15, k=0.1, inline=False) | sr.plane(y=-3))
    compiled = codegen.compile_sdf(smooth.sdf)
    assert compiled.program.instances[0].k > 0
    g = evaluate.scene_globals(smooth, compiled)
    pair = I.shadow_scene(compiled.program, g)(q)
    np.testing.assert_array_equal(pair[:, 0], g.sceneSDF(q)[:, 0])
    np.testing.assert_array_equal(pair[:, 1], pair[:, 0])


def test_steps_reading_a_set_are_written_twice_and_the_rest_once():
    pos, rot = tori(40)
    inst = sr.instances(sr.torus(0.5, 0.1), pos, rotations=rot, scales=0.5, inline=False)
    tree = (inst - sr.sphere(1.0)) | sr.box(0.4).translate((0, 3, 0))
    glsl = codegen.compile_sdf(tree).glsl
    body = glsl[glsl.index("vec2 sceneShadowSDF"):glsl.index("Surface sceneMaterial")]
    assert "sceneInstancesShadow0(p, limit)" in body and "sceneInstances0(p)" not in body
    assert body.count("sdBox(") == 1 and body.count("sdSphere(") == 1  # leaves once
    assert body.count("opDifference(") == 2  # on the steps and on the penumbrae
    result = codegen.compile_sdf(tree).program.sdf.result
    assert f"return vec2({result}.x, {result}Pen.x);" in body


# ---- the GLSL -------------------------------------------------------------------------------


@pytest.fixture
def points_read_shadow_sdf(monkeypatch):
    """codegen composes point queries (main_points) that return sceneShadowSDF."""
    original = codegen.library_source

    def source(name):
        text = original(name)
        if name == "main_points":
            return text.replace("results[i] = sceneSDF(points[i].xyz);",
                                "results[i] = sceneShadowSDF(points[i].xyz, 1e30);")
        return text

    monkeypatch.setattr(codegen, "library_source", source)


@pytest.mark.parametrize("entry, stage", [("compute", "comp"), ("webgl", "frag")])
def test_the_shadows_compile_as_glsl_430_and_es_300(tmp_path, entry, stage):
    pos, rot = tori(30)
    shapes = sr.instances(sr.torus(0.5, 0.1), pos, rotations=rot, scales=0.5, inline=False)
    balls = sr.spheres(pos + 5.0, 0.2, inline=False)
    smooth = sr.spheres(pos - 5.0, 0.2, k=0.1, inline=False)
    tree = sr.union(shapes - sr.sphere(1.0), balls, k=0.2) | smooth | sr.plane(y=-3)
    source = codegen.compose(codegen.compile_sdf(tree), entry)
    # the improved and two-sided loops read it; the chapter's softShadow keeps sceneSDF
    assert source.count("vec2 hp = sceneShadowSDF(") == 2
    path = tmp_path / f"shadows.{stage}"
    path.write_text(source)
    glslang_check(path)


@pytest.mark.gl
def test_gl_and_numpy_agree_on_scene_shadow_sdf(gl, points_read_shadow_sdf):
    """The generated sceneShadowSDF on the GPU (llvmpipe) against its twin, at points around a
    ball set and a torus set."""
    from sdfray.render.points import gl_scene_sdf

    pos, rot = tori(3000, seed=8, spread=6.0)
    balls = sr.spheres(pos, 0.05, inline=False)
    shapes = sr.instances(sr.torus(0.5, 0.12), pos + (0.0, 14.0, 0.0), rotations=rot,
                          scales=0.15, inline=False)  # fmt: skip
    scene = sr.Scene(balls | shapes | sr.plane(y=-7))
    compiled = codegen.compile_sdf(scene.sdf)
    rng = np.random.default_rng(9)
    near = pos[rng.integers(0, 3000, 4000)] + rng.normal(0.0, 0.3, (4000, 3))
    q = np.concatenate([near[:2000], near[2000:] + (0.0, 14.0, 0.0),
                        rng.uniform(-30.0, 30.0, (500, 3))]).astype(F32)  # and far out
    got = gl_scene_sdf(scene, q, renderer=gl, compiled=compiled)
    g = evaluate.scene_globals(scene, compiled)
    want = I.shadow_scene(compiled.program, g)(q)
    assert (want[:, 1] > want[:, 0] + 1e-3).mean() > 0.2  # the penumbra differs from the step
    np.testing.assert_allclose(got, want, atol=2e-5, rtol=1e-5)
