"""Colours: '#rrggbb', '#rgb', or three numbers in 0..1 (linear)."""

from __future__ import annotations

from .errors import SceneError
from .params import check_vector


def parse_color(c, where: str) -> tuple[float, float, float]:
    if isinstance(c, str):
        h = c.strip().lstrip("#")
        if len(h) == 3:
            h = "".join(ch * 2 for ch in h)
        try:
            if len(h) != 6:
                raise ValueError
            return tuple(int(h[i : i + 2], 16) / 255.0 for i in (0, 2, 4))
        except ValueError:
            raise SceneError(f"colour {c!r} is not '#rrggbb' or three numbers", where) from None
    rgb = check_vector(c, 3, where, nonnegative=True)
    return tuple(float(v) for v in rgb)
