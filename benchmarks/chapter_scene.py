"""The chapter scene in sdfray's API: the same objects, light and constants as the
hand-written peers in benchmarks/peers/ (chapter.glsl, numpy_chapter.py, numba_chapter.py)."""

from __future__ import annotations

import sdfray as sr

CAMERA = dict(position=(0.0, 1.5, 6.0), target=(0.0, 0.0, 0.0), fov=45.0)
LIGHT = (4.0, 5.0, 3.0)


def chapter_scene() -> sr.Scene:
    def mat(rgb):
        return dict(color=rgb, shininess=32.0, specular=0.5)

    shapes = (
        sr.plane(y=-1).material(**mat((0.7, 0.7, 0.7)))
        | sr.sphere(1.0).material(**mat((0.8, 0.3, 0.2)))
        | sr.box(1.2).translate(x=-2.2, y=-0.4, z=0.3).material(**mat((0.2, 0.5, 0.8)))
        | sr.sphere(0.4).translate(x=1.7, y=-0.6, z=0.9).material(**mat((0.9, 0.8, 0.3)))
    )
    return sr.Scene(
        shapes,
        camera=sr.Camera(**CAMERA),
        lights=[sr.PointLight(position=LIGHT, shadow_k=8.0)],
        fog=sr.Fog(density=0.05, color=(0.6, 0.7, 0.8)),
        ambient=0.15,
        background=(0.6, 0.7, 0.8),
    )


def sphere_field(n: int) -> sr.Scene:
    """N primitives (alternating spheres and boxes) on a grid over a floor plane: cost growth."""
    side = max(1, round(n**0.5))
    shapes = [sr.plane(y=-1).material(color=(0.7, 0.7, 0.7))]
    for i in range(n):
        x, z = i % side, i // side
        pos = dict(x=(x - side / 2) * 0.5, y=-0.8, z=-(z - side / 2) * 0.5)
        shape = sr.sphere(0.18) if i % 2 == 0 else sr.box(0.3)
        shapes.append(shape.translate(**pos).material(color=(0.8, 0.4, 0.2)))
    sdf = shapes[0]
    for s in shapes[1:]:
        sdf = sdf | s
    return sr.Scene(
        sdf,
        camera=sr.Camera(position=(0, 3, 8), target=(0, -0.8, 0), fov=50),
        lights=[sr.PointLight(position=LIGHT)],
        fog=sr.Fog(density=0.02),
    )
