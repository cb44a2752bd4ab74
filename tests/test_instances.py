"""Instanced shapes: N copies placed by arrays, stored as data (a uniform grid of candidate lists
in textures), read the same way by the shader and the NumPy twin. Their distance is a lower
bound on the minimum over all copies everywhere and equals it below the cell's bound (near the
surfaces, where hits, normals and shading look); their pictures equal the inline union's; the
shader does not depend on N."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from _primitives import RECORDS
from _util import glslang_check, psnr

import sdfray as sr
from sdfray import codegen
from sdfray.grid import EXACT, MAX_CANDIDATES, build_grid
from sdfray.library.instances import nearestInstance
from sdfray.scene.sdf import bounding_radius

RNG = np.random.default_rng(7)
CAM = sr.Camera(position=(0, 2.5, 7), target=(0, 0, 0))


def cloud(n, seed=1, spread=2.0):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(-spread, spread, (n, 3))
    return pos, rng.uniform(0.1, 0.35, n)


def quaternions(n, seed=2):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def assert_bound(got, exact, near, atol=1e-5):
    """got is a lower bound on exact everywhere, and equal to it where exact < near."""
    got, exact = np.asarray(got, np.float64), np.asarray(exact, np.float64)
    assert (got <= exact + atol).all(), (got - exact).max()
    close = exact < near
    assert close.sum() >= 50  # the test looks at many points near the copies
    np.testing.assert_allclose(got[close], exact[close], atol=atol)


def grid_of(tree):
    (s,) = codegen.compile_sdf(tree).program.instances
    return s.grid


def rotate(q, v):
    """v turned by unit quaternions q (x, y, z, w), in float64."""
    u, w = q[:, :3], q[:, 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


# ---- distances ----------------------------------------------------------------------------


def test_sphere_distances_are_the_brute_force_minimum():
    pos, rad = cloud(300)
    scene = sr.Scene(sr.spheres(pos, rad))
    pts = np.concatenate([RNG.uniform(-4, 4, (1500, 3)),
                          pos[:200] + rad[:200, None] * 1.001 * RNG.normal(size=(200, 3)) /
                          np.linalg.norm(RNG.normal(size=(200, 3)), axis=1, keepdims=True),
                          pos[:100]])  # fmt: skip
    brute = (np.linalg.norm(pts[:, None] - pos[None], axis=2) - rad[None]).min(axis=1)
    assert_bound(scene.distance(pts), brute, grid_of(scene.sdf).margin)


def test_rotated_scaled_boxes_match_the_inline_union():
    pos, _ = cloud(40, seed=3)
    q = quaternions(40)
    scales = RNG.uniform(0.3, 0.8, 40)
    inst = sr.instances(sr.box((1.0, 0.5, 0.25)), pos, rotations=q, scales=scales)
    # the same copies as an ordinary tree: scale, then turn (axis-angle of q), then move
    parts = []
    for p, qi, s in zip(pos, q, scales):
        angle = 2 * math.degrees(math.acos(min(1.0, abs(qi[3]))))
        axis = qi[:3] * (1 if qi[3] >= 0 else -1)
        shape = sr.box((1.0, 0.5, 0.25)).scale(float(s))
        if np.linalg.norm(axis) > 1e-9:
            shape = shape.rotate(angle, tuple(map(float, axis)))
        parts.append(shape.translate(tuple(map(float, p))))
    pts = np.concatenate([RNG.uniform(-3, 3, (2000, 3)),
                          pos[RNG.integers(0, 40, 1000)] + RNG.normal(size=(1000, 3)) * 0.4])
    inline = sr.Scene(sr.union(*parts)).distance(pts)
    assert_bound(sr.Scene(inst).distance(pts), inline, grid_of(inst).margin, atol=2e-5)


def test_far_points_are_bounded_points_inside_exact_and_ties_stable():
    pos = np.array([[0.0, 0, 0], [0.0, 0, 0], [3.0, 0, 0]])  # two identical copies: a tie
    scene = sr.Scene(sr.spheres(pos, [1.0, 1.0, 0.5], colors=[(1, 0, 0), (0, 1, 0), (0, 0, 1)],
                                 inline=False))
    pts = np.array([[0.0, 0, 0], [15.0, 0, 0], [0, 0, -1e3], [3.0, 0.2, 0]])
    d = scene.distance(pts)
    np.testing.assert_allclose(d[[0, 3]], [-1.0, -0.3], atol=1e-4)
    # near (in the outer grid) exact, far away (beyond it) a lower bound within a box's size
    np.testing.assert_allclose(d[1], 11.5, atol=1e-4)
    assert 999.0 - 6.0 < d[2] <= 999.0
    ids = scene.material_at(pts)
    colours = [scene.materials()[i].color for i in ids]
    assert colours[0] == (1.0, 0.0, 0.0)  # of two equal copies, the first one listed
    assert colours[1] == colours[3] == (0.0, 0.0, 1.0)


def test_colours_become_materials_and_the_nearest_copy_gives_its_colour():
    pos, rad = cloud(60, seed=4)
    palette = np.array([[0.8, 0.1, 0.1], [0.1, 0.5, 0.9], [0.9, 0.9, 0.9]])
    which = RNG.integers(0, 3, 60)
    scene = sr.Scene(sr.spheres(pos, rad, colors=palette[which]) | sr.plane(y=-5))
    table = scene.materials()
    assert len(table) == 4  # the default, then one per distinct colour
    ids = scene.material_at(pos)  # each centre is inside its own sphere
    got = np.array([table[i].color for i in ids])
    inside_one = (np.linalg.norm(pos[:, None] - pos[None], axis=2) < rad[None]).sum(axis=1) == 1
    np.testing.assert_allclose(got[inside_one], palette[which][inside_one], atol=1e-6)


def test_bounding_radius_holds_every_primitive():
    for rec in RECORDS:
        for shape in rec.shapes:
            r = bounding_radius(shape)
            if not math.isfinite(r):
                assert rec.name == "plane"
                continue
            dirs = RNG.normal(size=(400, 3))
            dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
            outside = dirs * r * RNG.uniform(1.001, 3.0, (400, 1))
            assert (sr.Scene(shape).distance(outside) > 0).all(), rec.name


def test_the_grid_holds_every_copy_and_lists_it_where_it_is():
    pos, rad = cloud(800, seed=5)
    g = build_grid(pos, rad, 1.0)
    assert sorted(g.index) == list(range(800))  # each instance in one slot
    nx, ny, nz = g.dims
    assert g.outer_first == nx * ny * nz and len(g.count) == g.outer_first + math.prod(
        g.outer_dims)  # the outer grid's cells follow the inner's
    assert g.count.max() <= MAX_CANDIDATES and g.start[-1] + g.count[-1] == len(g.candidates)
    c = np.floor((g.positions - g.lo) / g.cell).astype(int)
    home = c[:, 0] + nx * (c[:, 1] + ny * c[:, 2])  # the cell of each copy's centre
    for slot, cell in enumerate(home):
        listed = g.candidates[g.start[cell] : g.start[cell] + g.count[cell]]
        assert slot in listed and len(set(listed)) == len(listed)
    # the box is the balls' box and whole cells more on each side, at least the margin; the
    # outer box holds it
    assert g.pad >= max(g.cell, g.margin) and g.pad % g.cell < 1e-6
    np.testing.assert_allclose(g.lo, (pos - rad[:, None]).min(axis=0) - g.pad, rtol=1e-5)
    assert (g.hi >= (pos + rad[:, None]).max(axis=0) + g.pad - 1e-5).all()
    assert (g.outer_lo < g.lo).all() and (g.outer_hi > g.hi).all()


def test_a_cell_size_given_is_the_grids_and_every_copy_stays_listed():
    pos, rad = cloud(300, seed=7)
    chosen = build_grid(pos, rad, 1.0).cell
    for h in (0.6 * chosen, 1.6 * chosen):
        g = build_grid(pos, rad, 1.0, cell=h)
        assert g.cell == pytest.approx(h, rel=1e-6) and sorted(g.index) == list(range(300))
        c = np.floor((g.positions - g.lo) / g.cell).astype(int)
        nx, ny, _ = g.dims
        for slot, cell in enumerate(c[:, 0] + nx * (c[:, 1] + ny * c[:, 2])):
            assert slot in g.candidates[g.start[cell] : g.start[cell] + g.count[cell]]


@pytest.mark.parametrize("solid", [False, True])
def test_cell_bounds_never_exceed_the_distance_to_a_ball_not_listed(solid):
    """Random points, many next to cell faces: the bound of the point's cell is at most the
    distance to every ball its cell does not list (and pruned lists keep the nearest)."""
    pos, rad = cloud(400, seed=6, spread=3.0)
    pos[:40] = pos[40:80] + 0.05  # a few dense clusters
    g = build_grid(pos, rad, 1.0, solid=solid)
    pts = RNG.uniform(g.lo, g.hi, (3000, 3))
    snap = RNG.integers(0, 3, 1000)  # a third of them on a face between two cells
    pts[np.arange(1000), snap] = g.lo[snap] + np.round((pts[np.arange(1000), snap] - g.lo[snap])
                                                       / g.cell) * g.cell  # fmt: skip
    nx, ny, _ = g.dims
    # the cell as the shader finds it, in float32 (a point on a face is in one of two cells)
    f32 = pts.astype(np.float32)
    c = np.clip(np.floor((f32 - g.lo) / np.float32(g.cell)).astype(int), 0, np.array(g.dims) - 1)
    cell = c[:, 0] + nx * (c[:, 1] + ny * c[:, 2])
    # and points of the outer grid, outside the inner box
    far = RNG.uniform(g.outer_lo, g.outer_hi, (3000, 3))
    far = far[(far < g.lo).any(axis=1) | (far > g.hi).any(axis=1)][:1500]
    ox, oy, _ = g.outer_dims
    c = np.floor((far - g.outer_lo) / np.float32(g.outer_cell)).astype(int)
    pts = np.concatenate([pts, far])
    cell = np.concatenate([cell, g.outer_first + c[:, 0] + ox * (c[:, 1] + oy * c[:, 2])])
    dist = np.linalg.norm(pts[:, None] - g.positions[None], axis=2) - g.scales[None]
    listed = np.zeros_like(dist, bool)
    for i, ci in enumerate(cell):
        listed[i, g.candidates[g.start[ci] : g.start[ci] + g.count[ci]]] = True
    unlisted = np.where(listed, np.inf, dist).min(axis=1)
    if not solid:  # (a cell whose list is exact has no bound: EXACT)
        bounded = g.bound[cell] < EXACT
        assert bounded.sum() > 100 and (g.bound[cell] <= unlisted + 1e-6)[bounded].all()
    # the nearest ball is listed wherever it is nearer than the bound (a pruned ball is never
    # the nearest), so the minimum of the bound and the list is a lower bound, exact below it
    nearest = dist.argmin(axis=1)
    below = dist.min(axis=1) < g.bound[cell]
    assert below.sum() > 1000 and listed[np.arange(len(pts)), nearest][below].all()
    listed_min = np.where(listed, dist, np.inf).min(axis=1)
    assert (np.minimum(g.bound[cell], listed_min) <= dist.min(axis=1) + 1e-6).all()
    # the twin over the grid's textures: a lower bound, exact below the bound
    data, cells, lists = g.textures()
    got = nearestInstance(pts, data, cells, lists, g.lo, g.hi, g.dims, g.cell, g.outer_lo,
                          g.outer_hi, g.outer_dims, g.outer_cell, g.outer_pad, g.outer_first,
                          g.pad, 1.0,
                          lambda q: np.stack([np.linalg.norm(q, axis=1) - 1,
                                              np.zeros(len(q))], axis=1))  # fmt: skip
    assert_bound(got[:, 0], dist.min(axis=1), g.bound[cell] - 1e-6)


def test_dense_molecules_keep_short_lists_and_too_many_overlaps_say_so():
    from sdfray.grid import TARGET_CANDIDATES

    rng = np.random.default_rng(3)
    pos = rng.normal(size=(6000, 3)) * 0.6  # denser than a protein: about 3 atoms per 0.1 nm
    g = build_grid(pos, np.full(6000, 0.14), 1.0, solid=True)
    assert g.count.max() <= MAX_CANDIDATES
    assert g.count.sum() / (g.count > 0).sum() <= 2 * TARGET_CANDIDATES
    with pytest.raises(sr.SceneError, match="overlap within one grid cell"):
        build_grid(np.zeros((MAX_CANDIDATES + 1, 3)), np.ones(MAX_CANDIDATES + 1), 1.0)


def test_texture_heights_are_never_a_power_of_two():
    """llvmpipe compiles a shader variant per class of texture size (a power of two or not):
    a set that grew from one row of its data texture to five recompiled at its next frame. With
    every height of one class, changing N never does."""
    for n in (1, 100, 2048, 2049, 8192, 20_000):
        pos, rad = cloud(n, seed=4, spread=0.5 * n ** (1 / 3))
        heights = [t.shape[0] for t in build_grid(pos, rad, 1.0, solid=True).textures()]
        assert all(h >= 3 and h & (h - 1) != 0 for h in heights), (n, heights)


# ---- code independent of N, pictures equal ------------------------------------------------


def test_the_shader_is_the_same_for_ten_and_ten_thousand_copies():
    sources = set()
    for n in (10, 10_000):
        pos, rad = cloud(n)
        compiled = codegen.compile_sdf(sr.spheres(pos, rad, inline=False) | sr.plane(y=-3))
        sources.add(codegen.compose(compiled, "compute"))
    assert len(sources) == 1


@pytest.mark.parametrize("entry, stage", [("compute", "comp"), ("webgl", "frag")])
def test_instance_shaders_compile_as_glsl_430_and_es_300(tmp_path, entry, stage):
    pos, rad = cloud(20)
    tree = sr.instances(sr.torus(0.5, 0.1).rotate(30, "x"), pos, rotations=quaternions(20),
                        scales=rad, inline=False) | sr.plane(y=-3)  # fmt: skip
    path = tmp_path / f"instances.{stage}"
    path.write_text(codegen.compose(codegen.compile_sdf(tree), entry))
    glslang_check(path)


@pytest.mark.gl
@pytest.mark.parametrize("n", [10, 100])
def test_instances_draw_the_inline_unions_picture(gl, n):
    pos, rad = cloud(n, spread=2.2)
    palette = np.array([[0.8, 0.3, 0.1], [0.2, 0.5, 0.8]])
    colours = palette[np.arange(n) % 2]
    floor = sr.plane(y=-2.6).material(color="#bbbbbb")
    inst = sr.Scene(sr.spheres(pos, rad, colors=colours, inline=False) | floor, camera=CAM)
    inline = sr.Scene(sr.union(*[
        sr.sphere(float(r)).translate(tuple(map(float, p))).material(color=tuple(map(float, c)))
        for p, r, c in zip(pos, rad, colours)]) | floor, camera=CAM)  # fmt: skip
    a, b = gl.render(inst, 160, 90), gl.render(inline, 160, 90)
    assert a.std() > 10  # a picture, not a blank
    # hits, normals, diffuse, specular, AO and fog read the field near surfaces, where the grid
    # is exact: the same picture
    no_shadows = replace(inst.shading, shadows=False)
    a0 = gl.render(replace(inst, shading=no_shadows), 160, 90)
    b0 = gl.render(replace(inline, shading=no_shadows), 160, 90)
    assert psnr(a0, b0) >= 45.0, psnr(a0, b0)
    # soft shadows read it far from them too, where it is a lower bound (the larger of the
    # cell's bound and near - |p - x|): their penumbrae stay within the same picture
    assert psnr(a, b) >= 45.0, psnr(a, b)


@pytest.mark.gl
def test_gl_and_numpy_agree_on_instances(gl):
    pos, _ = cloud(30, seed=9, spread=1.8)
    inst = sr.instances(sr.rounded_box(0.6, 0.1), pos, rotations=quaternions(30, seed=3),
                        scales=0.7, colors=[(0.9, 0.6, 0.2)] * 30, inline=False)  # fmt: skip
    scene = sr.Scene(inst | sr.plane(y=-2.4), camera=CAM)
    a = gl.render(scene, 48, 27)
    b = scene.render(48, 27, backend="numpy")
    assert psnr(a, b) >= 40.0, psnr(a, b)


def test_a_few_copies_become_an_ordinary_union_and_draw_the_same_picture():
    from sdfray.program import INLINE_INSTANCES

    pos, _ = cloud(12, seed=11, spread=1.8)
    q, colours = quaternions(12, seed=5), np.tile([[0.2, 0.6, 0.9]], (12, 1))
    shape = sr.capped_torus(200, 0.4, 0.1)
    auto = sr.instances(shape, pos, rotations=q, scales=0.8, colors=colours)
    data = sr.instances(shape, pos, rotations=q, scales=0.8, colors=colours, inline=False)
    assert 12 <= INLINE_INSTANCES
    assert not codegen.compile_sdf(auto).program.instances  # written out: no data
    assert len(codegen.compile_sdf(data).program.instances) == 1
    big = sr.spheres(*cloud(INLINE_INSTANCES + 1))
    assert len(codegen.compile_sdf(big).program.instances) == 1  # past the limit: data
    pts = RNG.uniform(-3, 3, (3000, 3))
    assert_bound(sr.Scene(data).distance(pts), sr.Scene(auto).distance(pts),
                 grid_of(data).margin, atol=2e-5)
    a = sr.Scene(auto, camera=CAM).render(48, 27, backend="numpy")
    b = sr.Scene(data, camera=CAM).render(48, 27, backend="numpy")
    assert psnr(a, b) >= 45.0, psnr(a, b)


# ---- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs, where, message",
    [
        ({"positions": [[0, 0]]}, "instances.positions", "shape (N, 3)"),
        ({"positions": [[0, 0, math.nan]]}, "instances.positions", "row 0 is not finite"),
        ({"positions": [[0, 0, 0]], "scales": [-1.0]}, "instances.scales", "must be > 0"),
        ({"positions": [[0, 0, 0]] * 2, "scales": [1.0]}, "instances.scales", "has 1 rows"),
        ({"positions": [[0, 0, 0]], "rotations": [[0, 0, 0, 0]]}, "instances.rotations",
         "zero quaternion"),
        ({"positions": []}, "instances.positions", "shape (N, 3)"),
        ({"positions": [[0, 0, 0]], "k": -0.2}, "instances.k", "must not be negative"),
        ({"positions": [[0, 0, 0]], "k": sr.Param("k", 0.1)}, "instances.k", "not a Param"),
    ],
)
def test_bad_arrays_get_one_clear_line(kwargs, where, message):
    with pytest.raises(sr.SceneError) as e:
        sr.instances(sr.sphere(1), **kwargs)
    assert str(e.value).startswith(where) and message in str(e.value), str(e.value)
    assert "\n" not in str(e.value)


def test_a_bad_value_reads_as_written():
    """float32 rows are shown to float32's precision: -0.2, not -0.20000000298023224."""
    with pytest.raises(sr.SceneError) as e:
        sr.instances(sr.sphere(1), [[0, 0, 0]] * 2, scales=np.float32([1.0, -0.2]))
    assert str(e.value) == "instances.scales: must be > 0, row 1 is -0.2"


