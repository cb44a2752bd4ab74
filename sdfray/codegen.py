"""Codegen: the scene tree -> GLSL `sceneSDF` and `sceneMaterial`, the material table, and the
uniform values. Pure strings and numbers: tested without GL.

The tree is lowered once into a Program (sdfray.program) and printed here, one statement per
step: sceneSDF in the vec2(distance, material id) algebra, sceneMaterial in the Surface one.
The NumPy backend runs the same Program, so the two cannot drift apart.
"""

from __future__ import annotations

import functools
import hashlib
import math
import re
from dataclasses import dataclass, field, replace
from importlib import resources

import jinja2

from .grid import TEXTURE_SHIFT
from .program import Algebra, Function, Program, Slot, Step, check_shader_budget, lower
from .scene.custom import glsl_of as custom_glsl
from .scene.errors import SceneError
from .scene.instances import BLEND_MAX
from .scene.material import Material
from .scene.params import Param
from .scene.scene import Scene, Shading, declared_settings
from .scene.sdf import SDF, Scaled
from .scene.settings import MAX_LIGHTS, VIEW_MODES, VIEWS, feature_bits, glsl_type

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


#: the GLSL type of the steps whose type is the same in every algebra
_TYPED = {"point": "vec3", "point2": "vec2", "pair2": "vec2", "dist2": "float"}


def _statements(step: Step, algebra: Algebra) -> list[str]:
    """The GLSL statement(s) of one step of a Program."""
    T, out = algebra.type, step.out
    args = [a.name if isinstance(a, Slot) else glsl_value(a) for a in step.args]
    call = f"{step.fn}({', '.join(args)})"
    if step.kind == "leaf":
        if T == "vec2":
            return [f"vec2 {out} = vec2({call}, {glsl_float(step.material)});"]
        return [f"{T} {out} = surfaceOf({call}, {step.material});"]
    if step.kind in _TYPED:
        return [f"{_TYPED[step.kind]} {out} = {call};"]
    if step.kind == "instances" and T != "vec2":
        return [f"vec2 {out}v = {call};", f"{T} {out} = surfaceOf({out}v.x, int({out}v.y));"]
    if step.kind == "bound":  # structs and vectors are values: copy, then replace the distance
        child, dist = args[0], algebra.dist
        bound = f"{step.fn}({', '.join([f'{child}.{dist}', *args[1:]])})"
        return [f"{T} {out} = {child};", f"{out}.{dist} = {bound};"]
    return [f"{T} {out} = {call};"]


INSTANCE_SEARCH = """\
vec2 sceneInstances{j}(vec3 p) {{
    // the nearest copy: p's cell of the grid, then its candidates (sdfray/grid.py says why
    // the result is a lower bound everywhere and exact below the cell's bound). Outside the
    // grid's box, a coarse outer grid's (its cells follow); outside that every copy is at least
    // its padding farther than its box.
    vec3 lo = u_inst{j}Lo;
    float h = u_inst{j}Cell;
    ivec3 dims = u_inst{j}Dims;
    int first = 0;
    float inBox = boxDistance(p, u_inst{j}Lo, u_inst{j}Hi);
    float beyond = -1e30;  // outside the inner box: every copy is at least inBox + its padding
    if (inBox > 0.0) {{
        float outside = boxDistance(p, u_inst{j}OuterLo, u_inst{j}OuterHi);
        if (outside > 0.0) return vec2(outside + u_inst{j}OuterPad + u_inst{j}K, 0.0);
        lo = u_inst{j}OuterLo;
        h = u_inst{j}OuterCell;
        dims = u_inst{j}OuterDims;
        first = u_inst{j}OuterFirst;
        beyond = inBox + u_inst{j}Pad;
    }}
    ivec3 g = gridCoord(p, lo, h, dims);
    ivec4 cell = fetchCell(u_inst{j}Cells, first + g.x + dims.x * (g.y + dims.y * g.z));
    // the list is sorted by key = |x - c| - R from the cell's centre x, and a copy is at least
    // key - |p - x| from p: the first copy that cannot come within K of the best ends the
    // search (tol: rounding; K, the blend of a smooth set, is 0 for a hard one; a smooth set's
    // grid is of the balls grown by 3K, sdfray/grid.py)
    vec3 x = lo + (vec3(g) + 0.5) * h;
    float sep = length(p - x);
    float tol = 1e-5 * (abs(x.x) + abs(x.y) + abs(x.z) + h);
    float K = u_inst{j}K;
    // every copy not listed is at least the cell's bound + 3K from p, and near + 3K - |p - x|
    // (near: cell.w, from the centre)
    float bound = max(intBitsToFloat(cell.z), max(intBitsToFloat(cell.w) - sep, beyond) - tol);
    vec2 best = vec2(bound + 3.0 * K, 0.0);  // the nearest copy so far
    int bestSlot = 1 << 30;  // ties: the lower slot, whatever order the lists keep
{declare}    int end = cell.x + cell.y;
    for (int e = cell.x; e < end; e++) {{
        int slot = fetchCandidate(u_inst{j}List, e);
        vec4 a = fetchTexel(u_inst{j}Data, 2 * slot);
        float reach = a.w * u_inst{j}Radius;
        float key = length(x - a.xyz) - reach;
        if (key - sep > best.x + K + tol + 1e-5 * (abs(key) + abs(best.x))) break;
        float ball = length(p - a.xyz) - reach;
{candidate}    }}
{after}    return best;
}}
"""

