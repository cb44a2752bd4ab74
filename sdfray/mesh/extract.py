"""Surfaces from sampled bricks: marching cubes (scikit-image) welded across brick seams, and
dual contouring for sharp edges and corners.

Positions here are in grid index units (corner (i, j, k) is at (i, j, k)); mesh.py turns them
into world units. A vertex is keyed by the grid edge it lies on, so the copies that two
bricks make of a vertex on their shared face become one vertex: the welded mesh is closed
wherever the bricks' pieces are.
"""

from __future__ import annotations

import math

import numpy as np

from .sample import Grid

#: samples closer to the level than this (in voxels) are moved off it, to this far: a vertex
#: then never sits on a grid corner, so the edge it lies on (its key) is never in doubt
NEAR_ZERO = 1e-3


def off_zero(values: np.ndarray, voxel: float) -> np.ndarray:
    """values with |v| < NEAR_ZERO * voxel moved to +-NEAR_ZERO * voxel (0 counts outside)."""
    eps = np.float32(NEAR_ZERO * voxel)
    near = np.abs(values) < eps
    if near.any():
        values = values.copy()
        values[near] = np.where(values[near] < 0, -eps, eps)
    return values


def edge_keys(grid: Grid, axis, corner) -> np.ndarray:
    """int64 key of the grid edge along `axis` (N,) starting at global corner (N, 3)."""
    nx, ny, nz = (np.int64(c) for c in grid.corners)
    c = np.asarray(corner, np.int64)
    return ((np.asarray(axis, np.int64) * nx + c[:, 0]) * ny + c[:, 1]) * nz + c[:, 2]


def cell_keys(grid: Grid, cell) -> np.ndarray:
    nx, ny, nz = (np.int64(c) for c in grid.corners)
    c = np.asarray(cell, np.int64)
    return (c[:, 0] * ny + c[:, 1]) * nz + c[:, 2]


# ---- marching cubes ---------------------------------------------------------------------

def _mc_one(volume: np.ndarray, voxel: float, near=None):
    """Marching cubes of one brick; `near`: the corners where a crossed cell can start (the
    others' cells are skipped unscanned: the scan, not the triangles, is most of the cost of
    a brick the surface only grazes)."""
    from skimage.measure import marching_cubes

    verts, faces, _, _ = marching_cubes(off_zero(volume, voxel), 0.0,
                                        gradient_direction="descent", mask=near)
    return verts, faces.astype(np.int32)


def _mc_many(jobs: list, voxel: float) -> list:
    return [_mc_one(v, voxel, m) for v, m in jobs]


class MarchingCubes:
    """Accumulates the triangles of brick after brick (scikit-image's marching cubes, in
    `workers` processes when there are many bricks); mesh() welds them."""

    #: processes pay for themselves past a few hundred bricks (forking and copying the bricks
    #: cost ~0.1-0.5 s)
    parallel_from = 256

    def __init__(self, grid: Grid, workers: int = 1):
        self.grid = grid
        self.workers = workers
        self.pieces = []   # (first corner of the brick, vertices in brick units, faces)
        self._pool = None

    def add(self, values: np.ndarray, origins: np.ndarray, near=None) -> None:
        flat = values.reshape(len(values), -1)
        # bricks the surface passes through (off_zero counts 0 as outside)
        crossing = np.nonzero((flat.min(axis=1) < 0) & (flat.max(axis=1) >= 0))[0]
        vols = [(values[i], None if near is None else near[i]) for i in crossing]
        if self.workers > 1 and len(vols) >= max(4 * self.workers, self.parallel_from):
            results = self._parallel(vols)
        else:
            results = _mc_many(vols, self.grid.voxel)
        for i, (verts, faces) in zip(crossing, results):
            self.pieces.append((origins[i].astype(np.int64), verts, faces))

    def _parallel(self, vols: list) -> list:
        import functools
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("fork"))
        chunk = math.ceil(len(vols) / (4 * self.workers))
        parts = [vols[i : i + chunk] for i in range(0, len(vols), chunk)]
        job = functools.partial(_mc_many, voxel=self.grid.voxel)
        return [r for part in self._pool.map(job, parts) for r in part]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """(vertices (V, 3) float64 in index units, faces (F, 3) int64), seams welded. Only
        a vertex on a brick's face can have a twin in the neighbour brick: those are keyed
        by the grid edge they lie on and merged; the others are unique as they are."""
        self.close()
        if not self.pieces:
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        b = self.grid.brick
        counts = np.array([len(v) for _, v, _ in self.pieces])
        base = np.concatenate([[0], np.cumsum(counts)])
        local = np.concatenate([v for _, v, _ in self.pieces])
        owner = np.repeat(np.array([o for o, _, _ in self.pieces]), counts, axis=0)
        faces = np.concatenate([f.astype(np.int64) + base[k]
                                for k, (_, _, f) in enumerate(self.pieces)])
        vertices = owner + local.astype(np.float64)
        on_face = np.nonzero(np.any((local == 0) | (local == b), axis=1))[0]
        # the edge of each such vertex: its one coordinate that is not a whole number
        lf = local[on_face]
        whole = np.rint(lf)
        axis = np.argmax(np.abs(lf - whole), axis=1)
        start = whole.astype(np.int64)
        rows = np.arange(len(lf))
        start[rows, axis] = np.floor(lf[rows, axis]).astype(np.int64)
        keys = edge_keys(self.grid, axis, owner[on_face] + start)
        _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
        # new numbering: the vertices inside bricks, then one per distinct face vertex
        keep = np.ones(len(local), bool)
        keep[on_face] = False
        index = np.empty(len(local), np.int64)
        inner = np.nonzero(keep)[0]
        index[inner] = np.arange(len(inner))
        index[on_face] = len(inner) + inverse.reshape(-1)
        out = np.concatenate([vertices[inner], vertices[on_face[first]]])
        return out, index[faces]


