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

import math

from ..codegen import MAX_LIGHTS, CompiledScene, compile_sdf
from ..scene.color import linear_to_srgb_hex
from ..scene.scene import VIEWS, Scene, Shading
from ..scene.sdf import SDF

TOGGLE_LABELS = {
    "diffuse": ("diffuse", "Lambert: max(dot(n, l), 0)"),
    "specular": ("specular", "Blinn-Phong: pow(max(dot(n, h), 0), shininess)"),
    "shadows": ("shadows", "march toward each light; soft unless 'hard shadows' is on"),
    "hard_shadows": ("hard shadows", "any hit on the way to the light is full shadow"),
    "ao": ("ambient occlusion", "5 samples along the normal, 1 - strength * occ"),
    "fog": ("fog", "mix toward the fog colour by 1 - exp(-density * distance)"),
}
VIEW_LABELS = {
    "beauty": "beauty",
    "normals": "normals",
    "diffuse": "diffuse only",
    "specular": "specular only",
    "shadow": "shadow",
    "ao": "ambient occlusion",
    "fog": "fog amount",
    "depth": "depth",
    "steps": "march steps",
    "material": "material id",
}
# advanced: (field, group, label, min, max, log scale)
ADVANCED = (
    ("max_steps", "Sphere tracing", "steps", 8, 1024, False),
    ("max_dist", "Sphere tracing", "max distance", 1.0, 500.0, True),
    ("hit_eps", "Sphere tracing", "hit epsilon", 1e-5, 0.05, True),
    ("normal_eps", "Normals", "epsilon", 1e-5, 0.05, True),
    ("shadow_steps", "Shadow march", "steps", 1, 256, False),
    ("shadow_mint", "Shadow march", "start (mint)", 0.001, 0.5, True),
    ("shadow_maxt", "Shadow march", "max t (sun)", 1.0, 200.0, True),
    ("shadow_min_step", "Shadow march", "min step", 0.001, 0.5, True),
    ("shadow_max_step", "Shadow march", "max step", 0.01, 2.0, True),
    ("shadow_hit_eps", "Shadow march", "hit epsilon", 1e-5, 0.05, True),
    ("ao_samples", "Ambient occlusion", "samples", 1, 16, False),
    ("ao_start", "Ambient occlusion", "start", 0.0, 0.2, False),
    ("ao_step", "Ambient occlusion", "step", 0.005, 0.5, False),
    ("ao_decay", "Ambient occlusion", "decay", 0.5, 1.0, False),
    ("gamma", "Output", "gamma", 1.0, 3.0, False),
    ("depth_max", "Output", "depth white at", 1.0, 200.0, True),
)
ADVANCED_HELP = {
    "max_steps": "sphere-tracing iteration cap",
    "hit_eps": "|d| below this is a hit",
    "normal_eps": "central differences, six taps (chapter: 0.001)",
    "shadow_steps": "chapter: 64",
    "shadow_mint": "where the shadow ray starts",
    "shadow_maxt": "how far a directional light's shadow ray goes (point lights: their distance)",
    "shadow_min_step": "t += clamp(h, min step, max step)",
    "shadow_max_step": "t += clamp(h, min step, max step)",
    "shadow_hit_eps": "h below this stops the shadow ray",
    "ao_samples": "chapter: 5",
    "ao_start": "h = start + step * i",
    "ao_step": "h = start + step * i",
    "ao_decay": "weight *= decay (chapter: 0.95)",
    "depth_max": "the distance the depth view shows as white",
}
ADVANCED_UNIFORMS = {
    "max_steps": "u_maxSteps",
    "max_dist": "u_maxDist",
    "hit_eps": "u_hitEps",
    "normal_eps": "u_normalEps",
    "shadow_steps": "u_shadowSteps",
    "shadow_mint": "u_shadowMint",
    "shadow_maxt": "u_shadowMaxDist",
    "shadow_min_step": "u_shadowMinStep",
    "shadow_max_step": "u_shadowMaxStep",
    "shadow_hit_eps": "u_shadowHitEps",
    "ao_samples": "u_aoSamples",
    "ao_start": "u_aoStart",
    "ao_step": "u_aoStep",
    "ao_decay": "u_aoDecay",
    "gamma": "u_gamma",
    "depth_max": "u_depthMax",
}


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


def used_materials(sdf: SDF, compiled: CompiledScene | None = None) -> list[int]:
    """Material ids that some surface of the tree actually uses (0 = the default material):
    as the tree's Program numbers them (`compiled` is that tree's compilation, if at hand)."""
    return sorted((compiled or compile_sdf(sdf)).program.used_materials)