#: a copy of any shape counts at least its ball's distance: one beyond the best cannot win
INSTANCE_SHAPE = """\
        if (ball <= best.x) {{
            vec4 b = fetchTexel(u_inst{j}Data, 2 * slot + 1);
            vec2 d = instanceShape{j}(instanceLocal(a, b, p));
            float dist = max(d.x * a.w, ball);
            if (dist < best.x || (dist == best.x && slot < bestSlot)) {{
                best = vec2(dist, b.w < 0.0 ? d.y : b.w);
                bestSlot = slot;
            }}
        }}
"""

#: a solid ball (sr.spheres) is its ball: no turn, no shape; the winner's material read once
INSTANCE_BALL = """\
        if (ball < best.x || (ball == best.x && slot < bestSlot)) {{
            best.x = ball;
            bestSlot = slot;
        }}
"""
INSTANCE_BALL_MATERIAL = """\
    if (bestSlot < (1 << 30)) {{
        float m = fetchTexel(u_inst{j}Data, 2 * bestSlot + 1).w;
        best.y = m < 0.0 ? instanceShape{j}(vec3(0.0)).y : m;
    }}
"""


#: smooth sets: the nearest copies within K of the nearest, kept for the fold
INSTANCE_BLEND_DECLARE = """\
    float window[INST_BLEND_MAX];
    for (int i = 0; i < INST_BLEND_MAX; i++) window[i] = 1e30;
"""
INSTANCE_BLEND_SHAPE = """\
        if (ball < best.x + K) {{
            vec4 b = fetchTexel(u_inst{j}Data, 2 * slot + 1);
            vec2 d = instanceShape{j}(instanceLocal(a, b, p));
            float dist = max(d.x * a.w, ball);
            if (dist < best.x + K) {{
                blendInsert(window, dist);
                if (dist < best.x || (dist == best.x && slot < bestSlot)) {{
                    best = vec2(dist, b.w < 0.0 ? d.y : b.w);
                    bestSlot = slot;
                }}
            }}
        }}
"""
INSTANCE_BLEND_BALL = """\
        if (ball < best.x + K) {{
            blendInsert(window, ball);
            if (ball < best.x || (ball == best.x && slot < bestSlot)) {{
                best.x = ball;
                bestSlot = slot;
            }}
        }}
"""
#: the fold. Where a copy not listed (at least bound + 3K away) could be within K of the
#: nearest, the field is at least bound: the nearest of all is then beyond bound + 2K, and a
#: fold of INST_BLEND_MAX lowers its minimum by less than 2K
INSTANCE_BLEND_AFTER = """\
    float field = blendFold(window, K);
    if (best.x + K > bound + 3.0 * K) field = min(field, bound);
    best.x = field;
"""


