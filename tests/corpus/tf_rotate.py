"""Transforms: rotate about an axis, rotate by Euler angles, and orient."""

import sdfray as sr

bar = sr.box((1.2, 0.3, 0.3))
shapes = (
    bar.rotate(35, (1, 1, 0)).translate(x=-1.6).material(color="#e76f51")
    | bar.rotate(euler=(30, 45, 60)).material(color="#2a9d8f")
    | sr.cone(1.2, 0.4, 0.0).orient((1, 1, 1)).translate(x=1.6).material(color="#7d5ba6")
    | sr.plane(y=-1).material(color="#b8b4ac")
)
scene = sr.Scene(shapes)