@pytest.mark.parametrize("kwargs, message", [
    (dict(radii=[1, 2]), "spheres.radii: has 2 rows but there are 3 positions"),
    (dict(radii=-1), "spheres.radii: must be positive"),
    (dict(colors=[[1, 2]]), "spheres.colors: must have shape (N, 3)"),
])
def test_spheres_name_their_own_arguments(kwargs, message):
    with pytest.raises(sr.SceneError) as e:
        sr.spheres(np.zeros((3, 3)), **kwargs)
    assert str(e.value).startswith(message)


def test_unbounded_shapes_need_a_radius_json_keeps_instances_and_shadertoy_refuses():
    with pytest.raises(sr.SceneError, match="give radius="):
        sr.instances(sr.plane(), [[0, 0, 0]])
    sr.instances(sr.sphere(1).repeat(3), [[0, 0, 0]], radius=10.0)  # given: accepted
    scene = sr.Scene(sr.spheres([[0, 0, 0]], 1.0, inline=False))
    assert sr.Scene.from_json(scene.to_json()).sdf == scene.sdf  # JSON: test_instances_json.py
    from sdfray.export import shadertoy_source

    with pytest.raises(sr.SceneError, match="a Shadertoy export cannot show instanced shapes"):
        shadertoy_source(scene)


