"""Where a shape is: an axis-aligned box per node of the tree, and the ground-plane rule.

`shape_box(node)` is a box that holds the shape's inside, or None when the shape is unbounded
(a plane, an infinite repeat). Primitives with a simple extent get their exact box; any other
node falls back to the ball of its decorator's `radius=` (`scene.sdf.bounding_radius`), which
is never smaller. An axis-aligned plane is a half-space: a box infinite on all sides but one,
so that intersecting a tall extrusion with it (a cut-off wall, a floor) gives a finite box;
an endless repeat is endless only along its axes. Params count at their current value
(`values`, by name): a mesh is of the shape as it is now, not of every shape its sliders can
reach.
"""

from __future__ import annotations

import math

import numpy as np

from ..scene.errors import SceneError
from ..scene.params import Param
from ..scene.sdf import SDF, Scaled, bounding_radius, deep_recursion

Box = tuple  # (lo, hi): two float64 arrays of 3


def _value(x, values: dict):
    """A number, Param, Scaled or tuple of them at the current value."""
    if isinstance(x, (tuple, list)):
        return np.array([_value(v, values) for v in x], np.float64)
    if isinstance(x, Param):
        return float(values.get(x.name, x.value))
    if isinstance(x, Scaled):
        return x.factor * _value(x.param, values)
    return float(x)


def _centred(half) -> Box:
    half = np.broadcast_to(np.asarray(half, np.float64), (3,)).copy()
    return -half, half


def _primitive_box(node: SDF, values: dict) -> Box | None:
    a = {k: _value(v, values) for k, v in node.args.items()
         if isinstance(v, (int, float, tuple, list, Param, Scaled))}
    op = node.op
    if op == "sphere":
        return _centred(a["radius"])
    if op in ("box", "rounded_box", "box_frame"):
        return _centred(0.5 * a["size"])
    if op == "cylinder":
        r, h = a["radius"], 0.5 * a["height"]
        return _centred((r, h, r))
    if op == "cone":
        r, h = max(a["radius1"], a["radius2"]), 0.5 * a["height"]
        return _centred((r, h, r))
    if op == "ellipsoid":
        return _centred(a["radii"])
    if op in ("torus", "capped_torus"):
        r = a["major"] + a["minor"]
        return _centred((r, a["minor"], r))
    if op == "capsule":
        return np.minimum(a["a"], a["b"]) - a["radius"], np.maximum(a["a"], a["b"]) + a["radius"]
    return _ball(node)   # the registry's ball (Params over their whole range)


def _rotation(axis, degrees: float) -> np.ndarray:
    """The matrix of opRotateAxis's rotation of the object (Rodrigues)."""
    x, y, z = np.asarray(axis, np.float64)
    t = math.radians(degrees)
    c, s = math.cos(t), math.sin(t)
    k = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return c * np.eye(3) + s * k + (1 - c) * np.outer((x, y, z), (x, y, z))


def _corners(box: Box) -> np.ndarray:
    lo, hi = box
    return np.array([[(lo, hi)[i][0], (lo, hi)[j][1], (lo, hi)[k][2]]
                     for i in (0, 1) for j in (0, 1) for k in (0, 1)])


def _grow(box: Box | None, r: float) -> Box | None:
    return None if box is None else (box[0] - r, box[1] + r)


def shape_box(node: SDF, values: dict | None = None) -> Box | None:
    """(lo, hi) holding the shape's inside, or None when it is unbounded or not known."""
    box = _box(node, values or {})
    if box is None or not (np.all(np.isfinite(box[0])) and np.all(np.isfinite(box[1]))):
        return None
    return box


def _half_space(node: SDF, values: dict) -> Box | None:
    """The box of plane(normal, offset), dot(p, normal) <= offset, when the normal is an axis
    (infinite on the other sides); None for a slanted plane."""
    normal = np.asarray(node.args["normal"], np.float64)
    axis = int(np.argmax(np.abs(normal)))
    if np.count_nonzero(normal) != 1:
        return None
    lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
    offset = _value(node.args["offset"], values)
    if normal[axis] > 0:
        hi[axis] = offset
    else:
        lo[axis] = -offset
    return lo, hi