# ---- dual contouring --------------------------------------------------------------------

# the 12 edges of a cell: (axis, offset of the edge's first corner from the cell's)
def _cell_edges() -> list:
    out = []
    for a in range(3):
        for du in (0, 1):
            for dv in (0, 1):
                o = [0, 0, 0]
                o[(a + 1) % 3], o[(a + 2) % 3] = du, dv
                out.append((a, tuple(o)))
    return out


_CELL_EDGES = _cell_edges()
_UNIT = np.eye(3, dtype=np.int64)


class DualContouring:
    """One vertex per cell the surface crosses, placed where the planes of its edge crossings
    (point and SDF gradient) meet best (a least-squares fit pulled toward their mean, so flat
    areas stay smooth and edges and corners come out sharp); one quad per grid edge the
    surface crosses, joining the four cells around it."""

    def __init__(self, grid: Grid, field, gradient):
        """field(points (N, 3) in index units) -> distances (N,); gradient(points) -> unit
        normals (N, 3)."""
        self.grid, self.field, self.gradient = grid, field, gradient
        self.cells, self.verts = [], []
        self.quads, self.flip = [], []

    def add(self, values: np.ndarray, origins: np.ndarray, near=None) -> None:
        grid = self.grid
        values = off_zero(values, grid.voxel)
        n, s = len(values), grid.side
        b = grid.brick
        inside = values < 0
        corners = [inside[:, dx : dx + b, dy : dy + b, dz : dz + b]
                   for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)]
        some = np.logical_or.reduce(corners)
        every = np.logical_and.reduce(corners)
        bi, ci, cj, ck = np.nonzero(some & ~every)
        if len(bi) == 0:
            return
        cell = np.stack([ci, cj, ck], axis=1).astype(np.int64)
        flat = values.reshape(n, -1)

        def value(at):   # values at local corners (N, 3) of bricks bi
            return flat[bi, (at[:, 0] * s + at[:, 1]) * s + at[:, 2]]

        # the crossings of each cell's 12 edges; each edge's root and gradient found once
        starts, axes, owners, v0s, v1s = [], [], [], [], []
        for axis, offset in _CELL_EDGES:
            c0 = cell + np.array(offset, np.int64)
            v0, v1 = value(c0), value(c0 + _UNIT[axis])
            hit = (v0 < 0) != (v1 < 0)
            starts.append(origins[bi[hit]].astype(np.int64) + c0[hit])
            axes.append(np.full(int(hit.sum()), axis))
            owners.append(np.nonzero(hit)[0])
            v0s.append(v0[hit])
            v1s.append(v1[hit])
        starts, axes = np.concatenate(starts), np.concatenate(axes)
        owners = np.concatenate(owners)
        _, first, inverse = np.unique(edge_keys(grid, axes, starts), return_index=True,
                                      return_inverse=True)
        inverse = inverse.reshape(-1)
        t = self.root(starts[first], axes[first], np.concatenate(v0s)[first],
                      np.concatenate(v1s)[first])
        roots = starts[first].astype(np.float64)
        roots[np.arange(len(first)), axes[first]] += t
        points = roots[inverse]
        normals = self.gradient(roots)[inverse]
        count = np.bincount(owners, minlength=len(cell)).astype(np.float64)
        mass = np.stack([np.bincount(owners, points[:, d], len(cell)) for d in range(3)], 1)
        mass /= count[:, None]
        q = points - mass[owners]   # solve about the mean: well conditioned
        ata = np.zeros((len(cell), 3, 3))
        atb = np.zeros((len(cell), 3))
        for r in range(3):
            atb[:, r] = np.bincount(owners, normals[:, r] * np.sum(normals * q, 1), len(cell))
            for c in range(3):
                ata[:, r, c] = np.bincount(owners, normals[:, r] * normals[:, c], len(cell))
        w, v = np.linalg.eigh(ata)
        keep = w > 0.1 * w[:, -1:]   # drop directions the normals do not pin down
        inv_w = np.where(keep, 1.0 / np.where(keep, w, 1.0), 0.0)
        x = np.einsum("nij,nj,nkj,nk->ni", v, inv_w, v, atb)
        global_cell = origins[bi].astype(np.int64) + cell
        vert = np.clip(mass + x, global_cell, global_cell + 1)   # stay in the cell
        self.cells.append(cell_keys(grid, global_cell))
        self.verts.append(vert)
        # quads: the crossed edges this brick owns (first corner inside the brick)
        for axis in range(3):
            start = inside[:, :b, :b, :b]
            end = np.roll(inside, -1, axis=axis + 1)[:, :b, :b, :b]
            eb, ei, ej, ek = np.nonzero(start != end)
            if len(eb) == 0:
                continue
            g0 = origins[eb].astype(np.int64) + np.stack([ei, ej, ek], 1)
            u, w2 = _UNIT[(axis + 1) % 3], _UNIT[(axis + 2) % 3]
            ring = [g0 - u - w2, g0 - w2, g0, g0 - u]   # the 4 cells around the edge, in turn
            self.quads.append(np.stack([cell_keys(grid, c) for c in ring], 1))
            self.flip.append(~start[eb, ei, ej, ek])   # outside -> inside along +axis

    def root(self, start, axis, v0, v1, steps: int = 12) -> np.ndarray:
        """Where the field crosses zero along each edge (fraction 0..1 from its start):
        secant steps kept inside the shrinking bracket, alternating with halvings. Linear
        interpolation is not enough: inside a box the field is the distance to the nearest
        face, which is not the face an edge crosses."""
        lo, hi = np.zeros(len(start)), np.ones(len(start))
        flo, fhi = v0.astype(np.float64), v1.astype(np.float64)
        unit = np.eye(3)[axis]
        base = start.astype(np.float64)
        for i in range(steps):
            if i % 2 == 0:
                t = lo - flo * (hi - lo) / (fhi - flo)
                t = np.clip(t, lo + 0.01 * (hi - lo), hi - 0.01 * (hi - lo))
            else:
                t = 0.5 * (lo + hi)
            f = self.field(base + t[:, None] * unit)
            same = (f < 0) == (flo < 0)
            lo, flo = np.where(same, t, lo), np.where(same, f, flo)
            hi, fhi = np.where(same, hi, t), np.where(same, fhi, f)
        return lo - flo * (hi - lo) / (fhi - flo)

    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        if not self.cells:
            return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
        cells = np.concatenate(self.cells)
        verts = np.concatenate(self.verts)
        order = np.argsort(cells)
        cells, verts = cells[order], verts[order]
        quads = np.concatenate(self.quads)
        flip = np.concatenate(self.flip)
        at = np.searchsorted(cells, quads).clip(0, len(cells) - 1)
        found = np.all(cells[at] == quads, axis=1)
        at, flip = at[found], flip[found]
        at[flip] = at[flip][:, ::-1]
        # split each quad along the diagonal whose two triangles agree best
        p = verts[at]
        tri_a = [(0, 1, 2), (0, 2, 3)]
        tri_b = [(0, 1, 3), (1, 2, 3)]

        def agreement(tris):
            n = [np.cross(p[:, j] - p[:, i], p[:, k] - p[:, i]) for i, j, k in tris]
            n = [m / np.maximum(np.linalg.norm(m, axis=1, keepdims=True), 1e-30) for m in n]
            return np.sum(n[0] * n[1], axis=1)

        use_a = agreement(tri_a) >= agreement(tri_b)
        faces = np.concatenate([
            np.where(use_a[:, None], at[:, list(ta)], at[:, list(tb)])
            for ta, tb in zip(tri_a, tri_b)])
        return verts, faces
