"""Operator: smooth union of three spheres (k = 0.4)."""

import sdfray as sr

m = sr.Material(color="#d9772b", shininess=48, specular=0.6)
blob = sr.union(
    sr.sphere(0.7).translate(x=-0.7).material(m),
    sr.sphere(0.55).translate(x=0.5, y=0.3),
    sr.sphere(0.4).translate(x=0.2, y=-0.4, z=0.5),
    k=0.4,
)
scene = sr.Scene(blob | sr.plane(y=-1).material(color="#b8b4ac"))
