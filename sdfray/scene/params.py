"""Param: a named number that becomes a uniform (and a slider in the viewer)."""

from __future__ import annotations

import math
import numbers
import re
from dataclasses import dataclass

from .errors import SceneError

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
#: the largest magnitude a float32 holds: every uniform is one
FLOAT32_MAX = 3.4028234663852886e38


def _finite(v) -> bool:
    """math.isfinite, false for an integer too large for a float (10**400) too."""
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


def _show(v) -> str:
    """A number as a message shows it: short (str() of a 5,000-digit int is an error)."""
    if isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > 80:
        return f"an integer of {len(str(v)) if v.bit_length() < 13000 else 'thousands of'} digits"
    return repr(v)[:24]


@dataclass(frozen=True)
class Param:
    """A live number: ``sr.sphere(sr.Param("radius", 1.0, 0.2, 2.0))``.

    Usable wherever a number is. Inside the SDF tree it becomes the uniform ``prm_<name>``,
    so changing it re-renders without recompiling; elsewhere its value is used. The value may
    be animated (``sr.Keyframes(...)`` or a function of t): ``animation`` keeps it, ``value``
    is its value at t = 0, and every frame uploads the uniform anew (scene/animation.py).
    """

    name: str
    value: float
    min: float = 0.0
    max: float = 1.0

    def __post_init__(self):
        if not isinstance(self.name, str) or not _NAME.match(self.name):
            raise SceneError(f"Param name {self.name!r} must be an identifier (letters, digits, _)")
        from .animation import as_animation, evaluate

        anim = as_animation(self.value)
        if anim is not None:   # not a field: equality and JSON see the value at t = 0
            object.__setattr__(self, "animation", anim)
            object.__setattr__(self, "value", evaluate(anim, 0.0, f"params.{self.name}"))
        for field in ("value", "min", "max"):
            v = getattr(self, field)
            if (not isinstance(v, numbers.Real) or isinstance(v, bool) or not _finite(v)
                    or abs(v) > FLOAT32_MAX):
                raise SceneError(f"Param {self.name!r}: {field} must be a finite number, got "
                                 f"{_show(v)}")
            object.__setattr__(self, field, float(v))
        if self.min > self.max:
            raise SceneError(f"Param {self.name!r}: min {self.min} is above max {self.max}")

    @property
    def uniform(self) -> str:
        return f"prm_{self.name}"

    def __float__(self) -> float:
        return self.value


def value_of(x):
    """The plain value of a number, Param or sequence of them."""
    if isinstance(x, Param):
        return x.value
    if isinstance(x, (tuple, list)):
        return tuple(value_of(v) for v in x)
    return x


def check_number(x, where: str, *, positive=False, nonnegative=False) -> float | Param:
    """Validate one scalar (a number or a Param); returns it as float or Param."""
    v = x.value if isinstance(x, Param) else x
    if isinstance(v, bool) or not isinstance(v, numbers.Real):
        from .animation import is_animated

        if is_animated(x):   # reached only where a moving value cannot go: the shape tree
            raise SceneError("a value that moves with time must be a Param here (only a Param "
                             "is a uniform in the shape tree): sr.Param('name', value, lo, hi)",
                             where)
        raise SceneError(f"expected a number, got {x!r}", where)
    if not _finite(v):
        raise SceneError(f"must be finite, got {_show(v)}", where)
    if abs(v) > FLOAT32_MAX:   # a uniform is a float32: it would be inf in the shader
        raise SceneError(f"is beyond float32 (at most {FLOAT32_MAX:.3g}), got {_show(v)}", where)
    if positive and v <= 0:
        raise SceneError(f"must be positive, got {v!r}", where)
    if nonnegative and v < 0:
        raise SceneError(f"must not be negative, got {v!r}", where)
    return x if isinstance(x, Param) else float(v)


def check_vector(x, n: int, where: str, **kw) -> tuple:
    """Validate a vector of n numbers; a scalar is broadcast."""
    if isinstance(x, (numbers.Real, Param)) and not isinstance(x, bool):
        x = (x,) * n
    try:
        items = list(x)
    except TypeError:
        raise SceneError(f"expected {n} numbers, got {x!r}", where) from None
    if len(items) != n:
        raise SceneError(f"expected {n} numbers, got {len(items)}", where)
    return tuple(check_number(v, f"{where}[{i}]", **kw) for i, v in enumerate(items))
