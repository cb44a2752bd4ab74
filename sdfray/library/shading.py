"""NumPy twins of sdfray/library/shading.glsl: the chapter's six techniques, one function each,
with the chapter's names and defaults (the constants are uniforms: ``g.u_normalEps``, ...), and
the better techniques beside them (getNormalTetra, softShadowImproved, softShadowTwoSided,
ambientOcclusionCone, linearToSrgb, toneMap).

Vectorized over points: ``p``, ``n``, ``rd`` are (N, 3); scalars per point are (N,).
A GLSL branch on a uniform (``featureOn``, ``u_lightCount``) is a Python ``if``; the shadow
loops drop the rays that left the loop from the working set (``active``), keeping the GLSL
break conditions and step counts exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .march import _along, _rays, farDistance
from .operators import Surface, normalize
from .primitives import _f, _vec, clamp, dot, length, mix
from .uniforms import (
    FEATURE_AO,
    FEATURE_CONE_AO,
    FEATURE_DIFFUSE,
    FEATURE_HARD_SHADOWS,
    FEATURE_IMPROVED_SHADOWS,
    FEATURE_SHADOWS,
    FEATURE_SPECULAR,
    FEATURE_SRGB,
    FEATURE_TETRA_NORMALS,
    FEATURE_TWO_SIDED_SHADOWS,
    ZERO,
    Globals,
    featureOn,
)

F32 = np.float32



def getNormalCentral(g: Globals, p) -> np.ndarray:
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


def getNormalTetra(g: Globals, p) -> np.ndarray:
    """Tetrahedral normals: four taps at the corners of a tetrahedron, each eps from p. GLSL's
    two forms (unrolled, loop) add the same four terms in the same order."""
    p = _f(p)
    eps = g.u_normalEps * F32(0.57735027)
    if g.UNROLL_NORMALS:
        xyy, yyx, yxy, xxx = (_f(v) for v in ([1, -1, -1], [-1, -1, 1], [-1, 1, -1], [1, 1, 1]))
        return normalize(xyy * g.sceneSDF(p + xyy * eps)[..., 0:1]
                         + yyx * g.sceneSDF(p + yyx * eps)[..., 0:1]
                         + yxy * g.sceneSDF(p + yxy * eps)[..., 0:1]
                         + xxx * g.sceneSDF(p + xxx * eps)[..., 0:1])  # fmt: skip
    n = np.zeros(p.shape, F32)
    for i in range(ZERO, 4):
        e = _f([1.0 if i in (0, 3) else -1.0, 1.0 if i in (2, 3) else -1.0,
                1.0 if i in (1, 3) else -1.0])  # fmt: skip
        n += e * g.sceneSDF(p + e * eps)[..., 0:1]
    return normalize(n)


def getNormal(g: Globals, p) -> np.ndarray:
    """The normal: tetrahedral taps when that toggle is on, else the chapter's central
    differences."""
    if featureOn(g, FEATURE_TETRA_NORMALS):
        return getNormalTetra(g, p)
    return getNormalCentral(g, p)


def diffuseLambert(n, lightDir) -> np.ndarray:
    """Lambert: brightness depends only on the angle between normal and light."""
    return np.maximum(dot(n, lightDir), F32(0.0))


def specularBlinnPhong(n, lightDir, viewDir, shininess) -> np.ndarray:
    """Blinn-Phong: half vector between light and view; shininess tightens the highlight."""
    halfDir = normalize(_f(lightDir) + _f(viewDir))
    return np.power(np.maximum(dot(n, halfDir), F32(0.0)), _f(shininess))


def shadowMaxStep(g: Globals, t) -> np.ndarray:
    """The largest shadow step at t: the chapter's fixed clamp until growth * t passes it."""
    return np.maximum(g.u_shadowMaxStep, g.u_shadowStepGrowth * _f(t))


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
        ta = ta + clamp(h, g.u_shadowMinStep, shadowMaxStep(g, ta))
        t[active] = ta
        # if (h < u_shadowHitEps || t > maxt) break;
        stop = (h < g.u_shadowHitEps) | (ta > maxt[active])
        active = active[~stop]
    return clamp(res, 0.0, 1.0)


def _advance(g: Globals, active, ta, h, step, ph, s, t, maxt) -> np.ndarray:
    """The closest-approach shadow loops' step, in place: ph = h; s = clamp(step, min step,
    max step); t += s; the rays still in the loop (if (t > maxt) break;)."""
    ph[active] = h
    sa = clamp(step, g.u_shadowMinStep, shadowMaxStep(g, ta))
    s[active] = sa
    ta = ta + sa
    t[active] = ta
    return active[~(ta > maxt[active])]


