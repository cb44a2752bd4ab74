"""The viewer in real Chromium (Debian's /usr/bin/chromium, WebGL2 through SwiftShader), driven
by Playwright: the canvas matches the headless render of the same scene and values, each kind of
control changes the picture where it should, Save feeds `sdfray render --params`, live reload and
its error overlay, the exported HTML from file://, the Shadertoy export, and the panel's looks."""

from __future__ import annotations

import base64
import json
import os
import re
import time
from pathlib import Path

import numpy as np
import pytest
from _browser import ViewerPage
from _util import FAILURES, Pinhole, assert_picture, psnr
from scipy import ndimage

from sdfray import codegen, viewfile
from sdfray.cli import main
from sdfray.loader import load_scene
from sdfray.render.image import read_png
from sdfray.scene.color import parse_color
from sdfray.viewer.server import Viewer, start_in_thread

pytestmark = pytest.mark.gl  # the pictures are compared with headless GL renders

W, H = 320, 180
MIN_PSNR = 40.0
SCREENSHOTS = FAILURES / "screenshots"  # kept out of git with tests/_failures/

SCENE = """\
import sdfray as sr
from helpers import BALL

radius = sr.Param("radius", 0.8, 0.3, 1.2)
ball = sr.sphere(radius).translate(y=1.0).material(color=BALL, shininess=64, specular=0.6)
block = sr.box((1.0, 1.0, 1.0)).translate(x=-2.0, y=0.5, z=-1.0).material(
    color="#2a9d8f", shininess=16, specular=0.3)
floor = sr.plane(y=0).material(color="#b8b4ac", shininess=8, specular=0.05)
scene = sr.Scene(
    ball | block | floor,
    camera=sr.Camera(position=(0.0, 3.0, 7.0), target=(0.0, 0.6, 0.0), fov=45),
    lights=[sr.PointLight(position=(0.5, 6.0, 2.0), intensity=1.0, shadow_k=10)],
    fog=sr.Fog(density=0.04, color=(0.7, 0.78, 0.86)),
)
"""
HELPERS = 'BALL = "#d9772b"\n'
BALL_MATERIAL = 1  # compile order: the default, the ball, the block, the floor


# ---- fixtures --------------------------------------------------------------------------------


def write_scene(folder: Path) -> Path:
    (folder / "helpers.py").write_text(HELPERS)
    scene = folder / "balls.py"
    scene.write_text(SCENE)
    return scene


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory):
    return write_scene(tmp_path_factory.mktemp("viewer"))


@pytest.fixture(scope="module")
def server(scene_file):
    running = start_in_thread(Viewer(str(scene_file)))
    yield running
    running.stop()


class Page(ViewerPage):
    """The viewer page, with its controls worked as a person does."""

    def row(self, path):
        """The control for a path; its panel section is opened (a click) if it is closed."""
        row = self.page.locator(f'[data-path="{path}"]')
        if not row.is_visible():
            section = row.evaluate("e => e.closest('details').dataset.section")
            self.page.locator(f"details[data-section={section}] > summary").click()
        return row

    def slide(self, path, value, axis=None):
        """Move a slider as a person does (input events), then wait for the page's frame."""
        sel = "input[type=range]" + (f'[data-axis="{axis}"]' if axis else "")
        frames = self.js("window.sdfray.frames")
        self.row(path).locator(sel).fill(str(value))
        self.wait("n => window.sdfray.frames > n", frames)

    def type_number(self, path, value):
        frames = self.js("window.sdfray.frames")
        box = self.row(path).locator("input.num")
        box.fill(str(value))
        box.press("Enter")
        self.wait("n => window.sdfray.frames > n", frames)

def new_context(browser, **kw):
    return browser.new_context(
        viewport=kw.pop("viewport", {"width": 1100, "height": 720}), device_scale_factor=1, **kw
    )


@pytest.fixture(scope="module")
def shared_page(browser, server):
    p = Page(new_context(browser), server.url + f"#size={W}x{H}")
    yield p
    p.close()


@pytest.fixture
def page(shared_page):
    shared_page.js("window.sdfray.reset()")
    shared_page.errors.clear()
    yield shared_page
    assert shared_page.errors == [], shared_page.errors


