"""Params: numbers inside the shape that become uniforms (and sliders in the viewer).

Two blobs melt into each other by a smooth union whose blend width is the Param `blend`, and
the small ball's size is the Param `radius`. Changing a Param re-renders without recompiling
the shader, so a sweep over one is as cheap as moving a light.

    sdfray sweep examples/params_blend.py --param params.blend=0,0.25,0.6,1.0
    sdfray render examples/params_blend.py --set params.radius=0.8
"""

import sdfray as sr

blend = sr.Param("blend", 0.35, 0.0, 1.0)
radius = sr.Param("radius", 0.55, 0.2, 1.0)

big = sr.sphere(0.9).translate(x=-0.55, y=0.9).material(color="#3a86c8", shininess=64, specular=0.6)
small = (
    sr.sphere(radius)
    .translate(x=0.75, y=0.75, z=0.2)
    .material(color="#e2a93b", shininess=64, specular=0.6)
)
floor = sr.plane(y=0).material(color="#d7d2c8", specular=0.05)

scene = sr.Scene(
    sr.union(big, small, k=blend) | floor,
    camera=sr.Camera(position=(0.3, 1.8, 5.0), target=(0.1, 0.7, 0.0), fov=40),
    lights=[sr.PointLight(position=(-3.0, 5.0, 4.0), intensity=1.0, shadow_k=10)],
    fog=sr.Fog(density=0.02, color="#c8d0da"),
    ambient=0.15,
)
