"""Transforms and domain operators. Each maps the point before the child is evaluated
(`point`) and/or corrects the child's distance after (`bound`), so results stay lower bounds."""

from __future__ import annotations

import math

from .errors import SceneError
from .params import Param, check_number, check_vector
from .sdf import domain, largest, method, norm, rotation_to, scaled

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@domain(point="opTranslate", pack=lambda a: [a["offset"]],
        radius=lambda a, r: r + norm(a["offset"]))
def translate(child, offset=None, *, x=0.0, y=0.0, z=0.0):
    """Move the shape: ``translate((1, 0, 0))`` or ``translate(x=1)``."""
    if offset is None:
        offset = (x, y, z)
    return {"offset": check_vector(offset, 3, "translate.offset")}


def _unit_axis(axis, where):
    if isinstance(axis, str):
        if axis.lower() not in _AXES:
            raise SceneError(f"axis must be 'x', 'y', 'z' or 3 numbers, got {axis!r}", where)
        return _AXES[axis.lower()]
    v = check_vector(axis, 3, where)
    if any(isinstance(c, Param) for c in v):
        raise SceneError("the axis cannot be a Param (the angle can)", where)
    n = math.sqrt(sum(c * c for c in v))
    if n < 1e-9:
        raise SceneError("axis must not be zero", where)
    if abs(n - 1.0) < 1e-12:   # already unit: keep it bit for bit (JSON round trips)
        return v
    return tuple(c / n for c in v)


@domain(point="opRotateAxis", pack=lambda a: [a["axis"], scaled(a["angle"], math.pi / 180.0)],
        radius=lambda a, r: r)
def rotate(child, angle=None, axis=(0.0, 0.0, 1.0), *, euler=None):
    """Rotate by `angle` degrees about `axis` (right-hand rule), or by ``euler=(x, y, z)``
    degrees: about x first, then y, then z."""
    if euler is not None:
        if angle is not None:
            raise SceneError("give an angle or euler=, not both", "rotate")
        node = child
        for a, ax in zip(check_vector(euler, 3, "rotate.euler"), "xyz"):
            if isinstance(a, Param) or a != 0.0:
                node = node.rotate(a, ax)
        return node
    if angle is None:
        raise SceneError("give an angle in degrees (or euler=(x, y, z))", "rotate")
    return {"angle": check_number(angle, "rotate.angle"), "axis": _unit_axis(axis, "rotate.axis")}


@method
def orient(child, axis):
    """Turn the shape so its +y axis points along `axis`."""
    ax, angle = rotation_to((0.0, 1.0, 0.0), _unit_axis(axis, "orient.axis"))
    return child if angle == 0.0 else child.rotate(angle, ax)


@domain(
    point="opScale",
    pack=lambda a: [a["factor"]],
    bound="opScaleBound",
    bound_pack=lambda a: [a["factor"]],
    radius=lambda a, r: r * largest(a["factor"]),
)
def scale(child, factor):
    """Uniform scale; the distance is scaled back so it stays a true distance."""
    return {"factor": check_number(factor, "scale.factor", positive=True)}


def _repeat_pack(a):
    return [a["spacing"]] if a["count"] is None else [a["spacing"], a["count"]]


@domain(point="opRepeat", pack=_repeat_pack, extra={"limited": "opRepeatLimited"})
def repeat(child, spacing, count=None):
    """Copies every `spacing` (scalar or per axis; 0 = no repeat on that axis), forever or
    `count` copies on each side of the original (2*count + 1 in all). A distance bound while
    the child fits inside its cell and is symmetric about the cell's centre planes (a centred
    sphere or box); an off-centre child can overestimate near the cell borders."""
    spacing = check_vector(spacing, 3, "repeat.spacing", nonnegative=True)
    if count is not None:
        count = check_vector(count, 3, "repeat.count", nonnegative=True)
        if any(isinstance(c, Param) or c != int(c) for c in count):
            raise SceneError("counts must be whole numbers", "repeat.count")
    return {"spacing": spacing, "count": count}


@domain(point="opMirror", pack=lambda a: [a["axes"]], radius=lambda a, r: r)
def mirror(child, x=True, y=False, z=False, *, axes=None):
    """Reflect the positive side onto the negative side of each chosen axis:
    ``mirror()`` mirrors x; ``mirror("xz")`` or ``mirror(x=True, z=True)``;
    ``mirror(axes=(1, 0, 1))`` is the stored form (JSON)."""
    if axes is not None:
        axes = check_vector(axes, 3, "mirror.axes")
        if any(isinstance(a, Param) or a not in (0.0, 1.0) for a in axes):
            raise SceneError(f"axes must be three 0s or 1s, got {axes!r}", "mirror.axes")
        x, y, z = axes
    elif isinstance(x, str):
        letters = x.lower()
        if not letters or set(letters) - set("xyz"):
            raise SceneError(f"axes must be letters from 'xyz', got {x!r}", "mirror")
        x, y, z = ("x" in letters), ("y" in letters), ("z" in letters)
    return {"axes": tuple(1.0 if bool(v) else 0.0 for v in (x, y, z))}


@domain(
    point="opTwist",
    pack=lambda a: [a["k"]],
    bound="opTwistBound",
    bound_pack=lambda a: [a["k"]],
    bound_uses_p=True,
    radius=lambda a, r: r,  # each point turns about the y axis: |p| is kept
)
def twist(child, k):
    """Twist about y by k radians per unit of height."""
    return {"k": check_number(k, "twist.k")}


@domain(
    point="opBend",
    pack=lambda a: [a["k"]],
    bound="opBendBound",
    bound_pack=lambda a: [a["k"]],
    bound_uses_p=True,
    radius=lambda a, r: r,  # each point turns in the xy plane about the origin: |p| is kept
)
def bend(child, k):
    """Bend in the xy plane by k radians per unit along x."""
    return {"k": check_number(k, "bend.k")}


@domain(point="opElongate", pack=lambda a: [a["amount"]],
        radius=lambda a, r: r + norm(a["amount"]))
def elongate(child, amount):
    """Stretch by inserting `amount` (per axis) at the centre on each side."""
    return {"amount": check_vector(amount, 3, "elongate.amount", nonnegative=True)}


@domain(bound="opRound", bound_pack=lambda a: [a["radius"]],
        radius=lambda a, r: r + largest(a["radius"]))
def round(child, radius):  # noqa: A001 - fogleman/sdf's name
    """Grow the shape by `radius`, rounding its edges."""
    return {"radius": check_number(radius, "round.radius", nonnegative=True)}


@domain(bound="opShell", bound_pack=lambda a: [a["thickness"]],
        radius=lambda a, r: r + 0.5 * largest(a["thickness"]))
def shell(child, thickness):
    """Hollow the shape into a skin `thickness` thick, centred on the old surface (half of it
    inside, half outside)."""
    return {"thickness": check_number(thickness, "shell.thickness", positive=True)}
