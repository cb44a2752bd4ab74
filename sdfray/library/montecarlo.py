"""NumPy twins of sdfray/library/montecarlo.glsl: the Monte Carlo reference of the shadow and
AO approximations (see the GLSL file for what each estimates).

Vectorized over rays: ``p``, ``n``, ``dir`` are (N, 3), ``u`` (N, 2). The random numbers are the
same integers as in GLSL (uint32 arithmetic wraps as GLSL's uint does), so both backends draw
the same samples. ``referenceSums`` runs GLSL's one loop over (sample, target) pairs as one
batch of rays per target; its sums are counts of visible rays (exact in float32), so the order
of the additions does not matter.
"""

from __future__ import annotations

import numpy as np

from .march import _along, _rays, cameraRay, march
from .primitives import _f, _vec, dot, length
from .shading import getNormal, luminance
from .uniforms import MAX_LIGHTS, Globals

F32 = np.float32
U32 = np.uint32

REF_SHADOW = 1  # layers bit: light visibility
REF_AO = 2      # layers bit: hemisphere visibility
REF_OFFSET = 2.0  # reference rays start this many hit epsilons off the surface, along n

#: rays per batch in referenceSums: bounds its memory
BATCH_RAYS = 1 << 18


def pcgHash(v) -> np.ndarray:
    """PCG hash (one round of the PCG-RXS-M-XS permutation): a well-mixed uint from a uint."""
    v = np.atleast_1d(np.asarray(v, U32))
    state = v * U32(747796405) + U32(2891336453)
    word = ((state >> ((state >> U32(28)) + U32(4))) ^ state) * U32(277803737)
    return (word >> U32(22)) ^ word


def unitFloat(x) -> np.ndarray:
    """The top 24 bits as a float in [0, 1): exact in float32."""
    return (np.asarray(x, U32) >> U32(8)).astype(F32) * F32(1.0 / 16777216.0)


def sampleRandom(g: Globals, fragCoord, s, target) -> np.ndarray:
    """Two uniform numbers in [0, 1) for sample `s` of `target` at each pixel: (N, 2)."""
    fragCoord = _f(fragCoord)
    s = np.asarray(s, np.int64).astype(U32)
    h = pcgHash(s * U32(MAX_LIGHTS + 1) + U32(target))
    h = pcgHash(fragCoord[..., 1].astype(U32) + h)
    h = pcgHash(fragCoord[..., 0].astype(U32) + h)
    h = pcgHash(U32(g.u_refSeed) + h)
    return _vec(unitFloat(h), unitFloat(pcgHash(h)))


def aroundAxis(w, local) -> np.ndarray:
    """`local` (x, y tangent, z along w) in a frame around the unit vector w (Duff et al.
    2017)."""
    w, local = _f(w), _f(local)
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    s = np.where(z >= 0.0, F32(1.0), F32(-1.0))
    a = F32(-1.0) / (s + z)
    b = x * y * a
    t = _vec(1.0 + s * x * x * a, s * b, -s * x)
    bt = _vec(b, s + y * y * a, -y)
    return local[..., 0:1] * t + local[..., 1:2] * bt + local[..., 2:3] * w


def sampleCone(w, cosMax, u) -> np.ndarray:
    """A direction uniform over the solid angle of the cone around w (cos half angle
    cosMax)."""
    u = _f(u)
    cosT = 1.0 - u[..., 0] * (1.0 - _f(cosMax))
    sinT = np.sqrt(np.maximum(F32(0.0), 1.0 - cosT * cosT))
    phi = F32(6.28318530718) * u[..., 1]
    return aroundAxis(w, _vec(np.cos(phi) * sinT, np.sin(phi) * sinT, cosT))


def sampleCosineHemisphere(n, u) -> np.ndarray:
    """A direction over the hemisphere around n, with density cos(angle to n) / pi."""
    u = _f(u)
    r = np.sqrt(u[..., 0])
    phi = F32(6.28318530718) * u[..., 1]
    return aroundAxis(n, _vec(r * np.cos(phi), r * np.sin(phi),
                              np.sqrt(np.maximum(F32(0.0), 1.0 - u[..., 0]))))


