"""Primitives. Sizes are full extents (as OpenSCAD and fogleman/sdf), radii are radii; every
shape is centred on the origin, axis along +y where it has one (prisms: along z, as iq)."""

from __future__ import annotations

import math

from .errors import SceneError
from .params import Param, check_number, check_vector
from .sdf import largest, norm, primitive, scaled


def _pos(x, where):
    return check_number(x, where, positive=True)


@primitive("sdSphere", lambda a: [a["radius"]], radius=lambda a: largest(a["radius"]))
def sphere(radius=1.0):
    return {"radius": _pos(radius, "sphere.radius")}


@primitive("sdBox", lambda a: [scaled(a["size"], 0.5)], radius=lambda a: 0.5 * norm(a["size"]))
def box(size=1.0):
    return {"size": check_vector(size, 3, "box.size", positive=True)}


def _rounded_box_args(size, radius, where):
    size = check_vector(size, 3, f"{where}.size", positive=True)
    radius = check_number(radius, f"{where}.radius", nonnegative=True)
    smallest = min(float(s.value if isinstance(s, Param) else s) for s in size)
    r = radius.value if isinstance(radius, Param) else radius
    if r > 0.5 * smallest:
        raise SceneError(
            f"radius {r} is more than half the smallest size {smallest}", f"{where}.radius"
        )
    return {"size": size, "radius": radius}


@primitive("sdRoundBox", lambda a: [scaled(a["size"], 0.5), a["radius"]],
           radius=lambda a: 0.5 * norm(a["size"]))
def rounded_box(size=1.0, radius=0.1):
    return _rounded_box_args(size, radius, "rounded_box")


@primitive("sdPlane", lambda a: [a["normal"], a["offset"]])
def plane(normal=(0.0, 1.0, 0.0), offset=0.0, *, x=None, y=None, z=None):
    """The half-space below dot(p, normal) = offset. ``plane(y=-1)``: floor at y = -1."""
    given = [(i, v) for i, v in enumerate((x, y, z)) if v is not None]
    if given:
        if len(given) > 1:
            raise SceneError("give one of x=, y=, z= (the axis the plane faces)", "plane")
        axis, offset = given[0]
        normal = tuple(1.0 if i == axis else 0.0 for i in range(3))
    normal = check_vector(normal, 3, "plane.normal")
    if any(isinstance(v, Param) for v in normal):
        raise SceneError(
            "the normal cannot be a Param (use rotate with a Param angle)", "plane.normal"
        )
    length = math.sqrt(sum(v * v for v in normal))
    if length < 1e-9:
        raise SceneError("normal must not be zero", "plane.normal")
    if abs(length - 1.0) >= 1e-12:   # already unit: keep it bit for bit (JSON round trips)
        normal = tuple(v / length for v in normal)
    return {
        "normal": normal,
        "offset": check_number(offset, "plane.offset"),
    }


@primitive("sdTorus", lambda a: [(a["major"], a["minor"])],
           radius=lambda a: largest(a["major"]) + largest(a["minor"]))
def torus(major=1.0, minor=0.25):
    """A ring in the xz plane."""
    return {"major": _pos(major, "torus.major"), "minor": _pos(minor, "torus.minor")}


@primitive("sdCapsule", lambda a: [a["a"], a["b"], a["radius"]],
           radius=lambda a: max(norm(a["a"]), norm(a["b"])) + largest(a["radius"]))
def capsule(a=(0.0, -0.5, 0.0), b=(0.0, 0.5, 0.0), radius=0.25):
    return {
        "a": check_vector(a, 3, "capsule.a"),
        "b": check_vector(b, 3, "capsule.b"),
        "radius": _pos(radius, "capsule.radius"),
    }


@primitive("sdCappedCylinder", lambda a: [scaled(a["height"], 0.5), a["radius"]],
           radius=lambda a: math.hypot(largest(a["radius"]), 0.5 * largest(a["height"])))
def cylinder(radius=0.5, height=1.0):
    """A capped cylinder along y."""
    return {"radius": _pos(radius, "cylinder.radius"), "height": _pos(height, "cylinder.height")}


@primitive("sdCappedCone", lambda a: [scaled(a["height"], 0.5), a["radius1"], a["radius2"]],
           radius=lambda a: math.hypot(max(largest(a["radius1"]), largest(a["radius2"])),
                                       0.5 * largest(a["height"])))
