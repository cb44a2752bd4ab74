"""The SDF node tree and the operator registry.

One primitive = one small decorated factory (after fogleman/sdf). The decorators register each
operation in OPS, so codegen and the NumPy reference find what GLSL function implements it,
and every operation is also a method: ``sphere(1).translate(x=1)``, ``a | b``.
"""

from __future__ import annotations

import contextlib
import functools
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass, field

from .errors import SceneError
from .params import Param


@dataclass(frozen=True)
class Scaled:
    """``factor * param``: a GLSL argument derived from a Param (full size -> half size)."""

    param: Param
    factor: float

    @property
    def value(self) -> float:
        return self.factor * self.param.value


def scaled(x, factor: float):
    """x * factor for a number, Param or tuple of them, keeping Params symbolic."""
    if isinstance(x, tuple):
        return tuple(scaled(v, factor) for v in x)
    if isinstance(x, Param):
        return x if factor == 1.0 else Scaled(x, factor)
    return float(x) * factor


@dataclass(frozen=True)
class OpSpec:
    """How one operation is evaluated; the same description drives GLSL and NumPy.

    kind: "primitive" (glsl = sdXxx), "combine" (glsl = opXxx / opSmoothXxx),
          "domain" (point = function mapping p, bound = function correcting the distance),
          "material".
    pack(args) -> the GLSL function's arguments after p, as numbers, Params, Scaled or tuples.
    """

    name: str
    kind: str
    factory: Callable
    glsl: str | None = None
    pack: Callable | None = None
    point: str | None = None
    bound: str | None = None
    bound_pack: Callable | None = None
    bound_uses_p: bool = False
    extra: dict = field(default_factory=dict)
    # radius(args) of a primitive, radius(args, child's radius) of a domain operator: a ball
    # about the origin that holds the shape (None: unknown, treated as unbounded)
    radius: Callable | None = None


OPS: dict[str, OpSpec] = {}


class SDF:
    """A node of the scene tree: an operation name, its validated arguments, its children."""

    __slots__ = ("op", "args", "children")
    dim = 3  # 2: a flat shape of shapes2d.py, which no 3D operation accepts

    def __init__(self, op: str, args: dict, children: tuple[SDF, ...] = ()):
        self.op = op
        self.args = args
        self.children = tuple(children)

    @property
    def spec(self) -> OpSpec:
        return OPS[self.op]

    # a | b, a & b, a - b: the hard booleans (smooth ones: union(a, b, k=0.2))
    def __or__(self, other):
        return _combine("union", self, other)

    def __and__(self, other):
        return _combine("intersection", self, other)

    def __sub__(self, other):
        return _combine("difference", self, other)

    def __getattr__(self, name):
        spec = OPS.get(name)
        if spec is None or spec.kind in ("primitive", "custom"):
            raise AttributeError(f"SDF has no operation {name!r}")
        return functools.partial(spec.factory, self)

    def __eq__(self, other):
        return isinstance(other, SDF) and (self.op, self.args, self.children) == (
            other.op,
            other.args,
            other.children,
        )

    def __hash__(self):
        return hash(
            (self.op, tuple(sorted(self.args.items(), key=lambda kv: kv[0])), self.children)
        )

    def __repr__(self):
        inner = ", ".join(f"{k}={v!r}" for k, v in self.args.items())
        kids = "".join(f", {c!r}" for c in self.children)
        return f"{self.op}({inner}{kids})"

    def _repr_png_(self):
        """A notebook shows a bare shape as a scene file's bare shape renders: with the
        default camera and light, at 640x360 like a Scene."""
        from .scene import as_scene

        return as_scene(self)._repr_png_()

    def mesh(self, **kwargs):
        """The shape's surface as a closed trimesh.Trimesh (keywords as Scene.mesh)."""
        from ..mesh import to_mesh

        return to_mesh(self, **kwargs)

    def show(self, **kwargs):
        """The live viewer in a notebook cell, with the default camera and light (see
        `Scene.show`)."""
        from ..notebook import show

        return show(self, **kwargs)

    def walk(self):
        """Every node, parents before children (iterative: `a | b | c ...` trees are deep)."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))

    def params(self) -> list[Param]:
        """The Params in this tree, in first-use order, each name once."""
        seen: dict[str, Param] = {}
        for node in self.walk():
            for v in node.args.values():
                for prm in _params_in(v):
                    old = seen.setdefault(prm.name, prm)
                    if old != prm:
                        raise SceneError(f"two different Params are named {prm.name!r}")
        return list(seen.values())


@contextlib.contextmanager
def deep_recursion(limit: int = 20000):
    """Allow recursive walks over deep trees (a chain of 1000 unions is 1000 levels deep)."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, limit))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def _params_in(v):
    if isinstance(v, Param):
        yield v
    elif isinstance(v, Scaled):
        yield v.param
    elif isinstance(v, (tuple, list)):
        for x in v:
            yield from _params_in(x)


def _combine(name, a, b):
    return OPS[name].factory(a, b)


def require_sdf(x, where: str) -> SDF:
    if isinstance(x, SDF) and x.dim == 2:
        raise SceneError(f"{x.op} is a 2D shape: make it a solid first with "
                         ".extrude(height) or .revolve(offset)", where)
    if not isinstance(x, SDF):
        raise SceneError(f"expected an SDF shape, got {type(x).__name__}", where)
    return x


def _register(spec: OpSpec):
    if spec.name in OPS:
        raise RuntimeError(f"operation {spec.name!r} registered twice")
    OPS[spec.name] = spec


