"""Primitives: chain link and capped torus (a torus arc)."""

import sdfray as sr

shapes = (
    sr.link(0.6, 0.45, 0.14).rotate(30, "y").translate(x=-1.3, y=0.0).material(color="#8d99ae")
    | sr.capped_torus(220, 0.8, 0.18)
    .rotate(-20, "y")
    .translate(x=1.2, y=0.0)
    .material(color="#c9a227", shininess=80, specular=0.8)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes)
