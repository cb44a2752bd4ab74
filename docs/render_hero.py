"""Render the README's hero image (the built-in default scene) and the per-primitive
thumbnails: python docs/render_hero.py"""

from __future__ import annotations

from pathlib import Path

import sdfray as sr
from sdfray.default_scene import default_scene

IMAGES = Path(__file__).parent / "images"

# one small scene per primitive, shown in the README's reference table
PRIMITIVES = {
    "sphere": sr.sphere(0.8),
    "box": sr.box(1.2),
    "rounded_box": sr.rounded_box(1.2, 0.2),
    "torus": sr.torus(0.7, 0.25).rotate(60, "x"),
    "capsule": sr.capsule((-0.6, -0.4, 0), (0.6, 0.4, 0), 0.3),
    "cylinder": sr.cylinder(0.6, 1.4),
    "cone": sr.cone(1.5, 0.7, 0.1),
    "ellipsoid": sr.ellipsoid((1.0, 0.55, 0.6)),
    "octahedron": sr.octahedron(0.9),
    "hex_prism": sr.hex_prism(0.6, 1.2).rotate(30, "y"),
    "tri_prism": sr.tri_prism(0.7, 1.2).rotate(30, "y"),
    "link": sr.link(0.6, 0.4, 0.14).rotate(30, "y"),
    "capped_torus": sr.capped_torus(240, 0.7, 0.18),
    "box_frame": sr.box_frame(1.3, 0.12).rotate(30, "y"),
    "pyramid": sr.pyramid(1.3).translate(y=-0.6).scale(1.2),
    "vertical_capsule": sr.vertical_capsule(1.6, 0.35),
    "rounded_cylinder": sr.rounded_cylinder(0.6, 1.3, 0.15),
    "capped_cone": sr.capped_cone((-0.5, -0.6, 0.0), (0.4, 0.6, 0.0), 0.55, 0.2),
    "round_cone": sr.round_cone(0.5, 0.2, 1.0),
    "solid_angle": sr.solid_angle(80, 1.2).translate(y=-0.7),
    "rhombus": sr.rhombus((1.6, 0.3, 1.0), 0.08).rotate(50, "x").rotate(30, "y"),
    "cut_sphere": sr.cut_sphere(0.9, -0.3).rotate(-55, "x").rotate(40, "y"),
    "cut_hollow_sphere": sr.cut_hollow_sphere(0.9, 0.3, 0.08),
    "death_star": sr.death_star(0.9, 0.6, 0.9).rotate(-40, "y"),
    "horseshoe": sr.horseshoe(250, 0.6, 0.35, (0.2, 0.2)).rotate(-20, "y"),
    "triangle": sr.triangle((-0.8, -0.7, 0.3), (0.8, -0.6, -0.2), (0.0, 0.8, 0.0), 0.1),
    "quad": sr.quad((-0.7, -0.7, 0), (0.7, -0.7, 0), (0.5, 0.7, 0), (-0.5, 0.7, 0), 0.1)
    .rotate(30, "y"),
    "tetrahedron": sr.tetrahedron(1.0).rotate(20, "y"),
    "dodecahedron": sr.dodecahedron(0.9),
    "icosahedron": sr.icosahedron(0.9),
}


def thumbnail(shape: sr.SDF) -> sr.Scene:
    floor = sr.plane(y=-1.2).material(color="#d8d4cc", specular=0.05)
    return sr.Scene(
        shape.material(color="#d9772b", shininess=48, specular=0.5) | floor,
        camera=sr.Camera(position=(2.2, 1.6, 3.4), target=(0, -0.1, 0), fov=40),
        lights=[sr.PointLight(position=(3, 5, 4), shadow_k=10)],
        fog=sr.Fog(density=0.03, color=(0.8, 0.84, 0.9)),
        ambient=0.12,
    )


def main():
    IMAGES.mkdir(parents=True, exist_ok=True)
    default_scene().save(IMAGES / "hero.png", 1280, 720)
    for name, shape in PRIMITIVES.items():
        thumbnail(shape).save(IMAGES / f"primitive-{name}.png", 160, 120)
    print(f"wrote {IMAGES}/hero.png and {len(PRIMITIVES)} thumbnails")


if __name__ == "__main__":
    main()
