"""Mesh export (sdfray/mesh): closed meshes of the right size and shape, sparse sampling that
matches a dense grid, the GPU sampler against its NumPy twin, the shape tree's boxes, files
that trimesh reads back, and the CLI's bad-input lines."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from _util import one_line_error, run_cli

import sdfray as sr
from sdfray.mesh import FORMATS, meshable, report_of, to_mesh, write_mesh
from sdfray.mesh.bounds import shape_box, without_ground
from sdfray.mesh.extract import MarchingCubes
from sdfray.mesh.sample import Sampler, active_bricks, plan_grid
from sdfray.scene.scene import as_scene

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_sphere_volume_and_watertight_at_256(gl):
    r = 0.8
    mesh = to_mesh(sr.sphere(r), resolution=256, backend="gl")
    report = report_of(mesh)
    assert report.watertight and report.manifold
    assert mesh.is_watertight and mesh.volume > 0   # outward winding
    exact = 4 / 3 * math.pi * r**3
    assert abs(mesh.volume - exact) / exact < 0.005
    assert report.within_half_voxel, report.max_abs_sdf_voxels
    # sparse: the bricks far from the surface (inside and out) were never sampled
    assert report.bricks < 0.6 * report.bricks_total


def test_box_volume_and_sharp_corners(gl):
    size = np.array([1.0, 0.8, 0.6])
    for res in (40, 97):
        mesh = to_mesh(sr.box(tuple(size)).translate(x=0.3), resolution=res, sharp=True,
                       backend="gl")
        report = report_of(mesh)
        assert report.watertight, res
        corners = np.array(list(itertools.product(*[(-s / 2, s / 2) for s in size])))
        corners[:, 0] += 0.3
        gap = np.linalg.norm(mesh.vertices[None] - corners[:, None], axis=2).min(axis=1)
        assert np.all(gap <= 0.1 * report.voxel), gap / report.voxel
        assert mesh.volume == pytest.approx(float(np.prod(size)), rel=1e-4)
    # marching cubes cuts the corners off: the option is what keeps them
    smooth = to_mesh(sr.box(tuple(size)), resolution=40, backend="gl")
    gap = np.linalg.norm(smooth.vertices - size / 2, axis=1).min()
    assert gap > 0.2 * report_of(smooth).voxel


def test_sparse_bricks_weld_into_the_dense_marching_cubes(gl):
    """The welded bricks are the same mesh as one marching-cubes pass over the whole grid."""
    from skimage.measure import marching_cubes

    shape = sr.union(sr.torus(0.7, 0.25), sr.sphere(0.45).translate(y=0.3), k=0.1)
    scene, box, _ = meshable(as_scene(shape))
    grid = plan_grid(box, resolution=60, brick=16)   # sub-bricks of 8: two a side
    sampler = Sampler(scene, "gl")
    active = active_bricks(sampler, grid)
    assert 0 < len(active) < grid.brick_count
    mc = MarchingCubes(grid)
    values, near = sampler.bricks(grid, active)
    assert near is not None and 0 < near.mean() < 1   # sub-bricks skipped, and scans too
    mc.add(values, active, near)
    verts, faces = mc.mesh()
    sparse = trimesh.Trimesh(verts, faces, process=False)
    n = grid.corners
    dense = sampler.at(grid.points(np.indices(n).reshape(3, -1).T))[:, 0].reshape(n)
    from sdfray.mesh.extract import off_zero

    dv, df, _, _ = marching_cubes(off_zero(dense, grid.voxel), 0.0)
    full = trimesh.Trimesh(dv, df, process=False)
    assert sparse.is_watertight
    assert len(sparse.faces) == len(full.faces) and len(sparse.vertices) == len(full.vertices)
    assert sparse.volume == pytest.approx(full.volume, rel=1e-6)


def test_a_2048_grid_costs_what_its_surface_costs(gl):
    """No dense array: a small sphere in a 2048^3 grid samples a few bricks, in little memory."""
    import tracemalloc

    tracemalloc.start()
    try:
        mesh = to_mesh(sr.sphere(0.03), bounds="-1,-1,-1,1,1,1", resolution=2048, backend="gl")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    report = report_of(mesh)
    assert min(report.resolution) >= 2048 and report.watertight
    assert report.bricks < 100 < 250_000 < report.bricks_total
    assert peak < 200e6   # a dense 2048^3 float32 grid is 34 GB
    assert mesh.volume == pytest.approx(4 / 3 * math.pi * 0.03**3, rel=0.01)


def test_marching_cubes_in_processes_is_the_same_mesh(gl):
    scene, box, _ = meshable(as_scene(sr.torus(0.7, 0.25)))
    grid = plan_grid(box, resolution=64, brick=16)
    sampler = Sampler(scene, "gl")
    active = active_bricks(sampler, grid)
    values, near = sampler.bricks(grid, active)
    meshes = []
    for workers in (1, 2):
        mc = MarchingCubes(grid, workers)
        mc.parallel_from = 1
        mc.add(values, active, near)
        assert (mc._pool is not None) == (workers == 2)
        meshes.append(mc.mesh())
    (v1, f1), (v2, f2) = meshes
    assert np.array_equal(v1, v2) and np.array_equal(f1, f2)


def test_gpu_brick_sampling_matches_the_numpy_twin(gl):
    shape = sr.box(0.8).rotate(30, "y") - sr.cylinder(0.3, 2.0)
    scene, box, _ = meshable(as_scene(shape))
    grid = plan_grid(box, resolution=64, brick=16)
    origins = grid.brick_origins()[::7]
    a = Sampler(scene, "gl").samples(grid, origins, 17)
    b = Sampler(scene, "numpy").samples(grid, origins, 17)
    assert a.shape == b.shape == (len(origins), 17, 17, 17)
    assert np.max(np.abs(a - b)) < 1e-5


def test_numpy_backend_mesh():
    mesh = to_mesh(sr.sphere(0.5), resolution=32, backend="numpy")
    report = report_of(mesh)
    assert report.device == "NumPy" and report.watertight
    assert mesh.volume == pytest.approx(4 / 3 * math.pi * 0.125, rel=0.02)


@pytest.mark.parametrize("shape", [
    sr.box((1, 2, 3)).rotate(35, "z").translate(x=1),
    sr.cylinder(0.4, 1.2).rotate(70, (1, 1, 0)).translate(z=-2),
    sr.torus(1.0, 0.2).rotate(euler=(20, 40, 60)),
    (sr.sphere(0.3).translate(x=1, y=0.5).mirror("xz")) | sr.capsule((0, 0, 0), (0, 2, 1), 0.2),
    sr.union(sr.box(0.5), sr.sphere(0.4).translate(y=0.5), k=0.2) & sr.box((0.6, 3, 3)),
    sr.box(0.3).repeat((1, 0, 0), count=(2, 0, 0)).scale(1.5),
    # lopsided and turned twice: the box of a turned box is loose, but it must hold
    pytest.param(sr.capsule((0, 0, 0), (0, 2, 1), 0.2).rotate(50, "x").rotate(-30, (0, 1, 1)),
                 id="turned-capsule"),
    # half-spaces cut what they meet: a capped sphere, a floor slab of a tall extrusion
    sr.sphere(1) & sr.plane(y=0.2),
    sr.intersection(sr.box(2), sr.plane((0, -1, 0), 0.3), k=0.1),
    sr.circle(0.4).extrude(60).rotate(-90, "x") & sr.plane(y=1.5) & sr.plane((0, -1, 0), 0),
    sr.circle(0.3).translate(x=0.2).revolve(1.0),
    sr.rounded_rectangle((1.0, 1.0), 0.2).extrude(0.5, twist=40).translate(y=1),
    # an endless row cut by a box: the row's own extent across it
    sr.box((0.2, 1, 0.2)).repeat((1, 0, 0)) & sr.box((3.1, 4, 4)),
])
def test_shape_box_holds_the_inside(shape, request):
    lo, hi = shape_box(shape)
    rng = np.random.default_rng(1)
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    p = centre + rng.uniform(-1.6, 1.6, (200_000, 3)) * half   # around the box and beyond
    d = as_scene(shape).distance(p)
    inside = p[d < 0]
    assert len(inside) > 100
    assert np.all(inside >= lo - 1e-6) and np.all(inside <= hi + 1e-6)
    if "turned-capsule" in request.node.name:
        return
    # and it is not loose: the inside reaches near every face
    assert np.all(inside.min(axis=0) < lo + 0.25 * (hi - lo))
    assert np.all(inside.max(axis=0) > hi - 0.25 * (hi - lo))


def test_unbounded_shapes_and_the_ground_rule():
    assert shape_box(sr.plane(y=0)) is None
    assert shape_box(sr.sphere(1).repeat(2.0)) is None
    assert shape_box(sr.box(1).repeat((2.0, 0, 0))) is None
    assert shape_box(sr.sphere(1) | sr.plane(y=0.5)) is None
    for slanted in (sr.plane((1, 1, 0), 0.5), sr.plane(y=0.5).rotate(30, "x")):
        assert np.array_equal(shape_box(sr.sphere(1) & slanted), shape_box(sr.sphere(1)))
    tree, dropped = without_ground(sr.sphere(1) | sr.plane(y=-1).material(color="#808080"))
    assert dropped == 1 and tree == sr.sphere(1)
    with pytest.raises(sr.SceneError, match="unbounded"):
        to_mesh(sr.sphere(0.4).repeat(2.0), resolution=16)
    with pytest.raises(sr.SceneError, match="only a ground plane"):
        to_mesh(sr.Scene(sr.plane(y=0)), resolution=16)


def test_a_mesh_is_of_the_scene_at_its_time():
    grow = sr.Param("r", sr.Keyframes({0: 0.6, 2: 1.2}), 0.5, 1.5)
    scene = sr.Scene(sr.sphere(grow))
    for t, r in ((0, 0.6), (2, 1.2)):
        mesh = to_mesh(scene.at(t), resolution=24, backend="numpy")
        assert np.allclose(mesh.bounds, [[-r] * 3, [r] * 3], atol=0.02), t
    pinned = scene.at(2)
    pinned.set("params.r", 0.9)   # set by hand: it stays, whatever the time
    assert np.allclose(to_mesh(pinned, resolution=24, backend="numpy").bounds[1], 0.9, atol=0.02)
    start = np.array([[0, 0, 0], [1, 0, 0]], np.float32)
    moving = sr.Scene(sr.moving_instances(sr.sphere(0.3),
                                          lambda t: start + np.float32((0, t, 0)))
                      | sr.plane(y=-1))
    mesh = to_mesh(moving.at(3), resolution=24, backend="numpy")
    assert report_of(mesh).watertight
    assert np.allclose(mesh.bounds, [[-0.3, 2.7, -0.3], [1.3, 3.3, 0.3]], atol=0.03)


def test_the_divided_box_meshes_whole():
    """Half-spaces and endless repeats inside intersections bound the part: its grid is the
    part's size, not the 100-unit extrusion it is cut from."""
    from sdfray.loader import load_scene

    scene = load_scene(Path(__file__).parent.parent / "examples/modeling/divided_box.py")
    mesh = to_mesh(scene, resolution=96, backend="numpy")
    report = report_of(mesh)
    assert report.watertight and report.voxel < 0.25
    assert np.allclose(mesh.bounds, [[-6.25, 0, -8.25], [6.25, 2, 5.5]], atol=0.1)