def instance_search(j: int, solid: bool, smooth: bool = False) -> str:
    """The GLSL of sceneInstances<j>: the generic search or the solid balls' one, for a hard
    union (the nearest copy) or a smooth one (the fold of the nearest few)."""
    if smooth:
        candidate = INSTANCE_BLEND_BALL if solid else INSTANCE_BLEND_SHAPE
        after = (INSTANCE_BALL_MATERIAL if solid else "") + INSTANCE_BLEND_AFTER
        declare = INSTANCE_BLEND_DECLARE
    else:
        candidate = INSTANCE_BALL if solid else INSTANCE_SHAPE
        after, declare = (INSTANCE_BALL_MATERIAL if solid else ""), ""
    return INSTANCE_SEARCH.format(j=j, candidate=candidate.format(j=j), after=after.format(j=j),
                                  declare=declare)


#: soft shadows: vec2(step, penumbra). The step is sceneInstances<j>'s distance (the same
#: lower bound: the nearest listed copy or the cell's bound); the penumbra is the nearest copy
#: found (an upper bound of the true distance) or an estimate, where the bound alone reads far
#: too low (k*h/t takes it for a near miss). In the inner grid a cell's list is searched past
#: the bound. An
#: empty cell (only where its bound is below the caller's limit, the distance from which on a
#: sample cannot darken the shadow: the empty cells' search is what costs) beside cells that
#: list copies (its bound is the margin) reads the first copy of each list (the nearest its
#: centre) of the 2 x 2 x 2 cells nearest p; farther out, or where they list none, the
#: penumbra is an estimate, the middle of the distances the bound allows. In the outer grid it
#: is the step (there the bound, of the distance to the copies' box, is close).
INSTANCE_SHADOW_SEARCH = """\
vec2 sceneInstancesShadow{j}(vec3 p, float limit) {{
    // the step as sceneInstances{j}(p).x, and the nearest copy found for the penumbra; an
    // empty cell looks for one only where its bound is below limit (a sample whose distance
    // is at least limit cannot darken the shadow: the caller's bound)
    vec3 lo = u_inst{j}Lo;
    float h = u_inst{j}Cell;
    ivec3 dims = u_inst{j}Dims;
    int first = 0;
    float inBox = boxDistance(p, u_inst{j}Lo, u_inst{j}Hi);
    float beyond = -1e30;
    if (inBox > 0.0) {{
        float outside = boxDistance(p, u_inst{j}OuterLo, u_inst{j}OuterHi);
        if (outside > 0.0) return vec2(outside + u_inst{j}OuterPad);
        lo = u_inst{j}OuterLo;
        h = u_inst{j}OuterCell;
        dims = u_inst{j}OuterDims;
        first = u_inst{j}OuterFirst;
        beyond = inBox + u_inst{j}Pad;
    }}
    ivec3 g = gridCoord(p, lo, h, dims);
    ivec4 cell = fetchCell(u_inst{j}Cells, first + g.x + dims.x * (g.y + dims.y * g.z));
    vec3 x = lo + (vec3(g) + 0.5) * h;
    float sep = length(p - x);
    float tol = 1e-5 * (abs(x.x) + abs(x.y) + abs(x.z) + h);
    float bound = max(intBitsToFloat(cell.z), max(intBitsToFloat(cell.w) - sep, beyond) - tol);
    // the nearest listed copy: in the inner grid searched past the bound; in the outer one
    // from it (there the bound, of the distance to the copies' box, is the nearer estimate)
    float found = first == 0 ? 1e30 : bound;
    int end = cell.x + cell.y;
    for (int e = cell.x; e < end; e++) {{
        int slot = fetchCandidate(u_inst{j}List, e);
        vec4 a = fetchTexel(u_inst{j}Data, 2 * slot);
        float reach = a.w * u_inst{j}Radius;
        float key = length(x - a.xyz) - reach;
        if (key - sep > found + tol + 1e-5 * (abs(key) + abs(found))) break;
        float ball = length(p - a.xyz) - reach;
{candidate}    }}
    float step = min(found, bound);  // sceneInstances{j}(p).x
    if (cell.y == 0 && first == 0 && bound < limit) {{  // an empty inner cell
        float ball = 1e30;
        vec4 a = vec4(0.0);
        int slot = -1;
        if (intBitsToFloat(cell.z) <= u_inst{j}Margin) {{
            // beside listing cells: the first copy of each list of the 2 x 2 x 2 cells nearest p
            ivec3 dir = ivec3(greaterThanEqual(p, x)) * 2 - 1;
            for (int i = 1; i < 8; i++) {{
                ivec3 n = g + dir * ivec3(i & 1, (i >> 1) & 1, i >> 2);
                if (any(lessThan(n, ivec3(0))) || any(greaterThanEqual(n, dims))) continue;
                ivec4 c = fetchCell(u_inst{j}Cells, n.x + dims.x * (n.y + dims.y * n.z));
                if (c.y == 0) continue;
                int s = fetchCandidate(u_inst{j}List, c.x);
                vec4 an = fetchTexel(u_inst{j}Data, 2 * s);
                float bn = length(p - an.xyz) - an.w * u_inst{j}Radius;
                if (bn < ball) {{
                    ball = bn;
                    a = an;
                    slot = s;
                }}
            }}
        }}
        // farther out, or none found: the first copy of the nearest cell that lists one (an
        // empty cell's start is that cell's), a copy's true distance rather than a guess
        // from the bound, so it moves with p and not in steps from cell to cell
        if (slot < 0) {{
            slot = fetchCandidate(u_inst{j}List, cell.x);
            a = fetchTexel(u_inst{j}Data, 2 * slot);
            ball = length(p - a.xyz) - a.w * u_inst{j}Radius;
        }}
{neighbour}    }}
    return vec2(step, found < 1e29 ? max(found, step) : step);
}}
"""

