"""The GL-vs-NumPy comparisons shared by test_cross_backend.py and test_chaos.py.

Thresholds: images at 160x90, PSNR >= 40 dB and >= 99.5 % of pixels within 3/255 on
every channel; distances on 10,000 random points in the scene's bounds, max |GL - NumPy| <=
1e-5 * scale, scale = the largest edge of the sampled box; material ids equal at every point.
"""

from __future__ import annotations

import math

import numpy as np
from _util import psnr, save_failure

from sdfray.library import render_reference, scene_distance, scene_material_at
from sdfray.render.points import gl_scene_sdf

WIDTH, HEIGHT = 160, 90
MIN_PSNR = 40.0
MIN_CLOSE = 0.995  # fraction of pixels within CLOSE
CLOSE = 3  # /255, per channel
N_POINTS = 10_000
DIST_TOL = 1e-5  # times the scale of the sampled box


def default_bounds(scene) -> tuple[np.ndarray, np.ndarray]:
    """A cube around the camera target, half as wide as the camera is far from it."""
    pos = np.array(scene.camera.position)
    target = np.array(scene.camera.target)
    half = 0.5 * float(np.linalg.norm(pos - target))
    return target - half, target + half


def compare_images(name: str, gl, scene, view: str = "beauty") -> None:
    gl_img = gl.render(scene, WIDTH, HEIGHT, view=view, mode="compute")
    np_img = render_reference(scene, WIDTH, HEIGHT, view=view)
    assert gl_img.shape == np_img.shape == (HEIGHT, WIDTH, 3)
    p = psnr(gl_img, np_img)
    diff = np.abs(gl_img.astype(np.int16) - np_img.astype(np.int16)).max(axis=-1)
    close = float(np.mean(diff <= CLOSE))
    if p < MIN_PSNR or close < MIN_CLOSE:
        folder = save_failure(name, gl=gl_img, numpy=np_img)
        raise AssertionError(
            f"{name}: GL vs NumPy PSNR {p:.1f} dB (need {MIN_PSNR}), {100 * close:.2f}% of "
            f"pixels within {CLOSE}/255 (need {100 * MIN_CLOSE}), worst {int(diff.max())}/255 at "
            f"{np.unravel_index(int(diff.argmax()), diff.shape)}; images in {folder}"
        )


def compare_distances(name: str, gl, scene, bounds=None, seed: int = 0) -> None:
    lo, hi = (np.asarray(b, dtype=np.float64) for b in (bounds or default_bounds(scene)))
    rng = np.random.default_rng(seed)
    points = rng.uniform(lo, hi, (N_POINTS, 3)).astype(np.float32)
    gl_out = gl_scene_sdf(scene, points, renderer=gl)
    d_np = scene_distance(scene, points)
    ids_np = scene_material_at(scene, points)
    scale = float(np.max(hi - lo))
    tol = DIST_TOL * scale
    d_gl = gl_out[:, 0]
    assert np.array_equal(np.isnan(d_gl), np.isnan(d_np)), f"{name}: NaNs differ"
    err = np.abs(d_gl.astype(np.float64) - d_np.astype(np.float64))
    err = np.nan_to_num(err, nan=0.0)
    worst = int(np.argmax(err))
    assert err[worst] <= tol, (
        f"{name}: |GL - NumPy| distance {err[worst]:.3g} > {tol:.3g} (1e-5 * {scale:g}) at "
        f"{points[worst].tolist()}: GL {d_gl[worst]!r}, NumPy {d_np[worst]!r}"
    )
    ids_gl = gl_out[:, 1].astype(np.int32)
    bad = np.nonzero(ids_gl != ids_np)[0]
    assert bad.size == 0, (
        f"{name}: material ids differ at {bad.size} points, e.g. {points[bad[0]].tolist()}: "
        f"GL {ids_gl[bad[0]]}, NumPy {ids_np[bad[0]]}"
    )
    assert math.isfinite(float(np.nanmax(np.abs(d_np))))
