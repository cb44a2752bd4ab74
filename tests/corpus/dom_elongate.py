"""Domain: elongate stretches a sphere into a rounded slab and a torus into a stadium."""

import sdfray as sr

shapes = (
    sr.sphere(0.4).elongate((0.6, 0.0, 0.3)).translate(x=-1.2, y=-0.5).material(color="#f4a261")
    | sr.torus(0.4, 0.12)
    .elongate((0.0, 0.0, 0.5))
    .translate(x=1.2, y=-0.85)
    .material(color="#457b9d")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 2.5, 5.0)))
