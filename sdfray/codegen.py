"""Codegen: the scene tree -> GLSL `sceneSDF` and `sceneMaterial`, the material table, and the
uniform values. Pure strings and numbers: tested without GL.

The tree is walked once per "algebra": sceneSDF carries vec2(distance, material id) through
opUnion & co (cheap: it runs in every march step), sceneMaterial carries a Surface through
surfUnion & co (blended materials; it runs once per pixel). Same tree, same order, two types.
"""

from __future__ import annotations

import functools
import hashlib
import math
import re
from dataclasses import dataclass
from importlib import resources

import jinja2

from .scene.material import DEFAULT_MATERIAL, Material
from .scene.params import Param
from .scene.scene import VIEWS, Scene
from .scene.sdf import SDF, Scaled, deep_recursion

MAX_LIGHTS = 4
# Scenes with fewer primitives than this get getNormal's six sceneSDF calls inlined (fastest);
# larger ones get the loop form, so compile time grows with one copy of the scene, not six.
UNROLL_NORMALS_BELOW = 32


class ShaderComposeError(RuntimeError):
    """A bug in a template or the library (never a user mistake)."""


def glsl_float(x: float) -> str:
    """A float literal valid in GLSL 4.30 and GLSL ES 3.00, exact to float32."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"cannot write {x!r} as a GLSL literal")
    s = f"{x:.9g}"
    if "e" not in s and "." not in s:
        s += ".0"
    return s


def glsl_value(v) -> str:
    if isinstance(v, Param):
        return v.uniform
    if isinstance(v, Scaled):
        return f"({glsl_float(v.factor)} * {v.param.uniform})"
    if isinstance(v, (tuple, list)):
        if len(v) not in (2, 3, 4):
            raise ValueError(f"no GLSL vector of {len(v)} components")
        return f"vec{len(v)}({', '.join(glsl_value(c) for c in v)})"
    return glsl_float(v)


@dataclass(frozen=True)
class Algebra:
    """What one generated function carries through the tree."""

    type: str          # "vec2" or "Surface"
    prefix: str        # "op" or "surf": combination function prefix
    dist: str          # the distance field of a value: "x" or "d"

    def leaf(self, dist_expr: str, mat_id: int) -> str:
        if self.type == "vec2":
            return f"vec2({dist_expr}, {glsl_float(mat_id)})"
        return f"surfaceOf({dist_expr}, {mat_id})"

    def combine_fn(self, glsl: str) -> str:
        return self.prefix + glsl[2:] if self.prefix != "op" else glsl


SDF_ALGEBRA = Algebra("vec2", "op", "x")
SURFACE_ALGEBRA = Algebra("Surface", "surf", "d")


class _Emitter:
    def __init__(self, algebra: Algebra, materials: list[Material]):
        self.algebra = algebra
        self.materials = materials
        self.lines: list[str] = []
        self.count = 0

    def var(self, prefix: str) -> str:
        self.count += 1
        return f"{prefix}{self.count}"

    def material_id(self, m: Material) -> int:
        if m not in self.materials:
            self.materials.append(m)
        return self.materials.index(m)

    def emit(self, node: SDF, p: str, mat_id: int) -> str:
        spec = node.spec
        A = self.algebra
        if spec.kind == "primitive":
            args = ", ".join([p] + [glsl_value(v) for v in spec.pack(node.args)])
            out = self.var("d")
            self.lines.append(f"{A.type} {out} = {A.leaf(f'{spec.glsl}({args})', mat_id)};")
            return out
        if spec.kind == "material":
            return self.emit(node.children[0], p, self.material_id(node.args["material"]))
        if spec.kind == "combine":
            a = self.emit(node.children[0], p, mat_id)
            b = self.emit(node.children[1], p, mat_id)
            k = node.args["k"]
            out = self.var("d")
            if isinstance(k, Param) or k > 0.0:
                fn = A.combine_fn(spec.extra["smooth"])
                self.lines.append(f"{A.type} {out} = {fn}({a}, {b}, {glsl_value(k)});")
            else:
                self.lines.append(f"{A.type} {out} = {A.combine_fn(spec.glsl)}({a}, {b});")
            return out
        # domain operator: map the point, evaluate the child, correct the distance
        q = p
        if spec.point:
            point_fn = spec.point
            packed = spec.pack(node.args)
            if spec.extra.get("limited") and len(packed) > 1:
                point_fn = spec.extra["limited"]
            q = self.var("p")
            args = ", ".join([p] + [glsl_value(v) for v in packed])
            self.lines.append(f"vec3 {q} = {point_fn}({args});")
        child = self.emit(node.children[0], q, mat_id)
        if not spec.bound:
            return child
        out = self.var("d")
        bargs = [f"{child}.{A.dist}"] + ([p] if spec.bound_uses_p else [])
        bargs += [glsl_value(v) for v in spec.bound_pack(node.args)]
        self.lines.append(f"{A.type} {out} = {child};")
        self.lines.append(f"{out}.{A.dist} = {spec.bound}({', '.join(bargs)});")
        return out


def blends_materials(sdf: SDF) -> bool:
    """True when a smooth boolean mixes materials, so sceneMaterial must walk the tree."""
    return any(node.spec.kind == "combine" and (isinstance(node.args["k"], Param)
                                                or node.args["k"] > 0.0)
               for node in sdf.walk())


@dataclass(frozen=True)
class CompiledScene:
    """The generated GLSL of a scene tree and the tables its uniforms are filled from."""

    glsl: str
    materials: tuple[Material, ...]
    params: tuple[Param, ...]


def compile_sdf(sdf: SDF) -> CompiledScene:
    """Generate `sceneSDF(p)` -> vec2(distance, material id) and `sceneMaterial(p)` -> Surface."""
    materials = [DEFAULT_MATERIAL]
    sdf_em = _Emitter(SDF_ALGEBRA, materials)
    surf_em = _Emitter(SURFACE_ALGEBRA, materials)
    with deep_recursion():
        sdf_out = sdf_em.emit(sdf, "p", 0)
        if blends_materials(sdf):
            surf_out = surf_em.emit(sdf, "p", 0)
        else:   # hard booleans only: the material is the nearest side's, which sceneSDF knows
            surf_em.lines = ["vec2 d = sceneSDF(p);"]
            surf_out = "surfaceOf(d.x, int(d.y))"
    params = sdf.params()
    n = len(materials)
    primitives = sum(1 for node in sdf.walk() if node.spec.kind == "primitive")
    body = lambda lines: "".join(f"    {line}\n" for line in lines)  # noqa: E731
    glsl = (
        "// ---- generated by sdfray.codegen from the scene tree ----\n"
        f"#define MATERIAL_COUNT {n}\n"
        f"#define UNROLL_NORMALS {int(primitives < UNROLL_NORMALS_BELOW)}\n"
        f"uniform vec3 u_matColor[{n}];\n"
        f"uniform float u_matShininess[{n}];\n"
        f"uniform float u_matSpecular[{n}];\n"
        + "".join(f"uniform float {prm.uniform};  // Param {prm.name!r}\n" for prm in params)
        + "\nSurface surfaceOf(float d, int id) {\n"
        "    return Surface(d, u_matColor[id], u_matShininess[id], u_matSpecular[id], float(id));\n"
        "}\n\n"
        "vec2 sceneSDF(vec3 p) {\n" + body(sdf_em.lines) + f"    return {sdf_out};\n}}\n\n"
        "Surface sceneMaterial(vec3 p) {\n" + body(surf_em.lines) + f"    return {surf_out};\n}}\n"
    )
    return CompiledScene(glsl, tuple(materials), tuple(params))


# ---- composing whole shaders from the library files --------------------------------------

LIBRARY = ("conventions", "uniforms", "primitives", "operators", "{scene}", "march", "shading",
           "views")
ENTRIES = {"compute": ("430", "main_compute"), "fragment": ("430", "main_fragment"),
           "webgl": ("300 es", "main_fragment"), "points": ("430", "main_points")}

_env = jinja2.Environment(undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                          autoescape=False)
_TEMPLATE = _env.from_string(
    "#version {{ version }}\n"
    "{% for name, text in parts %}"
    "// ==== {{ name }} ====\n{{ text }}\n"
    "{% endfor %}"
)


@functools.cache
def library_source(name: str) -> str:
    """One file of the GLSL library (read once per process)."""
    try:
        return resources.files("sdfray.library").joinpath(f"{name}.glsl").read_text()
    except FileNotFoundError:
        raise ShaderComposeError(f"Cannot compose shader: no GLSL file {name}.glsl") from None


def compose(compiled: CompiledScene, entry: str = "compute",
            constants: dict | None = None) -> str:
    """The full shader source for an entry point: compute, fragment (GL 4.3) or webgl.

    `constants` bakes scalar uniforms into the program (`uniform float u_x;` becomes
    `const float u_x = 0.5;`): a specialised shader for one frame's settings, faster where the
    compiler can then unroll and fold (see README "Performance"); every knob is then fixed."""
    if entry not in ENTRIES:
        raise ShaderComposeError(f"Cannot compose shader: unknown entry {entry!r}")
    version, main = ENTRIES[entry]
    parts = [("scene", compiled.glsl) if n == "{scene}" else (n, library_source(n))
             for n in LIBRARY + (main,)]
    try:
        source = _TEMPLATE.render(version=version, parts=parts)
    except jinja2.UndefinedError as e:
        raise ShaderComposeError(f"Cannot compose shader: {e}") from None
    return bake_constants(source, constants) if constants else source


def bake_constants(source: str, constants: dict) -> str:
    """Turn the declarations of the named scalar uniforms into constants with these values."""
    def replace(match):
        kind, name = match.group(1), match.group(2)
        if name not in constants:
            return match.group(0)
        v = constants[name]
        literal = str(int(v)) if kind == "int" else glsl_float(v)
        return f"const {kind} {name} = {literal};"

    return _SCALAR_UNIFORM.sub(replace, source)


_SCALAR_UNIFORM = re.compile(r"^uniform (float|int) (\w+);", re.MULTILINE)


def scalar_uniforms(uniforms: dict) -> dict:
    """The scalar (float and int) entries of a uniform dict: what bake_constants can fix."""
    return {k: v for k, v in uniforms.items()
            if isinstance(v, (int, float)) and not isinstance(v, bool)}


def source_hash(source: str) -> str:
    return hashlib.sha256(source.encode()).hexdigest()[:16]


# ---- uniform values ----------------------------------------------------------------------

def scene_uniforms(scene: Scene, compiled: CompiledScene, width: int, height: int,
                   view: str = "beauty") -> dict:
    """Every uniform's value for one frame, by GLSL name."""
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r}")
    sh, cam, fog = scene.shading, scene.camera, scene.fog
    # the scene's own material values, slot 0 its default material (uniforms like the rest:
    # changing one recompiles nothing and shifts no id)
    materials = scene.materials()
    if len(materials) != len(compiled.materials):
        raise ShaderComposeError("the scene's materials do not match the compiled tree's")
    light_pos = [(0.0, 0.0, 0.0, 0.0)] * MAX_LIGHTS
    light_color = [(0.0, 0.0, 0.0)] * MAX_LIGHTS
    light_k = [sh.shadow_k] * MAX_LIGHTS
    for i, light in enumerate(scene.lights):
        if light.kind == "point":
            light_pos[i] = (*light.position, 1.0)
        else:
            light_pos[i] = (*light.direction, 0.0)
        light_color[i] = tuple(c * light.intensity for c in light.color)
        light_k[i] = sh.shadow_k if light.shadow_k is None else light.shadow_k
    u = {
        "u_resolution": (float(width), float(height)),
        "u_camPos": cam.position, "u_camTarget": cam.target, "u_camUp": cam.up,
        "u_fov": cam.fov,
        "u_maxSteps": sh.max_steps, "u_maxDist": sh.max_dist, "u_hitEps": sh.hit_eps,
        "u_lightCount": len(scene.lights), "u_lightPos": light_pos,
        "u_lightColor": light_color, "u_lightK": light_k, "u_ambient": scene.ambient,
        "u_normalEps": sh.normal_eps, "u_shadowSteps": sh.shadow_steps,
        "u_shadowMint": sh.shadow_mint, "u_shadowMaxDist": sh.shadow_maxt,
        "u_shadowMinStep": sh.shadow_min_step, "u_shadowMaxStep": sh.shadow_max_step,
        "u_shadowHitEps": sh.shadow_hit_eps, "u_aoSamples": sh.ao_samples,
        "u_aoStart": sh.ao_start, "u_aoStep": sh.ao_step, "u_aoDecay": sh.ao_decay,
        "u_aoStrength": sh.ao_strength,
        "u_fogDensity": fog.density, "u_fogColor": fog.color, "u_background": scene.background,
        "u_gamma": sh.gamma, "u_features": sh.features, "u_view": VIEWS.index(view),
        "u_depthMax": sh.depth_max,
        "u_matColor": [m.color for m in materials],
        "u_matShininess": [m.shininess for m in materials],
        "u_matSpecular": [m.specular for m in materials],
    }
    for prm in scene.params():
        u[prm.uniform] = prm.value
    return u
