"""A uniform grid of candidate lists over instances, built with vectorised NumPy (no loop per row).

What a cell holds. Copy i lies in its bounding ball (c_i, R_i = scale_i * radius) and its
distance is taken as at least the distance to that ball. The grid covers the balls' bounding
box, padded by whole cells (at least one, at least m), in cubic cells of edge h. Each cell has
a list of copies (slots) and a bound: every copy it does not list is at least `bound` from
every point of the cell. The shader starts at the bound and takes the minimum with the listed
copies: the result is never larger than the true distance (sphere tracing stays safe) and equals
it wherever the true distance is below the bound (the nearest copy is then listed). Lists are
one of two kinds, whichever gives the cell the higher bound:

  margin lists: the copies whose ball's box, grown by a margin m, overlaps the cell; every
    other copy is at least m away. A cell listing nothing is farther from every grown box the
    farther it is from the nearest cell that lists something: with edt that distance between
    cell centres (a Euclidean distance transform, in cells), its points are at least
    (edt - sqrt 3) * h from every grown box, so bound = m + max(0, (edt - sqrt 3) * h).
  nearest lists (grids of at most EXACT_CELLS cells; a k-d tree): the EXACT_LIST copies with
    the nearest centres to the cell's centre x. With s the half diagonal, copy j is at least
    |x - c_j| - s - R_j and at most |x - c_j| + s + R_j from every point of the cell; the rest
    are at least (the next centre's distance) - s - (largest R) away: their bound. Where that
    exceeds U, the least upper bound of the listed, no other copy can be nearest, and listed
    ones whose least distance is above U are dropped: the list is exact in the whole cell
    (bound EXACT). Sparse sets get exact lists almost everywhere.

A bound per point, too. Each cell also stores near, a lower bound on |x - c_j| - R_j over the
copies it does not list, from its centre x; a point p of the cell is then at least near - |p -
x| from each of them (the triangle inequality). The shader starts from the larger of the two
bounds, so that far from the listed copies, where soft shadows read the field as a penumbra, it
reads nearly the true distance rather than the cell's margin. For a nearest list near is the
first centre not listed (less the largest R), for a margin list m + h/2 (an unlisted copy is m
beyond the cell on some axis), for an empty cell its bound. Outside the inner box every copy is
also at least the distance to that box plus its padding: continuous, it keeps far penumbrae
smooth.

Around the grid a coarse outer grid (OUTER_CELLS along its longest side, nearest lists, bound at
least its distance to the balls' box) reaches REACH beyond the balls, so that shadow rays read
the same distances far from the copies; its cells follow the inner grid's in the textures.
Beyond it every ball is at least its padding farther than its box.

Solid balls (sr.spheres: the copy is its ball) prune their long lists: a ball whose nearest
point to the cell is farther than another's farthest point is never the nearest there, which
keeps dense molecules' lists short.

Choosing h and m. A margin list holds the copies within m + h of a cell, so its length grows as
(h + 2R + 2m)^3 times the density of copies, and the number of cells as the volume / h^3. The
build starts at h = 2 * median R, tries m = MARGINS * h (widest first) and then smaller cells,
and takes the first whose lists average at most TARGET_CANDIDATES over the cells that list
something and never exceed MAX_CANDIDATES (a trial surely too long is not built: its entries
over a generous count of listing cells). Cells are capped at max_cells(N): sparse scenes take
larger cells. Mesa llvmpipe ends a loop after 65535 iterations of it and the loops inside it: a
ray's candidates over all its steps count, at most 256 steps times MAX_CANDIDATES at the
default step cap (more steps only where a ray's lists average more than 64).

The copies' slots are in Morton order, so the copies of one cell are near in the data texture.
Each list is sorted nearest first from its cell's centre, so the search can stop early: most
evaluations read one or two candidates however long the list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .scene.errors import SceneError

TEXTURE_SHIFT = 12  # the data textures are 2^12 = 4096 texels wide: entry i is at
TEXTURE_WIDTH = 1 << TEXTURE_SHIFT  # (i & 4095, i >> 12), no integer division in the shader
MAX_CANDIDATES = 255  # longest list: 256 march steps * 255 < 65535 (llvmpipe's loop cap)
TARGET_CANDIDATES = 12.0  # the mean list length the cell size aims below
REACH = 20.0  # the outer grid reaches this far (or the set's size) beyond the balls: a
#               shadow ray (20 long by default) reads exact distances all the way
OUTER_CELLS = 32  # cells along the outer grid's longest side
EXACT_LIST = 16  # a cell whose possible nearest copies are this few lists just them
EXACT_CELLS = 1 << 16  # grids of at most this many cells look for such cells (a k-d tree)
EXACT = np.float32(1e30)  # the bound of a cell whose list is exact
EDT_CELLS = 1 << 24  # grids of more cells take the empty cells' distance transform in blocks
LONG = 2 * TARGET_CANDIDATES  # solid balls: the lists longer than this are pruned
MAX_ENTRIES = 16000 * TEXTURE_WIDTH  # list entries: below a GL texture's height limit (16384
#                                      rows), with room for the outer grid's lists
MARGINS = (1.5, 1.0, 0.5, 0.25)  # m / h, tried widest first
BLEND_GROW = 3.0  # a smooth set's balls are grown by 3k for its lists (the shader's 3.0 * K)
PAD_CELLS = 6  # the inner grid reaches this many cells beyond the balls' box
SLACK = 1e-4  # the lists are built for a margin this much (relative) larger than the bound's m,
#               so that rounding can only list a copy too many, never one too few


def max_cells(n: int) -> int:
    return max(8 * n + 4096, 1 << 21)  # 2^21 cells of 16 bytes: 32 MB


@dataclass(frozen=True, eq=False)
class Grid:
    """lo (3,) the grid box's corner, dims (nx, ny, nz) cells, cell the edge h, margin m, pad
    how far every ball is inside the grid's box (whole cells, at least one and m); the same
    of the outer grid, whose cells follow the inner's from outer_first on;
    the instance slots in Morton order: positions (N, 3), scales (N,), rotations (N, 4) unit
    quaternions with w >= 0, materials (N,) (-1: the shape's own), index (N,) the instance each
    slot holds; per cell (x + nx * (y + ny * z)): start, count into candidates (a cell that
    lists nothing: the start of the nearest inner cell that does, _nearest_listing), bound, and
    near (a lower bound on the distance from the cell's centre to every copy it does not list);
    candidates: the slots of each cell's list, one cell after another, nearest first
    (_nearest_first)."""

    lo: np.ndarray
    dims: tuple[int, int, int]
    cell: float
    margin: float
    pad: float
    outer_lo: np.ndarray
    outer_dims: tuple[int, int, int]
    outer_cell: float
    outer_pad: float
    outer_first: int
    positions: np.ndarray
    scales: np.ndarray
    rotations: np.ndarray
    materials: np.ndarray
    index: np.ndarray
    start: np.ndarray
    count: np.ndarray
    bound: np.ndarray
    candidates: np.ndarray
    near: np.ndarray

    @property
    def hi(self) -> np.ndarray:
        return (self.lo + np.asarray(self.dims, np.float64) * self.cell).astype(np.float32)

    @property
    def outer_hi(self) -> np.ndarray:
        return (self.outer_lo + np.asarray(self.outer_dims, np.float64)
                * self.outer_cell).astype(np.float32)  # fmt: skip

    def textures(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(data, cells, list) as images of TEXTURE_WIDTH texels a row: data RGBA float32,
        slot i = texels 2i (position, scale) and 2i+1 (rotation xyz, material); cells RGBA int32
        (start, count, bound's and near's float bits); list R int32, the candidates' slots."""
        slots = np.concatenate([self.positions, self.scales[:, None], self.rotations[:, :3],
                                self.materials[:, None]], axis=1)  # fmt: skip
        cells = np.stack([self.start, self.count, self.bound.view(np.int32),
                          self.near.view(np.int32)], axis=1)  # fmt: skip
        return (_image(slots.reshape(-1, 4)), _image(cells),
                _image(self.candidates.reshape(-1, 1)))  # fmt: skip


def off_powers_of_two(n: int) -> int:
    """n, or the next size above it that is not a power of two (at least 3). Mesa's llvmpipe
    compiles a variant of a shader for each class of the sizes of the textures and images it
    reads (a power of two or not): textures sized this way are all of one class, so a shader
    never compiles twice because a size changed (3.5 s at the instance sets' size, 2 s for
    the default scene on two cores)."""
    n = max(3, n)
    return n + 1 if n & (n - 1) == 0 else n


def texture_rows(texels: int) -> int:
    """The rows of a data texture of TEXTURE_WIDTH texels a row that holds texels, never a
    power of two (off_powers_of_two): a set growing past one row does not recompile."""
    return off_powers_of_two(-(-texels // TEXTURE_WIDTH))


def _image(texels: np.ndarray) -> np.ndarray:
    rows = texture_rows(len(texels))
    out = np.zeros((rows * TEXTURE_WIDTH, texels.shape[1]), texels.dtype)
    out[: len(texels)] = texels
    return out.reshape(rows, TEXTURE_WIDTH, texels.shape[1])


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """10-bit integers with two zero bits after each bit (for 3-D Morton codes)."""
    v = v.astype(np.uint64) & np.uint64(0x3FF)
    for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


def morton_order(points: np.ndarray) -> np.ndarray:
    """The order of the points along a Z-order curve over their bounding box (stable: equal
    points keep their order)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    q = np.clip((points - lo) / span * 1023.0, 0, 1023).astype(np.uint64)
    code = (_spread_bits(q[:, 0]) << np.uint64(2)) | (_spread_bits(q[:, 1]) << np.uint64(1)) \
        | _spread_bits(q[:, 2])  # fmt: skip
    return np.argsort(code, kind="stable")


def _lists(ball_lo, ball_hi, lo, h, m, dims, limit):
    """(cell of each list entry, slot of each entry), sorted by cell, then slot: every cell
    that each ball's box grown by m overlaps; None when there would be more than limit."""
    grow = m * (1.0 + SLACK) + 1e-6 * h
    top = np.asarray(dims) - 1
    a0 = np.clip(np.floor((ball_lo - grow - lo) / h), 0, top).astype(np.int64)
    a1 = np.clip(np.floor((ball_hi + grow - lo) / h), 0, top).astype(np.int64)
    ext = a1 - a0 + 1
    total = int(ext.prod(axis=1).sum())
    if total > limit:
        return None, None, total
    n = len(ball_lo)
    shift = max(1, int(n - 1).bit_length())  # key = cell << shift | slot
    slot = np.arange(n, dtype=np.int64)
    first = a0[:, 0] + dims[0] * (a0[:, 1] + dims[1] * a0[:, 2])
    keys = []  # cell << shift | slot: one sort puts the lists in order
    small = ext.max(axis=1) <= 4
    e = ext[small].max(axis=0) if small.any() else np.zeros(3, np.int64)
    for dz in range(e[2]):  # offsets within a small ball's block of cells: a loop of <= 64
        for dy in range(e[1]):
            for dx in range(e[0]):
                ok = small & (dx < ext[:, 0]) & (dy < ext[:, 1]) & (dz < ext[:, 2])
                offset = dx + dims[0] * (dy + dims[1] * dz)
                keys.append(((first[ok] + offset) << shift) | slot[ok])
    if not small.all():  # the few large balls: each entry from its rank within the ball
        big = np.flatnonzero(~small)
        per_ball = ext[big].prod(axis=1)
        b = np.repeat(big, per_ball)
        k = np.arange(int(per_ball.sum())) - np.repeat(np.cumsum(per_ball) - per_ball, per_ball)
        ex, exy = ext[b, 0], ext[b, 0] * ext[b, 1]
        cell = first[b] + k % ex + dims[0] * ((k % exy) // ex + dims[1] * (k // exy))
        keys.append((cell << shift) | b)
    keys = np.concatenate(keys)
    keys.sort()
    return keys >> shift, keys & ((1 << shift) - 1), total


def _entries(ball_lo, ball_hi, lo, h, m, dims) -> int:
    """How many entries _lists would make."""
    grow = m * (1.0 + SLACK) + 1e-6 * h
    top = np.asarray(dims) - 1
    a0 = np.clip(np.floor((ball_lo - grow - lo) / h), 0, top)
    a1 = np.clip(np.floor((ball_hi + grow - lo) / h), 0, top)
    return int((a1 - a0 + 1).prod(axis=1).sum())


def _listing(pos, ball, lo, h, m, dims) -> int:
    """About how many cells would list something (at least as many: a mean from it is low):
    the cells of the centres, grown by the reach of a large ball and the margin."""
    from scipy import ndimage  # here: importing sdfray need not wait for SciPy

    c = np.clip(np.floor((pos - lo) / h).astype(np.int64), 0, np.asarray(dims) - 1)
    occupied = np.zeros(dims[::-1], bool)
    occupied[c[:, 2], c[:, 1], c[:, 0]] = True
    reach = int(math.ceil((float(np.quantile(ball, 0.9)) + m) / h))
    for axis in range(3):
        occupied = ndimage.maximum_filter1d(occupied, 2 * reach + 1, axis=axis)
    return int(occupied.sum())


def _pads(span, h, m) -> np.ndarray:
    """Cells of padding on each side of the balls' box, per axis: at least one and the margin,
    and up to PAD_CELLS where the box is long enough (a quarter of its cells). Outside the box
    the bound is the distance to it plus the padding, which falls short of the truth where a
    shadow ray grazes a face; a wide padding keeps that far from the copies, and a thin set
    (a line, a sheet) keeps its few cells."""
    base = max(1, math.ceil(m / h - 1e-9))
    cells = np.ceil(np.asarray(span) / h).astype(np.int64)
    return np.maximum(base, np.minimum(PAD_CELLS, cells // 4))


def _dims(span, h, m=0.0) -> tuple[int, int, int]:
    d = np.ceil(span / h).astype(np.int64) + 2 * _pads(span, h, m)
    return int(d[0]), int(d[1]), int(d[2])


def _prune(cell_of, slot, pos, ball, lo, h, dims, blend=0.0):
    """Which entries (sorted by cell, whole cells) of solid balls to keep: those that can be
    nearest somewhere in their cell. A ball
    whose nearest point to the cell is farther than another's farthest point (distances to
    the balls' surfaces) is never the nearest there; with blend, never within blend of it."""
    x = cell_of % dims[0]
    y = (cell_of // dims[0]) % dims[1]
    z = cell_of // (dims[0] * dims[1])
    c, r = pos[slot].astype(np.float64), ball[slot]
    low = lo + np.stack([x, y, z], axis=1) * h
    gap = np.maximum(np.maximum(low - c, c - (low + h)), 0.0)
    near = np.sqrt((gap * gap).sum(axis=1)) - r
    far_axis = np.maximum(np.abs(c - low), np.abs(c - (low + h)))
    far = np.sqrt((far_axis * far_axis).sum(axis=1)) - r
    first = np.flatnonzero(np.r_[True, cell_of[1:] != cell_of[:-1]])
    upper = np.minimum.reduceat(far, first)  # per cell: some ball is nearer than this
    return near <= np.repeat(upper, np.diff(np.r_[first, len(cell_of)])) + blend + 1e-5 * h


def _nearest_lists(pos, ball, lo, h, dims, solid, blend=0.0):
    """Per cell, the EXACT_LIST copies with the nearest centres and the bound of the rest:
    (bound (cells,), cell, slot, near (cells,): the copies not listed are at least this far from
    the centre, inf where the list is exact). For a cell of centre x and half diagonal s,
    copy j is at least |x - c_j| - s - R_j from every point of the cell and at most
    |x - c_j| + s + R_j (|x - c_j| + s - R_j for a solid ball). The copies not found are
    farther than the last found, so at least its centre distance - s - (the largest R) away:
    their bound. And U,
    the least upper bound of the found, bounds the distance to the nearest copy: where the
    bound of the rest is above U, no other copy can be nearest, and a copy found whose least
    distance is above U cannot either (dropped); the list is then exact in the whole cell.
    With blend (a smooth set, whose balls come grown by it), the copies within blend of the
    nearest count too: U + blend takes U's place in both tests."""
    n = len(pos)
    k = min(EXACT_LIST + 1, n)
    nx, ny, nz = dims
    cells = np.arange(nx * ny * nz)
    centre = lo + (np.stack([cells % nx, cells // nx % ny, cells // (nx * ny)], 1) + 0.5) * h
    from scipy.spatial import cKDTree

    dist, idx = cKDTree(pos).query(centre, k=k, workers=-1)  # all cores
    dist, idx = dist.reshape(len(cells), k), idx.reshape(len(cells), k)
    half = math.sqrt(3.0) / 2 * h
    r = ball[idx]
    if k < n:  # the last found is not listed: it is the nearest of the rest
        rest = dist[:, -1] - half - float(ball.max())
        dist, idx, r = dist[:, :-1], idx[:, :-1], r[:, :-1]
    else:
        rest = np.full(len(cells), np.inf)
    upper = (dist + half + (-r if solid else r)).min(axis=1) + 1e-5 * h
    reach = upper + blend
    listed = (dist - half - r <= reach[:, None]) | (rest <= reach)[:, None]
    bound = np.where(rest > reach, np.inf, rest * (1 - 1e-6) - 1e-6 * h)
    # the copies not listed, from the centre: beyond the last found (none where exact)
    near = np.where(rest > reach, np.inf, rest + half)
    return bound, np.repeat(cells, listed.sum(axis=1)), idx[listed].astype(np.int64), near


def _nearest_first(cell_of, slot, pos, ball, lo, h, dims) -> np.ndarray:
    """The slots of each cell's list (entries sorted by cell) reordered by key = |x - c| - R,
    the distance from the cell's centre x to the copy's ball, nearest first. A point p of the
    cell is at least key - |p - x| from a copy, so the shader stops at the first entry where
    that exceeds the best distance found: every later entry is at least as far. Keys are
    computed and compared in float32 (the shader's tolerance covers the rounding)."""
    if len(slot) == 0:
        return slot
    nx, ny, nz = dims
    cells = np.arange(nx * ny * nz)  # centres per cell, then per entry: fewer divisions
    centre = (lo + (np.stack([cells % nx, cells // nx % ny, cells // (nx * ny)], 1) + 0.5)
              * h).astype(np.float32)  # fmt: skip
    d = centre[cell_of] - pos[slot]
    key = np.sqrt(np.einsum("ij,ij->i", d, d)) - ball[slot].astype(np.float32)
    bits = key.view(np.uint32)
    # float32 bits to an unsigned integer of the same order (negatives: all bits flipped)
    order_bits = np.where(bits >> 31, ~bits, bits | np.uint32(1 << 31)).astype(np.int64)
    # entries come sorted by cell: a stable sort (timsort) of nearly sorted keys is quick
    order = np.argsort((cell_of.astype(np.int64) << 32) | order_bits, kind="stable")
    return slot[order]


def _empty_space(listed: np.ndarray) -> np.ndarray:
    """Per cell (flat), a lower bound, in cells, on the distance from its points to any point
    of a cell that lists something: max(0, edt - sqrt 3) with edt the distance between cell
    centres (Euclidean distance transform). Grids beyond EDT_CELLS take it over blocks of 2^3
    cells (a block lists something if one of its cells does), in blocks: 8 times less work and
    memory, a bound looser by a few cells (a soft shadow's penumbra reads it far from the
    copies, so the million-ball sheet's 8M cells take the full one: about 1 s)."""
    if listed.all() or not listed.any():
        return np.zeros(listed.size)
    f = 2 if listed.size > EDT_CELLS else 1
    shape = listed.shape
    if f > 1:
        padded = np.zeros([-(-d // f) * f for d in shape], bool)
        padded[: shape[0], : shape[1], : shape[2]] = listed
        z, y, x = (d // f for d in padded.shape)
        listed = padded.reshape(z, f, y, f, x, f).any(axis=(1, 3, 5))
    # a little under, so that rounding to float32 cannot raise it past the true bound
    from scipy.ndimage import distance_transform_edt

    gap = np.maximum(0.0, distance_transform_edt(~listed) - math.sqrt(3.0)) * f * (1 - 1e-6)
    if f > 1:
        gap = gap.repeat(f, 0).repeat(f, 1).repeat(f, 2)[: shape[0], : shape[1], : shape[2]]
    return gap.reshape(-1)


def _nearest_listing(listed: np.ndarray) -> np.ndarray:
    """Per cell (flat), the flat index of the nearest cell (by centres) that lists something:
    itself where it does. An empty cell's texel keeps that cell's start, so its first copy
    (nearest that cell's centre) is the soft shadows' estimate of the nearest copy there."""
    if listed.all() or not listed.any():
        return np.arange(listed.size)
    from scipy.ndimage import distance_transform_edt

    z, y, x = distance_transform_edt(~listed, return_distances=False, return_indices=True)
    nz, ny, nx = listed.shape
    return (x + nx * (y + ny * z)).reshape(-1)


def slots(positions, scales, radius: float, rotations=None, materials=None, blend=0.0):
    """The copies in Morton order: (order, positions, scales, rotations (w >= 0 as given;
    identity where none), materials (-1: the shape's own), each ball's radius grown by
    BLEND_GROW * blend, float64)."""
    positions = np.asarray(positions, np.float32)
    scales = np.asarray(scales, np.float32)
    n = len(positions)
    order = morton_order(positions)
    pos, scale = positions[order], scales[order]
    rot = np.zeros((n, 4), np.float32) if rotations is None else np.asarray(rotations)[order]
    if rotations is None:
        rot[:, 3] = 1.0
    mats = (np.full(n, -1.0, np.float32) if materials is None
            else np.asarray(materials, np.float32)[order])  # fmt: skip
    ball = scale.astype(np.float64) * radius + BLEND_GROW * blend
    return order, pos, scale, rot, mats, ball


def outer_lists(pos, ball, lo_o, h_o, dims_o, box_lo, box_hi, pad, solid, blend):
    """The outer grid's nearest lists, sorted nearest first: (bound, cell, slot, near). It
    serves points outside the inner box, so each bound is at least the inner padding from every
    ball and at least the cell's distance from the balls' box (the nearest-copy bound of a large
    cell can be below zero: it must not read as a surface)."""
    bound_o, cell_o, slot_o, near_o = _nearest_lists(pos, ball, lo_o, h_o, dims_o, solid,
                                                     blend)  # fmt: skip
    nx, ny, _ = dims_o
    cells_o = np.arange(math.prod(dims_o))
    low = lo_o + np.stack([cells_o % nx, cells_o // nx % ny, cells_o // (nx * ny)], 1) * h_o
    gap = np.maximum(np.maximum(box_lo - (low + h_o), low - box_hi), 0.0)
    bound_o = np.maximum(bound_o, np.maximum(np.sqrt((gap * gap).sum(axis=1)),
                                             pad) * (1 - 1e-6))  # fmt: skip
    slot_o = _nearest_first(cell_o, slot_o, pos, ball, lo_o, h_o, dims_o)
    return bound_o, cell_o, slot_o, near_o


def build_grid(positions, scales, radius: float, rotations=None, materials=None, *,
               cell: float | None = None, margin: float | None = None,
               solid: bool = False, blend: float = 0.0) -> Grid:
    """The grid of N copies of a shape that fits in a ball of `radius` about its origin, copy
    i at positions[i] (N, 3) scaled by scales[i] (N,). cell and margin (h and m) are chosen
    from the data unless given. solid: the shape is that ball (sr.spheres), so a copy's
    distance is its ball's and a cell need not list a ball that another is always nearer than
    (dense molecules keep short lists). blend > 0: the copies are a smooth union of that k, and
    every copy within blend of the nearest must be listed. The balls are grown by BLEND_GROW *
    blend, so bounds are of the grown balls (every copy not listed is at least bound + 3k
    away), and where the nearest copy is within 2k of that the list holds every copy that
    blends: near surfaces, whose nearest copy is within 2k (a fold lowers less), always."""
    n = len(positions)
    order, pos, scale, rot, mats, ball = slots(positions, scales, radius, rotations, materials,
                                               blend)  # fmt: skip
    ball_lo, ball_hi = pos - ball[:, None], pos + ball[:, None]
    box_lo, box_hi = ball_lo.min(axis=0), ball_hi.max(axis=0)
    span = box_hi - box_lo
    # the smallest h that keeps the cells within max_cells(n)
    h_cap = (np.prod(span) / max_cells(n)) ** (1 / 3) if cell is None else 0.0
    while cell is None and math.prod(_dims(span, h_cap, MARGINS[0] * h_cap)) > max_cells(n):
        h_cap *= 1.05
    h0 = max(2.0 * float(np.median(ball)), h_cap)

    def trials():  # (h, m): the coarsest cells first, the widest margin first at each
        if cell is not None or margin is not None:
            h = h0 if cell is None else float(cell)
            for f in (MARGINS if margin is None else (None,)):
                yield h, (f * h if margin is None else float(margin))
            return
        h = h0
        while math.prod(_dims(span, h, MARGINS[0] * h)) <= max_cells(n) and h >= 0.05 * h0:
            for f in MARGINS:
                yield h, f * h
            h /= 2 ** (1 / 3)

    ladder = list(trials())
    built = None
    for i, (h, m) in enumerate(ladder):
        h = float(np.float32(h))  # the values the shader sees
        dims = _dims(span, h, m)
        lo = (box_lo - _pads(span, h, m) * h).astype(np.float32).astype(np.float64)
        total = _entries(ball_lo, ball_hi, lo, h, m, dims)
        if total > MAX_ENTRIES or (i < len(ladder) - 1 and total > TARGET_CANDIDATES
                                   * _listing(pos, ball, lo, h, m, dims)):  # fmt: skip
            continue  # lists surely too long on average: not built
        cell_of, slot, total = _lists(ball_lo, ball_hi, lo, h, m, dims, MAX_ENTRIES)
        count = np.bincount(cell_of, minlength=math.prod(dims))
        if solid and count.max() > LONG:  # prune the long lists
            long = np.flatnonzero(count[cell_of] > LONG)
            keep = np.ones(len(cell_of), bool)
            keep[long] = _prune(cell_of[long], slot[long], pos, ball, lo, h, dims, blend)
            cell_of, slot = cell_of[keep], slot[keep]
            total = len(cell_of)
            count = np.bincount(cell_of, minlength=math.prod(dims))
        longest = int(count.max())
        built = (h, m, dims, lo, cell_of, slot, count, longest)
        if longest <= MAX_CANDIDATES and total / max(1, int((count > 0).sum())) \
                <= TARGET_CANDIDATES:  # fmt: skip
            break
    if built is None:
        raise SceneError(f"the instances' grid would need more than {MAX_ENTRIES:,} list "
                         "entries; the copies overlap too much", "instances")
    h, m, dims, lo, cell_of, slot, count, longest = built
    if longest > MAX_CANDIDATES:
        c = np.unravel_index(int(count.argmax()), dims[::-1])[::-1]
        where = lo + (np.asarray(c) + 0.5) * h
        raise SceneError(f"{longest} copies overlap within one grid cell near "
                         f"({where[0]:.4g}, {where[1]:.4g}, {where[2]:.4g}) (at most "
                         f"{MAX_CANDIDATES}); spread them out or merge them",
                         "instances")  # fmt: skip
    bound = (m + _empty_space(count.reshape(dims[::-1]) > 0) * h).astype(np.float32)
    # how far from a cell's centre the copies it does not list are: a margin list's at least
    # m from the cell on some axis, so m + h/2 from its centre; an empty cell's its bound
    near = np.where(count > 0, m + h / 2, bound)
    if math.prod(dims) <= EXACT_CELLS:  # the nearest copies, where their bound is better
        near_bound, cell_x, slot_x, near_x = _nearest_lists(pos, ball, lo, h, dims, solid,
                                                            blend)  # fmt: skip
        better = near_bound > bound
        keep, take = ~better[cell_of], better[cell_x]
        shift = max(1, int(n - 1).bit_length())
        keys = np.concatenate([(cell_of[keep] << shift) | slot[keep],
                               (cell_x[take] << shift) | slot_x[take]])  # fmt: skip
        keys.sort()
        cell_of, slot = keys >> shift, keys & ((1 << shift) - 1)
        count = np.bincount(cell_of, minlength=math.prod(dims))
        bound = np.where(better, np.minimum(near_bound, EXACT), bound).astype(np.float32)
        near = np.where(better, near_x, near)
    slot = _nearest_first(cell_of, slot, pos, ball, lo, h, dims)
    pad = float(_pads(span, h, m).min() * h)  # every ball is at least this far inside the box
    # the outer grid: coarse cells around the inner one, out to REACH, after its cells
    reach = max(REACH, float(span.max()))
    span_o = span + 2 * reach
    h_o = float(np.float32(span_o.max() / OUTER_CELLS))
    dims_o = tuple(int(d) for d in np.ceil(span_o / h_o).astype(np.int64) + 2)
    lo_o = (box_lo - reach - h_o).astype(np.float32).astype(np.float64)
    bound_o, cell_o, slot_o, near_o = outer_lists(pos, ball, lo_o, h_o, dims_o, box_lo, box_hi,
                                                  pad, solid, blend)  # fmt: skip
    count_o = np.bincount(cell_o, minlength=math.prod(dims_o))
    count = np.concatenate([count, count_o])
    candidates = np.concatenate([slot, slot_o]).astype(np.int32)
    start = (np.cumsum(count) - count).astype(np.int32)
    inner = math.prod(dims)
    start[:inner] = start[_nearest_listing(count[:inner].reshape(dims[::-1]) > 0)]
    bound = np.concatenate([bound, np.minimum(bound_o, EXACT)]).astype(np.float32)
    # a little under, so that rounding to float32 cannot raise it past the true bound
    near = np.minimum(np.concatenate([near, near_o]), EXACT)
    near = (near - 1e-6 * np.abs(near) - 1e-6 * h).astype(np.float32)
    return Grid(lo.astype(np.float32), dims, float(h), float(m), pad,
                lo_o.astype(np.float32), dims_o, h_o, reach + h_o, math.prod(dims), pos, scale, rot,
                mats, order.astype(np.int64), start, count.astype(np.int32), bound, candidates,
                near)