def cone(height=1.0, radius1=0.5, radius2=0.0):
    """A capped cone along y: radius1 at the bottom, radius2 at the top (0 = pointed)."""
    return {
        "height": _pos(height, "cone.height"),
        "radius1": check_number(radius1, "cone.radius1", nonnegative=True),
        "radius2": check_number(radius2, "cone.radius2", nonnegative=True),
    }


@primitive("sdEllipsoid", lambda a: [a["radii"]], radius=lambda a: max(largest(a["radii"])))
def ellipsoid(radii=(1.0, 0.5, 0.5)):
    return {"radii": check_vector(radii, 3, "ellipsoid.radii", positive=True)}


@primitive("sdOctahedron", lambda a: [a["size"]], radius=lambda a: largest(a["size"]))
def octahedron(size=1.0):
    """Vertices at distance `size` along each axis."""
    return {"size": _pos(size, "octahedron.size")}


@primitive("sdHexPrism", lambda a: [(a["radius"], scaled(a["height"], 0.5))],
           radius=lambda a: math.hypot(2.0 / math.sqrt(3.0) * largest(a["radius"]),
                                       0.5 * largest(a["height"])))
def hex_prism(radius=0.5, height=1.0):
    """A hexagonal prism along z; radius is the apothem (centre to flat side)."""
    return {"radius": _pos(radius, "hex_prism.radius"), "height": _pos(height, "hex_prism.height")}


@primitive("sdTriPrism", lambda a: [(a["radius"], scaled(a["height"], 0.5))],
           radius=lambda a: math.hypot(largest(a["radius"]), 0.5 * largest(a["height"])))
def tri_prism(radius=0.5, height=1.0):
    """A triangular prism along z, `height` long; radius is the circumradius (centre to each
    vertex, one vertex toward +y), so the flat sides are radius / 2 from the centre."""
    return {"radius": _pos(radius, "tri_prism.radius"), "height": _pos(height, "tri_prism.height")}


@primitive("sdLink", lambda a: [scaled(a["length"], 0.5), a["major"], a["minor"]],
           radius=lambda a: (0.5 * largest(a["length"]) + largest(a["major"])
                             + largest(a["minor"])))
def link(length=0.5, major=0.4, minor=0.1):
    """A chain link: a torus of radius `major` stretched by `length` along y."""
    return {
        "length": check_number(length, "link.length", nonnegative=True),
        "major": _pos(major, "link.major"),
        "minor": _pos(minor, "link.minor"),
    }


def _half_angle_sincos(a):
    half = math.radians(a["angle"]) * 0.5
    return (math.sin(half), math.cos(half))


@primitive("sdCappedTorus", lambda a: [_half_angle_sincos(a), a["major"], a["minor"]],
           radius=lambda a: largest(a["major"]) + largest(a["minor"]))
def capped_torus(angle=240.0, major=1.0, minor=0.2):
    """A torus arc in the xy plane, `angle` degrees long, open at -y."""
    if isinstance(angle, Param):
        raise SceneError("the angle cannot be a Param", "capped_torus.angle")
    angle = check_number(angle, "capped_torus.angle", positive=True)
    if angle > 360.0:
        raise SceneError(f"must be at most 360 degrees, got {angle}", "capped_torus.angle")
    return {
        "angle": angle,
        "major": _pos(major, "capped_torus.major"),
        "minor": _pos(minor, "capped_torus.minor"),
    }


@primitive("sdBoxFrame", lambda a: [scaled(a["size"], 0.5), scaled(a["thickness"], 0.5)],
           radius=lambda a: 0.5 * norm(a["size"]))
def box_frame(size=1.0, thickness=0.05):
    """The edges of a box, as bars `thickness` thick."""
    return {
        "size": check_vector(size, 3, "box_frame.size", positive=True),
        "thickness": _pos(thickness, "box_frame.thickness"),
    }


@primitive("sdPyramid", lambda a: [a["height"]],
           radius=lambda a: max(math.sqrt(0.5), largest(a["height"])))
def pyramid(height=1.0):
    """A square pyramid: unit base on y = 0, apex at y = height."""
    return {"height": _pos(height, "pyramid.height")}


