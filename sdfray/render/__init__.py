"""Runtimes that turn a Scene into pixels."""

from __future__ import annotations

BACKENDS = ("gl", "gl-compute", "gl-fragment", "numpy", "auto")


def render_scene(scene, width: int, height: int, *, view: str = "beauty", backend: str = "gl",
                 specialize: bool = False, progress=None, dtype="uint8"):
    """The picture as uint8 (height, width, 3). progress(fraction), if given, is called as
    tiles (GL) or row batches (NumPy) finish. dtype="float32": the values before the 8-bit
    store (GL draws them with the fragment path, into a float target)."""
    import numpy as np

    from ..scene.errors import SceneError
    from ..scene.settings import VIEWS

    if view not in VIEWS:
        raise SceneError(f"unknown view {view!r} (choose from {', '.join(VIEWS)})", "view")
    for name, v in (("width", width), ("height", height)):
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= 16384:
            raise SceneError(f"must be a whole number from 1 to 16384, got {v!r}", name)
    if backend not in BACKENDS:
        raise SceneError(f"unknown backend {backend!r} (choose from {', '.join(BACKENDS)})",
                         "backend")
    if np.dtype(dtype) not in (np.uint8, np.float32):
        raise SceneError(f"must be uint8 or float32, got {dtype!r}", "dtype")
    if backend == "numpy":
        from ..library import render_reference

        return render_reference(scene, width, height, view=view, progress=progress,
                                dtype=dtype)
    from .gl import GLRenderer, GLUnavailable

    if backend == "auto":
        try:
            renderer = GLRenderer.shared()
        except GLUnavailable as e:
            import sys

            from ..library import render_reference

            print(f"sdfray: {e}; using the NumPy backend", file=sys.stderr)
            return render_reference(scene, width, height, view=view, progress=progress,
                                    dtype=dtype)
        mode = "auto"
    else:
        renderer = GLRenderer.shared()
        mode = {"gl": "auto", "gl-compute": "compute", "gl-fragment": "fragment"}[backend]
    if np.dtype(dtype) == np.float32:
        return renderer.render_float(scene, width, height, view=view, specialize=specialize,
                                     progress=progress)
    return renderer.render(scene, width, height, view=view, mode=mode, specialize=specialize,
                           progress=progress)
