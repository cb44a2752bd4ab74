"""One record per primitive: everything the tests know about it, declared once.

A record names the scene-API factory (sr.<name>, the key of sdfray.scene.sdf.OPS) and the GLSL
function it calls (also the name of its NumPy twin in sdfray.library.primitives); it gives
scene-API shapes for the trees of _trees.py, and for the twin: two valid argument sets, a
hypothesis strategy of valid arguments, closed-form distances, and points on the surface.
test_primitives_reference.py checks that every registered primitive has a record.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from _util import unit
from hypothesis import strategies as st

import sdfray as sr

P = sr.Param
S3 = math.sqrt(3.0)
A = 0.6  # half opening angle of the capped torus cases
SC = (math.sin(A), math.cos(A))
N_SURF = 2000  # points per surface sample


@dataclass(frozen=True)
class Primitive:
    name: str  # the factory sr.<name>, and its OPS key
    glsl: str  # the GLSL function it calls, and the NumPy twin of the same name
    shapes: tuple  # scene-API instances, Params included (the round-trip and codegen trees)
    sample: tuple  # valid twin arguments after p
    other: tuple  # a second valid set, unlike the first (surface and bound tests)
    strategy: st.SearchStrategy  # valid twin arguments, for the Lipschitz test
    glsl_args: str  # GLSL arguments after p (a vec3 in scope), to call it in a shader
    values: tuple  # closed forms: (twin arguments, point, exact distance)
    surface: Callable | None = None  # surface(rng, *args) -> points on the surface


def at(args, *cases):
    """Closed-form cases (point, distance) of one argument set, as records hold them."""
    return tuple((args, point, d) for point, d in cases)


# --------------------------------------------------------------------------------------------
# Hypothesis strategies of valid parameters
# --------------------------------------------------------------------------------------------


def pos(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


vec3_pos = st.tuples(pos(0.1, 2.0), pos(0.1, 2.0), pos(0.1, 2.0))
vec3_any = st.tuples(pos(-1.5, 1.5), pos(-1.5, 1.5), pos(-1.5, 1.5))
prism_size = st.tuples(st.tuples(pos(0.1, 2.0), pos(0.1, 2.0)))  # ((radius, half length),)
unit3 = (
    st.tuples(pos(-1.0, 1.0), pos(-1.0, 1.0), pos(-1.0, 1.0))
    .filter(lambda v: math.hypot(*v) > 0.1)
    .map(lambda v: tuple(unit(v)))
)


@st.composite
def _box_and_fraction(draw, lo):
    """A box and a length up to its smallest half size: rounded box radius, frame thickness."""
    b = draw(vec3_pos)
    return (b, draw(pos(lo, 1.0)) * min(b))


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


# --------------------------------------------------------------------------------------------
# Points on the surface, built analytically
# --------------------------------------------------------------------------------------------


def _rand_unit(rng, n):
    return unit(rng.normal(size=(n, 3)))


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


def surf_sphere(rng, r):
    return r * _rand_unit(rng, N_SURF)


def surf_box(rng, b, n=N_SURF):
    b = np.asarray(b, dtype=np.float64)
    x = rng.uniform(-1.0, 1.0, (n, 3)) * b
    axis = rng.integers(0, 3, n)
    x[np.arange(n), axis] = rng.choice([-1.0, 1.0], n) * b[axis]
    return x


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


def surf_vertical_capsule(rng, h, r):
    c = max(h - r, 0.0)
    return _surface_convex_offset(rng, lambda y: np.column_stack(
        [np.zeros(len(y)), np.clip(y[:, 1], -c, c), np.zeros(len(y))]), r)


def surf_rounded_cylinder(rng, r, h, rb):
    ri, hi = r - rb, h - rb

    def closest(y):
        rho = np.hypot(y[:, 0], y[:, 2])
        scale = np.minimum(rho, ri) / np.maximum(rho, 1e-12)
        return np.column_stack([y[:, 0] * scale, np.clip(y[:, 1], -hi, hi), y[:, 2] * scale])

    return _surface_convex_offset(rng, closest, rb)


def _frame_to(axis):
    """A rotation matrix taking +y onto the unit vector `axis`."""
    axis = unit(axis)
    v = np.cross([0.0, 1.0, 0.0], axis)
    c = float(axis[1])
    if np.linalg.norm(v) < 1e-9 or 1.0 + c < 1e-6:  # (anti)parallel: 1 + c would divide by ~0
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1.0 + c)


def surf_capped_cone_ab(rng, a, b, ra, rb):
    a, b = np.asarray(a, float), np.asarray(b, float)
    length_ = np.linalg.norm(b - a)
    local = _surface_of_revolution(rng, length_ / 2.0, ra, rb)
    return local @ _frame_to(b - a).T + (a + b) / 2.0


def surf_cut_sphere(rng, r, h):
    n = N_SURF
    ball = r * _rand_unit(rng, n)
    ball = ball[ball[:, 1] > h]
    w = math.sqrt(r * r - h * h)
    x, z = _disk(rng, n // 3, w)
    return np.concatenate([ball, np.column_stack([x, np.full(len(x), h), z])])


def surf_plate(rng, verts, t):
    """Points on the two faces of a flat convex plate (vertices in order), t off its plane."""
    verts = np.asarray(verts, float)
    n = unit(np.cross(verts[1] - verts[0], verts[2] - verts[0]))
    fan = [(verts[0], verts[i], verts[i + 1]) for i in range(1, len(verts) - 1)]
    k = rng.integers(0, len(fan), N_SURF)
    w = rng.dirichlet(np.ones(3), N_SURF)
    tri = np.array(fan)[k]  # (N, 3 vertices, 3)
    points = np.einsum("nv,nvc->nc", w, tri)
    return points + t * rng.choice([-1.0, 1.0], (N_SURF, 1)) * n


def surf_triangle(rng, a, b, c, t):
    return surf_plate(rng, [a, b, c], t)


def surf_quad(rng, a, b, c, d, t):
    return surf_plate(rng, [a, b, c, d], t)


def surf_tetrahedron(rng, r):
    v = 3.0 * r * unit(np.array([[-1, -1, -1], [-1, 1, 1], [1, -1, 1], [1, 1, -1]], float))
    faces = np.array([[v[j] for j in range(4) if j != i] for i in range(4)])
    k = rng.integers(0, 4, N_SURF)
    w = rng.dirichlet(np.ones(3), N_SURF)
    return np.einsum("nv,nvc->nc", w, faces[k])


@st.composite
def _vertical_capsule(draw):
    r = draw(pos(0.05, 1.0))
    return (r + draw(pos(0.0, 1.5)), r)


@st.composite
def _rounded_cylinder(draw):
    r, h = draw(pos(0.1, 2.0)), draw(pos(0.1, 2.0))
    return (r, h, draw(pos(0.0, 1.0)) * min(r, h))


@st.composite
def _capped_cone_ab(draw):
    a = draw(vec3_any)
    b = draw(vec3_any.filter(lambda v: math.dist(v, a) > 0.1))
    return (a, b, draw(pos(0.0, 1.0)), draw(pos(0.0, 1.0)))


@st.composite
def _round_cone(draw):
    h = draw(pos(0.2, 2.0))
    r1 = draw(pos(0.0, 1.0))
    r2 = draw(pos(max(0.0, r1 - 0.95 * h), r1 + 0.95 * h))
    return (r1, r2, h)


@st.composite
def _solid_angle(draw):
    a = draw(pos(0.05, math.pi))
    return ((math.sin(a), math.cos(a)), draw(pos(0.1, 2.0)))


@st.composite
def _rhombus(draw):
    la, lb = draw(pos(0.2, 2.0)), draw(pos(0.2, 2.0))
    return (la, lb, draw(pos(0.05, 1.0)), draw(pos(0.0, 0.9)) * min(la, lb))


@st.composite
def _cut_sphere(draw):
    r = draw(pos(0.2, 2.0))
    return (r, draw(pos(-0.95, 0.95)) * r)


@st.composite
def _cut_hollow_sphere(draw):
    r = draw(pos(0.2, 2.0))
    return (r, draw(pos(-0.95, 0.95)) * r, draw(pos(0.01, 0.3)) * r)


@st.composite
def _death_star(draw):
    ra, rb = draw(pos(0.3, 1.5)), draw(pos(0.2, 1.5))
    lo, hi = abs(ra - rb) + 0.05, ra + rb - 0.05
    return (ra, rb, draw(pos(lo, max(lo, hi))))


@st.composite
def _horseshoe(draw):
    a = draw(pos(0.2, 2.6))
    r = draw(pos(0.3, 1.5))
    # the legs must not reach the y axis: r sin(a) + le cos(a) >= 0
    most = 1.5 if math.cos(a) >= 0 else min(1.5, 0.8 * r * math.sin(a) / -math.cos(a))
    return ((math.sin(a), math.cos(a)), r, draw(pos(0.0, 1.0)) * most,
            (draw(pos(0.05, 0.9)) * r, draw(pos(0.05, 0.5))))


def _area(a, b, c):
    return 0.5 * float(np.linalg.norm(np.cross(np.subtract(b, a), np.subtract(c, a))))


@st.composite
def _triangle(draw):
    a, b = draw(vec3_any), draw(vec3_any)
    c = draw(vec3_any.filter(lambda c: _area(a, b, c) > 0.05))
    return (a, b, c, draw(pos(0.005, 0.2)))


@st.composite
def _quad(draw):
    """A convex quad: four points on a circle at increasing angles, turned and moved."""
    gaps = [draw(pos(0.3, 1.0)) for _ in range(4)]
    angles = np.cumsum(gaps) / sum(gaps) * 2.0 * math.pi
    r = draw(pos(0.3, 1.5))
    flat = np.column_stack([r * np.cos(angles), np.zeros(4), r * np.sin(angles)])
    frame = _frame_to(draw(unit3))
    pts = flat @ frame.T + np.array(draw(vec3_any)) * 0.5
    return (*(tuple(map(float, v)) for v in pts), draw(pos(0.005, 0.2)))


# --------------------------------------------------------------------------------------------
# The records, in the order of primitives.glsl
# --------------------------------------------------------------------------------------------

RECORDS = (
    Primitive(
        "sphere",
        "sdSphere",
        shapes=(sr.sphere(P("radius", 0.5, 0.1, 1.0)),),
        sample=(1.0,),
        other=(0.3,),
        strategy=st.tuples(pos(0.1, 2.0)),
        glsl_args="1.0",
        values=at((1.5,), ((0, 0, 0), -1.5), ((0, 3, 4), 3.5)),
        surface=surf_sphere,
    ),
    Primitive(
        "box",
        "sdBox",
        shapes=(sr.box((1, P("h", 2.0, 0.5, 3.0), 3)),),
        sample=((1.0, 0.7, 0.4),),
        other=((0.2, 1.5, 0.9),),
        strategy=st.tuples(vec3_pos),
        glsl_args="vec3(1.0, 0.5, 0.25)",
        values=at(((1, 2, 3),), ((2.5, 0, 0), 1.5), ((0, 0, 0), -1.0), ((2, 3, 3), math.sqrt(2.0))),
        surface=surf_box,
    ),
    Primitive(
        "rounded_box",
        "sdRoundBox",
        shapes=(sr.rounded_box((1, 1, 2), 0.2),),
        sample=((1.0, 0.7, 0.5), 0.3),
        other=((0.4, 0.4, 1.2), 0.4),  # r = min(b): a capsule-like shape
        strategy=_box_and_fraction(0.0),
        glsl_args="vec3(1.0, 0.5, 0.25), 0.1",
        values=at(
            ((1, 1, 1), 0.25),
            ((3, 0, 0), 2.0),
            ((0, 0, 0), -1.0),
            ((2, 2, 2), 1.25 * S3 - 0.25),
        ),
        surface=surf_round_box,
    ),
    Primitive(
        "plane",
        "sdPlane",
        shapes=(sr.plane(normal=(1, 2, 2), offset=-0.5), sr.plane(y=-1)),
        sample=(unit((1, 2, 2)), 0.5),
        other=(unit((-1, 0.1, 0.3)), -0.3),
        strategy=st.tuples(unit3, pos(-2.0, 2.0)),
        glsl_args="vec3(0.0, 1.0, 0.0), 0.5",
        values=at((unit((1, 2, 2)), 0.5), ((0, 0, 0), -0.5))
        + at(((0, 1, 0), 0.5), ((7, 2.5, -3), 2.0)),
        surface=surf_plane,
    ),
    Primitive(
        "torus",
        "sdTorus",
        shapes=(sr.torus(1.0, 0.2),),
        sample=((1.0, 0.3),),
        other=((0.6, 0.5),),
        strategy=_torus(),
        glsl_args="vec2(1.0, 0.25)",
        values=at(((2.0, 0.5),), ((2, 0, 0), -0.5), ((0, 0, 0), 1.5), ((0, 0, -2), -0.5)),
        surface=surf_torus,
    ),
    Primitive(
        "capsule",
        "sdCapsule",
        shapes=(sr.capsule((0, 0, 0), (1, 1, 0), 0.3),),
        sample=((-0.5, 0.2, 0.1), (0.6, 0.9, -0.4), 0.4),
        other=((0.3, 0.3, 0.3), (0.3, 0.3, 0.3), 0.6),
        strategy=st.tuples(vec3_any, vec3_any, pos(0.05, 1.0)),
        glsl_args="vec3(0.0, -1.0, 0.0), vec3(0.0, 1.0, 0.0), 0.5",
        values=at(((0, -1, 0), (0, 1, 0), 0.5), ((0, 3, 0), 1.5), ((2, 0.3, 0), 1.5))
        + at(((1, 1, 1), (1, 1, 1), 0.5), ((1, 1, 3), 1.5)),  # degenerate: a sphere
        surface=surf_capsule,
    ),
    Primitive(
        "cylinder",
        "sdCappedCylinder",
        shapes=(sr.cylinder(0.4, 1.5),),
        sample=(0.8, 0.6),
        other=(0.2, 1.4),
        strategy=st.tuples(pos(0.1, 2.0), pos(0.1, 2.0)),
        glsl_args="1.0, 0.5",
        values=at(
            (1.0, 0.5),
            ((0, 0, 0), -0.5),
            ((0, 3, 0), 2.0),
            ((2.5, 0.2, 0), 2.0),
            ((0, 4, 4.5), 5.0),  # off the rim: 3-4-5
        ),
        surface=surf_capped_cylinder,
    ),
    Primitive(
        "cone",
        "sdCappedCone",
        shapes=(sr.cone(1.2, 0.5, 0.1),),
        sample=(0.9, 0.8, 0.2),
        other=(0.5, 0.0, 1.3),
        strategy=st.tuples(pos(0.1, 2.0), pos(0.0, 2.0), pos(0.0, 2.0)),
        glsl_args="1.0, 0.5, 0.25",
        values=at(
            (1.0, 1.0, 0.5),
            ((0, 3, 0), 2.0),  # above the top cap
            ((0, -2, 0), 1.0),  # below the bottom cap
            ((4.5, 4, 0), 5.0),  # off the top rim: 3-4-5
        )
        + at((1.0, 0.5, 0.5), ((2, 0, 0), 1.5))  # r1 == r2: a cylinder
        # r1 = 1 at y = -1, r2 = 0 at y = +1: the side line 2x + y = 1 in the (radius, y) plane
        + at(
            (1.0, 1.0, 0.0),
            ((0, 0, 0), -1.0 / math.sqrt(5.0)),
            ((1, 1, 0), 2.0 / math.sqrt(5.0)),  # projects inside the side segment
        ),
        surface=surf_capped_cone,
    ),
    Primitive(
        "ellipsoid",
        "sdEllipsoid",
        shapes=(sr.ellipsoid((1, 0.5, 0.25)),),
        sample=((1.4, 0.6, 0.9),),
        other=((0.2, 1.5, 0.5),),
        strategy=st.tuples(vec3_pos),
        glsl_args="vec3(1.0, 0.5, 0.25)",
        values=at(((1, 2, 3),), ((0, 0, 0), -1.0), ((2, 0, 0), 1.0))
        + at(((2, 2, 2),), ((0, 0, 5), 3.0)),  # a sphere: exact
        surface=surf_ellipsoid,
    ),
    Primitive(
        "octahedron",
        "sdOctahedron",
        shapes=(sr.octahedron(0.8),),
        sample=(1.2,),
        other=(0.4,),
        strategy=st.tuples(pos(0.1, 2.0)),
        glsl_args="1.0",
        values=at(
            (1.0,),
            ((2, 0, 0), 1.0),  # vertex direction
            ((0, -3, 0), 2.0),
            ((1, 1, 1), 2.0 / S3),  # face direction
            ((0, 0, 0), -1.0 / S3),
            ((1, 1, 0), math.sqrt(0.5)),  # edge direction
        ),
        surface=surf_octahedron,
    ),
    Primitive(
        "hex_prism",
        "sdHexPrism",
        shapes=(sr.hex_prism(0.4, 1.0),),
        sample=((0.8, 0.6),),
        other=((1.3, 0.2),),
        strategy=prism_size,
        glsl_args="vec2(1.0, 0.5)",
        values=at(
            ((1.0, 2.0),),
            ((0, 3, 0), 2.0),  # flat side faces +y
            ((0, 0, 5), 3.0),
            ((0, 0, 0), -1.0),
            ((3.0 * math.cos(math.pi / 6), 1.5, 0), 2.0),  # 30 deg face
            ((4.0 / S3, 0, 0), 2.0 / S3),  # vertex direction
        ),
        surface=surf_hex_prism,
    ),
    Primitive(
        "tri_prism",
        "sdTriPrism",
        shapes=(sr.tri_prism(0.5, 0.8),),
        sample=((1.2, 0.5),),
        other=((0.5, 1.4),),
        strategy=prism_size,
        glsl_args="vec2(1.0, 0.5)",
        values=at(
            ((1.0, 2.0),),
            ((0, -1.5, 0), 1.0),  # below the base
            ((0, 0, 4), 2.0),
            ((0, 0, 0), -0.5),
        ),
        surface=surf_tri_prism,
    ),
    Primitive(
        "link",
        "sdLink",
        shapes=(sr.link(0.6, 0.4, 0.1),),
        sample=(0.5, 0.6, 0.2),
        other=(0.0, 0.8, 0.3),
        strategy=_link(),
        glsl_args="0.5, 0.5, 0.2",
        values=at(
            (1.0, 1.0, 0.25),
            ((1, 0, 0), -0.25),
            ((0, 2, 0), -0.25),
            ((0, 0, 0), 0.75),
            ((0, 4, 0), 1.75),
        ),
        surface=surf_link,
    ),
    Primitive(
        "capped_torus",
        "sdCappedTorus",
        shapes=(sr.capped_torus(200, 1.0, 0.15),),
        sample=((math.sin(2.0), math.cos(2.0)), 1.0, 0.25),
        other=((math.sin(0.3), math.cos(0.3)), 1.2, 0.4),
        strategy=_capped_torus(),
        glsl_args="vec2(0.5, 0.8660254), 1.0, 0.25",
        values=at(
            (SC, 1.0, 0.25),
            ((0, 1, 0), -0.25),  # on the arc's centre line
            ((0, -1, 0), 2.0 * math.cos(A / 2.0) - 0.25),
            ((0, 0, 0), 0.75),
        ),
        surface=surf_capped_torus,
    ),
    Primitive(
        "box_frame",
        "sdBoxFrame",
        shapes=(sr.box_frame((1, 1.5, 1), 0.08),),
        sample=((1.0, 0.8, 0.6), 0.12),
        other=((0.5, 1.2, 0.9), 0.3),
        strategy=_box_and_fraction(0.05),
        glsl_args="vec3(1.0, 0.5, 0.25), 0.05",
        values=at(
            ((1, 1, 1), 0.1),
            ((0, 0, 0), 0.8 * math.sqrt(2.0)),  # bars 2e wide
            ((1, 1, 0), 0.0),
            ((3, 1, 0), 2.0),
            ((0.95, 0.95, 0.5), -0.05),
        ),
    ),
    Primitive(
        "pyramid",
        "sdPyramid",
        shapes=(sr.pyramid(1.3),),
        sample=(1.3,),
        other=(0.3,),
        strategy=st.tuples(pos(0.1, 3.0)),
        glsl_args="1.0",
        values=at(
            (1.0,),
            ((0, 1, 0), 0.0),  # apex
            ((0, 3, 0), 2.0),
            ((0, -0.5, 0), 0.5),  # below the base
            ((0.2, -0.3, 0.1), 0.3),
            ((1.5, -1.0, 0), math.sqrt(2.0)),  # off a base edge
            ((0, 0.1, 0), -0.1),  # inside, nearest to the base
            ((0.5, 0, 0.5), 0.0),  # base corner
        ),
        surface=surf_pyramid,
    ),
    Primitive(
        "vertical_capsule",
        "sdVerticalCapsule",
        shapes=(sr.vertical_capsule(P("vh", 1.4, 1.0, 2.0), 0.3),),
        sample=(0.8, 0.3),
        other=(0.3, 0.3),  # height = 2 radius: a ball
        strategy=_vertical_capsule(),
        glsl_args="1.0, 0.25",
        values=at((1.0, 0.25), ((0, 2, 0), 1.0), ((1, 0, 0), 0.75), ((0, 0, 0), -0.25),
                  ((0, -1.75, 0), 0.75)),
        surface=surf_vertical_capsule,
    ),
    Primitive(
        "rounded_cylinder",
        "sdRoundedCylinder",
        shapes=(sr.rounded_cylinder(0.5, 1.2, P("rim", 0.1, 0.0, 0.25)),),
        sample=(0.8, 0.6, 0.2),
        other=(0.4, 1.0, 0.4),  # rounding = radius: round caps
        strategy=_rounded_cylinder(),
        glsl_args="1.0, 0.5, 0.1",
        values=at(
            (1.0, 0.5, 0.1),
            ((0, 2, 0), 1.5),
            ((3, 0, 0), 2.0),
            ((0, 0, 0), -0.5),
            ((1.5, 1.2, 0), 0.9),  # off the rim: 3-4-5 from the rounding's centre line
        ),
        surface=surf_rounded_cylinder,
    ),
    Primitive(
        "capped_cone",
        "sdCappedConeAB",
        shapes=(sr.capped_cone((0, 0, 0), (0.5, 1.0, 0.2), 0.4, 0.1),),
        sample=((-0.5, -0.3, 0.2), (0.6, 0.5, -0.1), 0.4, 0.1),
        other=((0.0, 0.0, 0.0), (0.0, 0.0, 1.2), 0.0, 0.5),
        strategy=_capped_cone_ab(),
        glsl_args="vec3(0.0, -1.0, 0.0), vec3(0.0, 1.0, 0.0), 0.5, 0.25",
        values=at(((0, -1, 0), (0, 1, 0), 1.0, 0.5), ((0, 3, 0), 2.0), ((0, -2, 0), 1.0),
                  ((3.5, 5, 0), 5.0))  # off the top rim: 3-4-5
        + at(((-1, 0, 0), (1, 0, 0), 0.5, 0.5), ((0, 2, 0), 1.5), ((3, 0, 0), 2.0),
             ((0, 0, 0), -0.5)),  # a cylinder along x
        surface=surf_capped_cone_ab,
    ),
    Primitive(
        "round_cone",
        "sdRoundCone",
        shapes=(sr.round_cone(0.5, 0.2, 1.0),),
        sample=(0.5, 0.2, 1.0),
        other=(0.2, 0.6, 0.8),
        strategy=_round_cone(),
        glsl_args="0.5, 0.25, 1.0",
        values=at((0.5, 0.5, 1.0), ((2, 0, 0), 1.5), ((0, 2, 0), 1.0), ((0, 0, 0), -0.5))
        + at((0.5, 0.2, 1.0), ((0, -1.5, 0), 0.5), ((0, 2, 0), 1.3)),
    ),
    Primitive(
        "solid_angle",
        "sdSolidAngle",
        shapes=(sr.solid_angle(70, 1.0),),
        sample=((math.sin(0.5), math.cos(0.5)), 1.0),
        other=((math.sin(2.0), math.cos(2.0)), 0.7),
        strategy=_solid_angle(),
        glsl_args="vec2(0.5, 0.8660254), 1.0",
        values=at(
            ((0.5, math.sqrt(0.75)), 1.0),  # half angle 30 degrees
            ((0, 2, 0), 1.0),
            ((0, 0.5, 0), -0.25),  # nearest the side: 0.5 sin 30
            ((0, -1, 0), 1.0),  # the apex
            ((1, 0, 0), math.sqrt(0.75)),
        ),
    ),
    Primitive(
        "rhombus",
        "sdRhombus",
        shapes=(sr.rhombus((1.2, 0.2, 0.8), 0.05),),
        sample=(0.6, 0.4, 0.15, 0.05),
        other=(1.0, 0.3, 0.5, 0.2),
        strategy=_rhombus(),
        glsl_args="0.5, 0.3, 0.1, 0.02",
        values=at(
            (1.0, 1.0, 0.5, 0.0),  # a square turned 45 degrees, half diagonal 1
            ((0, 2, 0), 1.5),
            ((0, 0, 0), -0.5),
            ((2, 0, 0), 1.0),
            ((1, 0, 1), math.sqrt(0.5)),
        )
        + at((1.0, 1.0, 0.5, 0.2), ((2, 0, 0), 1.0), ((0, 2, 0), 1.5)),
    ),
    Primitive(
        "cut_sphere",
        "sdCutSphere",
        shapes=(sr.cut_sphere(1.0, P("cut", 0.2, -0.5, 0.5)),),
        sample=(1.0, 0.3),
        other=(0.8, -0.5),
        strategy=_cut_sphere(),
        glsl_args="1.0, 0.25",
        values=at(
            (1.0, 0.0),  # a dome
            ((0, 2, 0), 1.0),
            ((0, -1, 0), 1.0),
            ((0, 0.1, 0), -0.1),
            ((2, -1, 0), math.sqrt(2.0)),  # nearest the rim
            ((0.5, 0.3, 0), -0.3),
        ),
        surface=surf_cut_sphere,
    ),
    Primitive(
        "cut_hollow_sphere",
        "sdCutHollowSphere",
        shapes=(sr.cut_hollow_sphere(1.0, 0.4, 0.06),),
        sample=(1.0, 0.5, 0.05),
        other=(0.7, -0.3, 0.1),
        strategy=_cut_hollow_sphere(),
        glsl_args="1.0, 0.5, 0.05",
        values=at(
            (1.0, 0.0, 0.1),  # the lower half of a sphere
            ((0, -2, 0), 0.9),
            ((0, 0, 0), 0.9),
            ((0, 1, 0), math.sqrt(2.0) - 0.1),  # nearest the rim
            ((1, 0, 0), -0.1),
        ),
    ),
    Primitive(
        "death_star",
        "sdDeathStar",
        shapes=(sr.death_star(1.0, 0.6, 1.1),),
        sample=(1.0, 0.6, 1.2),
        other=(0.8, 0.9, 0.6),
        strategy=_death_star(),
        glsl_args="1.0, 0.6, 1.2",
        values=at(
            (1.0, 0.5, 1.0),
            ((-2, 0, 0), 1.0),
            ((0, 0, 0), -0.5),
            ((1, 0, 0), 0.5),  # the bite's centre
            ((0, 2, 0), 1.0),
        ),
    ),
    Primitive(
        "horseshoe",
        "sdHorseshoe",
        shapes=(sr.horseshoe(240, 0.5, 0.3, (0.12, 0.1)),),
        sample=((math.sin(2.1), math.cos(2.1)), 0.6, 0.3, (0.1, 0.15)),
        other=((math.sin(1.0), math.cos(1.0)), 1.0, 0.0, (0.2, 0.1)),
        strategy=_horseshoe(),
        glsl_args="vec2(0.8660254, -0.5), 0.5, 0.2, vec2(0.1, 0.1)",
        values=at(
            ((1.0, 0.0), 1.0, 1.0, (0.1, 0.1)),  # a half circle with legs straight down
            ((0, 1, 0), -0.1),
            ((0, 2, 0), 0.9),
            ((1, -0.5, 0), -0.1),
            ((1, -3, 0), 2.0),
            ((0, 0, 0), 0.9),
        ),
    ),
    Primitive(
        "triangle",
        "sdTriangle",
        shapes=(sr.triangle((-0.6, -0.4, 0.1), (0.7, -0.3, -0.2), (0.0, 0.6, 0.2), 0.03),),
        sample=((-0.5, -0.3, 0.1), (0.7, -0.2, -0.3), (0.1, 0.6, 0.2), 0.02),
        other=((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.1),
        strategy=_triangle(),
        glsl_args="vec3(-1.0, 0.0, 0.0), vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), 0.01",
        values=at(
            ((0, 0, 0), (1, 0, 0), (0, 1, 0), 0.0),
            ((0.2, 0.2, 0.5), 0.5),
            ((2, 0, 0), 1.0),
            ((-1, -1, 0), math.sqrt(2.0)),
            ((1, 1, 0), math.sqrt(0.5)),
        )
        + at(((0, 0, 0), (1, 0, 0), (0, 1, 0), 0.1), ((0.2, 0.2, 0.5), 0.4)),
        surface=surf_triangle,
    ),
    Primitive(
        "quad",
        "sdQuad",
        shapes=(sr.quad((-0.5, -0.5, 0), (0.5, -0.4, 0), (0.4, 0.5, 0), (-0.6, 0.4, 0), 0.03),),
        sample=((-0.5, -0.4, 0.1), (0.6, -0.3, 0.1), (0.5, 0.5, 0.1), (-0.4, 0.4, 0.1), 0.03),
        other=((0.0, 0.0, 0.0), (1.0, 0.0, 1.0), (1.0, 1.0, 1.0), (0.0, 1.0, 0.0), 0.1),
        strategy=_quad(),
        glsl_args="vec3(-1.0, -1.0, 0.0), vec3(1.0, -1.0, 0.0), vec3(1.0, 1.0, 0.0), "
                  "vec3(-1.0, 1.0, 0.0), 0.01",
        values=at(
            ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), 0.1),  # the unit square
            ((0.5, 0.5, 1), 0.9),
            ((2, 0.5, 0), 0.9),
            ((2, 2, 0), math.sqrt(2.0) - 0.1),
        ),
        surface=surf_quad,
    ),
    Primitive(
        "tetrahedron",
        "sdTetrahedron",
        shapes=(sr.tetrahedron(P("tet", 1.0, 0.5, 1.5)),),
        sample=(0.5,),
        other=(1.2,),
        strategy=st.tuples(pos(0.1, 2.0)),
        glsl_args="0.5",
        values=at((0.5,), ((0, 0, 0), -0.5), ((1, 1, 1), S3 - 0.5)),  # toward a face's centre
        surface=surf_tetrahedron,
    ),
    Primitive(
        "dodecahedron",
        "sdDodecahedron",
        shapes=(sr.dodecahedron(0.9),),
        sample=(0.7,),
        other=(1.3,),
        strategy=st.tuples(pos(0.1, 2.0)),
        glsl_args="0.5",
        values=at((1.0,), ((0, 0, 0), -1.0),
                  (tuple(3.0 * unit((0.0, (1 + 5**0.5) / 2, 1.0))), 2.0)),  # a face's centre
    ),
    Primitive(
        "icosahedron",
        "sdIcosahedron",
        shapes=(sr.icosahedron(0.9),),
        sample=(0.7,),
        other=(1.3,),
        strategy=st.tuples(pos(0.1, 2.0)),
        glsl_args="0.5",
        values=at((1.0,), ((0, 0, 0), -1.0), ((S3, S3, S3), 2.0)),  # toward a face's centre
    ),
)


def every_shape() -> list[sr.SDF]:
    """The scene-API shapes of every record, in order."""
    return [shape for prim in RECORDS for shape in prim.shapes]


def solids_of_2d() -> list[sr.SDF]:
    """Solids made of 2D shapes: every 2D shape, boolean and transform, and every way to make
    a solid of them (extrude, twisted extrude, extrude_to, revolve), Params included."""
    star = [(0.5 * r * math.cos(a * math.pi / 5), 0.5 * r * math.sin(a * math.pi / 5))
            for a, r in zip(range(10), [1.0, 0.4] * 5)]
    return [
        (sr.circle(P("disc", 0.4, 0.1, 0.6)) | sr.rectangle((0.6, 0.2)).translate(x=0.3))
        .extrude(0.4),
        sr.polygon(star).round(0.02).extrude(0.3, twist=P("twist2d", 30.0, -90.0, 90.0)),
        sr.union(sr.hexagon(0.3), sr.regular_polygon(5, 0.25).rotate(20), k=0.05)
        .extrude_to(sr.rounded_rectangle((0.4, 0.3), 0.05), 0.6, "smoothstep"),
        sr.arc(0.3, 250, 0.08).shell(0.02).revolve(0.4),
        sr.intersection(sr.ellipse((0.8, 0.4)), sr.segment((-0.4, 0), (0.4, 0.1), 0.3), k=0.05)
        .difference(sr.circle(0.1), k=0.02).scale(1.2).extrude(0.2),
        ((sr.rectangle(0.5) & sr.circle(0.3)) - sr.circle(0.1)).revolve(0.6),
    ]
