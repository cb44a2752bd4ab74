"""The peers that benchmarks/instances.py times beside the pruned grid (a brute-force loop over
the same buffer, the BVH the grid replaced) are rewrites of the scene's generated GLSL: when the
generated code changes shape, they must still compile and draw the same picture, or the GPU
benchmark fails where no test looked."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from _util import psnr

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository's benchmarks/

import sdfray as sr  # noqa: E402
from benchmarks import instances, instances_bvh  # noqa: E402
from sdfray import codegen  # noqa: E402


@pytest.mark.gl
def test_brute_force_and_bvh_peers_draw_the_pruned_picture(gl):
    n = 40
    pos, rad = instances.field(n)
    scene = instances.scene_of(sr.spheres(pos, rad, inline=False))
    compiled = codegen.compile_sdf(scene.sdf)
    (grid,) = [s.grid for s in compiled.program.instances]
    size = (96, 54)
    pruned = instances.measure(gl, scene, compiled, size, repeats=0)["image"]
    assert pruned.std() > 10  # a picture, not a blank
    brute = instances.measure(gl, scene, instances.brute(compiled, n), size, repeats=0)["image"]
    tree = instances_bvh.build_bvh(grid.positions, grid.scales, 1.0)
    bvh = instances.measure(gl, scene, instances_bvh.compiled_with_bvh(compiled), size,
                            repeats=0, bvh=tree)["image"]  # fmt: skip
    # both search every copy exactly (the grid reads bounds far from them): the same picture
    assert psnr(brute, pruned) >= 45.0, psnr(brute, pruned)
    assert psnr(bvh, brute) >= 45.0, psnr(bvh, brute)
