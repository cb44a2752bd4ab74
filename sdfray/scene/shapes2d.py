"""2D shapes and the solids made of them.

A 2D shape lives in the xy plane, centred on the origin, with full-extent sizes like the solids.
It is a node of its own type, :class:`Shape2D`, with its own registry (:data:`OPS2`): its
booleans (``|``, ``&``, ``-``, ``union(a, b, k=...)``), ``round``, ``shell`` and transforms
make 2D shapes, and nothing 3D accepts one (one clear error says how to make it solid). Three
operations make solids: ``extrude(height, twist=0)`` along z, ``extrude_to(other, height,
ease)`` (one profile morphing into another) and ``revolve(offset)`` (the profile's x axis turned
about the world y axis at distance offset: ``circle(r).revolve(R)`` is ``torus(R, r)``).

Lowering: a solid's node lowers its profile into steps of their own types (``point2``: a vec2
point, ``pair2``: a polygon's running (squared distance, sign), ``dist2``: a 2D distance), then
a leaf that reads the profile's distance (:func:`lower_sweep`, called by sdfray.program).
"""

from __future__ import annotations

import functools
import math
import numbers

import numpy as np

from .errors import SceneError
from .params import Param, check_number, check_vector
from .sdf import OPS, SDF, OpSpec, largest, norm, scaled

#: the 2D operations by name: shapes ("primitive"), booleans ("combine"), transforms, round and
#: shell ("domain"); their GLSL names are in shapes2d.glsl (and operators.glsl for opRound &co)
OPS2: dict[str, OpSpec] = {}

#: the most vertices a polygon may have: each edge is one statement of the generated GLSL
#: (vertices are literals, not uniforms: WebGL2 guarantees only 224 uniform vectors), so the
#: shader grows with it
MAX_POLYGON_VERTICES = 1024


class Shape2D(SDF):
    """A node of a 2D shape tree. Combines and transforms like a solid, but only with 2D
    shapes; ``extrude``, ``extrude_to`` and ``revolve`` make it a solid."""

    __slots__ = ()
    dim = 2

    @property
    def spec(self) -> OpSpec:
        return OPS2[self.op]

    def __or__(self, other):
        return OPS2["union"].factory(self, other)

    def __and__(self, other):
        return OPS2["intersection"].factory(self, other)

    def __sub__(self, other):
        return OPS2["difference"].factory(self, other)

    def __getattr__(self, name):
        spec = OPS2.get(name)
        if spec is not None and spec.kind != "primitive":
            return functools.partial(spec.factory, self)
        sweep = OPS.get(name)
        if sweep is not None and sweep.kind == "sweep":
            return functools.partial(sweep.factory, self)
        hint = " (make it a solid first: extrude, revolve)" if name in OPS else ""
        raise AttributeError(f"a 2D shape has no operation {name!r}{hint}")

    def _repr_png_(self):
        """A notebook shows a bare 2D shape as a thin slab."""
        return self.extrude(0.1)._repr_png_()


def require_2d(x, where: str) -> Shape2D:
    if not isinstance(x, Shape2D):
        if isinstance(x, SDF):
            raise SceneError(f"{x.op} is a 3D shape; {where.split('.')[0].split('[')[0]} "
                             "takes 2D shapes", where)
        raise SceneError(f"expected a 2D shape, got {type(x).__name__}", where)
    return x


def _register(spec: OpSpec, table=OPS2):
    if spec.name in table:
        raise RuntimeError(f"operation {spec.name!r} registered twice")
    table[spec.name] = spec


def shape2d(glsl: str, pack, radius):
    """Register a 2D shape factory that returns its validated arguments."""

    def deco(fn):
        @functools.wraps(fn)
        def factory(*a, **kw):
            return Shape2D(fn.__name__, fn(*a, **kw))

        _register(OpSpec(fn.__name__, "primitive", factory, glsl=glsl, pack=pack, radius=radius))
        return factory

    return deco


def _pos(x, where):
    return check_number(x, where, positive=True)


# ---- shapes ---------------------------------------------------------------------------------


@shape2d("sdCircle", lambda a: [a["radius"]], radius=lambda a: largest(a["radius"]))
def circle(radius=0.5):
    return {"radius": _pos(radius, "circle.radius")}


@shape2d("sdRectangle", lambda a: [scaled(a["size"], 0.5)],
         radius=lambda a: 0.5 * norm(a["size"]))
def rectangle(size=1.0):
    """size = (width, height), or one number for a square."""
    return {"size": check_vector(size, 2, "rectangle.size", positive=True)}


@shape2d("sdRoundedRectangle", lambda a: [scaled(a["size"], 0.5), a["radius"]],
         radius=lambda a: 0.5 * norm(a["size"]))