#: a copy of any shape: its distance where its ball could beat the nearest found so far
INSTANCE_SHADOW_SHAPE = """\
        if (ball < found) {{
            vec4 b = fetchTexel(u_inst{j}Data, 2 * slot + 1);
            found = min(found, max(instanceShape{j}(instanceLocal(a, b, p)).x * a.w, ball));
        }}
"""
INSTANCE_SHADOW_BALL = """\
        found = min(found, ball);
"""
#: the chosen copy's distance (one shape: the neighbours' nearest ball or the nearest list's)
INSTANCE_SHADOW_NEIGHBOUR_SHAPE = """\
        vec4 b = fetchTexel(u_inst{j}Data, 2 * slot + 1);
        found = max(instanceShape{j}(instanceLocal(a, b, p)).x * a.w, ball);
"""
INSTANCE_SHADOW_NEIGHBOUR_BALL = """\
        found = ball;
"""
#: smooth sets: the penumbra is the step (the fold of copies not searched is not known)
INSTANCE_SHADOW_SMOOTH = """\
vec2 sceneInstancesShadow{j}(vec3 p, float limit) {{
    return vec2(sceneInstances{j}(p).x);
}}
"""


def instance_shadow_search(j: int, solid: bool, smooth: bool = False) -> str:
    """The GLSL of sceneInstancesShadow<j>: vec2(step, penumbra) of set j for soft shadows."""
    if smooth:
        return INSTANCE_SHADOW_SMOOTH.format(j=j)
    candidate = INSTANCE_SHADOW_BALL if solid else INSTANCE_SHADOW_SHAPE
    neighbour = INSTANCE_SHADOW_NEIGHBOUR_BALL if solid else INSTANCE_SHADOW_NEIGHBOUR_SHAPE
    return INSTANCE_SHADOW_SEARCH.format(j=j, candidate=candidate.format(j=j),
                                         neighbour=neighbour.format(j=j))