def build_controls(scene: Scene, compiled: CompiledScene | None = None) -> dict:
    """The panel: {"sections": [{"id", "title", "open", "controls": [...]}]}."""
    compiled = compiled or compile_sdf(scene.sdf)
    sh, fog = scene.shading, scene.fog
    sections = []

    view = [
        {
            "path": "view",
            "label": "view mode",
            "kind": "select",
            "value": "beauty",
            "options": list(VIEWS),
            "labels": [VIEW_LABELS.get(v, v) for v in VIEWS],
            "uniform": "u_view",
            "bind": [{"op": "index", "u": "u_view", "options": list(VIEWS)}],
            "scene": False,
            "help": "keys 1-9 and 0 pick a view mode",
        }
    ]
    sections.append({"id": "view", "title": "View", "open": True, "controls": view})

    toggles = []
    for i, name in enumerate(Shading.TOGGLES):
        label, help_text = TOGGLE_LABELS[name]
        toggles.append(
            {
                "path": f"shading.{name}",
                "label": label,
                "kind": "toggle",
                "value": bool(getattr(sh, name)),
                "uniform": f"u_features & {1 << i}",
                "bind": [{"op": "bit", "u": "u_features", "bit": 1 << i}],
                "help": help_text,
            }
        )
    sections.append({"id": "features", "title": "Features", "open": True, "controls": toggles})

    params = [
        _range(
            f"params.{prm.name}",
            prm.name,
            prm.value,
            prm.min,
            prm.max,
            prm.uniform,
            [_set(prm.uniform)],
            help=f"Param {prm.name!r} ({prm.min} .. {prm.max})",
        )
        for prm in scene.params()
    ]
    if params:
        sections.append({"id": "params", "title": "Parameters", "open": True, "controls": params})

    lights = []
    for i, light in enumerate(scene.lights):
        group = f"Light {i + 1} · {light.kind}"
        p = f"lights[{i}]"
        if light.kind == "point":
            hi = _nice_max(max(abs(c) for c in light.position), 10.0)
            lights.append(
                _range(
                    f"{p}.position",
                    "position",
                    list(light.position),
                    -hi,
                    hi,
                    f"u_lightPos[{i}].xyz",
                    [{"op": "vec4", "u": "u_lightPos", "i": i, "w": 1.0}],
                    kind="vec3",
                    group=group,
                    help="where the point light is",
                )
            )
        else:
            lights.append(
                _range(
                    f"{p}.direction",
                    "direction",
                    list(light.direction),
                    -1.0,
                    1.0,
                    f"u_lightPos[{i}].xyz",
                    [{"op": "vec4", "u": "u_lightPos", "i": i, "w": 0.0}],
                    kind="vec3",
                    group=group,
                    help="the way the light travels",
                )
            )
        colour_bind = [
            {
                "op": "product",
                "u": "u_lightColor",
                "i": i,
                "paths": [f"{p}.color", f"{p}.intensity"],
            }
        ]
        lights.append(
            {
                "path": f"{p}.color",
                "label": "colour",
                "kind": "color",
                "value": list(light.color),
                "uniform": f"u_lightColor[{i}]",
                "bind": colour_bind,
                "group": group,
                "help": "linear RGB",
            }
        )
        lights.append(
            _range(
                f"{p}.intensity",
                "intensity",
                light.intensity,
                0.0,
                _nice_max(light.intensity, 3.0),
                f"u_lightColor[{i}]",
                colour_bind,
                group=group,
                help="u_lightColor = colour * intensity",
            )
        )
        lights.append(
            _range(
                f"{p}.shadow_k",
                "shadow k",
                light.shadow_k,
                1.0,
                64.0,
                f"u_lightK[{i}]",
                [
                    {
                        "op": "fallback",
                        "u": "u_lightK",
                        "i": i,
                        "paths": [f"{p}.shadow_k", "shading.shadow_k"],
                    }
                ],
                nullable=True,
                fallback="shading.shadow_k",
                group=group,
                help="res = min(res, k*h/t): small k = soft penumbra, large k = sharp edge",
            )
        )
    sections.append({"id": "lights", "title": "Lights", "open": True, "controls": lights})

    mats = []
    table = scene.materials()
    for i in used_materials(scene.sdf, compiled):
        m = table[i]
        group = f"Material {i} · {linear_to_srgb_hex(m.color)}" if i else "Default material"
        p = f"materials[{i}]"
        mats.append(
            {
                "path": f"{p}.color",
                "label": "colour",
                "kind": "color",
                "value": list(m.color),
                "uniform": f"u_matColor[{i}]",
                "bind": [_set("u_matColor", i)],
                "group": group,
                "help": "albedo",
            }
        )
        mats.append(
            _range(
                f"{p}.shininess",
                "shininess",
                m.shininess,
                1.0,
                _nice_max(m.shininess, 256.0),
                f"u_matShininess[{i}]",
                [_set("u_matShininess", i)],
                log=True,
                group=group,
                help="Blinn-Phong exponent: low = broad highlight, high = tight",
            )
        )
        mats.append(
            _range(
                f"{p}.specular",
                "specular",
                m.specular,
                0.0,
                _nice_max(m.specular, 2.0),
                f"u_matSpecular[{i}]",
                [_set("u_matSpecular", i)],
                group=group,
                help="strength of the highlight",
            )
        )
    sections.append({"id": "materials", "title": "Materials", "open": False, "controls": mats})

    shadow_bind = [
        {
            "op": "fallback",
            "u": "u_lightK",
            "i": j,
            "paths": [f"lights[{j}].shadow_k", "shading.shadow_k"],
        }
        for j in range(MAX_LIGHTS)
    ]
    sections.append(
        {
            "id": "shadows",
            "title": "Shadows",
            "open": True,
            "controls": [
                _range(
                    "shading.shadow_k",
                    "default k",
                    sh.shadow_k,
                    1.0,
                    64.0,
                    "u_lightK[*]",
                    shadow_bind,
                    help="soft shadow k of the lights set to 'auto' (no k of their "
                    "own): res = min(res, k*h/t)",
                ),
            ],
        }
    )
    sections.append(
        {
            "id": "ao",
            "title": "Ambient occlusion",
            "open": True,
            "controls": [
                _range(
                    "shading.ao_strength",
                    "strength",
                    sh.ao_strength,
                    0.0,
                    _nice_max(sh.ao_strength, 10.0),
                    "u_aoStrength",
                    [_set("u_aoStrength")],
                    help="ao = 1 - strength * occ",
                ),
                {
                    "path": "ambient",
                    "label": "ambient colour",
                    "kind": "color",
                    "value": list(scene.ambient),
                    "uniform": "u_ambient",
                    "bind": [_set("u_ambient")],
                    "help": "ambient light (scaled by AO)",
                },
            ],
        }
    )
    sections.append(
        {
            "id": "fog",
            "title": "Fog",
            "open": True,
            "controls": [
                _range(
                    "fog.density",
                    "density",
                    fog.density,
                    0.0,
                    _nice_max(fog.density, 0.3),
                    "u_fogDensity",
                    [_set("u_fogDensity")],
                    step=0.001,
                    help="fogAmount = 1 - exp(-density * distance)",
                ),
                {
                    "path": "fog.color",
                    "label": "colour",
                    "kind": "color",
                    "value": list(fog.color),
                    "uniform": "u_fogColor",
                    "bind": [_set("u_fogColor")],
                    "help": "the fog's colour",
                },
                {
                    "path": "background",
                    "label": "background",
                    "kind": "color",
                    "value": list(scene.background),
                    "uniform": "u_background",
                    "bind": [_set("u_background")],
                    "help": "what a ray that hits nothing sees",
                },
            ],
        }
    )

    advanced = []
    for name, group, label, lo, hi, log in ADVANCED:
        v = getattr(sh, name)
        is_int = isinstance(Shading.__dataclass_fields__[name].default, int)
        hi = max(hi, v)
        lo = min(lo, v)
        advanced.append(
            _range(
                f"shading.{name}",
                label,
                v,
                lo,
                hi,
                ADVANCED_UNIFORMS[name],
                [_set(ADVANCED_UNIFORMS[name])],
                log=log and lo > 0,
                kind="int" if is_int else "range",
                group=group,
                help=ADVANCED_HELP.get(name, ""),
            )
        )
    sections.append({"id": "advanced", "title": "Advanced", "open": False, "controls": advanced})
    return {"sections": sections}


def iter_controls(desc: dict):
    for section in desc["sections"]:
        yield from section["controls"]


def control_values(desc: dict) -> dict:
    """{path: value} of every control that edits the Scene (not the view mode)."""
    return {c["path"]: c["value"] for c in iter_controls(desc) if c.get("scene", True)}

