"""3x3 anti-aliasing refined at edges only (the default aa_edges), ACES tone mapping."""

import sdfray as sr

shapes = (
    sr.box(0.6).rotate(35, "y").translate(x=-0.6, y=-0.4).material(color="#5b7fa6")
    | sr.sphere(0.5).translate(x=0.7, y=-0.5).material(color="#d9772b", shininess=48)
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, shading=sr.Shading(aa=3, tone_map=2))
