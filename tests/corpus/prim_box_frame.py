"""Primitive: the edges of a box, turned so all three bar directions show."""

import sdfray as sr

shapes = sr.box_frame((1.6, 1.2, 1.4), 0.12).rotate(euler=(15, 35, 0)).translate(y=0.1).material(
    color="#457b9d"
) | sr.plane(y=-1).material(color="#b8b4ac")
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 1.2, 5.0)))
