"""Time: values that depend on t (seconds), evaluated on the host once per frame.

Wherever a scene takes a number or a vector it also takes

- ``sr.Keyframes({0: 0.0, 2: 1.0}, ease="smooth")``: values at times, eased between them;
- ``sr.orbit(center, radius, height, period)``: a point circling a centre (lights, cameras);
- any callable ``lambda t: ...`` returning the number or vector;
- a vector with any of these as components: ``(lambda t: math.cos(t), 5, 2)``.

The scene keeps each animated value in ``Scene.animations`` (setting path -> Animation) and the
value at ``Scene.time`` in the field itself, so everything that reads a scene (codegen, the
viewer's panel, sheets) sees plain numbers. ``Scene.at(t)`` is the scene at time t: the same
shape tree (the same compiled program), other uniform values. Nothing recompiles per frame.

Keyframes and orbits are also written as GLSL expressions of t (the Shadertoy export) and as
JSON the browser evaluates (the viewer); a Python function is neither, so the export bakes it
into keyframes and the viewer asks the server for its values.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import traceback

from .errors import SceneError, exception_text

#: easing of a keyframe segment, x in 0..1 -> 0..1; the same formulas are in viewer.js and in
#: the GLSL the export writes (`_ease_glsl`)
EASES = {
    "linear": lambda x: x,
    "smooth": lambda x: x * x * (3.0 - 2.0 * x),   # smoothstep
    "ease_in": lambda x: x * x,
    "ease_out": lambda x: x * (2.0 - x),
    "step": lambda x: 1.0 if x >= 1.0 else 0.0,    # hold each value until the next key
}

#: samples per second when a Python function is baked into keyframes (Shadertoy export)
BAKE_RATE = 10


class Animation:
    """A value of t. Subclasses: Keyframes, Orbit, Function, Vector."""

    #: the natural length in seconds (last key, one period), or None (a function: unknown)
    duration: float | None = None

    def __call__(self, t: float):
        raise NotImplementedError

    def glsl(self, t: str) -> str | None:
        """A GLSL expression of the float expression `t`, or None where there is none."""
        return None

    def js(self) -> dict | None:
        """A description the viewer evaluates in the browser, or None (asked of the server)."""
        return None


def _number_or_vector(v, where: str):
    """A float or a tuple of floats (a '#rrggbb' colour becomes linear RGB)."""
    from .color import parse_color

    if isinstance(v, str):
        return parse_color(v, where)
    if isinstance(v, numbers.Real) and not isinstance(v, bool):
        return float(v)
    try:
        items = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        raise SceneError(f"expected a number or a vector, got {v!r}", where) from None
    if not 2 <= len(items) <= 4:
        raise SceneError(f"expected a number or a vector of 2 to 4 numbers, got {v!r}", where)
    return items


def _glsl_const(v) -> str:
    from ..codegen import glsl_float

    if isinstance(v, tuple):
        return f"vec{len(v)}({', '.join(glsl_float(x) for x in v)})"
    return glsl_float(v)


class Keyframes(Animation):
    """Values at times, eased between them: ``Keyframes({0: 0.0, 2: 1.0}, ease="smooth")``.

    Before the first key the value is the first key's, after the last the last key's. Values
    are numbers, vectors of 2-4 numbers or '#rrggbb' colours (all keys alike). `ease` is one of
    linear, smooth, ease_in, ease_out, step. With loop=True time wraps at the last key.
    """

    def __init__(self, keys, ease: str = "linear", *, loop: bool = False):
        items = list(keys.items()) if isinstance(keys, dict) else list(keys)
        if not items:
            raise SceneError("needs at least one key", "Keyframes")
        if ease not in EASES:
            raise SceneError(f"unknown ease {ease!r} (choose from {', '.join(EASES)})",
                             "Keyframes")
        try:
            pairs = sorted((float(t), v) for t, v in items)
        except (TypeError, ValueError):
            raise SceneError("keys must be times in seconds (numbers)", "Keyframes") from None
        times = [t for t, _ in pairs]
        if any(not math.isfinite(t) for t in times) or len(set(times)) != len(times):
            raise SceneError(f"key times must be finite and distinct, got {times}", "Keyframes")
        values = [_number_or_vector(v, f"Keyframes[{t:g}]") for t, v in pairs]
        shapes = {len(v) if isinstance(v, tuple) else 1 for v in values}
        if len(shapes) != 1:
            raise SceneError("every key must hold the same kind of value", "Keyframes")
        self.times, self.values, self.ease, self.loop = times, values, ease, bool(loop)
        self.duration = times[-1] if times[-1] > 0 else None

    def __repr__(self):
        keys = ", ".join(f"{t:g}: {v!r}" for t, v in zip(self.times, self.values))
        return f"Keyframes({{{keys}}}, ease={self.ease!r})"

    def _local(self, t: float) -> float:
        if self.loop and self.duration:
            return t % self.duration
        return t

    def __call__(self, t: float):
        t = self._local(float(t))
        ease = EASES[self.ease]
        # v0 + sum of each segment's change times its eased progress: one formula for Python,
        # the browser and GLSL (no search for the segment), exact at every key
        v0 = self.values[0]
        vec = isinstance(v0, tuple)
        acc = list(v0) if vec else [v0]
        for i in range(len(self.times) - 1):
            t0, t1 = self.times[i], self.times[i + 1]
            x = ease(min(max((t - t0) / (t1 - t0), 0.0), 1.0))
            a = self.values[i] if vec else (self.values[i],)
            b = self.values[i + 1] if vec else (self.values[i + 1],)
            for k in range(len(acc)):
                acc[k] += (b[k] - a[k]) * x
        return tuple(acc) if vec else acc[0]

    def glsl(self, t: str) -> str:
        from ..codegen import glsl_float

        if self.loop and self.duration:
            t = f"mod({t}, {glsl_float(self.duration)})"
        terms = [_glsl_const(self.values[0])]
        for i in range(len(self.times) - 1):
            a, b = self.values[i], self.values[i + 1]
            delta = tuple(y - x for x, y in zip(a, b)) if isinstance(a, tuple) else b - a
            if delta == 0.0 or (isinstance(delta, tuple) and not any(delta)):
                continue
            x = _ease_glsl(self.ease, t, self.times[i], self.times[i + 1])
            terms.append(f"{_glsl_const(delta)} * {x}")
        return "(" + " + ".join(terms) + ")"

    def js(self) -> dict:
        return {"kind": "keyframes", "times": self.times,
                "values": [list(v) if isinstance(v, tuple) else v for v in self.values],
                "ease": self.ease, "loop": self.loop}


def _ease_glsl(ease: str, t: str, t0: float, t1: float) -> str:
    from ..codegen import glsl_float

    a, b = glsl_float(t0), glsl_float(t1)
    if ease == "smooth":
        return f"smoothstep({a}, {b}, {t})"
    if ease == "step":
        return f"step({b}, {t})"
    x = f"clamp(({t} - {a}) / {glsl_float(t1 - t0)}, 0.0, 1.0)"
    if ease == "ease_in":
        return f"({x} * {x})"
    if ease == "ease_out":
        return f"({x} * (2.0 - {x}))"
    return x


class Orbit(Animation):
    """A point circling `center` at `radius`, `height` above it, once per `period` seconds.
    At t = 0 it is at angle `start` (degrees) from +z toward +x; counter-clockwise seen from
    above unless clockwise=True."""

    def __init__(self, center=(0.0, 0.0, 0.0), radius: float = 6.0, height: float = 1.0,
                 period: float = 4.0, start: float = 0.0, clockwise: bool = False):
        from .params import check_number, check_vector

        self.center = tuple(float(c) for c in check_vector(center, 3, "orbit.center"))
        self.radius = check_number(radius, "orbit.radius", nonnegative=True)
        self.height = check_number(height, "orbit.height")
        self.period = check_number(period, "orbit.period", positive=True)
        self.start = check_number(start, "orbit.start")
        self.clockwise = bool(clockwise)
        self.duration = self.period

    def __repr__(self):
        return (f"orbit(center={self.center}, radius={self.radius:g}, height={self.height:g}, "
                f"period={self.period:g})")

    @property
    def _rate(self) -> float:   # radians per second; counter-clockwise seen from +y
        return (-1.0 if self.clockwise else 1.0) * 2.0 * math.pi / self.period

    def __call__(self, t: float):
        a = math.radians(self.start) + self._rate * float(t)
        cx, cy, cz = self.center
        return (cx + self.radius * math.sin(a), cy + self.height, cz + self.radius * math.cos(a))

    def glsl(self, t: str) -> str:
        from ..codegen import glsl_float

        a = f"({glsl_float(math.radians(self.start))} + {glsl_float(self._rate)} * {t})"
        cx, cy, cz = self.center
        r = glsl_float(self.radius)
        return (f"vec3({glsl_float(cx)} + {r} * sin{a}, {glsl_float(cy + self.height)}, "
                f"{glsl_float(cz)} + {r} * cos{a})")

    def js(self) -> dict:
        return {"kind": "orbit", "center": list(self.center), "radius": self.radius,
                "height": self.height, "start": math.radians(self.start), "rate": self._rate}


class Function(Animation):
    """A plain Python function of t, called on the host once per frame."""

    def __init__(self, fn):
        self.fn = fn

    def __repr__(self):
        return f"Function({getattr(self.fn, '__qualname__', self.fn)!r})"

    def __call__(self, t: float):
        return self.fn(t)


class Vector(Animation):
    """A vector some of whose components are animated: ``(lambda t: cos(t), 5, 2)``."""

    def __init__(self, items):
        self.items = [as_animation(x) or float(x) for x in items]
        lengths = [a.duration for a in self.items if isinstance(a, Animation) and a.duration]
        self.duration = max(lengths) if lengths else None

    def __call__(self, t: float):
        out = []
        for x in self.items:
            v = x(t) if isinstance(x, Animation) else x
            if isinstance(v, tuple):
                raise ValueError(f"a component of a vector gave a vector {v!r}")
            out.append(v)
        return tuple(out)

    def glsl(self, t: str) -> str | None:
        from ..codegen import glsl_float

        parts = [x.glsl(t) if isinstance(x, Animation) else glsl_float(x) for x in self.items]
        if any(p is None for p in parts):
            return None
        return f"vec{len(parts)}({', '.join(parts)})"

    def js(self) -> dict | None:
        parts = [x.js() if isinstance(x, Animation) else x for x in self.items]
        if any(p is None for p in parts):
            return None
        return {"kind": "vector", "items": parts}


def is_animated(x) -> bool:
    """True for an Animation, a plain function, or a tuple/list holding one."""
    if isinstance(x, Animation):
        return True
    if isinstance(x, (tuple, list)):
        return any(is_animated(v) for v in x)
    return callable(x) and not isinstance(x, type) and not hasattr(x, "op")


def as_animation(x) -> Animation | None:
    """x as an Animation, or None when it does not depend on t."""
    if isinstance(x, Animation):
        return x
    if isinstance(x, (tuple, list)) and is_animated(x):
        return Vector(x)
    if is_animated(x):
        return Function(x)
    return None


def evaluate(anim: Animation, t: float, where: str):
    """anim(t), with a failure inside the user's function said in one line that names t, the
    setting and the line of the user's code."""
    try:
        value = anim(t)
    except SceneError as e:
        raise SceneError(f"at t={t:g} s: {e}", where) from None
    except Exception as e:
        line = _user_line(e)
        raise SceneError(f"at t={t:g} s: {exception_text(e)}",
                         f"{line}: {where}" if line else where) from None
    if isinstance(value, list):
        value = tuple(value)
    return value


