"""Specular highlights (Blinn-Phong): shininess sets how tight the highlight is.

A shiny surface sends light back mostly in the mirror direction. Blinn-Phong takes the vector
halfway between the light and the eye and raises dot(n, half) to the power `shininess`: where
the normal lines up with that halfway vector there is a highlight, and the exponent decides
how fast it dies away around that spot.

Look at: the four balls are identical except for shininess, 4, 16, 64 and 256 from left to
right. The low exponent gives a broad, soft sheen (brushed metal, satin); the high one a small
hard spark (polished chrome, wet paint). Move the light and every highlight follows it, since
it sits where the half vector meets the normal.

    sdfray sweep examples/chapter/03_specular.py --view beauty,specular \
        --param 'lights[0].position=-4,3,4;0,3,5;4,3,4'
    sdfray render examples/chapter/03_specular.py --view specular
    sdfray sweep examples/chapter/03_specular.py --param 'materials[1].shininess=4,32,256'
"""

import sdfray as sr

balls = None
for i, shininess in enumerate((4, 16, 64, 256)):
    ball = (
        sr.sphere(0.8)
        .translate(x=-2.7 + 1.8 * i)
        .material(color="#8c2f39", shininess=shininess, specular=1.0)
    )
    balls = ball if balls is None else balls | ball

scene = sr.Scene(
    balls,
    camera=sr.Camera(position=(0.0, 0.6, 7.5), target=(0.0, 0.0, 0.0), fov=40),
    lights=[sr.PointLight(position=(0.0, 3.0, 5.0), intensity=1.0)],
    ambient=0.05,
    background="#2b2f38",
    shading=sr.Shading.chapter(shadows=False, ao=False, fog=False),
)