def rounded_rectangle(size=1.0, radius=0.1):
    size = check_vector(size, 2, "rounded_rectangle.size", positive=True)
    radius = check_number(radius, "rounded_rectangle.radius", nonnegative=True)
    smallest = min(float(s.value if isinstance(s, Param) else s) for s in size)
    r = radius.value if isinstance(radius, Param) else radius
    if r > 0.5 * smallest:
        raise SceneError(f"radius {r} is more than half the smallest size {smallest}",
                         "rounded_rectangle.radius")
    return {"size": size, "radius": radius}


@shape2d("sdRegularPolygon", lambda a: [a["radius"], math.pi / a["sides"]],
         radius=lambda a: largest(a["radius"]))
def regular_polygon(sides=6, radius=0.5):
    """A regular polygon of `sides` sides; radius = centre to each vertex; one side faces -y."""
    if isinstance(sides, Param) or isinstance(sides, bool) \
            or not isinstance(sides, numbers.Integral) or sides < 3:  # fmt: skip
        raise SceneError(f"must be a whole number of at least 3, got {sides!r}",
                         "regular_polygon.sides")
    return {"sides": int(sides), "radius": _pos(radius, "regular_polygon.radius")}


def hexagon(radius=0.5):
    """A regular hexagon (regular_polygon(6, radius)): radius = centre to each vertex."""
    return regular_polygon(6, radius)


def _polygon_pack(a):
    return [a["vertices"]]


@shape2d("polygonDistance", _polygon_pack,
         radius=lambda a: max(math.hypot(*(largest(c) for c in v)) for v in a["vertices"]))
def polygon(vertices):
    """A polygon through `vertices` (an (n, 2) array or a list of (x, y); either winding;
    any simple polygon, convex or not). Exact. The vertices become literals of the shader."""
    try:
        arr = np.asarray(vertices, dtype=np.float64)
    except (TypeError, ValueError):
        raise SceneError("vertices must be numbers, an (n, 2) array", "polygon.vertices") \
            from None  # fmt: skip
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise SceneError(f"vertices must have shape (n, 2), got {arr.shape}", "polygon.vertices")
    if not 3 <= len(arr) <= MAX_POLYGON_VERTICES:
        raise SceneError(f"a polygon needs 3 to {MAX_POLYGON_VERTICES} vertices, got {len(arr)}",
                         "polygon.vertices")
    if not np.isfinite(arr).all():
        raise SceneError("vertices must be finite", "polygon.vertices")
    edges = np.roll(arr, -1, axis=0) - arr
    if (np.hypot(edges[:, 0], edges[:, 1]) < 1e-9).any():
        raise SceneError("two consecutive vertices are equal", "polygon.vertices")
    return {"vertices": tuple((float(x), float(y)) for x, y in arr)}


def _half_sincos(angle):
    half = math.radians(angle) * 0.5
    return (math.sin(half), math.cos(half))


@shape2d("sdSegment", lambda a: [a["a"], a["b"], scaled(a["width"], 0.5)],
         radius=lambda a: max(norm(a["a"]), norm(a["b"])) + 0.5 * largest(a["width"]))
def segment(a=(-0.5, 0.0), b=(0.5, 0.0), width=0.1):
    """A stroke from a to b, `width` wide, with round ends."""
    return {"a": check_vector(a, 2, "segment.a"), "b": check_vector(b, 2, "segment.b"),
            "width": _pos(width, "segment.width")}


@shape2d("sdArc", lambda a: [_half_sincos(a["angle"]), a["radius"], scaled(a["width"], 0.5)],
         radius=lambda a: largest(a["radius"]) + 0.5 * largest(a["width"]))
def arc(radius=0.5, angle=270.0, width=0.1):
    """An arc of a circle, `angle` degrees long, open at -y, as a stroke `width` wide."""
    if isinstance(angle, Param):
        raise SceneError("the angle cannot be a Param", "arc.angle")
    angle = check_number(angle, "arc.angle", positive=True)
    if angle > 360.0:
        raise SceneError(f"must be at most 360 degrees, got {angle}", "arc.angle")
    return {"radius": _pos(radius, "arc.radius"), "angle": angle,
            "width": _pos(width, "arc.width")}


@shape2d("sdEllipse", lambda a: [scaled(a["size"], 0.5)], radius=lambda a: 0.5 * max(
    largest(a["size"])))
def ellipse(size=(1.0, 0.5)):
    """An axis-aligned ellipse `size` = (width, height). A distance bound (exact for a
    circle)."""
    return {"size": check_vector(size, 2, "ellipse.size", positive=True)}


# ---- booleans -----------------------------------------------------------------------------


