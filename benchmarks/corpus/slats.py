"""Thin occluders: a grate of slats 0.06 thick over the floor. A shadow ray may pass a slat
within the chapter's minimum step (0.02), and k*h/t darkens the gaps between close slats."""

import sdfray as sr

floor = sr.plane().material(color="#d8d2c4", specular=0.0)
slats = sr.box((3.2, 0.06, 0.12)).translate(y=1.6, z=-1.4)
for i in range(1, 9):
    slats = slats | sr.box((3.2, 0.06, 0.12)).translate(y=1.6, z=-1.4 + 0.35 * i)
posts = (sr.box((0.1, 1.6, 0.1)).translate(x=-1.55, y=0.8, z=-1.45)
         | sr.box((0.1, 1.6, 0.1)).translate(x=1.55, y=0.8, z=1.45))

scene = sr.Scene(
    floor | (slats | posts).material(color="#7a6048"),
    camera=sr.Camera(position=(0.0, 4.2, 5.0), target=(0.0, 0.3, 0.0), fov=50),
    lights=[sr.PointLight(position=(-2.0, 6.0, 1.0))],
    shading=sr.Shading(fog=False),
)
