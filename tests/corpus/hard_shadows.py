"""Feature toggle: hard shadows (shading.hard_shadows = True): any hit is full shadow."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-0.7, y=-0.1).material(color="#d9772b")
    | sr.torus(0.45, 0.15).translate(x=0.9, y=-0.5).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, shading=sr.Shading(hard_shadows=True))
