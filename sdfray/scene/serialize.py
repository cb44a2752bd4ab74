"""Scene <-> JSON, a versioned schema. Nodes are stored as the factory call that rebuilds them,
so loading validates exactly as building in Python does.

An instances node keeps its copied shape as its one child and its arrays inline as
``{"dtype": "float32", "shape": [N, 3], "base64": ...}`` (little-endian bytes, C order): a
million rows are a few tens of MB of text, written and read without a loop per row. A
hand-written file may give an array as plain JSON numbers instead. Either way the arrays go
through sr.instances, so a bad one gets the same one line as in Python.

Animated values are stored beside the values they take at the scene's time, under
"animations", by setting path (as `Scene.set` takes them): keyframes, orbits and vectors of
them are data; a Python function of t is code, and such a scene is refused with one line."""

from __future__ import annotations

import base64
import binascii
import dataclasses
import json
import math
import sys

import numpy as np

from .camera import Camera
from .errors import SceneError
from .light import LIGHT_TYPES
from .material import Material
from .params import FLOAT32_MAX, Param
from .sdf import OPS, SDF

SCHEMA = "sdfray.scene"
VERSION = 1


def _value_to_json(v):
    if isinstance(v, Param):
        return {"param": v.name, "value": v.value, "min": v.min, "max": v.max}
    if isinstance(v, Material):
        return dataclasses.asdict(v)
    if isinstance(v, tuple):
        return [_value_to_json(x) for x in v]
    return v


PARAM_KEYS = {"param", "value", "min", "max"}
NODE_KEYS = {"op", "args", "children"}


def _value_from_json(v, where):
    if isinstance(v, dict):
        if "param" in v:
            unknown = sorted(set(v) - PARAM_KEYS)
            if unknown:
                raise SceneError(f"unknown field {unknown[0]!r} of a Param (known: "
                                 f"{', '.join(sorted(PARAM_KEYS))})", where)
            try:
                return Param(v["param"], v["value"], v.get("min", 0.0), v.get("max", 1.0))
            except KeyError as e:
                raise SceneError(f"a Param needs {e.args[0]!r}", where) from None
            except SceneError as e:   # Param's own message names the Param, not the field
                raise SceneError(str(e), where) from None
        raise SceneError(f"unexpected object {_clip(v)} (a value is a number, a list of "
                         f"numbers or a Param {{\"param\": name, \"value\": ...}})", where)
    if isinstance(v, list):
        return tuple(_value_from_json(x, f"{where}[{i}]") for i, x in enumerate(v))
    return v


def _clip(v, limit: int = 60) -> str:
    """A JSON value as a message quotes it: short."""
    text = json.dumps(v) if not isinstance(v, str) else repr(v)
    return text if len(text) <= limit else text[:limit] + "..."


def _check_node_shape(d, where: str) -> None:
    """SceneError unless `d` looks like {"op": "name", "args": {...}, "children": [...]}."""
    if not isinstance(d, dict) or "op" not in d:
        raise SceneError(f'expected a node {{"op": ..., "args": {{...}}}}, got {_clip(d)}', where)
    unknown = sorted(set(d) - NODE_KEYS)
    if unknown:
        raise SceneError(f"unknown field {unknown[0]!r} (a node has op, args, children)", where)
    if not isinstance(d["op"], str):
        raise SceneError(f"expected the name of an operation, got {_clip(d['op'])}",
                         f"{where}.op")
    spec = _spec_of(d["op"])
    if spec is None or spec.kind in ("method", "custom"):
        raise SceneError(f"unknown operation {_clip(d['op'])}", where)
    if not isinstance(d.get("args", {}), dict):
        raise SceneError(f"args must be an object, got {_clip(d['args'])}", where)
    if not isinstance(d.get("children", []), list):
        raise SceneError(f"expected a list of nodes, got {_clip(d['children'])}",
                         f"{where}.children")


def node_from_json(d, where="sdf") -> SDF:
    """The node tree of a JSON document, built children first. A loop with its own stack, not
    recursion: the depth of a tree is limited by memory, not by Python's call depth."""
    stack = [(d, where, False)]
    built: list[SDF] = []   # finished nodes, in the order their parents take them
    while stack:
        node, path, children_done = stack.pop()
        if not children_done:
            _check_node_shape(node, path)
            stack.append((node, path, True))
            kids = node.get("children", [])
            for i in reversed(range(len(kids))):
                stack.append((kids[i], f"{path}.children[{i}]", False))
            continue
        n_kids = len(node.get("children", []))
        kids = built[len(built) - n_kids:] if n_kids else []
        del built[len(built) - n_kids:]
        built.append(_build_node(node, kids, path))
    return built[0]