def _user_line(exc: BaseException) -> str | None:
    """file:line of the innermost frame outside sdfray (the user's function), if any."""
    from pathlib import Path

    here = Path(__file__).resolve().parent.parent
    where = None
    for frame in traceback.extract_tb(exc.__traceback__):
        path = Path(frame.filename)
        if not frame.filename.startswith("<") and not path.resolve().is_relative_to(here):
            where = f"{path.name}:{frame.lineno}"
    return where


# ---- helpers for cameras and lights ----------------------------------------------------------

def orbit(center=(0.0, 0.0, 0.0), radius: float = 6.0, height: float = 1.0,
          period: float = 4.0, start: float = 0.0, clockwise: bool = False) -> Orbit:
    """A position circling `center` once per `period` seconds: ``PointLight(position=
    sr.orbit((0, 0, 0), radius=4, height=5, period=6))`` or a camera's position."""
    return Orbit(center, radius, height, period, start, clockwise)


def turntable(camera=None, *, target=None, radius=None, height=None, period: float = 8.0,
              clockwise: bool = False):
    """A Camera circling its target once per `period` seconds, starting where `camera` (default:
    the default camera) stands; `target`, `radius` (horizontal distance) and `height` (above the
    target) override what the camera gives."""
    from .camera import Camera
    from .params import check_number

    check_number(period, "turntable.period", positive=True)
    cam = Camera() if camera is None else camera
    tgt = tuple(float(c) for c in (cam.target if target is None else target))
    pos = tuple(float(c) for c in cam.position)
    dx, dz = pos[0] - tgt[0], pos[2] - tgt[2]
    r = math.hypot(dx, dz) if radius is None else radius
    h = pos[1] - tgt[1] if height is None else height
    start = math.degrees(math.atan2(dx, dz)) if r > 0 else 0.0
    return Camera(position=Orbit(tgt, r, h, period, start, clockwise), target=tgt, up=cam.up,
                  fov=cam.fov)


