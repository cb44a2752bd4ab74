"""NumPy twins of sdfray/library/primitives.glsl; same names, same order; keep them in step.

Each ``sdXxx`` follows its GLSL namesake line by line, with the same intermediate names, and
is vectorized over points: ``p`` is an (N, 3) array (any leading shape works), vector
parameters are length-3 / length-2 sequences or arrays, scalars are floats. Everything is
computed in float32 and the result is an (N,) float32 array.

GLSL swizzles map to the last axis: ``p.x`` is ``p[..., 0]``, ``p.xz`` is ``p[..., [0, 2]]``.
The helpers ``length``, ``dot``, ``clamp`` and ``mix`` have GLSL semantics along axis -1.
"""

from __future__ import annotations

import numpy as np

F32 = np.float32



# --- GLSL helpers (vectorized along axis -1) -------------------------------------------------


def _f(x) -> np.ndarray:
    """Cast anything (scalar, sequence, array) to float32."""
    return np.asarray(x, dtype=F32)


def length(v) -> np.ndarray:
    """GLSL length(): Euclidean norm along the last axis."""
    v = _f(v)
    return np.sqrt(dot(v, v))


def dot(a, b) -> np.ndarray:
    """GLSL dot(): sum of products along the last axis (broadcasting)."""
    a, b = _f(a), _f(b)
    # x*x + y*y + z*z in GLSL's order, unrolled: np.sum over a short last axis is slow
    out = a[..., 0] * b[..., 0]
    for i in range(1, max(a.shape[-1], b.shape[-1])):
        out = out + a[..., i if a.shape[-1] > 1 else 0] * b[..., i if b.shape[-1] > 1 else 0]
    return out


def clamp(x, lo, hi) -> np.ndarray:
    """GLSL clamp(): min(max(x, lo), hi), elementwise."""
    return np.minimum(np.maximum(_f(x), _f(lo)), _f(hi))


def mix(x, y, a) -> np.ndarray:
    """GLSL mix(): x * (1 - a) + y * a, elementwise."""
    x, y, a = _f(x), _f(y), _f(a)
    return x * (F32(1.0) - a) + y * a


def _vec(*components) -> np.ndarray:
    """GLSL vecN(...) constructor from per-point components (stacked on a new last axis)."""
    arrays = [_f(c) for c in components]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    # stored component-major (each component contiguous) and viewed as (..., N): elementwise
    # work on the result then runs along the points, not along a short last axis
    out = np.empty((len(arrays),) + shape, dtype=F32)
    for i, a in enumerate(arrays):
        out[i] = a
    return out.transpose(tuple(range(1, len(shape) + 1)) + (0,))


# --- primitives (same order as primitives.glsl) ----------------------------------------------


def sdSphere(p, r):
    """Sphere of radius r. Exact."""
    p, r = _f(p), F32(r)
    return length(p) - r


def sdBox(p, b):
    """Axis-aligned box, b = half extents. Exact."""
    p, b = _f(p), _f(b)
    q = np.abs(p) - b
    return length(np.maximum(q, 0.0)) + np.minimum(
        np.maximum(q[..., 0], np.maximum(q[..., 1], q[..., 2])), 0.0
    )


def sdRoundBox(p, b, r):
    """Rounded box: b = half extents of the outer box, r = corner radius. Exact."""
    p, b, r = _f(p), _f(b), F32(r)
    q = np.abs(p) - b + r
    return (
        length(np.maximum(q, 0.0))
        + np.minimum(np.maximum(q[..., 0], np.maximum(q[..., 1], q[..., 2])), 0.0)
        - r
    )


def sdPlane(p, n, offset):
    """Plane dot(p, n) = offset, n = unit normal. Exact."""
    p, n, offset = _f(p), _f(n), F32(offset)
    return dot(p, n) - offset


def sdTorus(p, t):
    """Torus in the xz plane: t.x = major radius, t.y = minor radius. Exact."""
    p, t = _f(p), _f(t)
    q = _vec(length(p[..., [0, 2]]) - t[0], p[..., 1])
    return length(q) - t[1]


def sdCapsule(p, a, b, r):
    """Capsule: segment a-b, radius r. Exact."""
    p, a, b, r = _f(p), _f(a), _f(b), F32(r)
    pa = p - a
    ba = b - a
    h = clamp(dot(pa, ba) / np.maximum(dot(ba, ba), F32(1e-12)), 0.0, 1.0)
    return length(pa - ba * h[..., None]) - r


