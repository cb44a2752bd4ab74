"""Primitives: vertical capsule, rounded cylinder, a cone between two points, round cone and
solid angle."""

import sdfray as sr

shapes = (
    sr.vertical_capsule(1.2, 0.3).translate(x=-2.0, y=-0.4).material(color="#2a9d8f")
    | sr.rounded_cylinder(0.45, 1.0, 0.12).translate(x=-1.0, y=-0.5).material(color="#e9c46a")
    | sr.capped_cone((-0.3, -1.0, 0.0), (0.3, 0.2, -0.2), 0.45, 0.1).material(color="#e76f51")
    | sr.round_cone(0.4, 0.15, 0.9).translate(x=1.0, y=-0.6).material(color="#8d99ae")
    | sr.solid_angle(80, 0.9).translate(x=2.0, y=-1.0).material(color="#c9a227")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.5, 1.5, 6.0)))
