"""Ambient occlusion: corners and crevices get less of the light from all around.

Light that comes from everywhere at once (sky, bounce light) cannot reach into a corner as
well as onto an open floor. AO estimates this cheaply: walk a few short steps out along the
normal and compare how far you went (h) with the distance the SDF reports there (d). On an
open surface d keeps up with h; near other geometry d is smaller, and the shortfall, summed
with decreasing weights, darkens the point.

Look at: the inner corner where the two walls meet the floor, the gaps under the balls
resting on the floor, the slots between the stacked blocks and the hole of the lying ring
all turn dark with AO on, while the open floor stays as it was. AO only scales the ambient
light here, so this scene has a strong ambient term and a weak key light.

    sdfray sweep examples/chapter/05_ambient_occlusion.py --view beauty,ao \
        --param shading.ao=false,true
    sdfray render examples/chapter/05_ambient_occlusion.py --view ao
"""

import sdfray as sr

stone = dict(color="#d9d4c7", specular=0.05, shininess=8)
floor = sr.plane(y=0).material(**stone)
back_wall = sr.box((12.0, 6.0, 0.3)).translate(x=2.5, y=3.0, z=-2.0).material(**stone)
side_wall = sr.box((0.3, 6.0, 8.0)).translate(x=-3.0, y=3.0, z=2.0).material(**stone)
walls = back_wall | side_wall

balls = (
    sr.sphere(0.45).translate(x=-2.2, y=0.45, z=-1.2)
    | sr.sphere(0.35).translate(x=-1.4, y=0.35, z=-1.4)
    | sr.sphere(0.3).translate(x=-2.3, y=0.3, z=0.0)
).material(color="#c98b5a", specular=0.1)
steps = (
    sr.box((1.2, 0.4, 1.2)).translate(x=0.6, y=0.2, z=-1.0)
    | sr.box((0.9, 0.4, 0.9)).translate(x=0.6, y=0.6, z=-1.0)
    | sr.box((0.6, 0.4, 0.6)).translate(x=0.6, y=1.0, z=-1.0)
).material(color="#8fa3b8", specular=0.1)
ring = sr.torus(0.5, 0.18).translate(x=2.1, y=0.18, z=0.2).material(color="#7c9a6d", specular=0.1)

# AO probes a fixed distance (about half a unit) out from the surface, so the set is built
# at twice the size: the darkening hugs the corners instead of swallowing the objects.
S = 2.0
scene = sr.Scene(
    (floor | walls | balls | steps | ring).scale(S),
    camera=sr.Camera(
        position=(1.5 * S, 2.8 * S, 5.2 * S), target=(-0.2 * S, 0.5 * S, -0.8 * S), fov=45
    ),
    lights=[sr.PointLight(position=(3.0 * S, 5.0 * S, 4.0 * S), intensity=0.4)],
    ambient=0.55,
    background="#c9d3de",
    shading=sr.Shading.chapter(fog=False, shadow_k=6),
)
