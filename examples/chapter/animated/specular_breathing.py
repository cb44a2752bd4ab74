"""The specular demo, animated: each ball's shininess breathes, from a quarter of its value to
four times it and back, every 4 seconds.

As the exponent falls the highlight spreads into a broad satin sheen; as it rises the sheen
gathers into a hard spark. The balls keep their order (4, 16, 64 and 256 at rest) so the
left one is always the broadest. Each shininess is a Python function of t: uploaded as the
material uniform every frame, never recompiled.

    sdfray animate examples/chapter/animated/specular_breathing.py -o specular.gif --duration 4 \\
        --size 288x120 --fps 12
"""

import math
from pathlib import Path

from sdfray.loader import load_scene

scene = load_scene(str(Path(__file__).parents[1] / "03_specular.py"))
for i, material in enumerate(scene.materials()[1:], start=1):
    rest = material.shininess
    scene.set(f"materials[{i}].shininess",
              lambda t, rest=rest: rest * 4.0 ** math.sin(2.0 * math.pi * t / 4.0))
