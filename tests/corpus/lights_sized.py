"""Lights with a size: a point light of radius 0.4 and a sun of angular radius 0.04, whose
two-sided soft shadows take k from that size; a thin plate whose shadow the probes across
the shadow ray must keep dark."""

import sdfray as sr

shapes = (
    sr.sphere(0.6).translate(x=-0.8, y=-0.4).material(color="#d9772b")
    | sr.box((1.2, 0.04, 0.9)).translate(x=0.8, y=0.1).material(color="#2a9d8f")
    | sr.cylinder(0.06, 1.1).translate(x=0.8, y=-0.45)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    lights=[sr.PointLight(position=(2.5, 4.0, 3.0), radius=0.4),
            sr.DirectionalLight(direction=(0.4, -1.0, -0.3), intensity=0.5, radius=0.04)],
    shading=sr.Shading(two_sided_shadows=True),
)
