"""The built-in default scene: a still life that shows all six techniques at once —
curved and flat surfaces for the normals and diffuse falloff, shiny and matte materials for
the highlights, objects standing on a floor for shadows, contact corners for AO, and a floor
that runs to the horizon for the fog."""

from __future__ import annotations

from . import scene as sr


def default_scene() -> sr.Scene:
    floor = sr.plane(y=0).material(color="#b8b4ac", shininess=8, specular=0.05)
    # a glossy orange sphere melting into a small teal one: the blend mixes the materials too
    orange = (
        sr.sphere(0.9)
        .translate(x=-0.2, y=0.9)
        .material(color="#d9772b", shininess=64, specular=0.6)
    )
    teal = (
        sr.sphere(0.45)
        .translate(x=0.75, y=0.45, z=0.35)
        .material(color="#2a9d8f", shininess=32, specular=0.5)
    )
    blob = sr.union(orange, teal, k=0.35)
    # a matte rounded block and a standing brass ring: edges, a hole and floor contacts for AO
    block = (
        sr.rounded_box((1.1, 1.1, 1.1), 0.08)
        .rotate(30, "y")
        .translate(x=-2.3, y=0.55, z=-0.9)
        .material(color="#e9e4d8", shininess=16, specular=0.15)
    )
    ring = (
        sr.torus(0.55, 0.16)
        .rotate(70, "x")
        .rotate(-20, "y")
        .translate(x=2.0, y=0.58, z=-0.4)
        .material(color="#c9a227", shininess=96, specular=0.9)
    )
    # a slim cone farther back for depth
    cone = (
        sr.cone(1.6, 0.45, 0.05)
        .translate(x=0.9, y=0.8, z=-2.6)
        .material(color="#7d5ba6", shininess=24, specular=0.4)
    )
    shapes = blob | block | ring | cone | floor
    return sr.Scene(
        shapes,
        camera=sr.Camera(position=(0.6, 2.3, 6.6), target=(0.0, 0.6, -0.4), fov=42),
        lights=[
            sr.PointLight(
                position=(4.0, 6.0, 4.0), color=(1.0, 0.93, 0.82), intensity=1.25, shadow_k=12
            ),
            sr.DirectionalLight(
                direction=(0.6, -0.5, -0.4), color=(0.55, 0.65, 0.85), intensity=0.3, shadow_k=6
            ),
        ],
        fog=sr.Fog(density=0.018, color=(0.72, 0.78, 0.86)),
        ambient=(0.06, 0.065, 0.08),
    )
