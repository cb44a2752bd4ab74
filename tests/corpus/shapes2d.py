"""2D shapes made solid: a twisted polygon, a morph, a revolved arc, a smooth 2D union."""

import math

import sdfray as sr

star = [(0.6 * r * math.cos(a * math.pi / 5), 0.6 * r * math.sin(a * math.pi / 5))
        for a, r in zip(range(10), [1.0, 0.45] * 5)]
shapes = (
    sr.polygon(star).round(0.02).extrude(0.5, twist=sr.Param("twist", 40.0, -90, 90))
    .rotate(-90, "x").translate(y=-0.75).material(color="#e76f51")
    | sr.hexagon(0.45).extrude_to(sr.circle(0.25), 1.2, "smoothstep").rotate(-90, "x")
    .translate(x=-1.6, y=-0.4).material(color="#2a9d8f")
    | sr.arc(0.35, 250, 0.1).revolve(0.3).translate(x=1.6, y=-0.4).material(color="#e9c46a")
    | sr.union(sr.rectangle((0.8, 0.3)), sr.circle(0.25).translate(x=0.4), k=0.1).shell(0.04)
    .extrude(0.3).translate(y=0.8).material(color="#8d99ae")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes, camera=sr.Camera(position=(0.0, 1.5, 6.0)))
