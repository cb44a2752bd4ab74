"""The distance field sampled on a regular grid, in bricks, only where the surface can be.

The grid's corners are ``origin + voxel * (i, j, k)``. It is cut into bricks of BRICK cells a
side; a brick is sampled at its (BRICK + 1)^3 corners (neighbours share their faces) only when
the distance at its centre is within its half-diagonal: sceneSDF never overestimates the
distance, so a brick whose centre is farther from the surface than any of its points is from
the centre holds no surface. Work and memory follow the surface's area, not the volume: a
2048^3 grid never exists as an array, only the bricks of one batch at a time.

Two samplers do the same thing: on the GPU through the compute entry main_bricks.glsl (the
GPU makes the points itself: only the brick list goes up, one float per sample comes back),
and in NumPy through the scene's twin (library/evaluate.py), following main_bricks.glsl line
by line for its float32 points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..scene.errors import SceneError

F32 = np.float32
BRICK = 32                 # cells along a brick's edge
SUB = 8                    # cells along a sub-brick's edge: sampled only near the surface
PAD = 2                    # empty cells around the shape's box: the surface never meets the edge
MIN_RESOLUTION, MAX_RESOLUTION = 8, 4096
MAX_BATCH_SAMPLES = 1 << 24   # one GPU dispatch: 64 MB of float results (llvmpipe allows 128)
BRICK_LOCAL_SIZE = 32      # main_bricks.glsl's local_size_x
NUMPY_BATCH = 1 << 18      # points per NumPy call: bounds the twin's temporary arrays


@dataclass(frozen=True)
class Grid:
    """A grid of bricks over a box: corner (i, j, k) is at origin + voxel * (i, j, k)."""

    origin: np.ndarray      # float64 (3,)
    voxel: float
    bricks: tuple           # bricks per axis
    brick: int = BRICK

    @property
    def side(self) -> int:
        """Samples along a brick's edge."""
        return self.brick + 1

    @property
    def corners(self) -> tuple:
        """Corners per axis of the whole grid."""
        return tuple(b * self.brick + 1 for b in self.bricks)

    @property
    def brick_count(self) -> int:
        return int(np.prod(self.bricks))

    def brick_origins(self) -> np.ndarray:
        """int32 (N, 3): the first corner of every brick, x slowest."""
        ix = np.indices(self.bricks).reshape(3, -1).T
        return (ix * self.brick).astype(np.int32)

    def points(self, corner_index) -> np.ndarray:
        """World positions of corner indices, as the GPU computes them (float32)."""
        return F32(self.origin) + F32(self.voxel) * np.asarray(corner_index, F32)


def plan_grid(box, resolution: int | None = None, voxel: float | None = None,
              brick: int = BRICK) -> Grid:
    """The grid over box = (lo, hi): `resolution` voxels along its longest side, or cubes of
    `voxel`; PAD empty voxels around it."""
    lo, hi = (np.asarray(b, np.float64) for b in box)
    longest = float(np.max(hi - lo))
    if not longest > 0 or not math.isfinite(longest):
        raise SceneError(f"the shape's box is empty or not finite ({lo.tolist()} to "
                         f"{hi.tolist()})", "bounds")
    if voxel is not None and resolution is not None:
        raise SceneError("give a resolution or a voxel size, not both", "mesh")
    if voxel is not None:
        if not (isinstance(voxel, (int, float)) and math.isfinite(voxel) and voxel > 0):
            raise SceneError(f"must be a positive number, got {voxel!r}", "voxel")
        n = math.ceil(longest / voxel - 1e-9)
        if not MIN_RESOLUTION <= n <= MAX_RESOLUTION:
            raise SceneError(f"gives {n} voxel{'s' * (n != 1)} along the longest side "
                             f"({longest:g}); it must be {MIN_RESOLUTION}..{MAX_RESOLUTION}",
                             "voxel")
    else:
        resolution = 256 if resolution is None else resolution
        if (not isinstance(resolution, (int, np.integer)) or isinstance(resolution, bool)
                or not MIN_RESOLUTION <= resolution <= MAX_RESOLUTION):
            raise SceneError(f"must be a whole number {MIN_RESOLUTION}..{MAX_RESOLUTION}, got "
                             f"{resolution!r}", "resolution")
        voxel = longest / int(resolution)
    cells = np.ceil((hi - lo) / voxel - 1e-9).astype(int) + 2 * PAD
    bricks = tuple(int(b) for b in np.ceil(cells / brick).astype(int))
    # centre the shape in the grid (the bricks' round-up is shared on both sides)
    spare = np.array(bricks) * brick - (hi - lo) / voxel
    origin = lo - 0.5 * spare * voxel
    return Grid(origin, float(voxel), bricks, brick)


