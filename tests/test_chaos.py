"""Seeded chaos: random scene trees (random primitives, booleans plain and smooth, transforms,
domain operators, materials, Params, lights, toggles and cameras), GL against the NumPy twin
with the thresholds of test_cross_backend.py. Seed i always builds the same scene; a failure
names its seed and writes the GL, NumPy and difference images (tests/_failures/chaos-<i>.*)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _oracle import compare_distances, compare_images

import sdfray as sr

SEEDS = range(20)


def _u(rng, lo, hi):
    return float(rng.uniform(lo, hi))


def _maybe_param(rng, name, value, counter):
    """Now and then a number becomes a Param (a uniform), as users write them."""
    if rng.random() < 0.2:
        counter[0] += 1
        return sr.Param(f"{name}{counter[0]}", value, 0.0, 2.0 * abs(value) + 1.0)
    return value


def random_primitive(rng, params):
    kind = rng.integers(16)
    u = lambda lo, hi: _u(rng, lo, hi)  # noqa: E731
    if kind == 0:
        return sr.sphere(_maybe_param(rng, "r", u(0.3, 0.9), params))
    if kind == 1:
        return sr.box((u(0.4, 1.4), u(0.4, 1.4), u(0.4, 1.4)))
    if kind == 2:
        size = (u(0.5, 1.4), u(0.5, 1.4), u(0.5, 1.4))
        return sr.rounded_box(size, u(0.0, 0.5) * min(size))
    if kind == 3:
        return sr.torus(u(0.4, 0.8), u(0.08, 0.3))
    if kind == 4:
        return sr.capsule(
            (u(-0.6, 0.6), u(-0.6, 0.0), u(-0.3, 0.3)),
            (u(-0.6, 0.6), u(0.0, 0.6), u(-0.3, 0.3)),
            u(0.1, 0.4),
        )
    if kind == 5:
        return sr.cylinder(u(0.2, 0.7), u(0.4, 1.6))
    if kind == 6:
        return sr.cone(u(0.5, 1.6), u(0.0, 0.7), u(0.0, 0.7))
    if kind == 7:
        return sr.ellipsoid((u(0.2, 0.9), u(0.2, 0.9), u(0.2, 0.9)))
    if kind == 8:
        return sr.octahedron(u(0.4, 1.0))
    if kind == 9:
        return sr.hex_prism(u(0.2, 0.7), u(0.4, 1.4))
    if kind == 10:
        return sr.tri_prism(u(0.3, 1.0), u(0.4, 1.4))
    if kind == 11:
        return sr.link(u(0.0, 0.8), u(0.2, 0.5), u(0.05, 0.18))
    if kind == 12:
        return sr.capped_torus(u(30.0, 330.0), u(0.4, 0.9), u(0.08, 0.25))
    if kind == 13:
        return sr.box_frame((u(0.6, 1.5), u(0.6, 1.5), u(0.6, 1.5)), u(0.05, 0.2))
    if kind == 14:
        return sr.pyramid(u(0.4, 1.5)).translate(y=-0.5)
    return sr.plane((u(-0.3, 0.3), 1.0, u(-0.3, 0.3)), u(-1.2, -0.8))


def random_transform(rng, node, params):
    kind = rng.integers(13)
    u = lambda lo, hi: _u(rng, lo, hi)  # noqa: E731
    if kind == 0:
        return node.translate((u(-0.8, 0.8), u(-0.5, 0.5), u(-0.8, 0.8)))
    if kind == 1:
        return node.rotate(
            _maybe_param(rng, "a", u(-180.0, 180.0), params), (u(-1, 1), u(-1, 1), u(0.1, 1))
        )
    if kind == 2:
        return node.rotate(euler=(u(-90, 90), u(-90, 90), u(-90, 90)))
    if kind == 3:
        return node.orient((u(-1, 1), u(0.1, 1), u(-1, 1)))
    if kind == 4:
        return node.scale(u(0.5, 1.5))
    if kind == 5:
        return node.repeat(
            (u(1.5, 3.0), 0.0, u(1.5, 3.0)),
            count=(int(rng.integers(0, 3)), 0, int(rng.integers(0, 3))),
        )
    if kind == 6:
        return node.repeat((0.0, 0.0, u(2.0, 3.0)))
    if kind == 7:
        return node.translate(x=u(0.2, 0.6)).mirror("xz"[: int(rng.integers(1, 3))])
    if kind == 8:
        return node.twist(u(-1.0, 1.0))
    if kind == 9:
        return node.bend(u(-0.6, 0.6))
    if kind == 10:
        return node.elongate((u(0.0, 0.4), u(0.0, 0.4), u(0.0, 0.4)))
    if kind == 11:
        return node.round(u(0.02, 0.15))
    return node.shell(u(0.03, 0.1))


def random_material(rng):
    return sr.Material(
        color=tuple(float(c) for c in rng.uniform(0.1, 1.0, 3)),
        shininess=_u(rng, 2.0, 128.0),
        specular=_u(rng, 0.0, 1.0),
    )


def random_tree(rng, depth, params):
    if depth == 0 or rng.random() < 0.3:
        node = random_primitive(rng, params)
    else:
        kids = [random_tree(rng, depth - 1, params) for _ in range(int(rng.integers(2, 4)))]
        op = (sr.union, sr.intersection, sr.difference)[int(rng.choice(3, p=[0.5, 0.2, 0.3]))]
        k = _maybe_param(rng, "k", _u(rng, 0.05, 0.4), params) if rng.random() < 0.5 else 0.0
        node = op(*kids, k=k)
    for _ in range(int(rng.integers(0, 3))):
        node = random_transform(rng, node, params)
    if rng.random() < 0.5:
        node = node.material(random_material(rng))
    return node


def random_scene(seed: int) -> sr.Scene:
    rng = np.random.default_rng(1000 + seed)
    params = [0]
    sdf = random_tree(rng, 2, params)
    if rng.random() < 0.7:
        sdf = sdf | sr.plane(y=-1.2).material(random_material(rng))
    lights = []
    for _ in range(int(rng.integers(1, 5))):
        color = tuple(float(c) for c in rng.uniform(0.4, 1.0, 3))
        k = None if rng.random() < 0.5 else _u(rng, 2.0, 32.0)
        if rng.random() < 0.5:
            lights.append(
                sr.PointLight(
                    position=(_u(rng, -5, 5), _u(rng, 2, 7), _u(rng, -2, 6)),
                    color=color,
                    intensity=_u(rng, 0.3, 1.0),
                    shadow_k=k,
                )
            )
        else:
            lights.append(
                sr.DirectionalLight(
                    direction=(_u(rng, -1, 1), _u(rng, -1.0, -0.2), _u(rng, -1, 1)),
                    color=color,
                    intensity=_u(rng, 0.3, 1.0),
                    shadow_k=k,
                )
            )
    toggles = {
        name: bool(rng.random() < 0.85) for name in ("diffuse", "specular", "shadows", "ao", "fog")
    }
    toggles["hard_shadows"] = bool(rng.random() < 0.2)
    azimuth, elevation = _u(rng, 0.0, 2.0 * math.pi), _u(rng, 0.1, 0.8)
    dist = _u(rng, 4.5, 7.0)
    camera = sr.Camera(
        position=(
            dist * math.cos(elevation) * math.sin(azimuth),
            dist * math.sin(elevation),
            dist * math.cos(elevation) * math.cos(azimuth),
        ),
        target=(_u(rng, -0.3, 0.3), _u(rng, -0.5, 0.3), _u(rng, -0.3, 0.3)),
        fov=_u(rng, 35.0, 60.0),
    )
    return sr.Scene(
        sdf,
        camera=camera,
        lights=lights,
        shading=sr.Shading(**toggles),
        fog=sr.Fog(density=_u(rng, 0.0, 0.08)),
        ambient=_u(rng, 0.05, 0.3),
    )


def test_generator_is_deterministic_and_varied():
    a, b = random_scene(3), random_scene(3)
    assert a.sdf == b.sdf and a.to_json() == b.to_json()
    ops = {node.op for seed in SEEDS for node in random_scene(seed).sdf.walk()}
    assert len(ops) >= 20, sorted(ops)


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
def test_chaos(gl, seed):
    scene = random_scene(seed)
    compare_distances(f"chaos-{seed}", gl, scene, seed=seed)
    compare_images(f"chaos-{seed}", gl, scene)
