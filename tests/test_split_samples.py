"""Anti-aliasing samples one dispatch each on llvmpipe (render/gl.py, main_compute.glsl).

Mesa's llvmpipe ends every loop of a shader invocation once all its loops together have run
65535 iterations. Sixteen samples of a pixel of the 100,000-tree forest run more than that
(each march step, shadow step and normal tap searches the instance grid's lists), so whole
blocks of pixels came out with their shadow searches cut short: darker than the NumPy twin,
the reference of the speckle counts among them. There the compute path now plans a pixel in
one dispatch and shades each sample in another, with renderAA's arithmetic in its order: the
same bytes where nothing was cut, and the twin's picture where something was."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sdfray import codegen
from sdfray.default_scene import default_scene
from sdfray.library import evaluate
from sdfray.library.antialias import renderAA
from sdfray.loader import load_scene

FOREST = Path(__file__).resolve().parents[1] / "examples/large/forest.py"
LOOPS = """#version 430
layout(local_size_x = 8) in;
layout(std430, binding = 0) buffer Out { int counted[]; };
uniform int u_inner;
void main() {
    int c = 0;
    for (int i = 0; i < 1000; i++) {
        for (int j = 0; j < u_inner; j++) c++;
    }
    counted[gl_GlobalInvocationID.x] = c;
}
"""


def tile(gl, scene, x0, y0, w, h, width, height):
    frame = gl.prepare(scene, width, height, mode="compute")
    frame.tiles = [(x0, y0, w, h)]
    frame.draw(0)
    return frame.read(0)[:, :, :3].astype(int)


def test_llvmpipe_ends_an_invocations_loops_after_65535_iterations(gl):
    """The driver fact the split is for (and the split is on only where it holds)."""
    if not gl.split_samples:
        pytest.skip(f"not a CPU rasteriser: {gl.info['renderer']}")
    prog = gl.ctx.compute_shader(LOOPS)
    out = gl.ctx.buffer(reserve=4 * 8)
    out.bind_to_storage_buffer(0)
    counted = {}
    for inner in (60, 70):
        prog["u_inner"].value = inner
        prog.run(1)
        counted[inner] = np.frombuffer(out.read(), np.int32)
    assert (counted[60] == 60_000).all()
    assert (counted[70] < 65_535).all()  # 70,000 asked for, cut short


@pytest.mark.parametrize("aa, edges", [(2, True), (3, False), (4, True)])
def test_split_samples_are_the_one_dispatch_bytes(gl, aa, edges):
    """Where no loop is cut (the default scene), the passes give renderAA's bytes."""
    scene = default_scene()
    scene.shading.aa, scene.shading.aa_edges = aa, edges
    before = gl.split_samples
    try:
        pictures = {}
        for split in (False, True):
            gl.split_samples = split
            pictures[split] = gl.render(scene, 160, 90, mode="compute")
            assert (gl.prepare(scene, 160, 90, mode="compute").aa_passes
                    == (aa * aa + 1 if split else 0))  # fmt: skip
    finally:
        gl.split_samples = before
    assert pictures[True].std() > 10
    np.testing.assert_array_equal(pictures[True], pictures[False])


def test_views_other_than_beauty_and_aa_1_stay_one_dispatch(gl):
    scene = default_scene()
    before = gl.split_samples
    try:
        gl.split_samples = True
        assert gl.prepare(scene, 32, 18, mode="compute").aa_passes == 5
        assert gl.prepare(scene, 32, 18, mode="compute", view="shadow").aa_passes == 0
        scene.shading.aa = 1
        assert gl.prepare(scene, 32, 18, mode="compute").aa_passes == 0
    finally:
        gl.split_samples = before


def test_sixteen_samples_of_the_forest_are_the_twins(gl):
    """A 16 x 8 block of the forest at 1280x720 with 4 x 4 samples on every pixel: in one
    dispatch on llvmpipe most of it is darker than the twin (loops cut short); split, every
    pixel is within 1/255 of it."""
    scene = load_scene(str(FOREST))
    # the outlier pass would look at the tile alone: this compares renderAA's pixels
    scene.shading.aa, scene.shading.aa_edges, scene.shading.aa_outliers = 4, False, False
    x0, y0, w, h = 708, 240, 16, 8
    compiled = codegen.compile_sdf(scene.sdf)
    g = evaluate.scene_globals(scene, compiled, width=1280, height=720)
    ys, xs = np.mgrid[y0 : y0 + h, x0 : x0 + w]
    frag = np.stack([xs.ravel() + 0.5, 720 - ys.ravel() - 0.5], -1).astype(np.float32)
    twin = np.round(np.clip(renderAA(g, frag), 0, 1) * 255).astype(int).reshape(h, w, 3)
    split = tile(gl, scene, x0, y0, w, h, 1280, 720) if gl.split_samples else None
    before = gl.split_samples
    try:
        gl.split_samples = False
        whole = tile(gl, scene, x0, y0, w, h, 1280, 720)
    finally:
        gl.split_samples = before
    if split is None:  # a GPU: one dispatch is all it takes
        assert np.abs(whole - twin).max() <= 1
        return
    assert (np.abs(whole - twin).max(axis=2) > 8).mean() > 0.3  # the defect, on llvmpipe
    assert np.abs(split - twin).max() <= 1


@pytest.mark.parametrize("aa", [1, 2])
def test_float_output_split_is_the_fragment_paths_values(gl, aa):
    """On llvmpipe float output (.exr, .npy) takes the split samples too; the values are the
    fragment path's (one invocation per pixel, which the loop budget may cut on a heavy
    scene), and quantized they are render()'s bytes."""
    if not gl.split_samples:
        pytest.skip(f"not a CPU rasteriser: {gl.info['renderer']}")
    scene = default_scene()
    scene.shading.aa = aa
    # a size of its own, so the fragment path's float targets are made during this draw (an
    # outlier round once sampled a target made after its picture was bound, and drew black)
    w, h = 96 + aa, 54
    split = gl.render_float(scene, w, h)
    frame = gl.prepare(scene, w, h, mode="fragment")
    frame.dtype = "f4"
    fragment = frame.draw_all(w, h, np.float32)
    assert split.std() > 0.05
    np.testing.assert_allclose(split, fragment, atol=1e-6)
    np.testing.assert_array_equal(np.round(np.clip(split, 0, 1) * 255).astype(np.uint8),
                                  gl.render(scene, w, h, mode="compute"))
