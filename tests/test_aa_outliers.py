"""The outlier pass (outliers.glsl, main_outliers.glsl, main_compute.glsl, main_fragment.glsl,
render/gl.py): after
the picture, a pixel that differs from all 8 neighbours by more than outlier_contrast is shaded
again with outlier_aa x outlier_aa samples, with its 8 neighbours. Every other pixel keeps its
bytes, and a pixel shaded again is the aa = outlier_aa render's pixel, on every path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import sdfray as sr
from sdfray import codegen
from sdfray.default_scene import default_scene
from sdfray.library import evaluate, quantize, render_reference
from sdfray.library.outliers import aaIsolated, aaNearOutlier
from sdfray.render.image import speckle_count

W, H = 160, 90


def _globals(scene, width=W, height=H):
    return evaluate.scene_globals(scene, codegen.compile_sdf(scene.sdf), width=width,
                                  height=height)  # fmt: skip


def _without_pass(scene):
    scene.shading.aa_outliers = False
    return scene


def test_isolated_is_a_pixel_unlike_all_eight_neighbours():
    g = _globals(default_scene())
    first = np.full((7, 7, 3), 0.5, np.float32)
    first[3, 3] = 0.5 + 2 * g.u_aaOutlier      # an outlier
    first[1, 5, 2] = 0.5 + 2 * g.u_aaOutlier   # one channel is enough
    first[0, 0] = 1.0                           # the border is never one
    first[5, 1:3] = 1.0                         # two together are an edge, not an outlier
    isolated = aaIsolated(g, first)
    assert sorted(zip(*np.nonzero(isolated))) == [(1, 5), (3, 3)]
    near = aaNearOutlier(g, first)
    assert near.sum() == 17 and near[2:5, 2:5].all() and near[0:3, 4:7].all()
    first[3, 4] = first[3, 3] - g.u_aaOutlier / 2   # a neighbour within the contrast
    assert not aaIsolated(g, first)[3, 3]


@pytest.mark.parametrize("mode", ["compute", "fragment"])
def test_outliers_get_the_outlier_samples_and_the_rest_keeps_its_bytes(gl, mode):
    """The rounds replayed from two renders without the pass: the picture and the 16-sample
    one. Each round shades the neighbourhoods of the picture's outliers that no round shaded
    yet; the result is those pixels of the 16-sample render and the rest of the picture."""
    scene = default_scene()
    g = _globals(scene)
    assert g.u_aaOutlierRounds >= 2
    picture = gl.render_float(_without_pass(default_scene()), W, H)
    dense = _without_pass(default_scene())
    dense.shading.aa, dense.shading.aa_edges = scene.shading.outlier_aa, False
    dense = gl.render_float(dense, W, H)
    shaded = np.zeros((H, W), bool)
    found = []
    for _ in range(g.u_aaOutlierRounds):
        near = aaNearOutlier(g, picture) & ~shaded
        picture[near] = dense[near]
        shaded |= near
        found.append(int(near.sum()))
    assert 20 < shaded.sum() < 0.1 * W * H and found[1] > 0   # the second round found more
    with_pass = gl.render(scene, W, H, mode=mode)
    np.testing.assert_array_equal(with_pass, quantize(picture))
    without = gl.render(_without_pass(default_scene()), W, H, mode=mode)
    assert (with_pass[shaded] != without[shaded]).any()
    np.testing.assert_array_equal(with_pass[~shaded], without[~shaded])


def test_the_twin_takes_the_same_pass(gl):
    scene = default_scene()
    twin = render_reference(scene, W, H).astype(int)
    glp = gl.render(scene, W, H).astype(int)
    assert np.abs(twin - glp).max() <= 1
    assert (np.abs(twin - glp).max(axis=-1) > 0).mean() < 0.002
    without = render_reference(_without_pass(default_scene()), W, H).astype(int)
    assert (np.abs(twin - without).max(axis=-1) > 0).sum() > 20


def test_float_output_takes_the_pass(gl):
    scene = default_scene()
    floats = gl.render_float(scene, W, H)
    np.testing.assert_array_equal(np.round(np.clip(floats, 0, 1) * 255).astype(np.uint8),
                                  gl.render(scene, W, H, mode="compute"))


def test_a_sphere_smaller_than_a_pixel_is_no_speckle():
    """Small bright spheres on a dark ground, a few sample offsets wide: at aa 2 some pixels
    catch one in one of four samples and stand out from all their neighbours; the pass
    shades them and their neighbours at 4 x 4, as a 16-sample render would."""
    rng = np.random.default_rng(3)
    centres = np.c_[rng.uniform(-3, 3, 400), np.zeros(400), rng.uniform(-2, 2, 400)]
    scene = sr.Scene(sr.plane(offset=-0.05) | sr.spheres(centres, 0.012),
                     camera=sr.Camera(position=(0, 6, 0.01), target=(0, 0, 0), fov=60),
                     lights=[sr.DirectionalLight(direction=(0.2, -1, 0.1))],
                     shading=sr.Shading(shadows=False, ao=False))
    dense = dataclasses.replace(scene, shading=sr.Shading(shadows=False, ao=False, aa=4,
                                                          aa_edges=False, aa_outliers=False))
    reference = dense.render(W, H)
    counts = {}
    for on in (False, True):
        scene.shading.aa_outliers = on
        counts[on] = speckle_count(scene.render(W, H), reference=reference)
    assert counts[False] > 5
    assert counts[True] == 0


def test_the_chapter_preset_and_aa_1_have_no_pass(gl):
    scene = default_scene()
    assert gl.prepare(scene, 32, 18).outlier_side == 4
    assert gl.prepare(scene, 32, 18, view="shadow").outlier_side == 0
    scene.shading.use_preset("chapter")
    assert not scene.shading.aa_outliers
    assert gl.prepare(scene, 32, 18).outlier_side == 0
    scene = default_scene()
    scene.shading.aa = 1
    assert gl.prepare(scene, 32, 18).outlier_side == 0
