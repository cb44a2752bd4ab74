"""Instanced shapes: N copies of one shape, placed by NumPy arrays, combined by a hard union.

``sr.instances(shape, positions, rotations=..., scales=..., colors=...)`` and the sphere fast
path ``sr.spheres(centers, radii, colors=...)`` make one node of the scene tree however large N
is. Its arrays become scene data (textures the shader reads, see program.py and
library/instances.glsl), not code: the shader is the same for 10 instances and for a million,
and changing the arrays never recompiles.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np

from .color import parse_color
from .errors import SceneError
from .params import Param, check_number
from .sdf import SDF, OpSpec, _register, bounding_radius, require_sdf

#: at most this many distinct instance colours: each becomes a material, and the material
#: table is a uniform array (GL 4.3 guarantees only 512 uniform components to a compute shader)
MAX_INSTANCE_COLORS = 64


class InstanceData:
    """The validated per-instance arrays of one instances node (float32, C order):
    positions (N, 3), scales (N,), rotations (N, 4) unit quaternions (x, y, z, w) with w >= 0
    or None, colors (N, 3) linear RGB or None. Equal when the arrays are equal."""

    __slots__ = ("positions", "scales", "rotations", "colors", "_digest")

    def __init__(self, positions, scales, rotations, colors):
        self.positions, self.scales = positions, scales
        self.rotations, self.colors = rotations, colors
        h = hashlib.sha256()
        for a in (positions, scales, rotations, colors):
            h.update(b"-" if a is None else a.tobytes())
        self._digest = h.digest()

    def __len__(self) -> int:
        return len(self.positions)

    def __eq__(self, other):
        return isinstance(other, InstanceData) and self._digest == other._digest

    def __hash__(self):
        return hash(self._digest)

    def __repr__(self):
        extra = "".join(f", {n}" for n in ("rotations", "colors") if getattr(self, n) is not None)
        return f"InstanceData(N={len(self)}{extra})"


def _array(x, name: str, columns: int | None) -> np.ndarray:
    """A float32 array of shape (N, columns) (or (N,)), finite, without a loop per row."""
    where = f"instances.{name}"
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise SceneError(f"must be an array of numbers, got {type(x).__name__}", where) from None
    want = (columns,) if columns else ()
    if a.ndim != 1 + len(want) or a.shape[1:] != want:
        shape = f"(N, {columns})" if columns else "(N,)"
        raise SceneError(f"must have shape {shape}, got {a.shape}", where)
    bad = ~np.isfinite(a)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise SceneError(f"row {row} is not finite ({a[row].tolist()})", where)
    if np.abs(a).max(initial=0.0) > 1e30:
        raise SceneError("values must stay within float32 range (|x| <= 1e30)", where)
    return np.ascontiguousarray(a, dtype=np.float32)


def _per_instance(x, name: str, n: int, columns: int | None) -> np.ndarray | None:
    if x is None:
        return None
    a = _array(x, name, columns)
    if len(a) != n:
        raise SceneError(f"has {len(a)} rows but there are {n} positions", f"instances.{name}")
    return a


def _scales(x, n: int) -> np.ndarray:
    if x is None:
        return np.ones(n, np.float32)
    if isinstance(x, Param):
        raise SceneError("per-instance scales cannot be a Param", "instances.scales")
    if np.ndim(x) == 0:
        x = np.full(n, float(check_number(x, "instances.scales", positive=True)))
    s = _per_instance(x, "scales", n, None)
    if (s <= 0).any():
        row = int(np.argmax(s <= 0))
        raise SceneError(f"must be > 0, row {row} is {float(s[row]):.7g}", "instances.scales")
    return s


def _rotations(x, n: int) -> np.ndarray | None:
    """Unit quaternions (x, y, z, w), w >= 0 (q and -q are the same rotation), so the shader
    can rebuild w from xyz and keep the fourth texel channel for the material."""
    q = _per_instance(x, "rotations", n, 4)
    if q is None:
        return None
    length = np.linalg.norm(q.astype(np.float64), axis=1)
    if (length < 1e-6).any():
        row = int(np.argmax(length < 1e-6))
        raise SceneError(f"row {row} is not a rotation (a zero quaternion)", "instances.rotations")
    q = q / length[:, None]
    q[q[:, 3] < 0] *= -1.0
    return np.ascontiguousarray(q, dtype=np.float32)


def unique_rows(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, inverse) as np.unique(c, axis=0, return_inverse=True) gives them (rows sorted),
    for float32 (N, 3) arrays of few distinct rows: a 1-D unique of a hash of each row's bits,
    checked row by row (a collision falls back to the general unique). 20x faster at 10^6."""
    c = np.ascontiguousarray(c, np.float32)
    bits = c.view(np.uint32).astype(np.uint64)
    mix = (bits[:, 0] * np.uint64(0x9E3779B97F4A7C15)) \
        ^ (bits[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F)) \
        ^ (bits[:, 2] * np.uint64(0x165667B19E3779F9))  # fmt: skip
    _, first, inverse = np.unique(mix, return_index=True, return_inverse=True)
    if not (c == c[first[inverse]]).all():
        rows, inverse = np.unique(c, axis=0, return_inverse=True)
        return rows, inverse.reshape(-1)
    order = np.lexsort(c[first].T[::-1])  # the rows sorted as np.unique sorts them
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return c[first[order]], rank[inverse.reshape(-1)]


