"""Frames on Ray: a local Ray of 2 CPUs (slow to start: every Ray test is in this module) renders
the same frames, byte for byte, as a render in this process, and the same film."""

from __future__ import annotations

import pytest

import sdfray as sr
from sdfray.animate import animate

ray = pytest.importorskip("ray")
pytestmark = pytest.mark.slow   # a local Ray takes 20 s and more to start


@pytest.fixture(scope="module")
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _scene():
    ball = sr.sphere(sr.Param("r", sr.Keyframes({0: 0.6, 1: 1.0}, ease="smooth"), 0.2, 2.0))
    return sr.Scene(
        ball.material(color="#cc8040", shininess=lambda t: 8 + 40 * t) | sr.plane(y=-1),
        camera=sr.turntable(period=1),
        lights=[sr.PointLight(position=sr.orbit(radius=4, height=5, period=1))],
        fog=sr.Fog(density=lambda t: 0.02 + 0.05 * t),
    )


def test_ray_frames_and_film_equal_a_local_render_byte_for_byte(local_ray, tmp_path, gl):
    scene = _scene()
    here = animate(scene, tmp_path / "here.mp4", duration=1, fps=10, size=(64, 36))
    lines = []
    there = animate(scene, tmp_path / "ray.mp4", duration=1, fps=10, size=(64, 36), ray=True,
                    workers=2, log=lines.append)
    assert (here.rendered, there.rendered) == (10, 10)
    # two workers, each with its own GL context, each saying which EGL device it used
    assert len(there.workers) == 2 and len(lines) == 2
    assert all("EGL device default" in w for w in there.workers)
    assert len({w.split()[2] for w in there.workers}) == 2   # two processes
    for n in range(10):
        assert (tmp_path / "here.mp4.frames" / f"{n:05d}.png").read_bytes() == \
            (tmp_path / "ray.mp4.frames" / f"{n:05d}.png").read_bytes(), n
    assert (tmp_path / "here.mp4").read_bytes() == (tmp_path / "ray.mp4").read_bytes()


def test_ray_renders_only_the_missing_frames(local_ray, tmp_path):
    scene = _scene()
    out = tmp_path / "f" / "%05d.png"
    first = animate(scene, out, duration=1, fps=8, size=(64, 36), frames=(0, 3))
    rest = animate(scene, out, duration=1, fps=8, size=(64, 36), ray=True, workers=2)
    assert (first.rendered, rest.rendered, rest.reused) == (3, 5, 3)