def shadow_scene_glsl(program: Program) -> str:
    """sceneShadowSDF(p) -> vec2(step, penumbra) for the soft shadows: sceneSDF's distance
    twice where the scene has no instance set; else sceneSDF's steps, each instance set's
    value from sceneInstancesShadow<j>, and every step that reads one written a second time
    (name + "Pen") on the penumbra values, so the rest of the tree is evaluated once."""
    head = ("// soft shadows: vec2(step, penumbra); the step is sceneSDF's distance, a lower "
            "bound; where\n// the step is at least limit the penumbra may be the step\n"
            "vec2 sceneShadowSDF(vec3 p, float limit) {\n")
    if not program.instances:
        return head + "    return vec2(sceneSDF(p).x);\n}\n"
    function, lines, pen = program.sdf, [], set()
    for step in function.steps:
        if step.kind == "instances":
            j = step.fn[len("sceneInstances"):]
            lines += [f"vec2 {step.out}s = sceneInstancesShadow{j}(p, limit);",
                      f"vec2 {step.out} = vec2({step.out}s.x, 0.0);",
                      f"vec2 {step.out}Pen = vec2({step.out}s.y, 0.0);"]
            pen.add(step.out)
            continue
        lines += _statements(step, function.algebra)
        if any(isinstance(a, Slot) and a.name in pen for a in step.args):
            args = tuple(Slot(a.name + "Pen") if isinstance(a, Slot) and a.name in pen else a
                         for a in step.args)  # fmt: skip
            lines += _statements(replace(step, args=args, out=step.out + "Pen"),
                                 function.algebra)
            pen.add(step.out)
    result = function.result
    penumbra = f"{result}Pen" if result in pen else result
    return head + "".join(f"    {line}\n" for line in lines) \
        + f"    return vec2({result}.x, {penumbra}.x);\n}}\n"  # fmt: skip


def _instance_sets_glsl(program: Program) -> str:
    """Per instance set: its textures and uniforms, the copied shape, and the search."""
    if not program.instances:
        return ""
    out = []
    for s in program.instances:
        j = s.index
        out.append(
            f"uniform sampler2D u_inst{j}Data;    // instance set {j}: 2 texels per slot\n"
            f"uniform isampler2D u_inst{j}Cells;  // its grid: a texel per cell\n"
            f"uniform isampler2D u_inst{j}List;   // the cells' candidate slots\n"
            f"uniform vec3 u_inst{j}Lo;           // the grid's box\n"
            f"uniform vec3 u_inst{j}Hi;\n"
            f"uniform ivec3 u_inst{j}Dims;        // cells along x, y, z\n"
            f"uniform float u_inst{j}Cell;        // a cell's edge\n"
            f"uniform vec3 u_inst{j}OuterLo;      // the outer grid's box, shape, cell size\n"
            f"uniform vec3 u_inst{j}OuterHi;\n"
            f"uniform ivec3 u_inst{j}OuterDims;\n"
            f"uniform float u_inst{j}OuterCell;\n"
            f"uniform float u_inst{j}OuterPad;    // how far every copy is inside its box\n"
            f"uniform float u_inst{j}Pad;         // and inside the inner grid's box\n"
            f"uniform int u_inst{j}OuterFirst;    // its first cell in the cells texture\n"
            f"uniform float u_inst{j}Radius;      // a ball this large holds the shape\n"
            f"uniform float u_inst{j}K;           // the blend of a smooth set (0: hard)\n"
            f"uniform float u_inst{j}Margin;      // the bound of an empty cell beside a list\n\n"
            f"vec2 instanceShape{j}(vec3 p) {{\n{_body(s.shape)}}}\n\n"
            + instance_search(j, s.solid, s.k > 0.0) + "\n"
            + instance_shadow_search(j, s.solid, s.k > 0.0) + "\n")
    return "".join(out)


def _body(function: Function) -> str:
    lines = [line for step in function.steps for line in _statements(step, function.algebra)]
    return "".join(f"    {line}\n" for line in lines) + f"    return {function.result};\n"


@dataclass(frozen=True)
class CompiledScene:
    """The generated GLSL of a scene tree and the tables its uniforms are filled from."""

    glsl: str
    materials: tuple[Material, ...]
    params: tuple[Param, ...]
    program: Program = field(compare=False, repr=False)   # what the GLSL was printed from