def _combine2(glsl: str, smooth: str):
    def deco(fn):
        @functools.wraps(fn)
        def factory(a, *others, k=0.0):
            args = fn(k)
            node = require_2d(a, fn.__name__)
            if not others:
                raise SceneError(f"{fn.__name__} needs at least two shapes")
            for i, b in enumerate(others):
                node = Shape2D(fn.__name__, args, (node, require_2d(b, f"{fn.__name__}[{i + 1}]")))
            return node

        _register(OpSpec(fn.__name__, "combine", factory, glsl=glsl, extra={"smooth": smooth}))
        return factory

    return deco


@_combine2("op2Union", "op2SmoothUnion")
def union(k=0.0):
    return {"k": check_number(k, "union.k", nonnegative=True)}


@_combine2("op2Intersection", "op2SmoothIntersection")
def intersection(k=0.0):
    return {"k": check_number(k, "intersection.k", nonnegative=True)}


@_combine2("op2Difference", "op2SmoothDifference")
def difference(k=0.0):
    return {"k": check_number(k, "difference.k", nonnegative=True)}


# ---- transforms, round, shell --------------------------------------------------------------


def _domain2(point=None, pack=None, bound=None, bound_pack=None, radius=None):
    def deco(fn):
        @functools.wraps(fn)
        def factory(child, *a, **kw):
            child = require_2d(child, fn.__name__)
            return Shape2D(fn.__name__, fn(child, *a, **kw), (child,))

        _register(OpSpec(fn.__name__, "domain", factory, point=point, pack=pack, bound=bound,
                         bound_pack=bound_pack, radius=radius))
        return factory

    return deco


@_domain2(point="op2Translate", pack=lambda a: [a["offset"]],
          radius=lambda a, r: r + norm(a["offset"]))
def translate(child, offset=None, *, x=0.0, y=0.0):
    """Move the shape: ``translate((1, 0))`` or ``translate(x=1)``."""
    return {"offset": check_vector((x, y) if offset is None else offset, 2, "translate.offset")}


@_domain2(point="op2Rotate", pack=lambda a: [scaled(a["angle"], math.pi / 180.0)],
          radius=lambda a, r: r)
def rotate(child, angle):
    """Turn the shape by `angle` degrees, counter-clockwise."""
    return {"angle": check_number(angle, "rotate.angle")}


@_domain2(point="op2Scale", pack=lambda a: [a["factor"]], bound="opScaleBound",
          bound_pack=lambda a: [a["factor"]], radius=lambda a, r: r * largest(a["factor"]))
def scale(child, factor):
    return {"factor": check_number(factor, "scale.factor", positive=True)}


@_domain2(bound="opRound", bound_pack=lambda a: [a["radius"]],
          radius=lambda a, r: r + largest(a["radius"]))
def round(child, radius):  # noqa: A001 - as the solids' round
    """Grow the shape by `radius`, rounding its corners."""
    return {"radius": check_number(radius, "round.radius", nonnegative=True)}


@_domain2(bound="opShell", bound_pack=lambda a: [a["thickness"]],
          radius=lambda a, r: r + 0.5 * largest(a["thickness"]))
def shell(child, thickness):
    """An outline `thickness` wide, centred on the old edge."""
    return {"thickness": check_number(thickness, "shell.thickness", positive=True)}


# ---- solids from profiles --------------------------------------------------------------------


def sweep(glsl: str, radius):
    """Register an operation that makes a solid of 2D shapes (kind "sweep" in OPS)."""

    def deco(fn):
        @functools.wraps(fn)
        def factory(*a, **kw):
            args, kids = fn(*a, **kw)
            return SDF(fn.__name__, args, kids)

        _register(OpSpec(fn.__name__, "sweep", factory, glsl=glsl, radius=radius), OPS)
        return factory

    return deco


def _twist_k(a):
    """The twist in radians per unit of z: total degrees over the height."""
    if isinstance(a["twist"], Param):
        return scaled(a["twist"], math.pi / 180.0 / a["height"])
    return math.radians(a["twist"]) / largest(a["height"])


@sweep("sdExtrude", radius=lambda a, kids: math.hypot(kids[0], 0.5 * largest(a["height"])))
def extrude(profile, height=1.0, twist=0.0):
    """The profile extended along z, `height` in all (centred on z = 0); `twist` degrees turns
    it about z from bottom to top (a distance bound then, exact without)."""
    profile = require_2d(profile, "extrude")
    height = _pos(height, "extrude.height")
    twist = check_number(twist, "extrude.twist")
    if isinstance(twist, Param) and isinstance(height, Param):
        raise SceneError("the height cannot be a Param when the twist is", "extrude.height")
    return {"height": height, "twist": twist}, (profile,)


