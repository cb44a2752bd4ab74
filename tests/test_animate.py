"""Time and animation: animated values in the scene model, Scene.at, the frame folder (resume,
invalidation, determinism), the encoders (MP4 decoded against stills), the CLI's errors, the
Shadertoy export of animations and no recompile per frame. Frames are tiny (64x36)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import sdfray as sr
from sdfray import codegen
from sdfray.animate import animate, frame_time
from sdfray.animate.frames import LOG, FrameStore
from sdfray.scene.animation import EASES, Keyframes, collect
from tests._util import one_line_error, psnr, run_cli, save_failure

SIZE = (64, 36)


def moving_scene(fail_at=None):
    """A sphere whose radius breathes (a Param), a light that orbits, shininess and fog that
    change with time, a camera on a keyframed path."""
    def fog(t):
        if fail_at is not None and t >= fail_at:
            raise ValueError("no fog after this")
        return 0.02 + 0.05 * t

    ball = sr.sphere(sr.Param("r", sr.Keyframes({0: 0.6, 1: 1.0}, ease="smooth"), 0.2, 2.0))
    return sr.Scene(
        ball.material(color="#cc8040", shininess=lambda t: 8 + 40 * t) | sr.plane(y=-1),
        camera=sr.camera_path({0: ((0, 1, 6), (0, 0, 0)), 1: ((1, 1.5, 5.5), (0, 0.2, 0))}),
        lights=[sr.PointLight(position=sr.orbit(radius=4, height=5, period=1))],
        fog=sr.Fog(density=fog),
    )


# ---- the scene model ------------------------------------------------------------------------

def test_keyframes_hold_before_and_after_and_ease_between():
    k = Keyframes({0: 0.0, 2: 1.0, 3: 5.0}, ease="smooth")
    assert k(-1) == 0.0 and k(0) == 0.0 and k(2) == 1.0 and k(3) == 5.0 and k(10) == 5.0
    assert k(1) == pytest.approx(0.5)            # smoothstep is symmetric about the middle
    assert k(0.5) == pytest.approx(0.15625)      # 3x^2 - 2x^3 at x = 1/4
    assert k.duration == 3.0
    for ease, f in EASES.items():
        kf = Keyframes({1: 10.0, 3: 20.0}, ease=ease)
        assert kf(2.0) == pytest.approx(10.0 + 10.0 * f(0.5)), ease
    v = Keyframes({0: (0, 0, 0), 1: (2, 4, 6)})
    assert v(0.25) == pytest.approx((0.5, 1.0, 1.5))
    assert Keyframes({0: "#000000", 1: "#ffffff"})(1) == pytest.approx((1.0, 1.0, 1.0))
    assert Keyframes({0: 0.0, 1: 1.0}, loop=True)(1.25) == pytest.approx(0.25)


def test_bad_keyframes_say_what_is_wrong():
    with pytest.raises(sr.SceneError, match="unknown ease 'wobble'"):
        Keyframes({0: 1.0}, ease="wobble")
    with pytest.raises(sr.SceneError, match="same kind of value"):
        Keyframes({0: 1.0, 1: (1, 2, 3)})
    with pytest.raises(sr.SceneError, match="at least one key"):
        Keyframes({})


def test_orbit_turntable_and_camera_path():
    o = sr.orbit(center=(1, 0, 0), radius=2, height=3, period=4)
    assert o(0) == pytest.approx((1, 3, 2)) and o(1) == pytest.approx((3, 3, 0), abs=1e-12)
    assert o(4) == pytest.approx(o(0))
    cam = sr.turntable(sr.Camera(position=(3, 2, 4), target=(0, 1, 0)), period=10)
    s = sr.Scene(sr.sphere(1), camera=cam)
    assert s.camera.position == pytest.approx((3, 2, 4))    # it starts where the camera stood
    assert s.at(5).camera.position == pytest.approx((-3, 2, -4))   # half a turn later
    assert s.at(5).camera.target == (0, 1, 0)
    path = sr.Scene(sr.sphere(1), camera=sr.camera_path(
        {0: ((0, 1, 6), (0, 0, 0)), 2: ((6, 1, 0), (0, 1, 0))}, ease="linear"))
    assert path.at(1).camera.position == pytest.approx((3, 1, 3))
    assert path.at(1).camera.target == pytest.approx((0, 0.5, 0))


def test_every_kind_of_value_can_move_and_at_leaves_the_scene_as_it_was():
    s = moving_scene()
    assert set(s.animations) == {"camera.position", "camera.target", "lights[0].position",
                                 "fog.density", "params.r", "materials[1].shininess"}
    a = s.at(0.5)
    assert a.time == 0.5 and s.time == 0.0
    assert a.lights[0].position == pytest.approx((0.0, 5.0, -4.0), abs=1e-9)   # half a turn
    assert a.fog.density == pytest.approx(0.045) and s.fog.density == pytest.approx(0.02)
    assert a.param_values["r"] == pytest.approx(0.8) and s.param_values["r"] == 0.6
    assert a.materials()[1].shininess == pytest.approx(28.0)
    assert s.materials()[1].shininess == pytest.approx(8.0)
    assert sr.Scene(sr.sphere(1), ambient=lambda t: (t, t, t)).at(0.25).ambient == (0.25,) * 3
    # a vector with one moving component; shading settings move too
    s2 = sr.Scene(sr.sphere(1), lights=[sr.PointLight(position=(lambda t: t, 5, 2))],
                  shading=sr.Shading(ao_strength=sr.Keyframes({0: 1, 1: 3})))
    assert s2.at(0.5).lights[0].position == (0.5, 5.0, 2.0)
    assert s2.at(0.5).shading.ao_strength == 2.0


def test_a_background_that_follows_the_fog_colour_moves_with_it():
    s = sr.Scene(sr.sphere(1), fog=sr.Fog(0.1, color=sr.Keyframes({0: (0, 0, 0), 1: (1, 1, 1)})))
    assert s.at(1).background == (1.0, 1.0, 1.0)


def test_set_pins_an_animated_value():
    s = moving_scene()
    s.set("fog.density", 0.2)
    s.set("params.r", 0.5)
    assert s.at(1).fog.density == 0.2 and s.at(1).param_values["r"] == 0.5
    assert s.at(0.25).lights[0].position != s.at(0).lights[0].position   # still moving


def test_a_value_that_fails_at_some_time_names_the_time_and_the_setting():
    s = moving_scene(fail_at=1.3)
    s.at(1.2)
    with pytest.raises(sr.SceneError) as e:
        s.at(1.3)
    msg = str(e.value)
    assert "fog.density" in msg and "t=1.3 s" in msg and "ValueError: no fog after this" in msg
    assert "test_animate.py:" in msg   # the line of the user's function


def test_a_function_inside_the_shape_tree_must_be_a_param():
    with pytest.raises(sr.SceneError, match="sphere.radius: a value that moves with time must "
                                            "be a Param here"):
        sr.sphere(lambda t: 1.0)


def test_time_is_a_declared_setting_and_its_uniform():
    s = moving_scene()
    compiled = codegen.compile_sdf(s.sdf)
    assert codegen.scene_uniforms(s.at(0.75), compiled, 4, 4)["u_time"] == 0.75
    assert "uniform float u_time;  // time:" in codegen.library_source("settings")
    s.set("time", 0.5)
    assert s.lights[0].position == pytest.approx(s.at(0.5).lights[0].position)
    with pytest.raises(sr.SceneError, match="time"):
        collect(sr.Scene(sr.sphere(1), time=lambda t: t))


# ---- rendering: one program, uniforms per frame ------------------------------------------------

def test_frames_upload_uniforms_and_never_recompile(gl, tmp_path):
    s = moving_scene()
    animate(s, tmp_path / "warm" / "%05d.png", duration=0.1, fps=10, size=SIZE)
    before = gl.compile_count
    r = animate(s, tmp_path / "f" / "%05d.png", duration=1, fps=8, size=SIZE)
    assert r.rendered == 8
    assert gl.compile_count == before   # eight frames, every value moving: no compile
    frames = [np.asarray(FrameStore(tmp_path / "f").read(n)) for n in range(8)]
    assert all(not np.array_equal(a, b) for a, b in zip(frames, frames[1:]))


def test_a_frame_equals_the_still_at_its_time(gl, tmp_path):
    s = moving_scene()
    animate(s, tmp_path / "f" / "%05d.png", duration=1, fps=4, size=SIZE)
    store = FrameStore(tmp_path / "f")
    for n in range(4):
        still = s.at(frame_time(n, 4)).render(*SIZE)
        assert np.array_equal(store.read(n), still), n


def _decode(path):
    import av

    with av.open(str(path)) as c:
        return [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]


def _through_yuv420p(image):
    """What the still becomes in a yuv420p film without any compression loss."""
    import av

    frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(image), format="rgb24")
    return frame.reformat(format="yuv420p").reformat(format="rgb24").to_ndarray()


def test_mp4_frames_match_stills_at_their_time(gl, tmp_path):
    s = moving_scene()
    out = tmp_path / "film.mp4"
    r = animate(s, out, duration=1, fps=6, size=SIZE)
    assert r.output == out and r.written == 6
    decoded = _decode(out)
    assert len(decoded) == 6
    for n, frame in enumerate(decoded):
        still = _through_yuv420p(s.at(frame_time(n, 6)).render(*SIZE))
        value = psnr(frame, still)
        if value < 40:
            save_failure(f"animate-mp4-{n}", film=frame, still=still)
        assert value >= 40, (n, value)


def test_webm_gif_and_png_sequence(gl, tmp_path):
    from PIL import Image

    s = moving_scene()
    animate(s, tmp_path / "a.webm", duration=0.5, fps=8, size=SIZE)
    assert len(_decode(tmp_path / "a.webm")) == 4
    animate(s, tmp_path / "a.gif", duration=0.5, fps=8, size=SIZE)
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 4 and im.info["loop"] == 0
        assert im.info["duration"] in (120, 130)   # 125 ms, stored in centiseconds
    r = animate(s, tmp_path / "seq" / "f%03d.png", duration=0.5, fps=8, size=SIZE)
    assert sorted(p.name for p in (tmp_path / "seq").glob("f*.png")) == \
        ["f000.png", "f001.png", "f002.png", "f003.png"]
    assert r.output == tmp_path / "seq" / "f%03d.png" and r.frame_dir == tmp_path / "seq"


# ---- resumable and deterministic ----------------------------------------------------------------

def test_rerun_reuses_frames_and_a_changed_key_renders_only_what_it_changes(gl, tmp_path):
    def scene(last):
        return sr.Scene(sr.sphere(1) | sr.plane(y=-1), lights=[sr.PointLight(
            intensity=sr.Keyframes({0: 1.0, 1: 1.0, 2: last}))])

    out = tmp_path / "f" / "%05d.png"
    assert animate(scene(0.5), out, duration=2, fps=4, size=SIZE).rendered == 8
    again = animate(scene(0.5), out, duration=2, fps=4, size=SIZE)
    assert (again.rendered, again.reused) == (0, 8)
    (tmp_path / "f" / "00003.png").write_bytes(b"")   # emptied (a disk full, a sync tool)
    cut = tmp_path / "f" / "00005.png"
    cut.write_bytes(cut.read_bytes()[:-20])           # cut off
    mended = animate(scene(0.5), out, duration=2, fps=4, size=SIZE)
    assert (mended.rendered, mended.reused) == (2, 6)
    changed = animate(scene(0.2), out, duration=2, fps=4, size=SIZE)
    assert (changed.rendered, changed.reused) == (3, 5)   # t = 1.25, 1.5, 1.75 changed
    bigger = animate(scene(0.2), out, duration=2, fps=4, size=(32, 18))
    assert bigger.rendered == 8   # another size: every frame


def test_the_same_frame_is_the_same_bytes(gl, tmp_path):
    s = moving_scene()
    for name in ("a", "b"):
        animate(s, tmp_path / name / "%05d.png", duration=0.5, fps=6, size=SIZE)
    for n in range(3):
        assert (tmp_path / "a" / f"{n:05d}.png").read_bytes() == \
            (tmp_path / "b" / f"{n:05d}.png").read_bytes()


SLOW_SCENE = """\
import time
import sdfray as sr

