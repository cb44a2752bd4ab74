"""Tests of the NumPy twins in sdfray/library/primitives.py (and a compile check of the GLSL),
driven by the records of _primitives.py (one per primitive):

- records: every primitive registered in OPS has one, naming the GLSL function it calls;
- analytic values: at least one known distance per primitive;
- Lipschitz: every primitive is 1-Lipschitz for random valid parameters (hypothesis);
- surface: points built analytically on the surface give |d| ~ 0;
- bound: |d(p)| never exceeds the distance from p to a sampled point of the other sign;
- GLSL: primitives.glsl compiles as GLSL 4.30 (compute) and GLSL ES 3.00 (fragment), and every
  `float sdXxx(` in it has a NumPy twin.
"""

from __future__ import annotations

import re
import zlib
from pathlib import Path

import numpy as np
import pytest
from _primitives import RECORDS
from _util import glslang_check, unit
from hypothesis import given, settings
from hypothesis import strategies as st

from sdfray.library import primitives as prim
from sdfray.library.twins import twins_of
from sdfray.scene.sdf import OPS

GLSL_DIR = Path(prim.__file__).resolve().parent
#: the sdXxx twins, as discovered in library/primitives.py, in definition order
PRIMITIVES = {name: fn for name, fn in twins_of(prim).items() if name.startswith("sd")}
F32 = np.float32
each_primitive = pytest.mark.parametrize("rec", RECORDS, ids=lambda rec: rec.glsl)
each_args = pytest.mark.parametrize("which", ["sample", "other"])


def ev(name, points, *args):
    """Evaluate a twin on points (any float array of shape (N, 3) or (3,)); check the dtype."""
    p = np.atleast_2d(np.asarray(points, dtype=F32))
    d = PRIMITIVES[name](p, *args)
    assert d.dtype == np.float32, f"{name} returned {d.dtype}"
    assert d.shape == (p.shape[0],), f"{name} returned shape {d.shape}"
    return d


# --------------------------------------------------------------------------------------------
# The records
# --------------------------------------------------------------------------------------------


def test_every_registered_primitive_has_a_record():
    """Adding a primitive without test data fails here; so does a record for a wrong function."""
    registered = {name: spec.glsl for name, spec in OPS.items() if spec.kind == "primitive"}
    assert {rec.name: rec.glsl for rec in RECORDS} == registered
    assert [rec.glsl for rec in RECORDS] == list(PRIMITIVES)  # the twins, in the GLSL order
    for rec in RECORDS:
        assert {shape.op for shape in rec.shapes} == {rec.name}, rec.name


def test_every_primitive_has_analytic_values():
    assert [rec.name for rec in RECORDS if not rec.values] == []


# --------------------------------------------------------------------------------------------
# Analytic values
# --------------------------------------------------------------------------------------------

ANALYTIC = [
    pytest.param(rec.glsl, args, point, expected, id=f"{rec.glsl}-{i}")
    for rec in RECORDS
    for i, (args, point, expected) in enumerate(rec.values)
]


@pytest.mark.parametrize("name,args,point,expected", ANALYTIC)
def test_analytic_values(name, args, point, expected):
    d = ev(name, point, *args)
    assert d[0] == pytest.approx(expected, abs=2e-6)


def test_float32_and_shapes():
    p = np.zeros((7, 3))  # float64 input is cast
    for rec in RECORDS:
        d = ev(rec.glsl, p, *rec.sample)
        assert np.all(np.isfinite(d)), rec.glsl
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


@each_primitive
def test_lipschitz(rec):
    name = rec.glsl

    @settings(max_examples=200, deadline=None)
    @given(args=rec.strategy, seed=st.integers(0, 2**32 - 1))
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


@each_args
@pytest.mark.parametrize("rec", [rec for rec in RECORDS if rec.surface], ids=lambda rec: rec.glsl)
def test_surface_points(rec, which):
    name, args = rec.glsl, getattr(rec, which)
    rng = np.random.default_rng(zlib.crc32(f"{name}/{which}".encode()))
    x = rec.surface(rng, *args)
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


@each_args
@each_primitive
def test_bound_against_dense_cloud(rec, which):
    """|d(p)| <= distance from p to the nearest sampled point of the other sign (+1e-3).

    A point q with d(q) <= 0 is in the solid, so the true distance from an outside p is at
    most |p - q|; a lower bound d(p) can never exceed it. Same for inside points.
    """
    name, args = rec.glsl, getattr(rec, which)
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


def _glsl(name):
    return (GLSL_DIR / name).read_text(encoding="utf-8")


def test_every_glsl_primitive_has_a_twin():
    names = re.findall(r"^\s*float\s+(sd\w+)\s*\(", _glsl("primitives.glsl"), re.MULTILINE)
    assert len(names) == len(set(names)), "a primitive is defined twice"
    assert list(names) == list(PRIMITIVES), "the twins must follow the GLSL functions' order"
    assert {rec.glsl for rec in RECORDS} == set(names)
    assert "#version" not in _glsl("primitives.glsl")


def _shader(version: str, globals_: list[str], point: str, output: str) -> str:
    """A shader that calls every primitive once at a point that varies per invocation."""
    calls = [f"    acc += {rec.glsl}(p, {rec.glsl_args});" for rec in RECORDS]
    library = [_glsl("conventions.glsl"), _glsl("primitives.glsl")]
    main = ["void main()", "{", f"    vec3 p = {point};", "    float acc = 0.0;", *calls]
    return "\n".join([version, *library, *globals_, *main, f"    {output}", "}", ""])


def _shader_430():
    return _shader(
        "#version 430\nlayout(local_size_x = 1) in;",
        ["layout(std430, binding = 0) buffer Result { float result[]; };"],
        "vec3(float(gl_GlobalInvocationID.x), 0.5, -0.25)",
        "result[gl_GlobalInvocationID.x] = acc;",
    )


def _shader_300es():
    return _shader(
        "#version 300 es",
        ["out vec4 fragColor;"],
        "vec3(gl_FragCoord.xy * 0.01, -0.25)",
        "fragColor = vec4(acc, 0.0, 0.0, 1.0);",
    )


@pytest.mark.parametrize(
    "filename,source", [("prims.comp", _shader_430), ("prims.frag", _shader_300es)]
)
def test_glsl_compiles(tmp_path, filename, source):
    path = tmp_path / filename
    path.write_text(source(), encoding="utf-8")
    glslang_check(path)