def camera_path(keys, ease: str = "smooth", *, up=(0.0, 1.0, 0.0), fov=45.0):
    """A Camera through keyframed positions and targets: ``camera_path({0: ((0, 1, 6), (0, 0,
    0)), 3: ((5, 2, 2), (0, 0.5, 0))})`` (time: (position, target))."""
    from .camera import Camera

    items = list(keys.items()) if isinstance(keys, dict) else list(keys)
    try:
        positions = {t: pt[0] for t, pt in items}
        targets = {t: pt[1] for t, pt in items}
    except (TypeError, IndexError):
        raise SceneError("each key must be time: (position, target)", "camera_path") from None
    return Camera(position=Keyframes(positions, ease), target=Keyframes(targets, ease), up=up,
                  fov=fov)


# ---- the scene's animation table ---------------------------------------------------------------

def _field_owners(scene):
    """(path prefix, object) of every dataclass of a scene whose fields may be animated."""
    yield "camera.", scene.camera
    for i, light in enumerate(scene.lights):
        yield f"lights[{i}].", light
    yield "fog.", scene.fog
    yield "shading.", scene.shading


_SCENE_FIELDS = ("ambient", "background", "time")


def collect(scene) -> None:
    """Move every animated value of the scene into ``scene.animations`` (path -> Animation)
    and put its value at ``scene.time`` in its place. A path set to None there was pinned by
    Scene.set: the tree's animation of it no longer applies."""
    table = scene.animations
    owners = list(_field_owners(scene)) + [("", scene)]
    for prefix, owner in owners:
        if not dataclasses.is_dataclass(owner):
            continue
        names = _SCENE_FIELDS if owner is scene else [f.name for f in dataclasses.fields(owner)]
        for name in names:
            anim = as_animation(getattr(owner, name, None))
            if anim is not None:
                table[prefix + name] = anim
    # a scene without a background shows the fog colour: it moves with it
    if scene.background is None and "fog.color" in table:
        table.setdefault("background", table["fog.color"])
    for prm in scene.sdf.params():   # Params of the shape tree: uniforms prm_<name>
        anim = getattr(prm, "animation", None)
        if anim is not None:
            table.setdefault(f"params.{prm.name}", anim)
    for i, m in enumerate(_tree_materials(scene)):
        for name, anim in getattr(m, "animations", ()):
            table.setdefault(f"materials[{i}].{name}", anim)
    _collect_instances(scene, table)
    if "time" in table:
        raise SceneError("is the clock itself and cannot be animated", "time")
    apply(scene, scene.time)