def _colors(x, n: int) -> np.ndarray | None:
    if x is None:
        return None
    if isinstance(x, str) or (np.ndim(x) == 1 and len(x) == 3 and n != 3):
        return np.tile(np.asarray(parse_color(x, "instances.colors"), np.float32), (n, 1))
    c = _per_instance(x, "colors", n, 3)
    if (c < 0).any():
        raise SceneError("colours must be >= 0 (linear RGB)", "instances.colors")
    if len(unique_rows(c)[0]) > MAX_INSTANCE_COLORS:
        raise SceneError(f"at most {MAX_INSTANCE_COLORS} distinct colours (each becomes a "
                         "material); quantize them to a palette", "instances.colors")
    return c


def instances(shape, positions, *, rotations=None, scales=None, colors=None, k=0.0,
              radius=None, inline=None) -> SDF:
    """N copies of `shape`, copy i moved to positions[i] (N, 3), turned by rotations[i] (unit
    quaternions x, y, z, w; optional), scaled by scales[i] (optional; one number for all), and
    coloured colors[i] (linear RGB (N, 3) or one colour; optional: the shape's own material).
    The copies are combined by a hard union, or with k > 0 by a smooth one (molecular-surface
    style: where copies come within k of each other they blend; the nearest copies, at most
    BLEND_MAX at a point, fold in order of distance with the library's smooth union, so the
    result does not depend on the copies' order; colours stay the nearest copy's). `radius`
    overrides the radius of the ball about
    the shape's origin that holds it (found from the shape tree; needed only where it is
    unbounded or unknown). inline: None chooses (a few copies are written out as an ordinary
    union, which is faster; more become data), True or False forces one way."""
    shape = require_sdf(shape, "instances.shape")
    if isinstance(k, Param):  # the grid's lists are built for one k
        raise SceneError("must be a number, not a Param (the grid is built for one k)",
                         "instances.k")
    k = float(check_number(k, "instances.k", nonnegative=True))
    pos = _array(positions, "positions", 3)
    n = len(pos)
    if n == 0:
        raise SceneError("needs at least one position", "instances.positions")
    data = InstanceData(pos, _scales(scales, n), _rotations(rotations, n), _colors(colors, n))
    r = bounding_radius(shape) if radius is None else float(
        check_number(radius, "instances.radius", positive=True))
    if not math.isfinite(r):
        raise SceneError("the shape is unbounded or its size is not known; give radius= (the "
                         "radius of a ball about its origin that holds it)", "instances.shape")
    if inline not in (None, True, False):
        raise SceneError(f"must be None, True or False, got {inline!r}", "instances.inline")
    return SDF("instances", {"data": data, "radius": r, "inline": inline, "k": k}, (shape,))


def spheres(centers, radii=1.0, *, colors=None, k=0.0, inline=None) -> SDF:
    """Spheres at centers (N, 3) with radii (N,) or one radius: the molecule and particle case
    (instances of a unit sphere, scaled); k > 0 blends them (a molecular surface)."""
    from .primitives import sphere

    try:
        return instances(sphere(1.0), centers, scales=radii, colors=colors, k=k, radius=1.0,
                         inline=inline)
    except SceneError as e:   # named as the caller wrote them: radii, not scales
        names = {"instances.scales": "spheres.radii", "instances.positions": "spheres.centers"}
        where = names.get(e.where, (e.where or "").replace("instances.", "spheres.", 1))
        raise SceneError(str(e)[len(e.where) + 2:] if e.where else str(e), where) from None


#: at most this many copies blend at a point of a smooth instance set (the nearest ones)
BLEND_MAX = 8

_register(OpSpec("instances", "instances", instances))
