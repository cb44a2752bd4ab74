"""Transforms: translate (vector and keyword forms) and uniform scale."""

import sdfray as sr

base = sr.torus(0.5, 0.18).material(color="#c9a227")
shapes = (
    base.translate((-1.6, -0.8, 0.0))
    | base.scale(1.6).translate(y=-0.7)
    | base.scale(0.6).translate(x=1.6, y=-0.85, z=0.5)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 2.5, 5.5)))
