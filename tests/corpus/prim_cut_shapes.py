"""Primitives: cut sphere, bowl (cut hollow sphere), death star, rhombus and horseshoe."""

import sdfray as sr

shapes = (
    sr.cut_sphere(0.6, -0.2).translate(x=-2.0, y=-0.8).material(color="#2a9d8f")
    | sr.cut_hollow_sphere(0.6, 0.3, 0.06).translate(x=-0.9, y=-0.4).material(color="#e9c46a")
    | sr.death_star(0.6, 0.45, 0.6).rotate(-60, "y").translate(y=-0.3).material(color="#8d99ae")
    | sr.rhombus((0.9, 0.15, 0.6), 0.04).translate(x=1.0, y=-0.9).material(color="#e76f51")
    | sr.horseshoe(250, 0.35, 0.25, (0.1, 0.12)).translate(x=2.0, y=-0.3)
    .material(color="#c9a227", shininess=80, specular=0.8)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.5, 1.5, 6.0)))
