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


def march(g: Globals, ro, rd) -> np.ndarray:
    """Sphere tracing: step by the distance bound until it falls below u_hitEps.
    Returns vec2(t, steps taken) per ray, (N, 2); t < 0 when the ray leaves the scene
    (u_maxDist) or runs out of steps. ``ro`` is one origin (3,) or one per ray (N, 3)."""
    roT, rdT = _rays(ro), _rays(rd)
    n = rdT.shape[1]
    t = np.zeros(n, F32)  # float t = 0.0;
    steps = np.zeros(n, np.int32)  # int steps = 0;
    result = np.full(n, F32(-1.0))  # what `return` gives each ray
    active = np.arange(n)  # the rays still in the loop
    for i in range(g.u_maxSteps):
        if active.size == 0:
            break
        steps[active] = i + 1
        ta = t[active]
        h = g.sceneSDF(_along(roT, rdT, active, ta))[:, 0]
        hit = h < g.u_hitEps  # if (h < u_hitEps) return vec2(t, steps);
        result[active[hit]] = ta[hit]
        go = ~hit
        active, ta = active[go], ta[go] + h[go]  # t += h;
        t[active] = ta
        active = active[~(ta > g.u_maxDist)]  # if (t > u_maxDist) break;
    return _vec(result, steps.astype(F32))
