"""Domain: infinite repetition of a sphere over the floor (x and z), fading into fog."""

import sdfray as sr

balls = sr.sphere(0.35).translate(y=-0.65).repeat((1.5, 0.0, 1.5)).material(color="#d9772b")
scene = sr.Scene(
    balls | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.3, 1.5, 6.0), target=(0.0, -0.5, 0.0)),
    fog=sr.Fog(density=0.06),
)
