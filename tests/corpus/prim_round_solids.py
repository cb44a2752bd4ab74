"""Primitives: torus, capsule and cylinder."""

import sdfray as sr

shapes = (
    sr.torus(0.6, 0.2).translate(x=-1.7, y=-0.8).material(color="#c9a227", shininess=96)
    | sr.capsule((-0.4, -0.7, 0.0), (0.4, 0.5, 0.2), 0.3).material(color="#d9772b")
    | sr.cylinder(0.5, 1.4).translate(x=1.7, y=-0.3).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes)
