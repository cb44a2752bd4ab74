"""The NumPy twin (sdfray/library) without GL: every GLSL function has a twin of the same
name, every operation the registry can emit has its twins, the constants agree with the GLSL,
the vectorized loops agree with the GLSL loops written out one ray at a time, and the public
queries (Scene.distance, Scene.material_at, backend="numpy") behave."""

from __future__ import annotations

import re
from importlib import resources

import numpy as np
import pytest

import sdfray as sr
from sdfray import codegen, program
from sdfray.library import TWINS, evaluate, quantize, render_reference, uniforms, views
from sdfray.library import march as M
from sdfray.library import shading as S
from sdfray.library.operators import normalize
from sdfray.scene.scene import Shading
from sdfray.scene.sdf import OPS
from sdfray.scene.settings import VIEW_MODES, VIEWS

F32 = np.float32

# GLSL functions without a twin of the same name, each for a reason:
NO_TWIN = {
    # entry points: main_compute's pixel loop is render_reference, main_points' is
    # scene_distance / scene_material_at, main_fragment is the same picture as main_compute
    "main",
    # grid_build.glsl: the compute passes that build the instances grid; their NumPy
    # counterpart is build_grid as a whole (tests/test_grid_gpu.py checks the grids it makes)
    "threadIndex", "ballCells", "cellIndex", "cellCentre", "edtSample", "edtNearest",
    "keepNearest",
    # pixel_list.glsl: the compute passes' list of the pixels they shade; the twin shades
    # those pixels directly (render_reference)
    "listPixel",
}


def _glsl_files() -> dict[str, str]:
    folder = resources.files("sdfray.library")
    return {f.name: f.read_text() for f in folder.iterdir() if f.name.endswith(".glsl")}


def glsl_functions() -> dict[str, str]:
    """Every function defined in sdfray/library/*.glsl -> the file that defines it."""
    files = _glsl_files()
    structs = {s for text in files.values() for s in re.findall(r"\bstruct\s+(\w+)", text)}
    types = r"void|bool|int|uint|float|[biu]?vec[234]|mat[234]|" + "|".join(sorted(structs))
    pattern = re.compile(rf"^\s*(?:highp\s+|mediump\s+|lowp\s+)?(?:{types})\s+(\w+)\s*\(",
                         re.MULTILINE)  # fmt: skip
    found = {}
    for name, text in files.items():
        text = re.sub(r"//[^\n]*", "", text)
        for fn in pattern.findall(text):
            found.setdefault(fn, name)
    return found


def test_the_glsl_parser_finds_the_library():
    found = glsl_functions()
    for fn in ("sdSphere", "opSmoothUnion", "surfUnion", "march", "getNormal", "softShadow",
               "ambientOcclusion", "fogAmount", "shadeSurface", "renderPixel", "featureOn",
               "main"):  # fmt: skip
        assert fn in found, fn
    assert len(found) >= 60


def test_every_glsl_function_has_a_twin():
    missing = sorted(f"{fn} ({file})" for fn, file in glsl_functions().items()
                     if fn not in TWINS and fn not in NO_TWIN)  # fmt: skip
    assert not missing, f"GLSL functions with no NumPy twin in sdfray/library: {missing}"
    assert NO_TWIN <= set(glsl_functions()), "NO_TWIN lists a function that no longer exists"


def test_every_registered_operation_has_its_twins():
    """evaluate.py calls twins by the GLSL names the OpSpecs carry: all of them must exist."""
    for name, spec in OPS.items():
        names = [spec.glsl, spec.point, spec.bound, spec.extra.get("limited")]
        if spec.kind == "combine":
            names += [spec.extra["smooth"], program.SURFACE_ALGEBRA.combine_fn(spec.glsl),
                      program.SURFACE_ALGEBRA.combine_fn(spec.extra["smooth"])]  # fmt: skip
        for fn in filter(None, names):
            assert fn in evaluate.SCENE_TWINS, f"{name}: no twin {fn}"


def _defines(prefix: str) -> dict[str, int]:
    text = "\n".join([*_glsl_files().values(), codegen.library_source("settings")])
    return {m: int(v) for m, v in re.findall(rf"#define ({prefix}\w*) (\d+)", text)}


