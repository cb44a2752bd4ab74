"""The library's techniques off their defaults: over-relaxed marching, 2x2 anti-aliasing of
every pixel (aa_edges off), Reinhard tone mapping of a bright light, 7 AO cones."""

import sdfray as sr

shapes = (
    sr.sphere(0.7).translate(x=-0.7, y=-0.3).material(color="#d9772b", shininess=48, specular=0.7)
    | sr.torus(0.5, 0.15).rotate(70, "x").translate(x=0.9, y=-0.35).material(color="#c9a227")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(
    shapes,
    lights=[sr.PointLight(position=(3.0, 5.0, 4.0), intensity=3.0)],
    fog=sr.Fog(density=0.05),
    shading=sr.Shading(march_relax=1.5, aa=2, aa_edges=False, tone_map=1, ao_directions=7),
)
