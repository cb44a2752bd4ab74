"""The viewer under attack: `sdfray view` in a child process with 256 file descriptors and a
1 s header deadline, then traversal, foreign Host and Origin, malformed and huge messages, a
flood, 1,000 sockets, 400 slowloris connections and a scene that hangs on import. Afterwards the
server still answers, the pages still get pushes, its memory is within 2x of before, its log is
a few lines without a traceback, and Ctrl-C stops it. (test_viewer_server.py checks each
defence alone, in process; this is the whole siege at once.)"""

from __future__ import annotations

import contextlib
import http.client
import json
import os
import resource
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

GOOD = "import sdfray as sr\nscene = sr.Scene(sr.sphere(0.8))\n"
HANGS = "import time\nwhile True:\n    time.sleep(0.05)\n"
FDS = 256
# the child: guard.py's header deadline shortened so the test does not wait 10 s for it
CHILD = (
    "import sys, sdfray.viewer.guard as g; g.HEADER_TIMEOUT = 1.0; "
    "from sdfray.cli import main; sys.exit(main(sys.argv[1:]))"
)


def rss_kib(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError("no VmRSS")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Child:
    def __init__(self, scene: Path, port: int, *extra: str):
        def low_fd_limit():
            resource.setrlimit(resource.RLIMIT_NOFILE, (FDS, FDS))

        self.port = port
        self.sockets = contextlib.ExitStack()   # websockets wants each connection entered
        self.proc = subprocess.Popen(
            [sys.executable, "-c", CHILD, "view", str(scene), "--port", str(port),
             "--no-browser", *extra],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=low_fd_limit,
            cwd=scene.parent)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if self.get("/")[0] == 200:
                    return
            except OSError:
                time.sleep(0.2)
        self.proc.kill()
        raise AssertionError(f"the viewer did not start: {self.proc.communicate()}")

    def get(self, path, host=None, timeout=10):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            conn.putrequest("GET", path, skip_host=True)
            conn.putheader("Host", host or f"127.0.0.1:{self.port}")
            conn.endheaders()
            r = conn.getresponse()
            return r.status, r.read()
        finally:
            conn.close()

    def get_eventually(self, path, seconds=15):
        """A GET that may have to wait for the server to shed attackers."""
        deadline = time.monotonic() + seconds
        while True:
            try:
                return self.get(path, timeout=3)
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.3)

    def ws(self, origin=None):
        origin = origin or f"http://127.0.0.1:{self.port}"
        return self.sockets.enter_context(
            connect(f"ws://127.0.0.1:{self.port}/ws", origin=origin, open_timeout=10,
                    max_size=None))


def next_of(ws, kind, seconds=20):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        msg = json.loads(ws.recv(timeout=deadline - time.monotonic()))
        if msg["type"] == kind:
            return msg
    raise AssertionError(f"no {kind!r} message in {seconds} s")


@pytest.fixture
def child(tmp_path):
    scene = tmp_path / "siege.py"
    scene.write_text(GOOD)
    c = Child(scene, free_port(), "--load-timeout", "2")
    c.scene = scene
    yield c
    c.sockets.close()
    if c.proc.poll() is None:
        c.proc.kill()
        c.proc.communicate()


