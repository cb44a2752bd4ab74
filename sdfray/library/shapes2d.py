"""NumPy twins of sdfray/library/shapes2d.glsl; same names, same order; keep them in step.

2D points are (..., 2) float32 arrays, 3D points (..., 3); distances (...,). Vector parameters
are length-2 sequences or arrays, scalars floats; everything is float32, as in primitives.py.
"""

from __future__ import annotations

import numpy as np

from .operators import smoothDifferenceWeight, smoothIntersectionWeight, smoothUnionWeight
from .primitives import _f, _vec, clamp, dot, length, mix

F32 = np.float32


def _x(v):
    return v[..., 0]


def _y(v):
    return v[..., 1]


# ---- 2D shapes --------------------------------------------------------------------------------


def sdCircle(p, r):
    """Circle of radius r. Exact."""
    return length(_f(p)) - F32(r)


def sdRectangle(p, b):
    """Axis-aligned rectangle, b = half extents. Exact."""
    p, b = _f(p), _f(b)
    d = np.abs(p) - b
    return length(np.maximum(d, 0.0)) + np.minimum(np.maximum(_x(d), _y(d)), 0.0)


def sdRoundedRectangle(p, b, r):
    """Rectangle with round corners: b = half extents, r = corner radius. Exact."""
    p, b, r = _f(p), _f(b), F32(r)
    q = np.abs(p) - b + r
    return length(np.maximum(q, 0.0)) + np.minimum(np.maximum(_x(q), _y(q)), 0.0) - r


def sdRegularPolygon(p, r, an):
    """Regular polygon: r = centre to vertex, an = pi / sides; one side faces -y. Exact."""
    p, r, an = _f(p), F32(r), F32(an)
    a = np.arctan2(_x(p), -_y(p))
    w = a - F32(2.0) * an * np.floor((a + an) / (F32(2.0) * an))
    q = length(p)[..., None] * _vec(np.cos(w), np.abs(np.sin(w)))
    e = _vec(r * np.cos(an), r * np.sin(an))
    return length(q - _vec(np.broadcast_to(e[0], _x(q).shape), clamp(_y(q), 0.0, e[1]))) \
        * np.sign(_x(q) - e[0])  # fmt: skip


def polygonEdge(p, acc, a, b):
    """One edge a -> b of a polygon: acc = (least squared distance so far, sign so far)."""
    p, acc, a, b = _f(p), _f(acc), _f(a), _f(b)
    e = b - a
    w = p - a
    q = w - e * clamp(dot(w, e) / dot(e, e), 0.0, 1.0)[..., None]
    s = np.broadcast_to(_y(acc), _x(p).shape)
    c = e[0] * _y(w) - e[1] * _x(w)
    up = (a[1] <= _y(p)) & (_y(p) < b[1])
    down = (b[1] <= _y(p)) & (_y(p) < a[1])
    s = np.where((up & (c > 0.0)) | (down & (c < 0.0)), -s, s)
    return _vec(np.minimum(_x(acc), dot(q, q)), s)


def polygonDistance(acc):
    """The signed distance of a polygon from its last polygonEdge. Exact."""
    acc = _f(acc)
    return _y(acc) * np.sqrt(_x(acc))


def sdSegment(p, a, b, r):
    """Segment a-b as a stroke of half width r. Exact."""
    p, a, b, r = _f(p), _f(a), _f(b), F32(r)
    pa = p - a
    ba = b - a
    h = clamp(dot(pa, ba) / np.maximum(dot(ba, ba), F32(1e-12)), 0.0, 1.0)
    return length(pa - ba * h[..., None]) - r


def sdArc(p, sc, ra, rb):
    """Arc symmetric about +y: sc = (sin, cos) of the half opening, ra radius, rb half width."""
    p, sc, ra, rb = _f(p), _f(sc), F32(ra), F32(rb)
    p = _vec(np.abs(_x(p)), _y(p))
    k = np.where(sc[1] * _x(p) > sc[0] * _y(p), length(p - sc * ra), np.abs(length(p) - ra))
    return k - rb


