"""An overhang: a table top on thin legs with a ball beneath. The top is far above the floor
it shadows, so the penumbra is wide; under it the AO sees a ceiling the chapter's samples along
the normal cannot reach."""

import sdfray as sr

floor = sr.plane().material(color="#d4cec2", specular=0.0)
top = sr.box((2.6, 0.12, 1.6)).translate(y=1.2)
legs = sr.cylinder(0.06, 1.2).translate(x=-1.2, y=0.6, z=-0.7)
for x, z in ((1.2, -0.7), (-1.2, 0.7), (1.2, 0.7)):
    legs = legs | sr.cylinder(0.06, 1.2).translate(x=x, y=0.6, z=z)
ball = sr.sphere(0.35).translate(x=0.3, y=0.35, z=0.1).material(color="#c8553d")

scene = sr.Scene(
    floor | (top | legs).material(color="#9a7b5b") | ball,
    camera=sr.Camera(position=(1.0, 2.4, 5.0), target=(0.0, 0.5, 0.0), fov=45),
    lights=[sr.PointLight(position=(3.0, 5.5, 2.0))],
    shading=sr.Shading(fog=False),
)
