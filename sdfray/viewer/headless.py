"""Headless Chromium for screenshots and browser tests: Debian's /usr/bin/chromium driven by
Playwright from PyPI (never `playwright install`, which downloads a browser of its own)."""

from __future__ import annotations

import os

CHROMIUM = "/usr/bin/chromium"
# WebGL2 through SwiftShader, no sandbox (root in CI), and none of Chromium's background
# connections (the machines here have no network beyond package registries).
CHROMIUM_ARGS = [
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-sandbox",
    "--disable-gpu-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--disable-default-apps",
    "--disable-extensions",
    "--mute-audio",
    "--hide-scrollbars",
]


def launch(playwright):
    """A headless Chromium browser from a started sync_playwright()."""
    if not os.path.exists(CHROMIUM):
        raise RuntimeError(f"{CHROMIUM} is missing: apt-get install chromium (make test does)")
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