def test_view_and_feature_constants_match_the_glsl():
    glsl_views = _defines("VIEW_")
    assert {k: getattr(views, k) for k in glsl_views} == glsl_views
    assert [glsl_views[v.define] for v in VIEW_MODES] == list(range(len(VIEWS)))
    assert views.VIEW_NAMES == {v: i for i, v in enumerate(VIEWS)}
    glsl_features = _defines("FEATURE_")
    assert {k: getattr(uniforms, k) for k in glsl_features} == glsl_features
    assert [glsl_features[f"FEATURE_{t.upper()}"] for t in Shading.TOGGLES] == [
        1 << i for i in range(len(Shading.TOGGLES))
    ]
    assert _defines("MAX_LIGHTS") == {"MAX_LIGHTS": uniforms.MAX_LIGHTS}


# ---- the vectorized loops against the GLSL loops, one ray at a time ---------------------------

SCENE = sr.Scene(
    sr.union(sr.sphere(0.8), sr.box(0.9).translate(x=1.0, y=-0.3), k=0.2) | sr.plane(y=-1),
    lights=[sr.PointLight(position=(3.0, 4.0, 2.0)), sr.DirectionalLight()],
    shading=Shading(max_steps=64),
)


def _g():
    return evaluate.scene_globals(SCENE, width=40, height=30)


def _scalar_march(g, ro, rd):
    forward = g.u_camTarget - g.u_camPos
    forward = forward / np.sqrt(np.float32(forward @ forward))
    tmax = F32(g.u_maxDist / max(F32(rd @ forward), F32(1e-3)))
    full = F32(g.u_marchRelax)
    t, steps, relax = F32(0.0), 0, full
    omega, prev_t, prev_h, h = relax, t, F32(0.0), F32(1e20)
    for i in range(g.u_maxSteps):
        steps = i + 1
        h = g.sceneSDF((ro + rd * t)[None])[0, 0]
        if omega > 1.0 and prev_h > 0.0 and prev_h + h < t - prev_t:
            t, relax = F32(prev_t + prev_h), F32(1.0 + F32(0.5) * (relax - F32(1.0)))
            omega, prev_h = F32(1.0), F32(0.0)
            continue
        if h < g.u_hitEps:
            return t, steps
        prev_t, prev_h = t, h
        t = F32(t + omega * h)
        relax = min(full, F32(relax + F32(0.1) * (full - F32(1.0))))
        omega = relax
        if t > tmax:
            break
    if t <= tmax and h < t * M.pixelAngle(g):
        return t, steps
    return F32(-1.0), steps


def _max_step(g, t):
    return max(g.u_shadowMaxStep, F32(g.u_shadowStepGrowth * t))


def _scalar_soft(g, ro, rd, mint, maxt, k):
    res, t = F32(1.0), F32(mint)
    for _ in range(g.u_shadowSteps):
        h = g.sceneSDF((ro + rd * t)[None])[0, 0]
        res = min(res, F32(k * h / t))
        t = F32(t + np.clip(h, g.u_shadowMinStep, _max_step(g, t)))
        if h < g.u_shadowHitEps or t > maxt:
            break
    return np.clip(res, 0.0, 1.0)


def _scalar_improved(g, ro, rd, mint, maxt, k):
    """softShadowImproved written out: y = (h^2 - ph^2 + s^2) / (2 s) where the step s <= ph,
    counted where 0 < y < min(s, h)."""
    res, t, ph, s = F32(1.0), F32(mint), F32(0.0), F32(0.0)
    for _ in range(g.u_shadowSteps):
        h = g.sceneSDF((ro + rd * t)[None])[0, 0]
        if h < g.u_shadowHitEps:
            return F32(0.0)
        y = F32((h * h - ph * ph + s * s) / (F32(2.0) * s)) if 0.0 < s <= ph else F32(0.0)
        if y <= 0.0 or y >= min(s, h):
            y = F32(0.0)
        d = np.sqrt(F32(h * h - y * y))
        res = min(res, F32(k * d / max(F32(t - y), F32(1e-6))))
        ph = h
        s = F32(np.clip(h, g.u_shadowMinStep, _max_step(g, t)))
        t = F32(t + s)
        if t > maxt:
            break
    return np.clip(res, 0.0, 1.0)


