"""The instances grid built by compute shaders (sdfray/grid_gpu.py): valid as build_grid's is
(the distance read from it is never above the true distance of the union of all copies, and
equal to it where that is below the cell's bound), for hard unions of turned shapes, solid
spheres and smooth sets, with the outer grid found on the GPU and by the k-d tree; its lists
hold build_grid's margin lists; a picture through it is the NumPy-built grid's; and where the
GPU path cannot serve, build_grid's grid (or its error) comes back."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _util import psnr

import sdfray as sr
from sdfray import grid_gpu
from sdfray.grid import EXACT, EXACT_CELLS, MAX_CANDIDATES, build_grid
from sdfray.library.instances import nearestInstance
from sdfray.library.operators import opSmoothUnion
from sdfray.scene.instances import BLEND_MAX

RNG = np.random.default_rng(11)
CAM = sr.Camera(position=(0, 2.5, 7), target=(0, 0, 0))


def cloud(n, seed=1, spread=2.0, r=(0.1, 0.35)):
    rng = np.random.default_rng(seed)
    return rng.uniform(-spread, spread, (n, 3)), rng.uniform(*r, n)


def quaternions(n, seed=2):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q * np.where(q[:, 3:] < 0, -1, 1)  # w >= 0, as the data stores them


def rotate(q, v):
    """v turned by unit quaternions q (x, y, z, w), in float64."""
    u, w = q[..., :3], q[..., 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def sample_points(g, pos, rad):
    """Points of the inner box (a third on faces between cells), next to the copies' surfaces,
    in the outer grid and beyond it."""
    inner = RNG.uniform(g.lo, g.hi, (2500, 3))
    snap = RNG.integers(0, 3, 800)
    rows = np.arange(800)
    inner[rows, snap] = g.lo[snap] + np.round((inner[rows, snap] - g.lo[snap]) / g.cell) * g.cell
    dirs = RNG.normal(size=(1000, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    pick = RNG.integers(0, len(pos), 1000)
    surface = pos[pick] + dirs * rad[pick, None] * RNG.uniform(0.9, 1.2, (1000, 1))
    outer = RNG.uniform(g.outer_lo, g.outer_hi, (2500, 3))
    outer = outer[((outer < g.lo) | (outer > g.hi)).any(axis=1)][:1200]
    beyond = RNG.normal(size=(200, 3)) * 40.0
    return np.concatenate([inner, surface, outer, beyond]).astype(np.float32)


def cell_bound(g, pts):
    """The bound of the cell the shader reads at each point (float32 cells, as it finds them);
    -inf beyond the outer grid (no equality is owed there)."""
    f32 = pts.astype(np.float32)
    inside = ((f32 >= g.lo) & (f32 <= g.hi)).all(axis=1)
    c = np.clip(np.floor((f32 - g.lo) / np.float32(g.cell)).astype(int), 0, np.array(g.dims) - 1)
    nx, ny, _ = g.dims
    cell = c[:, 0] + nx * (c[:, 1] + ny * c[:, 2])
    co = np.floor((f32 - g.outer_lo) / np.float32(g.outer_cell)).astype(int)
    in_outer = ((co >= 0) & (co < np.array(g.outer_dims))).all(axis=1)
    co = np.clip(co, 0, np.array(g.outer_dims) - 1)
    ox, oy, _ = g.outer_dims
    cell_o = g.outer_first + co[:, 0] + ox * (co[:, 1] + oy * co[:, 2])
    bound = np.where(inside, g.bound[cell], g.bound[cell_o]).astype(np.float64)
    return np.where(inside | in_outer, bound, -np.inf)


def field_of(g, pts, radius, shape, solid, k=0.0):
    data, cells, lists = g.textures()
    return nearestInstance(pts, data, cells, lists, g.lo, g.hi, g.dims, g.cell, g.outer_lo,
                           g.outer_hi, g.outer_dims, g.outer_cell, g.outer_pad, g.outer_first,
                           g.pad, radius, shape, solid=solid, k=k)[:, 0]  # fmt: skip


def assert_valid(got, exact, bound, atol=2e-5):
    """got never above exact; equal to it where exact is below the cell's bound."""
    got, exact = np.asarray(got, np.float64), np.asarray(exact, np.float64)
    assert (got <= exact + atol).all(), (got - exact).max()
    close = exact < bound - atol
    assert close.sum() >= 1000, close.sum()
    np.testing.assert_allclose(got[close], exact[close], atol=atol)


def sphere_shape(q):
    return np.stack([np.linalg.norm(q, axis=1) - 1.0, np.zeros(len(q))], axis=1).astype(
        np.float32)


