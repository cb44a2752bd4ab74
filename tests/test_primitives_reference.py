"""Tests of the NumPy twins in sdfray/library/primitives.py (and a compile check of the GLSL).

- analytic values: at least one known distance per primitive;
- Lipschitz: every primitive is 1-Lipschitz for random valid parameters (hypothesis);
- surface: points built analytically on the surface give |d| ~ 0;
- bound: |d(p)| never exceeds the distance from p to a sampled point of the other sign;
- GLSL: primitives.glsl compiles as GLSL 4.30 (compute) and GLSL ES 3.00 (fragment), and every
  `float sdXxx(` in it has a NumPy twin.
"""

from __future__ import annotations

import math
import re
import zlib
from pathlib import Path

import numpy as np
import pytest
from conftest import glslang_check
from hypothesis import given, settings
from hypothesis import strategies as st

from sdfray.library import primitives as prim
from sdfray.library.primitives import PRIMITIVES

GLSL_DIR = Path(prim.__file__).resolve().parent
F32 = np.float32


def ev(name, points, *args):
    """Evaluate a twin on points (any float array of shape (N, 3) or (3,)); check the dtype."""
    p = np.atleast_2d(np.asarray(points, dtype=F32))
    d = PRIMITIVES[name](p, *args)
    assert d.dtype == np.float32, f"{name} returned {d.dtype}"
    assert d.shape == (p.shape[0],), f"{name} returned shape {d.shape}"
    return d


def unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


# --------------------------------------------------------------------------------------------
# Analytic values
# --------------------------------------------------------------------------------------------

S3 = math.sqrt(3.0)
A = 0.6  # half opening angle of the capped torus cases
SC = (math.sin(A), math.cos(A))