def sdCappedCylinder(p, h, r):
    """Cylinder, axis y: h = half height, r = radius. Exact."""
    p, h, r = _f(p), F32(h), F32(r)
    d = np.abs(_vec(length(p[..., [0, 2]]), p[..., 1])) - _vec(r, h)
    return np.minimum(np.maximum(d[..., 0], d[..., 1]), 0.0) + length(np.maximum(d, 0.0))


def sdCappedCone(p, h, r1, r2):
    """Cone frustum, axis y: half height h, radius r1 at y = -h, r2 at y = +h. Exact."""
    p, h, r1, r2 = _f(p), F32(h), F32(r1), F32(r2)
    q = _vec(length(p[..., [0, 2]]), p[..., 1])
    k1 = _vec(r2, h)
    k2 = _vec(r2 - r1, F32(2.0) * h)
    ca = _vec(
        q[..., 0] - np.minimum(q[..., 0], np.where(q[..., 1] < 0.0, r1, r2)),
        np.abs(q[..., 1]) - h,
    )
    cb = q - k1 + k2 * clamp(dot(k1 - q, k2) / dot(k2, k2), 0.0, 1.0)[..., None]
    s = np.where((cb[..., 0] < 0.0) & (ca[..., 1] < 0.0), F32(-1.0), F32(1.0))
    return s * np.sqrt(np.minimum(dot(ca, ca), dot(cb, cb)))


def sdEllipsoid(p, r):
    """Ellipsoid, r = semi-axes. A bound: (length(p/r) - 1) * min(r); never overestimates."""
    p, r = _f(p), _f(r)
    k = length(p / r)
    return (k - F32(1.0)) * np.minimum(np.minimum(r[0], r[1]), r[2])


def sdOctahedron(p, s):
    """Regular octahedron |x| + |y| + |z| = s. Exact."""
    p, s = _f(p), F32(s)
    p = np.abs(p)
    m = p[..., 0] + p[..., 1] + p[..., 2] - s
    # The GLSL if / else-if chain, evaluated for every point and selected per point.
    cx = 3.0 * p[..., 0] < m
    cy = ~cx & (3.0 * p[..., 1] < m)
    cz = ~cx & ~cy & (3.0 * p[..., 2] < m)
    q = np.where(
        cx[..., None],
        p[..., [0, 1, 2]],
        np.where(cy[..., None], p[..., [1, 2, 0]], p[..., [2, 0, 1]]),
    )
    k = clamp(0.5 * (q[..., 2] - q[..., 1] + s), 0.0, s)
    edge = length(_vec(q[..., 0], q[..., 1] - s + k, q[..., 2] - k))
    return np.where(cx | cy | cz, edge, m * 0.57735027)


def sdHexPrism(p, h):
    """Hexagonal prism, axis z: h.x = apothem, h.y = half length. Exact."""
    p, h = _f(p), _f(h)
    k = _f([-0.8660254, 0.5, 0.57735027])
    p = np.abs(p)
    p[..., 0:2] -= 2.0 * np.minimum(dot(k[0:2], p[..., 0:2]), 0.0)[..., None] * k[0:2]
    d = _vec(
        length(p[..., 0:2] - _vec(clamp(p[..., 0], -k[2] * h[0], k[2] * h[0]), h[0]))
        * np.sign(p[..., 1] - h[0]),
        p[..., 2] - h[1],
    )
    return np.minimum(np.maximum(d[..., 0], d[..., 1]), 0.0) + length(np.maximum(d, 0.0))


def sdTriPrism(p, h):
    """Triangular prism, axis z: inradius h.x * 0.5 (apex on +y), half length h.y. A bound."""
    p, h = _f(p), _f(h)
    q = np.abs(p)
    return np.maximum(
        q[..., 2] - h[1],
        np.maximum(q[..., 0] * 0.8660254 + p[..., 1] * 0.5, -p[..., 1]) - h[0] * 0.5,
    )


def sdLink(p, le, r1, r2):
    """Chain link in the xy plane: le = half straight length, r1, r2 = centre, tube radii. Exact."""
    p, le, r1, r2 = _f(p), F32(le), F32(r1), F32(r2)
    q = _vec(p[..., 0], np.maximum(np.abs(p[..., 1]) - le, 0.0), p[..., 2])
    return length(_vec(length(q[..., 0:2]) - r1, q[..., 2])) - r2