def _spec_of(op: str):
    """The operation a node's "op" names: "2d.circle" is the 2D shapes' (shapes2d.OPS2)."""
    from .shapes2d import OPS2

    return OPS2.get(op[3:]) if op.startswith("2d.") else OPS.get(op)


def _build_node(d: dict, kids: list, where: str) -> SDF:
    spec = _spec_of(d["op"])
    expected = {"primitive": 0, "domain": 1, "material": 1, "combine": 2, "instances": 1,
                "sweep": 2 if d["op"] == "extrude_to" else 1}[spec.kind]
    if len(kids) != expected:
        raise SceneError(f"{d['op']} takes {expected} children, got {len(kids)}", where)
    if spec.kind == "instances":
        args = _instances_args(d.get("args", {}), where)
        try:
            node = _call(d["op"], spec, kids, args, where)
        except SceneError as e:   # "instances.shape" is the node's child in the document
            if e.where != f"{where}.shape":
                raise
            raise SceneError(str(e)[len(e.where) + 2:], f"{where}.children[0]") from None
        return _keep_unit_rotations(node, args)
    args = {k: _value_from_json(v, f"{where}.{k}") for k, v in d.get("args", {}).items()}
    return _call(d["op"], spec, kids, args, where)


def _call(op: str, spec, kids: list, args: dict, where: str) -> SDF:
    """spec.factory(*kids, **args), its SceneErrors named by the JSON path."""
    try:
        return spec.factory(*kids, **args)
    except TypeError as e:   # an argument the factory does not take, or one missing
        raise SceneError(f"{op}: {e}", where) from None
    except SceneError as e:   # the factory names "sphere.radius": the JSON path is more use
        field = (e.where or "").partition(".")[2]
        message = str(e)[len(e.where) + 2:] if e.where else str(e)
        raise SceneError(message, f"{where}.{field}" if field else where) from None


#: the arrays of an instances node, and its other arguments
INSTANCE_ARRAYS = ("positions", "rotations", "scales", "colors")
INSTANCE_KEYS = INSTANCE_ARRAYS + ("radius", "inline", "k")
ARRAY_KEYS = {"dtype", "shape", "base64"}


def encode_array(a: np.ndarray) -> dict:
    """{"dtype", "shape", "base64"} of a float32 array: its little-endian bytes, C order."""
    a = np.ascontiguousarray(a, dtype="<f4")
    return {"dtype": "float32", "shape": list(a.shape),
            "base64": base64.b64encode(a.tobytes()).decode("ascii")}


def decode_array(v, where: str) -> np.ndarray:
    """The float32 array of {"dtype", "shape", "base64"}, or SceneError naming what is wrong.
    Only its form is checked here (sr.instances checks the values: finite, in range, rows)."""
    unknown = sorted(set(v) - ARRAY_KEYS)
    if unknown:
        raise SceneError(f"unknown field {unknown[0]!r} of an array (known: "
                         f"{', '.join(sorted(ARRAY_KEYS))})", where)
    missing = sorted(ARRAY_KEYS - set(v))
    if missing:
        raise SceneError(f'an array needs {missing[0]!r} ({{"dtype": "float32", "shape": '
                         f'[N, 3], "base64": ...}})', where)
    if v["dtype"] != "float32":
        raise SceneError(f'dtype must be "float32" (little-endian), got {_clip(v["dtype"])}',
                         f"{where}.dtype")
    shape = v["shape"]
    if (not isinstance(shape, list) or len(shape) not in (1, 2)
            or not all(type(x) is int and x >= 0 for x in shape)):
        raise SceneError(f"expected [rows] or [rows, columns] (whole numbers >= 0), got "
                         f"{_clip(shape)}", f"{where}.shape")
    if not isinstance(v["base64"], str):
        raise SceneError(f"expected a base64 string, got {_clip(v['base64'])}",
                         f"{where}.base64")
    try:
        raw = base64.b64decode(v["base64"], validate=True)
    except (binascii.Error, ValueError):   # a stray character, bad padding, non-ASCII text
        raise SceneError("is not valid base64", f"{where}.base64") from None
    count = math.prod(shape)
    if len(raw) != 4 * count:
        raise SceneError(f"holds {len(raw)} bytes, but shape {shape} of float32 needs "
                         f"{4 * count}", where)
    return np.frombuffer(raw, dtype="<f4").reshape(shape)