# (name, args, point, expected distance)
ANALYTIC = [
    ("sdSphere", (1.5,), (0, 0, 0), -1.5),
    ("sdSphere", (1.5,), (0, 3, 4), 3.5),
    ("sdBox", ((1, 2, 3),), (2.5, 0, 0), 1.5),
    ("sdBox", ((1, 2, 3),), (0, 0, 0), -1.0),
    ("sdBox", ((1, 2, 3),), (2, 3, 3), math.sqrt(2.0)),
    ("sdRoundBox", ((1, 1, 1), 0.25), (3, 0, 0), 2.0),
    ("sdRoundBox", ((1, 1, 1), 0.25), (0, 0, 0), -1.0),
    ("sdRoundBox", ((1, 1, 1), 0.25), (2, 2, 2), 1.25 * S3 - 0.25),
    ("sdPlane", (unit((1, 2, 2)), 0.5), (0, 0, 0), -0.5),
    ("sdPlane", ((0, 1, 0), 0.5), (7, 2.5, -3), 2.0),
    ("sdTorus", ((2.0, 0.5),), (2, 0, 0), -0.5),
    ("sdTorus", ((2.0, 0.5),), (0, 0, 0), 1.5),
    ("sdTorus", ((2.0, 0.5),), (0, 0, -2), -0.5),
    ("sdCapsule", ((0, -1, 0), (0, 1, 0), 0.5), (0, 3, 0), 1.5),
    ("sdCapsule", ((0, -1, 0), (0, 1, 0), 0.5), (2, 0.3, 0), 1.5),
    ("sdCapsule", ((1, 1, 1), (1, 1, 1), 0.5), (1, 1, 3), 1.5),  # degenerate: a sphere
    ("sdCappedCylinder", (1.0, 0.5), (0, 0, 0), -0.5),
    ("sdCappedCylinder", (1.0, 0.5), (0, 3, 0), 2.0),
    ("sdCappedCylinder", (1.0, 0.5), (2.5, 0.2, 0), 2.0),
    ("sdCappedCylinder", (1.0, 0.5), (0, 4, 4.5), 5.0),  # off the rim: 3-4-5
    ("sdCappedCone", (1.0, 1.0, 0.5), (0, 3, 0), 2.0),  # above the top cap
    ("sdCappedCone", (1.0, 1.0, 0.5), (0, -2, 0), 1.0),  # below the bottom cap
    ("sdCappedCone", (1.0, 1.0, 0.5), (4.5, 4, 0), 5.0),  # off the top rim: 3-4-5
    ("sdCappedCone", (1.0, 0.5, 0.5), (2, 0, 0), 1.5),  # r1 == r2: a cylinder
    ("sdCappedCone", (1.0, 1.0, 0.0), (0, 0, 0), -1.0 / math.sqrt(5.0)),  # side 2x + y = 1
    ("sdEllipsoid", ((1, 2, 3),), (0, 0, 0), -1.0),
    ("sdEllipsoid", ((1, 2, 3),), (2, 0, 0), 1.0),
    ("sdEllipsoid", ((2, 2, 2),), (0, 0, 5), 3.0),  # a sphere: exact
    ("sdOctahedron", (1.0,), (2, 0, 0), 1.0),  # vertex direction
    ("sdOctahedron", (1.0,), (0, -3, 0), 2.0),
    ("sdOctahedron", (1.0,), (1, 1, 1), 2.0 / S3),  # face direction
    ("sdOctahedron", (1.0,), (0, 0, 0), -1.0 / S3),
    ("sdOctahedron", (1.0,), (1, 1, 0), math.sqrt(0.5)),  # edge direction
    ("sdHexPrism", ((1.0, 2.0),), (0, 3, 0), 2.0),  # flat side faces +y
    ("sdHexPrism", ((1.0, 2.0),), (0, 0, 5), 3.0),
    ("sdHexPrism", ((1.0, 2.0),), (0, 0, 0), -1.0),
    ("sdHexPrism", ((1.0, 2.0),), (3.0 * math.cos(math.pi / 6), 1.5, 0), 2.0),  # 30 deg face
    ("sdHexPrism", ((1.0, 2.0),), (4.0 / S3, 0, 0), 2.0 / S3),  # vertex direction
    ("sdTriPrism", ((1.0, 2.0),), (0, -1.5, 0), 1.0),  # below the base
    ("sdTriPrism", ((1.0, 2.0),), (0, 0, 4), 2.0),
    ("sdTriPrism", ((1.0, 2.0),), (0, 0, 0), -0.5),
    ("sdLink", (1.0, 1.0, 0.25), (1, 0, 0), -0.25),
    ("sdLink", (1.0, 1.0, 0.25), (0, 2, 0), -0.25),
    ("sdLink", (1.0, 1.0, 0.25), (0, 0, 0), 0.75),
    ("sdLink", (1.0, 1.0, 0.25), (0, 4, 0), 1.75),
    ("sdCappedTorus", (SC, 1.0, 0.25), (0, 1, 0), -0.25),  # on the arc's centre line
    ("sdCappedTorus", (SC, 1.0, 0.25), (0, -1, 0), 2.0 * math.cos(A / 2.0) - 0.25),
    ("sdCappedTorus", (SC, 1.0, 0.25), (0, 0, 0), 0.75),
    ("sdBoxFrame", ((1, 1, 1), 0.1), (0, 0, 0), 0.8 * math.sqrt(2.0)),  # bars 2e wide
    ("sdBoxFrame", ((1, 1, 1), 0.1), (1, 1, 0), 0.0),
    ("sdBoxFrame", ((1, 1, 1), 0.1), (3, 1, 0), 2.0),
    ("sdBoxFrame", ((1, 1, 1), 0.1), (0.95, 0.95, 0.5), -0.05),
    ("sdPyramid", (1.0,), (0, 1, 0), 0.0),  # apex
    ("sdPyramid", (1.0,), (0, 3, 0), 2.0),
    ("sdPyramid", (1.0,), (0, -0.5, 0), 0.5),  # below the base
    ("sdPyramid", (1.0,), (0.2, -0.3, 0.1), 0.3),
    ("sdPyramid", (1.0,), (1.5, -1.0, 0), math.sqrt(2.0)),  # off a base edge
    ("sdPyramid", (1.0,), (0, 0.1, 0), -0.1),  # inside, nearest to the base
    ("sdPyramid", (1.0,), (0.5, 0, 0.5), 0.0),  # base corner
]


@pytest.mark.parametrize(
    "name,args,point,expected", ANALYTIC, ids=[f"{c[0]}-{i}" for i, c in enumerate(ANALYTIC)]
)
def test_analytic_values(name, args, point, expected):
    d = ev(name, point, *args)
    assert d[0] == pytest.approx(expected, abs=2e-6)