def test_bounds_cut_and_cap_a_plane(gl):
    mesh = to_mesh(sr.plane(y=0.25), bounds="-1,-1,-1,1,1,1", ground=True, resolution=32,
                   backend="gl", sharp=True)
    assert report_of(mesh).watertight
    assert mesh.volume == pytest.approx(2 * 2 * 1.25, rel=1e-4)


def test_simplify_to_a_triangle_count(gl):
    mesh = to_mesh(sr.torus(0.8, 0.3), resolution=96, faces=3000, backend="gl")
    assert 2000 <= len(mesh.faces) <= 3300
    assert mesh.volume == pytest.approx(2 * math.pi**2 * 0.8 * 0.3**2, rel=0.02)


def test_every_format_reloads_with_colours_where_kept(gl, tmp_path):
    shape = (sr.sphere(0.5).material(color="#ff0000")
             | sr.box(0.6).translate(x=0.8).material(color="#0000ff")
             | sr.box(0.4).translate(x=-0.8).material(color="#808080"))
    mesh = to_mesh(shape, resolution=40, backend="gl")
    for ext in FORMATS:
        path = write_mesh(mesh, tmp_path / f"part{ext}")
        back = trimesh.load(path, force="mesh")
        assert len(back.faces) == len(mesh.faces), ext
        assert back.volume == pytest.approx(mesh.volume, rel=1e-4), ext
        if ext in (".ply", ".glb", ".obj"):
            rgb = {tuple(c) for c in np.asarray(back.visual.vertex_colors)[:, :3]}
            assert (255, 0, 0) in rgb and (0, 0, 255) in rgb, ext
            # sRGB in .ply and .obj; glTF's COLOR_0 is linear: 0x80 is 0.216 there
            grey = (55, 55, 55) if ext == ".glb" else (128, 128, 128)
            assert grey in rgb, (ext, grey)
    assert (tmp_path / "part.stl").read_bytes()[:80] != b"solid"   # binary STL


