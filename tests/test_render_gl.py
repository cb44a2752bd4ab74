"""The headless GL renderer: compute and fragment paths agree, tiles stitch seamlessly, an 8K
image works, the program cache never recompiles for uniform changes, every view renders."""

from __future__ import annotations

import time

import numpy as np
import pytest
from _util import psnr, save_failure

import sdfray as sr
from sdfray.default_scene import default_scene
from sdfray.render import gl as glmod

pytestmark = pytest.mark.gl  # every test here runs the GL renderer


def small_scene():
    return sr.Scene(
        sr.union(
            sr.sphere(0.8).material(color="#cc8040", shininess=48),
            sr.box(0.9).rotate(25, "y").translate(x=1.3, y=-0.4),
            k=0.3,
        )
        | sr.plane(y=-1).material(color="#bbbbbb"),
        camera=sr.Camera(position=(0.5, 1.2, 5), target=(0.3, -0.2, 0), fov=45),
        lights=[
            sr.PointLight(position=(3, 5, 3), shadow_k=10),
            sr.DirectionalLight(direction=(-1, -1, -0.5), intensity=0.3),
        ],
        fog=sr.Fog(density=0.04),
    )


def assert_same_picture(a, b, name, *, max_diff=1, min_psnr=50.0):
    assert a.shape == b.shape and a.dtype == b.dtype == np.uint8
    diff = np.abs(a.astype(int) - b.astype(int))
    if diff.max() > max_diff or psnr(a, b) < min_psnr:
        save_failure(name, a=a, b=b)
        pytest.fail(
            f"{name}: max difference {diff.max()}, PSNR {psnr(a, b):.1f} dB "
            f"({(diff > 0).mean():.2%} of values differ)"
        )


# ---- compute vs fragment ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("scene", "size"),
    [
        (default_scene, (97, 55)),  # odd sizes: not multiples of the 8x8 work groups
        (small_scene, (64, 40)),
    ],
    ids=["default", "small"],
)
def test_compute_and_fragment_give_the_same_image(gl, scene, size):
    if not gl.has_compute:
        pytest.skip("no compute shaders on this GL")
    s = scene()
    w, h = size
    compute = gl.render(s, w, h, mode="compute")
    fragment = gl.render(s, w, h, mode="fragment")
    assert compute.shape == (h, w, 3)
    assert_same_picture(compute, fragment, f"compute_vs_fragment_{scene.__name__}")


def test_images_are_sized_off_the_powers_of_two_and_the_picture_is_the_tiles(gl):
    """llvmpipe compiles a shader variant per class of image size (a power of two or not): the
    runtime's images are one class, holding the tile at their corner, and the shaders bound
    the tile by u_tileSize. A 64 x 32 picture through 65 x 33 images (the outlier pass reads
    neighbours up to the tile's edge, not the image's) is the NumPy twin's, on both paths."""
    from _oracle import CLOSE, MIN_PSNR

    from sdfray.library import render_reference

    s = small_scene()
    compute = gl.render(s, 64, 32, mode="compute")
    fragment = gl.render(s, 64, 32, mode="fragment")
    sizes = {tex.size for (w, h, *_), tex in gl._textures.items() if (w, h) == (64, 32)}
    assert sizes == {(65, 33)}, sizes
    assert_same_picture(compute, fragment, "pot_compute_vs_fragment")
    twin = render_reference(s, 64, 32)
    diff = np.abs(compute.astype(int) - twin.astype(int)).max(axis=-1)
    assert psnr(compute, twin) >= MIN_PSNR and (diff <= CLOSE).mean() >= 0.99, psnr(compute, twin)


@pytest.mark.parametrize("view", ["normals", "shadow", "depth", "material"])
def test_compute_and_fragment_agree_on_views(gl, view):
    s = small_scene()
    a = gl.render(s, 48, 30, mode="compute", view=view)
    b = gl.render(s, 48, 30, mode="fragment", view=view)
    assert_same_picture(a, b, f"compute_vs_fragment_{view}")


def test_backend_names_pick_the_paths(gl):
    s = small_scene()
    assert np.array_equal(
        s.render(32, 20, backend="gl-compute"), gl.render(s, 32, 20, mode="compute")
    )
    assert np.array_equal(
        s.render(32, 20, backend="gl-fragment"), gl.render(s, 32, 20, mode="fragment")
    )
    with pytest.raises(sr.SceneError, match="backend: unknown backend 'vulkan'"):
        s.render(8, 8, backend="vulkan")


# ---- tiles --------------------------------------------------------------------------------------


