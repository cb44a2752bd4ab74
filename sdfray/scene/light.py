"""Lights: up to four, point or directional, each with its own colour, intensity and shadow k."""

from __future__ import annotations

from dataclasses import dataclass

from .color import parse_color
from .errors import SceneError
from .params import check_number, check_vector, value_of


def _vec(v, where):
    return tuple(float(x) for x in value_of(check_vector(v, 3, where)))


def _validate_emission(light, where: str) -> None:
    """Colour, intensity and shadow k: what every kind of light has."""
    light.color = parse_color(value_of(light.color), f"{where}.color")
    light.intensity = float(
        value_of(check_number(light.intensity, f"{where}.intensity", nonnegative=True))
    )
    if light.shadow_k is not None:
        light.shadow_k = float(
            value_of(check_number(light.shadow_k, f"{where}.shadow_k", positive=True))
        )


@dataclass
class PointLight:
    position: tuple = (4.0, 6.0, 3.0)
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    shadow_k: float | None = None  # soft shadow k; None = shading.shadow_k

    kind = "point"

    def validate(self, where: str):
        self.position = _vec(self.position, f"{where}.position")
        _validate_emission(self, where)


@dataclass
class DirectionalLight:
    direction: tuple = (-0.5, -1.0, -0.3)  # the way the light travels (sun: pointing down)
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    shadow_k: float | None = None

    kind = "directional"

    def validate(self, where: str):
        self.direction = _vec(self.direction, f"{where}.direction")
        if sum(c * c for c in self.direction) < 1e-12:
            raise SceneError("must not be zero", f"{where}.direction")
        _validate_emission(self, where)


LIGHT_TYPES = {"point": PointLight, "directional": DirectionalLight}