def box_shape(q):
    b = np.array([0.6, 0.35, 0.2], np.float32)
    e = np.abs(q) - b
    d = np.linalg.norm(np.maximum(e, 0), axis=1) + np.minimum(e.max(axis=1), 0)
    return np.stack([d, np.zeros(len(q))], axis=1).astype(np.float32)


@pytest.mark.parametrize("outer", ["gpu", "numpy"])
def test_a_hard_union_of_turned_boxes_is_valid(gl, outer):
    pos, scale = cloud(400, seed=3, r=(0.3, 0.7))
    q = quaternions(400)
    radius = float(np.linalg.norm([0.6, 0.35, 0.2]))
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, scale, radius, q, outer=outer)
    pts = sample_points(g, pos, scale * radius)
    local = rotate(np.concatenate([-q[None, :, :3], q[None, :, 3:]], axis=2),
                   pts[:, None] - pos[None]) / scale[None, :, None]  # fmt: skip
    exact = (box_shape(local.reshape(-1, 3))[:, 0].reshape(len(pts), -1) * scale[None]).min(1)
    assert_valid(field_of(g, pts, radius, box_shape, False), exact, cell_bound(g, pts))


@pytest.mark.parametrize("outer", ["gpu", "numpy"])
def test_solid_spheres_are_valid(gl, outer):
    pos, rad = cloud(600, seed=4, spread=2.5)
    pos[:60] = pos[60:120] + 0.04  # a few tight clusters
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, rad, 1.0, solid=True, outer=outer)
    pts = sample_points(g, pos, rad)
    exact = (np.linalg.norm(pts[:, None] - pos[None], axis=2) - rad[None]).min(axis=1)
    assert_valid(field_of(g, pts, 1.0, sphere_shape, True), exact, cell_bound(g, pts))


def folded(points, pos, rad, k):
    """The smooth set by its definition: the BLEND_MAX nearest of all copies folded nearest
    first with the library's smooth union."""
    d = np.linalg.norm(points[:, None] - pos[None], axis=2) - rad[None]
    w = np.sort(d, axis=1)[:, :BLEND_MAX].astype(np.float32)
    res = w[:, 0]
    for i in range(1, w.shape[1]):
        res = opSmoothUnion(np.stack([res, 0 * res], -1), np.stack([w[:, i], 0 * res], -1),
                            np.float32(k))[:, 0]  # fmt: skip
    return res


def test_a_smooth_set_is_the_fold_near_surfaces_and_a_lower_bound_elsewhere(gl):
    pos, rad = cloud(300, seed=5, r=(0.15, 0.3))
    k = 0.2
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, rad, 1.0, solid=True, blend=k, outer="gpu")
    pts = sample_points(g, pos, rad)
    want = folded(pts, pos, rad, k)
    got = field_of(g, pts, 1.0, sphere_shape, True, k=k)
    assert (got <= want + 2e-6 * (1 + np.abs(want))).all(), (got - want).max()  # float32
    near = want < 0.3  # near surfaces the lists hold every copy that blends (grid.py)
    assert near.sum() > 800
    np.testing.assert_allclose(got[near], want[near], atol=2e-6)
    nearest = (np.linalg.norm(pts[:, None] - pos[None], axis=2) - rad[None]).min(axis=1)
    assert (nearest - want).max() > 0.04  # the blend is real


