"""The CSG example of fogleman/sdf's README, in sdfray: a sphere cut by a box, with three
cylinders drilled through it along x, y and z.

    sdfray render examples/modeling/csg.py -o csg.png
"""

import sdfray as sr

f = sr.sphere(1) & sr.box(1.5)
c = sr.cylinder(0.5, 3.0)  # fogleman's cylinder is infinite; 3 is longer than the part
f -= c.orient("x") | c.orient("y") | c.orient("z")

scene = sr.Scene(
    f.material(color="#d9772b", shininess=48, specular=0.5).rotate(-8, "y").translate(y=0.05)
    | sr.plane(y=-1.0).material(color="#d8d4cc", specular=0.05),
    camera=sr.Camera(position=(3.0, 3.4, 4.0), target=(0, -0.2, 0), fov=40),
    lights=[sr.PointLight(position=(3, 5, 4), shadow_k=10)],
    fog=sr.Fog(density=0.03, color=(0.8, 0.84, 0.9)),
    # 3 x 3 samples at edges: along the part's sharp creases the normal's taps straddle both
    # faces within normal_eps, a glinting band about 1/8 pixel wide at 1280x720; one of the
    # default 4 samples landing in it lit a lone dot, one of 9 moves the pixel by too little
    shading=sr.Shading(aa=3),
)
