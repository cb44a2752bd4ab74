"""Lights: four coloured lights, two point and two directional, each with its own shadow k."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-0.8, y=-0.3).material(color="#eeeeee")
    | sr.torus(0.5, 0.18).rotate(60, "x").translate(x=0.9, y=-0.3)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    lights=[
        sr.PointLight(position=(3.0, 4.0, 2.0), color=(1.0, 0.4, 0.3), intensity=0.8, shadow_k=4),
        sr.PointLight(position=(-3.0, 2.5, 3.0), color=(0.3, 0.5, 1.0), intensity=0.7),
        sr.DirectionalLight(
            direction=(0.2, -1.0, -0.4), color=(0.4, 1.0, 0.5), intensity=0.5, shadow_k=24
        ),
        sr.DirectionalLight(direction=(-1.0, -0.5, 0.2), color=(1.0, 0.9, 0.6), intensity=0.3),
    ],
)
