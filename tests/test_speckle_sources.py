"""Where the examples' isolated pixels (speckle, sdfray.render.image.speckle_mask) came from, one
test per cause. Each renders a few small tiles of the example's own 1280x720 frame (the same
pixels as the full picture: a tile is a region of that frame, not a smaller image), around the
pixels that speckled, together with the 16-sample reference tiles the speckle count uses, and
asserts that they are smooth now; the same tiles with the old setting still speckle, so each
test can fail. All without the outlier pass (tests/test_aa_outliers.py), which now also
shades such pixels again, at 16 samples."""

from __future__ import annotations

import runpy
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from sdfray.render.image import speckle_mask

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SIZE = (1280, 720)
R = 4  # a tile reaches this far around its pixel (speckle_mask skips a tile's border)


@cache
def module(path: str) -> dict:
    """The example's globals, run once per session."""
    return runpy.run_path(str(EXAMPLES / path))


def tile(gl, scene, x: int, y: int) -> np.ndarray:
    """The (2R+1)^2 pixels of the scene's SIZE frame centred on pixel (x, y), row 0 = top."""
    frame = gl.prepare(scene, *SIZE, mode="compute")
    frame.tiles = [(x - R, y - R, 2 * R + 1, 2 * R + 1)]  # one region of the full frame
    frame.draw(0)
    return frame.read(0)[:, :, :3].copy()


def speckles(gl, scene, pixels) -> list[tuple[int, int]]:
    """The pixels of `pixels` that speckle in the scene's frame, against the 16-sample
    reference (aa 4 on every pixel) as benchmarks/techniques.py counts them, without the
    outlier pass: each cause here is one the pass would cover up (and it looks at a tile
    alone, these 9 pixels wide)."""
    shading = scene.shading
    aa, edges, outliers = shading.aa, shading.aa_edges, shading.aa_outliers
    found = []
    shading.aa_outliers = False
    for x, y in pixels:
        shading.aa, shading.aa_edges = aa, edges
        img = tile(gl, scene, x, y)
        shading.aa, shading.aa_edges = 4, False
        ref = tile(gl, scene, x, y)
        if speckle_mask(img, reference=ref)[R, R]:
            found.append((x, y))
    shading.aa, shading.aa_edges, shading.aa_outliers = aa, edges, outliers
    return found


# ---- modeling/csg.py: a sharp crease's normal ----------------------------------------------

CSG_PIXELS = [(768, 400)]  # (x, y): where it speckled with 2 x 2 samples at edges


def test_csg_crease_glint_is_sampled_finely_enough(gl):
    """Within normal_eps of a sharp crease the normal's taps read both faces, and their mean
    lights brighter than either face: a glinting band about 1/8 pixel wide (it scales with
    normal_eps). One of 4 samples in it made a lone bright pixel; the example takes 9 (aa 3),
    and one of 9 moves the pixel by less than the threshold."""
    scene = module("modeling/csg.py")["scene"]
    assert scene.shading.aa == 3
    assert speckles(gl, scene, CSG_PIXELS) == []
    scene.shading.aa = 2  # the old setting: the dot is back (the test can fail)
    try:
        assert speckles(gl, scene, CSG_PIXELS) == CSG_PIXELS
        # and it is the crease's band: a narrower one (normal_eps smaller) misses that sample
        scene.shading.normal_eps = 0.0003
        assert speckles(gl, scene, CSG_PIXELS) == []
    finally:
        scene.shading.aa, scene.shading.normal_eps = 3, 0.001


# ---- large/stress.py: the sheet's weave of one-pixel dots ------------------------------------

# (x, y): where it speckled before soft shadows read true distances near instance sets; the last
# one still does
STRESS_PIXELS = [(694, 292), (677, 305), (691, 314), (742, 337), (502, 341), (714, 374),
                 (668, 378), (690, 383), (551, 447), (464, 448), (523, 455)]
STRESS_LEFT = [(523, 455)]


@pytest.mark.slow
def test_stress_sheets_last_dots_are_its_lattice_not_its_shading(gl):
    """The million balls are 2 to 4 pixels wide here, and the gaps between them come and go
    from pixel to pixel: what 4 samples see of them differs from what 16 see. One of these
    pixels still speckles at the example's settings, and it does with shadows, AO and
    specular off too: the lattice's geometry at the pixel scale, not a shading technique. (A
    broad sun, k 4, used to hide them: its penumbra was mostly the grid's bound, too dark.)"""
    scene = module("large/stress.py")["scene"]
    assert speckles(gl, scene, STRESS_PIXELS) == STRESS_LEFT
    shading = scene.shading
    try:
        shading.shadows = shading.ao = shading.specular = False
        assert speckles(gl, scene, STRESS_LEFT) == STRESS_LEFT
    finally:
        shading.shadows = shading.ao = shading.specular = True


# ---- large/forest.py: a sliver of ground a pixel wide ----------------------------------------

FOREST_PIXELS = [(643, 718)]  # (x, y): where it speckled with 2 x 2 samples at edges


