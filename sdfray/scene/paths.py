"""Setting paths: the one language that names a value of a Scene, for `Scene.set`, ``--set``,
sweeps and the viewer's saved values.

    lights[0].position   shading.shadow_k   camera.fov   ambient
    params.radius        materials[1].shininess   (i = the id `Scene.materials()` gives)
    default_material.color   (the same as materials[0].color)

A path is dotted names, each optionally followed by ``[i]`` indices. Values given as text are
parsed to the type of the value they replace (``3,5,-2`` -> a tuple, ``on`` -> True).
"""

from __future__ import annotations

import dataclasses
import math
import re

from .errors import SceneError
from .material import Material
from .sdf import SDF, deep_recursion

_PATH_PART = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")
_NOT_A_PATH = "not a setting path (like lights[0].position or shading.shadow_k)"


def split_path(path: str) -> list:
    """``lights[0].position`` -> ``["lights", 0, "position"]``; SceneError if it is no path."""
    parts = []
    for token in path.split("."):
        matches = list(_PATH_PART.finditer(token))
        if not token or "".join(m.group(0) for m in matches) != token:
            raise SceneError(_NOT_A_PATH, path)
        parts += [m.group(1) if m.group(1) is not None else int(m.group(2)) for m in matches]
    if not isinstance(parts[0], str):
        raise SceneError(_NOT_A_PATH, path)
    if parts[0] == "default_material":   # material 0 is the default material
        parts = ["materials", 0, *parts[1:]]
    return parts


def parse_value(text, current, where):
    """Parse a --set value to the type of `current`, the value it replaces (non-text as is)."""
    if not isinstance(text, str):
        return text
    s = text.strip()
    if isinstance(current, bool):
        if s.lower() in ("1", "true", "yes", "on"):
            return True
        if s.lower() in ("0", "false", "no", "off"):
            return False
        raise SceneError(f"expected true or false, got {text!r}", where)
    if s.startswith("#"):
        return s
    try:
        nums = [float(x) for x in s.split(",")]
    except ValueError:
        colour = isinstance(current, tuple) and len(current) == 3   # a colour, or a point
        what = "numbers separated by commas or a '#rrggbb' colour" if colour else \
            "a number or numbers separated by commas"
        raise SceneError(f"expected {what}, got {text!r}", where) from None
    if any(not math.isfinite(x) for x in nums):
        raise SceneError(f"must be finite, got {text!r}", where)
    if len(nums) > 1:   # one number stays a scalar: vectors broadcast it (ambient=0.2)
        return tuple(nums)
    if isinstance(current, int) and nums[0] == int(nums[0]):
        return int(nums[0])
    return nums[0]


def get_path(scene, path: str):
    """The value `path` names in `scene` (SceneError saying why where it names none)."""
    parts = split_path(path)
    if parts[0] == "params":
        name = _param_name(scene, parts, path)
        return {p.name: p.value for p in scene.params()}[name]
    if parts[0] == "materials":
        table, index, name = _material_field(scene, parts, path)
        return getattr(table[index], name)
    return _walk(scene, parts, path)[2]


def set_path(scene, path: str, value) -> None:
    """Set the value `path` names, in place, then validate the scene. Use `Scene.set`, which
    leaves the scene as it was when the value is refused."""
    parts = split_path(path)
    if parts[0] == "params":
        scene.param_values[_param_name(scene, parts, path)] = parse_value(value, 0.0, path)
    elif parts[0] == "materials":
        _set_material(scene, parts, value, path)
    else:
        owner, key, old = _walk(scene, parts, path)
        if dataclasses.is_dataclass(old) or isinstance(old, list):
            raise SceneError(f"is a group of settings: set one of them ({_known(old)})", path)
        new = parse_value(value, old, path)
        if isinstance(key, int) and not isinstance(owner, list):
            raise SceneError("set the whole value (like ambient=0.1,0.1,0.1), not one component",
                             path)
        if isinstance(key, int):
            owner[key] = new
        else:
            setattr(owner, key, new)
    scene.validate()