def sdCappedTorus(p, sc, ra, rb):
    """Torus arc in the xy plane: sc = (sin, cos) of half opening angle, ra, rb radii. Exact."""
    p, sc, ra, rb = _f(p), _f(sc), F32(ra), F32(rb)
    p = p.copy()
    p[..., 0] = np.abs(p[..., 0])
    k = np.where(
        sc[1] * p[..., 0] > sc[0] * p[..., 1],
        length(p - _f([ra * sc[0], ra * sc[1], 0.0])),
        length(_vec(length(p[..., 0:2]) - ra, p[..., 2])),
    )
    return k - rb


def sdBoxFrame(p, b, e):
    """Box edges: b = half extents (outer), e = half thickness of the bars. Exact outside, a
    bound inside where the bars meet."""
    p, b, e = _f(p), _f(b), F32(e)
    p = np.abs(p) - b
    q = np.abs(p + e) - e
    px, py, pz = p[..., 0], p[..., 1], p[..., 2]
    qx, qy, qz = q[..., 0], q[..., 1], q[..., 2]
    return np.minimum(
        np.minimum(
            length(np.maximum(_vec(px, qy, qz), 0.0))
            + np.minimum(np.maximum(px, np.maximum(qy, qz)), 0.0),
            length(np.maximum(_vec(qx, py, qz), 0.0))
            + np.minimum(np.maximum(qx, np.maximum(py, qz)), 0.0),
        ),
        length(np.maximum(_vec(qx, qy, pz), 0.0))
        + np.minimum(np.maximum(qx, np.maximum(qy, pz)), 0.0),
    )


def sdPyramid(p, h):
    """Square pyramid: unit square base on y = 0, apex at (0, h, 0). Exact (base included)."""
    p, h = _f(p), F32(h)
    # GLSL early return for points below the base plane, selected per point at the end.
    below = p[..., 1] <= 0.0
    base = length(np.maximum(np.abs(p) - _f([0.5, 0.0, 0.5]), 0.0))
    m2 = h * h + 0.25
    p = p.copy()
    p[..., [0, 2]] = np.abs(p[..., [0, 2]])
    p[..., [0, 2]] = np.where((p[..., 2] > p[..., 0])[..., None], p[..., [2, 0]], p[..., [0, 2]])
    p[..., [0, 2]] -= 0.5
    q = _vec(p[..., 2], h * p[..., 1] - 0.5 * p[..., 0], h * p[..., 0] + 0.5 * p[..., 1])
    s = np.maximum(-q[..., 0], 0.0)
    t = clamp((q[..., 1] - 0.5 * p[..., 2]) / (m2 + 0.25), 0.0, 1.0)
    a = m2 * (q[..., 0] + s) * (q[..., 0] + s) + q[..., 1] * q[..., 1]
    b = m2 * (q[..., 0] + 0.5 * t) * (q[..., 0] + 0.5 * t) + (q[..., 1] - m2 * t) * (
        q[..., 1] - m2 * t
    )
    d2 = np.where(
        np.minimum(q[..., 1], -q[..., 0] * m2 - q[..., 1] * 0.5) > 0.0, F32(0.0), np.minimum(a, b)
    )
    d = np.sqrt((d2 + q[..., 2] * q[..., 2]) / m2) * np.sign(np.maximum(q[..., 2], -p[..., 1]))
    return np.where(below, base, np.maximum(d, -p[..., 1]))


def sdVerticalCapsule(p, h, r):
    """Capsule along y: h = half of its full height, r = radius. Exact."""
    p, h, r = _f(p), F32(h), F32(r)
    c = np.maximum(h - r, F32(0.0))
    y = p[..., 1] - clamp(p[..., 1], -c, c)
    return length(_vec(p[..., 0], y, p[..., 2])) - r


def sdRoundedCylinder(p, r, h, rb):
    """Cylinder with rounded rims, axis y: radius r, half height h, rounding rb. Exact."""
    p, r, h, rb = _f(p), F32(r), F32(h), F32(rb)
    d = _vec(length(p[..., [0, 2]]) - r + rb, np.abs(p[..., 1]) - h + rb)
    return np.minimum(np.maximum(d[..., 0], d[..., 1]), 0.0) + length(np.maximum(d, 0.0)) - rb


