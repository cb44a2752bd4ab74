"""`sdfray view`'s server over real sockets on 127.0.0.1: only its own files (traversal -> 404),
Host and Origin checks, message validation that never takes the server down, Save, live
reload of the scene file and the modules it imports, and the lines the terminal shows."""

from __future__ import annotations

import http.client
import json
import logging
import re
import socket
import subprocess
import sys
import threading
import time

import pytest
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import connect

from sdfray import viewfile
from sdfray.viewer import controls as ctl
from sdfray.viewer.server import MAX_MESSAGE, Viewer, start_in_thread

SCENE = """\
import sdfray as sr
from helpers import BALL

ball = sr.sphere(sr.Param("radius", 0.8, 0.3, 1.2)).translate(y=1.0).material(color=BALL)
scene = sr.Scene(ball | sr.plane(y=0), camera=sr.Camera(position=(0, 3, 7), target=(0, 0.6, 0)))
"""
HELPERS = 'BALL = "#d9772b"\n'
RECV = 10.0  # seconds a pushed message may take (reloads arrive in well under one)


@pytest.fixture
def served(tmp_path):
    (tmp_path / "helpers.py").write_text(HELPERS)
    scene = tmp_path / "ball.py"
    scene.write_text(SCENE)
    viewer = Viewer(str(scene))
    running = start_in_thread(viewer)
    yield running, scene
    running.stop()
    assert not running.thread.is_alive()


def http_get(running, path, host=None):
    conn = http.client.HTTPConnection("127.0.0.1", running.port, timeout=10)
    conn.putrequest("GET", path, skip_host=True)  # the raw path: no client normalising
    conn.putheader("Host", host or f"127.0.0.1:{running.port}")
    conn.endheaders()
    r = conn.getresponse()
    body = r.read()
    conn.close()
    return r.status, dict(r.getheaders()), body


def ws_connect(running, origin="default"):
    if origin == "default":
        origin = f"http://127.0.0.1:{running.port}"
    return connect(
        f"ws://127.0.0.1:{running.port}/ws",
        origin=origin,
        proxy=None,
        open_timeout=10,
        max_size=None,
    )


def recv_json(ws, kind=None, timeout=RECV):
    """The next message (of `kind`, skipping others)."""
    deadline = time.monotonic() + timeout
    while True:
        msg = json.loads(ws.recv(timeout=max(0.01, deadline - time.monotonic())))
        if kind is None or msg["type"] == kind:
            return msg


def test_serves_its_page_and_files(served):
    running, _ = served
    status, headers, body = http_get(running, "/")
    assert status == 200 and headers["content-type"].startswith("text/html")
    assert b"viewer.js" in body and "default-src 'self'" in headers["content-security-policy"]
    for name, kind in (("viewer.js", "text/javascript"), ("style.css", "text/css")):
        status, headers, body = http_get(running, f"/static/{name}")
        assert status == 200 and headers["content-type"].startswith(kind) and body
    status, _, body = http_get(running, "/api/scene")
    payload = json.loads(body)
    assert status == 200 and payload["type"] == "scene" and payload["name"] == "ball.py"
    assert payload["shader"].startswith("#version 300 es")


@pytest.mark.parametrize(
    "path",
    [
        "/static/../server.py",
        "/static/..%2fserver.py",
        "/static/%2e%2e/%2e%2e/loader.py",
        "/static/controls.py",
        "/static/",
        "/../../../etc/passwd",
        "/static/../../cli.py",
        "/sdfray/viewer/server.py",
        "/ball.py",
        "/helpers.py",
        "/%2e%2e/%2e%2e/etc/passwd",
        "/static//etc/passwd",
        "/api/../static/viewer.js/../../server.py",
        "/favicon.ico",
    ],
)
def test_anything_else_is_404(served, path):
    running, _ = served
    status, _, body = http_get(running, path)
    assert status == 404, (path, status)
    assert b"import" not in body and b"root:" not in body


def test_foreign_host_header_is_refused(served):
    """DNS rebinding: a page on evil.example resolving to 127.0.0.1 sends Host: evil.example."""
    running, _ = served
    status, _, _ = http_get(running, "/api/scene", host=f"evil.example:{running.port}")
    assert status == 400


@pytest.mark.parametrize("origin", ["http://evil.example", "null", None, "http://127.0.0.1:1"])
def test_websocket_checks_origin(served, origin):
    running, _ = served
    with pytest.raises((InvalidStatus, ConnectionClosed)):
        with ws_connect(running, origin) as ws:
            ws.recv(timeout=RECV)  # a refused socket closes before sending the scene