def _value(x) -> float:
    """The value a number or Param has now (validation of relations between arguments)."""
    return float(x.value if isinstance(x, Param) else x)


def _point_values(v) -> tuple[float, ...]:
    return tuple(_value(c) for c in v)


@primitive("sdVerticalCapsule", lambda a: [scaled(a["height"], 0.5), a["radius"]],
           radius=lambda a: max(0.5 * largest(a["height"]), largest(a["radius"])))
def vertical_capsule(height=1.0, radius=0.25):
    """A capsule along y, `height` in all (its round ends included)."""
    height = _pos(height, "vertical_capsule.height")
    radius = _pos(radius, "vertical_capsule.radius")
    if _value(height) < 2.0 * _value(radius):
        raise SceneError(f"height {_value(height)} is less than twice the radius",
                         "vertical_capsule.height")
    return {"height": height, "radius": radius}


@primitive("sdRoundedCylinder",
           lambda a: [a["radius"], scaled(a["height"], 0.5), a["rounding"]],
           radius=lambda a: math.hypot(largest(a["radius"]), 0.5 * largest(a["height"])))
def rounded_cylinder(radius=0.5, height=1.0, rounding=0.1):
    """A cylinder along y whose rims are rounded by `rounding` (its size stays radius x
    height)."""
    radius = _pos(radius, "rounded_cylinder.radius")
    height = _pos(height, "rounded_cylinder.height")
    rounding = check_number(rounding, "rounded_cylinder.rounding", nonnegative=True)
    if _value(rounding) > min(_value(radius), 0.5 * _value(height)):
        raise SceneError(f"rounding {_value(rounding)} is more than the radius or half the "
                         "height", "rounded_cylinder.rounding")
    return {"radius": radius, "height": height, "rounding": rounding}


@primitive("sdCappedConeAB", lambda a: [a["a"], a["b"], a["radius_a"], a["radius_b"]],
           radius=lambda a: max(norm(a["a"]), norm(a["b"]))
           + max(largest(a["radius_a"]), largest(a["radius_b"])))
def capped_cone(a=(0.0, -0.5, 0.0), b=(0.0, 0.5, 0.0), radius_a=0.5, radius_b=0.2):
    """A cone frustum between two points: radius_a at a, radius_b at b (0 = pointed)."""
    a, b = check_vector(a, 3, "capped_cone.a"), check_vector(b, 3, "capped_cone.b")
    if math.dist(_point_values(a), _point_values(b)) < 1e-9:
        raise SceneError("a and b must differ", "capped_cone.b")
    return {"a": a, "b": b,
            "radius_a": check_number(radius_a, "capped_cone.radius_a", nonnegative=True),
            "radius_b": check_number(radius_b, "capped_cone.radius_b", nonnegative=True)}


@primitive("sdRoundCone", lambda a: [a["radius1"], a["radius2"], a["height"]],
           radius=lambda a: 0.5 * largest(a["height"])
           + max(largest(a["radius1"]), largest(a["radius2"])))
def round_cone(radius1=0.5, radius2=0.2, height=1.0):
    """Two balls on the y axis, `height` apart (radius1 below, radius2 above), and the cone
    tangent to both."""
    r1 = check_number(radius1, "round_cone.radius1", nonnegative=True)
    r2 = check_number(radius2, "round_cone.radius2", nonnegative=True)
    height = _pos(height, "round_cone.height")
    if _value(height) <= abs(_value(r1) - _value(r2)):
        raise SceneError("height must be more than the difference of the radii (else one ball "
                         "holds the other)", "round_cone.height")
    return {"radius1": r1, "radius2": r2, "height": height}


def _angle(angle, where, most=360.0):
    if isinstance(angle, Param):
        raise SceneError("the angle cannot be a Param", where)
    angle = check_number(angle, where, positive=True)
    if angle > most:
        raise SceneError(f"must be at most {most:g} degrees, got {angle}", where)
    return angle


@primitive("sdSolidAngle", lambda a: [_half_angle_sincos(a), a["radius"]],
           radius=lambda a: largest(a["radius"]))