def fog(t):
    time.sleep(0.25)   # a slow frame, so that a kill lands halfway: frames wait in memory
    # while the frame writer's Python starts, so a fast render would be done before it
    return 0.02 + 0.05 * t

scene = sr.Scene(sr.sphere(1) | sr.plane(y=-1), fog=sr.Fog(density=fog),
                 lights=[sr.PointLight(position=sr.orbit(radius=4, height=5, period=1))])
"""


def _sdfray(*argv, **kw):
    # Ctrl-C as a terminal gives it: a test process may have inherited SIGINT ignored (as a
    # background job does), and a child would then ignore it too
    return subprocess.Popen([sys.executable, "-m", "sdfray", *argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL), **kw)


def _wait_for_frames(log: Path, count: int, proc, timeout=120.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if log.exists() and len(log.read_text().splitlines()) >= count:
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)
    pytest.fail("the frames did not come")


def _children(pid: int) -> list[int]:
    return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


def _wait_gone(pid: int, timeout: float = 60) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except FileNotFoundError:
            return
        if state == "Z":
            return
        time.sleep(0.05)
    pytest.fail(f"process {pid} did not stop")


def test_killed_halfway_then_rerun_renders_only_the_missing_frames(tmp_path):
    scene = tmp_path / "slow.py"
    scene.write_text(SLOW_SCENE)
    args = [str(scene), "--duration", "1", "--fps", "12", "--size", "64x36"]
    film = tmp_path / "a.mp4"
    proc = _sdfray("animate", *args, "-o", str(film))
    _wait_for_frames(tmp_path / "a.mp4.frames" / LOG, 5, proc)
    sinks = _children(proc.pid)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    for pid in sinks:   # the frame writer stores the frames it was handed, then leaves
        _wait_gone(pid)
    done = len((tmp_path / "a.mp4.frames" / LOG).read_text().splitlines())
    assert 5 <= done < 12 and not film.exists()
    resumed = _sdfray("animate", *args, "-o", str(film))
    out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    assert f"{12 - done} rendered" in out and f"{done} from" in out
    whole = _sdfray("animate", *args, "-o", str(tmp_path / "b.mp4"))
    out, err = whole.communicate(timeout=300)
    assert whole.returncode == 0 and "12 rendered" in out, err
    for n in range(12):
        assert (tmp_path / "a.mp4.frames" / f"{n:05d}.png").read_bytes() == \
            (tmp_path / "b.mp4.frames" / f"{n:05d}.png").read_bytes(), n
    assert film.read_bytes() == (tmp_path / "b.mp4").read_bytes()


def test_ctrl_c_leaves_a_playable_film_of_the_frames_done(tmp_path):
    scene = tmp_path / "slow.py"
    scene.write_text(SLOW_SCENE)
    film = tmp_path / "a.mp4"
    proc = _sdfray("animate", str(scene), "--duration", "2", "--fps", "12", "--size", "64x36",
                   "-o", str(film))
    _wait_for_frames(tmp_path / "a.mp4.frames" / LOG, 4, proc)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.count("interrupted") == 1 and "Traceback" not in err, err
    assert "written; run the same command again to go on" in err
    frames = _decode(film)
    assert 4 <= len(frames) < 24
    assert len(frames) == len((tmp_path / "a.mp4.frames" / LOG).read_text().splitlines())


# ---- the frame writer: storing and encoding in a process of its own ---------------------------

def _sink(tmp_path, output, **kw):
    from sdfray.animate.sink import FrameSink

    return FrameSink(tmp_path / "f", "%05d.png", ("video", str(output), 64, 36, 12.0, "medium",
                                                  None), 64, 36, **kw)


def test_the_frame_writer_stores_and_encodes_every_frame_in_order_in_its_own_process(tmp_path):
    from sdfray.animate.sink import QUEUE_FRAMES

    rng = np.random.default_rng(1)
    frames = [rng.integers(0, 256, (36, 64, 3), dtype=np.uint8) for _ in range(3 * QUEUE_FRAMES)]
    encoded = []
    sink = _sink(tmp_path, tmp_path / "a.mp4", encoded=encoded.append)
    assert sink.proc.pid != os.getpid()
    for n, f in enumerate(frames):   # more frames than slots: each slot is used again
        sink.put(n, f"key{n}", f)
        f[...] = 0   # the caller's buffer is its own again once put returns
    # the child's Python is still starting: the frames without a slot wait, copied, in order
    assert len(sink.backlog) == len(frames) - QUEUE_FRAMES
    out, count = sink.finish()
    assert out == tmp_path / "a.mp4" and count == len(frames)
    assert encoded == list(range(len(frames)))
    store = FrameStore(tmp_path / "f")
    rng = np.random.default_rng(1)
    for n in range(len(frames)):
        f = rng.integers(0, 256, (36, 64, 3), dtype=np.uint8)
        assert store.has(n, f"key{n}") and np.array_equal(store.read(n), f), n
    assert len(_decode(out)) == len(frames)
    assert sink.proc.poll() == 0


def test_a_frame_read_back_into_the_writers_memory_is_stored_as_it_was(tmp_path):
    rng = np.random.default_rng(2)
    sink = _sink(tmp_path, tmp_path / "a.mp4")
    frames = []
    for n in range(6):
        into = sink.buffer()   # a slot while one is free, then None (memory of the caller's)
        rgba = rng.integers(0, 256, (36, 64, 4), dtype=np.uint8)
        if into is not None:
            into[...] = rgba
            rgba = into
        frames.append(rgba[:, :, :3].copy())
        sink.put(n, f"key{n}", rgba[:, :, :3])
    out, count = sink.finish()
    assert count == 6
    store = FrameStore(tmp_path / "f")
    for n, f in enumerate(frames):
        assert np.array_equal(store.read(n), f), n


def test_a_frame_writer_that_cannot_write_says_why_and_leaves_nothing(tmp_path):
    sink = _sink(tmp_path, tmp_path / "missing" / "a.mp4")
    frame = np.zeros((36, 64, 3), np.uint8)
    with pytest.raises(OSError):
        for n in range(50):
            sink.put(n, "k", frame)
        sink.finish()
    sink.abort()
    assert not (tmp_path / "missing").exists()


def test_the_frame_writer_keeps_its_frames_and_drops_the_film_when_its_parent_dies(tmp_path):
    script = textwrap.dedent(f"""
        import os, signal, sys
        import numpy as np
        sys.path.insert(0, {str(Path(__file__).resolve().parents[1])!r})
        from tests.test_animate import _sink
        from pathlib import Path
        sink = _sink(Path({str(tmp_path)!r}), Path({str(tmp_path / "a.mp4")!r}))
        for n in range(3):
            sink.put(n, f"key{{n}}", np.full((36, 64, 3), 60 * n, np.uint8))
        print(sink.proc.pid, flush=True)
        os.kill(os.getpid(), signal.SIGKILL)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    _wait_gone(int(proc.stdout.split()[0]))
    assert len((tmp_path / "f" / LOG).read_text().splitlines()) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]   # no film, no partial film