def _box(node: SDF, values: dict) -> Box | None:
    """shape_box's recursion: boxes may be infinite on some sides (half-spaces)."""
    spec = node.spec
    if node.op == "plane":
        return _half_space(node, values)
    if spec.kind == "primitive":
        return _primitive_box(node, values)
    if any(getattr(c, "dim", 3) != 3 for c in node.children):   # a solid of a 2D shape
        return _sweep_box(node, values)
    with deep_recursion():
        kids = [_box(c, values) for c in node.children]
    if spec.kind == "material":
        return kids[0]
    if spec.kind == "combine":
        k = abs(_value(node.args["k"], values))   # a smooth blend may bulge by up to k
        if node.op == "union":
            if any(b is None for b in kids):
                return None
            return _grow((np.minimum(*(b[0] for b in kids)),
                          np.maximum(*(b[1] for b in kids))), k)
        if node.op == "intersection":
            known = [b for b in kids if b is not None]
            if not known:
                return None
            lo = np.max([b[0] for b in known], axis=0)
            hi = np.min([b[1] for b in known], axis=0)
            return _grow((lo, np.maximum(hi, lo)), k)
        return _grow(kids[0], k)   # difference: inside the first shape
    child = kids[0] if kids else None
    if child is None:
        return _ball(node)
    a = node.args
    op = node.op
    if op == "translate":
        off = _value(a["offset"], values)
        return child[0] + off, child[1] + off
    if op == "rotate":
        if not (np.all(np.isfinite(child[0])) and np.all(np.isfinite(child[1]))):
            return None   # a turned half-space: no box of its own (inf * 0 in the corners)
        pts = _corners(child) @ _rotation(a["axis"], _value(a["angle"], values)).T
        return pts.min(axis=0), pts.max(axis=0)
    if op == "scale":
        f = _value(a["factor"], values)
        return child[0] * f, child[1] * f
    if op == "mirror":
        lo, hi = child[0].copy(), child[1].copy()
        for i, m in enumerate(a["axes"]):
            if m:   # p = abs(p): the child's part at p >= 0, reflected
                lo[i], hi[i] = -max(hi[i], 0.0), max(hi[i], 0.0)
        return lo, hi
    if op == "elongate":
        h = _value(a["amount"], values)
        return child[0] - h, child[1] + h
    if op == "round":
        return _grow(child, _value(a["radius"], values))
    if op == "shell":
        return _grow(child, 0.5 * _value(a["thickness"], values))
    if op == "repeat":
        s = _value(a["spacing"], values)
        if a["count"] is None:   # endless along the axes it repeats on, the child's elsewhere
            endless = np.broadcast_to(np.asarray(s) > 0, (3,))
            return np.where(endless, -np.inf, child[0]), np.where(endless, np.inf, child[1])
        c = _value(a["count"], values)
        return child[0] - s * c, child[1] + s * c
    if op == "twist":   # turns about y: |xz| and y are kept
        r = float(np.max(np.hypot(_corners(child)[:, 0], _corners(child)[:, 2])))
        return np.array([-r, child[0][1], -r]), np.array([r, child[1][1], r])
    if op == "bend":    # turns in the xy plane about the origin: |xy| and z are kept
        r = float(np.max(np.hypot(_corners(child)[:, 0], _corners(child)[:, 1])))
        return np.array([-r, -r, child[0][2]]), np.array([r, r, child[1][2]])
    if op == "instances":
        d = a["data"]
        reach = float(a["radius"]) * d.scales.astype(np.float64)[:, None]
        pos = d.positions.astype(np.float64)
        return (pos - reach).min(axis=0), (pos + reach).max(axis=0)
    return _ball(node)


def _sweep_box(node: SDF, values: dict) -> Box | None:
    """A solid of 2D profiles: the disc holding them (radius r about their origin), extruded
    along z or turned about y; the registry's ball for other sweeps."""
    r = max(bounding_radius(c) for c in node.children)
    if math.isinf(r):
        return None
    if node.op in ("extrude", "extrude_to"):   # a twist turns the profile inside its disc
        h = 0.5 * _value(node.args["height"], values)
        return np.array([-r, -r, -h]), np.array([r, r, h])
    if node.op == "revolve":   # profile (x, y) at radius |x + offset|, height y
        big = abs(_value(node.args["offset"], values)) + r
        return np.array([-big, -r, -big]), np.array([big, r, big])
    return _ball(node)


def _ball(node: SDF) -> Box | None:
    """The box of the registry's ball (`radius=`), or None where it has none."""
    r = bounding_radius(node)
    return None if math.isinf(r) else _centred(r)


def _is_plane(node: SDF) -> bool:
    """A plane, perhaps with a material or moved: what a render scene stands on."""
    while node.op in ("material", "translate", "rotate"):
        node = node.children[0]
    return node.op == "plane"


def without_ground(node: SDF) -> tuple[SDF | None, int]:
    """The tree less the planes among the operands of its top-level hard union, and how many
    were left out. (The ground of a render scene is such a plane; a mesh of it would be an
    infinite slab.)"""
    operands, stack = [], [node]
    while stack:
        n = stack.pop()
        if n.op == "union" and _value(n.args["k"], {}) == 0.0:
            stack.extend(reversed(n.children))
        else:
            operands.append(n)
    kept = [n for n in operands if not _is_plane(n)]
    if len(kept) == len(operands):
        return node, 0
    if not kept:
        return None, len(operands)
    out = kept[0]
    for n in kept[1:]:
        out = out | n
    return out, len(operands) - len(kept)


def parse_bounds(text, where: str = "--bounds") -> Box:
    """x0,y0,z0,x1,y1,z1 (a string or six numbers) -> (lo, hi), each lo < hi."""
    try:
        if isinstance(text, str):
            v = [float(t) for t in text.replace(" ", "").split(",")]
        else:
            v = [float(t) for t in np.asarray(text, np.float64).ravel()]
    except (TypeError, ValueError):
        raise SceneError(f"must be six numbers x0,y0,z0,x1,y1,z1, got {text!r}", where) from None
    if len(v) != 6 or not all(math.isfinite(x) for x in v):
        raise SceneError(f"must be six finite numbers x0,y0,z0,x1,y1,z1, got {text!r}", where)
    lo, hi = np.array(v[:3]), np.array(v[3:])
    if np.any(hi <= lo):
        raise SceneError(f"each of x1, y1, z1 must be greater than x0, y0, z0, got {text!r}",
                         where)
    return lo, hi
