"""The built-in still life, what `sdfray render` draws when given no scene: every technique of
the chapter at once. Take it apart, every view and each feature toggled, with

    sdfray sheet examples/still_life.py
"""

from sdfray.default_scene import default_scene

scene = default_scene()