def solid_angle(angle=60.0, radius=1.0):
    """The part of a ball within a cone of `angle` degrees about +y (apex at the origin): a
    spherical sector."""
    return {"angle": _angle(angle, "solid_angle.angle"), "radius": _pos(radius,
                                                                        "solid_angle.radius")}


@primitive("sdRhombus", lambda a: [scaled(a["size"][0], 0.5), scaled(a["size"][2], 0.5),
                                   scaled(a["size"][1], 0.5), a["radius"]],
           radius=lambda a: 0.5 * math.hypot(max(largest(a["size"][0]), largest(a["size"][2])),
                                             largest(a["size"][1])))
def rhombus(size=(1.0, 0.2, 0.6), radius=0.05):
    """A rhombus slab: diagonals size[0] along x and size[2] along z, size[1] thick along y,
    edges rounded by `radius`."""
    size = check_vector(size, 3, "rhombus.size", positive=True)
    radius = check_number(radius, "rhombus.radius", nonnegative=True)
    if _value(radius) >= 0.5 * min(_value(size[0]), _value(size[2])):
        raise SceneError("radius must be less than half of each diagonal", "rhombus.radius")
    return {"size": size, "radius": radius}


def _cut(cut, radius, where):
    cut = check_number(cut, where)
    if abs(_value(cut)) >= _value(radius):
        raise SceneError(f"the cut must be within the radius, got {_value(cut)}", where)
    return cut


@primitive("sdCutSphere", lambda a: [a["radius"], a["cut"]],
           radius=lambda a: largest(a["radius"]))
def cut_sphere(radius=1.0, cut=0.0):
    """A ball cut flat by the plane y = cut; the part above it stays (cut=0: a dome)."""
    radius = _pos(radius, "cut_sphere.radius")
    return {"radius": radius, "cut": _cut(cut, radius, "cut_sphere.cut")}


@primitive("sdCutHollowSphere",
           lambda a: [a["radius"], a["cut"], scaled(a["thickness"], 0.5)],
           radius=lambda a: largest(a["radius"]) + 0.5 * largest(a["thickness"]))
def cut_hollow_sphere(radius=1.0, cut=0.5, thickness=0.1):
    """A bowl: the part of a sphere below the plane y = cut, as a skin `thickness` thick."""
    radius = _pos(radius, "cut_hollow_sphere.radius")
    return {"radius": radius, "cut": _cut(cut, radius, "cut_hollow_sphere.cut"),
            "thickness": _pos(thickness, "cut_hollow_sphere.thickness")}


@primitive("sdDeathStar", lambda a: [a["radius"], a["bite"], a["distance"]],
           radius=lambda a: largest(a["radius"]))
def death_star(radius=1.0, bite=0.6, distance=1.2):
    """A ball of `radius` with a ball of radius `bite`, centred `distance` along +x, carved
    out of it."""
    ra, rb = _pos(radius, "death_star.radius"), _pos(bite, "death_star.bite")
    d = _pos(distance, "death_star.distance")
    if not abs(_value(ra) - _value(rb)) < _value(d) < _value(ra) + _value(rb):
        raise SceneError("the two balls must cross: |radius - bite| < distance < radius + "
                         "bite", "death_star.distance")
    return {"radius": ra, "bite": rb, "distance": d}


@primitive("sdHorseshoe", lambda a: [_half_angle_sincos(a), a["radius"], a["length"],
                                     scaled(a["thickness"], 0.5)],
           radius=lambda a: math.hypot(largest(a["radius"]), largest(a["length"]))
           + 0.5 * norm(a["thickness"]))
def horseshoe(angle=240.0, radius=0.5, length=0.3, thickness=(0.15, 0.15)):
    """A horseshoe in the xy plane, open at -y: an arc of `angle` degrees and `radius`,
    straight legs `length` long at its ends; the cross-section is `thickness` (in the plane,
    along z)."""
    angle = _angle(angle, "horseshoe.angle")
    radius = _pos(radius, "horseshoe.radius")
    thickness = check_vector(thickness, 2, "horseshoe.thickness", positive=True)
    if 0.5 * _value(thickness[0]) >= _value(radius):
        raise SceneError("thickness[0] must be less than twice the radius",
                         "horseshoe.thickness")
    return {"angle": angle, "radius": radius,
            "length": check_number(length, "horseshoe.length", nonnegative=True),
            "thickness": thickness}


