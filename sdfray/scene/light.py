"""Lights: up to four, point or directional, each with its own colour, intensity, shadow k and
size (``radius``: 0 is the chapter's point light; the Monte Carlo reference, sdfray/render/
montecarlo.py, treats a larger one as a sphere of light and measures the approximations
against it, and the two-sided soft shadow takes its k from it)."""

from __future__ import annotations

from dataclasses import dataclass

from .color import parse_color
from .errors import SceneError
from .params import check_number, check_vector, value_of
from .settings import setting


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
    light.radius = float(value_of(check_number(light.radius, f"{where}.radius",
                                               nonnegative=True)))
    if light.kind == "directional" and light.radius >= 1.5:
        raise SceneError(f"is an angle in radians and must be below 1.5, got {light.radius}",
                         f"{where}.radius")


@dataclass
class PointLight:
    position: tuple = (4.0, 6.0, 3.0)
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    shadow_k: float | None = None  # soft shadow k; None = shading.shadow_k
    radius: float = setting(0.0, "u_lightRadius", "radius", section="lights", hi=2.0,
                            help="a sphere of light this large (0: a point): the two-sided "
                                 "soft shadow takes k from it (the penumbra of its size), as "
                                 "the Monte Carlo reference does")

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
    radius: float = setting(0.0, "u_lightRadius", "angular radius", section="lights", hi=0.5,
                            help="the light's disc seen from the scene, in radians (the sun: "
                                 "0.0047; 0: a point): the two-sided soft shadow takes k from "
                                 "it, as the Monte Carlo reference does")

    kind = "directional"

    def validate(self, where: str):
        self.direction = _vec(self.direction, f"{where}.direction")
        if sum(c * c for c in self.direction) < 1e-12:
            raise SceneError("must not be zero", f"{where}.direction")
        _validate_emission(self, where)


LIGHT_TYPES = {"point": PointLight, "directional": DirectionalLight}
