"""The soft-shadow demo, animated: the light circles the scene once every 6 seconds.

The post's shadow swings round its foot like the hand of a sundial, sharp where it touches the
post and soft at its far end; the floating ball's shadow, soft all round, slides across the
floor. The shadow ray's k stays the chapter's 8.

    sdfray animate examples/chapter/animated/shadows_orbit.py -o shadows.gif --size 216x122 --fps 10
"""

from pathlib import Path

import sdfray as sr
from sdfray.loader import load_scene

scene = load_scene(str(Path(__file__).parents[1] / "04_soft_shadows.py"))
scene.set("lights[0].position",
          sr.orbit(center=(1.0, 0.0, -0.2), radius=5.5, height=3.6, period=6.0, start=-90))