def _scalar_two_sided(g, ro, rd, mint, maxt, k):
    """softShadowTwoSided written out: the improved closest approach outside, the depth h < 0
    inside, on until res < -1; then, where the ray entered the first surface it came within
    the hit epsilon of (the zero of the line through the last two distances), the probes'
    max h / r - 1; then the disc's visible fraction."""
    res, t, ph, px, s = F32(1.0), F32(mint), F32(0.0), F32(0.0), F32(0.0)
    q_in, t_in = None, F32(-1.0)
    for _ in range(g.u_shadowSteps):
        hp = g.sceneShadowSDF((ro + rd * t)[None], np.array([max(res, 0.0) * t / k], F32))[0]
        step, h = hp[0], hp[1]
        y = (F32((h * h - ph * ph + s * s) / (F32(2.0) * s)) if h > 0.0 and 0.0 < s <= ph
             else F32(0.0))
        if y <= 0.0 or y >= min(s, h):
            y = F32(0.0)
        d = np.sqrt(F32(h * h - y * y)) if h > 0.0 else h
        res = min(res, F32(k * d / max(F32(t - y), F32(1e-6))))
        if step < g.u_shadowHitEps and t_in < 0.0:
            f = F32(np.clip(px / (px - step), 0.0, 1.0)) if s > 0.0 and px > step else F32(1.0)
            t_in = F32(t - s * (F32(1.0) - f))
            q_in = (ro + rd * t_in).astype(F32)
        if res < -1.0:
            break
        ph, px = h, step
        s = F32(np.clip(step, g.u_shadowMinStep, _max_step(g, t)))
        t = F32(t + s)
        if t > maxt:
            break
    if t_in > 0.0:  # probes across the ray, at the light's footprint t / k
        r = F32(t_in / k)
        axis = np.array([1.0, 0.0, 0.0] if abs(rd[0]) < 0.9 else [0.0, 1.0, 0.0], F32)
        u = normalize(np.cross(rd, axis)[None].astype(F32))[0]
        v = np.cross(rd, u).astype(F32)
        far = max(g.sceneSDF((q_in + r * (cu * u + cv * v))[None].astype(F32))[0, 0]
                  for cu, cv in S.SHADOW_PROBE_DIRS)
        res = min(res, F32(far / r - F32(1.0)))
    return S.discVisible(np.array([res], F32))[0]  # checked against asin on its own


def _scalar_hard(g, ro, rd, mint, maxt):
    t = F32(mint)
    for _ in range(g.u_shadowSteps):
        h = g.sceneSDF((ro + rd * t)[None])[0, 0]
        if h < g.u_shadowHitEps:
            return 0.0
        t = F32(t + np.clip(h, g.u_shadowMinStep, _max_step(g, t)))
        if t > maxt:
            break
    return 1.0


def test_march_matches_the_loop_ray_by_ray():
    g = _g()
    ys, xs = np.mgrid[0:30:3, 0:40:3]
    frag = np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5], -1).astype(F32)
    rd = M.cameraRay(g, frag)
    hit = M.march(g, g.u_camPos, rd)
    assert (hit[:, 0] < 0).any() and (hit[:, 0] > 0).any() and (hit[:, 1] == 64).any()
    for j in range(len(rd)):
        t, steps = _scalar_march(g, g.u_camPos, rd[j])
        assert (hit[j, 0], hit[j, 1]) == (t, steps), j


def test_relaxed_march_matches_the_loop_ray_by_ray():
    g = _g()
    g.u_marchRelax = F32(1.6)
    ys, xs = np.mgrid[0:30:3, 0:40:3]
    frag = np.stack([xs.ravel() + 0.5, ys.ravel() + 0.5], -1).astype(F32)
    rd = M.cameraRay(g, frag)
    hit = M.march(g, g.u_camPos, rd)
    assert (hit[:, 0] > 0).any()
    for j in range(len(rd)):
        t, steps = _scalar_march(g, g.u_camPos, rd[j])
        assert (hit[j, 0], hit[j, 1]) == (t, steps), j