def test_cli_reports_a_bad_array_in_one_line(tmp_path):
    f = tmp_path / "bad.py"
    f.write_text("import sdfray as sr\nscene = sr.spheres([[0, 0, 0], [1, 2]], 1.0)\n")
    out = subprocess.run([sys.executable, "-m", "sdfray", "render", str(f), "-o",
                          str(tmp_path / "x.png"), "--backend", "numpy", "--size", "8x8"],
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "spheres.centers" in out.stderr, out.stderr
    assert not (tmp_path / "x.png").exists()


def test_the_molecule_example_is_one_instance_set_of_twelve_thousand_atoms():
    from pathlib import Path

    from sdfray.loader import load_scene

    scene = load_scene(str(Path(__file__).parents[1] / "examples" / "large" / "molecule.py"))
    program = codegen.compile_sdf(scene.sdf).program
    (atoms,) = program.instances
    assert sorted(atoms.grid.index) == list(range(12_000))
    assert len(scene.materials()) == 1 + 4 + 1  # default, the four elements, the floor


def test_a_long_union_of_moved_copies_becomes_instances_with_the_same_field():
    """`sr.union(*[shape.translate(p) for p in ...])` written in Python takes the data path:
    a group of more than UNION_AS_INSTANCES copies of one shape and material becomes one
    instance set (the shader stays small however long the union), with the same distances."""
    from sdfray.program import UNION_AS_INSTANCES

    n = UNION_AS_INSTANCES + 1
    pos = np.random.default_rng(8).uniform(-2, 2, (2 * n, 3))
    red = sr.Material(color=(1.0, 0.0, 0.0))
    tree = sr.union(*[sr.sphere(0.05).translate(tuple(p)) for p in pos[:n]],
                    *[sr.box(0.07).translate(tuple(p)).material(red) for p in pos[n:]],
                    sr.plane(y=-3))  # fmt: skip
    program = codegen.compile_sdf(tree).program
    assert len(program.instances) == 2 and program.primitives == 1  # the plane stays code
    pts = RNG.uniform(-3, 3, (3000, 3))
    spheres = np.linalg.norm(pts[:, None] - pos[None, :n], axis=2) - 0.05
    q = np.abs(pts[:, None] - pos[None, n:]) - 0.035
    boxes = (np.linalg.norm(np.maximum(q, 0), axis=2) + np.minimum(q.max(axis=2), 0))
    brute = np.minimum(np.minimum(spheres.min(axis=1), boxes.min(axis=1)), pts[:, 1] + 3)
    scene = sr.Scene(tree)
    near = min(s.grid.margin for s in program.instances)
    assert_bound(scene.distance(pts), brute, near, atol=2e-5)
    close = brute < near
    nearest_box = boxes.min(axis=1) < np.minimum(spheres.min(axis=1), pts[:, 1] + 3) - 1e-4
    colours = np.array([scene.materials()[i].color for i in scene.material_at(pts)])
    assert (colours[nearest_box & close] == (1.0, 0.0, 0.0)).all()
    assert (colours[~nearest_box & close] != (1.0, 0.0, 0.0)).any(axis=1).all()


@pytest.mark.gl
def test_five_thousand_unioned_spheres_render_instead_of_crashing(tmp_path):
    """Such a union once made a shader too large for llvmpipe's compiler (a segfault)."""
    f = tmp_path / "line.py"
    f.write_text("import sdfray as sr\n"
                 "scene = sr.Scene(sr.union(*[sr.sphere(0.05).translate(x=i * 0.01)\n"
                 "                            for i in range(5000)]))\n")  # fmt: skip
    out = subprocess.run([sys.executable, "-m", "sdfray", "render", str(f), "-o",
                          str(tmp_path / "line.png"), "--size", "32x18"],
                         capture_output=True, text=True, timeout=300)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "line.png").exists()


def test_unique_rows_matches_numpys_unique_of_rows():
    from sdfray.scene.instances import unique_rows

    rng = np.random.default_rng(4)
    palette = rng.random((30, 3)).astype(np.float32)
    palette[5] = palette[4] * [1, 1, -1]  # rows that differ in one column only, and by sign
    palette[6] = [0.0, -0.0, 0.5]
    c = palette[rng.integers(0, 30, 5000)]
    rows, inverse = unique_rows(c)
    want_rows, want_inverse = np.unique(c, axis=0, return_inverse=True)
    assert np.array_equal(rows, want_rows) and np.array_equal(inverse, want_inverse.reshape(-1))
    assert np.array_equal(rows[inverse], c)


def test_color_ramp_runs_through_its_stops_and_refuses_a_bad_one():
    stops = [[0, 0, 0], [1, 0.5, 0], [1, 1, 1]]
    ramp = sr.color_ramp(stops, 5)
    np.testing.assert_allclose(ramp, [[0, 0, 0], [0.5, 0.25, 0], [1, 0.5, 0], [1, 0.75, 0.5],
                                      [1, 1, 1]])
    with pytest.raises(sr.SceneError, match="two RGB stops"):
        sr.color_ramp([[1, 1, 1]], 4)
