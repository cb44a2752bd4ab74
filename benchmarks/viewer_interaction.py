"""How the live viewer feels while you drag: python -m benchmarks.viewer_interaction

Serves the default scene (`sdfray view` with no file), opens it in Debian's headless Chromium
(WebGL2 through SwiftShader, as the browser tests do) in a 1280x720 and a 1920x1080 window
(--pages) and, with Playwright's mouse:

- orbit: drags the picture around one circle in about 3 s;
- slider: drags the fog density slider's thumb one way and the other in about 3 s.

For each it reports the frames per second the page finished during the drag and the time from
releasing the mouse to the first full-resolution frame, then writes
benchmarks/results/<machine>-viewer.md. This is not a test: nothing here asserts.
Targets on a 2-core CPU: >= 10 frames/s while dragging, full resolution within 3 s of release.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import re
import time
from pathlib import Path

from sdfray.viewer import headless
from sdfray.viewer.server import Viewer, start_in_thread

RESULTS = Path(__file__).resolve().parent / "results"
MOVE_EVERY = 1 / 60  # seconds between mouse moves: a person's pointer at 60 Hz
SETTLE_TIMEOUT = 120_000  # ms

# The last finished frame is at full resolution and the page has nothing more to draw.
SHARP = """() => {
    const s = window.sdfray;
    return s.lastFrame && s.lastFrame.scale === s.state().scale && s.idle;
}"""
# The page notes when each frame finished and when the mouse went down and up.
RECORD = """() => {
    const log = window.interactionLog = { frames: [], down: 0, up: 0 };
    window.sdfray.onFrame = (f) => log.frames.push({ ...f, t: performance.now() });
    addEventListener('pointerdown', () => { log.down = performance.now(); log.frames = []; }, true);
    addEventListener('pointerup', () => { log.up = performance.now(); }, true);
}"""
SCALE_NAMES = {1: "1", 1 / 2: "½", 1 / 4: "¼", 1 / 8: "⅛", 1 / 16: "1/16"}


def wait_sharp(page):
    page.wait_for_function(SHARP, timeout=SETTLE_TIMEOUT)


def drag(page, point_at, seconds) -> dict:
    """Press at point_at(0), move to point_at(t) every MOVE_EVERY until `seconds` pass, end
    where it started (the frame after release then costs what it did before: how long a frame
    takes depends on the view), release, wait for the full-resolution frame; what the page
    recorded, summed up."""
    m = page.mouse
    m.move(*point_at(0))
    m.down()
    t0 = time.perf_counter()
    moves = 0
    while (t := time.perf_counter() - t0) < seconds:
        m.move(*point_at(t))
        moves += 1
        time.sleep(max(0.0, MOVE_EVERY - (time.perf_counter() - t0 - t)))
    m.move(*point_at(0))
    m.up()
    wait_sharp(page)
    log = page.evaluate("window.interactionLog")
    during = [f for f in log["frames"] if f["t"] <= log["up"]]
    after = [f for f in log["frames"] if f["t"] > log["up"]]
    scales = [f["scale"] for f in during]
    common = max(set(scales), key=scales.count) if scales else None
    return {
        "fps": len(during) / (log["up"] - log["down"]) * 1e3,
        "moves": moves,
        "scale": f"{SCALE_NAMES[common]} ({scales.count(common)} of {len(scales)})"
        if scales
        else "–",
        "settle_ms": after[-1]["t"] - log["up"] if after else 0.0,
        "steps": " → ".join(SCALE_NAMES[f["scale"]] for f in after),
        "status": page.inner_text("#fps"),
    }


def orbit(page, seconds):
    box = page.locator("#canvas").bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    r = min(box["width"], box["height"]) / 8  # the camera's pitch stays inside its limits
    turn = 2 * math.pi / seconds  # one circle
    return drag(page, lambda t: (cx + r * math.cos(turn * t), cy + r * math.sin(turn * t)), seconds)


def slider(page, seconds):
    thumb = page.locator('[data-path="fog.density"] input[type=range]')
    thumb.scroll_into_view_if_needed()
    box = thumb.bounding_box()
    y = box["y"] + box["height"] / 2
    left, width = box["x"] + 4, box["width"] - 8
    at = lambda f: left + width * f  # noqa: E731
    swing = 2 * math.pi / seconds  # one swing each way
    return drag(page, lambda t: (at(0.3 + 0.25 * math.sin(swing * t)), y), seconds)


def webgl_renderer(browser, url) -> str:
    page = browser.new_page()
    page.goto(url)
    name = page.evaluate("""() => {
        const gl = document.getElementById('canvas').getContext('webgl2');
        const ext = gl.getExtension('WEBGL_debug_renderer_info');
        return gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
    }""")
    page.close()
    return name


def machine_name(renderer: str) -> str:
    """The CPU machine's results carry its llvmpipe name (benchmarks/__main__.py); the browser
    on it draws through SwiftShader."""
    if "swiftshader" in renderer.lower() or "llvmpipe" in renderer.lower():
        return f"cpu-llvmpipe-{os.cpu_count()}core"
    return re.sub(r"[^a-z0-9]+", "-", renderer.lower()).strip("-")[:60]


def measure(browser, url, page_size: str, seconds: float) -> list[dict]:
    """Both drags on a fresh page of this window size."""
    w, h = (int(x) for x in page_size.lower().split("x"))
    page = browser.new_page(viewport={"width": w, "height": h}, device_scale_factor=1)
    page.goto(url)
    page.wait_for_function("() => window.sdfray && window.sdfray.frames > 0")
    wait_sharp(page)
    page.evaluate(RECORD)
    full = page.evaluate("window.sdfray.lastFrame")
    rows = []
    for name, run in (("orbit", orbit), ("slider", slider)):
        r = run(page, seconds)
        r.update(drag=name, page=page_size, canvas=f"{full['width']}x{full['height']}")
        rows.append(r)
        print(f"{page_size} {name}: {r['fps']:.1f} frames/s, sharp {r['settle_ms']:.0f} ms later")
    page.close()
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0, help="length of each drag")
    ap.add_argument(
        "--pages", default="1280x720,1920x1080", metavar="WxH,...", help="browser window sizes"
    )
    ap.add_argument("--no-write", action="store_true", help="print the table only")
    args = ap.parse_args(argv)
    from playwright.sync_api import sync_playwright

    load = os.getloadavg()[0]  # other programs on the machine slow the CPU rasteriser down
    running = start_in_thread(Viewer(None), watch=False)
    rows = []
    try:
        with sync_playwright() as pw:
            browser = headless.launch(pw)
            renderer = webgl_renderer(browser, running.url)
            for page_size in args.pages.split(","):
                rows += measure(browser, running.url, page_size, args.seconds)
            browser.close()
    finally:
        running.stop()

    lines = [
        "Viewer interaction: the default scene in headless Chromium",
        f"WebGL renderer: {renderer}; {os.cpu_count()} CPUs; {platform.platform()}; "
        f"load average {load:.1f} before the run, {os.getloadavg()[0]:.1f} after",
        "",
        f"Each drag lasts {args.seconds:g} s (mouse moves at 60 Hz). Targets: >= 10 frames/s "
        "while dragging, full resolution <= 3 s after release.",
        "",
        "| page (canvas) | drag | frames/s while dragging | mouse moves | scale while dragging | "
        "release -> full resolution | frames after release | frame times (status line) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['page']} ({r['canvas']}) | {r['drag']} | {r['fps']:.1f} | {r['moves']} | "
            f"{r['scale']} | {r['settle_ms'] / 1e3:.2f} s | {r['steps']} | {r['status']} |"
        )
    text = "\n".join(lines) + "\n"
    print()
    print(text)
    if not args.no_write:
        RESULTS.mkdir(parents=True, exist_ok=True)
        out = RESULTS / f"{machine_name(renderer)}-viewer.md"
        out.write_text(text)
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