@pytest.mark.parametrize("kind", ["soft", "hard", "improved", "two-sided"])
def test_shadow_loops_match_the_loop_ray_by_ray(kind):
    hard = kind == "hard"
    g = _g()
    rng = np.random.default_rng(5)
    ro = np.column_stack([rng.uniform(-2.5, 2.5, 60), np.full(60, -0.99), rng.uniform(-2, 2, 60)])
    ro = ro.astype(F32)
    light = S.lightDirection(g, 0, ro)
    rd, maxt = light[:, :3], light[:, 3]
    if hard:
        got = S.hardShadow(g, ro, rd, g.u_shadowMint, maxt)
        want = [_scalar_hard(g, ro[j], rd[j], g.u_shadowMint, maxt[j]) for j in range(60)]
    elif kind == "improved":
        got = S.softShadowImproved(g, ro, rd, g.u_shadowMint, maxt, g.u_lightK[0])
        want = [_scalar_improved(g, ro[j], rd[j], g.u_shadowMint, maxt[j], g.u_lightK[0])
                for j in range(60)]  # fmt: skip
    elif kind == "two-sided":
        got = S.softShadowTwoSided(g, ro, rd, g.u_shadowMint, maxt, g.u_lightK[0])
        want = [_scalar_two_sided(g, ro[j], rd[j], g.u_shadowMint, maxt[j], g.u_lightK[0])
                for j in range(60)]  # fmt: skip
    else:
        got = S.softShadow(g, ro, rd, g.u_shadowMint, maxt, g.u_lightK[0])
        want = [_scalar_soft(g, ro[j], rd[j], g.u_shadowMint, maxt[j], g.u_lightK[0])
                for j in range(60)]  # fmt: skip
    assert 0 < np.mean(got == 0.0) < 1 or 0 < np.mean(got) < 1
    np.testing.assert_array_equal(got, np.asarray(want, F32))


def test_tiles_do_not_change_the_picture(monkeypatch):
    import sdfray.library as ref

    whole = render_reference(SCENE, 40, 30)
    monkeypatch.setattr(ref, "TILE_RAYS", 100)  # 2 rows per tile, 15 tiles
    np.testing.assert_array_equal(render_reference(SCENE, 40, 30), whole)


def test_every_view_renders():
    for view in VIEWS:
        img = render_reference(SCENE, 16, 9, view=view)
        assert img.shape == (9, 16, 3) and img.dtype == np.uint8


def test_quantize_rounds_like_rgba8():
    x = np.array([-1.0, 0.0, 0.5 / 255 - 1e-4, 0.5 / 255 + 1e-4, 0.5, 1.0, 2.0, np.nan], F32)
    assert quantize(x).tolist() == [0, 0, 0, 1, 128, 255, 255, 0]
    halves = (np.arange(255, dtype=F32) + F32(0.5)) / F32(255.0)  # ties go to even
    assert (quantize(halves) % 2 == 0).all()


