"""The viewer's controls panel, described from the scene and its uniform layout, so it always
matches the scene.

Every control names
- its ``path``: the ``Scene.set`` path it edits (``lights[0].position``, ``shading.shadow_k``,
  ``params.radius``; materials, which live in the SDF tree, are ``materials[i].shininess`` and are
  applied by `sdfray.viewfile.apply_values`), so the browser's state maps back onto the Scene
  exactly;
- its ``uniform``: the GLSL uniform it drives (for people and tests);
- its ``bind``: how the page turns the state into that uniform's value. The ops mirror
  `sdfray.codegen.scene_uniforms` line by line:

  ``set``      u[name] (or u[name][i]) = value
  ``vec4``     u[name][i] = [*value, w]                  (light position/direction + kind)
  ``product``  u[name][i] = value(paths[0]) * value(paths[1])   (light colour * intensity)
  ``fallback`` u[name][i] = value(paths[0]) ?? value(paths[1])  (light k, else shading.shadow_k)
  ``bit``      set or clear `bit` of u[name]                    (feature toggles)
  ``index``    u[name] = options.index(value)                   (view mode)

The viewer's Save, ``<scene>.view.json``, is read and written by `sdfray.viewfile`.
"""

from __future__ import annotations

import copy
import math

from ..codegen import CompiledScene, compile_sdf
from ..scene.color import linear_to_srgb_hex
from ..scene.scene import PRESETS, Scene, Shading, declared_settings
from ..scene.sdf import SDF
from ..scene.settings import (
    MAX_LIGHTS,
    VIEW_MODES,
    VIEWS,
    feature_bits,
    glsl_type,
    settings_of,
    toggles_of,
    view_key,
)


def _nice_max(v: float, floor: float) -> float:
    """A slider end that leaves room around v: at least `floor`, else a round number > 2|v|."""
    need = max(floor, 2.0 * abs(v))
    if need <= floor:
        return float(floor)
    mag = 10 ** math.floor(math.log10(need))
    return float(math.ceil(need / mag) * mag)


def _range(
    path,
    label,
    value,
    lo,
    hi,
    uniform,
    bind,
    *,
    step=None,
    log=False,
    help="",
    kind="range",
    **extra,
):
    c = {
        "path": path,
        "label": label,
        "kind": kind,
        "value": value,
        "min": lo,
        "max": hi,
        "step": step if step is not None else (1 if kind == "int" else _step(lo, hi)),
        "log": log,
        "uniform": uniform,
        "bind": bind,
        "help": help,
    }
    c.update(extra)
    return c


def _step(lo, hi) -> float:
    span = hi - lo
    return float(10 ** (math.floor(math.log10(span)) - 3)) if span > 0 else 0.001


def _set(u, i=None):
    return {"op": "set", "u": u, "i": i}


def _color(path, label, value, uniform, bind, **extra) -> dict:
    return {"path": path, "label": label, "kind": "color", "value": list(value),
            "uniform": uniform, "bind": bind, **extra}


def used_materials(sdf: SDF, compiled: CompiledScene | None = None) -> list[int]:
    """Material ids that some surface of the tree actually uses (0 = the default material):
    as the tree's Program numbers them (`compiled` is that tree's compilation, if at hand)."""
    return sorted((compiled or compile_sdf(sdf)).program.used_materials)


def _view_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    keys = [view_key(i) for i in range(len(VIEWS))]
    return [
        {
            "path": "view",
            "label": "view mode",
            "kind": "select",
            "value": "beauty",
            "options": list(VIEWS),
            "labels": [v.label for v in VIEW_MODES],
            "keys": keys,
            "uniform": "u_view",
            "bind": [{"op": "index", "u": "u_view", "options": list(VIEWS)}],
            "scene": False,
            "help": f"keys {' '.join(k for k in keys if k)} pick a view mode",
        },
        _preset_control(scene),
    ]