def headless(scene_file, values=None, view="beauty", camera=None) -> np.ndarray:
    scene = load_scene(str(scene_file))
    if camera is not None or values:
        viewfile.apply_view_document(scene, viewfile.view_document(values or {}, camera, view))
    return scene.render(W, H, view=view)


PSNRS: dict[str, float] = {}


@pytest.fixture(scope="module", autouse=True)
def psnr_report():
    """Write the PSNRs measured in this module next to the screenshots (not a check)."""
    yield
    if PSNRS:
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        lines = [f"{k}: {v:.2f} dB" for k, v in PSNRS.items()]
        (SCREENSHOTS / f"psnr-{os.environ.get('PYTEST_XDIST_WORKER', 'main')}.txt").write_text(
            "\n".join(lines) + "\n"
        )


def assert_matches(name, browser_img, reference, min_psnr=MIN_PSNR):
    PSNRS[name] = psnr(browser_img, reference)
    assert_picture(name, browser_img, reference, min_psnr)


# ---- the picture -----------------------------------------------------------------------------


def test_webgl2_context_no_console_errors_and_headless_match(page, scene_file):
    assert page.js("window.sdfray.webgl2") is True
    assert page.js("document.getElementById('canvas').getContext('webgl2') !== null")
    img = page.capture()
    assert img.shape == (H, W, 3)
    assert_matches("beauty", img, headless(scene_file))
    # the frame time of each scale drawn, the picture's size last
    time = r"\d+(\.\d)? m?s"
    assert re.fullmatch(
        rf"((1/16|⅛|¼|½): {time} · )*1: {time} · 320×180", page.page.inner_text("#fps")
    )


@pytest.mark.parametrize(
    "key, view", [("2", "normals"), ("5", "shadow"), ("6", "ao"), ("8", "depth"), ("0", "material"),
                  ("e", "slice")]
)
def test_number_keys_pick_view_modes(page, scene_file, key, view):
    page.page.locator("#canvas").focus()
    frames = page.js("window.sdfray.frames")
    page.page.keyboard.press(key)
    page.wait("n => window.sdfray.frames > n", frames)
    assert page.js("window.sdfray.state().view") == view
    assert page.page.locator('[data-path="view"] select').input_value() == view
    assert_matches(view, page.capture(), headless(scene_file, view=view))
    assert page.page.inner_text("#hint-views") == "1–0 q w e view modes"  # every key, readably


def test_default_scene_matches_headless(browser):
    """`sdfray view` with no SCENE: the built-in still life, every view a person picks first."""
    from sdfray.default_scene import default_scene

    running = start_in_thread(Viewer(None))
    p = Page(new_context(browser), running.url + f"#size={W}x{H}")
    try:
        scene = default_scene()
        for view in ("beauty", "normals", "shadow"):
            p.js(f"window.sdfray.setValue('view', '{view}')")
            assert_matches(f"default_{view}", p.capture(), scene.render(W, H, view=view))
        assert p.errors == []
    finally:
        p.close()
        running.stop()


def test_the_outlier_pass_runs_in_the_browser(browser):
    """The default scene's outlier pass (float targets, two rounds): where it changes the
    headless picture, the browser's is the headless picture with the pass, not the one
    without."""
    from sdfray.default_scene import default_scene

    running = start_in_thread(Viewer(None))
    p = Page(new_context(browser), running.url + f"#size={W}x{H}")
    try:
        assert p.js("window.sdfray.outlierPass") is True
        with_pass = p.capture().astype(int)
        p.js("window.sdfray.setValue('shading.aa_outliers', false)")
        without = p.capture().astype(int)
        scene = default_scene()
        on = scene.render(W, H).astype(int)
        scene.shading.aa_outliers = False
        off = scene.render(W, H).astype(int)
        changed = np.abs(on - off).max(axis=-1) > 8
        assert changed.sum() > 20
        assert_matches("outliers_on", with_pass.astype(np.uint8), on.astype(np.uint8))
        assert_matches("outliers_off", without.astype(np.uint8), off.astype(np.uint8))
        assert np.abs(with_pass - on)[changed].mean() < 0.25 * np.abs(without - on)[changed].mean()
        assert p.errors == []
    finally:
        p.close()
        running.stop()