def test_every_primitive_has_analytic_values():
    assert {c[0] for c in ANALYTIC} == set(PRIMITIVES)


def test_cone_side_distance():
    # Cone r1 = 1 at y = -1, r2 = 0 at y = +1: side line through (1, -1) and (0, 1).
    # The point (1, 1) (in the xz-radius / y plane) projects inside the side segment.
    n = unit((2.0, 1.0))  # outward normal of the side line
    expected = float(np.dot(np.array([1.0, 1.0]) - np.array([0.0, 1.0]), n))
    d = ev("sdCappedCone", (1.0, 1.0, 0.0), 1.0, 1.0, 0.0)
    assert d[0] == pytest.approx(expected, abs=2e-6)


def test_float32_and_shapes():
    p = np.zeros((7, 3))  # float64 input is cast
    for name, args in SAMPLE_ARGS.items():
        d = ev(name, p, *args)
        assert np.all(np.isfinite(d)), name
    # any leading shape works
    grid = np.zeros((2, 5, 3), dtype=F32)
    assert prim.sdBox(grid, (1, 1, 1)).shape == (2, 5)


def test_helpers_have_glsl_semantics():
    v = np.array([[3.0, 4.0, 0.0], [1.0, 2.0, 2.0]], dtype=F32)
    np.testing.assert_allclose(prim.length(v), [5.0, 3.0])
    np.testing.assert_allclose(prim.dot(v, [1.0, 1.0, 1.0]), [7.0, 5.0])
    np.testing.assert_allclose(prim.clamp([-2.0, 0.5, 3.0], 0.0, 1.0), [0.0, 0.5, 1.0])
    np.testing.assert_allclose(prim.mix(2.0, 4.0, [0.0, 0.25, 1.0]), [2.0, 2.5, 4.0])
    for f in (prim.length(v), prim.dot(v, v), prim.clamp(v, 0.0, 1.0), prim.mix(v, v, 0.5)):
        assert f.dtype == np.float32


# --------------------------------------------------------------------------------------------
# Parameters: fixed samples and hypothesis strategies of valid parameters
# --------------------------------------------------------------------------------------------

# One valid parameter set per primitive (also the second set of the bound test below).
SAMPLE_ARGS = {
    "sdSphere": (1.0,),
    "sdBox": ((1.0, 0.7, 0.4),),
    "sdRoundBox": ((1.0, 0.7, 0.5), 0.3),
    "sdPlane": (unit((1, 2, 2)), 0.5),
    "sdTorus": ((1.0, 0.3),),
    "sdCapsule": ((-0.5, 0.2, 0.1), (0.6, 0.9, -0.4), 0.4),
    "sdCappedCylinder": (0.8, 0.6),
    "sdCappedCone": (0.9, 0.8, 0.2),
    "sdEllipsoid": ((1.4, 0.6, 0.9),),
    "sdOctahedron": (1.2,),
    "sdHexPrism": ((0.8, 0.6),),
    "sdTriPrism": ((1.2, 0.5),),
    "sdLink": (0.5, 0.6, 0.2),
    "sdCappedTorus": ((math.sin(2.0), math.cos(2.0)), 1.0, 0.25),
    "sdBoxFrame": ((1.0, 0.8, 0.6), 0.12),
    "sdPyramid": (1.3,),
}

OTHER_ARGS = {
    "sdSphere": (0.3,),
    "sdBox": ((0.2, 1.5, 0.9),),
    "sdRoundBox": ((0.4, 0.4, 1.2), 0.4),  # r = min(b): a capsule-like shape
    "sdPlane": (unit((-1, 0.1, 0.3)), -0.3),
    "sdTorus": ((0.6, 0.5),),
    "sdCapsule": ((0.3, 0.3, 0.3), (0.3, 0.3, 0.3), 0.6),
    "sdCappedCylinder": (0.2, 1.4),
    "sdCappedCone": (0.5, 0.0, 1.3),
    "sdEllipsoid": ((0.2, 1.5, 0.5),),
    "sdOctahedron": (0.4,),
    "sdHexPrism": ((1.3, 0.2),),
    "sdTriPrism": ((0.5, 1.4),),
    "sdLink": (0.0, 0.8, 0.3),
    "sdCappedTorus": ((math.sin(0.3), math.cos(0.3)), 1.2, 0.4),
    "sdBoxFrame": ((0.5, 1.2, 0.9), 0.3),
    "sdPyramid": (0.3,),
}


