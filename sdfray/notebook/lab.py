"""A real JupyterLab on loopback, driven by Playwright: for the notebook tests, the notebook
benchmark and the README's screenshot (not needed to use the widget).

`JupyterLab(root)` starts ``python -m jupyterlab`` on 127.0.0.1 with a random token, its
configuration, data and runtime folders inside `root` (nothing of the user's is read or
written), JupyterLab's news prompt off. `open_notebook` opens a notebook in a Playwright page and
waits for its kernel; `kernel_client` connects a second client to that kernel, so a test can run
code in the same namespace as the notebook's cells (``w.settings``, ``w.set(...)``).
"""

from __future__ import annotations

import json
import os
import secrets
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

# JupyterLab's announcements ask about news in a pop-up: off (no network here, and it would
# cover the cells in screenshots)
DISABLED = {"@jupyterlab/apputils-extension:announcements": True}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class JupyterLab:
    def __init__(self, root: Path, timeout: float = 120.0):
        self.root = Path(root)
        self.token = secrets.token_hex(16)
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.runtime = self.root / ".jupyter-runtime"
        config = self.root / ".jupyter-config"
        (config / "labconfig").mkdir(parents=True, exist_ok=True)
        (config / "labconfig" / "page_config.json").write_text(
            json.dumps({"disabledExtensions": DISABLED})
        )
        env = dict(os.environ, JUPYTER_CONFIG_DIR=str(config),
                   JUPYTER_RUNTIME_DIR=str(self.runtime),
                   JUPYTER_DATA_DIR=str(self.root / ".jupyter-data"))
        self.log_path = self.root / ".jupyterlab.log"
        self._log = open(self.log_path, "w")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
             "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={self.port}",
             "--ServerApp.port_retries=0", f"--IdentityProvider.token={self.token}",
             f"--ServerApp.root_dir={self.root}", "--LabApp.expose_app_in_browser=True",
             "--LabApp.news_url=None", "--LabApp.check_for_updates_class="
             "jupyterlab.NeverCheckForUpdate"],
            env=env, stdout=self._log, stderr=subprocess.STDOUT, cwd=self.root,
        )
        deadline = time.monotonic() + timeout
        while True:
            try:
                urllib.request.urlopen(f"{self.url}/api/status?token={self.token}", timeout=2)
                return
            except OSError:
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    self.stop()
                    raise RuntimeError(f"JupyterLab did not start:\n{self.log()[-3000:]}") from None
                time.sleep(0.25)

    def log(self) -> str:
        return self.log_path.read_text()

    def notebook_url(self, name: str) -> str:
        """The notebook alone in a workspace of its own, reset: JupyterLab would otherwise
        reopen every notebook that an earlier page of the same workspace had open."""
        workspace = Path(name).stem.replace(" ", "-") or "sdfray"
        return f"{self.url}/lab/workspaces/{workspace}/tree/{name}?reset&token={self.token}"

    def open_notebook(self, page, name: str, timeout: float = 120_000) -> str:
        """Open `name` (relative to the root) in a Playwright page; wait until its kernel is
        connected and idle. Returns the kernel's id."""
        page.goto(self.notebook_url(name))
        page.wait_for_function(
            """() => {
              const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
              const k = w && w.sessionContext && w.sessionContext.session
                && w.sessionContext.session.kernel;
              return k && k.connectionStatus === 'connected' && k.status === 'idle';
            }""",
            timeout=timeout,
        )
        return page.evaluate(
            "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.id"
        )

    def run_all(self, page) -> None:
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")

    def kernel_client(self, kernel_id: str):
        """A second client of the notebook's kernel (jupyter_client), channels started."""
        from jupyter_client import BlockingKernelClient

        kc = BlockingKernelClient(connection_file=str(self.runtime / f"kernel-{kernel_id}.json"))
        kc.load_connection_file()
        kc.start_channels()
        kc.wait_for_ready(timeout=60)
        return kc

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log.close()


def run_code(kc, code: str, timeout: float = 120.0) -> str:
    """Run code in the kernel; its printed output. A Python error fails with its traceback."""
    out, err = [], []

    def hook(msg):
        kind, content = msg["msg_type"], msg["content"]
        if kind == "stream":
            out.append(content["text"])
        elif kind == "error":
            err.append("\n".join(content["traceback"]))

    reply = kc.execute_interactive(code, output_hook=hook, timeout=timeout, allow_stdin=False)
    if reply["content"]["status"] != "ok" or err:
        raise RuntimeError(f"kernel error running {code!r}:\n" + "\n".join(err))
    return "".join(out)


def evaluate(kc, expr: str, timeout: float = 120.0):
    """The JSON value of a Python expression evaluated in the kernel."""
    text = run_code(kc, f"import json as _json\nprint(_json.dumps({expr}))", timeout)
    return json.loads(text.strip().splitlines()[-1])
