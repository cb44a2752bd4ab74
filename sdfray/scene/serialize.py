"""Scene <-> JSON, a versioned schema. Nodes are stored as the factory call that rebuilds them,
so loading validates exactly as building in Python does."""

from __future__ import annotations

import dataclasses
import json

from .camera import Camera
from .errors import SceneError
from .light import LIGHT_TYPES
from .material import Material
from .params import Param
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


def _value_from_json(v, where):
    if isinstance(v, dict):
        if "param" in v:
            try:
                return Param(v["param"], v["value"], v.get("min", 0.0), v.get("max", 1.0))
            except KeyError as e:
                raise SceneError(f"a Param needs {e.args[0]!r}", where) from None
        raise SceneError(f"unexpected object {v!r}", where)
    if isinstance(v, list):
        return tuple(_value_from_json(x, f"{where}[{i}]") for i, x in enumerate(v))
    return v


def node_to_json(node: SDF) -> dict:
    if node.op == "instances":  # arrays of any size: a binary sidecar is planned, not built
        raise SceneError("scenes with instances cannot be saved as JSON yet (keep them in a "
                         ".py scene file)", "sdf")
    out = {"op": node.op}
    if node.op == "material":
        out["args"] = dataclasses.asdict(node.args["material"])
    else:
        out["args"] = {k: _value_to_json(v) for k, v in node.args.items()}
    if node.children:
        out["children"] = [node_to_json(c) for c in node.children]
    return out


def node_from_json(d, where="sdf") -> SDF:
    if not isinstance(d, dict) or "op" not in d:
        raise SceneError('expected a node {"op": ..., "args": {...}}', where)
    spec = OPS.get(d["op"])
    if spec is None or spec.kind in ("method", "instances"):
        raise SceneError(f"unknown operation {d['op']!r}", where)
    args = d.get("args", {})
    if not isinstance(args, dict):
        raise SceneError("args must be an object", where)
    args = {k: _value_from_json(v, f"{where}.{k}") for k, v in args.items()}
    kids = [
        node_from_json(c, f"{where}.children[{i}]") for i, c in enumerate(d.get("children", []))
    ]
    expected = {"primitive": 0, "domain": 1, "material": 1, "combine": 2}[spec.kind]
    if len(kids) != expected:
        raise SceneError(f"{d['op']} takes {expected} children, got {len(kids)}", where)
    try:
        return spec.factory(*kids, **args)
    except TypeError as e:
        raise SceneError(f"{d['op']}: {e}", where) from None


def scene_to_dict(scene) -> dict:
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
    }


def scene_to_json(scene) -> str:
    return json.dumps(scene_to_dict(scene), indent=2)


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
    return cls(**d)


def scene_from_dict(d):
    from .scene import Fog, Scene, Shading

    if not isinstance(d, dict) or d.get("schema") != SCHEMA:
        raise SceneError(f'not an sdfray scene (expected "schema": "{SCHEMA}")')
    if d.get("version") != VERSION:
        raise SceneError(
            f"scene version {d.get('version')!r} is not supported (this sdfray "
            f"reads version {VERSION})"
        )
    lights = []
    for i, ld in enumerate(d.get("lights", [])):
        ld = dict(ld) if isinstance(ld, dict) else {}
        cls = LIGHT_TYPES.get(ld.pop("type", None))
        if cls is None:
            raise SceneError(f"type must be one of {', '.join(LIGHT_TYPES)}", f"lights[{i}]")
        lights.append(_build(cls, ld, f"lights[{i}]"))
    if "lights" not in d:  # as in Python: Scene(sdf) has one default point light
        lights = [LIGHT_TYPES["point"]()]
    params = d.get("params", {})
    if not isinstance(params, dict):
        raise SceneError('expected an object {"name": value, ...}', "params")
    return Scene(
        node_from_json(d.get("sdf")),
        camera=_build(Camera, d.get("camera", {}), "camera"),
        lights=lights,
        fog=_build(Fog, d.get("fog", {}), "fog"),
        shading=_build(Shading, d.get("shading", {}), "shading"),
        ambient=d.get("ambient", 0.15),
        background=d.get("background"),
        param_values=dict(params),
        default_material=_build(Material, d.get("default_material", {}), "default_material"),
    )


def scene_from_json(text: str):
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        raise SceneError(f"invalid JSON: {e.msg}", f"line {e.lineno}") from None
    return scene_from_dict(d)
