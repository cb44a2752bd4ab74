"""NumPy twins of sdfray/library/operators.glsl; same names, same order; keep them in step.

Combinations of the (distance, id) algebra take and return ``vec2`` values: float32 arrays of
shape (..., 2), ``a[..., 0]`` = distance (``a.x``), ``a[..., 1]`` = material id (``a.y``).
The Surface variants carry a :class:`Surface` (a struct of arrays). Domain operators map (..., 3)
points; ``*Bound`` functions correct a distance. Everything is float32; a ternary ``c ? a : b``
evaluated per point is ``np.where(c, a, b)``.

The GLSL built-ins these files need beyond primitives.py's (``normalize``, ``cross``, ``step``,
``fract``, ``radians``, ...) are defined here with GLSL semantics along axis -1.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .primitives import _f, _vec, clamp, dot, length, mix

F32 = np.float32



# --- more GLSL built-ins (vectorized along axis -1) ------------------------------------------


def normalize(v) -> np.ndarray:
    """GLSL normalize(): v / length(v) along the last axis."""
    v = _f(v)
    return v / length(v)[..., None]


def cross(a, b) -> np.ndarray:
    """GLSL cross() of vec3s (broadcasting)."""
    a, b = np.broadcast_arrays(_f(a), _f(b))
    return _vec(
        a[..., 1] * b[..., 2] - b[..., 1] * a[..., 2],
        a[..., 2] * b[..., 0] - b[..., 2] * a[..., 0],
        a[..., 0] * b[..., 1] - b[..., 0] * a[..., 1],
    )


def step(edge, x) -> np.ndarray:
    """GLSL step(): 0.0 where x < edge, else 1.0."""
    return np.where(_f(x) < _f(edge), F32(0.0), F32(1.0))


def fract(x) -> np.ndarray:
    """GLSL fract(): x - floor(x)."""
    x = _f(x)
    return x - np.floor(x)


def radians(deg) -> np.ndarray:
    """GLSL radians(): deg * pi / 180, in float32."""
    return _f(deg) * F32(np.pi / 180.0)


def _times(v, s) -> np.ndarray:
    """``v * s`` for one vector v (k,) and a float per point s (...): (..., k), laid out
    component-major like primitives._vec (the same values as ``v * s[..., None]``, faster)."""
    v, s = _f(v), _f(s)
    return np.moveaxis(v.reshape(v.shape + (1,) * s.ndim) * s, 0, -1)


def _x(v) -> np.ndarray:
    """``v.x`` of a vec2 (distance, id)."""
    return v[..., 0]


def _pick(cond, a, b) -> np.ndarray:
    """``cond ? a : b`` per point, for vec2 values."""
    return np.where(cond[..., None], a, b)


# ---- combinations: hard ----------------------------------------------------------------------


def opUnion(a, b):
    return _pick(_x(a) < _x(b), a, b)


def opIntersection(a, b):
    return _pick(_x(a) > _x(b), a, b)


def opDifference(a, b):
    """a minus b; the result keeps a's material."""
    return _vec(np.maximum(_x(a), -_x(b)), a[..., 1])


# ---- combinations: smooth (polynomial smooth min, iq) ---------------------------------------
# h is the weight of a; the material of the side with more weight wins


def smoothUnionWeight(a, b, k):
    return clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)


def smoothIntersectionWeight(a, b, k):
    return clamp(0.5 - 0.5 * (b - a) / k, 0.0, 1.0)


def smoothDifferenceWeight(a, b, k):
    return clamp(0.5 - 0.5 * (b + a) / k, 0.0, 1.0)


def opSmoothUnion(a, b, k):
    h = smoothUnionWeight(_x(a), _x(b), k)
    return _vec(mix(_x(b), _x(a), h) - k * h * (1.0 - h), np.where(h > 0.5, a[..., 1], b[..., 1]))


def opSmoothIntersection(a, b, k):
    h = smoothIntersectionWeight(_x(a), _x(b), k)
    return _vec(mix(_x(b), _x(a), h) + k * h * (1.0 - h), np.where(h > 0.5, a[..., 1], b[..., 1]))


def opSmoothDifference(a, b, k):
    h = smoothDifferenceWeight(_x(a), _x(b), k)
    return _vec(mix(_x(a), -_x(b), h) + k * h * (1.0 - h), a[..., 1])


# ---- the same combinations on Surfaces (distance + material) --------------------------------


@dataclass(frozen=True)
class Surface:
    """GLSL ``struct Surface`` as a struct of arrays: d (...,), color (..., 3), shininess (...,),
    specular (...,), id (...,). Frozen: GLSL passes structs by value, so a twin that assigns a
    field (``a.d = ...``) makes a copy with :func:`dataclasses.replace`."""

    d: np.ndarray
    color: np.ndarray
    shininess: np.ndarray
    specular: np.ndarray
    id: np.ndarray


