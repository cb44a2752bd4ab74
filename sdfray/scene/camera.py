"""A pinhole camera looking from `position` at `target`; fov is vertical, in degrees."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import SceneError
from .params import check_number, check_vector, value_of


@dataclass
class Camera:
    position: tuple = (0.0, 1.0, 6.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov: float = 45.0

    def validate(self, where: str = "camera"):
        for name in ("position", "target", "up"):
            v = tuple(
                float(x) for x in value_of(check_vector(getattr(self, name), 3, f"{where}.{name}"))
            )
            setattr(self, name, v)
        self.fov = float(value_of(check_number(self.fov, f"{where}.fov")))
        if not 0.0 < self.fov < 180.0:
            raise SceneError(f"must be between 0 and 180 degrees, got {self.fov}", f"{where}.fov")
        f = [t - p for t, p in zip(self.target, self.position)]
        if math.sqrt(sum(c * c for c in f)) < 1e-9:
            raise SceneError("target must differ from position", where)
        cross = (
            f[1] * self.up[2] - f[2] * self.up[1],
            f[2] * self.up[0] - f[0] * self.up[2],
            f[0] * self.up[1] - f[1] * self.up[0],
        )
        if math.sqrt(sum(c * c for c in cross)) < 1e-9 * math.sqrt(sum(c * c for c in f)):
            raise SceneError("up must not be parallel to the view direction", f"{where}.up")