def pos(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


vec3_pos = st.tuples(pos(0.1, 2.0), pos(0.1, 2.0), pos(0.1, 2.0))
vec3_any = st.tuples(pos(-1.5, 1.5), pos(-1.5, 1.5), pos(-1.5, 1.5))
unit3 = (
    st.tuples(pos(-1.0, 1.0), pos(-1.0, 1.0), pos(-1.0, 1.0))
    .filter(lambda v: math.hypot(*v) > 0.1)
    .map(lambda v: tuple(unit(v)))
)


@st.composite
def _round_box(draw):
    b = draw(vec3_pos)
    return (b, draw(pos(0.0, 1.0)) * min(b))


@st.composite
def _torus(draw):
    major = draw(pos(0.2, 2.0))
    return ((major, draw(pos(0.05, 1.0)) * major),)


@st.composite
def _link(draw):
    r1 = draw(pos(0.1, 1.5))
    return (draw(pos(0.0, 1.5)), r1, draw(pos(0.05, 1.0)) * r1)


@st.composite
def _capped_torus(draw):
    a = draw(pos(0.05, math.pi))
    ra = draw(pos(0.2, 2.0))
    return ((math.sin(a), math.cos(a)), ra, draw(pos(0.05, 1.0)) * ra)


@st.composite
def _box_frame(draw):
    b = draw(vec3_pos)
    return (b, draw(pos(0.05, 1.0)) * min(b))


STRATEGIES = {
    "sdSphere": st.tuples(pos(0.1, 2.0)),
    "sdBox": st.tuples(vec3_pos),
    "sdRoundBox": _round_box(),
    "sdPlane": st.tuples(unit3, pos(-2.0, 2.0)),
    "sdTorus": _torus(),
    "sdCapsule": st.tuples(vec3_any, vec3_any, pos(0.05, 1.0)),
    "sdCappedCylinder": st.tuples(pos(0.1, 2.0), pos(0.1, 2.0)),
    "sdCappedCone": st.tuples(pos(0.1, 2.0), pos(0.0, 2.0), pos(0.0, 2.0)),
    "sdEllipsoid": st.tuples(vec3_pos),
    "sdOctahedron": st.tuples(pos(0.1, 2.0)),
    "sdHexPrism": st.tuples(st.tuples(pos(0.1, 2.0), pos(0.1, 2.0))),
    "sdTriPrism": st.tuples(st.tuples(pos(0.1, 2.0), pos(0.1, 2.0))),
    "sdLink": _link(),
    "sdCappedTorus": _capped_torus(),
    "sdBoxFrame": _box_frame(),
    "sdPyramid": st.tuples(pos(0.1, 3.0)),
}


def test_tables_cover_every_primitive():
    for table in (SAMPLE_ARGS, OTHER_ARGS, STRATEGIES):
        assert set(table) == set(PRIMITIVES)


# --------------------------------------------------------------------------------------------
# Lipschitz property (hypothesis)
# --------------------------------------------------------------------------------------------

N_PAIRS = 64
HALF = 3.0  # points lie in the box [-3, 3]^3 (side 6 around the origin)


def _pairs(seed):
    """N_PAIRS point pairs in the box: far apart, close, and very close (float32)."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(-HALF, HALF, (N_PAIRS, 3))
    step = 10.0 ** rng.uniform(-4.0, 0.8, (N_PAIRS, 1))
    q = np.clip(p + unit(rng.normal(size=(N_PAIRS, 3))) * step, -HALF, HALF)
    return p.astype(F32), q.astype(F32)


@pytest.mark.parametrize("name", list(PRIMITIVES))
def test_lipschitz(name):
    @settings(max_examples=200, deadline=None)
    @given(args=STRATEGIES[name], seed=st.integers(0, 2**32 - 1))
    def check(args, seed):
        p, q = _pairs(seed)
        dp = ev(name, p, *args).astype(np.float64)
        dq = ev(name, q, *args).astype(np.float64)
        assert np.all(np.isfinite(dp)) and np.all(np.isfinite(dq))
        dist = np.linalg.norm(p.astype(np.float64) - q.astype(np.float64), axis=-1)
        excess = np.abs(dp - dq) - (dist * (1.0 + 1e-4) + 1e-5)
        worst = int(np.argmax(excess))
        assert excess[worst] <= 0.0, (
            f"{name}{args}: |d(p)-d(q)| = {abs(dp[worst] - dq[worst])} > |p-q| = {dist[worst]}"
            f" at p={p[worst]}, q={q[worst]}"
        )

    check()


# --------------------------------------------------------------------------------------------
# Points on the surface
# --------------------------------------------------------------------------------------------

N_SURF = 2000


def _rand_unit(rng, n):
    return unit(rng.normal(size=(n, 3)))


def _surface_box(rng, b, n=N_SURF):
    b = np.asarray(b, dtype=np.float64)
    x = rng.uniform(-1.0, 1.0, (n, 3)) * b
    axis = rng.integers(0, 3, n)
    x[np.arange(n), axis] = rng.choice([-1.0, 1.0], n) * b[axis]
    return x


def _surface_convex_offset(rng, closest, r, n=N_SURF):
    """Surface of {x : dist(x, K) <= r} for a convex K given by its closest-point map."""
    y = rng.uniform(-4.0, 4.0, (n, 3))
    c = closest(y)
    keep = np.linalg.norm(y - c, axis=-1) > 1e-3  # y in K has no direction
    return c[keep] + r * unit(y[keep] - c[keep])


def _surface_polygon_prism(rng, verts2d, half_len, n=N_SURF):
    """Surface of a prism along z over a convex polygon (vertices counter-clockwise)."""
    verts2d = np.asarray(verts2d, dtype=np.float64)
    m = len(verts2d)
    k = rng.integers(0, m, n)
    t = rng.uniform(0.0, 1.0, (n, 1))
    side = verts2d[k] * (1.0 - t) + verts2d[(k + 1) % m] * t
    # cap points: random convex combinations of the vertices
    w = rng.dirichlet(np.ones(m), n)
    cap = w @ verts2d
    is_cap = rng.uniform(size=n) < 0.3
    xy = np.where(is_cap[:, None], cap, side)
    z = np.where(is_cap, rng.choice([-1.0, 1.0], n) * half_len, rng.uniform(-1, 1, n) * half_len)
    return np.column_stack([xy, z])


def _disk(rng, n, radius):
    rho = radius * np.sqrt(rng.uniform(0.0, 1.0, n))
    phi = rng.uniform(0.0, 2.0 * math.pi, n)
    return rho * np.cos(phi), rho * np.sin(phi)


def surf_sphere(rng, r):
    return r * _rand_unit(rng, N_SURF)


def surf_box(rng, b):
    return _surface_box(rng, b)


def surf_round_box(rng, b, r):
    inner = np.asarray(b, dtype=np.float64) - r
    return _surface_convex_offset(rng, lambda y: np.clip(y, -inner, inner), r)


def surf_plane(rng, n, offset):
    n = np.asarray(n, dtype=np.float64)
    y = rng.uniform(-2.0, 2.0, (N_SURF, 3))
    return y - (y @ n - offset)[:, None] * n


def surf_torus(rng, t):
    theta = rng.uniform(0.0, 2.0 * math.pi, N_SURF)
    phi = rng.uniform(0.0, 2.0 * math.pi, N_SURF)
    rho = t[0] + t[1] * np.cos(phi)
    return np.column_stack([rho * np.cos(theta), t[1] * np.sin(phi), rho * np.sin(theta)])


def surf_capsule(rng, a, b, r):
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    ba = b - a

    def closest(y):
        h = np.clip((y - a) @ ba / max(ba @ ba, 1e-12), 0.0, 1.0)
        return a + h[:, None] * ba

    return _surface_convex_offset(rng, closest, r)


def _surface_of_revolution(rng, h, r1, r2):
    """Frustum surface about y (r1 at y = -h, r2 at y = +h); r1 == r2 is a cylinder."""
    n = N_SURF
    y = rng.uniform(-h, h, n)
    rho = r1 + (r2 - r1) * (y + h) / (2.0 * h)
    is_cap = rng.uniform(size=n) < 0.3
    top = rng.uniform(size=n) < 0.5
    cx, cz = _disk(rng, n, 1.0)
    cap_r = np.where(top, r2, r1)
    theta = rng.uniform(0.0, 2.0 * math.pi, n)
    x = np.where(is_cap, cx * cap_r, rho * np.cos(theta))
    z = np.where(is_cap, cz * cap_r, rho * np.sin(theta))
    y = np.where(is_cap, np.where(top, h, -h), y)
    return np.column_stack([x, y, z])


def surf_capped_cylinder(rng, h, r):
    return _surface_of_revolution(rng, h, r, r)


def surf_capped_cone(rng, h, r1, r2):
    return _surface_of_revolution(rng, h, r1, r2)


def surf_ellipsoid(rng, r):
    return _rand_unit(rng, N_SURF) * np.asarray(r, dtype=np.float64)


def surf_octahedron(rng, s):
    w = rng.dirichlet(np.ones(3), N_SURF)
    return w * s * rng.choice([-1.0, 1.0], (N_SURF, 3))


def surf_hex_prism(rng, h):
    # flat sides facing +-y at distance h.x: vertices at angles 0, 60, ... deg, radius 2 h.x/sqrt3
    rv = 2.0 * h[0] / S3
    ang = np.arange(6) * math.pi / 3.0
    return _surface_polygon_prism(rng, np.column_stack([np.cos(ang), np.sin(ang)]) * rv, h[1])


def surf_tri_prism(rng, h):
    # inradius h.x/2, apex on +y at (0, h.x), base on y = -h.x/2
    verts = [(-h[0] * S3 / 2.0, -h[0] / 2.0), (h[0] * S3 / 2.0, -h[0] / 2.0), (0.0, h[0])]
    return _surface_polygon_prism(rng, verts, h[1])


def surf_link(rng, le, r1, r2):
    # centre line: x = +-r1 for |y| <= le, half circles of radius r1 about (0, +-le); in xy plane
    n = N_SURF
    straight = rng.uniform(size=n) < 0.5
    sx = rng.choice([-1.0, 1.0], n)
    sy = rng.choice([-1.0, 1.0], n)
    psi = rng.uniform(0.0, math.pi, n)  # angle on the half circle, from +x through +-y
    rad = np.where(
        straight[:, None],
        np.column_stack([sx, np.zeros(n)]),
        np.column_stack([np.cos(psi), sy * np.sin(psi)]),
    )
    centre = np.where(
        straight[:, None],
        np.column_stack([sx * r1, rng.uniform(-le, le, n)]),
        np.column_stack([r1 * np.cos(psi), sy * (le + r1 * np.sin(psi))]),
    )
    phi = rng.uniform(0.0, 2.0 * math.pi, n)
    xy = centre + r2 * np.cos(phi)[:, None] * rad
    return np.column_stack([xy, r2 * np.sin(phi)])


def surf_capped_torus(rng, sc, ra, rb):
    a = math.atan2(sc[0], sc[1])
    n = N_SURF
    psi = rng.uniform(-a, a, n)  # angle from +y
    rad = np.column_stack([np.sin(psi), np.cos(psi), np.zeros(n)])
    phi = rng.uniform(0.0, 2.0 * math.pi, n)
    tube = ra * rad + rb * (np.cos(phi)[:, None] * rad + np.sin(phi)[:, None] * [0.0, 0.0, 1.0])
    # end caps: half spheres about the arc's end points, facing away from the arc
    end = rng.choice([-1.0, 1.0], n)
    e_c = ra * np.column_stack([end * sc[0], np.full(n, sc[1]), np.zeros(n)])
    tangent = np.column_stack([end * sc[1], -np.full(n, sc[0]), np.zeros(n)])  # away from arc
    u = _rand_unit(rng, n)
    u = np.where((np.sum(u * tangent, axis=-1) < 0.0)[:, None], -u, u)
    cap = e_c + rb * u
    return np.where((rng.uniform(size=n) < 0.3)[:, None], cap, tube)


def surf_pyramid(rng, h):
    n = N_SURF
    # one side triangle (x-face), then rotated by multiples of 90 deg about y; plus the base
    w = rng.dirichlet(np.ones(3), n)
    tri = np.array([[0.5, 0.0, -0.5], [0.5, 0.0, 0.5], [0.0, h, 0.0]])
    x = w @ tri
    k = rng.integers(0, 4, n)
    c = np.cos(k * math.pi / 2.0)
    s = np.sin(k * math.pi / 2.0)
    side = np.column_stack([c * x[:, 0] - s * x[:, 2], x[:, 1], s * x[:, 0] + c * x[:, 2]])
    base = np.column_stack([rng.uniform(-0.5, 0.5, n), np.zeros(n), rng.uniform(-0.5, 0.5, n)])
    return np.where((rng.uniform(size=n) < 0.3)[:, None], base, side)


SURFACES = {
    "sdSphere": surf_sphere,
    "sdBox": surf_box,
    "sdRoundBox": surf_round_box,
    "sdPlane": surf_plane,
    "sdTorus": surf_torus,
    "sdCapsule": surf_capsule,
    "sdCappedCylinder": surf_capped_cylinder,
    "sdCappedCone": surf_capped_cone,
    "sdEllipsoid": surf_ellipsoid,
    "sdOctahedron": surf_octahedron,
    "sdHexPrism": surf_hex_prism,
    "sdTriPrism": surf_tri_prism,
    "sdLink": surf_link,
    "sdCappedTorus": surf_capped_torus,
    "sdPyramid": surf_pyramid,
}


@pytest.mark.parametrize("which", ["sample", "other"])
@pytest.mark.parametrize("name", list(SURFACES))
def test_surface_points(name, which):
    args = (SAMPLE_ARGS if which == "sample" else OTHER_ARGS)[name]
    rng = np.random.default_rng(zlib.crc32(f"{name}/{which}".encode()))
    x = SURFACES[name](rng, *args)
    d = ev(name, x, *args)
    worst = int(np.argmax(np.abs(d)))
    # 1e-5 plus the float32 rounding of the point coordinates
    tol = 1e-5 + 2.0 * np.finfo(F32).eps * np.abs(x).max()
    assert abs(d[worst]) < tol, f"{name}{args}: d = {d[worst]} at surface point {x[worst]}"


# --------------------------------------------------------------------------------------------
# Bound: no point of the other sign is nearer than |d|
# --------------------------------------------------------------------------------------------


def _nearest(points, cloud, chunk=64):
    out = np.empty(len(points))
    for i in range(0, len(points), chunk):
        diff = points[i : i + chunk, None, :] - cloud[None, :, :]
        out[i : i + chunk] = np.sqrt(np.min(np.sum(diff * diff, axis=-1), axis=1))
    return out


@pytest.mark.parametrize("which", ["sample", "other"])
@pytest.mark.parametrize("name", list(PRIMITIVES))
def test_bound_against_dense_cloud(name, which):
    """|d(p)| <= distance from p to the nearest sampled point of the other sign (+1e-3).

    A point q with d(q) <= 0 is in the solid, so the true distance from an outside p is at
    most |p - q|; a lower bound d(p) can never exceed it. Same for inside points.
    """
    args = (SAMPLE_ARGS if which == "sample" else OTHER_ARGS)[name]
    rng = np.random.default_rng(zlib.crc32(f"{name}/{which}/bound".encode()))
    # three scales, so that small objects are sampled densely too
    cloud = (rng.uniform(-2.2, 2.2, (3, 10000, 3)) * [[[1.0]], [[0.5]], [[0.25]]]).reshape(-1, 3)
    cloud = cloud.astype(F32)
    dc = ev(name, cloud, *args)
    queries = np.concatenate(
        [rng.uniform(-HALF, HALF, (150, 3)), rng.uniform(-1.5, 1.5, (250, 3))]
    ).astype(F32)
    dq = ev(name, queries, *args)
    inside, outside = cloud[dc <= 0.0], cloud[dc > 0.0]
    assert len(inside) > 50 and len(outside) > 50, "cloud does not straddle the surface"
    out_q, in_q = dq > 0.0, dq < 0.0
    for mask, other, label in ((out_q, inside, "outside"), (in_q, outside, "inside")):
        if not mask.any():
            continue
        nearest = _nearest(queries[mask].astype(np.float64), other.astype(np.float64))
        excess = np.abs(dq[mask]) - nearest
        worst = int(np.argmax(excess))
        assert excess[worst] <= 1e-3, (
            f"{name}{args}: {label} point {queries[mask][worst]} has |d| = "
            f"{abs(dq[mask][worst])} but a point of the other sign at {nearest[worst]}"
        )


# --------------------------------------------------------------------------------------------
# GLSL: twins, and compiling as GLSL 4.30 and GLSL ES 3.00
# --------------------------------------------------------------------------------------------

# GLSL argument lists for calling every primitive; `p` is a vec3 in scope.
GLSL_CALLS = {
    "sdSphere": "p, 1.0",
    "sdBox": "p, vec3(1.0, 0.5, 0.25)",
    "sdRoundBox": "p, vec3(1.0, 0.5, 0.25), 0.1",
    "sdPlane": "p, vec3(0.0, 1.0, 0.0), 0.5",
    "sdTorus": "p, vec2(1.0, 0.25)",
    "sdCapsule": "p, vec3(0.0, -1.0, 0.0), vec3(0.0, 1.0, 0.0), 0.5",
    "sdCappedCylinder": "p, 1.0, 0.5",
    "sdCappedCone": "p, 1.0, 0.5, 0.25",
    "sdEllipsoid": "p, vec3(1.0, 0.5, 0.25)",
    "sdOctahedron": "p, 1.0",
    "sdHexPrism": "p, vec2(1.0, 0.5)",
    "sdTriPrism": "p, vec2(1.0, 0.5)",
    "sdLink": "p, 0.5, 0.5, 0.2",
    "sdCappedTorus": "p, vec2(0.5, 0.8660254), 1.0, 0.25",
    "sdBoxFrame": "p, vec3(1.0, 0.5, 0.25), 0.05",
    "sdPyramid": "p, 1.0",
}


def _glsl(name):
    return (GLSL_DIR / name).read_text(encoding="utf-8")


def test_every_glsl_primitive_has_a_twin():
    names = re.findall(r"^\s*float\s+(sd\w+)\s*\(", _glsl("primitives.glsl"), re.MULTILINE)
    assert len(names) == len(set(names)), "a primitive is defined twice"
    assert list(names) == list(PRIMITIVES), "PRIMITIVES must list the GLSL functions in order"
    assert set(GLSL_CALLS) == set(names)
    assert "#version" not in _glsl("primitives.glsl")


def _calls(indent="    "):
    return "\n".join(f"{indent}acc += {n}({GLSL_CALLS[n]});" for n in PRIMITIVES)


def _shader_430():
    return "\n".join(
        [
            "#version 430",
            "layout(local_size_x = 1) in;",
            _glsl("conventions.glsl"),
            _glsl("primitives.glsl"),
            "layout(std430, binding = 0) buffer Result { float result[]; };",
            "void main()",
            "{",
            "    vec3 p = vec3(float(gl_GlobalInvocationID.x), 0.5, -0.25);",
            "    float acc = 0.0;",
            _calls(),
            "    result[gl_GlobalInvocationID.x] = acc;",
            "}",
            "",
        ]
    )


def _shader_300es():
    return "\n".join(
        [
            "#version 300 es",
            _glsl("conventions.glsl"),
            _glsl("primitives.glsl"),
            "out vec4 fragColor;",
            "void main()",
            "{",
            "    vec3 p = vec3(gl_FragCoord.xy * 0.01, -0.25);",
            "    float acc = 0.0;",
            _calls(),
            "    fragColor = vec4(acc, 0.0, 0.0, 1.0);",
            "}",
            "",
        ]
    )


@pytest.mark.parametrize(
    "filename,source", [("prims.comp", _shader_430), ("prims.frag", _shader_300es)]
)
def test_glsl_compiles(tmp_path, filename, source):
    path = tmp_path / filename
    path.write_text(source(), encoding="utf-8")
    glslang_check(path)
