"""Forty primitives (not a repeat): a scene this large gets getNormal's loop form
(#define UNROLL_NORMALS 0 from codegen) instead of the six inlined taps."""

import sdfray as sr

shapes = sr.plane(y=-1).material(color="#b8b4ac")
for i in range(40):
    x, z = i % 8 - 3.5, i // 8 - 2.0
    shape = sr.sphere(0.22) if i % 2 == 0 else sr.box(0.36).rotate(15.0 * i, "y")
    color = ("#d9772b", "#2a9d8f", "#e9c46a", "#457b9d")[i % 4]
    shapes = shapes | shape.translate(x=0.6 * x, y=-0.75, z=0.6 * z).material(color=color)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 2.5, 5.0), target=(0.0, -0.8, 0.0)))