def sdEllipse(p, r):
    """Ellipse, r = semi-axes. A bound: (length(p/r) - 1) * min(r)."""
    p, r = _f(p), _f(r)
    return (length(p / r) - F32(1.0)) * np.minimum(r[0], r[1])


# ---- 2D combinations (of distances) -----------------------------------------------------------


def op2Union(a, b):
    return np.minimum(a, b)


def op2Intersection(a, b):
    return np.maximum(a, b)


def op2Difference(a, b):
    return np.maximum(a, -b)


def op2SmoothUnion(a, b, k):
    h = smoothUnionWeight(a, b, k)
    return mix(b, a, h) - k * h * (1.0 - h)


def op2SmoothIntersection(a, b, k):
    h = smoothIntersectionWeight(a, b, k)
    return mix(b, a, h) + k * h * (1.0 - h)


def op2SmoothDifference(a, b, k):
    h = smoothDifferenceWeight(a, b, k)
    return mix(a, -b, h) + k * h * (1.0 - h)


# ---- 2D transforms ----------------------------------------------------------------------------


def op2Translate(p, t):
    return _f(p) - _f(t)


def op2Rotate(p, angle):
    """Rotation of the shape by angle (radians, counter-clockwise), applied inversely."""
    p, angle = _f(p), F32(angle)
    c = np.cos(angle)
    s = np.sin(angle)
    return _vec(c * _x(p) + s * _y(p), c * _y(p) - s * _x(p))


def op2Scale(p, s):
    return _f(p) / F32(s)


# ---- solids from profiles ---------------------------------------------------------------------


def opSliceXY(p):
    p = _f(p)
    return _vec(p[..., 0], p[..., 1])


def opTwistXY(p, k):
    p, k = _f(p), F32(k)
    c = np.cos(k * p[..., 2])
    s = np.sin(k * p[..., 2])
    return _vec(c * p[..., 0] + s * p[..., 1], c * p[..., 1] - s * p[..., 0])


def opRevolve(p, offset):
    p = _f(p)
    return _vec(length(_vec(p[..., 0], p[..., 2])) - F32(offset), p[..., 1])


def sdExtrude(p, d, h):
    """Extrusion along z of a profile of distance d at p.xy; h = half height. Exact."""
    p, d, h = _f(p), _f(d), F32(h)
    w = _vec(d, np.abs(p[..., 2]) - h)
    return np.minimum(np.maximum(_x(w), _y(w)), 0.0) + length(np.maximum(w, 0.0))


def outerCylinder(p, r, h):
    """The extruded cylinder of radius r about z holding a profile: a lower bound."""
    p = _f(p)
    return sdExtrude(p, length(_vec(p[..., 0], p[..., 1])) - F32(r), h)


def sdTwistedExtrude(p, d, h, k, r):
    """A twisted extrusion; d = the profile's distance at opTwistXY(p, k). A bound."""
    p, k = _f(p), F32(k)
    e = sdExtrude(p, d, h)
    return np.maximum(e / (1.0 + np.abs(k) * (length(_vec(p[..., 0], p[..., 1])) + np.abs(e))),
                      outerCylinder(p, r, h))


def sdExtrudeTo(p, a, b, h, ease, r):
    """Profile a at z = -h morphing into b at z = +h; ease 0 linear, 1 smoothstep. A bound."""
    p, a, b, h, ease = _f(p), _f(a), _f(b), F32(h), F32(ease)
    t = clamp(0.5 + 0.5 * p[..., 2] / h, 0.0, 1.0)
    f = mix(t, t * t * (3.0 - 2.0 * t), ease)
    e = sdExtrude(p, mix(a, b, f), h)
    slope = (F32(1.0) + F32(0.5) * ease) / (F32(2.0) * h)
    g = slope * (np.abs(b - a) + 2.0 * np.abs(e))
    return np.maximum(e / (1.0 + g), outerCylinder(p, r, h))


def sdRevolved(p, d):
    """A solid of revolution: d = the profile's distance at opRevolve(p, offset)."""
    return _f(d)