class Sampler:
    """sceneSDF(p).x of one scene at points and at bricks of a grid, on the GPU or in NumPy.
    backend: "gl" (compute shaders), "numpy", or "auto" (gl when a GL 4.3 context can be
    made). renderer: a GLRenderer to use instead of the process's shared one (a server's
    worker thread has its own: a GL context is current on one thread)."""

    def __init__(self, scene, backend: str = "auto", renderer=None):
        from .. import codegen

        if backend not in ("auto", "gl", "numpy"):
            raise SceneError(f"unknown backend {backend!r} (choose from auto, gl, numpy)",
                             "backend")
        self.scene = scene
        self.compiled = codegen.compile_sdf(scene.sdf)
        self.renderer = None
        self.evaluations = 0
        if backend != "numpy":
            from ..render.gl import GLRenderer, GLUnavailable

            try:
                renderer = renderer or GLRenderer.shared()
                if not renderer.has_compute:
                    raise GLUnavailable(f"mesh sampling on the GPU needs compute shaders (GL "
                                        f"4.3); this context is {renderer.info['version']}")
                self.renderer = renderer
            except GLUnavailable:
                if backend == "gl":
                    raise
        if self.renderer is None:
            from ..library.evaluate import scene_globals

            self.globals = scene_globals(scene, self.compiled)
        self.backend = "numpy" if self.renderer is None else "gl"

    @property
    def device(self) -> str:
        if self.renderer is None:
            return "NumPy"
        return self.renderer.info["renderer"]

    def at(self, points) -> np.ndarray:
        """(distance, material id) at points (N, 3): float32 (N, 2)."""
        p = np.ascontiguousarray(points, F32).reshape(-1, 3)
        self.evaluations += len(p)
        if self.renderer is not None:
            from ..render.points import gl_scene_sdf

            # gl_scene_sdf leaves the instance sets' textures to the caller
            self.renderer.bind_instances(self.compiled.program)
            return gl_scene_sdf(self.scene, p, renderer=self.renderer, compiled=self.compiled)
        out = np.empty((len(p), 2), F32)
        for i in range(0, len(p), NUMPY_BATCH):
            out[i : i + NUMPY_BATCH] = self.globals.sceneSDF(p[i : i + NUMPY_BATCH])
        return out

    def bricks(self, grid: Grid, origins: np.ndarray, sub: int = SUB):
        """Distances at every corner of the bricks whose first corners are `origins` (N, 3):
        float32 (N, S, S, S) indexed [brick, x, y, z], S = grid.side; and which corners lie
        in a sampled sub-brick (bool, the same shape; None when there are no sub-bricks): the
        only cells the surface can cross start there.

        Inside each brick the same test runs again on sub-bricks of `sub` cells: one whose
        centre is farther from the surface than its half-diagonal is not sampled but filled
        with +-voxel, the sign of its centre (every point of it has that sign, so none of its
        cells is crossed; a corner it shares with a sampled neighbour gets the sampled value)."""
        n, s = len(origins), grid.side
        sub = min(sub, grid.brick)
        k = grid.brick // sub
        if n == 0 or k == 1:
            return self.samples(grid, origins, s), None
        first = np.indices((k, k, k)).reshape(3, -1).T.astype(np.int32) * sub
        firsts = origins[:, None, :] + first[None]                       # (N, k^3, 3)
        d = self.at(grid.points(firsts.reshape(-1, 3) + sub / 2.0))[:, 0].reshape(n, -1)
        reach = grid.voxel * sub * math.sqrt(3.0) / 2.0
        active = np.abs(d) <= reach * (1 + 1e-4) + grid.voxel * 1e-3
        fill = np.where(d < 0, -grid.voxel, grid.voxel).astype(F32).reshape(n, k, k, k)
        out = _expand(fill, sub)
        b, j = np.nonzero(active)
        if len(b):
            values = self.samples(grid, firsts[b, j], sub + 1)
            for bi, (x, y, z), v in zip(b, first[j], values):   # slices: cheap, no index arrays
                out[bi, x : x + sub + 1, y : y + sub + 1, z : z + sub + 1] = v
        # a corner is near when a cell it belongs to is in a sampled sub-brick
        near = _expand(active.reshape(n, k, k, k), sub)
        for axis in (1, 2, 3):
            front = [slice(None)] * 4
            back = [slice(None)] * 4
            front[axis], back[axis] = slice(1, None), slice(None, -1)
            near[tuple(front)] |= near[tuple(back)].copy()
        return out, near

    def samples(self, grid: Grid, origins: np.ndarray, side: int) -> np.ndarray:
        """Distances at the side^3 corners from each first corner in `origins` (N, 3), every
        one of them: float32 (N, side, side, side). main_bricks.glsl, or its NumPy twin."""
        s = side
        n = len(origins)
        self.evaluations += n * s**3
        if self.renderer is not None:
            return self._gl_bricks(grid, origins, s)
        local = np.indices((s, s, s)).reshape(3, -1).T.astype(np.int32)
        out = np.empty((n, s**3), F32)
        per = max(1, NUMPY_BATCH // s**3)
        for i in range(0, n, per):
            idx = (origins[i : i + per, None, :] + local[None]).reshape(-1, 3)
            p = grid.points(idx)   # u_gridOrigin + u_voxel * vec3(bricks[b].xyz + local)
            out[i : i + per] = self.globals.sceneSDF(p)[:, 0].reshape(-1, s**3)
        return out.reshape(n, s, s, s)

    def _gl_bricks(self, grid: Grid, origins: np.ndarray, s: int) -> np.ndarray:
        from .. import codegen
        from ..render.points import points_program

        r = self.renderer
        ctx = r.ctx
        prog = points_program(r, self.compiled, "bricks")
        r.set_uniforms(prog, codegen.scene_uniforms(self.scene, self.compiled, 1, 1))
        r.bind_instances(self.compiled.program)
        per = s**3
        prog["u_gridOrigin"].value = tuple(float(v) for v in grid.origin)
        prog["u_voxel"].value = float(grid.voxel)
        prog["u_brickSide"].value = s
        n = len(origins)
        out = np.empty((n, per), F32)
        batch = max(1, min(65535, MAX_BATCH_SAMPLES // per))
        groups_x = (s * s + BRICK_LOCAL_SIZE - 1) // BRICK_LOCAL_SIZE   # one per line of s
        for start in range(0, n, batch):
            chunk = origins[start : start + batch]
            m = len(chunk)
            padded = np.zeros((m, 4), np.int32)   # std430 ivec4: 16-byte stride
            padded[:, :3] = chunk
            src = ctx.buffer(padded.tobytes())
            dst = ctx.buffer(reserve=m * per * 4)
            try:
                src.bind_to_storage_buffer(0)
                dst.bind_to_storage_buffer(1)
                prog.run(groups_x, m)
                ctx.memory_barrier()
                dst.read_into(out[start : start + m])
            finally:
                src.release()
                dst.release()
        return out.reshape(n, s, s, s)


def _expand(per_sub: np.ndarray, sub: int) -> np.ndarray:
    """(N, k, k, k) values of sub-bricks -> (N, S, S, S) at their corners, S = k * sub + 1:
    each corner takes its sub-brick's value (the last layer the last sub-brick's)."""
    n, k = per_sub.shape[0], per_sub.shape[1]
    s = k * sub + 1
    out = np.empty((n, s, s, s), per_sub.dtype)
    inner = np.broadcast_to(per_sub[:, :, None, :, None, :, None],
                            (n, k, sub, k, sub, k, sub)).reshape(n, s - 1, s - 1, s - 1)
    out[:, :-1, :-1, :-1] = inner
    out[:, -1, :-1, :-1] = inner[:, -1]
    out[:, :, -1, :-1] = out[:, :, -2, :-1]
    out[:, :, :, -1] = out[:, :, :, -2]
    return out


def active_bricks(sampler: Sampler, grid: Grid) -> np.ndarray:
    """First corners (N, 3) of the bricks that may hold the surface: |d(centre)| within the
    brick's half-diagonal (plus a hair for float32 rounding)."""
    origins = grid.brick_origins()
    centres = grid.points(origins + grid.brick / 2.0)
    d = np.empty(len(origins), F32)
    step = 1 << 22
    for i in range(0, len(origins), step):
        d[i : i + step] = sampler.at(centres[i : i + step])[:, 0]
    reach = grid.voxel * grid.brick * math.sqrt(3.0) / 2.0
    keep = np.abs(d) <= reach * (1 + 1e-4) + grid.voxel * 1e-3
    return origins[keep]
