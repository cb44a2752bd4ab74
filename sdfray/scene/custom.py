"""Custom shapes: a distance function of the user's, in GLSL, with its NumPy twin.

    blob = sr.custom(glsl='''
    float sdBlob(vec3 p, float k) {
        return length(p) - 1.0 + k * sin(5.0 * p.x) * sin(5.0 * p.y) * sin(5.0 * p.z);
    }''', numpy=blob_np, params={"k": 0.1}, bound="lower")

The GLSL is compiled into every shader of the scene (after the library's primitives, so it may
call sdBox & co). Its last function taking (vec3, float, ...) is the shape; its float
parameters are `params`, in order, and become uniforms and sliders like any Param (a plain
number becomes a Param of the parameter's name). Before the shape is accepted, while the
scene loads:

1. the GLSL is compiled as GLSL 4.30 and as GLSL ES 3.00 (WebGL2) with glslangValidator
   (the GL driver's compiler when glslang is not installed), and a compiler error is reported
   at the user's line (the scene file's line where it can be found);
2. the twin is evaluated on random points: it must return one finite float per point, and a
   shape claimed ``bound="exact"`` must not change faster than the distance (1-Lipschitz);
3. the GLSL is evaluated at the same points on the GPU (the point-query compute shader) and
   the two must agree within TOLERANCE (skipped where no GL 4.3 context can be made: then the
   NumPy backend, which runs the twin, is all there is).
"""

from __future__ import annotations

import hashlib
import math
import re
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np

from .errors import SceneError, exception_text
from .params import Param, check_number
from .sdf import SDF, OpSpec, _register

#: the GLSL and its twin agree when |gl - numpy| <= TOLERANCE * (1 + |d|) at every point
TOLERANCE = 1e-4
#: random points the twin and the GLSL are compared at (in the ball of `radius`, or [-2, 2]^3)
CHECK_POINTS = 4096

_SIGNATURE = re.compile(
    r"\bfloat\s+([A-Za-z_]\w*)\s*\(\s*(?:in\s+)?(?:highp\s+)?vec3\s+\w+\s*"
    r"((?:,\s*(?:in\s+)?(?:highp\s+)?float\s+\w+\s*)*)\)\s*\{")
_FLOAT_PARAM = re.compile(r"float\s+(\w+)")
_BOUNDS = ("exact", "lower")

#: checks already passed, by a hash of everything they depend on (a live reload of an unchanged
#: shape does not compile it again)
_PASSED: set[str] = set()


def custom(glsl: str, numpy, params: dict | None = None, bound: str = "exact",
           radius: float | None = None) -> SDF:
    """A shape of your own: `glsl` defines ``float sdName(vec3 p, float a, ...)`` (helpers
    before it are allowed), `numpy` is its twin ``f(p, a, ...)`` on an (N, 3) float32 array
    returning N distances, `params` the float parameters by name in order (numbers or Params),
    `bound` "exact" or "lower" (what the distance is), `radius` a ball about the origin that
    holds the shape (None: unbounded; it cannot be instanced then)."""
    where = "custom"
    if not isinstance(glsl, str) or not glsl.strip():
        raise SceneError("glsl must be the GLSL source of a distance function", f"{where}.glsl")
    found = list(_SIGNATURE.finditer(glsl))
    if not found:
        raise SceneError("glsl defines no function `float sdName(vec3 p, float a, ...) {`",
                         f"{where}.glsl")
    name = found[-1].group(1)
    where = f"custom {name}"
    _check_name(name, where)
    names = _FLOAT_PARAM.findall(found[-1].group(2))
    params = dict(params or {})
    if list(params) != names:
        raise SceneError(f"params must name the function's float parameters in order: "
                         f"{names}, got {list(params)}", f"{where}.params")
    values = tuple(_as_param(k, v, f"{where}.params.{k}") for k, v in params.items())
    if not callable(numpy):
        raise SceneError(f"numpy must be a function f(p, {', '.join(['p', *names][1:]) or ''}) "
                         f"(the twin), got {type(numpy).__name__}", f"{where}.numpy")
    if bound not in _BOUNDS:
        raise SceneError(f"bound must be 'exact' or 'lower', got {bound!r}", f"{where}.bound")
    if radius is not None:
        radius = float(check_number(radius, f"{where}.radius", positive=True))
    node = SDF("custom", {"name": name, "glsl": glsl, "numpy": numpy, "values": values,
                         "bound": bound, "radius": radius})
    key = _check_key(node)
    if key not in _PASSED:
        _check_compiles(glsl, name, where, sys._getframe(1))
        _check_twin(node, where)
        _check_against_gl(node, where)
        _PASSED.add(key)
    return node