def _instances_args(args: dict, where: str) -> dict:
    """sr.instances' keywords from an instances node's JSON args."""
    unknown = sorted(set(args) - set(INSTANCE_KEYS))
    if unknown:
        raise SceneError(f"unknown field {unknown[0]!r} of instances (known: "
                         f"{', '.join(INSTANCE_KEYS)})", where)
    if "positions" not in args:
        raise SceneError('instances needs "positions" (an array of shape [N, 3])', where)
    inline = args.get("inline")
    if inline is not None and not isinstance(inline, bool):   # 1 == True would pass sr.instances
        raise SceneError(f"must be null, true or false, got {_clip(inline)}", f"{where}.inline")
    out = {}
    for k, v in args.items():
        if k in INSTANCE_ARRAYS and isinstance(v, dict) and "param" not in v:
            out[k] = decode_array(v, f"{where}.{k}")
        else:
            out[k] = _value_from_json(v, f"{where}.{k}")
    return out


def _keep_unit_rotations(node: SDF, args: dict) -> SDF:
    """The node with the file's own quaternions where they are unit already: sr.instances
    normalizes them again in float64, which can move the last bit of a float32 that was
    normalized when saved, and a saved scene must load as the same arrays."""
    from .instances import InstanceData

    given, data = args.get("rotations"), node.args["data"]
    if not isinstance(given, np.ndarray) or data.rotations is None:
        return node
    if np.array_equal(given, data.rotations) or np.abs(given - data.rotations).max() > 1e-6:
        return node
    data = InstanceData(data.positions, data.scales, np.ascontiguousarray(given, np.float32),
                        data.colors)
    return SDF(node.op, {**node.args, "data": data}, node.children)


def check_numbers(doc, where: str = "") -> None:
    """SceneError naming the JSON path of the first number that no float32 holds (an integer
    of hundreds of digits, 1e39): a shader would get inf for it. A loop, not recursion."""
    stack = [(doc, where)]
    while stack:
        v, path = stack.pop()
        if isinstance(v, dict):   # a node's args are named as the node's: sdf.radius
            node = "op" in v and path.startswith("sdf")
            stack.extend((x, path if node and k == "args" else f"{path}.{k}" if path else str(k))
                         for k, x in v.items())
        elif isinstance(v, list):
            stack.extend((x, f"{path}[{i}]") for i, x in enumerate(v))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            try:
                big = abs(float(v)) > FLOAT32_MAX
            except OverflowError:   # an int beyond any float
                big = True
            if big:
                raise SceneError(f"{_clip(v, 24)} is beyond float32 (at most {FLOAT32_MAX:.3g})",
                                 path or "value")


def _node_dict(node: SDF) -> dict:
    if node.op == "instances" and "animation" in node.args:  # arrays from a Python function
        raise SceneError("scenes with moving instances cannot be saved as JSON (their arrays "
                         "come from a Python function of t; keep them in a .py scene file)",
                         "sdf")
    if node.op == "instances":
        data = node.args["data"]
        args = {k: encode_array(getattr(data, k)) for k in INSTANCE_ARRAYS
                if getattr(data, k) is not None}
        args.update(radius=float(node.args["radius"]), inline=node.args["inline"])
        if node.args.get("k", 0.0) > 0.0:  # a smooth set
            args["k"] = float(node.args["k"])
        return {"op": "instances", "args": args}
    if node.op == "custom":  # its NumPy twin is Python code
        raise SceneError("scenes with custom shapes cannot be saved as JSON (keep them in a "
                         ".py scene file)", "sdf")
    out = {"op": ("2d." if node.dim == 2 else "") + node.op}
    if node.op == "material":
        out["args"] = dataclasses.asdict(node.args["material"])
    else:
        out["args"] = {k: _value_to_json(v) for k, v in node.args.items()}
    return out


def node_to_json(root: SDF) -> dict:
    """{"op", "args", "children"} for the tree under `root`; a loop, not recursion."""
    top = _node_dict(root)
    stack = [(root, top)]
    while stack:
        node, out = stack.pop()
        if node.children:
            out["children"] = [_node_dict(c) for c in node.children]
            stack.extend(zip(node.children, out["children"]))
    return top


