"""Settings, toggles and view modes, each declared once.

A knob is a dataclass field whose metadata is a :class:`Setting` (uniform name, label, help,
panel section and range); a feature toggle is a field whose metadata is a :class:`Toggle`; a view
mode is a :class:`View` record in :data:`VIEW_MODES`. Everything else is derived from these
declarations: the GLSL uniform declarations and ``#define``s (``codegen.settings_glsl``), the
uniform values of a frame (``codegen.scene_uniforms``), validation, the CLI's toggle flags, the
viewer's panel and number keys, the contact sheet's toggle tiles and the NumPy twin's constants.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

#: lights a scene may have: the length of the light uniform arrays
MAX_LIGHTS = 4


@dataclass(frozen=True)
class Setting:
    """How a numeric or colour field reaches the GPU and the viewer's panel."""

    uniform: str | None  # GLSL uniform; None when the value feeds another uniform
    label: str
    help: str = ""
    section: str = "advanced"  # viewer panel section id
    group: str = ""  # heading inside the section
    lo: float = 0.0  # slider range (widened to hold the current value)
    hi: float = 1.0
    log: bool = False  # logarithmic slider
    positive: bool = False  # validation: > 0 (every number is >= 0)
    signed: bool = False  # validation: may be negative too (a position, not a size)
    nice_max: bool = False  # slider end: a round number above twice the value, at least hi
    color: bool = False  # an RGB colour (vec3), not a number
    step: float | None = None  # slider step (default: from the range)


@dataclass(frozen=True)
class Toggle:
    """A feature switch: one bit of the u_features bitmask, in declaration order."""

    label: str
    help: str
    on_label: str  # contact-sheet caption when the toggle is flipped on
    off_label: str  # ... and when it is flipped off
    # the settings under which flipping it changes the picture, all of them: "name" (on),
    # "!name" (off) or "name>number"; data, so the viewer's panel reads them too (it dims the
    # toggle) and the contact sheet leaves out a tile that would not change
    needs: tuple[str, ...] = ()

    def matters(self, settings) -> bool:
        return all(need_met(term, settings) for term in self.needs)


def need_met(term: str, settings) -> bool:
    """One term of a toggle's needs, on a settings object (a Shading)."""
    if ">" in term:
        name, bound = term.split(">")
        return getattr(settings, name) > float(bound)
    if term.startswith("!"):
        return not getattr(settings, term[1:])
    return bool(getattr(settings, term))


@dataclass(frozen=True)
class View:
    """A view mode: what each pixel shows. Its index is the u_view value (VIEW_NAME in GLSL)."""

    name: str
    label: str

    @property
    def define(self) -> str:
        """Its GLSL ``#define`` (and the twin's constant): ``VIEW_SHADOW_ERROR`` for
        ``shadow-error``."""
        return f"VIEW_{self.name.upper().replace('-', '_')}"


VIEW_MODES = (
    View("beauty", "beauty"),
    View("normals", "normals"),
    View("diffuse", "diffuse only"),
    View("specular", "specular only"),
    View("shadow", "shadow"),
    View("ao", "ambient occlusion"),
    View("fog", "fog amount"),
    View("depth", "depth"),
    View("steps", "march steps"),
    View("material", "material id"),
    View("shadow-error", "shadow error vs Monte Carlo"),
    View("ao-error", "AO error vs Monte Carlo"),
    View("slice", "distance slice"),
)
VIEWS = tuple(v.name for v in VIEW_MODES)

#: keyboard shortcuts of the view modes, in order (the viewer's number keys, then letters)
VIEW_KEYS = "1234567890qwertyuiop"


def setting(default, uniform: str | None, label: str, **kw):
    """A dataclass field declaring a knob: ``normal_eps: float = setting(0.001, "u_normalEps",
    "epsilon", ...)``."""
    return dataclasses.field(default=default, metadata={"setting": Setting(uniform, label, **kw)})


def toggle(default: bool, label: str, help: str, *, on: str, off: str, needs=()):
    """A dataclass field declaring a feature toggle; needs: the terms under which it matters."""
    return dataclasses.field(default=default,
                             metadata={"toggle": Toggle(label, help, on, off, needs)})


def settings_of(cls_or_obj) -> list[tuple[dataclasses.Field, Setting]]:
    """The declared knobs of a dataclass (or instance), in declaration order."""
    return [(f, f.metadata["setting"]) for f in dataclasses.fields(cls_or_obj)
            if "setting" in f.metadata]  # fmt: skip


def toggles_of(cls_or_obj) -> list[tuple[dataclasses.Field, Toggle]]:
    """The declared toggles of a dataclass (or instance), in declaration (= bit) order."""
    return [(f, f.metadata["toggle"]) for f in dataclasses.fields(cls_or_obj)
            if "toggle" in f.metadata]  # fmt: skip


def glsl_type(f: dataclasses.Field, s: Setting) -> str:
    """The GLSL type of a declared knob, from its default."""
    if s.color:
        return "vec3"
    return "int" if isinstance(f.default, int) and not isinstance(f.default, bool) else "float"


def feature_bits(cls_or_obj) -> dict[str, int]:
    """{toggle name: its bit in u_features}."""
    return {f.name: 1 << i for i, (f, _) in enumerate(toggles_of(cls_or_obj))}


def view_key(index: int) -> str:
    """The key that picks view mode `index` in the viewer ('' past the last key)."""
    return VIEW_KEYS[index] if index < len(VIEW_KEYS) else ""
