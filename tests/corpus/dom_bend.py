"""Domain: a long bar bent in the xy plane."""

import sdfray as sr

bar = sr.box((3.0, 0.3, 0.5)).bend(0.5).translate(y=-0.2).material(color="#e9c46a")
scene = sr.Scene(bar | sr.plane(y=-1).material(color="#b8b4ac"))
