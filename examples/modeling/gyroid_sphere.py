"""A Curv-style shape: a gyroid's skin clipped by a ball with a smooth edge, a ring around it.
The gyroid is a custom shape (sdfray's GLSL has none): its GLSL and its NumPy twin side by side,
checked against each other when the scene loads. Its Params are sliders in the viewer.

    sdfray view examples/modeling/gyroid_sphere.py
"""

import numpy as np

import sdfray as sr

# sin x cos y + sin y cos z + sin z cos x changes at most sqrt(6) per unit (each of its three
# partial derivatives is at most sqrt(2)), so |g| / (sqrt(6) scale) never overestimates the
# distance to the surface g = 0: a lower bound, and the skin around it one too.
GYROID = """
float sdGyroid(vec3 p, float scale, float thickness) {
    vec3 q = p * scale;
    float g = dot(sin(q), cos(q.yzx));
    return abs(g) / (2.4494897 * scale) - 0.5 * thickness;
}
"""


def gyroid_np(p, scale, thickness):
    q = p * scale
    g = (np.sin(q) * np.cos(q[..., [1, 2, 0]])).sum(axis=-1)
    return np.abs(g) / (2.4494897 * scale) - 0.5 * thickness


gyroid = sr.custom(glsl=GYROID, numpy=gyroid_np, bound="lower",
                   params={"scale": sr.Param("scale", 6.0, 2.0, 12.0),
                           "thickness": sr.Param("thickness", 0.05, 0.01, 0.2)})
shape = sr.intersection(gyroid, sr.sphere(1.0), k=0.04).material(color="#e9c46a", shininess=64,
                                                                  specular=0.6)
ring = sr.circle(1.15).shell(0.06).extrude(0.12).rotate(90, "x").material(color="#264653")

scene = sr.Scene(
    shape | ring | sr.plane(y=-1.25).material(color="#d8d4cc", specular=0.05),
    camera=sr.Camera(position=(2.4, 1.6, 3.2), target=(0, -0.1, 0), fov=40),
    lights=[sr.PointLight(position=(3, 5, 4), shadow_k=10)],
    fog=sr.Fog(density=0.03, color=(0.8, 0.84, 0.9)),
)
