"""Instanced shapes in the browser: the live viewer gets the instance textures as binary
websocket frames after the scene payload and draws the same picture as the headless renderer;
an edit that changes only the arrays replaces the data without recompiling; the HTML export
carries them as base64 and draws from file://; Shadertoy and GLSL exports refuse in one line."""

from __future__ import annotations

import base64
import gzip
import json
import struct

import numpy as np
import pytest
from _browser import READY, ViewerPage
from _util import assert_picture, psnr

from sdfray import codegen
from sdfray.cli import main
from sdfray.loader import load_scene
from sdfray.viewer.payload import (
    FRAME_HEADER,
    FRAME_MAGIC,
    payload_and_frames,
    scene_payload,
)
from sdfray.viewer.server import Viewer, start_in_thread

pytestmark = pytest.mark.gl  # the pictures are compared with headless GL renders

W, H = 192, 108
MIN_PSNR = 40.0  # as the viewer's other browser tests: SwiftShader against the headless GL

SCENE = """\
import numpy as np
import sdfray as sr

SHIFT = 0.0
rng = np.random.default_rng(7)
n = 40
centers = np.stack([rng.uniform(-3, 3, n) + SHIFT, rng.uniform(0.3, 1.6, n),
                    rng.uniform(-2.5, 1.5, n)], axis=1)
radii = rng.uniform(0.15, 0.4, n)
colors = rng.uniform(0.1, 0.9, (n, 3))
balls = sr.spheres(centers, radii, colors=colors, inline=False)
floor = sr.plane(y=0).material(color="#b8b4ac", shininess=8, specular=0.05)
scene = sr.Scene(
    {shape},
    camera=sr.Camera(position=(0.0, 3.0, 7.0), target=(0.0, 0.6, 0.0), fov=45),
    lights=[sr.PointLight(position=(0.5, 6.0, 2.0), intensity=1.0, shadow_k=10)],
)
"""
WITH_BALLS = SCENE.format(shape="balls | floor")
NO_BALLS = SCENE.format(shape="floor")


def write(path, text):
    path.write_text(text)
    return path


def headless(scene_file) -> np.ndarray:
    return load_scene(str(scene_file)).render(W, H)


def assert_matches(name, browser_img, reference, min_psnr=MIN_PSNR):
    assert_picture(f"instances_{name}", browser_img, reference, min_psnr)


class Page(ViewerPage):
    """The viewer page in a context of its own."""

    def __init__(self, browser, url, ready=READY):
        super().__init__(browser.new_context(viewport={"width": 900, "height": 600},
                                             device_scale_factor=1), url, ready)

    def binary(self) -> list[bytes]:
        return [f for f in self.frames if isinstance(f, bytes)]


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("instances")
    return write(folder / "balls.py", WITH_BALLS), write(folder / "floor.py", NO_BALLS)


@pytest.fixture(scope="module")
def references(scenes):
    balls, floor = (headless(f) for f in scenes)
    # the spheres are a clear part of the picture, so a page that drew none fails below
    assert psnr(balls, floor) < 25
    return balls, floor


# ---- the payload and its frames (no browser) ----------------------------------------------


def parse_frame(frame: bytes) -> tuple[tuple, bytes]:
    magic, *fields = FRAME_HEADER.unpack_from(frame)
    assert magic == FRAME_MAGIC
    return tuple(fields), frame[FRAME_HEADER.size:]


def test_payload_lists_the_textures_and_frames_and_base64_carry_their_bytes(scenes):
    scene = load_scene(str(scenes[0]))
    compiled = codegen.compile_sdf(scene.sdf)
    (inst,) = compiled.program.instances
    images = inst.grid.textures()
    payload, frames = payload_and_frames(scene, "balls.py", 5, compiled)
    assert [d["format"] for d in payload["instances"]] == ["rgba32f", "rgba32i", "r32i"]
    assert [d["unit"] for d in payload["instances"]] == [
        payload["uniforms"][f"u_inst{inst.index}{n}"] for n in ("Data", "Cells", "List")]
    assert all("base64" not in d for d in payload["instances"])
    assert len(frames) == 3
    for k, (frame, img, desc) in enumerate(zip(frames, images, payload["instances"])):
        (version, j, texture, width, height, code, size), raw = parse_frame(frame)
        assert (version, j, texture, code) == (5, inst.index, k, k)
        assert (width, height) == (img.shape[1], img.shape[0]) == (desc["width"], desc["height"])
        assert size == len(raw) == desc["bytes"] == img.nbytes
        assert np.array_equal(np.frombuffer(raw, img.dtype).reshape(img.shape), img)
    inline = scene_payload(scene, "balls.py", 5, compiled)
    for d, img in zip(inline["instances"], images):
        assert d["encoding"] == "gzip"   # the grid's textures are mostly zeros
        packed = base64.b64decode(d["base64"])
        assert gzip.decompress(packed) == img.tobytes() and len(packed) < img.nbytes
    # the same scene again: the same digests (the page keeps textures it already has)
    assert [d["digest"] for d in inline["instances"]] == [
        d["digest"] for d in payload["instances"]]
    assert struct.calcsize("<4s7I") == FRAME_HEADER.size == 32