def test_browser_uniforms_equal_the_scenes(page, scene_file):
    """Every uniform the page sets equals what scene_uniforms gives for the Scene with the
    page's saved values applied (float32-exact): the browser state maps back exactly."""
    page.slide("lights[0].position", 2.5, "x")
    page.slide("lights[0].intensity", 1.7)
    page.row("lights[0].color").locator("input[type=color]").fill("#ffcc88")
    page.row("lights[0].shadow_k").locator("button.auto").click()  # follow shading.shadow_k
    page.slide("shading.shadow_k", 20)
    page.type_number(f"materials[{BALL_MATERIAL}].shininess", 12)
    page.slide(f"materials[{BALL_MATERIAL}].specular", 1.2)
    page.slide("params.radius", 1.05)
    page.slide("fog.density", 0.09)
    page.slide("shading.ao_strength", 5)
    page.slide("shading.max_steps", 180)
    page.row("shading.ao").click()
    page.page.select_option('[data-path="view"] select', "specular")
    msg = page.js("window.sdfray.saveMessage()")
    assert msg["values"]["lights[0].shadow_k"] is None
    assert msg["values"]["params.radius"] == 1.05 and msg["view"] == "specular"
    js = page.js("window.sdfray.uniforms()")
    scene = load_scene(str(scene_file))
    doc = viewfile.view_document(msg["values"], msg["camera"], msg["view"])
    viewfile.apply_view_document(scene, doc)
    py = codegen.scene_uniforms(scene, codegen.compile_sdf(scene.sdf), W, H, msg["view"])
    assert py["u_lightK"][0] == 20.0 and py["u_features"] & 16 == 0
    for name, value in py.items():
        a, b = np.asarray(js[name]), np.asarray(value)
        dtype = np.int32 if b.dtype.kind in "iub" else np.float32
        assert np.array_equal(a.astype(dtype), b.astype(dtype)), (name, js[name], value)
    assert_matches("many_controls", page.capture(), codegen_render(scene, msg["view"]))


def codegen_render(scene, view):
    return scene.render(W, H, view=view)


# ---- each kind of control changes the picture where it should --------------------------------


