"""Shading.chapter(): the chapter's code literally (six-tap normals, the k*h/t soft shadow with
the fixed step clamp, 5-sample AO, pow(1/gamma) output)."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-0.7, y=-0.3).material(color="#d9772b", shininess=48, specular=0.7)
    | sr.box(0.9).rotate(30, "y").translate(x=0.8, y=-0.55).material(color="#2a9d8f")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, fog=sr.Fog(density=0.08), shading=sr.Shading.chapter())