_register(OpSpec("custom", "custom", custom,
                 radius=lambda a: math.inf if a["radius"] is None else a["radius"]))


def _check_name(name: str, where: str) -> None:
    from ..library import TWINS

    if name in TWINS or name in ("main", "sceneSDF", "sceneMaterial", "surfaceOf") \
            or name.startswith(("u_", "prm_", "gl_")):  # fmt: skip
        raise SceneError(f"{name} is a name of the sdfray library; call the function "
                         "something else", where)


def _as_param(key, v, where) -> Param:
    if isinstance(v, Param):
        return v
    v = float(check_number(v, where))
    return Param(key, v, min(0.0, 2.0 * v), max(1.0, 2.0 * v))


def _check_key(node: SDF) -> str:
    a = node.args
    fn = a["numpy"]
    code = getattr(fn, "__code__", None)
    body = (code.co_code, repr(code.co_consts)) if code is not None else (id(fn),)
    text = repr((a["glsl"], body, [(p.name, p.value) for p in a["values"]], a["bound"],
                 a["radius"]))
    return hashlib.sha256(text.encode()).hexdigest()


def twin(node: SDF):
    """The NumPy twin of a custom node as the evaluator calls it: f(p, *values) -> float32."""
    fn = node.args["numpy"]

    def run(p, *values):
        d = np.asarray(fn(p, *values), dtype=np.float32)
        return np.broadcast_to(d, np.shape(p)[:-1]) if d.ndim == 0 else d.reshape(
            np.shape(p)[:-1])

    return run


def twins(sdf: SDF) -> dict:
    """{GLSL name: twin} of the custom shapes in a tree."""
    return {n.args["name"]: twin(n) for n in sdf.walk() if n.op == "custom"}


_DEFINITION = re.compile(r"^\s*(?:float|int|bool|void|[ib]?vec[234]|mat[234])\s+(\w+)\s*\(",
                         re.MULTILINE)


def glsl_of(sdf: SDF) -> str:
    """The GLSL of the custom shapes in a tree, each once (two different functions of one name
    are refused: a shader cannot hold both)."""
    sources: dict[str, str] = {}
    for n in sdf.walk():
        if n.op != "custom":
            continue
        old = sources.setdefault(n.args["name"], n.args["glsl"])
        if old != n.args["glsl"]:
            raise SceneError(f"two different custom shapes are named {n.args['name']}")
    defined: dict[str, str] = {}
    for name, text in sources.items():
        for fn in _DEFINITION.findall(re.sub(r"//[^\n]*", "", text)):
            other = defined.setdefault(fn, name)
            if other != name:
                raise SceneError(f"custom shapes {other} and {name} both define a function "
                                 f"{fn}; rename one")
    return "".join(f"\n// custom shape {name}\n{text.strip()}\n" for name, text in sources.items())


# ---- the checks -------------------------------------------------------------------------------

_TARGETS = (("GLSL 4.30", "#version 430\nlayout(local_size_x = 1) in;\n", "comp",
             "layout(std430, binding = 0) buffer Out { float result[]; };\n",
             "void main() {{ result[0] = {call}; }}\n"),
            ("GLSL ES 3.00", "#version 300 es\n", "frag", "out vec4 fragColor;\n",
             "void main() {{ fragColor = vec4({call}); }}\n"))


