"""Helpers shared by the tests (conftest.py keeps the fixtures): image comparison and the folder
failed comparisons write to, the glslang check, and the camera of march.glsl in NumPy."""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

FAILURES = Path(__file__).parent / "_failures"


def unit(v) -> np.ndarray:
    """v / |v| along the last axis, in float64."""
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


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


def glslang_check(path, stage: str | None = None) -> None:
    """Compile a shader file with glslangValidator (Debian: glslang-tools, which `make test`
    installs) and fail the test with its log when the shader is rejected."""
    exe = shutil.which("glslangValidator")
    if exe is None:
        pytest.fail(
            "glslangValidator is required (Debian/Ubuntu: apt-get install glslang-tools; "
            "`make test` installs it)"
        )
    cmd = [exe] + (["-S", stage] if stage else []) + [str(path)]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, f"glslangValidator rejected {path}:\n{res.stdout}{res.stderr}"


class Pinhole:
    """The camera of march.glsl (cameraRay) written out in NumPy, for a width x height image:
    right = forward x up, up' = right x forward; the ray of each pixel (row 0 at the top) and
    the pixel that sees a point."""

    def __init__(self, cam, width: int, height: int):
        self.pos = np.asarray(cam.position, np.float64)
        self.fwd = unit(np.subtract(cam.target, cam.position))
        self.right = unit(np.cross(self.fwd, cam.up))
        self.up = np.cross(self.right, self.fwd)
        self.focal = 1.0 / math.tan(math.radians(cam.fov) / 2.0)
        self.w, self.h = width, height

    def rays(self) -> np.ndarray:
        """(h, w, 3) unit directions; row 0 = top."""
        cols, rows = np.meshgrid(np.arange(self.w), np.arange(self.h))
        fx, fy = cols + 0.5, self.h - rows - 0.5
        ux = (2.0 * fx - self.w) / self.h
        uy = (2.0 * fy - self.h) / self.h
        d = ux[..., None] * self.right + uy[..., None] * self.up + self.focal * self.fwd
        return unit(d)

    def project(self, point) -> tuple[float, float]:
        """(column, row) of a world point, in pixel units (pixel centres at integers)."""
        rel = np.asarray(point, np.float64) - self.pos
        x, y, z = rel @ self.right, rel @ self.up, rel @ self.fwd
        ux, uy = self.focal * x / z, self.focal * y / z
        fx, fy = (ux * self.h + self.w) / 2.0, (uy * self.h + self.h) / 2.0
        return fx - 0.5, self.h - fy - 0.5

    def pixel(self, point) -> tuple[int, int]:
        """(column, row) of the pixel whose square holds the image of a world point."""
        col, row = self.project(point)
        return math.floor(col + 0.5), math.floor(row + 0.5)


def run_cli(argv, capsys):
    """sdfray.cli.main(argv) -> (exit code, stdout, stderr); argparse's exits count as exit
    codes."""
    from sdfray import cli

    try:
        code = cli.main(argv)
    except SystemExit as e:
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err: str) -> str:
    """The one line a user mistake prints (no traceback), or a failed test."""
    lines = err.splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{err}"
    assert "Traceback" not in err
    return lines[0]


def assert_picture(name: str, got: np.ndarray, reference: np.ndarray, min_psnr: float,
                   source: str = "browser") -> float:
    """got (from source) against the headless reference: at least min_psnr, both saved under
    tests/_failures when not. Returns the PSNR (printed, for the log)."""
    value = psnr(got, reference)
    print(f"PSNR {source} vs headless [{name}]: {value:.2f} dB")
    if value < min_psnr:
        save_failure(f"{source}_{name}", **{source: got, "headless": reference})
    assert value >= min_psnr, f"{name}: {value:.2f} dB < {min_psnr} dB"
    return value
