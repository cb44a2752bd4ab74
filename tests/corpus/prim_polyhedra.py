"""Primitives: octahedron and square pyramid (flat faces, sharp edges)."""

import sdfray as sr

shapes = (
    sr.octahedron(0.9).rotate(20, "y").translate(x=-1.2, y=-0.1).material(color="#e9c46a")
    | sr.pyramid(1.3).scale(1.4).translate(x=1.2, y=-1.0).material(color="#f4a261")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(1.0, 2.0, 5.5)))