@pytest.mark.parametrize("mode", ["compute", "fragment"])
@pytest.mark.parametrize("tile", [16, 24, 37])
def test_tiled_render_is_identical_to_untiled(gl, monkeypatch, mode, tile):
    """Tiles of any size (a partial last row and column included) stitch seamlessly: the
    same pixels as one pass, bit for bit. (The outlier pass looks at each tile alone: off.)"""
    s = small_scene()
    s.shading.aa_outliers = False
    w, h = 101, 61
    whole = gl.render(s, w, h, mode=mode)
    monkeypatch.setattr(glmod, "TILE", tile)
    tiled = gl.render(s, w, h, mode=mode)
    if not np.array_equal(tiled, whole):
        save_failure(f"tiles_{mode}_{tile}", whole=whole, tiled=tiled)
        rows, cols = np.nonzero(np.any(tiled != whole, axis=-1))
        pytest.fail(f"tiled render differs at {len(rows)} pixels, e.g. row {rows[0]} col {cols[0]}")


def test_tiles_cover_the_image_once(monkeypatch):
    monkeypatch.setattr(glmod, "TILE", 40)
    frame = glmod.GLRenderer.shared().prepare(small_scene(), 100, 90)
    cover = np.zeros((90, 100), int)
    for x0, y0, w, h in frame.tiles:
        assert 0 < w <= 40 and 0 < h <= 40
        cover[y0 : y0 + h, x0 : x0 + w] += 1
    assert (cover == 1).all() and len(frame.tiles) == 9


@pytest.mark.slow
def test_8k_render(gl):
    """7680x4320 works (several tiles of TILE=4096, the last ones partial). The scene is
    mirror-symmetric in x, and the tile boundaries are not, so a misplaced tile would show;
    an 8x8 box filter of it matches a 960x540 render. One ray per pixel: a rotated grid of AA
    samples is not mirror-symmetric, nor are tetrahedral normals' four taps."""
    scene = sr.Scene(
        sr.sphere(1.0).material(color="#cc8040"),
        camera=sr.Camera(position=(0, 0, 4), target=(0, 0, 0), fov=45),
        lights=[sr.PointLight(position=(0, 4, 4))],
        shading=sr.Shading(shadows=False, ao=False, aa=1, tetra_normals=False),
    )
    t0 = time.perf_counter()
    img = scene.render(7680, 4320)
    seconds = time.perf_counter() - t0
    assert img.shape == (4320, 7680, 3) and img.dtype == np.uint8
    # exact on llvmpipe; on a GPU fused multiply-adds can round x and -x differently (the exact
    # check failed on an NVIDIA H200): allow a little, far less than a misplaced tile gives.
    # This tolerance itself has not been run on a GPU yet.
    mirror = np.abs(img.astype(np.int16) - img[:, ::-1]).max(axis=2)
    print(f"mirror asymmetry: max {mirror.max()}, {(mirror > 0).mean():.2e} of pixels")
    assert mirror.max() <= 2 and (mirror > 0).mean() < 1e-3, "the left and right halves differ"
    small = scene.render(960, 540)
    box = img.reshape(540, 8, 960, 8, 3).mean(axis=(1, 3)).round().astype(np.uint8)
    if psnr(box, small) < 35.0:
        save_failure("8k_downsampled", box=box, small=small)
        pytest.fail(f"8K downsampled vs 960x540: PSNR {psnr(box, small):.1f} dB")
    print(f"8K render: {seconds:.2f} s on {gl.info['renderer']}")


# ---- program cache ------------------------------------------------------------------------------


def test_rerendering_does_not_recompile(gl):
    s = small_scene()
    gl.render(s, 16, 10)
    count, programs = gl.compile_count, len(gl.programs)
    first = gl.render(s, 16, 10)
    assert gl.compile_count == count and len(gl.programs) == programs
    # a rebuilt, equal tree hits the same program (the key is the source hash)
    assert np.array_equal(small_scene().render(16, 10), first)
    assert gl.compile_count == count


def test_uniform_changes_do_not_recompile(gl):
    """Lights, camera, shading knobs, toggles, fog, views and Params are uniforms: changing
    them never recompiles."""
    radius = sr.Param("radius", 0.8, 0.2, 1.5)
    s = sr.Scene(sr.sphere(radius) | sr.plane(y=-1), lights=[sr.PointLight()])
    images = [gl.render(s, 24, 16)]
    count = gl.compile_count
    for path, value in [
        ("lights[0].position", "-3,4,1"),
        ("lights[0].color", "1,0.5,0.2"),
        ("camera.fov", "30"),
        ("camera.position", "1,2,4"),
        ("shading.shadow_k", "2"),
        ("shading.hard_shadows", "true"),
        ("shading.cone_ao", "false"),   # ao_strength is the chapter's AO's knob
        ("shading.ao_strength", "1"),
        ("shading.srgb", "false"),   # gamma is the chapter's pow, used when sRGB is off
        ("shading.gamma", "1.5"),
        ("fog.density", "0.2"),
        ("fog.color", "1,0,0"),
        ("shading.max_steps", "40"),
        ("ambient", "0.3"),
        ("params.radius", "1.2"),
    ]:
        s.set(path, value)
        images.append(gl.render(s, 24, 16))
    for view in sr.VIEWS[1:]:  # VIEWS[0] is beauty, drawn above
        images.append(gl.render(s, 24, 16, view=view))
    s.lights.append(sr.DirectionalLight())  # a second light: still the same program
    s.validate()
    images.append(gl.render(s, 24, 16))
    assert gl.compile_count == count
    for i in range(1, len(images)):
        assert not np.array_equal(images[i], images[i - 1]), f"change {i} did nothing"


