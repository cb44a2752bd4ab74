"""Output files by extension (8-bit through Pillow; linear float .exr, .npy, .npz with depth and
normals layers), their atomic writes and refusals, and the progress bars (drawn on a terminal
only)."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest
from _util import one_line_error, run_cli
from PIL import Image

import sdfray as sr
from sdfray import progress
from sdfray.default_scene import default_scene
from sdfray.library import quantize
from sdfray.render import render_scene
from sdfray.render.image import read_exr, read_png
from sdfray.render.output import render_layers

W, H = 48, 27
SMALL = ["--size", f"{W}x{H}"]
GAMMA = sr.Shading().gamma   # the chapter's pow(1/gamma), used when sRGB is off


run, one_line = run_cli, one_line_error


def rgb_of(channels: dict) -> np.ndarray:
    return np.stack([channels["R"], channels["G"], channels["B"]], axis=-1)


def centred_sphere() -> sr.Scene:
    """A unit sphere 5 units in front of the camera: the middle ray hits it at t = 4, facing +z."""
    return sr.Scene(sr.sphere(1.0).material(color="#cc8040"),
                    camera=sr.Camera(position=(0, 0, 5), target=(0, 0, 0), fov=40),
                    lights=[sr.PointLight(position=(3, 4, 5))])


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


# ---- 8-bit formats ---------------------------------------------------------------------------


@pytest.mark.parametrize("name, fmt", [("a.png", "PNG"), ("a.jpg", "JPEG"), ("a.JPEG", "JPEG"),
                                       ("a.webp", "WEBP"), ("a.tif", "TIFF"), ("a.tiff", "TIFF"),
                                       ("a.bmp", "BMP")])
def test_each_extension_writes_its_format(folder, capsys, gl, name, fmt):
    code, out, err = run(["render", "-o", name, *SMALL], capsys)
    assert (code, err) == (0, "")
    assert out.startswith(f"wrote {name} ({W}x{H}, ")
    with Image.open(folder / name) as im:
        assert (im.format, im.size, im.mode) == (fmt, (W, H), "RGB")
        pixels = np.asarray(im)
    expected = default_scene().render(W, H, specialize=True)
    error = np.abs(pixels.astype(int) - expected).mean()
    if fmt in ("JPEG", "WEBP"):   # lossy, at quality 95
        assert error < 4, error
    else:
        assert error == 0


def test_scene_save_writes_the_format_of_its_extension(tmp_path, gl):
    scene = centred_sphere()
    scene.save(tmp_path / "s.jpg", W, H)
    scene.save(tmp_path / "s.png", W, H)
    with Image.open(tmp_path / "s.jpg") as im:
        assert (im.format, im.size) == ("JPEG", (W, H))
    assert np.array_equal(read_png(tmp_path / "s.png"), scene.render(W, H))


# ---- float formats ---------------------------------------------------------------------------


def test_exr_holds_linear_rgb(folder, capsys, gl):
    # one ray per pixel: anti-aliasing averages encoded samples (a simplification, documented
    # in docs/architecture.md), so at edges the encoded mean is not the mean's encoding
    assert run(["render", "-o", "a.exr", "--aa", "1", *SMALL], capsys)[0] == 0
    assert run(["render", "-o", "a.png", "--aa", "1", *SMALL], capsys)[0] == 0
    channels = read_exr(folder / "a.exr")
    assert sorted(channels) == ["B", "G", "R"]
    rgb = rgb_of(channels)
    assert rgb.dtype == np.float32 and rgb.shape == (H, W, 3)
    png = read_png(folder / "a.png") / 255.0
    # the PNG is the linear value encoded with the sRGB curve (on by default), then rounded
    assert sr.Shading().srgb
    encoded = np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055)
    assert np.abs(encoded - png).max() <= 1.01 / 255
    # and the linear values are not the PNG's: mid-tones sit well below their encoded value
    assert np.mean(png - rgb) > 0.1


def test_npy_is_float32_rgb_and_npz_holds_named_layers(folder, capsys, gl):
    assert run(["render", "-o", "a.npy", *SMALL], capsys)[0] == 0
    assert run(["render", "-o", "a.npz", "--aovs", "depth,normals", *SMALL], capsys)[0] == 0
    rgb = np.load(folder / "a.npy")
    assert rgb.dtype == np.float32 and rgb.shape == (H, W, 3)
    with np.load(folder / "a.npz") as layers:
        assert sorted(layers) == ["depth", "normals", "rgb"]
        assert layers["depth"].shape == (H, W) and layers["normals"].shape == (H, W, 3)
        assert all(layers[k].dtype == np.float32 for k in layers)
        assert np.array_equal(layers["rgb"], rgb)


def test_exr_depth_and_normals(folder, capsys, gl):
    """Z is the distance along the ray and N the unit normal: the middle ray of an odd-sized
    image hits the sphere head-on at t = 4; rays that miss read max_dist and (0, 0, 0)."""
    scene = centred_sphere()
    (folder / "s.json").write_text(scene.to_json())
    argv = ["render", "s.json", "-o", "s.exr", "--aovs", "depth,normals", "--size", "33x33"]
    assert run(argv, capsys)[0] == 0
    c = read_exr(folder / "s.exr")
    assert sorted(c) == ["B", "G", "N.X", "N.Y", "N.Z", "R", "Z"]
    assert all(v.dtype == np.float32 and v.shape == (33, 33) for v in c.values())
    z, n = c["Z"], np.stack([c["N.X"], c["N.Y"], c["N.Z"]], axis=-1)
    assert z[16, 16] == pytest.approx(4.0, abs=2e-3)
    assert n[16, 16] == pytest.approx([0, 0, 1], abs=1e-3)
    hit = z < scene.shading.max_dist
    assert hit[16, 16] and not hit[0, 0]
    assert np.allclose(np.linalg.norm(n[hit], axis=-1), 1.0, atol=1e-3)
    assert np.all(n[~hit] == 0) and np.all(z[~hit] == scene.shading.max_dist)
    assert np.all((z[hit] > 3.9) & (z[hit] < 5.0))   # the sphere's front half


def test_aovs_match_the_depth_and_normals_views(folder, capsys, gl):
    assert run(["render", "-o", "a.exr", "--aovs", "normals,depth", *SMALL], capsys)[0] == 0
    c = read_exr(folder / "a.exr")
    scene = default_scene()
    n = np.stack([c["N.X"], c["N.Y"], c["N.Z"]], axis=-1)
    hit = np.any(n != 0, axis=-1)
    normals_view = scene.render(W, H, view="normals").astype(int)
    assert np.abs(quantize(n * 0.5 + 0.5)[hit] - normals_view[hit]).max() <= 1
    depth_view = scene.render(W, H, view="depth")[..., 0].astype(int)
    depth = quantize(np.minimum(c["Z"] / scene.shading.depth_max, 1.0))
    assert np.abs(depth.astype(int) - depth_view).max() <= 1


def test_float_render_is_the_stored_picture_unrounded(backend):
    """quantize(float render) is the 8-bit render: exactly on NumPy, to a step on GL (its
    float path is the fragment shader, its 8-bit one the compute shader)."""
    scene = default_scene()
    floats = render_scene(scene, W, H, backend=backend.name, dtype="float32")
    assert floats.dtype == np.float32 and floats.shape == (H, W, 3)
    stored = backend(scene, W, H).astype(int)
    assert np.abs(quantize(floats).astype(int) - stored).max() <= (0 if backend.name ==
                                                                   "numpy" else 1)


def test_linear_layers_agree_across_backends(gl):
    scene = centred_sphere()
    a = render_layers(scene, 24, 24, aovs=("depth", "normals"), backend="gl")
    b = render_layers(scene, 24, 24, aovs=("depth", "normals"), backend="numpy")
    for k in ("rgb", "depth", "normals"):
        assert np.allclose(a[k], b[k], atol=2e-3), k


def test_scene_save_writes_exr_layers_and_keeps_the_scenes_gamma(tmp_path, gl):
    scene = centred_sphere()
    scene.save(tmp_path / "s.exr", W, H, aovs=["depth"])
    assert sorted(read_exr(tmp_path / "s.exr")) == ["B", "G", "R", "Z"]
    assert scene.shading.gamma == GAMMA   # the linear render used a copy


# ---- refusals, checked before rendering; atomic writes ----------------------------------------


@pytest.fixture
def no_render(monkeypatch):
    """Fails the test if anything is rendered."""
    from sdfray.render import output

    def refuse(*_args, **_kwargs):
        raise AssertionError("rendered before the output was checked")

    monkeypatch.setattr(output, "render_layers", refuse)
    monkeypatch.setattr(output, "render_scene", refuse)


@pytest.mark.parametrize("argv, message", [
    (["render", "-o", "x.foo"], "sdfray: x.foo: unknown image format (use .png, .jpg, .jpeg, "
                                ".webp, .tif, .tiff, .bmp, .exr, .npy, .npz)"),
    (["render", "-o", "x"], "sdfray: x: unknown image format (use .png, .jpg, .jpeg, .webp, "
                            ".tif, .tiff, .bmp, .exr, .npy, .npz)"),
    (["render", "-o", "x.png", "--aovs", "depth"],
     "sdfray: x.png: holds one picture; write depth to .exr or .npz"),
    (["render", "-o", "x.npy", "--aovs", "depth,normals"],
     "sdfray: x.npy: holds one picture; write depth and normals to .exr or .npz"),
    (["sheet", "-o", "x.exr"], "sdfray: x.exr: float formats are for renders; this is an 8-bit "
                               "picture (use .png, .jpg, .jpeg, .webp, .tif, .tiff, .bmp)"),
    (["sweep", "--param", "shading.shadow_k=2,8", "-o", "x.txt"],
     "sdfray: x.txt: unknown image format (use .png, .jpg, .jpeg, .webp, .tif, .tiff, .bmp)"),
])
def test_an_unwritable_format_is_one_line_and_exit_2(folder, capsys, no_render, argv, message):
    code, out, err = run(argv, capsys)
    assert (code, out) == (2, "")
    assert one_line(err) == message
    assert os.listdir(folder) == []   # nothing created


def test_an_unknown_extension_keeps_the_old_file(folder, capsys, no_render):
    (folder / "x.foo").write_bytes(b"old")
    assert run(["render", "-o", "x.foo"], capsys)[0] == 2
    assert (folder / "x.foo").read_bytes() == b"old"
    assert os.listdir(folder) == ["x.foo"]


def test_an_unknown_aov_is_a_usage_error(folder, capsys, no_render):
    code, _, err = run(["render", "-o", "x.exr", "--aovs", "depth,albedo"], capsys)
    assert code == 2 and "unknown layer 'albedo' (choose from depth, normals)" in one_line(err)


@pytest.mark.parametrize("name", ["x.exr", "x.npz", "x.jpg"])
def test_an_interrupted_write_keeps_the_old_file(folder, capsys, gl, monkeypatch, name):
    from sdfray.render import image

    (folder / name).write_bytes(b"old")

    def interrupted(src, dst):
        assert os.path.getsize(src) > 100   # the complete new file
        raise KeyboardInterrupt

    monkeypatch.setattr(image.os, "replace", interrupted)
    assert run(["render", "-o", name, *SMALL], capsys)[0] == 130
    assert (folder / name).read_bytes() == b"old"
    assert os.listdir(folder) == [name]   # no temporary file left


def test_sheets_write_8_bit_formats(folder, capsys, gl):
    argv = ["sweep", "--param", "shading.shadow_k=2,8", "--tile", "32x18", "-o", "k.webp"]
    assert run(argv, capsys)[0] == 0
    with Image.open(folder / "k.webp") as im:
        assert im.format == "WEBP"


# ---- progress bars ---------------------------------------------------------------------------


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_draws_nothing_off_a_terminal():
    stream = io.StringIO()   # a pipe or a log file: not a terminal
    with progress.progress_bar("rendering", 10, file=stream) as bar:
        progress.fraction_callback(bar)(0.5)
        bar.update(5)
    assert stream.getvalue() == ""


def test_progress_draws_on_a_terminal_with_an_eta():
    stream = FakeTerminal()
    with progress.progress_bar("rendering 64x36", 100, unit="px", file=stream) as bar:
        step = progress.fraction_callback(bar)
        step(0.25)
        assert bar.n == 25
        step(1.0)
        assert bar.n == 100
    text = stream.getvalue()
    assert "rendering 64x36" in text and "<" in text   # elapsed<remaining


@pytest.mark.parametrize("switch", ["argument", "process"])
def test_progress_can_be_switched_off(monkeypatch, switch):
    stream = FakeTerminal()
    enabled = None
    if switch == "argument":
        enabled = False
    else:
        monkeypatch.setattr(progress, "_enabled", True)
        progress.set_enabled(False)
    with progress.progress_bar("rendering", 10, file=stream, enabled=enabled) as bar:
        bar.update(10)
    assert stream.getvalue() == ""


def test_render_draws_progress_on_a_terminal_only(folder, capsys, monkeypatch):
    argv = ["render", "-o", "a.png", "--backend", "numpy", *SMALL]
    code, _, err = run(argv, capsys)
    assert code == 0 and err == ""   # capsys's stderr is not a terminal
    terminal = FakeTerminal()
    monkeypatch.setattr("sys.stderr", terminal)
    assert run(argv, capsys)[0] == 0
    assert f"rendering {W}x{H}" in terminal.getvalue()


def test_quiet_turns_the_render_progress_off(folder, capsys, monkeypatch):
    terminal = FakeTerminal()
    monkeypatch.setattr("sys.stderr", terminal)
    argv = ["render", "-q", "-o", "a.png", "--backend", "numpy", *SMALL]
    assert run(argv, capsys)[0] == 0
    assert terminal.getvalue() == ""
