"""sdfray: shade raymarched signed-distance-field scenes.

    import sdfray as sr
    scene = sr.Scene(sr.sphere(1).material(color="#cc8040") | sr.plane(y=-1))
    scene.save("out.png", 1280, 720)
"""

from .scene import *  # noqa: F403 - the public API is the scene layer's
from .scene import __all__ as _scene_all

__version__ = "0.1.0"
__all__ = list(_scene_all) + ["__version__"]


def __getattr__(name):
    # sr.Widget (the notebook viewer) imports anywidget and ipywidgets only when asked for
    if name == "Widget":
        from .notebook import Widget

        return Widget
    raise AttributeError(f"module 'sdfray' has no attribute {name!r}")
