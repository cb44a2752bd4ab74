"""How fast the notebook widget starts: python -m benchmarks.notebook

Starts a JupyterLab on loopback (sdfray/notebook/lab.py), opens a notebook in Debian's headless
Chromium (WebGL2 through SwiftShader, as the browser tests do) and runs a cell that shows the
chapter scene (benchmarks/chapter_scene.py) in `sr.Widget(scene, size=(640, 360))`, then the same
with renderer="server" (the kernel renders each frame with the headless GL renderer: llvmpipe
on a CPU). Its peer, measured in the same run: `sdfray view` of the same scene, its page opened
at #size=640x360.

Reported, each the median of --rounds (the first round, cold, beside it):
- widget: from running the cell to the first frame on screen (the viewer draws a quarter-size
  frame first) and to the sharp 640x360 frame; and from the widget's render() to the first
  frame (what the page alone spends: the shader's compile, the first draws);
- `sdfray view`: from opening the page to its first and to its sharp frame;
- the ratio widget / view of the first frame.

Writes benchmarks/results/<machine>-notebook.{json,md}. Target: widget start to first frame
<= 2 s on the 2-core CPU machine. This is not a test: nothing here asserts.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import nbformat

from sdfray.notebook.lab import JupyterLab
from sdfray.viewer import headless
from sdfray.viewer.server import Viewer, start_in_thread

from .viewer_interaction import machine_name, webgl_renderer

REPO = Path(__file__).resolve().parent.parent
RESULTS = Path(__file__).resolve().parent / "results"
W, H = 640, 360
TIMEOUT = 300_000  # ms

SETUP = f"""import sys
sys.path.insert(0, {str(REPO)!r})
import sdfray as sr
from benchmarks.chapter_scene import chapter_scene
scene = chapter_scene()"""
CELLS = {
    "webgl": f"sr.Widget(scene, size=({W}, {H}), renderer='webgl')",
    "server": f"sr.Widget(scene, size=({W}, {H}), renderer='server')",
}
SCENE_FILE = SETUP + "\n"   # the same scene for `sdfray view`

# the widget's iframe in cell i, its numbers (sdfray/viewer/static/widget.js: sdfrayWidget)
# (an earlier run's widget, `old`, stays on screen until the new output replaces it)
WIDGET = """([i, what, old]) => {
    const cell = document.querySelectorAll('.jp-Notebook .jp-Cell')[i];
    const f = cell && cell.querySelector('iframe.sdfray-widget');
    const info = f && f.contentWindow && f.contentWindow.sdfrayWidget;
    if (!info || info.viewId === old) return null;
    return what === 'sharp' ? info.sharpFrameMs !== null : (what === 'first'
        ? info.firstFrameMs !== null : { ...info });
}"""
VIEW_SHARP = """() => {
    const s = window.sdfray;
    return s && s.lastFrame && s.lastFrame.scale === s.state().scale && s.idle;
}"""


def run_cell(page, index: int) -> None:
    page.evaluate(
        """(i) => {
          const app = window.jupyterapp;
          app.shell.currentWidget.content.activeCellIndex = i;
          return app.commands.execute('notebook:run-cell');
        }""",
        index,
    )


def measure_widget(page, index: int) -> dict:
    old = (page.evaluate(WIDGET, [index, "info", None]) or {}).get("viewId")
    t0 = time.perf_counter()
    run_cell(page, index)
    page.wait_for_function(WIDGET, arg=[index, "first", old], timeout=TIMEOUT, polling=10)
    first = time.perf_counter() - t0
    page.wait_for_function(WIDGET, arg=[index, "sharp", old], timeout=TIMEOUT, polling=10)
    sharp = time.perf_counter() - t0
    info = page.evaluate(WIDGET, [index, "info", old])
    return {"first_s": first, "sharp_s": sharp, "render_to_first_s": info["firstFrameMs"] / 1e3,
            "renderer": info["renderer"]}


def measure_view(browser, url: str) -> dict:
    page = browser.new_page(viewport={"width": 1280, "height": 720})
    t0 = time.perf_counter()
    page.goto(url + f"#size={W}x{H}")
    page.wait_for_function("() => window.sdfray && window.sdfray.frames > 0", timeout=TIMEOUT,
                           polling=10)
    first = time.perf_counter() - t0
    page.wait_for_function(VIEW_SHARP, timeout=TIMEOUT, polling=10)
    sharp = time.perf_counter() - t0
    page.close()
    return {"first_s": first, "sharp_s": sharp}


def summary(rows: list[dict], key: str) -> dict:
    values = [r[key] for r in rows]
    return {"median": statistics.median(values), "first_round": values[0], "all": values}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    from playwright.sync_api import sync_playwright

    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="sdfray-notebook-bench-") as tmp:
        root = Path(tmp)
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nb.cells = [nbformat.v4.new_code_cell(SETUP)] + [
            nbformat.v4.new_code_cell(code) for code in CELLS.values()]
        nbformat.write(nb, root / "bench.ipynb")
        (root / "chapter.py").write_text(SCENE_FILE)
        lab = JupyterLab(root)
        running = start_in_thread(Viewer(str(root / "chapter.py")))
        pw = sync_playwright().start()
        browser = headless.launch(pw)
        try:
            renderer = webgl_renderer(browser, running.url)
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            lab.open_notebook(page, "bench.ipynb")
            run_cell(page, 0)
            page.wait_for_function(
                "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel"
                ".status === 'idle'", timeout=TIMEOUT)
            rows = {"webgl": [], "server": [], "view": []}
            for _ in range(args.rounds):   # alternating, so a slow spell hits each alike
                rows["view"].append(measure_view(browser, running.url))
                rows["webgl"].append(measure_widget(page, 1))
                rows["server"].append(measure_widget(page, 2))
            page.close()
        finally:
            browser.close()
            pw.stop()
            running.stop()
            lab.stop()
    load_after = os.getloadavg()[0]
    result = {
        "scene": "benchmarks/chapter_scene.py", "size": [W, H], "rounds": args.rounds,
        "webgl_renderer": renderer, "cpus": os.cpu_count(), "platform": platform.platform(),
        "load_average_before": load_before, "load_average_after": load_after,
        "widget_webgl": {k: summary(rows["webgl"], k)
                         for k in ("first_s", "sharp_s", "render_to_first_s")},
        "widget_server": {k: summary(rows["server"], k)
                          for k in ("first_s", "sharp_s", "render_to_first_s")},
        "view": {k: summary(rows["view"], k) for k in ("first_s", "sharp_s")},
    }
    view_first = result["view"]["first_s"]["median"]
    result["ratio_widget_webgl_to_view_first"] = (
        result["widget_webgl"]["first_s"]["median"] / view_first)
    result["ratio_widget_server_to_view_first"] = (
        result["widget_server"]["first_s"]["median"] / view_first)

    def cell(d, k):
        return f"{d[k]['median']:.2f} s ({d[k]['first_round']:.2f} s)"

    ww, ws, v = result["widget_webgl"], result["widget_server"], result["view"]
    lines = [
        f"Notebook widget start: the chapter scene at {W}x{H} in JupyterLab, headless Chromium",
        f"WebGL renderer: {renderer}; {os.cpu_count()} CPUs; {platform.platform()}; load "
        f"average {load_before:.1f} before the run, {load_after:.1f} after",
        "",
        f"Median of {args.rounds} rounds (the first, cold round in brackets). Target: widget "
        "start to first frame <= 2 s.",
        "",
        "| what | to the first frame | to the sharp frame | widget render() to first frame |",
        "|---|---|---|---|",
        f"| widget, WebGL2 in the page (cell run ->) | {cell(ww, 'first_s')} | "
        f"{cell(ww, 'sharp_s')} | {cell(ww, 'render_to_first_s')} |",
        f"| widget, frames from the kernel (cell run ->) | {cell(ws, 'first_s')} | "
        f"{cell(ws, 'sharp_s')} | {cell(ws, 'render_to_first_s')} |",
        f"| `sdfray view` page (open ->) | {cell(v, 'first_s')} | {cell(v, 'sharp_s')} | – |",
        "",
        f"Ratio widget / `sdfray view`, first frame: WebGL2 "
        f"{result['ratio_widget_webgl_to_view_first']:.2f}, server-rendered "
        f"{result['ratio_widget_server_to_view_first']:.2f}.",
    ]
    name = machine_name(renderer)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / f"{name}-notebook.json").write_text(json.dumps(result, indent=2) + "\n")
    (RESULTS / f"{name}-notebook.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