def softShadowImproved(g: Globals, ro, rd, mint, maxt, k) -> np.ndarray:
    """Improved soft shadow: the closest approach between two samples, where the spheres of
    the previous sample (radius ph, a step s back) and this one meet, y = (h^2 - ph^2 + s^2) /
    (2 s) back (iq's h^2/(2 ph) when s = ph), d = sqrt(h^2 - y^2): res = min(res, k d / (t - y));
    a sample whose circle is not between the two samples (0 < y < min(s, h)) counts as k*h/t;
    a hit is full shadow."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    maxt = np.broadcast_to(_f(maxt), (n,))
    res = np.ones(n, F32)  # float res = 1.0;
    ph = np.zeros(n, F32)  # float ph = 0.0;
    s = np.zeros(n, F32)  # float s = 0.0;
    t = np.full(n, F32(mint))  # float t = mint;
    active = np.arange(n)
    for _i in range(g.u_shadowSteps):
        if active.size == 0:
            break
        ta = t[active]
        hp = g.sceneShadowSDF(_along(roT, rdT, active, ta), res[active] * ta / k)
        step, h = hp[:, 0], hp[:, 1]
        hit = step < g.u_shadowHitEps  # if (hp.x < u_shadowHitEps) return 0.0;
        res[active[hit]] = 0.0
        go = ~hit
        active, ta, h, step = active[go], ta[go], h[go], step[go]
        pa, sa = ph[active], s[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            y = np.where((sa > 0.0) & (sa <= pa), (h * h - pa * pa + sa * sa) / (F32(2.0) * sa),
                         F32(0.0))
        y = np.where((y <= 0.0) | (y >= np.minimum(sa, h)), F32(0.0), y)
        d = np.sqrt(h * h - y * y)
        res[active] = np.minimum(res[active], k * d / np.maximum(ta - y, F32(1e-6)))
        active = _advance(g, active, ta, h, step, ph, s, t, maxt)
    return clamp(res, 0.0, 1.0)


#: asin(a) = pi/2 - sqrt(1 - a) * poly(a) on [0, 1], error <= 2e-8 (Abramowitz & Stegun 4.4.46),
#: highest power first, as discVisible evaluates it
ASIN_POLY = (-0.0012624911, 0.0066700901, -0.0170881256, 0.0308918810, -0.0501743046,
             0.0889789874, -0.2145988016, 1.5707963050)


def discVisible(s) -> np.ndarray:
    """The visible fraction of a disc light whose centre lies s radii outside an occluder's
    straight edge (1: all of it, 0: half, -1: none): 1/2 + (asin s + s sqrt(1 - s^2)) / pi,
    asin by the same polynomial as the GLSL (the same bits on every backend)."""
    s = _f(s)
    a = np.minimum(np.abs(s), F32(1.0))
    poly = np.full_like(a, F32(ASIN_POLY[0]))
    for c in ASIN_POLY[1:]:
        poly = poly * a + F32(c)
    asin_a = F32(1.5707963268) - np.sqrt(F32(1.0) - a) * poly
    f = F32(0.5) + (asin_a + a * np.sqrt(F32(1.0) - a * a)) * F32(0.318309886)
    return np.where(s < 0.0, F32(1.0) - f, f).astype(F32)


#: shadowProbes' directions around the ray, (u, v) pairs, as the GLSL's table
_D = 0.70710678
SHADOW_PROBE_DIRS = np.array([(1.0, 0.0), (_D, _D), (0.0, 1.0), (-_D, _D), (-1.0, 0.0),
                              (-_D, -_D), (0.0, -1.0), (_D, -_D)], F32)


def shadowProbes(g: Globals, q, rd, r) -> np.ndarray:
    """Where a shadow ray is inside an occluder at q: how far inside the occluder's edge q lies
    in units of the light's footprint radius r, from the points on the circle of
    radius r across the ray: max h / r - 1 (below -1: the whole light hidden)."""
    q, rd, r = _f(q), _f(rd), _f(r)
    axis = np.where(np.abs(rd[:, :1]) < 0.9, np.array([[1.0, 0.0, 0.0]], F32),
                    np.array([[0.0, 1.0, 0.0]], F32))
    u = normalize(np.cross(rd, axis).astype(F32))
    v = np.cross(rd, u).astype(F32)
    far = np.full(q.shape[0], F32(-1e30))
    for cu, cv in SHADOW_PROBE_DIRS:
        far = np.maximum(far, g.sceneSDF(q + r[:, None] * (cu * u + cv * v))[:, 0])
    return far / r - F32(1.0)


def softShadowTwoSided(g: Globals, ro, rd, mint, maxt, k) -> np.ndarray:
    """Two-sided soft shadow: the improved shadow's closest approach, but a hit does not end
    the ray: res runs down to -1 and maps to the visible fraction of a disc light
    (discVisible), so the penumbra straddles the hard shadow's edge. Inside an occluder the ray
    marches on; its depth h < 0, and shadowProbes across the ray where it first came within
    the hit epsilon of a surface, measure how far inside."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    rd_rows = np.ascontiguousarray(np.broadcast_to(_f(rd), (n, 3)))
    maxt = np.broadcast_to(_f(maxt), (n,))
    k = np.broadcast_to(_f(k), (n,))  # one per ray (lightK) or one for all
    res = np.ones(n, F32)
    ph = np.zeros(n, F32)
    px = np.zeros(n, F32)  # the previous sample's step distance
    s = np.zeros(n, F32)
    t = np.full(n, F32(mint))
    q_in = np.zeros((n, 3), F32)  # where each ray entered the first surface it came near
    t_in = np.full(n, F32(-1.0))
    active = np.arange(n)
    for _i in range(g.u_shadowSteps):
        if active.size == 0:
            break
        ta = t[active]
        q = _along(roT, rdT, active, ta)
        ka = k[active]
        hp = g.sceneShadowSDF(q, np.maximum(res[active], F32(0.0)) * ta / ka)
        step, h = hp[:, 0], hp[:, 1]
        pa, sa = ph[active], s[active]
        with np.errstate(divide="ignore", invalid="ignore"):
            y = np.where((h > 0.0) & (sa > 0.0) & (sa <= pa),
                         (h * h - pa * pa + sa * sa) / (F32(2.0) * sa), F32(0.0))
            y = np.where((y <= 0.0) | (y >= np.minimum(sa, h)), F32(0.0), y)
            d = np.where(h > 0.0, np.sqrt(h * h - y * y), h)  # inside: the (negative) depth
        r = np.minimum(res[active], ka * d / np.maximum(ta - y, F32(1e-6)))
        first = np.nonzero((step < g.u_shadowHitEps) & (t_in[active] < 0.0))[0]
        # the surface where the line of the previous and this distance crosses 0
        sf, pf, cf = sa[first], px[active[first]], step[first]
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.where((sf > 0.0) & (pf > cf), np.clip(pf / (pf - cf), F32(0.0), F32(1.0)),
                         F32(1.0)).astype(F32)
        t_enter = (ta[first] - sf * (F32(1.0) - f)).astype(F32)
        t_in[active[first]] = t_enter
        q_in[active[first]] = _along(roT, rdT, active[first], t_enter)
        res[active] = r
        px[active] = step
        go = ~(r < -1.0)  # if (res < -1.0) break;
        active, ta, h, step = active[go], ta[go], h[go], step[go]
        active = _advance(g, active, ta, h, step, ph, s, t, maxt)
    probed = np.nonzero(t_in > 0.0)[0]  # once per ray, after the march
    if probed.size:
        res[probed] = np.minimum(res[probed], shadowProbes(
            g, q_in[probed], rd_rows[probed], t_in[probed] / k[probed]))
    return discVisible(res)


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
        active, ta = active[go], ta[go] + clamp(h[go], g.u_shadowMinStep,
                                                shadowMaxStep(g, ta[go]))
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


