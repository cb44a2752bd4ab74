"""The GLSL shading library and its NumPy twin, side by side: each ``name.glsl`` here has a
``name.py`` beside it holding a float32 twin of every function of the GLSL file, with the same
names and constants, following the GLSL line by line. The twin is the test oracle of the GL
runtimes, the engine of ``Scene.distance`` / ``Scene.material_at``, and the no-GL backend
(``backend="numpy"``).

    uniforms.glsl     uniforms.py     Globals (the uniforms as g.u_xxx), featureOn
    primitives.glsl   primitives.py   sdSphere, sdBox, ...
    operators.glsl    operators.py    opUnion, opSmoothUnion, opTwist, surfUnion, ...
    shapes2d.glsl     shapes2d.py     sdCircle, polygonEdge, op2Union, sdExtrude, ...
    (generated)       evaluate.py     sceneSDF, sceneMaterial, surfaceOf
    march.glsl        march.py        cameraRay, march
    shading.glsl      shading.py      getNormal, softShadow, ambientOcclusion, ...
    montecarlo.glsl   montecarlo.py   referenceSums, visibleTo, sampleLight, ...
    views.glsl        views.py        renderPixel, heatRamp, materialColor, errorRamp
    outliers.glsl     outliers.py     aaIsolated, aaNearOutlier
    antialias.glsl    antialias.py    renderAA, pixelCone, pixelHasEdge, aaOffset
    main_compute.glsl render_reference below: one renderAA per pixel, the outlier pass, RGBA8
    (pixel_list.glsl, main_outliers.glsl: the compute passes' lists; the twin shades directly)

How close to GL (Mesa llvmpipe, measured): llvmpipe does not contract a*b+c into an FMA and
divides exactly, as NumPy does; its RGBA8 store rounds ties to even (``quantize``). What still
differs is at the last bit: mix() is the GLSL formula x*(1-a) + y*a here while Mesa evaluates
x + a*(y-x) when a is not a constant, and sin/cos/tan/exp/log/pow are the driver's
approximations. So distances agree to ~2e-7 of the scene size, pictures to ~80-95 dB PSNR; a ray
whose last march step lands within an ulp of u_hitEps can hit in one backend and miss in the
other (a single pixel at the horizon of one corpus scene does).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from . import (
    antialias,
    evaluate,
    instances,
    march,
    montecarlo,
    operators,
    outliers,
    primitives,
    shading,
    shapes2d,
    uniforms,
    views,
)
from .twins import twins_of

F32 = np.float32

#: rays per batch: bounds the memory of a render (a few dozen MB at most)
TILE_RAYS = 65536


#: every twin by its GLSL name (functions defined in the twin modules)
TWINS: dict[str, Callable] = twins_of(uniforms, primitives, operators, shapes2d, instances,
                                      evaluate, march, shading, montecarlo, views, outliers,
                                      antialias)


def quantize(color) -> np.ndarray:
    """float colours -> uint8 as GL stores a float into an RGBA8 image: round(clamp(x, 0, 1) *
    255), ties to even (what Mesa llvmpipe does, checked bit for bit); NaN stores 0."""
    x = np.nan_to_num(np.asarray(color, F32), nan=0.0)
    return np.rint(np.clip(x, 0.0, 1.0) * F32(255.0)).astype(np.uint8)


def render_reference(scene, width: int, height: int, view: str = "beauty",
                     progress: Callable[[float], None] | None = None,
                     dtype=np.uint8) -> np.ndarray:
    """The picture as uint8 (height, width, 3), row 0 = top: main_compute.glsl's twin.
    Every knob is read from codegen.scene_uniforms, the dict the GL backend consumes.
    progress(fraction) is called after each batch of rows. dtype=np.float32: the colours
    before the 8-bit store (as GL's render_float)."""
    from .. import codegen

    compiled = codegen.compile_sdf(scene.sdf)
    u = codegen.scene_uniforms(scene, compiled, width, height, view)
    g = evaluate.scene_globals(scene, compiled, u)
    outlier_pass = antialias.aaOutlierPass(g)
    picture = np.empty((height, width, 3), F32)
    xs = np.arange(width, dtype=F32)
    rows = max(1, TILE_RAYS // width)
    # row 0 of the image is the top row; fragCoord counts from the bottom as gl_FragCoord
    centres = np.stack([xs[None, :] + F32(0.5) + np.zeros((height, 1), F32),
                        g.u_resolution[1] - np.arange(height, dtype=F32)[:, None] - F32(0.5)
                        + np.zeros((1, width), F32)], axis=-1)  # fmt: skip
    for y0 in range(0, height, rows):
        y1 = min(height, y0 + rows)
        color = antialias.renderAA(g, centres[y0:y1].reshape(-1, 2))
        picture[y0:y1] = color.reshape(y1 - y0, width, 3)
        if progress is not None:
            progress(y1 / height * (0.95 if outlier_pass else 1.0))
    # main_compute's rounds of the outlier pass, over the whole picture (GL: each tile); a
    # pixel a round shaded keeps its colour after (GL: alpha 2)
    shaded = np.zeros((height, width), bool)
    for _round in range(g.u_aaOutlierRounds if outlier_pass else 0):
        near = outliers.aaNearOutlier(g, picture) & ~shaded
        at = np.nonzero(near)
        for i in range(0, len(at[0]), TILE_RAYS):
            part = tuple(a[i : i + TILE_RAYS] for a in at)
            picture[part] = antialias.renderAA(g, centres[part], True)
        shaded |= near
    if progress is not None and outlier_pass:
        progress(1.0)
    return picture if np.dtype(dtype) == np.float32 else quantize(picture)


def _points(points, where: str) -> np.ndarray:
    from ..scene.errors import SceneError

    try:
        p = np.asarray(points, dtype=F32)
    except (TypeError, ValueError):
        raise SceneError(f"points must be numbers, got {type(points).__name__}", where) from None
    if p.ndim == 0 or p.shape[-1] != 3:
        raise SceneError(f"points must be an array of shape (..., 3), got shape {p.shape}",
                         where)  # fmt: skip
    return p


def _scene_sdf(scene, points, where: str) -> tuple[np.ndarray, np.ndarray]:
    p = _points(points, where)
    g = evaluate.scene_globals(scene)
    flat = p.reshape(-1, 3)
    out = np.empty((flat.shape[0], 2), F32)
    for i in range(0, flat.shape[0], TILE_RAYS):
        out[i : i + TILE_RAYS] = g.sceneSDF(flat[i : i + TILE_RAYS])
    return p, out.reshape(p.shape[:-1] + (2,))


def scene_distance(scene, points) -> np.ndarray:
    """sceneSDF(p).x at points (..., 3): signed distances, float32, shape (...)."""
    return _scene_sdf(scene, points, "distance")[1][..., 0]


def scene_material_at(scene, points) -> np.ndarray:
    """sceneSDF(p).y at points (..., 3): material ids (indices into the compiled material
    table; 0 = the default material), int32, shape (...)."""
    return _scene_sdf(scene, points, "material_at")[1][..., 1].astype(np.int32)


__all__ = ["TWINS", "quantize", "render_reference", "scene_distance", "scene_material_at"]
