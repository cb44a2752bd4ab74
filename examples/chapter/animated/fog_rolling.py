"""The fog demo, animated: the fog rolls in over 3 seconds, stays, and clears again.

Density follows keyframes (smooth easing): 0, the clear colonnade; 0.25, only the nearest
columns left; back to 0. The far columns sink into the haze first and come back last, because
what shows of the fog colour is 1 - exp(-density * distance).

    sdfray animate examples/chapter/animated/fog_rolling.py -o fog.gif --size 240x135 --fps 12
"""

from pathlib import Path

import sdfray as sr
from sdfray.loader import load_scene

scene = load_scene(str(Path(__file__).parents[1] / "06_fog.py"))
scene.set("fog.density", sr.Keyframes({0: 0.0, 3: 0.25, 4.5: 0.25, 7: 0.0}, ease="smooth"))