def test_malformed_messages_are_refused_and_the_server_keeps_going(served):
    running, _ = served
    bad = [
        b"\x00\xff binary",
        "not json",
        "[]",
        '{"type": "shutdown"}',
        '{"no": "type"}',
        "[" * 100000,
        '{"type": "save", "values": {"fog.density": NaN}, "camera": {}}',
        '{"type": "save", "values": {"lights[7].color": [1, 1, 1]}, "camera": {}}',
        "x" * (MAX_MESSAGE + 1),
    ]
    with ws_connect(running) as ws:
        assert recv_json(ws)["type"] == "scene"
        for text in bad:
            ws.send(text)
            reply = recv_json(ws)
            assert reply["type"] in ("rejected", "save_failed"), (text[:30], reply)
        assert "lights[7]" in reply["message"] or "over" in reply["message"]
        ws.send('{"type": "ping"}')
        assert recv_json(ws) == {"type": "pong"}
    # a frame over the transport limit closes that socket only
    with ws_connect(running) as ws:
        recv_json(ws, "scene")
        with pytest.raises(ConnectionClosed):
            ws.send("y" * (8 * MAX_MESSAGE))
            recv_json(ws)
    with ws_connect(running) as ws:
        assert recv_json(ws)["type"] == "scene"
    assert http_get(running, "/")[0] == 200


def test_save_writes_view_json_beside_the_scene(served):
    running, scene = served
    source = scene.read_bytes()
    values = ctl.control_values(ctl.build_controls(running.viewer.scene))
    values["params.radius"] = 1.1
    camera = viewfile.camera_dict(running.viewer.scene.camera)
    with ws_connect(running) as ws:
        recv_json(ws, "scene")
        ws.send(json.dumps({"type": "save", "values": values, "camera": camera, "view": "normals"}))
        reply = recv_json(ws)
        assert reply["type"] == "saved" and reply["name"] == "ball.view.json"
        # an invalid value is refused and the file is left as it was
        before = (scene.parent / "ball.view.json").read_text()
        ws.send(json.dumps({"type": "save", "values": {"fog.density": -1}, "camera": camera}))
        reply = recv_json(ws)
        assert reply["type"] == "save_failed" and "fog.density" in reply["message"]
    out = scene.parent / "ball.view.json"
    assert out.read_text() == before
    doc = json.loads(out.read_text())
    assert doc["schema"] == "sdfray.view" and doc["view"] == "normals"
    assert doc["values"]["params.radius"] == 1.1 and doc["camera"] == camera
    assert scene.read_bytes() == source  # never the .py
    assert not [p.name for p in scene.parent.iterdir() if p.name.startswith(".")]  # no temp


def test_live_reload_error_overlay_and_imported_module(served):
    running, scene = served
    with ws_connect(running) as ws:
        first = recv_json(ws, "scene")
        # an edit of the scene file: a new shader arrives, quickly
        t0 = time.monotonic()
        scene.write_text(SCENE.replace("sr.sphere(", "sr.box(0.2) | sr.sphere("))
        new = recv_json(ws, "scene")
        assert time.monotonic() - t0 < 1.0  # "within a second"
        assert new["version"] == first["version"] + 1 and new["hash"] != first["hash"]
        # a broken edit: an error with file:line, the server stays up
        scene.write_text(SCENE + "oops = undefined_name + 1\n")
        err = recv_json(ws, "error")
        assert err["message"].endswith(
            "ball.py:6: NameError: name 'undefined_name' is not defined"
        ), err["message"]
        assert http_get(running, "/api/scene")[0] == 200  # last good scene
        # a new page meanwhile gets the last good scene and the error
        with ws_connect(running) as other:
            assert recv_json(other)["type"] == "scene"
            assert recv_json(other)["type"] == "error"
        # fixed: the scene comes back
        scene.write_text(SCENE)
        assert recv_json(ws, "scene")["hash"] == first["hash"]
        # the scene's own module is watched and re-imported fresh
        (scene.parent / "helpers.py").write_text('BALL = "#3060c0"\n')
        again = recv_json(ws, "scene")
        colours = {
            tuple(c["value"])
            for c in ctl.iter_controls(again["controls"])
            if c["path"].endswith(".color") and c["path"].startswith("materials")
        }
        assert any(abs(c[2] - 0.5271) < 1e-3 for c in colours), colours
        (scene.parent / "helpers.py").write_text("BALL = \n")
        assert "SyntaxError" in recv_json(ws, "error")["message"]
        (scene.parent / "helpers.py").write_text(HELPERS)
        assert recv_json(ws, "scene")["hash"] == first["hash"]