def _tree_materials(scene):
    if not any(True for _ in _material_nodes(scene.sdf)):
        return [scene.default_material]
    return scene.materials()


def _material_nodes(node):
    stack = [node]
    while stack:
        n = stack.pop()
        if n.op == "material":
            yield n
        stack.extend(n.children)


def tracks(scene) -> dict:
    """{path: Animation} of what moves (pinned paths left out)."""
    return {p: a for p, a in scene.animations.items() if a is not None}


def apply(scene, t: float) -> None:
    """Write every animated value at time t into the scene's fields (no validation here)."""
    moving = tracks(scene)
    if not moving:
        return
    owners = dict(_field_owners(scene))
    materials: dict[int, dict] = {}
    _apply_instances(scene, t, moving)
    for path, anim in moving.items():
        if path.startswith("instances["):
            continue
        value = evaluate(anim, t, path)
        if path.startswith("params."):
            scene.param_values[path[len("params."):]] = value
        elif path.startswith("materials["):
            index, name = path[len("materials["):].split("].")
            materials.setdefault(int(index), {})[name] = value
        elif path in _SCENE_FIELDS:
            setattr(scene, path, value)
        else:
            prefix, name = path.rsplit(".", 1)
            owner = owners.get(prefix + ".")
            if owner is None:
                raise SceneError("the scene has no such setting any more", path)
            setattr(owner, name, value)
    if materials:
        from .paths import _replace_material

        table = scene.materials()
        for index, values in materials.items():
            old = table[index]
            try:
                new = dataclasses.replace(old, **values)
            except SceneError as e:
                raise SceneError(f"at t={t:g} s: {str(e).split(': ', 1)[-1]}",
                                 f"materials[{index}]") from None
            object.__setattr__(new, "animations", getattr(old, "animations", ()))
            if new == old:
                continue
            if index == 0:
                scene.default_material = new
            else:
                scene.sdf = _replace_material(scene.sdf, old, new)


