"""The composed shader of a scene that uses every primitive, operator and transform compiles
with the Khronos reference compiler as GLSL 4.30 (compute and fragment entries) and as GLSL ES
3.00 (the WebGL2 entry). glslangValidator (Debian: glslang-tools, installed by `make test`) is a
hard requirement: without it this test fails, it is not skipped."""

from __future__ import annotations

import pytest
from conftest import glslang_check

import sdfray as sr
from sdfray import codegen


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


def test_the_scene_uses_everything():
    ops = {node.op for node in everything().walk()}
    assert ops == {n for n, spec in sr.OPS.items() if spec.kind != "method"}
    glsl = codegen.compile_sdf(everything()).glsl
    for fn in (
        "opUnion",
        "opIntersection",
        "opDifference",
        "opSmoothUnion",
        "opSmoothIntersection",
        "opSmoothDifference",
        "opRepeatLimited",
        "opRepeat(",
    ):
        assert fn in glsl, fn


@pytest.mark.parametrize(
    ("entry", "stage", "version"),
    [
        ("compute", "comp", "#version 430"),
        ("fragment", "frag", "#version 430"),
        ("webgl", "frag", "#version 300 es"),
    ],
)
def test_composed_shader_compiles_with_glslang(tmp_path, entry, stage, version):
    source = codegen.compose(codegen.compile_sdf(everything()), entry)
    assert source.startswith(version + "\n")
    path = tmp_path / f"everything_{entry}.{stage}"
    path.write_text(source)
    glslang_check(path)


@pytest.mark.parametrize("entry", ["compute", "webgl"])
def test_large_scene_compiles_with_glslang(tmp_path, entry):
    """A scene of many primitives (the other getNormal form, if codegen picks one by size)."""
    tree = sr.union(*[sr.sphere(0.1).translate(x=0.3 * i) for i in range(40)], sr.box(1))
    source = codegen.compose(codegen.compile_sdf(tree), entry)
    path = tmp_path / f"large.{'comp' if entry == 'compute' else 'frag'}"
    path.write_text(source)
    glslang_check(path)


def test_glslang_rejects_a_broken_shader(tmp_path):
    """The check can fail: ES 3.00 forbids what GLSL 4.30 allows (an implicit int->float)."""
    source = codegen.compose(codegen.compile_sdf(sr.sphere(1)), "webgl")
    broken = source + "\nfloat bad() { return 1; }\n"  # fine in GLSL 4.30, not in ES
    path = tmp_path / "broken.frag"
    path.write_text(broken)
    with pytest.raises(AssertionError, match="ERROR"):
        glslang_check(path)


def test_the_gl_driver_compiles_it_too(gl):
    """The same source runs here (llvmpipe or a GPU), with every uniform set."""
    scene = sr.Scene(everything(), camera=sr.Camera(position=(0, 4, 12), target=(0, 0, 0)))
    img = gl.render(scene, 24, 16)
    assert img.shape == (16, 24, 3) and img.std() > 0