# ---- the command line -------------------------------------------------------------------

def test_cli_writes_and_summarises(gl, tmp_path, capsys):
    out = tmp_path / "bracket.stl"
    code, stdout, err = run_cli(["mesh", str(EXAMPLES / "bracket.py"), "-o", str(out),
                                 "--resolution", "64", "--backend", "gl"], capsys)
    assert code == 0, err
    assert "left out 1 ground plane" in err
    line = stdout.strip()
    assert line.startswith(f"wrote {out} (") and "watertight" in line and "max |sdf|" in line
    assert "NOT" not in line
    assert trimesh.load(out).is_watertight


@pytest.mark.parametrize("args, message", [
    (["--resolution", "0"], "resolution: must be a whole number 8..4096, got 0"),
    (["--resolution", "100000"], "resolution: must be a whole number 8..4096, got 100000"),
    (["--voxel", "-1"], "voxel: must be a positive number"),
    (["--bounds", "1,2,3"], "bounds: must be six finite numbers"),
    (["--faces", "2"], "faces: must be a whole number of at least 4"),
    (["-o", "{dir}/part.xyz"], "unknown mesh format '.xyz'"),
    (["-o", "{dir}/nowhere/part.stl"], "does not exist"),
    (["--bounds=5,5,5,6,6,6", "--resolution", "16", "--backend", "numpy"],
     "part.stl: the mesh is empty (no surface inside the box at this resolution): nothing "
     "written"),
    (["--bogus"], "sdfray mesh: error: unrecognized arguments: --bogus (see sdfray mesh --help)"),
])
def test_cli_bad_input_is_one_line_and_keeps_the_file(tmp_path, capsys, args, message):
    old = tmp_path / "part.stl"
    old.write_bytes(b"precious")
    scene = tmp_path / "ball.py"
    scene.write_text("import sdfray as sr\nscene = sr.sphere(1)\n")
    args = [a.replace("{dir}", str(tmp_path)) for a in args]
    if "-o" not in args:
        args += ["-o", str(old)]
    code, _, err = run_cli(["mesh", str(scene), *args], capsys)
    assert code == 2
    assert message in one_line_error(err)
    assert old.read_bytes() == b"precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ball.py", "part.stl"]


