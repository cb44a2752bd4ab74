"""A Playwright page of the viewer with its console and websocket watched, for the browser
tests (the real chromium the conftest starts)."""

from __future__ import annotations

import base64

import numpy as np

READY = "() => window.sdfray && window.sdfray.frames > 0"


class ViewerPage:
    """A page of `context` at url, waited on until `ready` holds; console errors and page
    errors collect in .errors, the websocket's frames (str or bytes) in .frames."""

    def __init__(self, context, url, ready=READY):
        self.context = context
        self.page = context.new_page()
        self.errors: list[str] = []
        self.frames: list = []
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.on("websocket", lambda ws: ws.on("framereceived", self.frames.append))
        self.page.goto(url)
        self.wait(ready)

    def wait(self, predicate, arg=None, timeout=60_000):
        return self.page.wait_for_function(predicate, arg=arg, timeout=timeout)

    def js(self, expr, arg=None):
        return self.page.evaluate(expr, arg)

    def capture(self) -> np.ndarray:
        """The canvas as the page reads it back: (height, width, 3) uint8."""
        c = self.js("window.sdfray.capture()")
        return np.frombuffer(base64.b64decode(c["rgb"]), np.uint8).reshape(
            c["height"], c["width"], 3)

    def close(self):
        self.context.close()
