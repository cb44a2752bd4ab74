"""NumPy twin of antialias.glsl: n x n samples per pixel on a rotated grid, refined at edges
only when aa_edges is on, and the outlier pass over the finished picture.

Vectorized over pixels; a per-pixel branch (edge or not) becomes two index sets. The GLSL
global ``marchStart`` is ``g.marchStart``: 0, or one start t per ray of the next march.
"""

from __future__ import annotations

import numpy as np

from .march import cameraRay, farDistance, march, pixelAngle
from .primitives import _f, dot
from .shading import getNormal
from .uniforms import FEATURE_AA_EDGES, FEATURE_AA_OUTLIERS, VIEW_BEAUTY, Globals, featureOn
from .views import renderPixel

F32 = np.float32


def aaOffset(i: int, j: int, n: int) -> np.ndarray:
    """Sample (i, j) of n x n as an offset from the pixel centre in pixels (n-rooks on a rotated
    grid; n = 2 is the classic rotated grid)."""
    fn = F32(n)
    return _f([(F32(i) + (F32(j) + F32(0.5)) / fn) / fn - F32(0.5),
               (F32(j) + (F32(n - 1 - i) + F32(0.5)) / fn) / fn - F32(0.5)])  # fmt: skip


def pixelCone(g: Globals, rd) -> np.ndarray:
    """Sphere tracing of the pixel's cone (radius 0.75 pixel): the t where a surface first
    comes within two cone radii, (N,)."""
    rd = _f(rd)
    n = rd.shape[0]
    r = F32(0.75) * pixelAngle(g)
    tmax = farDistance(g, rd)
    t = np.zeros(n, F32)
    active = np.arange(n)
    for _i in range(g.u_maxSteps):
        if active.size == 0:
            break
        ta = t[active]
        h = g.sceneSDF(g.u_camPos + rd[active] * ta[:, None])[:, 0]
        go = ~(h < F32(2.0) * r * ta + g.u_hitEps)  # if (h < 2 r t + eps) break;
        active, ta = active[go], ta[go] + (h[go] - r * ta[go])  # t += h - r * t;
        t[active] = ta
        active = active[~(ta > tmax[active])]  # if (t > tmax) break;
    return np.minimum(t, tmax)


def pixelHasEdge(g: Globals, fragCoord, coneT) -> np.ndarray:
    """Whether the four probes (the n = 2 pattern) see an edge: a hit and a miss, two
    materials, a hit farther than a quarter footprint from the plane of the first hit, or the
    normals of the first and last probe more than 5 degrees apart."""
    fragCoord = _f(fragCoord)
    n = fragCoord.shape[0]
    g.marchStart = _f(coneT)
    anyHit = np.zeros(n, bool)
    anyMiss = np.zeros(n, bool)
    p0 = np.zeros((n, 3), F32)
    n0 = np.zeros((n, 3), F32)
    id0 = np.full(n, F32(-1.0))
    tol = np.zeros(n, F32)
    edge = np.zeros(n, bool)
    for k in range(4):
        rd = cameraRay(g, fragCoord + aaOffset(k % 2, k // 2, 2))
        t = march(g, g.u_camPos, rd)[:, 0]
        miss = t < 0.0
        anyMiss |= miss
        hit = ~miss
        anyHit |= hit
        p = g.u_camPos + rd * t[:, None]
        id = np.full(n, F32(-1.0))
        if hit.any():
            id[hit] = g.sceneSDF(p[hit])[:, 1]
        first = hit & (id0 < 0.0)
        later = hit & ~first
        edge |= later & ((id != id0) | (np.abs(dot(p - p0, n0)) > tol))
        normal = first | (later if k == 3 else np.zeros(n, bool))
        if normal.any():
            nk = np.zeros((n, 3), F32)
            nk[normal] = getNormal(g, p[normal])
            p0[first], n0[first], id0[first] = p[first], nk[first], id[first]
            tol[first] = F32(0.25) * t[first] * pixelAngle(g)
            if k == 3:
                edge |= later & (dot(nk, n0) < F32(0.9962))
    g.marchStart = F32(0.0)
    return edge | (anyHit & anyMiss)


def aaSide(g: Globals) -> int:
    """Samples per side: u_aa in the beauty view, 1 in the others."""
    return g.u_aa if g.u_view == VIEW_BEAUTY else 1


def aaRefine(g: Globals, fragCoord, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(refine (N,) bool, coneT (N,)): for n > 1 where each pixel's samples start marching and
    whether all n x n are shaded; for n = 1 none and 0."""
    fragCoord = _f(fragCoord)
    if n == 1:
        return np.zeros(fragCoord.shape[0], bool), np.zeros(fragCoord.shape[0], F32)
    coneT = pixelCone(g, cameraRay(g, fragCoord))
    if not featureOn(g, FEATURE_AA_EDGES):
        return np.ones(fragCoord.shape[0], bool), coneT
    return pixelHasEdge(g, fragCoord, coneT), coneT


def aaSamples(g: Globals, fragCoord, n: int, refine, coneT, k0: int, k1: int,
              color) -> np.ndarray:
    """color (N, 3) plus samples k0 .. k1 - 1 of each pixel (the offsets where refine, else
    the centre): the mean's sum, in the GLSL loop's order."""
    fragCoord, color = _f(fragCoord), _f(color).copy()
    for k in range(k0, k1):
        offset = np.where(np.asarray(refine)[:, None], aaOffset(k % n, k // n, n), F32(0.0))
        g.marchStart = coneT
        color += renderPixel(g, fragCoord + offset)
    g.marchStart = F32(0.0)
    return color


def aaOutlierPass(g: Globals) -> bool:
    """Whether the outlier pass runs: aa > 1 in the beauty view, aa_outliers on."""
    return aaSide(g) > 1 and featureOn(g, FEATURE_AA_OUTLIERS)


def renderAA(g: Globals, fragCoord, outlier: bool = False) -> np.ndarray:
    """The pixels' colours, (N, 3): renderPixel at the centre (aa 1), else the mean of n x n
    samples, or one centre sample where aa_edges finds no edge; outliers' (all N are) the mean
    of u_aaOutlierSide x u_aaOutlierSide samples. Refined and plain pixels go to aaSamples
    apart (the plain ones take one sample, the GLSL loop's count)."""
    fragCoord = _f(fragCoord)
    n = aaSide(g)
    refine, coneT = aaRefine(g, fragCoord, n)
    if outlier:
        n, refine = g.u_aaOutlierSide, np.ones_like(refine)
    color = np.zeros((fragCoord.shape[0], 3), F32)
    for rows, count in ((~refine, 1), (refine, n * n)):
        if rows.any():
            color[rows] = aaSamples(g, fragCoord[rows], n, refine[rows], coneT[rows], 0, count,
                                    color[rows]) / F32(count)  # fmt: skip
    return color