def duration(scene) -> float | None:
    """The scene's natural length: the longest keyframe track or orbit period (None when it
    has none, e.g. only Python functions)."""
    lengths = [a.duration for a in tracks(scene).values() if a.duration]
    return max(lengths) if lengths else None


# ---- animations as GLSL (the Shadertoy export) --------------------------------------------------

def bake(anim: Animation, length: float, rate: int = BAKE_RATE) -> Keyframes:
    """A Python function sampled into linear keyframes, `rate` keys per second over `length`."""
    n = max(1, math.ceil(length * rate))
    return Keyframes({i / rate: evaluate(anim, i / rate, "bake") for i in range(n + 1)})


def uniform_glsl(scene, uniforms: dict, length: float, t: str = "u_time"):
    """({uniform: GLSL expression of t} for every uniform an animation moves, [(path, 'code' or
    'baked')]). Keyframes and orbits are written as code; Python functions are baked into
    keyframes over `length` seconds. Array uniforms are written whole (vec4[4](...))."""
    from .scene import declared_settings
    from .settings import glsl_type

    moving = tracks(scene)
    how: list[tuple[str, str]] = []

    def expr(path, default):
        a = moving.get(path)
        if a is None:
            return None if default is None else _glsl_const(default)
        g = a.glsl(t)
        if g is None:
            g = bake(a, length).glsl(t)
            how.append((path, "baked"))
        else:
            how.append((path, "code"))
        return g

    out: dict[str, str] = {}
    elements: dict[str, dict[int, str]] = {}
    for name, uname in (("position", "u_camPos"), ("target", "u_camTarget"),
                        ("up", "u_camUp"), ("fov", "u_fov")):
        if f"camera.{name}" in moving:
            out[uname] = expr(f"camera.{name}", None)
    for i, light in enumerate(scene.lights):
        p = f"lights[{i}]"
        where = "position" if light.kind == "point" else "direction"
        if f"{p}.{where}" in moving:
            w = "1.0" if light.kind == "point" else "0.0"
            elements.setdefault("u_lightPos", {})[i] = f"vec4({expr(f'{p}.{where}', None)}, {w})"
        if f"{p}.color" in moving or f"{p}.intensity" in moving:
            elements.setdefault("u_lightColor", {})[i] = (
                f"({expr(f'{p}.color', light.color)} * {expr(f'{p}.intensity', light.intensity)})")
        k_path = f"{p}.shadow_k" if light.shadow_k is not None else "shading.shadow_k"
        if k_path in moving:
            elements.setdefault("u_lightK", {})[i] = expr(k_path, None)
        if f"{p}.radius" in moving and "u_lightRadius" in uniforms:
            elements.setdefault("u_lightRadius", {})[i] = expr(f"{p}.radius", None)
    for path in moving:
        if path.startswith("materials["):
            index, name = path[len("materials["):].split("].")
            uname = {"color": "u_matColor", "shininess": "u_matShininess",
                     "specular": "u_matSpecular"}[name]
            elements.setdefault(uname, {})[int(index)] = expr(path, None)
        elif path.startswith("params."):
            out[f"prm_{path[len('params.'):]}"] = expr(path, None)
    for path, f, s, _ in declared_settings(scene):
        if path in moving and s.uniform:
            e = expr(path, None)
            out[s.uniform] = f"int({e})" if glsl_type(f, s) == "int" else e
    for uname, items in elements.items():
        values = uniforms[uname]
        kind = {2: "vec2", 3: "vec3", 4: "vec4"}.get(
            len(values[0]) if isinstance(values[0], (tuple, list)) else 1, "float")
        parts = [items.get(j, _glsl_const(tuple(v) if isinstance(v, (tuple, list)) else v))
                 for j, v in enumerate(values)]
        out[uname] = f"{kind}[{len(values)}]({', '.join(parts)})"
    left = [p for p in moving if p not in {q for q, _ in how}]
    how += [(p, "not exported (stays at its value at t = 0)") for p in left]
    return out, how


