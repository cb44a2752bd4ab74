"""Distance bounds of every operator and transform, evaluated on the GPU.

The fields are evaluated by the real GLSL: a small compute shader composed from the library
(`codegen.library_source`) and the scene code codegen generates (`compile_sdf(...).glsl`) runs
`sceneSDF` / `sceneMaterial` over a buffer of points. Each tree is compiled once: its numbers are
`Param`s, so hypothesis draws new values as uniforms, never as recompiles.

- Lipschitz: |d(p) - d(q)| <= |p - q| over random pairs of points (near and far), for every
  operator and transform with random valid parameters (hypothesis). With d = 0 on the surface
  this is what makes d a lower bound of the distance (sphere tracing never overshoots).
- exact values where the operator's result is known in closed form;
- smooth unions blend materials by the same factor as distances;
- the checker itself catches fields that are not bounds (a twist without its correction...).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sdfray as sr
from sdfray import codegen

F32 = np.float32

HARNESS_MAIN = """
// ==== points harness (tests) ====
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };
layout(std430, binding = 1) writeonly buffer Results { vec4 results[]; };
uniform int u_count;

void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec3 p = points[i].xyz;
    vec2 d = sceneSDF(p);
    Surface s = sceneMaterial(p);
    results[2 * i] = vec4(d.x, d.y, s.d, s.id);
    results[2 * i + 1] = vec4(s.color, s.shininess);
}
"""

_PROGRAMS: dict[str, object] = {}


def points_source(scene_glsl: str) -> str:
    parts = ["conventions", "settings", "uniforms", "primitives", "operators", "shapes2d", None]
    text = "#version 430\n"
    for name in parts:
        text += scene_glsl if name is None else codegen.library_source(name)
        text += "\n"
    return text + HARNESS_MAIN


class Field:
    """sceneSDF/sceneMaterial of one tree (or of raw scene GLSL) as a function of points."""

    def __init__(self, ctx, tree: sr.SDF | None = None, glsl: str | None = None):
        self.ctx = ctx
        if tree is not None:
            compiled = codegen.compile_sdf(tree)
            glsl = compiled.glsl
            self.materials = compiled.materials
            self.params = {prm.name: prm.value for prm in compiled.params}
        else:
            self.materials, self.params = (sr.DEFAULT_MATERIAL,), {}
        source = points_source(glsl)
        key = codegen.source_hash(source)
        if key not in _PROGRAMS:
            _PROGRAMS[key] = ctx.compute_shader(source)
        self.prog = _PROGRAMS[key]

    def evaluate(self, points, **params) -> np.ndarray:
        """(N, 8) float32 rows: distance, id, Surface.d, Surface.id, colour (3), shininess."""
        pts = np.zeros((len(points), 4), F32)
        pts[:, :3] = points
        values = {**self.params, **params}
        for name, v in values.items():
            if f"prm_{name}" in self.prog:
                self.prog[f"prm_{name}"].value = float(v)
        for name, attr in (
            ("u_matColor", "color"),
            ("u_matShininess", "shininess"),
            ("u_matSpecular", "specular"),
        ):
            if name in self.prog:  # the driver trims arrays to the entries in use
                n = self.prog[name].array_length
                vals = [getattr(m, attr) for m in self.materials][:n]
                self.prog[name].value = vals if n > 1 else vals[0]
        self.prog["u_count"].value = len(pts)
        src = self.ctx.buffer(pts.tobytes())
        dst = self.ctx.buffer(reserve=len(pts) * 32)
        try:
            src.bind_to_storage_buffer(0)
            dst.bind_to_storage_buffer(1)
            self.prog.run((len(pts) + 63) // 64)
            self.ctx.memory_barrier()
            return np.frombuffer(dst.read(), F32).reshape(len(pts), 8).copy()
        finally:
            src.release()
            dst.release()

    def distance(self, points, **params) -> np.ndarray:
        return self.evaluate(np.asarray(points, F32).reshape(-1, 3), **params)[:, 0]


def random_pairs(rng: np.random.Generator, n: int, extent: float = 3.5):
    """n pairs (p, q): p uniform in a cube, q at a log-uniform distance 1e-3..3 from p."""
    p = rng.uniform(-extent, extent, (n, 3))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    r = np.exp(rng.uniform(math.log(1e-3), math.log(3.0), n))
    q = p + u * r[:, None]
    return p.astype(F32), q.astype(F32)


def lipschitz_excess(field: Field, p, q, **params) -> float:
    """The largest |d(p) - d(q)| - |p - q| beyond the float32 tolerance (<= 0: 1-Lipschitz)."""
    d = field.distance(np.concatenate([p, q]), **params).astype(np.float64)
    dp, dq = d[: len(p)], d[len(p) :]
    assert np.all(np.isfinite(d)), "non-finite distance"
    dist = np.linalg.norm(p.astype(np.float64) - q.astype(np.float64), axis=1)
    tol = 2e-5 + 1e-4 * dist + 2e-6 * np.maximum(np.abs(dp), np.abs(dq))
    return float(np.max(np.abs(dp - dq) - dist - tol))


# --------------------------------------------------------------------------------------------
# The operator cases: each tree has Params for its numbers; ranges keep the inputs valid.
# --------------------------------------------------------------------------------------------

P = sr.Param


def _a():
    """An asymmetric child: a box turned off its axes and moved off the origin."""
    return (
        sr.box((P("ax", 1.0, 0.2, 2.0), P("ay", 1.0, 0.2, 2.0), 0.6))
        .rotate(P("aa", 30.0, -180.0, 180.0), axis=(1.0, 2.0, 3.0))
        .translate(x=P("atx", 0.3, -1.0, 1.0))
    )


def _b():
    return sr.torus(P("br", 0.8, 0.3, 1.2), P("bt", 0.25, 0.05, 0.3)).translate(
        y=P("bty", 0.2, -1.0, 1.0)
    )


# name -> (tree builder, {param: (lo, hi)} drawn by hypothesis; unlisted Params use their own)
CASES = {
    "union": (lambda: _a() | _b(), {}),
    "intersection": (lambda: _a() & _b().scale(2.0), {}),
    "difference": (lambda: _a() - _b(), {}),
    "smooth_union": (lambda: sr.union(_a(), _b(), k=P("k", 0.3, 0.01, 1.5)), {}),
    "smooth_intersection": (
        lambda: sr.intersection(_a(), _b().scale(2.0), k=P("k", 0.3, 0.01, 1.5)),
        {},
    ),
    "smooth_difference": (lambda: sr.difference(_a(), _b(), k=P("k", 0.3, 0.01, 1.5)), {}),
    "translate": (
        lambda: _b().translate((P("tx", 0, -2, 2), P("ty", 0, -2, 2), P("tz", 0, -2, 2))),
        {},
    ),
    "rotate": (lambda: _a().rotate(P("ang", 0, -360, 360), axis=(-0.3, 0.5, 0.8)), {}),
    "rotate_euler": (
        lambda: _a().rotate(
            euler=(P("ex", 0, -180, 180), P("ey", 0, -180, 180), P("ez", 0, -180, 180))
        ),
        {},
    ),
    "scale": (lambda: _a().scale(P("s", 1.0, 0.2, 4.0)), {}),
    "orient": (lambda: sr.cylinder(0.3, 2.0).translate(y=0.5).orient((1.0, -1.0, 0.5)), {}),
    # repeat is a bound for a child symmetric about its cell's centre planes and inside it
    "repeat": (
        lambda: sr.box((P("rb", 0.5, 0.1, 1.0), 0.4, 0.7)).repeat(
            (P("rs", 1.5, 1.05, 3.0), P("rs2", 1.6, 1.45, 3.0), 0.0)
        ),
        {},
    ),
    "repeat_limited": (
        lambda: sr.sphere(P("rr", 0.4, 0.1, 0.5)).repeat(P("rs", 1.5, 1.05, 2.0), count=(2, 0, 1)),
        {},
    ),
    "mirror": (lambda: _a().mirror("xz"), {}),
    "twist": (lambda: sr.box((1.0, 3.0, 0.5)).twist(P("k", 0.5, -2.0, 2.0)), {}),
    "bend": (lambda: sr.box((3.0, 0.3, 0.8)).bend(P("k", 0.5, -1.5, 1.5)), {}),
    "elongate": (
        lambda: _b().elongate(
            (P("ex", 0.3, 0.0, 1.0), P("ey", 0.3, 0.0, 1.0), P("ez", 0.3, 0.0, 1.0))
        ),
        {},
    ),
    "round": (lambda: _a().round(P("r", 0.1, 0.0, 0.5)), {}),
    "shell": (lambda: _a().shell(P("t", 0.1, 0.01, 0.3)), {}),
    "nested": (
        lambda: sr.union(
            _a().twist(P("k", 0.3, -1.0, 1.0)),
            _b().bend(P("kb", 0.3, -1.0, 1.0)).scale(P("s", 1.0, 0.5, 2.0)),
            k=P("ku", 0.3, 0.05, 1.0),
        ).shell(0.05),
        {},
    ),
}

STAR = [(0.9 * r * math.cos(a * math.pi / 5), 0.9 * r * math.sin(a * math.pi / 5))
        for a, r in zip(range(10), [1.0, 0.4] * 5)]


def _custom_sphere():
    return sr.custom(glsl="float sdBoundsBall(vec3 p, float r) { return length(p) - r; }",
                     numpy=lambda p, r: np.linalg.norm(p, axis=-1) - r,
                     params={"r": P("cr", 0.7, 0.1, 1.5)})


# the solids made of 2D shapes, and custom shapes
CASES.update({
    "extrude": (lambda: sr.polygon(STAR).round(P("pr", 0.05, 0.0, 0.2))
                .extrude(P("eh", 1.0, 0.2, 2.0)), {}),
    "extrude_twist": (lambda: sr.rectangle((1.6, 0.3)).extrude(1.5, twist=P("tw", 60.0, -270.0,
                                                                             270.0)), {}),
    "extrude_to": (lambda: sr.hexagon(0.9).extrude_to(sr.rectangle((0.2, 1.6)),
                                                      P("mh", 1.0, 0.2, 2.0), "smoothstep"), {}),
    "revolve": (lambda: sr.circle(P("rc", 0.3, 0.05, 0.6)).translate(x=P("rx", 0.2, -0.5, 0.5))
                .revolve(P("ro", 0.8, 0.0, 1.5)), {}),
    "booleans_2d": (lambda: sr.union(sr.circle(0.5), sr.rectangle((1.4, 0.3)).rotate(
        P("r2", 20.0, -180.0, 180.0)), k=P("k2", 0.2, 0.0, 0.8)).shell(0.1).scale(
        P("s2", 1.0, 0.5, 2.0)).extrude(0.5), {}),
    "custom": (lambda: _custom_sphere().translate(x=0.3), {}),
})

_FIELDS: dict[str, Field] = {}


def field_for(ctx, name: str) -> Field:
    if name not in _FIELDS:
        _FIELDS[name] = Field(ctx, CASES[name][0]())
    return _FIELDS[name]


def test_every_operator_and_transform_has_a_case():
    """A newly registered operation must get a case here."""
    covered = {
        "union",
        "intersection",
        "difference",
        "translate",
        "rotate",
        "scale",
        "orient",
        "repeat",
        "mirror",
        "twist",
        "bend",
        "elongate",
        "round",
        "shell",
        "material",
        "instances",  # tests/test_instances.py: its distance against a brute-force minimum
        "extrude",
        "extrude_to",
        "revolve",
        "custom",
    }
    ops = {name for name, spec in sr.OPS.items() if spec.kind != "primitive"}
    assert ops == covered, f"operations without a Lipschitz case: {sorted(ops - covered)}"


@pytest.mark.parametrize("name", sorted(CASES))
@settings(max_examples=12, deadline=None, derandomize=True, database=None)
@given(data=st.data())
def test_lipschitz(gl_renderer, name, data):
    field = field_for(gl_renderer.ctx, name)
    tree = CASES[name][0]()
    values = {}
    for prm in tree.params():
        values[prm.name] = data.draw(st.floats(prm.min, prm.max), label=prm.name)
    seed = data.draw(st.integers(0, 2**32 - 1), label="seed")
    p, q = random_pairs(np.random.default_rng(seed), 3000)
    excess = lipschitz_excess(field, p, q, **values)
    assert excess <= 0.0, f"{name} is not 1-Lipschitz (by {excess:.3g}) for {values}"
    assert gl_renderer.ctx.error == "GL_NO_ERROR"


# --------------------------------------------------------------------------------------------
# The checker can fail: fields that are not distance bounds are caught.
# --------------------------------------------------------------------------------------------

NOT_BOUNDS = {
    # twisting space without dividing by the stretch overestimates far from the axis
    "twist without its bound": (
        "vec3 q = opTwist(p, 1.5); return vec2(sdBox(q, vec3(0.5, 1.5, 0.25)), 0.0);"
    ),
    # scaling space without scaling the distance back
    "scale without its bound": "return vec2(sdSphere(opScale(p, 0.5), 1.0), 0.0);",
    # iq's cheap ellipsoid formula k0 * (k0 - 1) / k1 (sdfray uses a true bound)
    "iq's fast ellipsoid": (
        "vec3 r = vec3(2.0, 0.5, 0.3); float k0 = length(p / r); float k1 = length(p / (r * r));"
        " return vec2(k0 * (k0 - 1.0) / k1, 0.0);"
    ),
    # a repeated child inside its cell but off its centre (see repeat's docstring)
    "repeat of an off-centre child": (
        "return vec2(sdSphere(opRepeat(p, vec3(1.0, 0.0, 0.0)) - vec3(0.25, 0.0, 0.0), 0.2), 0.0);"
    ),
    # a repeated child that does not fit its cell
    "repeat of an oversized child": (
        "return vec2(sdSphere(opRepeat(p, vec3(1.0, 0.0, 0.0)) - vec3(0.4, 0.0, 0.0), 0.3), 0.0);"
    ),
}

SCENE_STUB = """
uniform vec3 u_matColor[1];
uniform float u_matShininess[1];
uniform float u_matSpecular[1];
vec2 sceneSDF(vec3 p) { %s }
Surface sceneMaterial(vec3 p) {
    return Surface(sceneSDF(p).x, u_matColor[0], u_matShininess[0], u_matSpecular[0], 0.0);
}
"""


@pytest.mark.parametrize("name", sorted(NOT_BOUNDS))
def test_checker_catches_fields_that_are_not_bounds(gl, name):
    field = Field(gl.ctx, glsl=SCENE_STUB % NOT_BOUNDS[name])
    p, q = random_pairs(np.random.default_rng(7), 3000)
    assert lipschitz_excess(field, p, q) > 0.0


# --------------------------------------------------------------------------------------------
# Exact values
# --------------------------------------------------------------------------------------------

S = sr.sphere(1.0)
R2 = math.sqrt(2.0)

# (label, tree, point, expected distance)
EXACT = [
    ("union picks the nearer", S | S.translate(x=3), (-2, 0, 0), 1.0),
    ("union between", S | S.translate(x=3), (1.5, 0, 0), 0.5),
    ("intersection lens", S & S.translate(x=1), (0.5, 0, 0), -0.5),
    ("intersection outside", S & S.translate(x=1), (-2, 0, 0), 2.0),
    ("difference bite", S - S.translate(x=1), (0.25, 0, 0), 0.25),
    ("difference keeps the rest", S - S.translate(x=1), (-0.5, 0, 0), -0.5),
    # polynomial smooth min: h = 1/2 where the two distances agree, d - k/4
    ("smooth union midpoint", sr.union(S, S.translate(x=3), k=0.5), (1.5, 0, 0), 0.375),
    ("smooth union far side", sr.union(S, S.translate(x=3), k=0.5), (-2, 0, 0), 1.0),
    (
        "smooth intersection midpoint",
        sr.intersection(S, S.translate(x=1), k=0.4),
        (0.5, 0, 0),
        -0.4,
    ),
    ("smooth difference inside", sr.difference(S, S.translate(x=3), k=0.5), (0, 0, 0), -1.0),
    (
        "smooth difference at the seam",
        sr.difference(sr.plane(y=0), sr.plane(y=0.0), k=0.4),
        (0, 0, 0),
        0.1,
    ),
    ("translate", S.translate((1, 2, 3)), (1, 2, 5), 1.0),
    ("translate kw", S.translate(y=-2), (0, 1, 0), 2.0),
    ("rotate about z", sr.box((4, 0.2, 0.2)).rotate(90, "z"), (0, 3, 0), 1.0),
    ("rotate right-handed", sr.box(0.2).translate(x=2).rotate(90, "z"), (0, 2, 0), -0.1),
    ("rotate euler", sr.box(0.2).translate(x=2).rotate(euler=(0, 0, 90)), (0, 2, 0), -0.1),
    # about x first (+y -> +z), then about y (+z -> +x)
    ("rotate euler order", sr.box(0.2).translate(y=2).rotate(euler=(90, 90, 0)), (2, 0, 0), -0.1),
    ("scale", S.scale(2.0), (5, 0, 0), 3.0),
    ("scale inside", S.scale(0.5), (0, 0, 0), -0.5),
    ("orient", sr.cylinder(0.25, 2.0).orient("x"), (3, 0, 0), 2.0),
    ("orient side", sr.cylinder(0.25, 2.0).orient("x"), (0, 1.25, 0), 1.0),
    ("orient diagonal", sr.cylinder(0.25, 2.0).orient((1, 1, 0)), (2 * R2, 2 * R2, 0), 3.0),
    ("repeat", sr.sphere(0.3).repeat((2, 0, 2)), (4.0, 0, -6.5), 0.2),
    ("repeat axis left alone", sr.sphere(0.3).repeat((2, 0, 0)), (4.0, 3.0, 0), 2.7),
    ("repeat limited inside", sr.sphere(0.3).repeat(2, count=(1, 1, 1)), (-2, 2, 2.5), 0.2),
    ("repeat limited beyond", sr.sphere(0.3).repeat(2, count=(1, 0, 0)), (7, 0, 0), 4.7),
    ("mirror", S.translate(x=2).mirror(), (-2, 0, 0), -1.0),
    ("mirror far", S.translate(x=2).mirror(), (-5, 0, 0), 2.0),
    ("mirror xz", S.translate(x=2, z=2).mirror("xz"), (-2, 0, -2), -1.0),
    ("mirror leaves y", S.translate(y=2).mirror(y=False), (0, -2, 0), 3.0),
    # twist and bend: the child's distance d divided by the largest stretch 1 + |k| (r + |d|)
    ("twist on the axis", sr.box((1, 4, 1)).twist(0.7), (0, 3, 0), 1.0 / 1.7),
    ("twist at zero height", sr.box((1, 4, 1)).twist(0.7), (2, 0, 0), 1.5 / (1 + 0.7 * 3.5)),
    (
        "twist turns the child",
        sr.box((3, 4, 1)).twist(math.pi / 2),
        (0, 1, 1.25),
        -0.25 / (1 + math.pi / 2 * 1.5),
    ),
    ("bend at x = 0", sr.box((4, 1, 1)).bend(0.3), (0, 1.5, 0), 1.0 / 1.75),
    ("elongate", S.elongate((1, 0, 0)), (3, 0, 0), 1.0),
    ("elongate side", S.elongate((1, 0, 0)), (0.5, 2, 0), 1.0),
    ("round", sr.box(1).round(0.2), (2, 0, 0), 1.3),
    ("round corner", sr.box(1).round(0.2), (1.5, 1.5, 0), R2 - 0.2),
    # shell(t): a skin t thick centred on the surface, |d| - t / 2
    ("shell centre", S.shell(0.1), (0, 0, 0), 0.95),
    ("shell wall", S.shell(0.1), (1, 0, 0), -0.05),
    ("shell outside", S.shell(0.1), (0, 0, 2), 0.95),
]


def test_exact_values(gl):
    failures = []
    for label, tree, point, expected in EXACT:
        d = Field(gl.ctx, tree).distance([point])[0]
        if not abs(d - expected) <= 2e-6 + 2e-6 * abs(expected):
            failures.append(f"{label}: d{point} = {d!r}, expected {expected!r}")
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize("runtime", [pytest.param("gl", marks=pytest.mark.gl), "numpy"])
@pytest.mark.parametrize("thickness", [0.1, 0.3])
def test_shell_of_a_sphere_is_a_skin_thickness_thick(request, runtime, thickness):
    """sphere(1).shell(t) is the skin 1 - t/2 <= |p| <= 1 + t/2: d = ||p| - 1| - t/2."""
    radii = np.array([0.0, 0.5, 1.0 - thickness / 2, 0.98, 1.0, 1.0 + thickness / 2, 1.1, 2.0])
    points = radii[:, None] * np.array([0.6, 0.0, 0.8])  # |p| = radius
    tree = S.shell(thickness)
    if runtime == "gl":
        d = Field(request.getfixturevalue("gl").ctx, tree).distance(points)
    else:
        d = sr.Scene(tree).distance(points)
    np.testing.assert_allclose(d, np.abs(radii - 1.0) - thickness / 2, rtol=0, atol=2e-6)


def test_params_are_uniforms_of_the_field(gl):
    """The same compiled program gives each Param value's exact distance."""
    field = Field(gl.ctx, sr.sphere(P("r", 1.0, 0.0, 5.0)).translate(x=P("x", 0, -5, 5)))
    for r, x in ((1.0, 0.0), (2.5, 1.0), (0.25, -3.0)):
        assert field.distance([(x, 0, 4)], r=r, x=x)[0] == pytest.approx(4.0 - r, abs=1e-6)