def test_cli_unbounded_needs_bounds(tmp_path, capsys):
    scene = tmp_path / "lattice.py"
    scene.write_text("import sdfray as sr\nscene = sr.sphere(0.3).repeat(1.0)\n")
    out = tmp_path / "lattice.stl"
    code, _, err = run_cli(["mesh", str(scene), "-o", str(out), "--resolution", "16"], capsys)
    assert code == 2 and "unbounded" in one_line_error(err) and "--bounds" in err
    assert not out.exists()
    code, stdout, err = run_cli(["mesh", str(scene), "-o", str(out), "--resolution", "32",
                                 "--bounds", "-1.2,-1.2,-1.2,1.2,1.2,1.2",
                                 "--backend", "numpy"], capsys)
    assert code == 0, err
    mesh = trimesh.load(out)
    assert mesh.is_watertight   # the spheres cut by the box are capped


# ---- the viewer's "mesh" button ----------------------------------------------------------

VIEWER_SCENE = """\
import sdfray as sr
ball = sr.sphere(sr.Param("radius", 0.8, 0.3, 1.2)).translate(y=1.0).material(color="#d9772b")
scene = sr.Scene(ball | sr.plane(y=0), camera=sr.Camera(position=(0, 3, 7), target=(0, 0.6, 0)))
"""