def _check_source(version_line: str, glsl: str, globals_: str, main: str) -> str:
    from .. import codegen

    library = "".join(codegen.library_source(n) for n in ("conventions", "primitives",
                                                           "operators", "shapes2d"))
    # `#line 1`: the compiler numbers the user's lines from 1, as they wrote them
    return (version_line + library + globals_ + "#line 1\n" + glsl.rstrip() + "\n"
            + "#line 100000\n" + main)


def _check_compiles(glsl: str, name: str, where: str, caller) -> None:
    nargs = len(_FLOAT_PARAM.findall(_SIGNATURE.findall(glsl)[-1][1]))
    call = f"{name}(vec3(0.25, 0.5, 0.75){', 0.5' * nargs})"
    exe = shutil.which("glslangValidator")
    for label, version, stage, globals_, main in _TARGETS:
        source = _check_source(version, glsl, globals_, main.format(call=call))
        if exe is not None:
            log = _glslang(exe, source, stage)
        elif stage == "comp":
            log = _driver_compile(source)
        else:
            continue  # no compiler for ES here: the browser's will say
        if log:
            raise SceneError(f"its GLSL does not compile as {label}: "
                             f"{_user_message(log, glsl, caller)}", where)


def _glslang(exe: str, source: str, stage: str) -> str | None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"custom.{stage}"
        path.write_text(source)
        res = subprocess.run([exe, "-S", stage, str(path)], capture_output=True, text=True,
                             timeout=60)
    if res.returncode == 0:
        return None
    lines = [ln.strip() for ln in (res.stdout + res.stderr).splitlines()
             if ln.strip().startswith("ERROR:") and "compilation terminated" not in ln
             and "compilation errors" not in ln]  # fmt: skip
    return lines[0] if lines else (res.stdout + res.stderr).strip()


def _driver_compile(source: str) -> str | None:
    from ..render.gl import GLUnavailable

    try:
        with _gl_renderer() as renderer:
            try:
                renderer.ctx.compute_shader(source).release()
            except Exception as e:
                errors = [ln for ln in str(e).splitlines() if "error" in ln.lower()]
                return errors[0] if errors else str(e)
    except GLUnavailable:
        return None
    return None


_ERROR_LINE = re.compile(r"^ERROR:\s*\d+:(\d+):\s*(.*)$|^\d+:(\d+)\(\d+\):\s*error\s*(.*)$")


def _user_message(log: str, glsl: str, caller) -> str:
    """The compiler's first error at the user's line: `scene.py:14 (line 3 of the GLSL)`."""
    m = _ERROR_LINE.match(log)
    if not m:
        return log
    line = int(m.group(1) or m.group(3))
    text = (m.group(2) or m.group(4) or "").strip()
    glsl_lines = glsl.splitlines()
    if not 1 <= line <= len(glsl_lines):
        return f"{text}"
    place = f"line {line} of the GLSL"
    in_file = _file_line(glsl_lines, line, caller)
    if in_file:
        place = f"{in_file} ({place})"
    return f"{place}: {text}"


def _file_line(glsl_lines: list[str], line: int, caller) -> str | None:
    """file:line of the GLSL's `line` in the file that called sr.custom, when the GLSL is a
    literal there: its first non-blank line is found at or after the call."""
    if caller is None:
        return None
    filename, call_line = caller.f_code.co_filename, caller.f_lineno
    try:
        file_lines = Path(filename).read_text().splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    first = next((i for i, s in enumerate(glsl_lines) if s.strip()), None)
    if first is None:
        return None
    for start in range(max(call_line - 1, 0), min(len(file_lines), call_line + 200)):
        if glsl_lines[first].strip() and glsl_lines[first].strip() in file_lines[start]:
            target = start + (line - 1 - first)
            if 0 <= target < len(file_lines) and \
                    file_lines[target].strip() == glsl_lines[line - 1].strip():  # fmt: skip
                return f"{Path(filename).name}:{target + 1}"
            return None
    return None


