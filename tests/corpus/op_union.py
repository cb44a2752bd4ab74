"""Operator: hard union of overlapping shapes (each keeps its material)."""

import sdfray as sr

a = sr.sphere(0.8).translate(x=-0.4).material(color="#d9772b")
b = sr.box(1.1).rotate(30, "y").translate(x=0.5, y=-0.2).material(color="#2a9d8f")
scene = sr.Scene(sr.union(a, b) | sr.plane(y=-1).material(color="#b8b4ac"))
