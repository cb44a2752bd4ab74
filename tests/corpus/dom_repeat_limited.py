"""Domain: limited repetition, a 5 x 3 grid of boxes (count = copies on each side)."""

import sdfray as sr

grid = sr.rounded_box(0.5, 0.08).repeat((1.0, 0.0, 1.2), count=(2, 0, 1)).translate(y=-0.75)
scene = sr.Scene(
    grid.material(color="#457b9d") | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.5, 2.5, 5.5), target=(0.0, -0.6, 0.0)),
)
