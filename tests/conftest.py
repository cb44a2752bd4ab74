"""Test fixtures: one GL context for the whole session (per xdist worker), checked for GL
errors around every test that uses it; a folder for images written when a comparison fails."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

FAILURES = Path(__file__).parent / "_failures"


def pytest_addoption(parser):
    parser.addoption(
        "--regen-golden",
        action="store_true",
        default=False,
        help="rewrite the stored images in tests/golden/ instead of comparing",
    )


@pytest.fixture(scope="session")
def gl_renderer():
    from sdfray.render.gl import GLRenderer

    return GLRenderer.shared()


@pytest.fixture
def gl(gl_renderer):
    """The shared GLRenderer; fails the test if it leaves a GL error behind."""
    gl_renderer.ctx.error  # clear any earlier error  # noqa: B018
    yield gl_renderer
    err = gl_renderer.ctx.error
    assert err == "GL_NO_ERROR", f"GL error after test: {err}"


def glslang_check(path, stage: str | None = None) -> None:
    """Compile a shader file with glslangValidator (Debian: glslang-tools, which `make test`
    installs) and fail the test with its log when the shader is rejected."""
    import shutil
    import subprocess

    exe = shutil.which("glslangValidator")
    if exe is None:
        pytest.fail(
            "glslangValidator is required (Debian/Ubuntu: apt-get install glslang-tools; "
            "`make test` installs it)"
        )
    cmd = [exe] + (["-S", stage] if stage else []) + [str(path)]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, f"glslangValidator rejected {path}:\n{res.stdout}{res.stderr}"


def psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else 10.0 * np.log10(255.0**2 / mse)


def save_failure(name: str, **images: np.ndarray) -> Path:
    """Write the images of a failed comparison (and their difference) next to the report."""
    from sdfray.render.image import write_png

    FAILURES.mkdir(exist_ok=True)
    arrays = list(images.values())
    for label, img in images.items():
        write_png(FAILURES / f"{name}.{label}.png", img)
    if len(arrays) == 2:
        diff = np.abs(arrays[0].astype(np.int16) - arrays[1].astype(np.int16))
        write_png(FAILURES / f"{name}.diff.png", np.clip(diff * 8, 0, 255).astype(np.uint8))
    return FAILURES