def _preset_control(scene: Scene) -> dict:
    """Shading presets: choosing one sets every value it names (its controls follow); the
    first option, the scene's own values for those settings."""
    def values(shading) -> dict:
        return {f"shading.{name}": getattr(shading, name) for name in PRESETS["chapter"]}

    presets = {"scene": values(scene.shading)}
    for name in PRESETS:
        trial = copy.copy(scene.shading)
        trial.use_preset(name)
        presets[name] = values(trial)
    return {
        "path": "preset",
        "label": "preset",
        "kind": "select",
        "value": "scene",
        "options": list(presets),
        "labels": ["the scene's settings", "the chapter's code", "the library's defaults"],
        "presets": presets,
        "bind": [],
        "scene": False,
        "help": "chapter: six-tap normals, k*h/t shadow, 5-sample AO, pow(1/gamma), one ray "
                "per pixel, literally; library: the improved techniques (README \"Picture "
                "quality\")",
    }


def _toggle_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    bits = feature_bits(Shading)
    return [
        {
            "path": f"shading.{f.name}",
            "label": t.label,
            "kind": "toggle",
            "value": bool(getattr(scene.shading, f.name)),
            "uniform": f"u_features & {bits[f.name]}",
            "bind": [{"op": "bit", "u": "u_features", "bit": bits[f.name]}],
            "help": t.help,
            # the terms under which it matters, as paths: the panel dims it otherwise
            "needs": [("!shading." + n[1:]) if n.startswith("!") else "shading." + n
                      for n in t.needs],
        }
        for f, t in toggles_of(Shading)
    ]


def _param_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    return [
        _range(f"params.{prm.name}", prm.name, prm.value, prm.min, prm.max, prm.uniform,
               [_set(prm.uniform)], help=f"Param {prm.name!r} ({prm.min} .. {prm.max})")
        for prm in scene.params()
    ]


def _light_k_bind(i: int) -> dict:
    """u_lightK[i]: the light's own shadow k, else the shared shading.shadow_k."""
    return {"op": "fallback", "u": "u_lightK", "i": i,
            "paths": [f"lights[{i}].shadow_k", "shading.shadow_k"]}


def _one_light(i: int, light) -> list[dict]:
    group, p = f"Light {i + 1} · {light.kind}", f"lights[{i}]"
    point = light.kind == "point"
    pos_bind = [{"op": "vec4", "u": "u_lightPos", "i": i, "w": 1.0 if point else 0.0}]
    if point:
        hi = _nice_max(max(abs(c) for c in light.position), 10.0)
        where = _range(f"{p}.position", "position", list(light.position), -hi, hi,
                       f"u_lightPos[{i}].xyz", pos_bind, kind="vec3", group=group,
                       help="where the point light is")
    else:
        where = _range(f"{p}.direction", "direction", list(light.direction), -1.0, 1.0,
                       f"u_lightPos[{i}].xyz", pos_bind, kind="vec3", group=group,
                       help="the way the light travels")
    size = next(st for f, st in settings_of(light) if f.name == "radius")
    colour_bind = [{"op": "product", "u": "u_lightColor", "i": i,
                    "paths": [f"{p}.color", f"{p}.intensity"]}]
    return [
        where,
        _color(f"{p}.color", "colour", light.color, f"u_lightColor[{i}]", colour_bind,
               group=group, help="linear RGB"),
        _range(f"{p}.intensity", "intensity", light.intensity, 0.0,
               _nice_max(light.intensity, 3.0), f"u_lightColor[{i}]", colour_bind, group=group,
               help="u_lightColor = colour * intensity"),
        _range(f"{p}.shadow_k", "shadow k", light.shadow_k, 1.0, 64.0, f"u_lightK[{i}]",
               [_light_k_bind(i)], nullable=True, fallback="shading.shadow_k", group=group,
               help="res = min(res, k*h/t): small k = soft penumbra, large k = sharp edge"),
        _range(f"{p}.radius", size.label, light.radius, size.lo, size.hi,
               f"u_lightRadius[{i}]", [_set("u_lightRadius", i)], group=group, help=size.help),
    ]