# --------------------------------------------------------------------------------------------
# Materials through the operators
# --------------------------------------------------------------------------------------------

RED, BLUE = (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)


def test_smooth_union_blends_materials_by_its_blend_factor(gl):
    k = 1.0
    a = sr.sphere(1.0).translate(x=-1.2).material(color=RED, shininess=10, specular=0.2)
    b = sr.sphere(1.0).translate(x=1.2).material(color=BLUE, shininess=90, specular=0.8)
    field = Field(gl.ctx, sr.union(a, b, k=k))
    xs = np.linspace(-0.25, 0.25, 21)
    pts = np.stack([xs, np.zeros_like(xs), np.full_like(xs, 0.3)], axis=1)
    out = field.evaluate(pts)
    da = np.linalg.norm(pts - (-1.2, 0, 0), axis=1) - 1.0
    db = np.linalg.norm(pts - (1.2, 0, 0), axis=1) - 1.0
    h = np.clip(0.5 + 0.5 * (db - da) / k, 0.0, 1.0)  # weight of a
    np.testing.assert_allclose(out[:, 0], db * (1 - h) + da * h - k * h * (1 - h), atol=2e-6)
    np.testing.assert_allclose(out[:, 2], out[:, 0], atol=1e-6)  # same distance both ways
    np.testing.assert_allclose(out[:, 4], h, atol=1e-5)  # red = weight of a
    np.testing.assert_allclose(out[:, 6], 1 - h, atol=1e-5)
    np.testing.assert_allclose(out[:, 7], 90 + (10 - 90) * h, atol=1e-3)
    assert 0.2 < h.min() and h.max() < 0.8, "the samples should lie in the blend band"
    ids = out[:, 1]
    assert set(ids[h > 0.5]) == {float(field.materials.index(a.args["material"]))}
    assert set(ids[h < 0.5]) == {float(field.materials.index(b.args["material"]))}


def test_hard_operators_keep_the_material_of_the_winning_side(gl):
    a = sr.sphere(1.0).material(color=RED)
    b = sr.box(1.0).translate(x=1.0).material(color=BLUE)
    pts = [(-0.9, 0, 0), (1.4, 0, 0), (0.7, 0, 0)]
    ia, ib = 1.0, 2.0  # material 0 is the default material
    union = Field(gl.ctx, a | b).evaluate(pts)
    assert list(union[:, 1]) == [ia, ib, ia]  # the smaller distance
    np.testing.assert_allclose(union[:, 4:7], [RED, BLUE, RED])
    inter = Field(gl.ctx, a & b).evaluate(pts)
    assert list(inter[:, 1]) == [ib, ia, ib]  # the larger distance
    diff = Field(gl.ctx, a - b).evaluate(pts)
    assert list(diff[:, 1]) == [ia, ia, ia]  # the first shape's material, always
    np.testing.assert_allclose(diff[:, 4:7], [RED] * 3)
