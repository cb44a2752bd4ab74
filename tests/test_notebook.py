"""The notebook widget in a real JupyterLab (on loopback, one server for this module) opened in
Debian's chromium through Playwright: the widget's canvas matches the headless render, a slider
moved in the page reaches `w.settings` and the observer in the kernel, `w.set` and `w.scene =`
from the kernel change the canvas (recompiling only for a new shape tree), `w.screenshot()`
returns the browser's frame; the server-rendered mode, chosen by itself in a chromium without
WebGL2, the same way; nbclient runs docs/notebooks/chapter.ipynb; the widget's Python side
without a browser.

The tests talk to the notebook's kernel through a second client (jupyter_client) on the same
kernel: the code they run shares the namespace of the notebook's cells."""

from __future__ import annotations

import time
from pathlib import Path

import nbformat
import numpy as np
import pytest
from _util import assert_picture, psnr

import sdfray as sr
from sdfray.notebook.lab import JupyterLab, evaluate, run_code
from sdfray.scene.animation import tracks
from sdfray.scene.errors import SceneError

# the pictures are compared with headless GL renders; one worker runs the module (make test's
# --dist loadgroup), so one JupyterLab serves it
pytestmark = [pytest.mark.gl, pytest.mark.xdist_group("jupyterlab")]

W, H = 160, 90
FRAME = "iframe.sdfray-widget"   # the widget's view (sdfray/viewer/static/widget.js)
MIN_PSNR = 40.0
ROOT = Path(__file__).resolve().parent.parent
CHAPTER = ROOT / "docs" / "notebooks" / "chapter.ipynb"

# the scene of the widget cells, run in the kernel and here
SCENE = """\
import sdfray as sr
ball = sr.sphere(0.8).translate(y=0.8).material(color="#d9772b", shininess=48, specular=0.6)
block = sr.box(1.0).translate(x=-1.8, y=0.5, z=-0.8).material(color="#2a9d8f")
floor = sr.plane(y=0).material(color="#b8b4ac", specular=0.05)
scene = sr.Scene(
    ball | block | floor,
    camera=sr.Camera(position=(0.0, 2.4, 5.5), target=(-0.3, 0.6, 0.0), fov=45),
    lights=[sr.PointLight(position=(1.5, 5.0, 2.5), shadow_k=12)],
    fog=sr.Fog(density=0.03),
)
"""


def make_scene():
    space = {}
    exec(SCENE, space)
    return space["scene"]


def write_notebook(path: Path, renderer: str) -> None:
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    nb.cells = [
        nbformat.v4.new_code_cell(SCENE),
        nbformat.v4.new_code_cell(
            "changes = []\n"
            f"w = sr.Widget(scene, size=({W}, {H}), renderer={renderer!r})\n"
            "w.on_change(lambda settings: changes.append(settings))\n"
            "w"
        ),
    ]
    nbformat.write(nb, path)


# ---- fixtures: one JupyterLab, one notebook page per renderer ------------------------------


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    root = tmp_path_factory.mktemp("jupyterlab")
    write_notebook(root / "webgl.ipynb", "auto")
    write_notebook(root / "server.ipynb", "auto")
    server = JupyterLab(root)
    yield server
    server.stop()