def test_the_viewer_survives_the_siege_and_stops_on_ctrl_c(child):
    page = child.ws()   # open for the whole siege: a page the attacks must not cut off
    assert next_of(page, "scene")["type"] == "scene"
    before = rss_kib(child.proc.pid)

    # traversal and foreign names: refused, never served
    for path in ("/static/../../../etc/passwd", "/static/%2e%2e/%2e%2e/etc/passwd",
                 "/..%2f..%2fetc/passwd", "/static/viewer.js%00.html", "/" + "a" * 8000):
        assert child.get(path)[0] in (404, 400, 414), path
    assert child.get("/", host="evil.example")[0] == 400
    with pytest.raises(InvalidStatus):
        child.ws(origin="http://evil.example")

    # malformed, huge and binary messages: a rejection each, the page stays connected
    bad = ["{", "[]", "null", '{"type": 5}', '{"type": "save"}', "[" * 5000 + "]" * 5000,
           json.dumps({"type": "save", "values": {"x": 1e308}, "camera": {}}),
           json.dumps({"type": "save", "values": {"shading.shadow_k": 1e308}, "camera": {}}),
           json.dumps({"type": "save", "values": {str(i): 1 for i in range(5000)},
                       "camera": {}}),
           "x" * 100_000, b"\x00\xff" * 1000]
    for text in bad:
        page.send(text)
        reply = json.loads(page.recv(timeout=10))
        assert reply["type"] in ("rejected", "save_failed"), (text[:40], reply)
    # one message beyond the websocket's own limit closes that socket only
    spoiled = child.ws()
    next_of(spoiled, "scene")
    spoiled.send("x" * (1 << 20))
    with pytest.raises(ConnectionClosed):
        for _ in range(5):
            spoiled.recv(timeout=10)

    # a flood of pings on one socket: every one answered, in order
    flood = child.ws()
    next_of(flood, "scene")
    n = 20_000
    for _ in range(n):
        flood.send('{"type": "ping"}')
    assert all(json.loads(flood.recv(timeout=30))["type"] == "pong" for _ in range(n))
    flood.close()

    # 1,000 sockets at once (4x the server's file descriptors), then 400 slowloris clients
    # trickling a header: the server sheds them and keeps answering
    crowd = []
    for _ in range(1000):
        s = socket.socket()
        s.setblocking(False)
        s.connect_ex(("127.0.0.1", child.port))
        crowd.append(s)
    assert child.get_eventually("/api/scene")[0] == 200
    for s in crowd:
        s.close()
    slow = []
    for i in range(400):
        try:
            s = socket.create_connection(("127.0.0.1", child.port), timeout=3)
        except OSError as e:   # the server stopped accepting: what a slowloris wants
            pytest.fail(f"slowloris connection {i} could not connect: {e}")
        s.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
        slow.append(s)
    assert child.get_eventually("/api/scene")[0] == 200
    time.sleep(2.5)   # past the (shortened) header deadline
    closed = 0
    for s in slow:   # closed by the server: end of file (or a reset), not "no data yet"
        s.setblocking(False)
        try:
            closed += s.recv(1) == b""
        except BlockingIOError:
            pass
        except ConnectionResetError:
            closed += 1
        s.close()
    assert closed == len(slow), f"{len(slow) - closed} slowloris connections still open"

    # the existing page still gets pushes: a scene that hangs, then fixed
    child.scene.write_text(HANGS)
    error = next_of(page, "error", 30)
    assert "still loading after 2 s" in error["message"]
    assert child.get("/api/scene")[0] == 200   # the last good scene stays
    child.scene.write_text(GOOD.replace("0.8", "0.6"))
    assert next_of(page, "scene", 30)["type"] == "scene"
    page.close()

    # afterwards: answering, memory within 2x, and Ctrl-C stops it
    assert child.get("/api/scene")[0] == 200
    after = rss_kib(child.proc.pid)
    assert after <= 2 * before, f"RSS {before} KiB before, {after} KiB after"
    child.proc.send_signal(signal.SIGINT)
    out, err = child.proc.communicate(timeout=20)
    assert "Traceback" not in err, err[-3000:]
    assert len(err.splitlines()) < 60, err[-3000:]   # once per interval, not once per attack
    print(f"\nsiege: RSS {before} KiB before, {after} KiB after; log {len(err.splitlines())} "
          f"lines")


def test_ctrl_c_stops_the_viewer_while_a_scene_hangs(tmp_path):
    scene = tmp_path / "hangs.py"
    scene.write_text(GOOD)
    c = Child(scene, free_port(), "--load-timeout", "30")
    try:
        scene.write_text(HANGS)   # a reload starts and hangs (for up to 30 s)
        time.sleep(1.5)
        t0 = time.monotonic()
        c.proc.send_signal(signal.SIGINT)
        c.proc.communicate(timeout=15)
        assert time.monotonic() - t0 < 10
    finally:
        if c.proc.poll() is None:
            c.proc.kill()


def test_a_scene_that_hangs_at_startup_gives_up_and_recovers(tmp_path):
    scene = tmp_path / "hangs.py"
    scene.write_text(HANGS)
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-c", CHILD, "view", str(scene), "--port", str(port), "--no-browser",
         "--load-timeout", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        c = Child.__new__(Child)
        c.port, c.proc = port, proc
        deadline = time.monotonic() + 60
        while True:
            try:
                status, body = c.get("/api/scene")
                break
            except OSError:
                assert time.monotonic() < deadline, "the viewer did not start"
                time.sleep(0.2)
        assert status == 503 and b"still loading after 1 s" in body
        scene.write_text(GOOD)
        deadline = time.monotonic() + 30
        while c.get("/api/scene")[0] != 200:
            assert time.monotonic() < deadline, "no recovery after the fix"
            time.sleep(0.3)
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=15)
