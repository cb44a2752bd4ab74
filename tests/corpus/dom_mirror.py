"""Domain: mirror in x and z (one off-centre shape becomes four)."""

import sdfray as sr

arm = sr.capsule((0.3, -0.9, 0.3), (1.0, 0.2, 0.8), 0.2).material(color="#e63946")
scene = sr.Scene(
    arm.mirror("xz") | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(1.0, 2.5, 5.0)),
)