# ---- animations in the viewer -------------------------------------------------------------------

def viewer_tracks(scene) -> dict:
    """What the viewer page needs to play the scene: {"duration": seconds or None, "tracks":
    [{"path", "anim"}]}. `anim` is the description viewer.js evaluates (keyframes, orbits and
    vectors of them); None for a Python function, whose values the page asks of the server
    ({"type": "time", "t": ...} -> `values_at`)."""
    return {"duration": duration(scene),
            "tracks": [{"path": p, "anim": a.js()} for p, a in tracks(scene).items()]}


def values_at(scene, t: float, only_streamed: bool = True) -> dict:
    """{path: value at t} of the scene's animated values (only those the page cannot compute
    itself, by default), as JSON-ready lists and numbers."""
    out = {}
    for path, anim in tracks(scene).items():
        if only_streamed and anim.js() is not None:
            continue
        v = evaluate(anim, t, path)
        out[path] = list(v) if isinstance(v, tuple) else v
    return out


# ---- instance arrays that move ----------------------------------------------------------------

def moving_instances(shape, arrays, **options):
    """Instances whose arrays are a function of t: ``arrays(t)`` returns the positions (N, 3),
    or a dict of ``positions``, ``rotations``, ``scales``, ``colors`` (sr.instances' names);
    `options` are sr.instances' other arguments (radius, inline, and arrays that stay). Each
    frame the copies are placed anew: new instance data (textures), the same shader while N
    stays on the same side of the inline threshold and the colours stay as many."""
    anim = as_animation(arrays)
    if anim is None:
        raise SceneError("expected a function of t returning the arrays", "moving_instances")
    return _instances_at(shape, anim, options, 0.0)


def _instances_at(shape, anim, options, t: float):
    from .instances import instances
    from .sdf import SDF

    value = evaluate(anim, t, "instances")
    arrays = value if isinstance(value, dict) else {"positions": value}
    node = instances(shape, **{**options, **arrays})
    return SDF(node.op, {**node.args, "animation": (anim, shape, options)}, node.children)


def _moving_instance_nodes(sdf) -> list:
    return [n for n in sdf.walk() if n.op == "instances" and "animation" in n.args]


def has_moving_instances(sdf) -> bool:
    return bool(_moving_instance_nodes(sdf))


def instance_digest(sdf) -> str:
    """What the moving instance arrays of a tree hold now (for a frame's key)."""
    return "".join(n.args["data"]._digest.hex()[:16] for n in _moving_instance_nodes(sdf))


def _collect_instances(scene, table) -> None:
    for k, node in enumerate(_moving_instance_nodes(scene.sdf)):
        table.setdefault(f"instances[{k}]", node.args["animation"][0])


def _apply_instances(scene, t: float, moving: dict) -> None:
    from .sdf import SDF, deep_recursion

    nodes = _moving_instance_nodes(scene.sdf)
    new = {}
    for k, node in enumerate(nodes):
        if f"instances[{k}]" in moving:
            anim, shape, options = node.args["animation"]
            new[id(node)] = _instances_at(shape, anim, options, t)
    if not new:
        return

    def swap(node):
        if id(node) in new:
            return new[id(node)]
        kids = tuple(swap(c) for c in node.children)
        if all(a is b for a, b in zip(kids, node.children)):
            return node
        return SDF(node.op, node.args, kids)

    with deep_recursion():
        scene.sdf = swap(scene.sdf)
