"""Take the README's screenshot of the notebook widget in JupyterLab into
docs/images/notebook.png: python docs/notebook_screenshot.py

Starts a JupyterLab on loopback (sdfray/notebook/lab.py) in a temporary folder, with a notebook
made of the "Everything together" cells of docs/notebooks/chapter.ipynb, opens it in Debian's
headless Chromium (WebGL2 through SwiftShader) with Playwright, runs the cells, waits for the
widget's sharp frame and takes a screenshot of the page.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import nbformat

from sdfray.notebook.lab import JupyterLab
from sdfray.viewer import headless

HERE = Path(__file__).parent
OUT = HERE / "images" / "notebook.png"
CHAPTER = HERE / "notebooks" / "chapter.ipynb"
VIEWPORT = {"width": 1320, "height": 880}
SHARP = """() => {
    const f = document.querySelector('iframe.sdfray-widget');
    const info = f && f.contentWindow && f.contentWindow.sdfrayWidget;
    return info && info.sharpFrameMs !== null;
}"""


def main() -> int:
    from playwright.sync_api import sync_playwright

    chapter = nbformat.read(CHAPTER, as_version=4)
    wanted = [c for c in chapter.cells if c.source.startswith(("## 7.", "full_scene ="))]
    nb = nbformat.v4.new_notebook(metadata=chapter.metadata)
    nb.cells = [nbformat.v4.new_code_cell("import sdfray as sr"), *wanted]
    with tempfile.TemporaryDirectory(prefix="sdfray-notebook-shot-") as tmp:
        nbformat.write(nb, Path(tmp) / "chapter.ipynb")
        lab = JupyterLab(Path(tmp))
        try:
            with sync_playwright() as pw:
                browser = headless.launch(pw)
                page = browser.new_page(viewport=VIEWPORT, device_scale_factor=1)
                errors = []
                page.on("pageerror", lambda e: errors.append(str(e)))
                lab.open_notebook(page, "chapter.ipynb")
                page.evaluate("() => window.jupyterapp.commands.execute("
                              "'application:toggle-left-area')")
                lab.run_all(page)
                page.wait_for_function(SHARP, timeout=300_000)
                # the widget's cell at the top of the notebook's panel
                page.evaluate("""() => document.querySelector('iframe.sdfray-widget')
                    .closest('.jp-Cell').scrollIntoView()""")
                page.wait_for_timeout(500)
                OUT.parent.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=str(OUT))
                browser.close()
                if errors:
                    print(f"page errors: {errors}", file=sys.stderr)
                    return 1
        finally:
            lab.stop()
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