def ambientOcclusionCone(g: Globals, p, n) -> np.ndarray:
    """Cone AO: the cosine-weighted visible fraction of the hemisphere within u_aoRadius, along
    u_aoDirections cones (the normal, then a ring 45 degrees off it); each cone's visibility is
    its narrowest opening 0.5 + 0.5*d/(h*tan(a)) over u_aoSamples distances."""
    p, n = _f(p), _f(n)
    nx, ny, nz = n[..., 0], n[..., 1], n[..., 2]
    sgn = np.where(nz >= 0.0, F32(1.0), F32(-1.0))
    a = F32(-1.0) / (sgn + nz)
    b = nx * ny * a
    t1 = _vec(1.0 + sgn * nx * nx * a, sgn * b, -sgn * nx)
    t2 = _vec(b, sgn + ny * ny * a, -ny)
    cosA = max(F32(1.0) - F32(1.0) / F32(g.u_aoDirections), F32(0.5))
    tanA = min(np.sqrt(F32(1.0) - cosA * cosA) / cosA, F32(0.70710678))
    ring = F32(max(g.u_aoDirections - 1, 1))
    vis = np.zeros(p.shape[:-1], F32)
    weight = np.zeros(p.shape[:-1], F32)
    for j in range(ZERO, g.u_aoDirections):
        phi = F32(6.2831853) * F32(j - 1) / ring
        dir = n if j == 0 else normalize(n + np.cos(phi) * t1 + np.sin(phi) * t2)
        open_ = np.ones(p.shape[:-1], F32)
        for i in range(g.u_aoSamples):
            h = g.u_aoRadius * F32(i + 1) / F32(g.u_aoSamples)
            d = g.sceneSDF(p + dir * h)[..., 0]
            open_ = np.minimum(open_, clamp(0.5 + 0.5 * d / (h * tanA), 0.0, 1.0))
        w = dot(dir, n)  # cosine weight
        vis = vis + w * open_
        weight = weight + w
    return vis / weight


