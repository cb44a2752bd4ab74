"""Meshes for a server (the live viewer's "mesh" button): made one at a time on a thread of
their own, with a GL context of their own, since a GL context is current on one thread only
and the server's threads come and go."""

from __future__ import annotations

import asyncio
from concurrent.futures import ThreadPoolExecutor

#: the largest resolution the viewer asks for: a page's click should not hold the machine
MAX_VIEWER_RESOLUTION = 512


class MeshWorker:
    def __init__(self):
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="sdfray-mesh")
        self._renderer = None
        self._tried = False

    def _gl(self):
        """This thread's GLRenderer, made on first use; None where GL cannot be had (the NumPy
        sampler is used then)."""
        if not self._tried:
            self._tried = True
            from ..render.gl import GLRenderer, GLUnavailable

            try:
                self._renderer = GLRenderer()
            except GLUnavailable:
                self._renderer = None
        return self._renderer

    def _file(self, scene, ext: str, resolution: int):
        from . import mesh_bytes, report_of, to_mesh

        renderer = self._gl()
        mesh = to_mesh(scene, resolution=resolution, workers=1, renderer=renderer,
                       backend="numpy" if renderer is None else "auto")
        return mesh_bytes(mesh, ext), report_of(mesh)

    async def file(self, scene, ext: str, resolution: int):
        """(the file's bytes, the MeshReport) of the scene's mesh in format `ext`."""
        return await asyncio.wrap_future(self._pool.submit(self._file, scene, ext, resolution))

    def close(self) -> None:
        self._pool.shutdown(wait=False, cancel_futures=True)