def test_a_new_tree_compiles_once(gl):
    s = sr.Scene(sr.torus(0.91, 0.27).twist(0.123))
    count = gl.compile_count
    gl.render(s, 8, 8)
    assert gl.compile_count == count + 1
    gl.render(s, 8, 8)
    gl.render(s, 8, 8, view="normals")
    assert gl.compile_count == count + 1
    gl.render(s, 8, 8, mode="fragment")  # the other path is its own program
    assert gl.compile_count == count + 2


# ---- views and sizes ----------------------------------------------------------------------------


def test_every_view_renders_something_different(gl):
    s = default_scene()
    images = {view: gl.render(s, 64, 36, view=view) for view in sr.VIEWS}
    for view, img in images.items():
        assert img.shape == (36, 64, 3) and img.std() > 1.0, f"{view} is flat"
    views = list(images)
    for i, a in enumerate(views):
        for b in views[i + 1 :]:
            assert not np.array_equal(images[a], images[b]), f"{a} == {b}"


def test_unknown_view_and_bad_sizes(gl):
    s = small_scene()
    with pytest.raises(sr.SceneError, match="view: unknown view 'xray'"):
        s.render(8, 8, view="xray")
    for w, h in ((0, 8), (8, -1), (16385, 8), (8.0, 8), (True, 8)):
        with pytest.raises(sr.SceneError, match="must be a whole number from 1 to 16384"):
            s.render(w, h)


@pytest.mark.parametrize(("w", "h"), [(1, 1), (1, 9), (9, 1), (13, 7)])
def test_tiny_and_odd_sizes(gl, w, h):
    s = small_scene()
    a = gl.render(s, w, h, mode="compute")
    b = gl.render(s, w, h, mode="fragment")
    assert a.shape == (h, w, 3)
    assert_same_picture(a, b, f"tiny_{w}x{h}", min_psnr=0.0)


def test_render_returns_rows_top_first(gl):
    """Row 0 is the top: a camera looking at a floor sees sky in the top rows."""
    s = sr.Scene(
        sr.plane(y=0).material(color=(0, 0, 0)),
        lights=[],
        ambient=0.0,
        camera=sr.Camera(position=(0, 1, 0), target=(0, 1, -5)),
        background=(1, 1, 1),
        fog=sr.Fog(density=0.0),
    )
    for mode in ("compute", "fragment"):
        img = gl.render(s, 16, 16, mode=mode)
        assert (img[:4] == 255).all() and (img[-4:] == 0).all()


def test_save_writes_a_png(tmp_path, gl):
    from sdfray.render.image import read_png

    s = small_scene()
    s.save(tmp_path / "x.png", 40, 24)
    assert np.array_equal(read_png(tmp_path / "x.png"), s.render(40, 24))
    png = s._repr_png_()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")


def test_specialized_program_bakes_settings_and_gives_the_same_picture(gl):
    scene = default_scene()
    scene.shading.ao_strength = 2.875   # a value no other test bakes: this program is new
    live = scene.render(160, 90)
    before = gl.compile_count
    baked = scene.render(160, 90, specialize=True)
    assert gl.compile_count == before + 1          # a program of its own
    assert psnr(live, baked) >= 50, "baking constants must not change the picture"
    scene.shading.ao_strength = 2.625              # a baked value changed: a new program
    scene.render(160, 90, specialize=True)
    assert gl.compile_count == before + 2
    scene.render(160, 90)                          # the live program just takes the uniform
    assert gl.compile_count == before + 2


def test_bake_constants_turns_scalar_uniforms_into_consts():
    from sdfray import codegen

    src = "uniform float u_a;\nuniform int u_n;\nuniform vec3 u_v;\nuniform float u_keep;\n"
    out = codegen.bake_constants(src, {"u_a": 0.5, "u_n": 64, "u_v": 1.0})
    assert out == ("const float u_a = 0.5;\nconst int u_n = 64;\nuniform vec3 u_v;\n"
                   "uniform float u_keep;\n")


@pytest.mark.parametrize("backend", ["gl", "numpy"])
def test_progress_reports_each_tile_up_to_one(gl, monkeypatch, backend):
    from sdfray import library as reference
    from sdfray.render import render_scene

    monkeypatch.setattr(glmod, "TILE", 32)
    monkeypatch.setattr(reference, "TILE_RAYS", 64 * 8)
    seen = []
    scene = sr.Scene(sr.sphere(1.0), shading=sr.Shading(shadows=False, ao=False))
    render_scene(scene, 64, 40, backend=backend, progress=seen.append)
    assert len(seen) > 1 and seen == sorted(seen) and seen[-1] == 1.0