def compile_sdf(sdf: SDF) -> CompiledScene:
    """Generate `sceneSDF(p)` -> vec2(distance, material id) and `sceneMaterial(p)` -> Surface:
    the scene tree's Program, printed."""
    program = lower(sdf)
    n = len(program.materials)
    if program.material is not None:
        material_body = _body(program.material)
    else:   # hard booleans only: the material is the nearest side's, which sceneSDF knows
        material_body = "    vec2 d = sceneSDF(p);\n    return surfaceOf(d.x, int(d.y));\n"
    glsl = (
        "// ---- generated by sdfray.codegen from the scene tree ----\n"
        f"#define UNROLL_NORMALS {int(program.primitives < UNROLL_NORMALS_BELOW)}\n"
        f"uniform vec3 u_matColor[{n}];\n"
        f"uniform float u_matShininess[{n}];\n"
        f"uniform float u_matSpecular[{n}];\n"
        + "".join(f"uniform float {prm.uniform};  // Param {prm.name!r}\n"
                  for prm in program.params)
        + custom_glsl(sdf)
        + "\nSurface surfaceOf(float d, int id) {\n"
        "    return Surface(d, u_matColor[id], u_matShininess[id], u_matSpecular[id], float(id));\n"
        "}\n\n"
        + _instance_sets_glsl(program)
        + "vec2 sceneSDF(vec3 p) {\n" + _body(program.sdf) + "}\n\n"
        + shadow_scene_glsl(program) + "\n"
        "Surface sceneMaterial(vec3 p) {\n" + material_body + "}\n"
    )
    return CompiledScene(glsl, program.materials, program.params, program)


# ---- composing whole shaders from the library files --------------------------------------

LIBRARY = ("conventions", "settings", "uniforms", "primitives", "operators", "shapes2d",
           "instances", "{scene}", "march", "shading", "montecarlo", "views", "outliers",
           "antialias")
#: entry point -> (GLSL version, the parts after the library)
ENTRIES = {"compute": ("430", ("pixel_list", "main_compute")),
           "fragment": ("430", ("main_fragment",)), "webgl": ("300 es", ("main_fragment",)),
           "points": ("430", ("main_points",)), "bricks": ("430", ("main_bricks",)),
           "reference": ("430", ("main_reference",))}
#: the outlier pass's pass 0 (render/gl.py): image work alone, no scene
OUTLIERS_PROGRAM = ("conventions", "settings", "uniforms", "outliers", "pixel_list",
                    "main_outliers")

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
    """One part of the GLSL library: a file (read once per process), or "settings", generated
    from the declared settings."""
    if name == "settings":
        return settings_glsl()
    try:
        return resources.files("sdfray").joinpath("library", f"{name}.glsl").read_text()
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
    check_shader_budget(compiled.program)   # a one-line refusal, not a GL compiler run out
    version, mains = ENTRIES[entry]
    parts = [("scene", compiled.glsl) if n == "{scene}" else (n, library_source(n))
             for n in LIBRARY + mains]
    source = _render(version, parts)
    return bake_constants(source, constants) if constants else source


def outliers_source() -> str:
    """The outlier pass's pass 0 program: the same for every scene."""
    return _render("430", [(n, library_source(n)) for n in OUTLIERS_PROGRAM])


def _render(version: str, parts: list) -> str:
    try:
        return _TEMPLATE.render(version=version, parts=parts)
    except jinja2.UndefinedError as e:
        raise ShaderComposeError(f"Cannot compose shader: {e}") from None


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


def settings_glsl() -> str:
    """The GLSL of what Python declares: MAX_LIGHTS, a FEATURE_<NAME> bit per toggle, a
    VIEW_<NAME> per view mode, and a uniform per declared knob (its setting path as comment)."""
    lines = ["// generated by sdfray.codegen from the declared settings, toggles and view modes",
             f"#define MAX_LIGHTS {MAX_LIGHTS}",
             f"#define INST_TEXTURE_SHIFT {TEXTURE_SHIFT}",  # instance textures: 2^n wide
             f"#define INST_BLEND_MAX {BLEND_MAX}"]  # copies blended at a point (smooth sets)
    lines += [f"#define FEATURE_{name.upper()} {bit}"
              for name, bit in feature_bits(Shading).items()]
    lines += [f"#define {v.define} {i}" for i, v in enumerate(VIEW_MODES)]
    lines += [f"uniform {glsl_type(f, s)} {s.uniform};  // {path}: {s.help or s.label}"
              for path, f, s, _ in declared_settings() if s.uniform]
    return "\n".join(lines) + "\n"


