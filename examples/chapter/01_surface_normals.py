"""Surface normals: which way does the surface face?

An SDF stores no normals, but it does not need to: the gradient of a distance field points
straight away from the nearest surface, so six samples around a point (one pair per axis,
central differences) give the normal anywhere. Here it is painted as colour, n*0.5+0.5:
red grows with +X, green with +Y, blue with +Z (towards the camera).

Look at: the sphere is blue in the middle (it faces us), red on its right, green on top; the
flat floor is one flat green, because its normal is +Y everywhere; each face of the box is
one flat colour; the torus runs through every direction. Raise the sampling distance
(normal_eps) and sharp edges go soft: the six samples reach past the corner.

    sdfray render examples/chapter/01_surface_normals.py --view normals
    sdfray sweep examples/chapter/01_surface_normals.py --view normals \
        --param shading.normal_eps=0.001,0.05,0.2
"""

import sdfray as sr

ball = sr.sphere(1.0).translate(y=1.0).material(color="#d0d0d0")
block = (
    sr.box((1.1, 1.1, 1.1))
    .rotate(35, "y")
    .rotate(20, "x")
    .translate(x=2.4, y=0.8, z=-0.4)
    .material(color="#d0d0d0")
)
ring = (
    sr.torus(0.6, 0.22)
    .rotate(60, "x")
    .rotate(25, "y")
    .translate(x=-2.4, y=0.85, z=-0.3)
    .material(color="#d0d0d0")
)
floor = sr.plane(y=0).material(color="#a0a0a0", specular=0.0)

scene = sr.Scene(
    ball | block | ring | floor,
    camera=sr.Camera(position=(0.0, 2.2, 7.0), target=(0.0, 0.8, 0.0), fov=40),
    lights=[sr.PointLight(position=(3.0, 5.0, 4.0))],
    shading=sr.Shading.chapter(),  # the chapter's code, literally
)
