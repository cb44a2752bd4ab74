"""A code-CAD part: a flanged bearing bracket, built the way a CAD script builds it.

A rounded plate, a boss blended onto it with a smooth union (the `k` makes the fillet), a bore
through the boss, and four bolt holes made from one cylinder mirrored into each quadrant. The
brushed-metal material and the soft shadow on the bench make the preview read as a real part.

    sdfray render examples/bracket.py -o bracket.png
    sdfray render examples/bracket.py --view normals     # check the fillet is smooth
"""

import sdfray as sr

plate = sr.rounded_box((3.2, 0.35, 2.2), 0.12).translate(y=0.175)
boss = sr.cylinder(0.62, 1.1).translate(y=0.55)
body = sr.union(plate, boss, k=0.18)
bore = sr.cylinder(0.36, 2.0).translate(y=0.6)
bolt = sr.cylinder(0.13, 1.0).translate(x=1.22, z=0.72).mirror(x=True, z=True)
counterbore = sr.cylinder(0.22, 0.2).translate(x=1.22, y=0.35, z=0.72).mirror(x=True, z=True)
part = (body - bore - bolt - counterbore).material(color="#b9bec6", shininess=48, specular=0.55)

bench = sr.plane(y=0).material(color="#3b4048", shininess=16, specular=0.1)

scene = sr.Scene(
    part.rotate(-28, "y") | bench,
    camera=sr.Camera(position=(2.6, 3.0, 4.2), target=(0.0, 0.4, 0.0), fov=32),
    lights=[
        sr.PointLight(position=(3.0, 6.0, 3.0), color=(1.0, 0.96, 0.9), intensity=1.0, shadow_k=14),
        sr.DirectionalLight(
            direction=(0.7, -0.4, -0.6), color=(0.6, 0.7, 0.9), intensity=0.3, shadow_k=8
        ),
    ],
    fog=sr.Fog(density=0.02, color="#2a2e35"),
    ambient=(0.12, 0.13, 0.15),
)
