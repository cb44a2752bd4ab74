"""Lights: a single low directional light (long shadows reaching to the maxt limit)."""

import sdfray as sr

shapes = (
    sr.cylinder(0.3, 1.6).translate(x=-0.8, y=-0.2).material(color="#e76f51")
    | sr.box(0.7).translate(x=0.9, y=-0.65).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    lights=[sr.DirectionalLight(direction=(-1.0, -0.35, -0.3))],
    camera=sr.Camera(position=(0.0, 3.0, 6.0)),
)
