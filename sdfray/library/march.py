"""NumPy twins of sdfray/library/march.glsl: camera rays and sphere tracing.

Vectorized over rays: ``fragCoord`` is (N, 2), ``rd`` (N, 3). ``g`` holds the uniforms and the
scene (see uniforms.py). The march loop keeps the GLSL loop's semantics exactly (the same break
conditions, the same step counting) with the rays that finished dropped from the working set:
``active`` indexes the rays still in the loop.
"""

from __future__ import annotations

import numpy as np

from .operators import cross, normalize, radians
from .primitives import _f, _vec
from .uniforms import Globals

F32 = np.float32



def cameraRay(g: Globals, fragCoord) -> np.ndarray:
    """Ray direction through fragCoord (pixels, origin bottom-left, y up, as gl_FragCoord).
    Right-handed (a camera on +z sees +x on the right): right = normalize(cross(forward, up)),
    up' = cross(right, forward)."""
    fragCoord = _f(fragCoord)
    forward = normalize(g.u_camTarget - g.u_camPos)
    right = normalize(cross(forward, g.u_camUp))
    up = cross(right, forward)
    uv = (2.0 * fragCoord - g.u_resolution) / g.u_resolution[1]
    focal = 1.0 / np.tan(radians(g.u_fov) * 0.5)
    return normalize(uv[..., 0:1] * right + uv[..., 1:2] * up + focal * forward)


def _rays(v) -> np.ndarray:
    """One vector (3,) or one per ray (N, 3) as a component-major (3, 1) / (3, N) array."""
    v = _f(v)
    return v.reshape(3, 1) if v.ndim == 1 else np.ascontiguousarray(v.T)


def _along(roT, rdT, active, t) -> np.ndarray:
    """``ro + rd * t`` for the rays in `active` (index array), as (M, 3) points. Rays are held
    component-major (see _rays) so the working set is gathered along the points."""
    ro = roT if roT.shape[1] == 1 else roT[:, active]
    return (ro + rdT[:, active] * t).T


def pixelAngle(g: Globals) -> np.float32:
    """The size of one pixel as an angle (radians, at the image centre): a ray's footprint at
    t is t * pixelAngle() wide."""
    return F32(2.0) * np.tan(radians(g.u_fov) * F32(0.5)) / g.u_resolution[1]


def farDistance(g: Globals, rd) -> np.ndarray:
    """The far plane: a ray ends where its depth along the view axis reaches u_maxDist (a
    straight horizon; a cut at a distance along each ray curves it). (N,) for rd (N, 3)."""
    forward = normalize(g.u_camTarget - g.u_camPos)
    return g.u_maxDist / np.maximum(_f(rd) @ forward, F32(1e-3))


def march(g: Globals, ro, rd) -> np.ndarray:
    """Sphere tracing: step by the distance bound until it falls below u_hitEps; over-relaxed
    when u_marchRelax > 1 (step omega*h; where two samples' spheres stop overlapping, back to
    the plain step and halve the ray's relaxation, which recovers a tenth per good step); a ray
    that runs out of steps within a pixel's footprint of a surface hits.
    Returns vec2(t, steps taken) per ray, (N, 2); t < 0 when the ray passes the far plane or
    runs out of steps away from any surface. ``ro`` is one origin (3,) or one per ray (N, 3).
    ``g.marchStart`` (GLSL: the global marchStart) is 0 or one start t per ray."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    tmax = farDistance(g, rdT.T)  # float tmax = farDistance(rd);
    t = np.array(np.broadcast_to(_f(getattr(g, "marchStart", 0.0)), (n,)))  # t = marchStart
    full = F32(g.u_marchRelax)
    relax = np.full(n, full)  # float relax = u_marchRelax;
    omega = relax.copy()  # float omega = relax;
    prevT = t.copy()
    prevH = np.zeros(n, F32)
    h = np.full(n, F32(1e20))
    steps = np.zeros(n, np.int32)  # int steps = 0;
    result = np.full(n, F32(-1.0))  # what `return` gives each ray
    active = np.arange(n)  # the rays still in the loop
    for i in range(g.u_maxSteps):
        if active.size == 0:
            break
        steps[active] = i + 1
        ta = t[active]
        ha = g.sceneSDF(_along(roT, rdT, active, ta))[:, 0]
        h[active] = ha
        # the relaxed step may have passed over a surface: back to the plain step; continue
        back = (omega[active] > 1.0) & (prevH[active] > 0.0) & (
            prevH[active] + ha < ta - prevT[active])
        b = active[back]
        t[b] = prevT[b] + prevH[b]
        relax[b] = F32(1.0) + F32(0.5) * (relax[b] - F32(1.0))
        omega[b] = F32(1.0)
        prevH[b] = F32(0.0)
        go = ~back
        a, ta, ha = active[go], ta[go], ha[go]
        hit = ha < g.u_hitEps  # if (h < u_hitEps) return vec2(t, steps);
        result[a[hit]] = ta[hit]
        a, ta, ha = a[~hit], ta[~hit], ha[~hit]
        prevT[a] = ta
        prevH[a] = ha
        ta = ta + omega[a] * ha  # t += omega * h;
        t[a] = ta
        relax[a] = np.minimum(full, relax[a] + F32(0.1) * (full - F32(1.0)))
        omega[a] = relax[a]
        stay = ~(ta > tmax[a])  # if (t > tmax) break;
        active = np.concatenate([b, a[stay]])
    ran_out = np.zeros(n, bool)  # left the loop by its bound, not by a return or break
    ran_out[active] = True
    # if (t <= tmax && h < t * pixelAngle()) return vec2(t, steps);
    graze = ran_out & (t <= tmax) & (h < t * pixelAngle(g))
    result[graze] = t[graze]
    return _vec(result, steps.astype(F32))
