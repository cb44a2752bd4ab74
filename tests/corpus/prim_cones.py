"""Primitives: a pointed cone, a cone frustum and an ellipsoid."""

import sdfray as sr

shapes = (
    sr.cone(1.6, 0.6, 0.0).translate(x=-1.7, y=-0.2).material(color="#7d5ba6")
    | sr.cone(1.2, 0.3, 0.7).translate(y=-0.4).material(color="#e76f51")
    | sr.ellipsoid((0.8, 0.45, 0.6)).translate(x=1.7, y=-0.55).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.5, 1.5, 6.0)))
