"""Operator: hard intersection of a sphere and a box (a rounded cube)."""

import sdfray as sr

a = sr.sphere(0.95).material(color="#d9772b")
b = sr.box(1.4).rotate(25, "y").material(color="#2a9d8f")
scene = sr.Scene(
    sr.intersection(a, b) | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(1.5, 2.0, 5.0)),
)