def fogAmount(distance, density) -> np.ndarray:
    """Exponential fog: the fraction of the fog colour seen through `distance` of fog."""
    return 1.0 - np.exp(-density * _f(distance))


def applyFog(color, fogColor, distance, density) -> np.ndarray:
    return mix(color, fogColor, fogAmount(distance, density)[..., None])


def skyColor(g: Globals) -> np.ndarray:
    """What a ray that hits nothing sees: the background, a backdrop beyond the fog."""
    return g.u_background


def fadeToSky(g: Globals, color, rd, t) -> np.ndarray:
    """A surface fades into the sky over the last quarter of the way to the far plane."""
    x = clamp((_f(t) / farDistance(g, rd) - F32(0.75)) / F32(0.25), 0.0, 1.0)
    return mix(color, skyColor(g), (x * x * (F32(3.0) - F32(2.0) * x))[..., None])  # smoothstep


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


def lightK(g: Globals, i: int, dist) -> np.ndarray:
    """The two-sided shadow's k for light i seen from `dist` away: 1 / tan(the light's angular
    radius) for a light with a radius (the penumbra of its size), else the light's k."""
    dist = _f(dist)
    r = g.u_lightRadius[i]
    if r <= 0.0:
        return np.broadcast_to(F32(g.u_lightK[i]), dist.shape)
    if g.u_lightPos[i][3] > 0.5:
        return np.maximum(np.sqrt(np.maximum(dist * dist - r * r, F32(0.0))) / r, F32(1e-3))
    return np.broadcast_to(F32(1.0) / np.tan(F32(r)), dist.shape)


def insideLight(g: Globals, i: int, dist) -> np.ndarray:
    r = g.u_lightRadius[i]
    return (g.u_lightPos[i][3] > 0.5) & (r > 0.0) & (_f(dist) <= r)


def shadowFactor(g: Globals, i: int, p, n, light) -> np.ndarray:
    p, n = _f(p), _f(n)
    if not featureOn(g, FEATURE_SHADOWS):
        return np.ones(p.shape[:-1], F32)
    # start just off the surface: the hit point may lie up to u_hitEps inside it
    ro = p + n * (g.u_shadowOffset * g.u_hitEps)
    if featureOn(g, FEATURE_HARD_SHADOWS):
        return hardShadow(g, ro, light[..., :3], g.u_shadowMint, light[..., 3])
    if featureOn(g, FEATURE_IMPROVED_SHADOWS) and featureOn(g, FEATURE_TWO_SIDED_SHADOWS):
        # inside a point light's ball the light is all round: no disc to cover
        res = softShadowTwoSided(g, ro, light[..., :3], g.u_shadowMint, light[..., 3],
                                 lightK(g, i, light[..., 3]))
        return np.where(insideLight(g, i, light[..., 3]), F32(1.0), res).astype(F32)
    if featureOn(g, FEATURE_IMPROVED_SHADOWS):
        return softShadowImproved(g, ro, light[..., :3], g.u_shadowMint, light[..., 3],
                                  g.u_lightK[i])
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
        r.ao = (ambientOcclusionCone(g, p, n) if featureOn(g, FEATURE_CONE_AO)
                else ambientOcclusion(g, p, n))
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


def toneMap(g: Globals, c) -> np.ndarray:
    """Tone mapping: 0 none, 1 Reinhard c/(1+c), 2 ACES filmic (Narkowicz's fit)."""
    c = _f(c)
    if g.u_toneMap == 1:
        return c / (1.0 + c)
    if g.u_toneMap == 2:
        return clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0)
    return c


def linearToSrgb(c) -> np.ndarray:
    """The exact sRGB transfer curve (IEC 61966-2-1)."""
    c = clamp(c, 0.0, 1.0)
    lo = c * F32(12.92)
    hi = F32(1.055) * np.power(c, F32(1.0 / 2.4)) - F32(0.055)
    return mix(lo, hi, (c >= F32(0.0031308)).astype(F32))


def gammaCorrect(g: Globals, color) -> np.ndarray:
    """Linear light to the display: tone map, then the sRGB curve, or the chapter's
    pow(1/gamma)."""
    color = toneMap(g, color)
    if featureOn(g, FEATURE_SRGB):
        return linearToSrgb(color)
    return np.power(clamp(color, 0.0, 1.0), F32(1.0) / g.u_gamma)