def test_forest_sliver_of_ground_is_smooth_now_that_shadows_read_true_distances(gl):
    """Near the camera, at the frame's bottom edge, a sliver of lit ground between two trunks
    is about a pixel wide and runs diagonally. While soft shadows near the trees read the
    instance grid's bound, the ground beside the trunks was too dark and the sliver stood out
    alone: 4 samples caught more of it in one pixel than in its neighbours (the example took 9
    at edges). With the penumbra read from the nearest copy the ground there is lit as the
    exact distances light it, and the pixel is smooth even with one sample: the example takes
    the default 4 again (this guards that)."""
    scene = module("large/forest.py")["scene"]
    assert scene.shading.aa == 2
    assert speckles(gl, scene, FOREST_PIXELS) == []
    scene.shading.aa = 1
    try:
        assert speckles(gl, scene, FOREST_PIXELS) == []
    finally:
        scene.shading.aa = 2


# ---- large/particles.py: highlights and gaps smaller than a pixel ----------------------------

# (x, y): where it speckled with radius 0.035 and the default highlight (specular 0.5,
# shininess 32): highlights narrower than a pixel, all but the last four (gaps of the heap)
PARTICLE_PIXELS = [(812, 392), (828, 415), (284, 434), (915, 477), (345, 525), (829, 528),
                   (427, 534), (591, 651), (596, 292), (580, 242), (500, 260), (471, 347),
                   (367, 543)]


def test_particles_look_is_set_for_balls_a_few_pixels_wide(gl):
    """The old balls were 9 pixels wide, and a shininess-32 highlight on one is narrower than
    a pixel: a lone bright dot wherever it fell on a pixel's centre. The example's balls are
    larger, with a broad faint highlight; none of those pixels speckles now (the picture has
    others: gaps of the heap, see README "Speckle")."""
    g = module("large/particles.py")
    assert speckles(gl, g["scene"], PARTICLE_PIXELS) == []
    old = g["fountain"](*g["simulate"](radius=0.035), radius=0.035, specular=0.5,
                        shininess=32.0)  # the old example (the test can fail)
    old.shading.two_sided_shadows = False   # and the one-sided shadow it speckled with
    assert len(speckles(gl, old, PARTICLE_PIXELS)) >= 3


# ---- soft shadows near instance sets read true distances, not the grid's bound ---------------


def test_soft_shadows_near_instances_read_true_distances():
    """The particle heap's soft shadow through the NumPy twin, with the grid's distance and with
    the exact one (every ball, brute force), at 200 hit points of the frame: the grid's bound
    alone was darker by 0.1 on average (0.2 with the sun's k 4): where a shadow ray leaves the
    heap, the cells it crosses list no nearer ball and return their margin while the true
    distance grows, and k*h/t reads that as a near miss. (The million-ball sheet's shadow
    factor was about 0.35 for about 0.9 with exact distances.) The library's soft shadows read
    sceneShadowSDF, whose penumbra value is the nearest copy found instead (sdfray/codegen.py,
    INSTANCE_SHADOW_SEARCH); the step stays the bound."""
    from sdfray import codegen
    from sdfray.library import evaluate
    from sdfray.library import instances as I
    from sdfray.library import march as M
    from sdfray.library import shading as S

    f32 = np.float32
    scene = module("large/particles.py")["scene"]
    compiled = codegen.compile_sdf(scene.sdf)
    program = compiled.program
    grid, radius = program.instances[0].grid, program.instances[0].radius
    centres = np.asarray(grid.positions, np.float64)
    radii = np.asarray(grid.scales, np.float64) * radius

    def exact(p):
        q = np.asarray(p, np.float64).reshape(-1, 3)
        out = np.zeros((len(q), 2), f32)
        for i in range(0, len(q), 512):
            d = np.linalg.norm(q[i:i + 512, None] - centres[None], axis=-1) - radii[None]
            out[i:i + 512, 0] = d.min(axis=1)
        return out.reshape(np.shape(p)[:-1] + (2,))

    g = evaluate.scene_globals(scene, compiled, width=SIZE[0], height=SIZE[1])
    ys, xs = np.mgrid[500:580:8, 300:460:8]  # the heap on the floor, left of the nozzle
    frag = np.stack([xs.ravel() + 0.5, SIZE[1] - ys.ravel() - 0.5], -1).astype(f32)
    rd = M.cameraRay(g, frag)
    t = M.march(g, g.u_camPos, rd)[:, 0]
    p = (g.u_camPos + rd * t[:, None])[t > 0]
    ro = p + S.getNormal(g, p) * (g.u_shadowOffset * g.u_hitEps)
    light = np.asarray(S.lightDirection(g, 0, p))
    shadow = {}
    for name in ("grid", "exact"):
        if name == "grid":  # vec2(step, penumbra) of the grid
            g.sceneShadowSDF = I.shadow_scene(program, g)
        if name == "exact":  # the same scene with the instance set's exact distance
            g.instanceSets["sceneInstances0"] = exact
            sdf = evaluate._executable(program.sdf, g)
            g.sceneSDF = lambda q, sdf=sdf: sdf(evaluate._soa(q))
            g.sceneShadowSDF = lambda q, limit, sdf=sdf: np.repeat(
                sdf(evaluate._soa(q))[..., :1], 2, axis=-1)
        shadow[name] = np.asarray(S.softShadowImproved(
            g, ro, light[:, :3], f32(g.u_shadowMint), light[:, 3], f32(g.u_lightK[0])))
    assert len(p) > 100
    assert np.mean(shadow["exact"] - shadow["grid"]) < 0.02
