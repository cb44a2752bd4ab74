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
from .montecarlo import REF_AO, REF_SHADOW, referenceSums
from .operators import fract, radians
from .primitives import _f, _vec, clamp, dot, length, mix
from .shading import (
    applyFog,
    fadeToSky,
    fogAmount,
    gammaCorrect,
    getNormal,
    lightDirection,
    shadeSurface,
    skyColor,
)
from .uniforms import (
    FEATURE_FOG,
    VIEW_AO,
    VIEW_AO_ERROR,
    VIEW_BEAUTY,
    VIEW_DEPTH,
    VIEW_DIFFUSE,
    VIEW_FOG,
    VIEW_MATERIAL,
    VIEW_NORMALS,
    VIEW_SHADOW,
    VIEW_SHADOW_ERROR,
    VIEW_SLICE,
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


def facesALight(g, p, n) -> np.ndarray:
    """True where the surface faces at least one light (the shadow-error view greys the rest)."""
    faces = np.zeros(len(p), bool)
    for i in range(g.u_lightCount):
        faces |= dot(n, lightDirection(g, i, p)[:, :3]) > 0.0
    return faces


def errorRamp(x) -> np.ndarray:
    """Signed error as colour: blue where the approximation is darker than the reference
    (x < 0), red where it is brighter, near-white where they agree; |x| >= 1 is full colour."""
    x = clamp(x, -1.0, 1.0)
    c = np.where((x < 0.0)[..., None], _f([0.23, 0.30, 0.75]), _f([0.71, 0.02, 0.15]))
    return mix(_f([0.95, 0.95, 0.95]), c, np.abs(x)[..., None])


def inColorBar(g: Globals, fragCoord) -> np.ndarray:
    """The error views' colour bar: a strip along the right edge over the middle 80% of the
    height."""
    fragCoord = _f(fragCoord)
    x, y = fragCoord[..., 0], fragCoord[..., 1]
    w = max(F32(3.0), np.floor(g.u_resolution[1] / F32(30.0)))
    res = g.u_resolution
    return ((x > res[0] - 2.0 * w) & (x < res[0] - w)
            & (y > F32(0.1) * res[1]) & (y < F32(0.9) * res[1]))


def colorBar(g: Globals, fragCoord) -> np.ndarray:
    """-u_errorRange (bottom) to +u_errorRange (top), black at zero."""
    fragCoord = _f(fragCoord)
    halfHeight = F32(0.4) * g.u_resolution[1]
    y = fragCoord[..., 1] - F32(0.5) * g.u_resolution[1]
    return np.where((np.abs(y) <= 0.5)[..., None], F32(0.0), errorRamp(y / halfHeight))


def stepsScale(g: Globals, steps) -> np.ndarray:
    """March steps on a log scale: 1 step -> 0, u_maxSteps -> 1, so the few steps of a ray that
    hits head-on and the many of one that grazes a silhouette are both visible."""
    return np.log(np.maximum(_f(steps), F32(1.0))) / np.log(np.maximum(F32(g.u_maxSteps), F32(2.0)))


def _gray(x) -> np.ndarray:
    """GLSL ``vec3(x)`` of a per-pixel float."""
    x = _f(x)
    return np.repeat(x[..., None], 3, axis=-1)


def sliceHalfHeight(g: Globals):
    """Half the slice view's height in world units: the 3D view's at the target's distance."""
    return length(g.u_camPos - g.u_camTarget) * np.tan(radians(g.u_fov) * F32(0.5))


def slicePoint(g: Globals, fragCoord) -> np.ndarray:
    """The point of the slice plane each pixel shows."""
    q = (F32(2.0) * _f(fragCoord) - g.u_resolution) / g.u_resolution[1] * sliceHalfHeight(g)
    c = g.u_camTarget
    o = np.full(q.shape[:-1], g.u_sliceOffset, F32)
    if g.u_sliceAxis == 0:
        return _vec(o, c[1] + q[..., 1], c[2] - q[..., 0])
    if g.u_sliceAxis == 2:
        return _vec(c[0] + q[..., 0], c[1] + q[..., 1], o)
    return _vec(c[0] + q[..., 0], o, c[2] - q[..., 1])


def sliceColor(g: Globals, d, pixel) -> np.ndarray:
    """Orange outside, blue inside; a dark contour every u_sliceSpacing; the surface white."""
    d = _f(d)
    base = np.where((d > 0.0)[..., None], _f([0.90, 0.60, 0.30]), _f([0.35, 0.60, 0.90]))
    base = base * (0.6 + 0.4 * np.exp(-np.abs(d) / (F32(10.0) * g.u_sliceSpacing)))[..., None]
    k = np.abs(d) / g.u_sliceSpacing
    line = np.abs(k - np.floor(k + 0.5)) * g.u_sliceSpacing / pixel
    base = base * mix(0.45, 1.0, clamp(line - 0.5, 0.0, 1.0))[..., None]
    return mix(_f([1.0, 1.0, 1.0]), base, clamp(np.abs(d) / pixel - 1.0, 0.0, 1.0)[..., None])


def sliceView(g: Globals, fragCoord) -> np.ndarray:
    pixel = F32(2.0) * sliceHalfHeight(g) / g.u_resolution[1]
    return sliceColor(g, g.sceneSDF(slicePoint(g, fragCoord))[..., 0], pixel)


def renderPixel(g: Globals, fragCoord) -> np.ndarray:
    """The colour of each pixel, (N, 3) float32 before quantization."""
    fragCoord = _f(fragCoord)
    if g.u_view == VIEW_SLICE:
        return sliceView(g, fragCoord)
    errorView = g.u_view in (VIEW_SHADOW_ERROR, VIEW_AO_ERROR)
    out = _pixel(g, fragCoord)
    if errorView:  # if (errorView && inColorBar(fragCoord)) return colorBar(fragCoord);
        # (every pixel is shaded first: per-pixel state in g, such as the march's start, keeps
        # its shape; the bar's pixels are then replaced, as GLSL returns before shading them)
        bar = inColorBar(g, fragCoord)
        out[bar] = colorBar(g, fragCoord[bar])
    return out


def _pixel(g: Globals, fragCoord) -> np.ndarray:
    """renderPixel but for the error views' colour bar: the march and the view's value."""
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
        sky = gammaCorrect(g, skyColor(g))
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
    elif g.u_view in (VIEW_SHADOW_ERROR, VIEW_AO_ERROR):
        ao = g.u_view == VIEW_AO_ERROR
        ref = referenceSums(g, p, n, fragCoord[i], 0, g.u_refSamples, REF_AO if ao else REF_SHADOW)
        approx = L.ao if ao else L.shadow
        color = errorRamp((approx - (ref[:, 1] if ao else ref[:, 0]) / ref[:, 2]) / g.u_errorRange)
        if not ao:   # if (!ao && !facesALight(p, n)) return vec3(0.3);
            color = np.where(facesALight(g, p, n)[:, None], color, F32(0.3))
        out[i] = color
    else:
        color = applyFog(L.color, g.u_fogColor, t, g.u_fogDensity) if fogOn else L.color
        out[i] = gammaCorrect(g, fadeToSky(g, color, rd, t))
    return out
