"""Lights: two point lights, one close and bright (its shadow rays stop at the light)."""

import sdfray as sr

shapes = sr.sphere(0.6).translate(y=-0.4).material(
    color="#f1faee", shininess=64, specular=0.7
) | sr.plane(y=-1).material(color="#b8b4ac")
scene = sr.Scene(
    shapes,
    lights=[
        sr.PointLight(position=(1.2, 0.6, 1.0), intensity=0.9),
        sr.PointLight(position=(-4.0, 5.0, 2.0), color=(0.6, 0.7, 1.0), intensity=0.6),
    ],
)
