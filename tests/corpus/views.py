"""Every view mode renders this scene (the test renders it once per view in VIEWS): several
materials, a smooth blend, fog, a floor to the horizon, shadows and corners for AO."""

import sdfray as sr

shapes = (
    sr.union(
        sr.sphere(0.7).translate(x=-0.4, y=-0.3).material(color="#d9772b", shininess=64),
        sr.sphere(0.4).translate(x=0.4, y=-0.55, z=0.4).material(color="#2a9d8f"),
        k=0.3,
    )
    | sr.rounded_box(1.0, 0.1)
    .rotate(30, "y")
    .translate(x=-1.9, y=-0.5, z=-0.6)
    .material(color="#e9e4d8", specular=0.1)
    | sr.torus(0.45, 0.15).rotate(70, "x").translate(x=1.6, y=-0.4).material(color="#c9a227")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    camera=sr.Camera(position=(0.5, 1.5, 5.5), target=(0.0, -0.4, 0.0)),
    lights=[
        sr.PointLight(position=(4.0, 6.0, 4.0)),
        sr.DirectionalLight(direction=(0.6, -0.5, -0.4), intensity=0.3),
    ],
    fog=sr.Fog(density=0.05),
)
