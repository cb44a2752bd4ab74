"""Primitives: a triangle and a quad as thin plates; tetrahedron, dodecahedron, icosahedron."""

import sdfray as sr

shapes = (
    sr.triangle((-2.4, -0.9, 0.2), (-1.5, -0.9, -0.3), (-1.9, 0.2, 0.0), 0.08)
    .material(color="#2a9d8f")
    | sr.quad((-1.2, -0.9, 0.27), (-0.3, -0.9, 0.27), (-0.4, 0.1, -0.03), (-1.1, 0.0, 0.0), 0.08)
    .material(color="#e9c46a")
    | sr.tetrahedron(0.6).rotate(20, "y").translate(x=0.3, y=-0.5).material(color="#e76f51")
    | sr.dodecahedron(0.5).translate(x=1.3, y=-0.5).material(color="#8d99ae")
    | sr.icosahedron(0.5).rotate(15, "x").translate(x=2.3, y=-0.5).material(color="#c9a227")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 1.5, 6.0)))
