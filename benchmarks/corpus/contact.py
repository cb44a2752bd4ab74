"""Contact-heavy: balls resting on the floor and on each other, a box with a ball on top, a
torus lying flat. Where shapes touch, the soft shadow's near misses and the AO's samples along
the normal see the neighbour at once: the approximations' hardest case."""

import sdfray as sr

floor = sr.plane().material(color="#d6d0c4", specular=0.0)
balls = (
    sr.sphere(0.7).translate(x=-1.5, y=0.7, z=0.0)
    | sr.sphere(0.45).translate(x=-0.4, y=0.45, z=0.45)
    | sr.sphere(0.3).translate(x=-1.05, y=1.68, z=0.1)
).material(color="#c0674a", specular=0.2)
block = sr.box((1.0, 1.0, 1.0)).translate(x=1.0, y=0.5, z=-0.4).material(color="#8fa3b8")
on_top = sr.sphere(0.35).translate(x=1.0, y=1.35, z=-0.4).material(color="#e2c36b")
ring = sr.torus(0.45, 0.14).translate(x=0.3, y=0.14, z=1.3).material(color="#6d8f5e")

scene = sr.Scene(
    floor | balls | block | on_top | ring,
    camera=sr.Camera(position=(0.5, 2.6, 5.2), target=(0.0, 0.5, 0.0), fov=45),
    lights=[sr.PointLight(position=(2.5, 5.0, 2.5))],
    shading=sr.Shading(fog=False),
)
