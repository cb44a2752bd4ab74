"""Smooth unions of instances (k > 0): the field is the fold, nearest first, of the nearest
copies with the library's smooth union, exact near surfaces and a lower bound everywhere;
the GL shader and the NumPy twin draw the same picture; shaders compile for both targets."""

from __future__ import annotations

import numpy as np
import pytest
from _util import glslang_check, psnr

import sdfray as sr
from sdfray import codegen
from sdfray.library.operators import opSmoothUnion
from sdfray.scene.instances import BLEND_MAX

RNG = np.random.default_rng(7)
CAM = sr.Camera(position=(0, 2.5, 7), target=(0, 0, 0))


def blob(n=300, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(-2, 2, (n, 3)), rng.uniform(0.15, 0.3, n)


def folded(points, pos, rad, k):
    """The definition, by brute force: every copy's distance, the BLEND_MAX nearest folded
    nearest first with the library's smooth union."""
    d = np.linalg.norm(points[:, None] - pos[None], axis=2) - rad[None]
    w = np.sort(d, axis=1)[:, :BLEND_MAX].astype(np.float32)
    res = w[:, 0]
    for i in range(1, w.shape[1]):
        pair = opSmoothUnion(np.stack([res, 0 * res], -1), np.stack([w[:, i], 0 * res], -1),
                             np.float32(k))  # fmt: skip
        res = pair[:, 0]
    return res


@pytest.mark.parametrize("solid", [True, False])
def test_the_field_is_the_fold_near_surfaces_and_a_lower_bound_elsewhere(solid):
    pos, rad = blob()
    k = 0.2
    tree = (sr.spheres(pos, rad, k=k, inline=False) if solid else
            sr.instances(sr.sphere(1.0).scale(1.0), pos, scales=rad, k=k, radius=1.0,
                         inline=False))  # fmt: skip
    assert codegen.compile_sdf(tree).program.instances[0].k == k
    pts = RNG.uniform(-3, 3, (4000, 3))
    got = sr.Scene(tree).distance(pts)
    want = folded(pts, pos, rad, k)
    near = want < 0.3
    assert near.sum() > 500
    np.testing.assert_allclose(got[near], want[near], atol=2e-6)
    assert (got <= want + 2e-6).all()
    # blending is real: somewhere the fold is well below the nearest copy
    nearest = (np.linalg.norm(pts[:, None] - pos[None], axis=2) - rad[None]).min(axis=1)
    assert (nearest - want).max() > 0.04


def test_the_fold_does_not_depend_on_the_copies_order():
    pos, rad = blob(120, seed=3)
    order = RNG.permutation(len(pos))
    a = sr.Scene(sr.spheres(pos, rad, k=0.25, inline=False))
    b = sr.Scene(sr.spheres(pos[order], rad[order], k=0.25, inline=False))
    pts = RNG.uniform(-2.5, 2.5, (3000, 3))
    np.testing.assert_allclose(a.distance(pts), b.distance(pts), atol=2e-6)


def test_a_smooth_set_is_never_written_out_unless_asked():
    pos, rad = blob(10)
    assert codegen.compile_sdf(sr.spheres(pos, rad, k=0.2)).program.instances  # data
    assert not codegen.compile_sdf(sr.spheres(pos, rad, k=0.2, inline=True)).program.instances
    assert codegen.compile_sdf(sr.spheres(pos, rad)).program.instances == ()  # hard: written


@pytest.mark.gl
def test_gl_and_numpy_draw_the_same_smooth_molecule(gl):
    pos, rad = blob(60, seed=5)
    colours = np.where(np.arange(60)[:, None] % 2, [0.9, 0.2, 0.1], [0.2, 0.4, 0.9])
    scene = sr.Scene(sr.spheres(pos * 0.7, rad * 1.3, colors=colours, k=0.3, inline=False)
                     | sr.plane(y=-2.2), camera=CAM)  # fmt: skip
    a = gl.render(scene, 64, 36)
    b = scene.render(64, 36, backend="numpy")
    assert a.std() > 10
    assert psnr(a, b) >= 40.0, psnr(a, b)
    hard = sr.Scene(sr.spheres(pos * 0.7, rad * 1.3, colors=colours, inline=False)
                    | sr.plane(y=-2.2), camera=CAM)  # fmt: skip
    assert psnr(a, gl.render(hard, 64, 36)) < 35.0  # the blend shows


@pytest.mark.parametrize("entry, stage", [("compute", "comp"), ("webgl", "frag")])
def test_smooth_instance_shaders_compile_as_glsl_430_and_es_300(tmp_path, entry, stage):
    pos, rad = blob(40)
    tree = sr.instances(sr.torus(0.5, 0.1), pos, scales=rad, k=0.1, inline=False) \
        | sr.spheres(pos, rad, k=0.2, inline=False)  # fmt: skip
    path = tmp_path / f"smooth.{stage}"
    path.write_text(codegen.compose(codegen.compile_sdf(tree), entry))
    glslang_check(path)


def test_a_smooth_set_keeps_its_k_in_json():
    pos, rad = blob(50)
    scene = sr.Scene(sr.spheres(pos, rad, k=0.15, inline=False))
    back = sr.Scene.from_json(scene.to_json())
    assert back.sdf == scene.sdf and back.sdf.args["k"] == 0.15
    pts = RNG.uniform(-2.5, 2.5, (500, 3))
    np.testing.assert_array_equal(back.distance(pts), scene.distance(pts))
