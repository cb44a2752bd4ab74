"""Operator: smooth intersection of a box and a sphere (k = 0.3)."""

import sdfray as sr

shape = sr.intersection(sr.box(1.5).rotate(30, "y"), sr.sphere(1.0), k=0.3).material(
    color="#2a9d8f", shininess=64
)
scene = sr.Scene(
    shape | sr.plane(y=-1).material(color="#b8b4ac"), camera=sr.Camera(position=(1.0, 2.0, 5.0))
)
