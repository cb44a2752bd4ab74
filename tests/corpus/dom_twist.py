"""Domain: a box twisted about y (k radians per unit of height)."""

import sdfray as sr

tower = sr.box((0.9, 2.0, 0.9)).twist(1.2).translate(y=0.0).material(color="#2a9d8f")
scene = sr.Scene(
    tower | sr.plane(y=-1).material(color="#b8b4ac"), camera=sr.Camera(position=(0.0, 1.5, 5.0))
)
