"""Long shadows: a 6-unit post and a 3-unit one under a low light. The shadow of the tall post
reaches about 18 units across the floor, past the 64 x 0.1 = 6.4 units the chapter's shadow
march can travel."""

import sdfray as sr

floor = sr.plane().material(color="#d9d3c6", specular=0.0)
tall = sr.cylinder(0.18, 6.0).translate(y=3.0).material(color="#4a6fa5")
short = sr.box((0.4, 3.0, 0.4)).translate(x=1.5, y=1.5, z=-2.0).material(color="#a5574a")

scene = sr.Scene(
    floor | tall | short,
    camera=sr.Camera(position=(3.0, 5.0, 8.0), target=(-5.0, 0.5, -0.5), fov=60),
    lights=[sr.PointLight(position=(6.0, 8.0, 0.0))],
    shading=sr.Shading(fog=False),
)
