"""The composed shader of a scene that uses every primitive, operator and transform compiles
with the Khronos reference compiler as GLSL 4.30 (compute and fragment entries) and as GLSL ES
3.00 (the WebGL2 entry). glslangValidator (Debian: glslang-tools, installed by `make test`) is a
hard requirement: without it this test fails, it is not skipped."""

from __future__ import annotations

import pytest
from _trees import everything
from _util import glslang_check

import sdfray as sr
from sdfray import codegen


def test_the_scene_uses_everything():
    ops = {node.op for node in everything().walk() if node.dim == 3}  # 2D: test_serialize
    # instances are data, checked with glslang in tests/test_instances.py; custom shapes bring
    # their own GLSL, checked with glslang when made (tests/test_custom.py)
    assert ops == {n for n, spec in sr.OPS.items()
                   if spec.kind not in ("method", "instances", "custom")}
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