def _sample(node: SDF, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    r = node.args["radius"]
    half = 2.0 if r is None else 1.25 * r
    return rng.uniform(-half, half, (CHECK_POINTS, 3)).astype(np.float32)


def _twin_values(node: SDF, p: np.ndarray, where: str) -> np.ndarray:
    values = [np.float32(v.value) for v in node.args["values"]]
    try:
        d = np.asarray(node.args["numpy"](p, *values), dtype=np.float64)
    except Exception as e:  # the user's function: its failure is theirs, said in one line
        raise SceneError(f"its NumPy twin failed: {exception_text(e)}", where) from None
    if d.shape not in ((len(p),), (len(p), 1)):
        raise SceneError(f"its NumPy twin must return one distance per point, shape "
                         f"({len(p)},), got {d.shape}", where)
    d = d.reshape(-1)
    if not np.isfinite(d).all():
        raise SceneError("its NumPy twin returned a NaN or infinite distance", where)
    return d


def _check_twin(node: SDF, where: str) -> None:
    p = _sample(node)
    d = _twin_values(node, p, where)
    if node.args["bound"] != "exact":
        return
    rng = np.random.default_rng(1)
    step = 10.0 ** rng.uniform(-3.0, -1.0, (len(p), 1))
    direction = rng.normal(size=p.shape)
    q = (p + step * direction / np.linalg.norm(direction, axis=1, keepdims=True))
    q = q.astype(np.float32)
    dq = _twin_values(node, q, where)
    dist = np.linalg.norm(q.astype(np.float64) - p, axis=1)
    ratio = np.abs(dq - d) / dist
    worst = int(np.argmax(ratio))
    if ratio[worst] > 1.0 + 1e-2 + 2e-5 / dist[worst]:
        near = tuple(round(float(x), 3) for x in p[worst])
        raise SceneError(f"claims bound='exact' but its distance changes {ratio[worst]:.3g} "
                         f"times faster than the point moves near {near} "
                         "(a distance changes at most as fast); fix it or say bound='lower'",
                         where)


class _gl_renderer:
    """The shared GL renderer on the thread that made it; on another thread (scene files load
    on one) a context of its own, released after: a GL context belongs to one thread."""

    def __enter__(self):
        from ..render.gl import GLRenderer

        if threading.current_thread() is threading.main_thread():
            self.own = None
            return GLRenderer.shared()
        self.own = GLRenderer()
        return self.own

    def __exit__(self, *exc):
        if self.own is not None:
            self.own.ctx.release()


def _check_against_gl(node: SDF, where: str) -> None:
    from ..render.gl import GLUnavailable, ShaderBuildError
    from ..render.points import gl_scene_sdf
    from .scene import Scene

    p = _sample(node, seed=2)
    scene = Scene(node)
    try:
        with _gl_renderer() as renderer:
            if not renderer.has_compute:
                return
            gl = gl_scene_sdf(scene, p, renderer=renderer)[:, 0].astype(np.float64)
    except GLUnavailable:
        return
    except ShaderBuildError as e:  # compiled alone but not with the library around it
        first = next((ln for ln in str(e).splitlines() if "error" in ln.lower()), str(e))
        raise SceneError(f"its GLSL does not compile with sdfray's library: {first}",
                         where) from None
    d = _twin_values(node, p, where)
    err = np.abs(gl - d) / (1.0 + np.abs(d))
    worst = int(np.argmax(err))
    if not err[worst] <= TOLERANCE:
        raise SceneError(f"its GLSL and its NumPy twin disagree: {gl[worst]:.6g} (GLSL) and "
                         f"{d[worst]:.6g} (NumPy) at {tuple(round(float(x), 3) for x in p[worst])}"
                         f" ({int((err > TOLERANCE).sum())} of {len(p)} random points differ "
                         f"by more than {TOLERANCE:g})", where)