def _plate_thickness(t, where):
    return _pos(t, where)


@primitive("sdTriangle", lambda a: [a["a"], a["b"], a["c"], scaled(a["thickness"], 0.5)],
           radius=lambda a: max(norm(a["a"]), norm(a["b"]), norm(a["c"]))
           + 0.5 * largest(a["thickness"]))
def triangle(a=(-0.5, -0.4, 0.0), b=(0.5, -0.4, 0.0), c=(0.0, 0.5, 0.0), thickness=0.02):
    """A triangle through three points, as a plate `thickness` thick."""
    pts = [check_vector(v, 3, f"triangle.{n}") for v, n in ((a, "a"), (b, "b"), (c, "c"))]
    pa, pb, pc = (_point_values(v) for v in pts)
    if _norm3(_cross3(_sub3(pb, pa), _sub3(pc, pa))) < 1e-9:
        raise SceneError("the three points are on one line", "triangle")
    return {"a": pts[0], "b": pts[1], "c": pts[2],
            "thickness": _plate_thickness(thickness, "triangle.thickness")}


@primitive("sdQuad", lambda a: [a["a"], a["b"], a["c"], a["d"], scaled(a["thickness"], 0.5)],
           radius=lambda a: max(norm(a["a"]), norm(a["b"]), norm(a["c"]), norm(a["d"]))
           + 0.5 * largest(a["thickness"]))
def quad(a=(-0.5, -0.5, 0.0), b=(0.5, -0.5, 0.0), c=(0.5, 0.5, 0.0), d=(-0.5, 0.5, 0.0),
         thickness=0.02):
    """A flat convex quadrilateral through four points in order, as a plate `thickness`
    thick."""
    pts = [check_vector(v, 3, f"quad.{n}") for v, n in ((a, "a"), (b, "b"), (c, "c"), (d, "d"))]
    vals = [_point_values(v) for v in pts]
    normals = [_cross3(_sub3(vals[(i + 1) % 4], vals[i]), _sub3(vals[(i + 2) % 4], vals[i]))
               for i in range(4)]  # fmt: skip
    n0 = normals[0]
    size = max(_norm3(_sub3(v, vals[0])) for v in vals[1:])
    if _norm3(n0) < 1e-9 or any(_dot3(n, n0) <= 0.0 for n in normals):
        raise SceneError("the points must make a convex quadrilateral, in order", "quad")
    if abs(_dot3(_sub3(vals[3], vals[0]), n0)) > 1e-6 * size * _norm3(n0):
        raise SceneError("the four points must lie in one plane", "quad")
    return {"a": pts[0], "b": pts[1], "c": pts[2], "d": pts[3],
            "thickness": _plate_thickness(thickness, "quad.thickness")}


def _sub3(u, v):
    return (u[0] - v[0], u[1] - v[1], u[2] - v[2])


def _dot3(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _cross3(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _norm3(u):
    return math.sqrt(_dot3(u, u))


#: centre to face over centre to vertex: 1/3 for the tetrahedron, the same number for the
#: dodecahedron and the icosahedron (they are duals)
TETRA_INRADIUS = 1.0 / 3.0
DODECA_INRADIUS = math.sqrt((5.0 + 2.0 * math.sqrt(5.0)) / 15.0)


@primitive("sdTetrahedron", lambda a: [scaled(a["radius"], TETRA_INRADIUS)],
           radius=lambda a: largest(a["radius"]))
def tetrahedron(radius=1.0):
    """A regular tetrahedron; radius = centre to each vertex."""
    return {"radius": _pos(radius, "tetrahedron.radius")}


@primitive("sdDodecahedron", lambda a: [scaled(a["radius"], DODECA_INRADIUS)],
           radius=lambda a: largest(a["radius"]))
def dodecahedron(radius=1.0):
    """A regular dodecahedron; radius = centre to each vertex."""
    return {"radius": _pos(radius, "dodecahedron.radius")}


@primitive("sdIcosahedron", lambda a: [scaled(a["radius"], DODECA_INRADIUS)],
           radius=lambda a: largest(a["radius"]))
def icosahedron(radius=1.0):
    """A regular icosahedron; radius = centre to each vertex."""
    return {"radius": _pos(radius, "icosahedron.radius")}
