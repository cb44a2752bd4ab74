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