# ---- the live viewer ------------------------------------------------------------------------


def test_viewer_draws_the_spheres_from_binary_frames_and_reload_swaps_the_data(
    browser, scenes, references, tmp_path
):
    scene_file = write(tmp_path / "balls.py", WITH_BALLS)
    running = start_in_thread(Viewer(str(scene_file)))
    p = Page(browser, running.url + f"#size={W}x{H}")
    try:
        assert p.js("window.sdfray.webgl2") is True
        first = p.capture()
        assert_matches("viewer", first, references[0])
        assert psnr(first, references[1]) < 25   # not the floor alone
        binary = p.binary()
        assert len(binary) == 3 and p.js("window.sdfray.binaryFrames") == 3
        assert [parse_frame(f)[0][2] for f in binary] == [0, 1, 2]   # data, cells, list
        # the JSON payload lists the textures but carries none of their bytes
        text = [f for f in p.frames if isinstance(f, str) and '"type": "scene"' in f]
        assert len(text) == 1 and '"base64"' not in text[0]
        assert len(text[0]) < sum(len(f) for f in binary)
        compiles = p.js("window.sdfray.compiles")
        # only the arrays change: the same shader (no recompile), new data, the new picture
        write(scene_file, WITH_BALLS.replace("SHIFT = 0.0", "SHIFT = 0.8"))
        p.wait("() => window.sdfray.version === 2 && window.sdfray.instancesPending === 0")
        p.wait("() => window.sdfray.idle")
        assert p.js("window.sdfray.compiles") == compiles
        assert len(p.binary()) == 6
        moved = p.capture()
        assert psnr(moved, first) < 30
        assert_matches("viewer_reloaded", moved, headless(scene_file))
        assert p.errors == []
    finally:
        p.close()
        running.stop()


# ---- the HTML export ----------------------------------------------------------------------


def test_exported_html_draws_the_spheres_from_file_url(browser, scenes, references, tmp_path):
    out = tmp_path / "balls.html"
    assert main(["export", str(scenes[0]), "--html", str(out)]) == 0
    assert "base64" in out.read_text()
    p = Page(browser, out.as_uri() + f"#size={W}x{H}")
    try:
        assert p.js("location.protocol") == "file:"
        assert p.page.inner_text("#status") == "exported · no server"
        exported = p.capture()
        assert_matches("export_html", exported, references[0])
        assert psnr(exported, references[1]) < 25
        assert p.frames == [] and p.js("window.sdfray.instanceUploads") == 3
        assert p.errors == []
    finally:
        p.close()


# ---- the notebook widget's page --------------------------------------------------------------


def test_widget_page_draws_the_spheres_and_a_new_scene_of_moved_spheres_keeps_the_shader(
    browser, scenes, references, tmp_path
):
    """The widget's own page (viewer_page, as widget.js fills it) with the widget's payload, as
    widget.js hands it over: the bytes come inline; moved copies keep the program."""
    from sdfray.notebook.widget import HOST_PLACEHOLDER, Widget, viewer_page

    widget = Widget(load_scene(str(scenes[0])), size=(W, H))
    page = tmp_path / "widget.html"
    page.write_text(viewer_page().replace(HOST_PLACEHOLDER, json.dumps({"renderer": "webgl"})))
    p = Page(browser, page.as_uri() + f"#size={W}x{H}", ready="() => window.sdfray")
    try:
        give = "m => window.sdfray.receive({...m, type: 'scene'})"
        p.js(give, widget._payload)
        p.wait("() => window.sdfray.frames > 0")
        assert_matches("widget", p.capture(), references[0])
        compiles = p.js("window.sdfray.compiles")
        moved = tmp_path / "moved.py"
        write(moved, WITH_BALLS.replace("SHIFT = 0.0", "SHIFT = -0.8"))
        widget.scene = load_scene(str(moved))
        p.js(give, widget._payload)
        p.wait("() => window.sdfray.version === 2")
        assert p.js("window.sdfray.compiles") == compiles
        assert_matches("widget_moved", p.capture(), headless(moved))
        assert p.errors == []
    finally:
        p.close()


# ---- shaders alone cannot carry the data ----------------------------------------------------


@pytest.mark.parametrize("flag, why", [("--shadertoy", "Shadertoy gives a shader no way to "
                                        "upload data textures"),
                                       ("--glsl", "one shader file")])
def test_shader_exports_refuse_in_one_line_saying_why(scenes, tmp_path, capsys, flag, why):
    out = tmp_path / "x.glsl"
    assert main(["export", str(scenes[0]), flag, str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert why in err and "export --html" in err and "\n" not in err, err
    assert not out.exists()
