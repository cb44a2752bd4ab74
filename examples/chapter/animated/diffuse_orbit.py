"""The diffuse demo, animated: the light circles the ball once every 4 seconds.

The lit side follows the light all the way round: facing it, the ball is bright; as the light
passes behind, the terminator sweeps across and only a thin rim is left, then the bright side
comes back from the other edge. Nothing but the light's position changes (a uniform per frame).

    sdfray animate examples/chapter/animated/diffuse_orbit.py -o diffuse.gif --size 240x180 --fps 15
    sdfray view examples/chapter/animated/diffuse_orbit.py   # play, pause and scrub in the browser
"""

from pathlib import Path

import sdfray as sr
from sdfray.loader import load_scene

scene = load_scene(str(Path(__file__).parents[1] / "02_diffuse.py"))
scene.set("lights[0].position", sr.orbit(radius=5.0, height=3.0, period=4.0, start=-50))