def _pickSurface(cond, a: Surface, b: Surface) -> Surface:
    """``cond ? a : b`` per point, for Surfaces."""
    return Surface(
        np.where(cond, a.d, b.d),
        np.where(cond[..., None], a.color, b.color),
        np.where(cond, a.shininess, b.shininess),
        np.where(cond, a.specular, b.specular),
        np.where(cond, a.id, b.id),
    )


def mixSurface(b: Surface, a: Surface, h, d) -> Surface:
    # h = weight of a, as GLSL mix(b, a, h)
    return Surface(
        _f(d),
        mix(b.color, a.color, h[..., None]),
        mix(b.shininess, a.shininess, h),
        mix(b.specular, a.specular, h),
        np.where(h > 0.5, a.id, b.id),
    )


def surfUnion(a: Surface, b: Surface) -> Surface:
    return _pickSurface(a.d < b.d, a, b)


def surfIntersection(a: Surface, b: Surface) -> Surface:
    return _pickSurface(a.d > b.d, a, b)


def surfDifference(a: Surface, b: Surface) -> Surface:
    a = replace(a, d=np.maximum(a.d, -b.d))
    return a


def surfSmoothUnion(a: Surface, b: Surface, k) -> Surface:
    h = smoothUnionWeight(a.d, b.d, k)
    return mixSurface(b, a, h, mix(b.d, a.d, h) - k * h * (1.0 - h))


def surfSmoothIntersection(a: Surface, b: Surface, k) -> Surface:
    h = smoothIntersectionWeight(a.d, b.d, k)
    return mixSurface(b, a, h, mix(b.d, a.d, h) + k * h * (1.0 - h))


def surfSmoothDifference(a: Surface, b: Surface, k) -> Surface:
    h = smoothDifferenceWeight(a.d, b.d, k)
    a = replace(a, d=mix(a.d, -b.d, h) + k * h * (1.0 - h))
    return a


# ---- transforms (the point moves by the inverse transform) ----------------------------------


def opTranslate(p, t):
    return _f(p) - _f(t)


def opRotateAxis(p, axis, angle):
    """Rotation of the object by angle (radians) about a unit axis (Rodrigues), applied
    inversely."""
    p, axis, angle = _f(p), _f(axis), F32(angle)
    c = np.cos(angle)
    s = np.sin(angle)
    # inverse rotation = rotation by -angle
    return p * c - cross(axis, p) * s + _times(axis, dot(axis, p)) * (1.0 - c)


def opScale(p, s):
    return _f(p) / F32(s)


def opScaleBound(d, s):
    return d * F32(s)


# ---- domain operators -----------------------------------------------------------------------
# s = cell size per axis; 0 leaves that axis alone. floor(x + 0.5) rather than round() so
# every backend breaks ties the same way.


def opRepeat(p, s):
    p, s = _f(p), _f(s)
    safe = np.maximum(s, F32(1e-6))
    q = p - s * np.floor(p / safe + 0.5)
    return mix(p, q, step(F32(1e-6), s))


def opRepeatLimited(p, s, c):
    """c = instances on each side of the origin per axis (2c + 1 in all)."""
    p, s, c = _f(p), _f(s), _f(c)
    safe = np.maximum(s, F32(1e-6))
    q = p - s * clamp(np.floor(p / safe + 0.5), -c, c)
    return mix(p, q, step(F32(1e-6), s))


def opMirror(p, mask):
    """mask = 1 on each mirrored axis."""
    p = _f(p)
    return mix(p, np.abs(p), _f(mask))


def opTwist(p, k):
    """Twist about the y axis by k radians per unit of height."""
    p, k = _f(p), F32(k)
    c = np.cos(k * p[..., 1])
    s = np.sin(k * p[..., 1])
    return _vec(c * p[..., 0] - s * p[..., 2], p[..., 1], s * p[..., 0] + c * p[..., 2])


def opTwistBound(d, p, k):
    """The twist stretches space by at most 1 + |k| * r at radius r from the axis; dividing by
    the stretch at the farthest radius the true surface can be at keeps a lower bound."""
    p, k = _f(p), F32(k)
    return d / (1.0 + np.abs(k) * (length(p[..., [0, 2]]) + np.abs(d)))


def opBend(p, k):
    """Bend in the xy plane by k radians per unit along x."""
    p, k = _f(p), F32(k)
    c = np.cos(k * p[..., 0])
    s = np.sin(k * p[..., 0])
    return _vec(c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1], p[..., 2])


def opBendBound(d, p, k):
    p, k = _f(p), F32(k)
    return d / (1.0 + np.abs(k) * (length(p[..., 0:2]) + np.abs(d)))


def opElongate(p, h):
    """Stretch the child by h on each axis (exact outside)."""
    p, h = _f(p), _f(h)
    return p - clamp(p, -h, h)


def opRound(d, r):
    return d - F32(r)


def opShell(d, thickness):
    return np.abs(d) - F32(0.5) * F32(thickness)
