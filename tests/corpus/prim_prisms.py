"""Primitives: hexagonal and triangular prisms (axis along z)."""

import sdfray as sr

shapes = (
    sr.hex_prism(0.6, 1.2).rotate(25, "y").translate(x=-1.2, y=-0.4).material(color="#264653")
    | sr.tri_prism(0.9, 1.4).rotate(-30, "y").translate(x=1.2, y=-0.55).material(color="#e76f51")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 1.8, 6.0)))
