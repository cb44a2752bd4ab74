"""Params: live numbers (uniforms) in a radius, a scaled size, a position, a smooth k, a twist
and a rotation angle, one of them overridden by param_values."""

import sdfray as sr

r = sr.Param("radius", 0.6, 0.2, 1.0)
size = sr.Param("size", 0.9, 0.3, 1.5)
k = sr.Param("blend", 0.3, 0.0, 0.8)
shapes = sr.union(
    sr.sphere(r).translate(x=sr.Param("x", -0.5, -1.0, 1.0)),
    sr.box(size).rotate(sr.Param("angle", 20.0, 0.0, 90.0), "y").translate(x=0.5),
    k=k,
).twist(sr.Param("twist", 0.3, 0.0, 2.0)).material(color="#e76f51") | sr.plane(y=-1).material(
    color="#b8b4ac"
)
scene = sr.Scene(shapes, param_values={"radius": 0.75})