@pytest.fixture
def served(tmp_path):
    from sdfray.viewer.server import Viewer, start_in_thread

    scene = tmp_path / "ball.py"
    scene.write_text(VIEWER_SCENE)
    running = start_in_thread(Viewer(str(scene)))
    yield running
    running.stop()


def _post(running, body, origin=None):
    import http.client
    import json

    conn = http.client.HTTPConnection("127.0.0.1", running.port, timeout=120)
    headers = {"Content-Type": "application/json"}
    if origin:
        headers["Origin"] = origin
    conn.request("POST", "/api/mesh", json.dumps(body), headers)
    r = conn.getresponse()
    out = r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    conn.close()
    return out


def test_viewer_serves_the_mesh_with_the_pages_values(served, tmp_path):
    state = {"values": {"params.radius": 0.5}, "camera": {}, "view": "beauty"}
    status, headers, body = _post(served, {**state, "format": "ply", "resolution": 48})
    assert status == 200, body[:200]
    assert headers["content-disposition"] == 'attachment; filename="ball.ply"'
    assert "watertight" in headers["x-sdfray-mesh"]
    path = tmp_path / "got.ply"
    path.write_bytes(body)
    mesh = trimesh.load(path)
    assert mesh.is_watertight   # the ground plane left out, the radius the page's
    assert mesh.volume == pytest.approx(4 / 3 * math.pi * 0.5**3, rel=0.01)
    for bad, message in [({**state, "format": "xyz"}, "unknown mesh format"),
                         ({**state, "resolution": 5000}, "resolution must be"),
                         ({**state, "values": {"params.nope": 1}}, "nope")]:
        status, _, body = _post(served, bad)
        assert status in (400, 422) and message in body.decode(), body
    status, _, _ = _post(served, state, origin="http://evil.example")
    assert status == 403


def test_viewer_mesh_button_downloads(browser, served, tmp_path):
    page = browser.new_page()
    try:
        page.goto(served.url)
        page.wait_for_function("() => window.sdfray && window.sdfray.frames > 0", timeout=60_000)
        assert page.locator("#download-mesh").is_visible()
        page.evaluate("window.sdfray.meshResolution = 48")   # the button's 256 is slow here
        with page.expect_download(timeout=120_000) as info:
            page.click("#download-mesh")
        download = info.value
        assert download.suggested_filename == "ball.stl"
        path = tmp_path / "ball.stl"
        download.save_as(path)
        assert trimesh.load(path).is_watertight
        page.wait_for_function("() => window.sdfray.meshes === 1")
        assert "downloaded ball.stl" in page.locator("#save-status").inner_text()
    finally:
        page.close()


def test_brick_entry_compiles_with_glslang(tmp_path):
    from _trees import everything
    from _util import glslang_check

    from sdfray import codegen

    source = codegen.compose(codegen.compile_sdf(everything()), "bricks")
    path = tmp_path / "everything_bricks.comp"
    path.write_text(source)
    glslang_check(path)


def test_shape_box_of_every_operation_holds_its_inside():
    from _trees import everything

    tree = everything()
    box = shape_box(tree)
    if box is None:   # an infinite repeat in it: its bounded operands instead
        parts = [c for c in tree.children if shape_box(c) is not None]
        assert parts
    else:
        parts = [tree]
    for part in parts:
        lo, hi = shape_box(part)
        p = np.random.default_rng(2).uniform(lo - (hi - lo), hi + (hi - lo), (300_000, 3))
        inside = p[as_scene(part).distance(p) < 0]
        assert np.all(inside >= lo - 1e-5) and np.all(inside <= hi + 1e-5), part.op
