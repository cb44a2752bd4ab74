"""NumPy twins of views.glsl: the view modes and ``renderPixel``.

``renderPixel`` is vectorized over pixels. Its branches on the view mode and the toggles are
uniform, so they are Python ``if``s; its branch on the march result (``t < 0.0``: the ray missed)
differs per pixel, so the rays that missed and the rays that hit each take their half of the
function on their own index set.
"""

from __future__ import annotations

import numpy as np

from ..scene.settings import VIEWS
from .march import cameraRay, march
from .operators import fract
from .primitives import _f, _vec, clamp, mix
from .shading import applyFog, fogAmount, gammaCorrect, getNormal, shadeSurface
from .uniforms import (
    FEATURE_FOG,
    VIEW_AO,
    VIEW_BEAUTY,
    VIEW_DEPTH,
    VIEW_DIFFUSE,
    VIEW_FOG,
    VIEW_MATERIAL,
    VIEW_NORMALS,
    VIEW_SHADOW,
    VIEW_SPECULAR,
    VIEW_STEPS,
    Globals,
    featureOn,
)

F32 = np.float32


#: view name -> its u_view value (VIEW_<NAME> in the generated settings part)
VIEW_NAMES = {name: i for i, name in enumerate(VIEWS)}


def heatRamp(x) -> np.ndarray:
    """A cold-to-hot ramp for the steps view: black, blue, magenta, orange, yellow-white."""
    x = clamp(x, 0.0, 1.0)
    return (
        clamp(_vec(1.5 * x, 2.0 * x - 0.75, 0.5 + 1.5 * x - 2.5 * x * x), 0.0, 1.0)
        * np.minimum(F32(1.0), 6.0 * x)[..., None]
    )


def materialColor(id) -> np.ndarray:
    """Distinct colours for material ids (golden-ratio hue walk)."""
    hue = fract(_f(id) * 0.618034 + 0.1)
    k = clamp(
        np.abs(fract(hue[..., None] + _f([0.0, 2.0 / 3.0, 1.0 / 3.0])) * 6.0 - 3.0) - 1.0,
        0.0, 1.0,
    )  # fmt: skip
    return mix(_f([1.0, 1.0, 1.0]), k, 0.7)


def stepsScale(g: Globals, steps) -> np.ndarray:
    """March steps on a log scale: 1 step -> 0, u_maxSteps -> 1, so the few steps of a ray that
    hits head-on and the many of one that grazes a silhouette are both visible."""
    return np.log(np.maximum(_f(steps), F32(1.0))) / np.log(np.maximum(F32(g.u_maxSteps), F32(2.0)))


def _gray(x) -> np.ndarray:
    """GLSL ``vec3(x)`` of a per-pixel float."""
    x = _f(x)
    return np.repeat(x[..., None], 3, axis=-1)


def renderPixel(g: Globals, fragCoord) -> np.ndarray:
    """The colour of each pixel, (N, 3) float32 before quantization."""
    fragCoord = _f(fragCoord)
    ro = g.u_camPos
    rd = cameraRay(g, fragCoord)
    hit = march(g, ro, rd)
    t = hit[..., 0]
    if g.u_view == VIEW_STEPS:
        return heatRamp(stepsScale(g, hit[..., 1]))
    fogOn = featureOn(g, FEATURE_FOG)
    out = np.empty(rd.shape, F32)

    # if (t < 0.0) { ... return; }: the rays that missed
    missed = t < 0.0
    if g.u_view == VIEW_FOG:
        sky = _f([fogAmount(g.u_maxDist, g.u_fogDensity) if fogOn else 0.0] * 3)
    elif g.u_view == VIEW_DEPTH:
        sky = _f([1.0, 1.0, 1.0])
    elif g.u_view != VIEW_BEAUTY:
        sky = _f([0.0, 0.0, 0.0])
    else:
        bg = applyFog(g.u_background, g.u_fogColor, g.u_maxDist, g.u_fogDensity) if fogOn \
            else g.u_background  # fmt: skip
        sky = gammaCorrect(g, bg)
    out[missed] = sky

    # the rest of the function: the rays that hit
    i = np.nonzero(~missed)[0]
    if i.size == 0:
        return out
    t, rd = t[i], rd[i]
    p = ro + rd * t[:, None]
    if g.u_view == VIEW_DEPTH:
        out[i] = _gray(clamp(t / g.u_depthMax, 0.0, 1.0))
        return out
    if g.u_view == VIEW_FOG:
        out[i] = _gray(fogAmount(t, g.u_fogDensity) if fogOn else np.zeros_like(t))
        return out
    n = getNormal(g, p)
    if g.u_view == VIEW_NORMALS:
        out[i] = n * 0.5 + 0.5
        return out
    s = g.sceneMaterial(p)
    if g.u_view == VIEW_MATERIAL:
        out[i] = materialColor(s.id)
        return out
    L = shadeSurface(g, p, n, rd, s)
    if g.u_view == VIEW_DIFFUSE:
        out[i] = clamp(L.diffuse, 0.0, 1.0)
    elif g.u_view == VIEW_SPECULAR:
        out[i] = clamp(L.specular, 0.0, 1.0)
    elif g.u_view == VIEW_SHADOW:
        out[i] = _gray(L.shadow)
    elif g.u_view == VIEW_AO:
        out[i] = _gray(L.ao)
    else:
        color = applyFog(L.color, g.u_fogColor, t, g.u_fogDensity) if fogOn else L.color
        out[i] = gammaCorrect(g, color)
    return out
