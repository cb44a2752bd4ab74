"""NumPy twins of sdfray/library/shading.glsl: the chapter's six techniques, one function each,
with the chapter's names and defaults (the constants are uniforms: ``g.u_normalEps``, ...).

Vectorized over points: ``p``, ``n``, ``rd`` are (N, 3); scalars per point are (N,).
A GLSL branch on a uniform (``featureOn``, ``u_lightCount``) is a Python ``if``; the shadow
loops drop the rays that left the loop from the working set (``active``), keeping the GLSL
break conditions and step counts exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .march import _along, _rays
from .operators import Surface, normalize
from .primitives import _f, _vec, clamp, dot, length, mix
from .uniforms import (
    FEATURE_AO,
    FEATURE_DIFFUSE,
    FEATURE_HARD_SHADOWS,
    FEATURE_SHADOWS,
    FEATURE_SPECULAR,
    ZERO,
    Globals,
    featureOn,
)

F32 = np.float32



def getNormal(g: Globals, p) -> np.ndarray:
    """Normals from the SDF gradient: central differences, six taps, eps = 0.001.
    GLSL has two forms, picked by the generated ``#define UNROLL_NORMALS``; both compute the
    same sums (n.x = sceneSDF(p + eps*x) - sceneSDF(p - eps*x), ...), so the same bits."""
    p = _f(p)
    eps = g.u_normalEps
    if g.UNROLL_NORMALS:
        # Small scenes: the chapter's code as written.
        ex, ey, ez = _f([eps, 0.0, 0.0]), _f([0.0, eps, 0.0]), _f([0.0, 0.0, eps])
        return normalize(_vec(
            g.sceneSDF(p + ex)[..., 0] - g.sceneSDF(p - ex)[..., 0],
            g.sceneSDF(p + ey)[..., 0] - g.sceneSDF(p - ey)[..., 0],
            g.sceneSDF(p + ez)[..., 0] - g.sceneSDF(p - ez)[..., 0],
        ))  # fmt: skip
    # Large scenes: the same six taps as one loop (sceneSDF inlined once, not six times).
    n = np.zeros(p.shape, F32)
    for i in range(ZERO, 6):
        # tap i: along axis i/2, + then -; a unit vector, not n[axis], so nothing is indexed
        # dynamically (which some GPUs do through local memory)
        axis = i // 2
        s = F32(1.0) if i % 2 == 0 else F32(-1.0)
        dir = s * _f([float(axis == 0), float(axis == 1), float(axis == 2)])
        n += dir * g.sceneSDF(p + dir * eps)[..., 0:1]
    return normalize(n)


def diffuseLambert(n, lightDir) -> np.ndarray:
    """Lambert: brightness depends only on the angle between normal and light."""
    return np.maximum(dot(n, lightDir), F32(0.0))


def specularBlinnPhong(n, lightDir, viewDir, shininess) -> np.ndarray:
    """Blinn-Phong: half vector between light and view; shininess tightens the highlight."""
    halfDir = normalize(_f(lightDir) + _f(viewDir))
    return np.power(np.maximum(dot(n, halfDir), F32(0.0)), _f(shininess))


def softShadow(g: Globals, ro, rd, mint, maxt, k) -> np.ndarray:
    """Soft shadow: march toward the light; k*h/t tracks the closest near miss.
    ``maxt`` is one value or one per ray; ``mint`` and ``k`` are uniforms."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    maxt = np.broadcast_to(_f(maxt), (n,))
    res = np.ones(n, F32)  # float res = 1.0;
    t = np.full(n, F32(mint))  # float t = mint;
    active = np.arange(n)  # the rays still in the loop
    for _i in range(g.u_shadowSteps):
        if active.size == 0:
            break
        ta = t[active]
        h = g.sceneSDF(_along(roT, rdT, active, ta))[:, 0]
        res[active] = np.minimum(res[active], k * h / ta)
        ta = ta + clamp(h, g.u_shadowMinStep, g.u_shadowMaxStep)
        t[active] = ta
        # if (h < u_shadowHitEps || t > maxt) break;
        stop = (h < g.u_shadowHitEps) | (ta > maxt[active])
        active = active[~stop]
    return clamp(res, 0.0, 1.0)


