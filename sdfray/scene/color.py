"""Colours: '#rrggbb' / '#rgb' strings are sRGB, as colour pickers give them, and are turned
into linear values; three numbers are taken as linear already (the shader works in linear light
and encodes at the end with the exact sRGB curve, linearToSrgb, the inverse of srgb_to_linear
here; Shading.chapter() uses the chapter's pow(c, 1/gamma) instead)."""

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
            return tuple(srgb_to_linear(int(h[i : i + 2], 16) / 255.0) for i in (0, 2, 4))
        except ValueError:
            raise SceneError(f"colour {c!r} is not '#rrggbb' or three numbers", where) from None
    rgb = check_vector(c, 3, where, nonnegative=True)
    return tuple(float(v) for v in rgb)


def srgb_to_linear(c: float) -> float:
    """The sRGB transfer curve, inverted (IEC 61966-2-1)."""
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def linear_to_srgb_hex(rgb) -> str:
    """'#rrggbb' for a linear colour (the inverse of parse_color on strings)."""

    def enc(c):
        c = min(max(c, 0.0), 1.0)
        s = c * 12.92 if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
        return int(round(s * 255))

    return "#" + "".join(f"{enc(c):02x}" for c in rgb)


def color_ramp(stops, k: int):
    """k colours (k, 3) evenly along the piecewise-linear ramp through `stops` (linear RGB,
    (m, 3), m >= 2): a palette for per-instance colours by speed, height, age..."""
    import numpy as np

    stops = np.asarray(stops, np.float64)
    if stops.ndim != 2 or stops.shape[1] != 3 or len(stops) < 2:
        raise SceneError(f"needs at least two RGB stops, got shape {stops.shape}", "color_ramp")
    t = np.linspace(0.0, len(stops) - 1, int(k))
    i = np.minimum(t.astype(int), len(stops) - 2)
    f = (t - i)[:, None]
    return stops[i] * (1 - f) + stops[i + 1] * f
