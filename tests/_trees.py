"""Shared test trees."""

from __future__ import annotations

import sdfray as sr


def everything():
    """Every primitive under every operator and transform, Params and materials included."""
    P = sr.Param
    prims = [
        sr.sphere(P("r", 0.5, 0.1, 1.0)),
        sr.box((1, P("h", 2.0, 0.5, 3.0), 1)),
        sr.rounded_box(1, 0.1),
        sr.plane(y=-1),
        sr.torus(),
        sr.capsule(),
        sr.cylinder(),
        sr.cone(),
        sr.ellipsoid(),
        sr.octahedron(),
        sr.hex_prism(),
        sr.tri_prism(),
        sr.link(),
        sr.capped_torus(),
        sr.box_frame(),
        sr.pyramid(),
    ]
    wraps = [
        lambda s: s.translate((P("tx", 0.0, -1, 1), 0, 1)),
        lambda s: s.rotate(P("angle", 30.0, -180, 180), (1, 1, 0)),
        lambda s: s.rotate(euler=(10, 20, 30)),
        lambda s: s.scale(P("s", 1.5, 0.5, 2)),
        lambda s: s.orient("z"),
        lambda s: s.repeat((3, 0, 3)),
        lambda s: s.repeat(2, count=(1, 1, 0)),
        lambda s: s.mirror("xz"),
        lambda s: s.twist(P("tw", 0.2, -1, 1)),
        lambda s: s.bend(0.2),
        lambda s: s.elongate((0.2, 0, 0.1)),
        lambda s: s.round(P("rr", 0.05, 0, 0.1)),
        lambda s: s.shell(0.02),
        lambda s: s.material(color="#336699", shininess=8),
        lambda s: s.material(color=(0.9, 0.1, 0.1), specular=0.9),
        lambda s: s,
    ]
    shapes = [wrap(s) for wrap, s in zip(wraps, prims)]
    tree = shapes[0]
    combos = [sr.union, sr.intersection, sr.difference]
    for i, s in enumerate(shapes[1:]):
        k = (0.0, 0.2, P("k", 0.3, 0.0, 1.0))[i % 3]
        tree = combos[(i // 3) % 3](tree, s, k=k)
    return tree