def _light_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    return [c for i, light in enumerate(scene.lights) for c in _one_light(i, light)]


def _material_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    out = []
    table = scene.materials()
    for i in used_materials(scene.sdf, compiled):
        m = table[i]
        group = f"Material {i} · {linear_to_srgb_hex(m.color)}" if i else "Default material"
        p = f"materials[{i}]"
        out += [
            _color(f"{p}.color", "colour", m.color, f"u_matColor[{i}]", [_set("u_matColor", i)],
                   group=group, help="albedo"),
            _range(f"{p}.shininess", "shininess", m.shininess, 1.0, _nice_max(m.shininess, 256.0),
                   f"u_matShininess[{i}]", [_set("u_matShininess", i)], log=True, group=group,
                   help="Blinn-Phong exponent: low = broad highlight, high = tight"),
            _range(f"{p}.specular", "specular", m.specular, 0.0, _nice_max(m.specular, 2.0),
                   f"u_matSpecular[{i}]", [_set("u_matSpecular", i)], group=group,
                   help="strength of the highlight"),
        ]
    return out


def _declared_control(path: str, f, s, value) -> dict:
    """The control of one declared knob (settings.py), its range widened to hold the value."""
    if s.uniform is None:  # shading.shadow_k: the fallback of every light's u_lightK
        uniform, bind = "u_lightK[*]", [_light_k_bind(j) for j in range(MAX_LIGHTS)]
    else:
        uniform, bind = s.uniform, [_set(s.uniform)]
    extra = {"group": s.group} if s.group else {}
    if s.color:
        return _color(path, s.label, value, uniform, bind, help=s.help, **extra)
    lo = min(s.lo, value)
    hi = _nice_max(value, s.hi) if s.nice_max else max(s.hi, value)
    is_int = glsl_type(f, s) == "int"
    return _range(path, s.label, value, lo, hi, uniform, bind, step=s.step, log=s.log and lo > 0,
                  kind="int" if is_int else "range", help=s.help, **extra)


def _declared_controls(scene: Scene, compiled: CompiledScene, section: str) -> list[dict]:
    return [_declared_control(path, f, s, value)
            for path, f, s, value in declared_settings(scene) if s.section == section]


#: the panel, top to bottom: (id, title, open, shown when empty, what builds its controls)
SECTIONS = (
    ("view", "View", True, True, _view_controls),
    ("time", "Time", False, True, _declared_controls),   # the page adds play, pause and loop
    ("features", "Features", True, True, _toggle_controls),
    ("params", "Parameters", True, False, _param_controls),
    ("lights", "Lights", True, True, _light_controls),
    ("materials", "Materials", False, True, _material_controls),
    ("shadows", "Shadows", True, True, _declared_controls),
    ("ao", "Ambient occlusion", True, True, _declared_controls),
    ("fog", "Fog", True, True, _declared_controls),
    ("advanced", "Advanced", False, True, _declared_controls),
)


def build_controls(scene: Scene, compiled: CompiledScene | None = None) -> dict:
    """The panel: {"sections": [{"id", "title", "open", "controls": [...]}]}."""
    compiled = compiled or compile_sdf(scene.sdf)
    sections = []
    for sid, title, is_open, when_empty, build in SECTIONS:
        controls = build(scene, compiled, sid)
        if controls or when_empty:
            sections.append({"id": sid, "title": title, "open": is_open, "controls": controls})
    return {"sections": sections}


def iter_controls(desc: dict):
    for section in desc["sections"]:
        yield from section["controls"]


def control_values(desc: dict) -> dict:
    """{path: value} of every control that edits the Scene (not the view mode)."""
    return {c["path"]: c["value"] for c in iter_controls(desc) if c.get("scene", True)}
