"""Primitives: sphere, box and rounded box on a plane floor."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-1.6, y=-0.3).material(color="#d9772b")
    | sr.box((1.0, 1.2, 0.8)).translate(y=-0.4).material(color="#2a9d8f")
    | sr.rounded_box((1.1, 0.9, 1.1), 0.2).translate(x=1.6, y=-0.55).material(color="#e9c46a")
    | sr.plane(y=-1).material(color="#b8b4ac", shininess=8, specular=0.05)
)
scene = sr.Scene(shapes, fog=sr.Fog(density=0.02))
