"""Soft shadows: a shadow ray that remembers its closest miss.

To know whether a point is lit, march from it towards the light; hitting something means
shadow. That alone gives hard, cut-out edges. The soft version also keeps track of how
narrowly the ray missed: at every step it takes k*h/t, the distance h to the nearest surface
divided by how far along the ray it is, and keeps the smallest. A ray that grazes an object
far from the point is only partly blocked, so penumbrae widen with distance from the
occluder, as real shadows of a light of some size do. k sets the overall sharpness: small k,
wide soft edges; large k, crisp ones.

Look at: the post and the floating ball both cast shadows on the floor. Where the post stands
on the floor its shadow is sharp, and the shadow grows softer towards its top end, which is
farther from the floor. The ball's shadow is soft all round. Sweep k from 2 to 32 and the
penumbrae shrink; switch to hard shadows and they vanish into a sharp edge.

    sdfray sweep examples/chapter/04_soft_shadows.py --view beauty,shadow \
        --param shading.shadow_k=2,8,32
    sdfray sweep examples/chapter/04_soft_shadows.py --view beauty \
        --param shading.hard_shadows=true,false
"""

import sdfray as sr

floor = sr.plane(y=0).material(color="#d8d2c4", specular=0.0)
post = (
    sr.cylinder(0.22, 2.6).translate(x=-2.4, y=1.3, z=0.8).material(color="#4a6fa5", specular=0.2)
)
ball = sr.sphere(0.65).translate(x=-0.5, y=1.5, z=-2.2).material(color="#c8553d", specular=0.3)

scene = sr.Scene(
    floor | post | ball,
    camera=sr.Camera(position=(0.6, 3.6, 7.0), target=(1.0, 0.3, -0.2), fov=52),
    lights=[sr.PointLight(position=(-5.5, 3.6, 0.0), intensity=1.0)],
    ambient=0.2,
    background="#cfd8e3",
    shading=sr.Shading.chapter(ao=False, fog=False, shadow_k=8),
)