def test_light_slider_moves_the_shadow(page, scene_file):
    page.page.select_option('[data-path="view"] select', "shadow")
    before = page.capture()
    page.slide("lights[0].position", 5, "x")
    after = page.capture()
    values = {"lights[0].position": [5.0, 6.0, 2.0]}
    assert_matches("light_moved_shadow", after, headless(scene_file, values, "shadow"))

    def shadow_centroid(img):
        rows, cols = np.nonzero(img[H // 2 :, :, 0] < 100)  # the floor half: shadowed pixels
        return cols.mean()

    # the light went to +x: the shadow goes to -x (left in the picture), by many pixels
    shift = shadow_centroid(after) - shadow_centroid(before)
    assert shift < -10, shift
    page.page.select_option('[data-path="view"] select', "beauty")
    assert_matches("light_moved", page.capture(), headless(scene_file, values))


def test_fog_slider_changes_far_pixels_more_than_near_ones(page, scene_file):
    before = page.capture().astype(float)
    page.slide("fog.density", 0.1)
    after = page.capture()
    assert_matches("fog", after, headless(scene_file, {"fog.density": 0.1}))
    depth = headless(scene_file, view="depth")[:, :, 0].astype(float) / 255 * 20  # t, 0..20
    change = np.abs(after.astype(float) - before).mean(axis=2)
    near, far = change[depth < 6.5], change[(depth > 12) & (depth < 19)]
    assert near.size > 500 and far.size > 500
    assert far.mean() > 2.0 * near.mean() and far.mean() > 10, (far.mean(), near.mean())
    # the slider keeps the focus; a number key still picks a view (7: the fog amount)
    assert page.js("document.activeElement.type") == "range"
    frames = page.js("window.sdfray.frames")
    page.page.keyboard.press("7")
    page.wait("n => window.sdfray.frames > n", frames)
    assert page.js("document.activeElement.type") == "range"
    assert_matches("fog_view", page.capture(), headless(scene_file, {"fog.density": 0.1}, "fog"))


def test_material_slider_changes_only_that_material(page, scene_file):
    before = page.capture().astype(int)
    page.type_number(f"materials[{BALL_MATERIAL}].shininess", 4)
    after = page.capture()
    path = f"materials[{BALL_MATERIAL}].shininess"
    assert_matches("shininess", after, headless(scene_file, {path: 4.0}))
    ids = headless(scene_file, view="material")
    scene = load_scene(str(scene_file))
    col, row = Pinhole(scene.camera, W, H).pixel((0.0, 1.0, 0.0))
    ball = (ids == ids[row, col]).all(axis=2)
    changed = np.abs(after.astype(int) - before).max(axis=2) > 6
    assert changed.sum() > 100
    # the outlier pass may shade again what lies within its reach of a changed pixel: 2
    # pixels a round (an outlier's neighbours, and the neighbours an outlier is judged by)
    reach = 2 * scene.shading.outlier_rounds
    near_ball = ndimage.binary_dilation(ball, iterations=reach)
    assert changed[~near_ball].sum() == 0, "pixels off the ball changed"


def test_param_slider_grows_the_shape(page, scene_file):
    page.page.select_option('[data-path="view"] select', "material")
    small = page.capture()
    page.slide("params.radius", 1.1)
    big = page.capture()
    assert_matches("param_material", big, headless(scene_file, {"params.radius": 1.1}, "material"))
    scene = load_scene(str(scene_file))
    col, row = Pinhole(scene.camera, W, H).pixel((0.0, 1.0, 0.0))
    colour = small[row, col]
    grown = (big == colour).all(axis=2).sum() / (small == colour).all(axis=2).sum()
    assert 1.5 < grown < 2.3, grown  # area ~ (1.1 / 0.8)^2 = 1.89
    page.page.select_option('[data-path="view"] select', "beauty")
    assert_matches("param", page.capture(), headless(scene_file, {"params.radius": 1.1}))


def test_colour_picker_sets_linear_colour(page, scene_file):
    page.row("lights[0].color").locator("input[type=color]").fill("#ff8040")
    page.wait("() => window.sdfray.state().values['lights[0].color'][0] === 1")
    colour = page.js("window.sdfray.state().values['lights[0].color']")
    assert np.allclose(colour, parse_color("#ff8040", "c"), atol=1e-12)
    assert_matches(
        "light_colour", page.capture(), headless(scene_file, {"lights[0].color": colour})
    )


@pytest.mark.parametrize("name", ["diffuse", "specular", "shadows", "hard_shadows", "ao", "fog"])
def test_each_toggle_matches_headless(page, scene_file, name):
    base = page.capture()
    on = page.js(f"window.sdfray.state().values['shading.{name}']")
    frames = page.js("window.sdfray.frames")
    page.row(f"shading.{name}").click()
    page.wait("n => window.sdfray.frames > n", frames)
    assert page.js(f"window.sdfray.state().values['shading.{name}']") is (not on)
    img = page.capture()
    assert not np.array_equal(img, base), f"toggling {name} changed nothing"
    assert_matches(f"toggle_{name}", img, headless(scene_file, {f"shading.{name}": not on}))


def test_toggles_that_change_nothing_are_dimmed(page):
    """The AA toggles need aa > 1, the penumbra the improved soft shadow: the panel dims them
    when those are off, and lights them again when they come back."""
    def moot(name):
        return page.js(f"document.querySelector('[data-path=\"shading.{name}\"]')"
                       ".classList.contains('moot')")

    assert not moot("aa_edges") and not moot("two_sided_shadows")
    page.js("window.sdfray.setValue('shading.aa', 1)")
    page.row("shading.improved_shadows").click()
    assert moot("aa_edges") and moot("aa_outliers") and moot("two_sided_shadows")
    assert not moot("hard_shadows") and not moot("cone_ao")
    assert "no effect unless shading.aa>1" in page.page.get_attribute(
        '[data-path="shading.aa_edges"]', "title")
    page.js("window.sdfray.setValue('shading.aa', 2)")
    page.row("shading.improved_shadows").click()
    assert not moot("aa_edges") and not moot("two_sided_shadows")


# ---- camera, scale, URL hash -----------------------------------------------------------------


def drag(page, dx, dy, shift=False, button="left", release=True):
    box = page.page.locator("#canvas").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    m = page.page.mouse
    if shift:
        page.page.keyboard.down("Shift")
    m.move(x, y)
    m.down(button=button)
    m.move(x + dx, y + dy, steps=4)
    if release:
        m.up(button=button)
    if shift:
        page.page.keyboard.up("Shift")


def test_orbit_pan_zoom_reset_and_scale(page, scene_file):
    initial = page.capture()
    cam0 = page.js("window.sdfray.state().camera")
    dist = lambda c: np.linalg.norm(np.subtract(c["position"], c["target"]))  # noqa: E731
    drag(page, 60, 25)
    cam = page.js("window.sdfray.state().camera")
    assert cam["target"] == cam0["target"] and cam["position"] != cam0["position"]
    assert dist(cam) == pytest.approx(dist(cam0), rel=1e-9)
    assert cam["position"][0] < cam0["position"][0]  # dragged right: camera went left
    orbited = page.capture()
    assert psnr(orbited, initial) < 30
    scene = load_scene(str(scene_file))
    assert_matches("orbit", orbited, headless(scene_file, camera=cam))
    drag(page, 40, 0, shift=True)
    panned = page.js("window.sdfray.state().camera")
    assert panned["target"] != cam["target"]
    drag(page, -30, 0, button="right")
    assert page.js("window.sdfray.state().camera")["target"] != panned["target"]
    page.page.mouse.wheel(0, 300)
    page.wait(
        "d => { const c = window.sdfray.state().camera;"
        " return Math.hypot(...c.position.map((x, i) => x - c.target[i])) > d * 1.2; }",
        dist(cam0),
    )
    page.wait("() => location.hash.includes('cam=')")
    # lower resolution while dragging (no frame fits a zero budget), full resolution after;
    # tests/test_viewer_interaction.py checks the mechanism in detail
    budget = page.js("window.sdfray.frameBudgetMs")
    page.js("window.sdfray.frameBudgetMs = 0")
    drag(page, 10, 0, release=False)
    page.wait("() => window.sdfray.lastFrame.width < 320")
    page.page.mouse.up()
    page.wait("() => window.sdfray.idle && window.sdfray.lastFrame.width === 320")
    page.js(f"window.sdfray.frameBudgetMs = {budget}")
    # double-click: the scene's camera exactly
    page.page.locator("#canvas").dblclick()
    page.wait("c => JSON.stringify(window.sdfray.state().camera) === JSON.stringify(c)", cam0)
    assert np.array_equal(page.capture(), initial)
    page.wait("() => !location.hash.includes('cam=')")
    # render scale buttons
    page.page.locator('#scale button[data-scale="0.25"]').click()
    page.wait("() => document.getElementById('canvas').width === 80")
    assert page.capture().shape == (45, 80, 3)
    page.page.locator('#scale button[data-scale="1"]').click()
    assert page.capture().shape == (H, W, 3)
    assert scene.camera.position == tuple(cam0["position"])


def test_state_in_url_hash_is_shareable(page, browser, server, scene_file):
    page.slide("fog.density", 0.15)
    page.row("shading.shadows").click()
    drag(page, -40, 10)
    page.wait("""() => {
        const h = new URLSearchParams(location.hash.slice(1));
        const c = window.sdfray.state().camera;
        return h.get('fog.density') === '0.15' && h.get('shading.shadows') === '0'
            && h.get('cam') === [...c.position, ...c.target].join(',');
    }""")
    url = page.js("location.href")
    img = page.capture()
    other = Page(new_context(browser), url)
    try:
        assert other.js("window.sdfray.state()") == page.js("window.sdfray.state()")
        assert np.array_equal(other.capture(), img)
        assert other.errors == []
    finally:
        other.close()


# ---- save -> render --params -------------------------------------------------------------------


def test_save_then_render_params_gives_the_same_image(page, scene_file, tmp_path, capsys):
    drag(page, 35, -15)
    page.slide("lights[0].position", -2, "x")
    page.slide("params.radius", 0.6)
    page.type_number(f"materials[{BALL_MATERIAL}].shininess", 20)
    page.row("shading.hard_shadows").click()
    shown = page.capture()
    saved = page.js("window.sdfray.saved")
    page.page.locator("#save").click()
    page.wait("n => window.sdfray.saved > n", saved)
    assert page.page.inner_text("#save-status") == "saved balls.view.json"
    view_file = scene_file.with_name("balls.view.json")
    doc = json.loads(view_file.read_text())
    assert doc["camera"] == page.js("window.sdfray.state().camera")
    out = tmp_path / "same.png"
    assert (
        main(
            [
                "render",
                str(scene_file),
                "--params",
                str(view_file),
                "-o",
                str(out),
                "--size",
                f"{W}x{H}",
            ]
        )
        == 0
    )
    assert_matches("saved_render_params", shown, read_png(out))
    assert scene_file.read_text() == SCENE


# ---- live reload -----------------------------------------------------------------------------


def test_live_reload_and_error_overlay(browser, tmp_path):
    scene_file = write_scene(tmp_path)
    running = start_in_thread(Viewer(str(scene_file)))
    p = Page(new_context(browser), running.url + f"#size={W}x{H}")
    try:
        first = p.capture()
        assert_matches("reload_before", first, headless(scene_file))
        # an edit of the scene file updates the page
        t0 = time.monotonic()
        scene_file.write_text(SCENE.replace('"#b8b4ac"', '"#5070c0"'))
        p.wait("() => window.sdfray.version === 2")
        print(f"saved file -> new shader on the page: {time.monotonic() - t0:.2f} s")
        edited = p.capture()
        assert psnr(edited, first) < 30
        assert_matches("reload_after", edited, headless(scene_file))
        # a broken edit: the overlay names file and line, the last good picture stays
        scene_file.write_text(SCENE.replace("block = sr.box", "block = sr.bx"))
        p.wait("() => window.sdfray.error !== null")
        overlay = p.page.locator("#overlay")
        assert overlay.is_visible()
        text = p.page.inner_text("#overlay-text")
        assert re.search(r"balls\.py:6: AttributeError: .*bx", text), text
        assert np.array_equal(p.capture(), edited)
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        p.page.screenshot(path=str(SCREENSHOTS / "viewer_error_overlay.png"))
        # sliders still work on the last good scene meanwhile
        p.slide("fog.density", 0.1)
        # fixed: the overlay goes, the new scene shows
        scene_file.write_text(SCENE)
        p.wait("() => window.sdfray.version === 3 && window.sdfray.error === null")
        assert not overlay.is_visible()
        assert p.js("window.sdfray.state().values['fog.density']") == 0.1  # user value kept
        assert_matches("reload_fixed", p.capture(), headless(scene_file, {"fog.density": 0.1}))
        assert p.errors == []
    finally:
        p.close()
        running.stop()


# ---- exports ---------------------------------------------------------------------------------


def test_exported_html_renders_from_file_url_identically(
    browser, shared_page, scene_file, tmp_path, capsys
):
    out = tmp_path / "balls.html"
    assert main(["export", str(scene_file), "--html", str(out)]) == 0
    shared_page.js("window.sdfray.reset()")
    served = shared_page.capture()
    p = Page(new_context(browser), out.as_uri() + f"#size={W}x{H}")
    try:
        assert p.js("location.protocol") == "file:"
        assert p.page.inner_text("#status") == "exported · no server"
        exported = p.capture()
        assert np.array_equal(exported, served), "file:// export differs from the served page"
        assert_matches("export_html", exported, headless(scene_file))
        p.slide("params.radius", 1.1)
        assert_matches(
            "export_html_param", p.capture(), headless(scene_file, {"params.radius": 1.1})
        )
        assert p.errors == []
    finally:
        p.close()


SHADERTOY_PAGE = """<!doctype html><canvas id=c width=%d height=%d></canvas><script>
const gl = document.getElementById('c').getContext('webgl2');
const vs = `#version 300 es
void main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
              gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }`;
const fs = `#version 300 es
precision highp float; precision highp int;
uniform vec3 iResolution; uniform float iTime; uniform vec4 iMouse; out vec4 shadertoyOut;
` + %s + `
void main() { mainImage(shadertoyOut, gl_FragCoord.xy); shadertoyOut.a = 1.0; }`;
function sh(t, s) { const x = gl.createShader(t); gl.shaderSource(x, s); gl.compileShader(x);
  if (!gl.getShaderParameter(x, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(x));
  return x; }
const prog = gl.createProgram(); gl.attachShader(prog, sh(gl.VERTEX_SHADER, vs));
gl.attachShader(prog, sh(gl.FRAGMENT_SHADER, fs)); gl.linkProgram(prog); gl.useProgram(prog);
window.draw = (mouse) => {
  gl.uniform3f(gl.getUniformLocation(prog, 'iResolution'), %d, %d, 1);
  gl.uniform1f(gl.getUniformLocation(prog, 'iTime'), 2.5);
  gl.uniform4fv(gl.getUniformLocation(prog, 'iMouse'), mouse);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const px = new Uint8Array(%d * %d * 4);
  gl.readPixels(0, 0, %d, %d, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let s = '';
  for (let i = 0; i < px.length; i += 0x8000) {
    s += String.fromCharCode.apply(null, px.subarray(i, i + 0x8000));
  }
  return btoa(s);
};
</script>"""


def test_shadertoy_export_renders_the_same_picture(browser, scene_file, tmp_path, capsys):
    out = tmp_path / "balls.glsl"
    assert main(["export", str(scene_file), "--shadertoy", str(out)]) == 0
    ctx = new_context(browser)
    try:
        page = ctx.new_page()
        errors = []
        page.on("console", lambda m: m.type == "error" and errors.append(m.text))
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.set_content(SHADERTOY_PAGE % (W, H, json.dumps(out.read_text()), W, H, W, H, W, H))

        def render(mouse):
            rgba = np.frombuffer(
                base64.b64decode(page.evaluate("m => window.draw(m)", mouse)), np.uint8
            )
            return rgba.reshape(H, W, 4)[::-1, :, :3]  # readPixels rows run bottom-up

        still = render([0, 0, 0, 0])
        assert_matches("shadertoy", still, headless(scene_file))
        # the mouse at the centre is the scene's own view; elsewhere it orbits
        assert psnr(render([W / 2, H / 2, 0, 0]), still) > 35
        assert psnr(render([W * 0.8, H / 2, 1, 1]), still) < 25
        assert errors == []
    finally:
        ctx.close()


# ---- looks -----------------------------------------------------------------------------------


def test_panel_is_tidy(browser, server):
    """Full-size page (no fixed canvas): nothing in the panel overflows or is cut off, every
    control has a visible label, and the screenshot is kept to look at."""
    p = Page(
        new_context(browser, viewport={"width": 1280, "height": 800}), server.url + "#scale=0.5"
    )
    try:
        for section in ("materials", "advanced"):
            p.page.locator(f"details[data-section={section}] > summary").click()
        bad = p.js("""() => {
            const out = [];
            const panel = document.getElementById('sections');
            if (panel.scrollWidth > panel.clientWidth) out.push('panel scrolls sideways');
            for (const e of document.querySelectorAll(
                '#panel label, #panel .group-title, #panel .toggle span, #panel button')) {
              if (e.offsetParent === null) continue;
              if (e.scrollWidth > e.clientWidth + 1) out.push('cut off: ' + e.textContent);
            }
            const pr = panel.getBoundingClientRect();
            for (const e of panel.querySelectorAll('input, select, button')) {
              const r = e.getBoundingClientRect();
              if (r.width === 0) continue;
              if (r.left < pr.left - 1 || r.right > pr.right + 1)
                out.push('outside: ' + e.outerHTML.slice(0, 60));
            }
            return out;
        }""")
        assert bad == []
        labels = p.page.locator("#sections .row").count()
        assert labels > 40
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        p.page.screenshot(path=str(SCREENSHOTS / "viewer_panel.png"))
        p.page.locator("#sections").evaluate("e => e.scrollTo(0, e.scrollHeight)")
        p.page.screenshot(path=str(SCREENSHOTS / "viewer_panel_bottom.png"))
        assert p.errors == []
    finally:
        p.close()
