"""Full lighting: every technique at once, and what each one adds.

Diffuse gives form, specular gives material, shadows ground things on the floor, ambient
occlusion adds contact and depth in the corners, and fog gives distance and mood. None of
them alone makes a convincing picture; the combination does.

Look at: in the contact sheet, turn each feature off in turn. Without diffuse the scene goes
flat and grey; without specular the glossy ball and the brass ring turn to chalk; without
shadows the objects float above the floor; without AO the contact points and the crevice
under the arch look pasted on; without fog the floor ends in a hard horizon.

    sdfray sheet examples/chapter/07_full_lighting.py
    sdfray render examples/chapter/07_full_lighting.py --no-shadows
"""

import sdfray as sr

floor = sr.plane(y=0).material(color="#b9b3a7", shininess=8, specular=0.05)
ball = (
    sr.sphere(0.8)
    .translate(x=-0.3, y=0.8, z=0.2)
    .material(color="#c1442e", shininess=80, specular=0.7)
)
arch = (
    (sr.box((1.8, 1.2, 0.6)) - sr.cylinder(0.5, 1.0).rotate(90, "x").translate(y=-0.35))
    .round(0.04)
    .rotate(-25, "y")
    .translate(x=-2.4, y=0.6, z=-1.2)
    .material(color="#e6e0d2", shininess=12, specular=0.1)
)
ring = (
    sr.torus(0.55, 0.17)
    .rotate(80, "x")
    .rotate(-30, "y")
    .translate(x=1.6, y=0.72, z=0.0)
    .material(color="#c9a227", shininess=120, specular=0.9)
)
pillar = (
    sr.rounded_box((0.6, 1.9, 0.6), 0.06)
    .translate(x=3.2, y=0.95, z=-2.4)
    .material(color="#5b7fa6", shininess=24, specular=0.3)
)

scene = sr.Scene(
    floor | ball | arch | ring | pillar,
    camera=sr.Camera(position=(0.3, 1.9, 5.6), target=(-0.1, 0.7, -0.6), fov=36),
    lights=[
        sr.PointLight(
            position=(4.0, 6.0, 3.5), color=(1.0, 0.94, 0.84), intensity=1.0, shadow_k=10
        ),
        sr.DirectionalLight(
            direction=(0.5, -0.6, -0.5), color=(0.55, 0.65, 0.85), intensity=0.3, shadow_k=6
        ),
    ],
    fog=sr.Fog(density=0.025, color=(0.72, 0.77, 0.84)),
    ambient=(0.12, 0.13, 0.15),
    shading=sr.Shading.chapter(),  # the chapter's code, literally
)