def animation_to_json(anim, path: str):
    """A Keyframes, Orbit or Vector of them as data; SceneError for a function of t."""
    from .animation import Keyframes, Orbit, Vector

    if isinstance(anim, Keyframes):
        return {"keyframes": {"times": list(anim.times),
                              "values": [list(v) if isinstance(v, tuple) else v
                                         for v in anim.values],
                              "ease": anim.ease, "loop": anim.loop}}
    if isinstance(anim, Orbit):
        return {"orbit": {"center": list(anim.center), "radius": anim.radius,
                          "height": anim.height, "period": anim.period, "start": anim.start,
                          "clockwise": anim.clockwise}}
    if isinstance(anim, Vector):
        return {"vector": [animation_to_json(x, path) if not isinstance(x, float) else x
                           for x in anim.items]}
    raise SceneError("is a Python function of t, which a JSON scene cannot hold (use "
                     "sr.Keyframes or sr.orbit, or keep the scene in a .py file)", path)


def animation_from_json(d, path: str):
    """animation_to_json's inverse, each part checked as the Python call checks it."""
    from .animation import Keyframes, Orbit, Vector

    if isinstance(d, dict) and len(d) == 1 and "keyframes" in d:
        k = d["keyframes"]
        if not isinstance(k, dict) or set(k) - {"times", "values", "ease", "loop"} or \
                not isinstance(k.get("times"), list) or not isinstance(k.get("values"), list) \
                or len(k["times"]) != len(k["values"]):
            raise SceneError('expected {"times": [...], "values": [...], "ease": ..., '
                             '"loop": ...} with as many values as times', f"{path}.keyframes")
        values = [tuple(v) if isinstance(v, list) else v for v in k["values"]]
        try:
            return Keyframes(list(zip(k["times"], values)), k.get("ease", "linear"),
                             loop=bool(k.get("loop", False)))
        except SceneError as e:
            raise SceneError(str(e), f"{path}.keyframes") from None
    if isinstance(d, dict) and len(d) == 1 and "orbit" in d:
        o, names = d["orbit"], ("center", "radius", "height", "period", "start", "clockwise")
        if not isinstance(o, dict) or set(o) - set(names):
            raise SceneError(f"expected an object of {', '.join(names)}", f"{path}.orbit")
        try:
            return Orbit(**o)
        except SceneError as e:
            raise SceneError(str(e), f"{path}.orbit") from None
    if isinstance(d, dict) and len(d) == 1 and "vector" in d and isinstance(d["vector"], list):
        items = [x if isinstance(x, (int, float)) and not isinstance(x, bool)
                 else animation_from_json(x, f"{path}.vector[{i}]")
                 for i, x in enumerate(d["vector"])]
        return Vector(items)
    raise SceneError(f'expected {{"keyframes": ...}}, {{"orbit": ...}} or {{"vector": [...]}}, '
                     f"got {_clip(d)}", path)


def scene_to_dict(scene) -> dict:
    from .animation import tracks

    moving = {path: animation_to_json(anim, f"animations.{path}")
              for path, anim in tracks(scene).items()
              if not path.startswith("instances[")}   # the tree refuses those, in its words
    return {
        "schema": SCHEMA,
        "version": VERSION,
        "sdf": node_to_json(scene.sdf),
        "camera": dataclasses.asdict(scene.camera),
        "lights": [{"type": light.kind, **dataclasses.asdict(light)} for light in scene.lights],
        "fog": dataclasses.asdict(scene.fog),
        "shading": dataclasses.asdict(scene.shading),
        "ambient": list(scene.ambient),
        "background": list(scene.background),
        "params": dict(scene.param_values),
        "default_material": dataclasses.asdict(scene.default_material),
        **({"time": scene.time, "animations": moving} if moving else {}),
    }


def scene_to_json(scene) -> str:
    try:
        return json.dumps(scene_to_dict(scene), indent=2)
    except RecursionError:   # the json module writes nested objects by recursion
        raise SceneError("the shape tree is too deep to write as JSON (keep it in a .py scene "
                         "file)", "sdf") from None


def check_fields(cls, d, where) -> None:
    """SceneError unless `d` is an object whose keys are all fields of the dataclass `cls`."""
    if not isinstance(d, dict):
        raise SceneError("expected an object", where)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(d) - names)
    if unknown:
        raise SceneError(f"unknown field {unknown[0]!r} (known: {', '.join(sorted(names))})", where)