# ---- the terminal ------------------------------------------------------------------------------


def viewer_lines(caplog, expect: str) -> list[str]:
    """The sdfray.viewer log lines so far, once one of them contains `expect` (the server's
    thread logs a page leaving a moment after the socket closes)."""
    deadline = time.monotonic() + RECV
    while True:
        lines = [r.getMessage() for r in caplog.records if r.name == "sdfray.viewer"]
        if any(expect in line for line in lines) or time.monotonic() > deadline:
            return lines
        time.sleep(0.02)


def test_reloads_errors_and_pages_are_logged_one_line_each(served, caplog):
    caplog.set_level(logging.INFO, logger="sdfray.viewer")
    running, scene = served
    with ws_connect(running) as ws:
        recv_json(ws, "scene")
        scene.write_text(SCENE.replace("sr.sphere(", "sr.box(0.2) | sr.sphere("))
        recv_json(ws, "scene")
        scene.write_text(SCENE + "oops = undefined_name + 1\n")
        recv_json(ws, "error")
    lines = viewer_lines(caplog, "disconnected")
    page = r"page 127\.0\.0\.1:\d+"
    assert len(lines) == 4, lines
    assert re.fullmatch(rf"{page} connected \(1 open\)", lines[0]), lines
    assert lines[1] == "reloaded ball.py (version 2)"
    assert lines[2].endswith("ball.py:6: NameError: name 'undefined_name' is not defined")
    assert re.fullmatch(rf"{page} disconnected \(0 open\)", lines[3]), lines
    assert all(r.exc_info is None for r in caplog.records)  # no tracebacks


def test_sdfray_view_prints_its_log_lines(tmp_path):
    (tmp_path / "helpers.py").write_text(HELPERS)
    scene = tmp_path / "ball.py"
    scene.write_text(SCENE)
    with socket.socket() as s:  # a free port
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, "-m", "sdfray", "view", str(scene), "--port", str(port), "--no-browser"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lines: list[str] = []
    threading.Thread(target=lambda: lines.extend(proc.stderr), daemon=True).start()

    def wait_line(text):
        deadline = time.monotonic() + 60
        while not any(text in line for line in lines):
            assert proc.poll() is None and time.monotonic() < deadline, lines
            time.sleep(0.05)

    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                ws = connect(
                    f"ws://127.0.0.1:{port}/ws",
                    origin=f"http://127.0.0.1:{port}",
                    proxy=None,
                    open_timeout=10,
                )
                break
            except OSError:
                assert proc.poll() is None and time.monotonic() < deadline, lines
                time.sleep(0.1)
        with ws:
            recv_json(ws, "scene")
            wait_line("connected (1 open)")
            scene.write_text(SCENE.replace("sr.sphere(", "sr.box(0.2) | sr.sphere("))
            recv_json(ws, "scene")
            wait_line("reloaded ball.py (version 2)")
        wait_line("disconnected (0 open)")
        assert re.fullmatch(
            r"\d\d:\d\d:\d\d page 127\.0\.0\.1:\d+ connected \(1 open\)\n", lines[0]
        ), lines
    finally:
        proc.terminate()
        proc.wait(10)


def test_a_helper_module_of_another_scene_does_not_stand_in_for_this_ones(tmp_path):
    """Two scenes in one process, each with its own helpers.py: the second sees its own
    module and its edits are watched (a cached module of the same name once hid them)."""
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        other = 'BALL = "#3060c0"\n'
        (tmp_path / name / "helpers.py").write_text(HELPERS if name == "a" else other)
        (tmp_path / name / "ball.py").write_text(SCENE)
    first = Viewer(str(tmp_path / "a" / "ball.py"))
    assert first.load()
    second = Viewer(str(tmp_path / "b" / "ball.py"))  # "a" is not closed: its module stays
    assert second.load()
    assert str((tmp_path / "b" / "helpers.py").resolve()) in second.watched
    colours = {tuple(c["value"]) for c in ctl.iter_controls(second.payload["controls"])
               if c["path"].startswith("materials") and c["path"].endswith(".color")}
    assert any(abs(c[2] - 0.5271) < 1e-3 for c in colours), colours
    first.close()
    second.close()
