"""Take the README's screenshot of the live viewer (`sdfray view` on the default scene) into
docs/images/viewer.png: python docs/viewer_screenshot.py

Starts the viewer's server on a free port of 127.0.0.1, opens it in Debian's headless Chromium
(WebGL2 through SwiftShader) with Playwright, waits for the full-resolution frame and
takes a screenshot of the whole page.
"""

from __future__ import annotations

import sys
from pathlib import Path

from sdfray.viewer import headless
from sdfray.viewer.server import Viewer, start_in_thread

OUT = Path(__file__).parent / "images" / "viewer.png"
VIEWPORT = {"width": 1280, "height": 720}


def main() -> int:
    from playwright.sync_api import sync_playwright

    running = start_in_thread(Viewer(None))
    try:
        with sync_playwright() as pw:
            browser = headless.launch(pw)
            page = browser.new_page(viewport=VIEWPORT, device_scale_factor=1)
            errors = []
            page.on("console", lambda m: m.type == "error" and errors.append(m.text))
            page.goto(running.url)
            # the viewer refines a quarter-resolution frame to full resolution: wait for that
            page.wait_for_function(
                "() => window.sdfray && window.sdfray.frames > 0 && window.sdfray.idle"
                " && window.sdfray.lastFrame.scale === 1", timeout=300_000
            )
            OUT.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(OUT))
            browser.close()
            if errors:
                print(f"console errors: {errors}", file=sys.stderr)
                return 1
    finally:
        running.stop()
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