_EASES = {"linear": 0.0, "smoothstep": 1.0}


@sweep("sdExtrudeTo", radius=lambda a, kids: math.hypot(max(kids), 0.5 * largest(a["height"])))
def extrude_to(profile, other, height=1.0, ease="linear"):
    """The profile at the bottom (z = -height/2) morphing into `other` at the top; ease:
    "linear" or "smoothstep". A distance bound."""
    profile = require_2d(profile, "extrude_to")
    other = require_2d(other, "extrude_to.other")
    if ease not in _EASES:
        raise SceneError(f"ease must be one of {', '.join(_EASES)}, got {ease!r}",
                         "extrude_to.ease")
    return {"height": _pos(height, "extrude_to.height"), "ease": ease}, (profile, other)


@sweep("sdRevolved", radius=lambda a, kids: largest(a["offset"]) + kids[0])
def revolve(profile, offset=0.0):
    """The profile turned about the world y axis, its x axis at distance `offset` from it:
    ``circle(r).revolve(R)`` is ``torus(R, r)``. Exact where the profile lies at
    x >= -offset."""
    profile = require_2d(profile, "revolve")
    return {"offset": check_number(offset, "revolve.offset")}, (profile,)


def _holding_radius(profiles) -> float:
    """A radius about the origin holding the profiles (1e30 when one is unbounded)."""
    from .sdf import bounding_radius

    r = max(bounding_radius(c) for c in profiles)
    return r if r < 1e30 else 1e30


def lower_sweep(lowering, node: SDF, p, mat_id: int):
    """The steps of a solid made of profiles: map p into the profile's plane, lower each
    profile there, then the leaf that reads their distances."""
    a = node.args
    if node.op == "revolve":
        q = lowering.step("point2", "opRevolve", [p, a["offset"]], "p")
        return lowering.step("leaf", "sdRevolved", [p, lower2d(lowering, node.children[0], q)],
                             "d", mat_id)
    if node.op == "extrude_to":
        q = lowering.step("point2", "opSliceXY", [p], "p")
        d0 = lower2d(lowering, node.children[0], q)
        d1 = lower2d(lowering, node.children[1], q)
        return lowering.step("leaf", "sdExtrudeTo",
                             [p, d0, d1, scaled(a["height"], 0.5), _EASES[a["ease"]],
                              _holding_radius(node.children)], "d", mat_id)
    half = scaled(a["height"], 0.5)
    if isinstance(a["twist"], Param) or a["twist"] != 0.0:
        k = _twist_k(a)
        q = lowering.step("point2", "opTwistXY", [p, k], "p")
        d = lower2d(lowering, node.children[0], q)
        return lowering.step("leaf", "sdTwistedExtrude",
                             [p, d, half, k, _holding_radius(node.children)], "d", mat_id)
    q = lowering.step("point2", "opSliceXY", [p], "p")
    d = lower2d(lowering, node.children[0], q)
    return lowering.step("leaf", "sdExtrude", [p, d, half], "d", mat_id)


def lower2d(lowering, node: Shape2D, q):
    """The steps of a 2D shape tree at the 2D point slot q; returns its distance's slot."""
    from ..program import is_smooth

    spec = node.spec
    if node.op == "polygon":
        v = node.args["vertices"]
        acc = (1e30, 1.0)
        for i in range(len(v)):
            acc = lowering.step("pair2", "polygonEdge", [q, acc, v[i], v[(i + 1) % len(v)]], "p")
        return lowering.step("dist2", "polygonDistance", [acc], "d")
    if spec.kind == "primitive":
        return lowering.step("dist2", spec.glsl, [q, *spec.pack(node.args)], "d")
    if spec.kind == "combine":
        a = lower2d(lowering, node.children[0], q)
        b = lower2d(lowering, node.children[1], q)
        k = node.args["k"]
        if is_smooth(k):
            return lowering.step("dist2", spec.extra["smooth"], [a, b, k], "d")
        return lowering.step("dist2", spec.glsl, [a, b], "d")
    r = q
    if spec.point:
        r = lowering.step("point2", spec.point, [q, *spec.pack(node.args)], "p")
    d = lower2d(lowering, node.children[0], r)
    if spec.bound:
        d = lowering.step("dist2", spec.bound, [d, *spec.bound_pack(node.args)], "d")
    return d


#: the 2D factories the public API exports (sr.circle, ...): shapes and hexagon; the booleans
#: and transforms are methods and operators of Shape2D (sr.union & co dispatch on 2D shapes)
FACTORIES = {name: spec.factory for name, spec in OPS2.items() if spec.kind == "primitive"}
FACTORIES["hexagon"] = hexagon

__all__ = ["OPS2", "Shape2D", *FACTORIES]