def primitive(glsl: str, pack: Callable, radius: Callable | None = None):
    """Register a primitive factory that returns its validated arguments as a dict.
    radius(args): the radius of a ball about the origin that holds the shape."""

    def deco(fn):
        @functools.wraps(fn)
        def factory(*a, **kw):
            return SDF(fn.__name__, fn(*a, **kw))

        _register(OpSpec(fn.__name__, "primitive", factory, glsl=glsl, pack=pack,
                         radius=radius))
        return factory

    return deco


def domain(
    point: str | None = None,
    pack: Callable | None = None,
    bound: str | None = None,
    bound_pack: Callable | None = None,
    bound_uses_p: bool = False,
    extra: dict | None = None,
    radius: Callable | None = None,
):
    """Register a domain operator/transform: fn(child, ...) returns its validated arguments
    (or an already built tree, as rotate(euler=...) does). radius(args, r): the radius of a
    ball about the origin holding the result when the child fits in one of radius r."""

    def deco(fn):
        @functools.wraps(fn)
        def factory(child, *a, **kw):
            child = require_sdf(child, fn.__name__)
            out = fn(child, *a, **kw)
            return out if isinstance(out, SDF) else SDF(fn.__name__, out, (child,))

        _register(
            OpSpec(
                fn.__name__,
                "domain",
                factory,
                point=point,
                pack=pack,
                bound=bound,
                bound_pack=bound_pack,
                bound_uses_p=bound_uses_p,
                extra=extra or {},
                radius=radius,
            )
        )
        return factory

    return deco


def method(fn):
    """Register a convenience that builds other nodes (orient): a method, never a node."""

    @functools.wraps(fn)
    def factory(child, *a, **kw):
        return fn(require_sdf(child, fn.__name__), *a, **kw)

    _register(OpSpec(fn.__name__, "method", factory))
    return factory


def combine(glsl: str, smooth_glsl: str):
    """Register a boolean: fn(a, b, k) validates k; more than two shapes fold left."""

    def deco(fn):
        @functools.wraps(fn)
        def factory(a, *others, k=0.0):
            if isinstance(a, SDF) and a.dim == 2:  # sr.union(circle, square): the 2D boolean
                from .shapes2d import OPS2
                return OPS2[fn.__name__].factory(a, *others, k=k)
            args = fn(k)
            node = require_sdf(a, fn.__name__)
            if not others:
                raise SceneError(f"{fn.__name__} needs at least two shapes")
            for i, b in enumerate(others):
                node = SDF(fn.__name__, args, (node, require_sdf(b, f"{fn.__name__}[{i + 1}]")))
            return node

        _register(OpSpec(fn.__name__, "combine", factory, glsl=glsl, extra={"smooth": smooth_glsl}))
        return factory

    return deco


def register_material(fn):
    @functools.wraps(fn)
    def factory(child, *a, **kw):
        child = require_sdf(child, "material")
        return SDF("material", {"material": fn(*a, **kw)}, (child,))

    _register(OpSpec("material", "material", factory))
    return factory


def largest(x):
    """The largest magnitude a value can take: a Param's over its range (its slider may reach
    it live), a number's own; tuples item by item."""
    if isinstance(x, (tuple, list)):
        return tuple(largest(v) for v in x)
    if isinstance(x, Param):
        return max(abs(x.min), abs(x.max), abs(x.value))
    if isinstance(x, Scaled):
        return abs(x.factor) * largest(x.param)
    return abs(float(x))


def norm(v) -> float:
    return math.sqrt(sum(c * c for c in largest(v)))


def bounding_radius(node: SDF) -> float:
    """The radius of a ball about the origin that holds the shape, for any values of its
    Params; math.inf when it is unbounded (a plane, an infinite repeat) or not known."""
    spec = node.spec
    if spec.kind in ("primitive", "custom"):
        return spec.radius(node.args) if spec.radius else math.inf
    with deep_recursion():
        kids = [bounding_radius(c) for c in node.children]
    if spec.kind == "material":
        return kids[0]
    if spec.kind == "combine":
        grow = largest(node.args["k"])  # a smooth blend may bulge by up to k
        if node.op == "union":
            return max(kids) + grow
        return (min(kids) if node.op == "intersection" else kids[0]) + grow
    if spec.kind == "domain" and spec.radius is not None and kids[0] < math.inf:
        return spec.radius(node.args, kids[0])
    if spec.kind == "sweep" and max(kids) < math.inf:  # a solid of 2D profiles
        return spec.radius(node.args, kids)
    return math.inf


def rotation_to(src, dst) -> tuple[tuple[float, float, float], float]:
    """Axis and angle (degrees) of the shortest rotation taking unit vector src onto dst."""
    sx, sy, sz = src
    dx, dy, dz = dst
    ax, ay, az = sy * dz - sz * dy, sz * dx - sx * dz, sx * dy - sy * dx
    s = math.sqrt(ax * ax + ay * ay + az * az)
    c = sx * dx + sy * dy + sz * dz
    if s < 1e-9:
        if c > 0:
            return (0.0, 0.0, 1.0), 0.0
        # opposite: any axis perpendicular to src
        perp = (1.0, 0.0, 0.0) if abs(sx) < 0.9 else (0.0, 1.0, 0.0)
        ax, ay, az = (
            sy * perp[2] - sz * perp[1],
            sz * perp[0] - sx * perp[2],
            sx * perp[1] - sy * perp[0],
        )
        s = math.sqrt(ax * ax + ay * ay + az * az)
        return (ax / s, ay / s, az / s), 180.0
    return (ax / s, ay / s, az / s), math.degrees(math.atan2(s, c))
