"""2D shapes made solid: the README's picture of them.

The back row is each 2D shape extruded (circle, rectangle, rounded rectangle, hexagon, a star
polygon, a segment, an arc, an ellipse); the front row the other ways to make a solid: a
rectangle extruded with a twist, a hexagon morphing into a circle, a circle revolved into a
torus, and a rounded shell of a rectangle. Every shape stands on the floor, its extrusion axis
(z) turned to the world's y.

    sdfray render examples/shapes2d.py -o shapes2d.png --size 800x300
"""

import numpy as np

import sdfray as sr

orange = dict(color="#e07a30", shininess=32, specular=0.3)
teal = dict(color="#1f9c8e", shininess=48, specular=0.4)

angles = np.radians(90 + 36 * np.arange(10))
radii = np.where(np.arange(10) % 2 == 0, 0.4, 0.17)
star = np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)

flat = [
    sr.circle(0.33),
    sr.rectangle((0.6, 0.45)),
    sr.rounded_rectangle((0.6, 0.45), 0.12),
    sr.hexagon(0.38),
    sr.polygon(star),
    sr.segment((-0.3, -0.2), (0.3, 0.2), 0.12),
    sr.arc(0.3, 220.0, 0.1),
    sr.ellipse((0.7, 0.36)),
]
back = [s.extrude(0.2) for s in flat]


def standing(solid, height):
    """An extrusion (along z, centred) turned to stand on the floor."""
    return solid.rotate(-90, "x").translate(y=height / 2)


front = [
    standing(sr.rectangle(0.45).extrude(0.7, twist=90), 0.7),
    standing(sr.hexagon(0.33).extrude_to(sr.circle(0.18), 0.7, "smoothstep"), 0.7),
    sr.circle(0.1).revolve(0.25).translate(y=0.1),  # revolve turns about y already
    standing(sr.rounded_rectangle((0.6, 0.45), 0.15).shell(0.05).extrude(0.35), 0.35),
]
parts = [standing(s, 0.2).translate(x=-3.15 + 0.9 * i, z=-0.6).material(**orange)
         for i, s in enumerate(back)]
parts += [s.translate(x=-1.8 + 1.2 * i, z=0.6).material(**teal) for i, s in enumerate(front)]

scene = sr.Scene(
    sr.union(*parts) | sr.plane(y=0).material(color="#e4ded4", specular=0.05),
    camera=sr.Camera(position=(0, 2.7, 2.9), target=(0, 0.05, 0.05), fov=42),
    # a light of a size: the soft shadow takes its penumbra from it (README "Picture quality")
    lights=[sr.PointLight(position=(-3, 6, 4), intensity=1.1, radius=0.25)],
    fog=sr.Fog(density=0.02, color=(0.9, 0.88, 0.85)),
)
