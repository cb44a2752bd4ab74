"""Materials: one material used twice, a shape with no material (the default), and a floor."""

import sdfray as sr

gold = sr.Material(color="#c9a227", shininess=96, specular=0.9)
shapes = (
    sr.sphere(0.5).translate(x=-1.4, y=-0.5).material(gold)
    | sr.sphere(0.5).translate(x=1.4, y=-0.5).material(gold)
    | sr.octahedron(0.6).translate(y=-0.4)
    | sr.plane(y=-1).material(color="#6d6875", shininess=4, specular=0.0)
)
scene = sr.Scene(shapes, ambient=0.25)
