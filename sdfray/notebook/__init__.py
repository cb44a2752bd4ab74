"""Notebooks: `Widget` (``sr.Widget(scene)``, ``scene.show()``), the live viewer in a cell."""

from .widget import Widget, show, viewer_page

__all__ = ["Widget", "show", "viewer_page"]