def sampleLight(g: Globals, i: int, p, u) -> np.ndarray:
    """A shadow ray toward a random point of light i's disc as seen from p: (N, 4) of
    (direction, distance to the light's surface). Radius 0: the centre, as lightDirection."""
    p, u = _f(p), _f(u)
    L = g.u_lightPos[i]
    r = F32(g.u_lightRadius[i])
    if L[3] > 0.5:
        toCentre = L[:3] - p
        d = length(toCentre)
        w = toCentre / d[..., None]
        if r <= 0.0:
            return np.concatenate([w, d[..., None]], axis=-1)
        dir = sampleCone(w, np.sqrt(np.maximum(F32(0.0), 1.0 - r * r / (d * d))), u)
        b = dot(toCentre, dir)  # the nearer crossing of the light's sphere
        t = b - np.sqrt(np.maximum(F32(0.0), b * b - d * d + r * r))
        inside = d <= r  # inside the light: nothing in between
        dir = np.where(inside[..., None], w, dir)
        t = np.where(inside, F32(0.0), t)
        return np.concatenate([dir, t[..., None]], axis=-1).astype(F32)
    w = -(L[:3] / length(L[:3]))
    w = np.broadcast_to(w, p.shape)
    maxt = np.full(p.shape[:-1] + (1,), g.u_shadowMaxDist, F32)
    if r <= 0.0:
        return np.concatenate([w, maxt], axis=-1)
    return np.concatenate([sampleCone(w, np.cos(r), u), maxt], axis=-1)


def visibleTo(g: Globals, ro, dir, maxt) -> np.ndarray:
    """1 where the ray from ro along dir reaches maxt without coming within u_shadowHitEps of a
    surface, else 0 (a ray still going after u_refSteps steps: blocked unless t >= maxt)."""
    roT, rdT = _rays(ro), _rays(dir)
    n = rdT.shape[1]
    maxt = np.broadcast_to(_f(maxt), (n,))
    result = np.zeros(n, F32)
    t = np.zeros(n, F32)  # float t = 0.0;
    active = np.arange(n)  # the rays still in the loop
    for _i in range(g.u_refSteps):
        ta = t[active]
        reached = ta >= maxt[active]  # if (t >= maxt) return 1.0;
        result[active[reached]] = 1.0
        active, ta = active[~reached], ta[~reached]
        if active.size == 0:
            break
        h = g.sceneSDF(_along(roT, rdT, active, ta))[:, 0]
        go = ~(h < g.u_shadowHitEps)  # if (h < u_shadowHitEps) return 0.0;
        active, ta = active[go], ta[go] + h[go]  # t += h;
        t[active] = ta
    # out of steps: return t >= maxt ? 1.0 : 0.0;
    result[active] = (t[active] >= maxt[active]).astype(F32)
    return result


def referenceSums(g: Globals, p, n, fragCoord, first: int, count: int, layers: int):
    """Samples first .. first + count - 1 at the shaded points p (normals n): (N, 3) of (sum of
    the luminance-weighted light visibility, sum of the hemisphere visibility, count)."""
    p, n, fragCoord = _f(p), _f(n), _f(fragCoord)
    N = p.shape[0]
    ro = p + n * (F32(REF_OFFSET) * g.u_hitEps)
    weight = F32(0.0)
    for i in range(g.u_lightCount):
        weight += luminance(g.u_lightColor[i])
    shadowSum = np.zeros(N, F32)
    aoSum = np.zeros(N, F32)
    targets = g.u_lightCount + 1  # each light, then the hemisphere
    per_batch = max(1, BATCH_RAYS // max(N, 1))
    for target in range(targets):
        hemisphere = target == g.u_lightCount
        if (layers & (REF_AO if hemisphere else REF_SHADOW)) == 0:
            continue
        for s0 in range(first, first + count, per_batch):
            samples = np.arange(s0, min(first + count, s0 + per_batch))
            k = len(samples)
            at = np.repeat(np.arange(N), k)  # every (point, sample) pair, point-major
            u = sampleRandom(g, fragCoord[at], np.tile(samples, N), target)
            if hemisphere:
                dir, maxt = sampleCosineHemisphere(n[at], u), g.u_refAoDistance
            else:
                ray = sampleLight(g, target, p[at], u)
                dir, maxt = ray[:, :3], ray[:, 3]
            v = visibleTo(g, ro[at], dir, maxt).reshape(N, k).sum(axis=1, dtype=F32)
            if hemisphere:
                aoSum += v
            else:
                shadowSum += luminance(g.u_lightColor[target]) / weight * v
    # no light (or only black ones): fully lit, as shadeSurface says
    if (layers & REF_SHADOW) != 0 and not weight > 0.0:
        shadowSum = np.full(N, F32(count))
    return _vec(shadowSum, aoSum, np.full(N, F32(count)))


def referencePixel(g: Globals, fragCoord, first: int, count: int, layers: int) -> np.ndarray:
    """The reference sums of each pixel (referenceSums at its camera ray's hit), (N, 3); zero
    where the ray hits nothing."""
    fragCoord = _f(fragCoord)
    rd = cameraRay(g, fragCoord)
    hit = march(g, g.u_camPos, rd)
    out = np.zeros(rd.shape, F32)
    i = np.nonzero(~(hit[:, 0] < 0.0))[0]
    if i.size == 0:
        return out
    p = g.u_camPos + rd[i] * hit[i, 0:1]
    out[i] = referenceSums(g, p, getNormal(g, p), fragCoord[i], first, count, layers)
    return out