def sdCappedConeAB(p, a, b, ra, rb):
    """Cone frustum from a (radius ra) to b (radius rb). Exact."""
    p, a, b, ra, rb = _f(p), _f(a), _f(b), F32(ra), F32(rb)
    ba = b - a
    pa = p - a
    l = length(ba)
    t = dot(pa, ba) / dot(ba, ba)
    x = length(pa - ba * t[..., None])
    return sdCappedCone(_vec(x, (t - 0.5) * l, np.zeros_like(x)), F32(0.5) * l, ra, rb)


def sdRoundCone(p, r1, r2, h):
    """Round cone, axis y: balls r1 at y = -h/2 and r2 at y = +h/2 and the tangent cone."""
    p, r1, r2, h = _f(p), F32(r1), F32(r2), F32(h)
    q = _vec(length(p[..., [0, 2]]), p[..., 1] + F32(0.5) * h)
    b = (r1 - r2) / h
    a = np.sqrt(F32(1.0) - b * b)
    k = dot(q, _f([-b, a]))
    # the GLSL early returns, selected per point
    low = length(q) - r1
    high = length(q - _f([0.0, h])) - r2
    side = dot(q, _f([a, b])) - r1
    return np.where(k < 0.0, low, np.where(k > a * h, high, side))


def sdSolidAngle(p, sc, ra):
    """Ball of radius ra within the cone of half angle (sin, cos) = sc about +y. Exact."""
    p, sc, ra = _f(p), _f(sc), F32(ra)
    q = _vec(length(p[..., [0, 2]]), p[..., 1])
    l = length(q) - ra
    m = length(q - sc * clamp(dot(q, sc), 0.0, ra)[..., None])
    return np.maximum(l, m * np.sign(sc[1] * q[..., 0] - sc[0] * q[..., 1]))


def sdRhombus(p, la, lb, h, ra):
    """Rhombus slab: half diagonals la (x), lb (z), half height h (y), rounding ra. Exact."""
    p, la, lb, h, ra = _f(p), F32(la), F32(lb), F32(h), F32(ra)
    p = np.abs(p)
    a = _f([la - ra, 0.0])
    e = _f([ra - la, lb - ra])
    w = p[..., [0, 2]] - a
    s = np.sign(p[..., 0] * e[1] + p[..., 2] * a[0] - a[0] * e[1])
    d = length(w - e * clamp(dot(w, e) / dot(e, e), 0.0, 1.0)[..., None]) * s - ra
    q = _vec(d, p[..., 1] - h)
    return np.minimum(np.maximum(q[..., 0], q[..., 1]), 0.0) + length(np.maximum(q, 0.0))


def sdCutSphere(p, r, h):
    """The part of a ball of radius r above the plane y = h. Exact."""
    p, r, h = _f(p), F32(r), F32(h)
    w = np.sqrt(r * r - h * h)
    q = _vec(length(p[..., [0, 2]]), p[..., 1])
    arc = np.where(w * q[..., 1] - h * q[..., 0] >= 0.0, np.abs(length(q) - r),
                   length(q - _f([w, h])))
    disc = length(_vec(np.maximum(q[..., 0] - w, 0.0), q[..., 1] - h))
    d = np.minimum(arc, disc)
    return np.where((length(q) < r) & (q[..., 1] > h), -d, d)


def sdCutHollowSphere(p, r, h, t):
    """Bowl: the sphere of radius r below y = h as a skin t thick on each side. Exact."""
    p, r, h, t = _f(p), F32(r), F32(h), F32(t)
    w = np.sqrt(r * r - h * h)
    q = _vec(length(p[..., [0, 2]]), p[..., 1])
    return np.where(h * q[..., 0] < w * q[..., 1], length(q - _f([w, h])),
                    np.abs(length(q) - r)) - t


def sdDeathStar(p3, ra, rb, d):
    """Ball ra minus ball rb centred at (d, 0, 0). Exact."""
    p3, ra, rb, d = _f(p3), F32(ra), F32(rb), F32(d)
    a = (ra * ra - rb * rb + d * d) / (F32(2.0) * d)
    b = np.sqrt(np.maximum(ra * ra - a * a, F32(0.0)))
    p = _vec(p3[..., 0], length(p3[..., [1, 2]]))
    rim = p[..., 0] * b - p[..., 1] * a > d * np.maximum(b - p[..., 1], 0.0)
    return np.where(rim, length(p - _f([a, b])),
                    np.maximum(length(p) - ra, rb - length(p - _f([d, 0.0]))))


