"""Notebooks: `Widget` (``sr.Widget(scene)``, ``scene.show()``), the live viewer in a cell."""

from .widget import Widget, live_display, show, viewer_page

__all__ = ["Widget", "live_display", "show", "viewer_page"]