def test_the_lists_hold_build_grids_margin_lists_and_the_bounds_are_no_lower(gl):
    """A large grid (no nearest lists in build_grid) of a hard set: the same cells, each GPU
    list sorted nearest first and holding the NumPy one, the empty cells' bounds no lower
    (an exact distance transform at full resolution) where the same cells list something."""
    pos, rad = cloud(3000, seed=6, r=(0.03, 0.06))
    ref = build_grid(pos, rad, 1.0)
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, rad, 1.0)
    assert math.prod(ref.dims) > EXACT_CELLS  # margin lists only in build_grid too
    assert (g.dims, g.cell, g.margin, g.pad, g.outer_dims, g.outer_cell) == (
        ref.dims, ref.cell, ref.margin, ref.pad, ref.outer_dims, ref.outer_cell)
    np.testing.assert_array_equal(g.index, ref.index)
    inner = ref.outer_first
    assert (g.count[:inner] >= ref.count[:inner]).all()
    assert (g.count[:inner] - ref.count[:inner]).sum() < 1e-3 * ref.count.sum()  # rounding
    for c in RNG.choice(np.flatnonzero(ref.count[:inner]), 3000, replace=False):
        mine = g.candidates[g.start[c] : g.start[c] + g.count[c]]
        theirs = ref.candidates[ref.start[c] : ref.start[c] + ref.count[c]]
        assert set(theirs) <= set(mine) and len(set(mine)) == len(mine)
        centre = g.lo + (np.array([c % g.dims[0], c // g.dims[0] % g.dims[1],
                                   c // (g.dims[0] * g.dims[1])]) + 0.5) * g.cell  # fmt: skip
        key = np.linalg.norm(centre - g.positions[mine], axis=1) - g.scales[mine]
        assert (np.diff(key) >= -1e-5).all()  # nearest first
    same = (g.count[:inner] > 0) == (ref.count[:inner] > 0)
    assert same.mean() > 0.99
    # where the neighbourhood is the same the transform is the same: bounds agree, or are higher
    empty = same & (ref.count[:inner] == 0)
    assert (g.bound[:inner][empty] >= ref.bound[:inner][empty] * (1 - 1e-5) - 0.2 * g.cell).all()
    # the outer grid lists 16 (build_grid's k-d tree drops some); bounds within rounding
    assert (g.count[inner:] == 16).all() and (ref.count[inner:] <= 16).all()
    bg, br = np.minimum(g.bound[inner:], EXACT), np.minimum(ref.bound[inner:], EXACT)
    np.testing.assert_allclose(bg, br, rtol=1e-4, atol=1e-4 * g.outer_cell)


def nearest_listing_gap(g) -> np.ndarray:
    """Per empty inner cell, the distance (in cells, between centres) to the cell whose start
    its texel holds, less the distance to the nearest cell that lists something."""
    from scipy.ndimage import distance_transform_edt

    inner = g.outer_first
    count, start = g.count[:inner], g.start[:inner]
    listing = np.flatnonzero(count > 0)
    owner = dict(zip(start[listing].tolist(), listing.tolist()))  # distinct: counts > 0
    empty = np.flatnonzero(count == 0)
    chosen = np.array([owner[s] for s in start[empty].tolist()])
    nx, ny, nz = g.dims

    def xyz(flat):
        return np.stack([flat % nx, flat // nx % ny, flat // (nx * ny)], axis=1)

    got = np.linalg.norm(xyz(chosen) - xyz(empty), axis=1)
    want = distance_transform_edt(count.reshape(nz, ny, nx) == 0).reshape(-1)[empty]
    return got - want


@pytest.mark.parametrize("builder", ["numpy", "gpu"])
def test_an_empty_cells_start_is_the_nearest_listing_cells(gl, builder):
    """The soft shadows read an empty cell's start as the first copy of the nearest cell that
    lists one: in both builds that cell is at the distance transform's distance (ties may
    pick different cells), and the listing cells keep their own starts."""
    pos, rad = cloud(3000, seed=6, r=(0.03, 0.06))
    build = build_grid if builder == "numpy" else (
        lambda *a: grid_gpu.build_grid_gpu(gl.ctx, *a))
    g = build(pos, rad, 1.0)
    gap = nearest_listing_gap(g)
    assert len(gap) > 1000
    np.testing.assert_allclose(gap, 0.0, atol=1e-9)
    inner = g.outer_first
    listing = g.count[:inner] > 0
    assert (np.diff(g.start[:inner][listing]) == g.count[:inner][listing][:-1]).all()


def test_a_picture_through_the_gpu_grid_is_the_numpy_grids(gl, monkeypatch):
    pos, rad = cloud(4000, seed=8, spread=2.2, r=(0.04, 0.09))
    palette = np.array([[0.8, 0.3, 0.1], [0.2, 0.5, 0.8]])
    scene = sr.Scene(sr.spheres(pos, rad, colors=palette[np.arange(4000) % 2], inline=False)
                     | sr.plane(y=-2.6).material(color="#bbbbbb"), camera=CAM)  # fmt: skip
    pictures = {}
    for builder in ("numpy", "gpu"):
        monkeypatch.setattr(grid_gpu, "BUILDER", builder)
        pictures[builder] = gl.render(scene, 160, 90)
    assert pictures["gpu"].std() > 10
    assert psnr(pictures["gpu"], pictures["numpy"]) >= 45.0


def test_numpy_builds_everywhere_and_auto_keeps_it_on_a_cpu_rasteriser_and_for_few_copies(
        gl, monkeypatch):  # fmt: skip
    monkeypatch.setattr(grid_gpu, "BUILDER", "numpy")
    assert grid_gpu._gpu_context(10**6) is None
    monkeypatch.setattr(grid_gpu, "BUILDER", "auto")
    assert grid_gpu._gpu_context(50) is None  # few copies
    if grid_gpu._software(gl.ctx):
        assert grid_gpu._gpu_context(10**6) is None
    else:
        assert grid_gpu._gpu_context(10**6) is gl.ctx


class _NoCompute:
    version_code = 330


def _same_grid(a, b):
    for name in ("dims", "cell", "margin", "outer_dims", "outer_first"):
        assert getattr(a, name) == getattr(b, name), name
    for name in ("positions", "start", "count", "bound", "near", "candidates", "index"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize("ctx", [None, _NoCompute()], ids=["no-context", "gl-3.3"])
def test_without_compute_shaders_it_is_build_grids_grid(ctx):
    pos, rad = cloud(200, seed=9)
    _same_grid(grid_gpu.build_grid_gpu(ctx, pos, rad, 1.0), build_grid(pos, rad, 1.0))


def test_solid_balls_that_need_pruning_fall_back_to_build_grid(gl):
    """300 nested balls: every cell near them would list all 300 (more than MAX_CANDIDATES)
    without build_grid's pruning, which keeps only the largest (always the nearest)."""
    pos = RNG.normal(size=(300, 3)) * 1e-3
    rad = np.linspace(0.1, 1.0, 300)
    assert grid_gpu.start_grid_gpu(gl.ctx, pos, rad, 1.0, solid=True) is None
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, rad, 1.0, solid=True)
    _same_grid(g, build_grid(pos, rad, 1.0, solid=True))
    assert g.count.max() <= MAX_CANDIDATES


def test_too_many_overlapping_copies_say_so_as_build_grid_does(gl):
    with pytest.raises(sr.SceneError, match="overlap within one grid cell"):
        grid_gpu.build_grid_gpu(gl.ctx, np.zeros((MAX_CANDIDATES + 1, 3)),
                                np.ones(MAX_CANDIDATES + 1), 1.0)  # fmt: skip


def test_the_renderer_binds_the_grids_own_textures_and_a_pickle_is_a_plain_grid(gl):
    import pickle

    pos, rad = cloud(300, seed=12)
    g = grid_gpu.build_grid_gpu(gl.ctx, pos, rad, 1.0, solid=True, outer="numpy")
    assert isinstance(g, grid_gpu.GPUGrid) and g._read is None  # nothing read back yet
    own = g.gl_textures(gl.ctx)
    assert own is not None and all(t is not None for t in own)
    assert g.gl_textures(object()) is None  # another context uploads the arrays
    gl._instance_data(g)
    assert gl._instance_textures[0][1] == own and gl._instance_textures[0][2]  # its own
    assert g._read is None  # bound without a read-back
    plain = pickle.loads(pickle.dumps(g))
    assert type(plain) is grid_gpu.Grid
    for a, b in zip(plain.textures(), g.textures()):
        np.testing.assert_array_equal(a, b)
    # the textures the GPU built are as tall as the NumPy grid's (never a power of two)
    assert [t.size[1] for t in own] == [t.shape[0] for t in plain.textures()]


def test_the_build_gives_the_current_context_back(gl, monkeypatch):
    """Lowering can run inside another renderer's frame: the GPU build makes the shared
    context current for its passes, then makes the one that was current current again."""
    from sdfray.render import gl as gl_module

    calls = []

    class Other:
        def make_current(self):
            calls.append("other")
            gl_module._current.renderer = self

    monkeypatch.setattr(grid_gpu, "BUILDER", "gpu")
    pos, rad = cloud(100, seed=13)
    gl_module._current.renderer = Other()
    try:
        g = grid_gpu.build_instances_grid(pos, rad, 1.0, solid=True)
        assert calls and gl_module._current.renderer.__class__ is Other
    finally:
        gl.make_current()
    assert isinstance(g, grid_gpu.GPUGrid)


def test_a_scene_file_loads_on_its_own_thread_with_the_numpy_build_and_renders_after(
        gl, monkeypatch, tmp_path):  # fmt: skip
    # a GL context is current on one thread at a time: building on the loader's thread with the
    # shared context once broke every later frame ("cannot create program")
    import threading

    from sdfray.loader import load_scene

    monkeypatch.setattr(grid_gpu, "BUILDER", "gpu")
    path = tmp_path / "balls.py"
    path.write_text("import numpy as np\nimport sdfray as sr\n"
                    "rng = np.random.default_rng(3)\n"
                    "scene = sr.Scene(sr.spheres(rng.uniform(-1, 1, (300, 3)), 0.1)"
                    " | sr.plane(y=-1.2))\n")  # fmt: skip
    pictures = [load_scene(str(path)).render(48, 27) for _ in range(2)]
    assert pictures[0].std() > 5 and np.array_equal(pictures[0], pictures[1])
    elsewhere = []
    t = threading.Thread(target=lambda: elsewhere.append(grid_gpu._gpu_context(10**6)))
    t.start()
    t.join()
    assert elsewhere == [None] and grid_gpu._gpu_context(10**6) is gl.ctx
