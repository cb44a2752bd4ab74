"""Materials: per-object colour and Blinn-Phong response. Their values are uniforms."""

from __future__ import annotations

from dataclasses import dataclass

from .color import parse_color
from .params import check_number, value_of
from .sdf import register_material


@dataclass(frozen=True)
class Material:
    color: tuple[float, float, float] = (0.8, 0.8, 0.8)
    shininess: float = 32.0  # Blinn-Phong exponent: low = broad highlight, high = tight
    specular: float = 0.5  # strength of the highlight

    def __post_init__(self):
        from .animation import as_animation, evaluate

        # animated fields: kept in `animations` (not a field: equality and JSON see the values
        # at t = 0), uploaded anew every frame (scene/animation.py)
        moving = tuple((name, a) for name in ("color", "shininess", "specular")
                       if (a := as_animation(getattr(self, name))) is not None)
        object.__setattr__(self, "animations", moving)
        for name, a in moving:
            object.__setattr__(self, name, evaluate(a, 0.0, f"material.{name}"))
        object.__setattr__(self, "color", parse_color(value_of(self.color), "material.color"))
        object.__setattr__(
            self,
            "shininess",
            float(value_of(check_number(self.shininess, "material.shininess", positive=True))),
        )
        object.__setattr__(
            self,
            "specular",
            float(value_of(check_number(self.specular, "material.specular", nonnegative=True))),
        )


    # equality and hash count the animations too: an animated material is never merged with
    # a still one of the same values, and replacing one in the tree finds only its own uses
    def __eq__(self, other):
        if not isinstance(other, Material):
            return NotImplemented
        return (self.color, self.shininess, self.specular, self.animations) == \
            (other.color, other.shininess, other.specular, other.animations)

    def __hash__(self):
        return hash((self.color, self.shininess, self.specular, self.animations))


DEFAULT_MATERIAL = Material()


@register_material
def material(
    color=DEFAULT_MATERIAL.color,
    shininess=DEFAULT_MATERIAL.shininess,
    specular=DEFAULT_MATERIAL.specular,
):
    """``shape.material(color="#cc8040", shininess=32, specular=0.5)``"""
    if isinstance(color, Material):
        return color
    return Material(color, shininess, specular)