# ---- the command line ---------------------------------------------------------------------------

@pytest.mark.parametrize("argv, words", [
    (["--size", "65x36", "-o", "x.mp4"], ["--size", "even", "66x36"]),
    (["--size", "64x36", "-o", "x.avi"], ["x.avi", "unknown video format '.avi'"]),
    (["--size", "64x36", "--duration", "-1", "-o", "x.mp4"], ["--duration", "positive"]),
    (["--size", "64x36", "--fps", "0", "-o", "x.mp4"], ["--fps"]),
    (["--size", "64x36", "--frames", "5:2", "-o", "x.mp4"], ["--frames", "A < B"]),
    (["--size", "64x36", "--workers", "2", "-o", "x.mp4"], ["--ray"]),
    (["--size", "64x36", "--frames", "-3:5", "-o", "x.mp4"], ["--frames", "got -3:5"]),
    # the encoder's options, checked before a frame renders (FFmpeg refuses them at the end)
    (["--size", "64x36", "--encoder-preset", "fastest", "-o", "x.mp4"],
     ["--encoder-preset", "'fastest'", "veryslow"]),
    (["--size", "64x36", "--encoder-preset", "fast", "-o", "x.webm"],
     ["--encoder-preset", ".mp4 only"]),
    (["--size", "64x36", "--crf", "64", "-o", "x.webm"], ["--crf", "0 (lossless) to 63"]),
    (["--size", "64x36", "--crf", "-5", "-o", "x.mp4"], ["--crf", "to 51, got -5"]),
    (["--size", "64x36", "--crf", "20", "-o", "x.gif"], ["--crf", ".mp4 and .webm only"]),
    (["--size", "64x36", "-o", "x%%d.png"], ["one %d"]),
])
def test_bad_requests_get_one_line_and_status_2(tmp_path, capsys, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(["animate", "--duration", "1", *argv], capsys)
    line = one_line_error(err)
    assert code == 2
    for w in words:
        assert w in line, line
    assert not list(tmp_path.glob("x.*")) and not list(tmp_path.glob("*.frames"))


def test_a_function_failing_at_1_3_s_names_the_frame_and_keeps_the_frames_done(
        tmp_path, capsys, monkeypatch):
    scene = tmp_path / "scene.py"
    scene.write_text(textwrap.dedent("""\
        import sdfray as sr

        def density(t):
            if t >= 1.3:
                raise ValueError("the fog ran out")
            return 0.05

        scene = sr.Scene(sr.sphere(1) | sr.plane(y=-1), fog=sr.Fog(density=density))
        """))
    monkeypatch.chdir(tmp_path)
    (tmp_path / "film.mp4").write_bytes(b"an older film")
    code, _, err = run_cli(["animate", str(scene), "--duration", "2", "--fps", "30", "--size",
                            "64x36", "-o", "film.mp4"], capsys)
    line = one_line_error(err)
    assert code == 2
    assert line.startswith("sdfray: frame 39 (t=1.3 s): ")
    assert "scene.py:5: fog.density" in line and "ValueError: the fog ran out" in line
    kept = sorted((tmp_path / "film.mp4.frames").glob("*.png"))
    assert len(kept) == 39 and kept[-1].name == "00038.png"
    assert (tmp_path / "film.mp4").read_bytes() == b"an older film"   # not replaced


def test_a_still_scene_needs_a_duration(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(["animate", "--size", "64x36", "-o", "x.gif"], capsys)
    assert code == 2
    assert one_line_error(err).startswith("sdfray: --duration: nothing in the scene moves")


def test_animate_takes_the_shading_preset_as_render_does(tmp_path, capsys, monkeypatch, gl):
    from sdfray.loader import load_scene

    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(["animate", "--preset", "chapter", "--duration", "0.1", "--fps", "10",
                            "--size", "64x36", "-o", "f/%05d.png"], capsys)
    assert code == 0, err
    still = load_scene(None)
    still.shading.use_preset("chapter")
    frame = np.asarray(Image.open(tmp_path / "f" / "00000.png").convert("RGB"))
    assert np.array_equal(frame, still.at(0).render(64, 36))


def test_cli_animate_writes_and_says_so(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    scene = tmp_path / "s.py"
    scene.write_text("import sdfray as sr\nscene = sr.Scene(sr.sphere(1) | sr.plane(y=-1), "
                     "camera=sr.turntable(period=2))\n")
    code, out, err = run_cli(["animate", str(scene), "-o", "t.gif", "--fps", "5", "--size",
                              "64x36", "--frames", "2:6"], capsys)
    assert code == 0, err
    assert out.startswith("wrote t.gif (4 frames, 4 rendered")
    assert sorted(p.name for p in (tmp_path / "t.gif.frames").glob("*.png")) == \
        [f"{n:05d}.png" for n in range(2, 6)]


# ---- exports -----------------------------------------------------------------------------------

def test_keyframe_and_orbit_glsl_equal_python(gl):
    """The GLSL expressions the Shadertoy export writes, evaluated by the GPU."""
    anims = [Keyframes({0: 0.0, 2: 1.0, 3: -4.0}, ease=e) for e in EASES] + [
        Keyframes({0.5: (0, 1, 2), 1.5: (2, 0, 1)}, ease="smooth"),
        sr.orbit(center=(1, 0, -1), radius=3, height=2, period=5, start=30),
        Keyframes({0: 0.0, 1: 1.0}, loop=True)]
    times = [-0.5, 0.0, 0.3, 0.5, 1.0, 1.7, 2.0, 2.5, 3.0, 4.2]
    pad = [", 0.0" * (3 if isinstance(a(0), float) else 1) for a in anims]
    lines = "\n".join(f"    out_v[{i}] = vec4({a.glsl('t')}{pad[i]});"
                      for i, a in enumerate(anims))
    src = textwrap.dedent(f"""\
        #version 430
        layout(local_size_x = 1) in;
        layout(std430, binding = 0) buffer Out {{ vec4 out_v[]; }};
        uniform float t;
        void main() {{
        {lines}
        }}
        """)
    prog = gl.ctx.compute_shader(src)
    buf = gl.ctx.buffer(reserve=16 * len(anims))
    buf.bind_to_storage_buffer(0)
    for t in times:
        prog["t"].value = t
        prog.run(1)
        got = np.frombuffer(buf.read(), np.float32).reshape(-1, 4)
        for i, a in enumerate(anims):
            want = np.atleast_1d(np.asarray(a(t), np.float64))
            assert got[i, : len(want)] == pytest.approx(want, abs=2e-5), (i, t)
    buf.release()


def test_shadertoy_export_runs_animations_on_itime(tmp_path):
    from sdfray.export import shadertoy_source
    from tests._util import glslang_check

    s = moving_scene()
    st = shadertoy_source(s)
    assert "u_time = mod(iTime, 1.0);" in st   # the scene's length: 1 s, looping
    assert "smoothstep(" in st          # the Param's keyframes, as code
    assert "sin(0.0 + 6.28318531 * u_time)" in st   # the light's orbit, as code
    assert "baked" in st                # the Python functions, baked into keyframes
    path = tmp_path / "st.frag"
    # (the precision of isampler2D: the library's instance search declares one)
    path.write_text("#version 300 es\nprecision highp float;\nprecision highp int;\n"
                    "precision highp isampler2D;\n"
                    "uniform vec3 iResolution; uniform float iTime; uniform vec4 iMouse;\n"
                    "out vec4 outColor;\n" + st +
                    "void main() { mainImage(outColor, gl_FragCoord.xy); }\n")
    glslang_check(path)


# ---- the viewer ----------------------------------------------------------------------------------

VIEWER_SCENE = """\
import sdfray as sr

def fog(t):
    return 0.02 + 0.1 * t

scene = sr.Scene(
    sr.sphere(sr.Param("r", sr.Keyframes({0: 0.6, 1: 1.0}, ease="smooth"), 0.2, 2.0))
    .material(color="#cc8040") | sr.plane(y=-1),
    lights=[sr.PointLight(position=sr.orbit(radius=4, height=5, period=2))],
    fog=sr.Fog(density=fog),
)
"""


def test_viewer_plays_keyframes_and_orbits_in_the_page_and_functions_from_the_server(
        browser, tmp_path):
    from sdfray.loader import load_scene
    from sdfray.viewer.server import Viewer, start_in_thread

    path = tmp_path / "moving.py"
    path.write_text(VIEWER_SCENE)
    running = start_in_thread(Viewer(str(path)))
    context = browser.new_context(viewport={"width": 1000, "height": 700})
    try:
        page = context.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(running.url + "#size=160x90")
        page.wait_for_function("() => window.sdfray && window.sdfray.frames > 0", timeout=60_000)
        assert page.locator("details[data-section=time]").get_attribute("open") is not None
        page.evaluate("window.sdfray.setValue('time', 0.75)")
        # the fog is a Python function: its value comes back from the server
        page.wait_for_function(
            "() => Math.abs(window.sdfray.uniforms().u_fogDensity - 0.095) < 1e-6",
            timeout=30_000)
        u = page.evaluate("window.sdfray.uniforms()")
        want = load_scene(str(path)).at(0.75)
        assert u["u_time"] == pytest.approx(0.75)
        assert u["u_lightPos"][0][:3] == pytest.approx(list(want.lights[0].position), abs=1e-6)
        assert u["prm_r"] == pytest.approx(want.param_values["r"], abs=1e-9)
        # play: the clock runs and the frames follow it
        page.click("#time-play")
        page.wait_for_function("() => window.sdfray.state().values.time > 0.9 || "
                               "window.sdfray.state().values.time < 0.7", timeout=30_000)
        assert page.locator("#time-play").text_content() == "pause"
        page.click("#time-play")
        assert not errors, errors
    finally:
        context.close()
        running.stop()


def test_an_animated_material_set_deep_in_the_tree_moves():
    """Scene.set with a function on a material of a nested union (the specular example)."""
    balls = sr.union(*[sr.sphere(0.5).translate(x=i).material(shininess=4.0 * 4 ** i)
                       for i in range(3)])
    s = sr.Scene(balls)
    s.set("materials[2].shininess", lambda t: 16.0 * (1 + t))
    assert s.at(1).materials()[2].shininess == 32.0 and s.materials()[2].shininess == 16.0
    assert [m.shininess for m in s.at(1).materials()][1:] == [4.0, 32.0, 64.0]


@pytest.mark.slow   # the instance search is slow on llvmpipe
def test_moving_instances_place_their_copies_anew_each_frame_without_a_compile(gl, tmp_path):
    rng = np.random.default_rng(0)
    base = rng.uniform(-2, 2, (33, 3)) * (1, 0, 1) + (0, 0.6, 0)   # 33: data, not inline
    size = (32, 18)

    def arrays(t):
        return {"positions": base + [0.0, 0.4 * t, 0.0], "scales": np.full(33, 1 + t)}

    s = sr.Scene(sr.moving_instances(sr.sphere(0.3), arrays, colors=(0.8, 0.3, 0.2))
                 | sr.plane(y=0), camera=sr.Camera(position=(0, 3, 6)))
    assert list(s.animations) == ["instances[0]"]
    animate(s, tmp_path / "warm" / "%05d.png", duration=0.1, fps=10, size=size)
    before = gl.compile_count
    r = animate(s, tmp_path / "f" / "%05d.png", duration=0.75, fps=4, size=size)
    assert r.rendered == 3 and gl.compile_count == before
    store = FrameStore(tmp_path / "f")
    frames = [store.read(n) for n in range(3)]
    assert all(not np.array_equal(a, b) for a, b in zip(frames, frames[1:]))
    assert np.array_equal(frames[2], s.at(frame_time(2, 4)).render(*size))
    again = animate(s, tmp_path / "f" / "%05d.png", duration=0.75, fps=4, size=size)
    assert (again.rendered, again.reused) == (0, 3)


def test_a_renderer_on_an_egl_device_by_index_draws_the_same_frame(gl):
    """What a GPU worker of Ray does (device = its GPU's index), on the devices EGL lists here."""
    from sdfray.animate import FrameRenderer
    from sdfray.render.gl import GLUnavailable

    s = moving_scene()
    compiled = codegen.compile_sdf(s.sdf)
    by_index = FrameRenderer(s, compiled, *SIZE, fps=4, device_index=0)
    assert by_index.gl is not gl and by_index.gl.device_index == 0
    assert np.array_equal(by_index.render(2), s.at(0.5).render(*SIZE))
    with pytest.raises(GLUnavailable, match="device index 99"):
        FrameRenderer(s, compiled, *SIZE, device_index=99)