class Notebook:
    """A notebook open in JupyterLab with its cells run: the widget's iframe and the kernel."""

    def __init__(self, browser, lab: JupyterLab, name: str):
        self.context = browser.new_context(viewport={"width": 1200, "height": 900},
                                           device_scale_factor=1)
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        kernel = lab.open_notebook(self.page, name)
        self.kc = lab.kernel_client(kernel)
        lab.run_all(self.page)
        self.page.wait_for_function(f"() => window.jupyterapp.shell.currentWidget.node"
                                    f".querySelector({FRAME!r})", timeout=120_000)
        handle = self.page.evaluate_handle(f"() => window.jupyterapp.shell.currentWidget.node"
                                           f".querySelector({FRAME!r})")
        self.frame = handle.as_element().content_frame()
        self.wait("() => window.sdfrayWidget && window.sdfrayWidget.frames > 0")
        frame_errors = self.frame.evaluate("() => window.sdfray.error")
        assert frame_errors is None, frame_errors

    def wait(self, predicate, arg=None, timeout=120_000):
        return self.frame.wait_for_function(predicate, arg=arg, timeout=timeout)

    def js(self, expr, arg=None):
        return self.frame.evaluate(expr, arg)

    def py(self, expr):
        return evaluate(self.kc, expr)

    def run(self, code):
        return run_code(self.kc, code)

    def frames(self) -> int:
        return self.js("() => window.sdfrayWidget.frames")

    def until_kernel(self, expr, expected, timeout=30.0):
        """Poll a kernel expression until it equals `expected`; its last value."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.py(expr)
            if value == expected or time.monotonic() > deadline:
                return value
            time.sleep(0.2)

    def close(self):
        self.kc.stop_channels()
        self.context.close()


@pytest.fixture(scope="module")
def webgl(browser, lab):
    nb = Notebook(browser, lab, "webgl.ipynb")
    yield nb
    nb.close()


@pytest.fixture(scope="module")
def no_webgl2_browser(browser):
    """A second chromium with WebGL2 switched off (WebGL 1 stays: the widget needs 2)."""
    from sdfray.viewer import headless

    b = browser.browser_type.launch(executable_path=headless.CHROMIUM,
                                    args=headless.CHROMIUM_ARGS + ["--disable-webgl2"])
    yield b
    b.close()


@pytest.fixture(scope="module")
def server_mode(no_webgl2_browser, lab):
    nb = Notebook(no_webgl2_browser, lab, "server.ipynb")
    yield nb
    nb.close()


def assert_matches(name, img, reference, min_psnr=MIN_PSNR):
    assert_picture(name, img, reference, min_psnr, "notebook")


def canvas(nb: Notebook) -> np.ndarray:
    """The widget's canvas, drawn now at full size and read back (the viewer's capture)."""
    import base64

    c = nb.js("() => window.sdfray.capture()")
    return np.frombuffer(base64.b64decode(c["rgb"]), np.uint8).reshape(c["height"], c["width"], 3)


def slide(nb: Notebook, path: str, value, axis=None):
    """Move a panel slider as a person does (input events)."""
    row = nb.frame.locator(f'[data-path="{path}"]')
    if not row.is_visible():
        section = row.evaluate("e => e.closest('details').dataset.section")
        nb.frame.locator(f"details[data-section={section}] > summary").click()
    sel = "input[type=range]" + (f'[data-axis="{axis}"]' if axis else "")
    row.locator(sel).fill(str(value))


def reference(values=None, camera=None, view="beauty"):
    scene = make_scene()
    for path, v in (values or {}).items():
        scene.set(path, v)
    for key, v in (camera or {}).items():
        scene.set(f"camera.{key}", v)
    return scene.render(W, H, view=view)


# ---- WebGL2 in the page ----------------------------------------------------------------------


def test_widget_canvas_matches_headless(webgl):
    assert webgl.py("w.active_renderer") == "webgl"
    assert webgl.js("() => window.sdfrayWidget.renderer") == "webgl"
    img = canvas(webgl)
    assert img.shape == (H, W, 3)
    assert_matches("beauty", img, reference())
    # the viewer's own panel: every section, a control for each chapter knob
    for path in ("view", "shading.shadows", "shading.ao", "shading.fog", "lights[0].position",
                 "shading.shadow_k", "shading.ao_strength", "fog.density",
                 "materials[1].shininess"):
        assert webgl.frame.locator(f'[data-path="{path}"]').count() == 1, path
    assert webgl.errors == []


def test_slider_in_the_page_reaches_the_kernel(webgl):
    slide(webgl, "fog.density", 0.12)
    assert webgl.until_kernel("w.settings['fog.density']", 0.12) == 0.12
    assert webgl.py("changes[-1]['fog.density']") == 0.12   # the observer saw it
    assert webgl.py("w.scene.fog.density") == 0.12           # and the widget's scene follows
    slide(webgl, "lights[0].position", 3, "x")
    assert webgl.until_kernel("w.settings['lights[0].position'][0]", 3) == 3
    assert_matches("slid", canvas(webgl),
                   reference({"fog.density": 0.12, "lights[0].position": (3, 5, 2.5)}))
    webgl.run("w.set('fog.density', 0.03); w.set('lights[0].position', (1.5, 5.0, 2.5))")


def test_set_from_the_kernel_changes_the_canvas_without_recompiling(webgl):
    compiles = webgl.js("() => window.sdfray.compiles")
    frames = webgl.frames()
    webgl.run("w.set('lights[0].position', (3, 5, 2))")
    webgl.wait("n => window.sdfrayWidget.frames > n", frames)
    assert webgl.js("() => window.sdfray.state().values['lights[0].position']") == [3, 5, 2]
    after = canvas(webgl)
    # the light moved: the picture is not the unmoved one (the headless pair is 30 dB apart;
    # the canvas before the call can still hold the last test's refinement, so not that)
    assert psnr(after, reference()) < 35, "the light moved: the picture must change"
    assert_matches("set_light", after, reference({"lights[0].position": (3, 5, 2)}))
    webgl.run("w.set('view', 'normals')")
    webgl.wait("() => window.sdfray.state().view === 'normals'")
    assert_matches("set_view", canvas(webgl),
                   reference({"lights[0].position": (3, 5, 2)}, view="normals"))
    webgl.run("w.set('view', 'beauty'); w.set('camera.fov', 30)")
    webgl.wait("() => window.sdfray.state().camera.fov === 30")
    assert_matches("set_fov", canvas(webgl),
                   reference({"lights[0].position": (3, 5, 2)}, {"fov": 30}))
    assert webgl.js("() => window.sdfray.compiles") == compiles   # uniforms only
    with pytest.raises(RuntimeError, match="lights\\[0\\].position: expected 3 numbers"):
        webgl.run("w.set('lights[0].position', (1, 2))")
    webgl.run("w.set('camera.fov', 45); w.set('lights[0].position', (1.5, 5.0, 2.5))")


def test_new_scene_recompiles_only_for_a_new_shape(webgl):
    compiles = webgl.js("() => window.sdfray.compiles")
    # the same shapes with another light: the page keeps its shader
    webgl.run("import copy\ns2 = copy.deepcopy(scene)\ns2.lights[0].intensity = 0.5\nw.scene = s2")
    webgl.wait("() => window.sdfray.state().values['lights[0].intensity'] === 0.5")
    assert webgl.js("() => window.sdfray.compiles") == compiles
    assert_matches("new_values", canvas(webgl), reference({"lights[0].intensity": 0.5}))
    # another shape tree: a new shader
    webgl.run("w.scene = sr.Scene(sr.torus(0.8, 0.3).translate(y=0.8) | sr.plane(y=0),"
              " camera=scene.camera, lights=scene.lights)")
    webgl.wait("n => window.sdfray.compiles > n", compiles)
    ring = sr.Scene(sr.torus(0.8, 0.3).translate(y=0.8) | sr.plane(y=0),
                    camera=make_scene().camera, lights=make_scene().lights)
    assert_matches("new_shape", canvas(webgl), ring.render(W, H))
    webgl.run("w.scene = scene")
    webgl.wait("n => window.sdfray.compiles > n", compiles + 1)
    assert_matches("back", canvas(webgl), reference())


def test_screenshot_returns_the_browsers_frame(webgl):
    webgl.run("w.set('shading.shadow_k', 30)")
    webgl.run("shot = w.screenshot()\n"
              f"ref = w.scene.render({W}, {H})\n"
              "import numpy as np\n"
              "mse = np.mean((shot.astype(float) - ref.astype(float)) ** 2)\n"
              "shot_psnr = float('inf') if mse == 0 else 10 * np.log10(255 ** 2 / mse)")
    assert webgl.py("list(shot.shape)") == [H, W, 3]
    assert webgl.py("shot.dtype.name") == "uint8"
    assert webgl.py("shot_psnr") >= MIN_PSNR
    webgl.run("w.set('shading.shadow_k', 8.0)")


def test_orbit_drag_reaches_the_kernel(webgl):
    cam0 = webgl.py("w.settings['camera']")
    box = webgl.frame.locator("#canvas").bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    m = webgl.page.mouse
    m.move(x, y)
    m.down()
    for i in range(1, 6):
        m.move(x + 12 * i, y + 4 * i)
    m.up()
    page_cam = webgl.js("() => window.sdfray.state().camera")
    assert page_cam["position"] != cam0["position"]
    cam = webgl.until_kernel("w.settings['camera']", page_cam)   # (it may pass through others)
    assert cam == page_cam, "the drag never reached the kernel"
    assert cam["position"][0] < cam0["position"][0]   # dragged right: the camera went left
    assert cam["target"] == cam0["target"]
    assert_matches("orbited", canvas(webgl), reference(camera={"position": cam["position"]}))
    webgl.run(f"w.set('camera.position', {tuple(cam0['position'])})")


# ---- server-rendered: a chromium without WebGL2 --------------------------------------------


def test_server_mode_is_chosen_without_webgl2_and_matches(server_mode):
    nb = server_mode
    assert nb.js("() => !!document.createElement('canvas').getContext('webgl2')") is False
    assert nb.js("() => window.sdfrayWidget.renderer") == "server"
    assert nb.py("w.active_renderer") == "server"
    assert nb.frame.locator("#server-frame").count() == 1
    assert nb.js("() => window.sdfray.error") is None   # no "No WebGL2" overlay
    nb.run("shot = w.screenshot()")
    assert nb.py("list(shot.shape)") == [H, W, 3]
    img = np.asarray(nb.py("shot.tolist()"), np.uint8)
    assert_matches("server_beauty", img, reference())
    assert nb.errors == []


def test_server_mode_slider_and_set(server_mode):
    nb = server_mode
    frames = nb.js("() => window.sdfrayWidget.serverFrames")
    slide(nb, "fog.density", 0.12)
    assert nb.until_kernel("w.settings['fog.density']", 0.12) == 0.12
    nb.wait("n => window.sdfrayWidget.serverFrames > n", frames)
    nb.run("w.set('lights[0].position', (3, 5, 2))")
    nb.run("shot = w.screenshot()")
    img = np.asarray(nb.py("shot.tolist()"), np.uint8)
    assert_matches("server_set", img,
                   reference({"fog.density": 0.12, "lights[0].position": (3, 5, 2)}))
    # the frame on the page is the kernel's PNG, drawn from the same state
    assert nb.js("() => document.getElementById('fps').textContent").startswith("kernel:")


# ---- the chapter notebook, headless ------------------------------------------------------------


def test_chapter_notebook_runs_in_nbclient(tmp_path):
    from nbclient import NotebookClient

    nb = nbformat.read(CHAPTER, as_version=4)
    widgets = sum("sr.Widget(" in c.source or ".show(" in c.source for c in nb.cells
                  if c.cell_type == "code")
    assert widgets >= 7, "one widget per technique of the chapter"
    NotebookClient(nb, timeout=300, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    views = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
             if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(views) >= widgets
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert errors == []


# ---- the Python side alone -------------------------------------------------------------------


def test_widget_python_side_without_a_browser():
    w = sr.Widget(make_scene(), size=(W, H))
    assert w.settings["view"] == "beauty" and w.settings["camera"]["fov"] == 45
    w.set("lights[0].position", (3, 5, 2))
    assert w.settings["lights[0].position"] == [3.0, 5.0, 2.0]
    assert w.scene.lights[0].position == (3.0, 5.0, 2.0)
    version = w._payload["version"]
    w.set("fog.density", 0.2)
    assert w._payload["version"] == version   # a value: no new payload, no recompile
    with pytest.raises(SceneError, match="unknown view"):
        w.set("view", "nope")
    with pytest.raises(SceneError, match="unknown renderer"):
        sr.Widget(make_scene(), renderer="vulkan")
    with pytest.raises(RuntimeError, match="needs the widget shown in a notebook"):
        w.screenshot(timeout=1)
    with pytest.raises(SceneError, match="on_change: expected a function of the settings"):
        w.on_change(5)
    seen = []
    w.on_change(lambda s: seen.append(s["shading.shadow_k"]))
    w._values = {**w._values, "shading.shadow_k": 20.0}   # as a slider move from the page does
    assert seen == [20.0] and w.scene.shading.shadow_k == 20.0
    # the kernel's frame in server-rendered mode is the headless render
    sent = []
    w.send = lambda content, buffers=None: sent.append((content, buffers))
    w._render_frame({"values": w._values, "camera": w._camera, "final": True, "view": "v1"})
    import io

    from PIL import Image

    msg, buffers = sent[-1]
    assert msg["type"] == "frame" and msg["format"] == "png" and msg["view"] == "v1"
    img = np.asarray(Image.open(io.BytesIO(buffers[0])).convert("RGB"))
    assert np.array_equal(img, w.scene.render(W, H))
    # an animated scene: the page asks the kernel for the values of Python functions of t
    # (keyframes it plays itself), and a slider of an animated path leaves the animation be
    moving = sr.Scene(sr.sphere(1), lights=[sr.PointLight(position=(lambda t: t, 5, 2))],
                      fog=sr.Fog(density=sr.Keyframes({0: 0.0, 2: 0.2})))
    m = sr.Widget(moving, size=(W, H))
    sent.clear()
    m.send = lambda content, buffers=None: sent.append((content, buffers))
    m._on_custom(m, {"type": "time", "t": 1.5, "view": "v2"}, [])
    assert sent[-1][0] == {"type": "animated", "t": 1.5, "view": "v2",
                           "values": {"lights[0].position": [1.5, 5.0, 2.0]}}
    m._values = {**m._values, "fog.density": 0.15, "time": 1.0}   # the page playing
    assert "fog.density" in tracks(m.scene)
    assert m.scene.fog.density == pytest.approx(0.1)   # the keyframes at t = 1, not 0.15
    # a bare shape shows with the default camera and light
    assert sr.sphere(1).show().settings["camera"] == sr.Widget(sr.Scene(sr.sphere(1))).settings[
        "camera"]


LIVE_DISPLAY = f"""
from IPython.core.interactiveshell import InteractiveShell
import sdfray as sr
from sdfray.notebook import live_display

shell = InteractiveShell.instance()
scene = sr.Scene(sr.sphere(1))
assert "image/png" in shell.display_formatter.format(scene)[0]
live_display(True, shell=shell, size=({W}, {H}))
assert shell.display_formatter.format(scene) == ({{}}, {{}})   # the widget was published
assert shell.display_formatter.format(sr.sphere(1)) == ({{}}, {{}})
live_display(False, shell=shell)
assert "image/png" in shell.display_formatter.format(scene)[0]
print("ok")
"""


def test_live_display_shows_the_widget_instead_of_the_png():
    """(in a process of its own: an IPython shell stays for the life of its process)"""
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-c", LIVE_DISPLAY], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert "<sdfray.Widget scene 160x90 renderer=auto>" in res.stdout   # what it published
    assert res.stdout.strip().endswith("ok")
