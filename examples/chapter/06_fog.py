"""Atmospheric fog: far things fade into the colour of the air.

Light crossing air loses a fixed fraction of itself per unit of distance, so the part of the
fog colour you see grows as 1 - exp(-density * distance), and the surface colour is mixed
towards the fog by that amount. Near things stay crisp, far ones fade gradually, and the
density alone sets how quickly.

Look at: the colonnade runs from the foreground into the distance. At density 0 every column
is as clear as the first; as the density rises the far columns sink into the haze first,
and at the densest setting only the nearest few survive. The fog view shows the fog amount
itself: black is clear air, white is only fog.

    sdfray sweep examples/chapter/06_fog.py --view beauty,fog \
        --param fog.density=0,0.03,0.1,0.3
    sdfray render examples/chapter/06_fog.py --view fog
"""

import sdfray as sr

floor = sr.plane(y=0).material(color="#a9a18f", specular=0.0)
column = sr.cylinder(0.3, 3.0).translate(y=1.5).material(color="#e4dccb", specular=0.1)
cap = sr.box((0.8, 0.2, 0.8)).translate(y=3.1).material(color="#e4dccb", specular=0.1)
row = (column | cap).repeat((0.0, 0.0, 3.0), (0, 0, 10)).translate(z=-27.0)
colonnade = row.translate(x=-1.8) | row.translate(x=1.8)

scene = sr.Scene(
    floor | colonnade,
    camera=sr.Camera(position=(0.0, 1.7, 8.0), target=(0.0, 1.4, -10.0), fov=50),
    lights=[sr.DirectionalLight(direction=(-0.4, -1.0, -0.5), intensity=1.0, shadow_k=16)],
    fog=sr.Fog(density=0.06, color="#b8c4d2"),
    ambient=0.25,
    shading=sr.Shading.chapter(),  # the chapter's code, literally
)
