"""Diffuse (Lambert) lighting: brightness is the cosine between normal and light.

A matte surface scatters light evenly in every direction, so how bright it looks depends
only on how squarely it faces the light: max(dot(n, l), 0). Facing the light head-on gives 1;
turning away fades smoothly to 0 at the terminator, and the max() keeps the far side black
instead of negative.

Look at: move the light and the bright spot slides across the sphere, always where the
surface faces it; the falloff from lit to unlit is what makes the disc read as a ball. With
the light behind the sphere only a thin lit rim is left. (Specular, shadows, AO and fog are
off so the diffuse term stands alone.)

    sdfray sweep examples/chapter/02_diffuse.py --view beauty,diffuse \
        --param 'lights[0].position=-4,3,3;0,4,4;4,1,2;4,2,-3'
    sdfray render examples/chapter/02_diffuse.py --view diffuse
"""

import sdfray as sr

ball = sr.sphere(1.0).material(color="#e6e2da", specular=0.0)

scene = sr.Scene(
    ball,
    camera=sr.Camera(position=(0.0, 0.0, 4.2), target=(0.0, 0.0, 0.0), fov=40),
    lights=[sr.PointLight(position=(-4.0, 3.0, 3.0), intensity=1.0)],
    ambient=0.0,
    background="#2b2f38",
    shading=sr.Shading.chapter(specular=False, shadows=False, ao=False, fog=False),
)
