"""Lights: three, a warm key (point), a cool fill and a rim (directional), each its own k."""

import sdfray as sr

shapes = (
    sr.rounded_box((0.9, 1.3, 0.9), 0.15).rotate(35, "y").translate(x=-0.6, y=-0.35)
    | sr.sphere(0.45).translate(x=0.9, y=-0.55, z=0.4).material(color="#e9c46a", shininess=80)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    lights=[
        sr.PointLight(position=(3.0, 5.0, 4.0), color=(1.0, 0.85, 0.7), intensity=0.9, shadow_k=16),
        sr.DirectionalLight(direction=(1.0, -0.6, -0.5), color=(0.5, 0.6, 1.0), intensity=0.4),
        sr.DirectionalLight(
            direction=(0.2, -0.4, 1.0), color=(1.0, 1.0, 1.0), intensity=0.3, shadow_k=3
        ),
    ],
)