def hardShadow(g: Globals, ro, rd, mint, maxt) -> np.ndarray:
    """Hard shadow: the same march, but any hit is full shadow."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    maxt = np.broadcast_to(_f(maxt), (n,))
    result = np.ones(n, F32)  # `return 1.0` unless the loop returns 0.0
    t = np.full(n, F32(mint))  # float t = mint;
    active = np.arange(n)
    for _i in range(g.u_shadowSteps):
        if active.size == 0:
            break
        ta = t[active]
        h = g.sceneSDF(_along(roT, rdT, active, ta))[:, 0]
        hit = h < g.u_shadowHitEps  # if (h < u_shadowHitEps) return 0.0;
        result[active[hit]] = 0.0
        go = ~hit
        active, ta = active[go], ta[go] + clamp(h[go], g.u_shadowMinStep, g.u_shadowMaxStep)
        t[active] = ta
        active = active[~(ta > maxt[active])]  # if (t > maxt) break;
    return result


def ambientOcclusion(g: Globals, p, n) -> np.ndarray:
    """Ambient occlusion: step out along the normal; where the SDF grows slower than expected,
    nearby geometry occludes."""
    p, n = _f(p), _f(n)
    occ = np.zeros(p.shape[:-1], F32)
    scale = F32(1.0)
    for i in range(g.u_aoSamples):
        h = g.u_aoStart + g.u_aoStep * F32(i)
        d = g.sceneSDF(p + n * h)[..., 0]
        occ += (h - d) * scale
        scale *= g.u_aoDecay
    return clamp(1.0 - g.u_aoStrength * occ, 0.0, 1.0)


def fogAmount(distance, density) -> np.ndarray:
    """Exponential fog: the fraction of the fog colour seen through `distance` of fog."""
    return 1.0 - np.exp(-density * _f(distance))


def applyFog(color, fogColor, distance, density) -> np.ndarray:
    return mix(color, fogColor, fogAmount(distance, density)[..., None])


def lightDirection(g: Globals, i: int, p) -> np.ndarray:
    """Direction to light i from p (unit) and the distance a shadow ray may travel: vec4,
    (N, 4)."""
    p = _f(p)
    L = g.u_lightPos[i]
    if L[3] > 0.5:
        toLight = L[:3] - p
        dist = length(toLight)
        return np.concatenate([toLight / dist[..., None], dist[..., None]], axis=-1)
    d = np.append(-normalize(L[:3]), g.u_shadowMaxDist).astype(F32)
    return np.broadcast_to(d, p.shape[:-1] + (4,))


def shadowFactor(g: Globals, i: int, p, n, light) -> np.ndarray:
    p, n = _f(p), _f(n)
    if not featureOn(g, FEATURE_SHADOWS):
        return np.ones(p.shape[:-1], F32)
    # start just off the surface: the hit point may lie up to u_hitEps inside it
    ro = p + n * (g.u_shadowOffset * g.u_hitEps)
    if featureOn(g, FEATURE_HARD_SHADOWS):
        return hardShadow(g, ro, light[..., :3], g.u_shadowMint, light[..., 3])
    return softShadow(g, ro, light[..., :3], g.u_shadowMint, light[..., 3], g.u_lightK[i])


@dataclass
class Lighting:
    """Every term of the lighting at a hit, kept apart so the view modes can show each alone.
    diffuse and specular are weighted by each light's colour * intensity (so a dim fill light
    counts for less than the key light); shadow is averaged with the same weights."""

    color: np.ndarray  # linear colour before fog, (N, 3)
    diffuse: np.ndarray  # sum over lights of lightColor * Lambert term (no albedo, no shadow)
    specular: np.ndarray  # sum over lights of lightColor * material specular * Blinn-Phong term
    shadow: np.ndarray  # mean shadow factor over lights, weighted by light luminance, (N,)
    ao: np.ndarray  # (N,)


def luminance(c) -> np.ndarray:
    return dot(c, _f([0.2126, 0.7152, 0.0722]))


def shadeSurface(g: Globals, p, n, rd, s: Surface) -> Lighting:
    p, n, rd = _f(p), _f(n), _f(rd)
    N = p.shape[:-1]
    r = Lighting(np.zeros(N + (3,), F32), np.zeros(N + (3,), F32), np.zeros(N + (3,), F32),
                 np.zeros(N, F32), np.ones(N, F32))  # fmt: skip
    viewDir = -rd
    if featureOn(g, FEATURE_AO):
        r.ao = ambientOcclusion(g, p, n)
    r.color = s.color * g.u_ambient * r.ao[..., None]
    shadowWeight = F32(0.0)
    for i in range(g.u_lightCount):
        light = lightDirection(g, i, p)
        sh = shadowFactor(g, i, p, n, light)
        zero = np.zeros(N, F32)
        dif = diffuseLambert(n, light[..., :3]) if featureOn(g, FEATURE_DIFFUSE) else zero
        spe = (specularBlinnPhong(n, light[..., :3], viewDir, s.shininess)
               if featureOn(g, FEATURE_SPECULAR) else zero)  # fmt: skip
        r.color = r.color + g.u_lightColor[i] * sh[..., None] * (
            s.color * dif[..., None] + (s.specular * spe)[..., None]
        )
        r.diffuse = r.diffuse + g.u_lightColor[i] * dif[..., None]
        r.specular = r.specular + g.u_lightColor[i] * (s.specular * spe)[..., None]
        w = luminance(g.u_lightColor[i])
        r.shadow = r.shadow + w * sh
        shadowWeight += w
    r.shadow = r.shadow / shadowWeight if shadowWeight > 0.0 else np.ones(N, F32)
    return r


def gammaCorrect(g: Globals, color) -> np.ndarray:
    return np.power(clamp(color, 0.0, 1.0), F32(1.0) / g.u_gamma)
