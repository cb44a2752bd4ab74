"""Lights: none at all, only ambient light (scaled by AO)."""

import sdfray as sr

shapes = sr.sphere(0.8).material(color="#e9c46a") | sr.plane(y=-1).material(color="#b8b4ac")
scene = sr.Scene(shapes, lights=[], ambient=0.8)