# ---- uniform values ----------------------------------------------------------------------

def scene_uniforms(scene: Scene, compiled: CompiledScene, width: int, height: int,
                   view: str = "beauty") -> dict:
    """Every uniform's value for one frame, by GLSL name."""
    if view not in VIEWS:
        raise ValueError(f"unknown view {view!r}")
    sh, cam = scene.shading, scene.camera
    # the scene's own material values, slot 0 its default material (uniforms like the rest:
    # changing one recompiles nothing and shifts no id)
    materials = scene.materials()
    if len(materials) != len(compiled.materials):
        raise ShaderComposeError("the scene's materials do not match the compiled tree's")
    light_pos = [(0.0, 0.0, 0.0, 0.0)] * MAX_LIGHTS
    light_color = [(0.0, 0.0, 0.0)] * MAX_LIGHTS
    light_k = [sh.shadow_k] * MAX_LIGHTS
    light_radius = [0.0] * MAX_LIGHTS   # lights[i].radius: the Monte Carlo reference's lights
    for i, light in enumerate(scene.lights):
        light_radius[i] = light.radius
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
        "u_lightCount": len(scene.lights), "u_lightPos": light_pos,
        "u_lightColor": light_color, "u_lightK": light_k, "u_lightRadius": light_radius,
        "u_features": sh.features, "u_view": VIEWS.index(view),
        "u_matColor": [m.color for m in materials],
        "u_matShininess": [m.shininess for m in materials],
        "u_matSpecular": [m.specular for m in materials],
    }
    for _, _, s, value in declared_settings(scene):
        if s.uniform:
            u[s.uniform] = value
    for prm in scene.params():
        u[prm.uniform] = prm.value
    u.update(instance_uniforms(compiled.program))
    return u


def require_no_instances(compiled: CompiledScene, what: str, why: str = "") -> None:
    """Instance data reaches the headless renderers and the browser (the viewer and the HTML
    export upload the textures); a shader on its own (Shadertoy, GLSL) cannot carry it. One
    clear line saying why, instead of a wrong picture."""
    if compiled.program.instances:
        raise SceneError(f"{what} cannot show instanced shapes{': ' + why if why else ''}; "
                         "export --html or render with `sdfray render` instead")


def instance_uniforms(program: Program) -> dict:
    """Each instance set's uniforms: its three textures' units (3j, 3j + 1, 3j + 2; the runtime
    binds the textures there), its grid's box, shape and cell size, and its shape's radius."""
    u = {}
    for s in program.instances:
        j, g = s.index, s.grid
        u.update({f"u_inst{j}Data": 3 * j, f"u_inst{j}Cells": 3 * j + 1,
                  f"u_inst{j}List": 3 * j + 2, f"u_inst{j}Lo": tuple(map(float, g.lo)),
                  f"u_inst{j}Hi": tuple(map(float, g.hi)), f"u_inst{j}Dims": g.dims,
                  f"u_inst{j}Cell": g.cell, f"u_inst{j}OuterLo": tuple(map(float, g.outer_lo)),
                  f"u_inst{j}OuterHi": tuple(map(float, g.outer_hi)),
                  f"u_inst{j}OuterDims": g.outer_dims, f"u_inst{j}OuterCell": g.outer_cell,
                  f"u_inst{j}OuterPad": g.outer_pad, f"u_inst{j}Pad": g.pad,
                  f"u_inst{j}OuterFirst": g.outer_first,
                  f"u_inst{j}Radius": s.radius, f"u_inst{j}K": s.k,
                  f"u_inst{j}Margin": g.margin})
    return u