def _walk(scene, parts: list, path: str):
    """(owner, key, value) of the last part of a path into the scene's dataclasses and lists."""
    obj, owner, key = scene, None, None
    for part in parts:
        owner, key = obj, part
        try:
            if isinstance(part, int):
                obj = obj[part]
            elif dataclasses.is_dataclass(obj) and part in _field_names(obj):
                obj = getattr(obj, part)
            else:
                raise KeyError(part)
        except (KeyError, IndexError, TypeError):
            if isinstance(owner, list) and isinstance(part, int):   # lights[3] of one light
                raise SceneError(_no_such_item(parts, part, len(owner)), path) from None
            raise SceneError(f"no such setting ({_known(owner)})", path) from None
    return owner, key, obj


def _no_such_item(parts: list, index: int, n: int) -> str:
    """`no such light: the scene has 2 (lights[0] to lights[1])`."""
    name = str(parts[parts.index(index) - 1]) if parts.index(index) else "item"
    one = name[:-1] if name.endswith("s") else name
    if n == 0:
        return f"no such {one}: the scene has none"
    have = f"{name}[0]" + (f" to {name}[{n - 1}]" if n > 1 else "")
    return f"no such {one}: the scene has {n} ({have})"


def _field_names(obj) -> list[str]:
    # a Scene's param_values are reached as params.NAME; its shape tree is no setting, nor is
    # its table of animations
    return [f.name for f in dataclasses.fields(obj)
            if f.name not in ("param_values", "sdf", "animations")]


def _known(obj) -> str:
    if dataclasses.is_dataclass(obj):
        is_scene = any(f.name == "param_values" for f in dataclasses.fields(obj))
        extra = ", materials, params" if is_scene else ""
        return "known: " + ", ".join(_field_names(obj)) + extra
    if isinstance(obj, list):
        return f"there are {len(obj)}"
    return "it has no fields"


def _param_name(scene, parts: list, path: str) -> str:
    """NAME of ``params.NAME``, checked against the scene's Params."""
    names = sorted(p.name for p in scene.sdf.params())
    if len(parts) == 2 and parts[1] in names:
        return parts[1]
    known = ", ".join(names) or "none"
    if len(parts) == 2 and isinstance(parts[1], str):
        raise SceneError(f"no Param named {parts[1]!r} (the scene has: {known})", path)
    raise SceneError(f"not a Param setting (like params.radius; the scene has: {known})", path)


def _material_field(scene, parts: list, path: str) -> tuple[list, int, str]:
    """(the material table, id, field) of ``materials[i].field``, checked against the table."""
    names = [f.name for f in dataclasses.fields(Material)]
    if len(parts) != 3 or not isinstance(parts[1], int) or parts[2] not in names:
        raise SceneError(f"not a material setting (like materials[1].shininess; fields: "
                         f"{', '.join(names)})", path)
    table = scene.materials()
    if parts[1] >= len(table):
        raise SceneError(f"no such material (the scene has {len(table)}: "
                         f"0..{len(table) - 1})", path)
    return table, parts[1], parts[2]


def _set_material(scene, parts: list, value, path: str) -> None:
    table, index, name = _material_field(scene, parts, path)
    old = table[index]
    new_value = parse_value(value, getattr(old, name), path)
    try:
        new = dataclasses.replace(old, **{name: new_value})
    except SceneError as e:
        raise SceneError(str(e).split(": ", 1)[-1], path) from None
    if index == 0:   # the default material is a uniform slot of its own: ids never shift
        scene.default_material = new
    else:
        scene.sdf = _replace_material(scene.sdf, old, new)


def _replace_material(node: SDF, old: Material, new: Material) -> SDF:
    """The tree with every use of material `old` made `new` (unchanged subtrees are shared)."""
    with deep_recursion():
        kids = tuple(_replace_material(c, old, new) for c in node.children)
    args = node.args
    if node.op == "material" and args["material"] == old:
        args = {"material": new}
    if kids == node.children and args is node.args:
        return node
    return SDF(node.op, args, kids)
