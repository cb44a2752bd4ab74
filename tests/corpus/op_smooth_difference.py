"""Operator: smooth difference, a rounded groove cut by a torus (k = 0.2)."""

import sdfray as sr

body = sr.cylinder(0.9, 1.4).material(color="#e9c46a")
groove = sr.torus(0.9, 0.25)
scene = sr.Scene(
    sr.difference(body, groove, k=0.2).translate(y=-0.3) | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.0, 2.2, 5.0)),
)