def sdHorseshoe(p, sc, r, le, w):
    """Horseshoe in the xy plane, open at -y: arc r, half opening sc, legs le, section w."""
    p, sc, r, le, w = _f(p), _f(sc), F32(r), F32(le), _f(w)
    px, py = np.abs(p[..., 0]), p[..., 1]
    t = _f([sc[1], -sc[0]])
    along = px * t[0] + py * t[1]
    s = np.where(along > 0.0, px * sc[0] + py * sc[1] - r, length(_vec(px, py)) - r)
    q = _vec(along - le, np.abs(s) - w[0], np.abs(p[..., 2]) - w[1])
    return np.minimum(np.maximum(q[..., 0], np.maximum(q[..., 1], q[..., 2])), 0.0) \
        + length(np.maximum(q, 0.0))  # fmt: skip


def segmentDistance2(p, a, b):
    """Squared distance from p to the segment a-b."""
    p, a, b = _f(p), _f(a), _f(b)
    ba = b - a
    pa = p - a
    q = pa - ba * clamp(dot(pa, ba) / dot(ba, ba), 0.0, 1.0)[..., None]
    return dot(q, q)


def _cross(a, b):
    """GLSL cross() of two vec3 parameters (one vector each)."""
    return _f([a[1] * b[2] - b[1] * a[2], a[2] * b[0] - b[2] * a[0], a[0] * b[1] - b[0] * a[1]])


def sdTriangle(p, a, b, c, t):
    """Triangle a, b, c as a plate t thick on each side. Exact."""
    p, a, b, c, t = _f(p), _f(a), _f(b), _f(c), F32(t)
    n = _cross(b - a, c - a)
    over = (dot(_cross(b - a, n), p - a) <= 0.0) & (dot(_cross(c - b, n), p - b) <= 0.0) \
        & (dot(_cross(a - c, n), p - c) <= 0.0)  # fmt: skip
    s = dot(n, p - a)
    d2 = np.where(over, s * s / dot(n, n),
                  np.minimum(np.minimum(segmentDistance2(p, a, b), segmentDistance2(p, b, c)),
                             segmentDistance2(p, c, a)))  # fmt: skip
    return np.sqrt(d2) - t


def sdQuad(p, a, b, c, d, t):
    """Planar convex quad a, b, c, d as a plate t thick on each side. Exact."""
    p, a, b, c, d, t = _f(p), _f(a), _f(b), _f(c), _f(d), F32(t)
    n = _cross(b - a, d - a)
    over = (dot(_cross(b - a, n), p - a) <= 0.0) & (dot(_cross(c - b, n), p - b) <= 0.0) \
        & (dot(_cross(d - c, n), p - c) <= 0.0) & (dot(_cross(a - d, n), p - d) <= 0.0)
    s = dot(n, p - a)
    d2 = np.where(over, s * s / dot(n, n),
                  np.minimum(np.minimum(segmentDistance2(p, a, b), segmentDistance2(p, b, c)),
                             np.minimum(segmentDistance2(p, c, d),
                                        segmentDistance2(p, d, a))))  # fmt: skip
    return np.sqrt(d2) - t


def sdTetrahedron(p, r):
    """Regular tetrahedron, r = centre to each face. Exact inside, a bound outside."""
    p, r = _f(p), F32(r)
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    return np.maximum(np.maximum(x + y + z, x - y - z), np.maximum(y - x - z, z - x - y)) \
        * F32(0.57735027) - r  # fmt: skip


def sdDodecahedron(p, r):
    """Regular dodecahedron, r = centre to each face. Exact inside, a bound outside."""
    p, r = _f(p), F32(r)
    n = _f([0.85065081, 0.52573111])
    p = np.abs(p)
    return np.maximum(np.maximum(dot(p, _f([0.0, n[0], n[1]])), dot(p, _f([n[1], 0.0, n[0]]))),
                      dot(p, _f([n[0], n[1], 0.0]))) - r


def sdIcosahedron(p, r):
    """Regular icosahedron, r = centre to each face. Exact inside, a bound outside."""
    p, r = _f(p), F32(r)
    n = _f([1.61803399, 0.61803399])
    p = np.abs(p)
    m = np.maximum(np.maximum(p[..., 0] + p[..., 1] + p[..., 2], dot(p, _f([0.0, n[0], n[1]]))),
                   np.maximum(dot(p, _f([n[1], 0.0, n[0]])), dot(p, _f([n[0], n[1], 0.0]))))
    return m * F32(0.57735027) - r