def test_quantize_matches_the_gl_rgba8_store(gl):
    """The same floats written by imageStore into an RGBA8 image (the compute entry's output)."""
    src = """#version 430
    layout(local_size_x = 64) in;
    layout(rgba8, binding = 0) writeonly uniform highp image2D img;
    layout(std430, binding = 1) readonly buffer A { vec4 v[]; };
    void main() { int i = int(gl_GlobalInvocationID.x); imageStore(img, ivec2(i, 0), v[i]); }
    """
    rng = np.random.default_rng(0)
    k = rng.integers(0, 256, (1024, 4))
    x = ((k + rng.choice([0.5, 0.5 - 1e-4, 0.5 + 1e-4, 0.0, 0.3], k.shape)) / 255.0).astype(F32)
    x[:64] = rng.uniform(-1.0, 2.0, (64, 4))
    prog = gl.ctx.compute_shader(src)
    buf = gl.ctx.buffer(x.tobytes())
    tex = gl.ctx.texture((1024, 1), 4, dtype="f1")
    try:
        buf.bind_to_storage_buffer(1)
        tex.bind_to_image(0, read=False, write=True)
        prog.run(1024 // 64)
        gl.ctx.memory_barrier()
        stored = np.frombuffer(tex.read(), np.uint8).reshape(1024, 4)
    finally:
        buf.release()
        tex.release()
        prog.release()
    np.testing.assert_array_equal(stored, quantize(x))


# ---- Scene.distance and Scene.material_at ------------------------------------------------------


def test_distance_of_a_sphere_is_exact():
    scene = sr.Scene(sr.sphere(1.5).translate(x=1.0))
    d = scene.distance([[1.0, 0.0, 0.0], [1.0, 3.0, 4.0], [-0.5, 0.0, 0.0]])
    assert d.dtype == np.float32 and d.shape == (3,)
    np.testing.assert_allclose(d, [-1.5, 3.5, 0.0], atol=1e-6)


def test_distance_accepts_any_leading_shape():
    scene = sr.Scene(sr.box(2.0))
    assert scene.distance((0.0, 0.0, 0.0)).shape == ()
    assert float(scene.distance((0.0, 0.0, 0.0))) == -1.0
    grid = np.zeros((4, 5, 3))
    assert scene.distance(grid).shape == (4, 5)
    assert scene.material_at(grid).shape == (4, 5)
    big = np.zeros((70_000, 3), F32)  # more than one batch
    assert scene.distance(big).shape == (70_000,)


@pytest.mark.parametrize("bad", [np.zeros((4, 2)), np.zeros(()), [[1, 2, 3, 4]], "abc",
                                 [[1, "x", 3]]])  # fmt: skip
def test_distance_rejects_wrong_shapes(bad):
    scene = sr.Scene(sr.sphere())
    with pytest.raises(sr.SceneError, match="points"):
        scene.distance(bad)
    with pytest.raises(sr.SceneError, match="material_at"):
        scene.material_at(bad)


def test_material_at_names_the_nearest_material():
    red, blue = sr.Material(color="#ff0000"), sr.Material(color="#0000ff")
    scene = sr.Scene(
        sr.sphere(0.5).translate(x=-1).material(red)
        | sr.sphere(0.5).translate(x=1).material(blue)
        | sr.plane(y=-3)
    )
    ids = scene.material_at([[-1.0, 0.0, 0.0], [1.2, 0.0, 0.0], [0.0, -2.9, 0.0]])
    compiled = codegen.compile_sdf(scene.sdf)
    assert [compiled.materials[i] for i in ids] == [red, blue, sr.DEFAULT_MATERIAL]
    assert ids.dtype == np.int32


def test_params_take_the_scene_values():
    r = sr.Param("radius", 1.0, 0.1, 2.0)
    scene = sr.Scene(sr.sphere(r), param_values={"radius": 0.25})
    np.testing.assert_allclose(scene.distance([[1.0, 0.0, 0.0]]), [0.75], atol=1e-7)
    scene.set("params.radius", 0.5)
    np.testing.assert_allclose(scene.distance([[1.0, 0.0, 0.0]]), [0.5], atol=1e-7)


def test_numpy_backend_through_scene_render():
    img = SCENE.render(32, 18, backend="numpy")
    assert img.shape == (18, 32, 3) and img.dtype == np.uint8
    assert img.std() > 5  # a picture, not a flat colour


def test_a_long_union_chain_evaluates():
    """`a | b | c | ...` with 1500 shapes is a tree 1500 levels deep (codegen handles it too)."""
    shapes = sr.sphere(0.1)
    for i in range(1, 1500):
        shapes = shapes | sr.sphere(0.1).translate(x=0.3 * i)
    d = sr.Scene(shapes).distance([[0.3 * 1499, 0.5, 0.0], [-1.0, 0.0, 0.0]])
    # so many moved copies of one shape become an instance set: exact near a copy, and a lower
    # bound (never more than the truth) farther than its grid cell's bound
    np.testing.assert_allclose(d[0], 0.4, atol=1e-5)
    assert 0.0 < d[1] <= 0.9 + 1e-5


def test_both_getNormal_forms_give_the_same_bits():
    """codegen picks the inlined six taps or the loop (UNROLL_NORMALS); the sums are equal."""
    g = _g()
    p = np.random.default_rng(3).uniform(-2.0, 2.0, (500, 3)).astype(F32)
    g.UNROLL_NORMALS = 1
    unrolled = S.getNormal(g, p)
    g.UNROLL_NORMALS = 0
    np.testing.assert_array_equal(S.getNormal(g, p), unrolled)
