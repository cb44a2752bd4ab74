"""Materials: a smooth union blends the colours, shininess and specular of its sides."""

import sdfray as sr

hot = sr.sphere(0.75).translate(x=-0.55).material(color="#e63946", shininess=8, specular=0.1)
cold = (
    sr.box(1.0)
    .rotate(20, "y")
    .translate(x=0.6)
    .material(color="#1d3557", shininess=96, specular=0.9)
)
scene = sr.Scene(
    sr.union(hot, cold, k=0.6) | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.0, 1.0, 4.5)),
)
