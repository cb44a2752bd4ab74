"""Operator: hard difference (a box with a spherical bite and a drilled hole)."""

import sdfray as sr

body = sr.box((1.6, 1.2, 1.2)).rotate(-25, "y").material(color="#e9c46a")
bite = sr.sphere(0.75).translate(x=0.7, y=0.5, z=0.5).material(color="#e63946")
hole = sr.cylinder(0.3, 3.0).rotate(90, "x")
scene = sr.Scene(
    sr.difference(body, bite, hole) | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(1.0, 2.0, 5.0)),
)
