"""Distance operators: round (grow by r) and shell (hollow skin), the shell cut open."""

import sdfray as sr

rounded = sr.box((0.8, 0.8, 0.8)).round(0.15).translate(x=-1.2).material(color="#e76f51")
cup = sr.difference(sr.sphere(0.8).shell(0.06), sr.box(2.0).translate(y=1.2)).translate(x=1.1)
scene = sr.Scene(
    rounded | cup.material(color="#2a9d8f") | sr.plane(y=-1).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.0, 2.5, 5.0)),
)
