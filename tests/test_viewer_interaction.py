"""The viewer's frames while you interact (Chromium, WebGL2 through SwiftShader): a drag draws
below full resolution at the scale its frame budget allows, one frame in flight at a time and
the newest state each; after release the picture refines to full resolution, equal to one drawn
without any drag. The mechanism, not its speed: benchmarks/viewer_interaction.py times it."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image
from test_viewer_browser import H, Page, W, new_context, write_scene

from sdfray.viewer.server import Viewer, start_in_thread

# The page is the canvas alone, shown pixel for pixel (no panel, the HUD hidden), so a
# screenshot is the frame on screen.
HASH = f"#size={W}x{H}&panel=0"
SHARP = """() => window.sdfray.idle && window.sdfray.lastFrame
    && window.sdfray.lastFrame.scale === window.sdfray.state().scale"""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    running = start_in_thread(Viewer(str(write_scene(tmp_path_factory.mktemp("interaction")))))
    yield running
    running.stop()


def open_page(browser, url) -> Page:
    p = Page(new_context(browser, viewport={"width": W, "height": H}), url)
    p.js("for (const id of ['hud', 'hint']) document.getElementById(id).hidden = true")
    p.wait(SHARP)
    return p


@pytest.fixture
def page(browser, server):
    p = open_page(browser, server.url + HASH)
    # every finished frame's {scale, width, height, ms}, in order
    p.js("() => { window.frameLog = []; window.sdfray.onFrame = (f) => window.frameLog.push(f); }")
    yield p
    assert p.errors == [], p.errors
    p.close()


def on_screen(p) -> np.ndarray:
    png = p.page.locator("#canvas").screenshot()
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def frame_log(p, start=0) -> list[dict]:
    return p.js(f"window.frameLog.slice({start})")


def press_centre(p):
    p.page.mouse.move(W / 2, H / 2)
    p.page.mouse.down()


def test_drag_draws_below_full_resolution_then_refines_to_the_undragged_picture(page, browser):
    page.js("window.sdfray.frameBudgetMs = 0")  # no scale fits: each drag frame at the smallest
    press_centre(page)
    for i in range(1, 6):
        frames = page.js("window.sdfray.frames")
        page.page.mouse.move(W / 2 + 12 * i, H / 2 - 3 * i)
        page.wait("n => window.sdfray.frames > n", frames)
    dragged = frame_log(page)
    assert dragged and {f["scale"] for f in dragged} == {1 / 16}, dragged
    assert dragged[-1]["width"] == W // 16
    page.page.mouse.up()
    page.wait(SHARP)
    # after release: a quarter of full resolution, then full resolution
    assert [f["scale"] for f in frame_log(page, len(dragged))] == [1 / 4, 1]
    assert page.js("window.sdfray.lastFrame")["width"] == W
    shown = on_screen(page)
    assert shown.shape == (H, W, 3)
    assert np.array_equal(shown, page.capture())  # the screen shows the GL frame as it is
    # the same view opened afresh from the URL, no drag: the same picture, pixel for pixel
    page.wait("() => location.hash.includes('cam=')")
    fresh = open_page(browser, page.js("location.href"))
    try:
        assert fresh.js("window.sdfray.state()") == page.js("window.sdfray.state()")
        assert np.array_equal(on_screen(fresh), shown)
        assert fresh.errors == []
    finally:
        fresh.close()


def test_the_budget_picks_the_drag_scale_and_the_scale_buttons_cap_it(page):
    def drag_scales(budget):
        page.js(f"window.sdfray.frameBudgetMs = {budget}")
        page.wait(SHARP)  # no frame of the last step still to finish
        start = len(frame_log(page))
        press_centre(page)
        frames = page.js("window.sdfray.frames")
        page.page.mouse.move(W / 2 + 20, H / 2)
        page.wait("n => window.sdfray.frames > n", frames)
        scales = {f["scale"] for f in frame_log(page, start)}
        page.page.mouse.up()
        page.wait(SHARP)
        return scales

    assert drag_scales(1e9) == {1}  # every frame fits: no drop in resolution
    assert drag_scales(0) == {1 / 16}
    page.js("document.body.classList.remove('no-panel')")  # the scale buttons are in the panel
    page.page.locator('#scale button[data-scale="0.5"]').click()
    page.wait(SHARP)
    assert page.js("window.sdfray.lastFrame")["width"] == W // 2
    page.js("document.body.classList.add('no-panel')")
    assert drag_scales(1e9) == {1 / 2}


def test_one_frame_in_flight_and_each_frame_draws_the_newest_state(page):
    page.js("window.sdfray.frameBudgetMs = 1e9")  # full-resolution frames: the slowest
    press_centre(page)
    started = page.js("window.sdfray.framesStarted")
    # forty moves in one task: the page draws one frame, of the camera after the last move
    camera = page.js(
        """([x, y]) => {
            const canvas = document.getElementById('canvas');
            for (let i = 1; i <= 40; i++) {
                const move = { clientX: x + 2 * i, clientY: y, bubbles: true };
                canvas.dispatchEvent(new PointerEvent('pointermove', move));
            }
            return window.sdfray.state().camera;
        }""",
        [W / 2, H / 2],
    )
    page.wait(SHARP)
    assert page.js("window.sdfray.framesStarted") == started + 1
    assert page.js("window.sdfray.state().camera") == camera
    # real moves while frames draw: never two frames at once
    for i in range(30):
        page.page.mouse.move(W / 2 + 80 - 3 * i, H / 2 + i)
        started, finished = page.js("[window.sdfray.framesStarted, window.sdfray.frames]")
        assert started - finished in (0, 1)
    page.page.mouse.up()
    page.wait(SHARP)
    assert page.js("window.sdfray.maxFramesInFlight") == 1
    assert page.js("window.sdfray.framesStarted") == page.js("window.sdfray.frames")
