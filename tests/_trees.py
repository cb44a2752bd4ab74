"""Shared test trees."""

from __future__ import annotations

from _primitives import every_shape, solids_of_2d

import sdfray as sr

P = sr.Param

# Every operator and transform in each of its forms, Params and materials included.
WRAPS = [
    lambda s: s.translate((P("tx", 0.0, -1, 1), 0, 1)),
    lambda s: s.translate(x=P("x", 1.0, -2.0, 2.0)).material(color="#cc8040", shininess=64),
    lambda s: s.rotate(P("angle", 30.0, -180, 180), (1, 1, 0)),
    lambda s: s.rotate(euler=(10, 20, 30)),
    lambda s: s.scale(P("s", 1.5, 0.5, 2)),
    lambda s: s.orient("z"),
    lambda s: s.orient((1, 1, 1)),
    lambda s: s.repeat((3, 0, 3)),
    lambda s: s.repeat(2, count=(1, 1, 0)),
    lambda s: s.mirror("xz"),
    lambda s: s.mirror(y=True, x=False),
    lambda s: s.twist(P("tw", 0.2, -1, 1)),
    lambda s: s.bend(0.2),
    lambda s: s.elongate((0.2, 0, 0.1)),
    lambda s: s.round(P("rr", 0.05, 0, 0.1)),
    lambda s: s.shell(0.02),
    lambda s: s.material(color="#336699", shininess=8),
    lambda s: s.material(color=(0.9, 0.1, 0.1), specular=0.9),
    lambda s: s.shell(0.02).material(sr.Material((1, 1, 1), 8, 0.1)),
    lambda s: s,
]


def everything():
    """Every primitive (each shape of _primitives.py) under every operator and transform, Params
    and materials included, combined by every boolean, plain and smooth (a Param k too)."""
    shapes = every_shape() + solids_of_2d()
    n = max(len(shapes), len(WRAPS))
    parts = [WRAPS[i % len(WRAPS)](shapes[i % len(shapes)]) for i in range(n)]
    tree = parts[0]
    combos = [sr.union, sr.intersection, sr.difference]
    for i, s in enumerate(parts[1:]):
        k = (0.0, 0.2, P("k", 0.3, 0.0, 1.0))[i % 3]
        tree = combos[(i // 3) % 3](tree, s, k=k)
    return tree