def _build(cls, d, where):
    check_fields(cls, d, where)
    try:
        return cls(**d)
    except SceneError as e:   # "light.position": the document's path is lights[0].position
        field = (e.where or "").partition(".")[2]
        if not field or e.where.startswith(where):
            raise
        raise SceneError(str(e)[len(e.where) + 2:], f"{where}.{field}") from None


#: the fields of a scene document
SCENE_KEYS = ("schema", "version", "sdf", "camera", "lights", "fog", "shading", "ambient",
              "background", "params", "default_material", "time", "animations")


def scene_from_dict(d):
    from .scene import Fog, Scene, Shading

    if not isinstance(d, dict) or d.get("schema") != SCHEMA:
        raise SceneError(f'not an sdfray scene (expected "schema": "{SCHEMA}")', "schema")
    unknown = sorted(set(d) - set(SCENE_KEYS))
    if unknown:
        raise SceneError(f"unknown field (known: {', '.join(SCENE_KEYS)})", unknown[0][:60])
    version = d.get("version")
    if type(version) is not int or version != VERSION:   # true == 1 in Python: not a version
        raise SceneError(f"scene version {_clip(version)} is not supported (this sdfray reads "
                         f"version {VERSION})", "version")
    if "sdf" not in d:
        raise SceneError('a scene needs its shape: "sdf": {"op": ..., "args": {...}}', "sdf")
    check_numbers(d)
    lights = []
    if not isinstance(d.get("lights", []), list):
        raise SceneError(f"expected a list of lights, got {_clip(d['lights'])}", "lights")
    for i, ld in enumerate(d.get("lights", [])):
        if not isinstance(ld, dict):
            raise SceneError(f"expected a light object, got {_clip(ld)}", f"lights[{i}]")
        ld = dict(ld)
        kind = ld.pop("type", None)
        cls = LIGHT_TYPES.get(kind) if isinstance(kind, str) else None
        if cls is None:
            raise SceneError(f"type must be one of {', '.join(LIGHT_TYPES)}, got "
                             f"{_clip(kind)}", f"lights[{i}]")
        lights.append(_build(cls, ld, f"lights[{i}]"))
    if "lights" not in d:  # as in Python: Scene(sdf) has one default point light
        lights = [LIGHT_TYPES["point"]()]
    params = d.get("params", {})
    if not isinstance(params, dict):
        raise SceneError('expected an object {"name": value, ...}', "params")
    scene = Scene(
        node_from_json(d.get("sdf")),
        camera=_build(Camera, d.get("camera", {}), "camera"),
        lights=lights,
        fog=_build(Fog, d.get("fog", {}), "fog"),
        shading=_build(Shading, d.get("shading", {}), "shading"),
        ambient=d.get("ambient", 0.15),
        background=d.get("background"),
        param_values=dict(params),
        default_material=_build(Material, d.get("default_material", {}), "default_material"),
        time=d.get("time", 0.0),
    )
    add_animations(scene, d.get("animations", {}))
    return scene


def add_animations(scene, table) -> None:
    """Put a document's animations (path -> animation data) on the scene: each path is checked
    as Scene.set checks it, with the animation's value at the scene's time."""
    from .animation import apply, evaluate

    if not isinstance(table, dict):
        raise SceneError('expected an object {"path": {"keyframes": ...}, ...}', "animations")
    for path, data in table.items():
        if path == "time":
            raise SceneError("is the clock itself and cannot be animated", "animations.time")
        anim = animation_from_json(data, f"animations.{path}")
        scene.set(path, evaluate(anim, scene.time, path))   # the path and the value checked
        scene.animations[path] = anim                        # then it moves again
    if table:
        apply(scene, scene.time)


def parse_json(text: str):
    """json.loads, with its failures as one-line SceneErrors that say where."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneError(f"invalid JSON: {e.msg} (column {e.colno})", f"line {e.lineno}") from None
    except RecursionError:
        raise SceneError(f"invalid JSON: nested deeper than the reader allows (about "
                         f"{sys.getrecursionlimit()} levels)") from None
    except ValueError:   # an integer of more digits than Python converts
        raise SceneError(f"invalid JSON: a number of more than {sys.get_int_max_str_digits()} "
                         f"digits") from None


def scene_from_json(text: str):
    d = parse_json(text)
    try:
        return scene_from_dict(d)
    except RecursionError:   # a builder deeper in the scene model recursed
        raise SceneError("the shape tree is too deep to build (nest fewer nodes)", "sdf") from None
