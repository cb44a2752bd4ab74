"""Golden image of the built-in default scene, compared with a tolerance (PSNR >= 40 dB, so
drivers may differ by rounding but not by a feature). `pytest --regen-golden` rewrites it;
check the new image by eye before committing it. A failure writes the images and their
difference to tests/_failures/."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _util import psnr, save_failure

from sdfray.default_scene import default_scene
from sdfray.render.image import read_png, write_png

GOLDEN = Path(__file__).parent / "golden"
SIZE = (320, 180)
MIN_PSNR = 40.0


def test_default_scene_matches_its_golden_image(gl, request):
    path = GOLDEN / "default_scene.png"
    image = default_scene().render(*SIZE)
    if request.config.getoption("--regen-golden"):
        GOLDEN.mkdir(exist_ok=True)
        write_png(path, image)
        pytest.skip(f"rewrote {path.name} on {gl.info['renderer']}")
    assert path.exists(), f"no golden image {path}: run pytest --regen-golden"
    golden = read_png(path)
    assert golden.shape == image.shape == (SIZE[1], SIZE[0], 3)
    score = psnr(image, golden)
    if score < MIN_PSNR:
        folder = save_failure("golden_default_scene", golden=golden, rendered=image)
        pytest.fail(
            f"default scene vs {path.name}: PSNR {score:.1f} dB < {MIN_PSNR} dB "
            f"(images in {folder})"
        )


def test_the_comparison_can_fail(gl):
    """The tolerance separates rounding from a feature: the default scene without its soft
    shadows, fog or diffuse light is far below the threshold against the golden image.
    (AO is not in the list: it scales only the dim ambient term, so it moves this image by
    less than the tolerance.)"""
    golden = read_png(GOLDEN / "default_scene.png")
    for toggle in ("shadows", "fog", "diffuse"):
        scene = default_scene()
        setattr(scene.shading, toggle, False)
        assert psnr(scene.render(*SIZE), golden) < MIN_PSNR - 5, toggle
    one_lsb = np.clip(golden.astype(int) + 1, 0, 255).astype(np.uint8)
    assert psnr(one_lsb, golden) > MIN_PSNR  # off by one everywhere: fine
