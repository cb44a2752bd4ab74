"""A bounding volume hierarchy over instances, built with vectorised NumPy (no loop per row).

The instances are sorted along a Morton curve and cut into leaves of LEAF_SIZE; the leaves are
the bottom level of a complete binary tree in heap order (node n has children 2n+1 and 2n+2;
the leaves are nodes 2^levels - 1 ... 2^(levels+1) - 2), padded with empty leaves, so the tree
needs no pointers and its arrays are the textures the shader reads as they are. Each node's box
holds the bounding balls of its instances.

Both runtimes search it the same way (library/instances.glsl and instances.py): a node whose
box is farther than the nearest distance found so far cannot hold a nearer instance, because
each instance's distance is taken as at least the distance to its bounding ball. The result is
the exact minimum over all instances whatever order the nodes are visited in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEAF_SIZE = 8  # instances per leaf: fewer levels, independent fetches within a leaf
MAX_LEVELS = 30  # the search keeps one bit per level in a 32-bit int
EMPTY = np.float32(1e18)  # the box of an empty leaf: farther than anything (squared: finite)
TEXTURE_SHIFT = 12  # the data textures are 2^12 = 4096 texels wide: entry i is at
TEXTURE_WIDTH = 1 << TEXTURE_SHIFT  # (i & 4095, i >> 12), no integer division in the shader


@dataclass(frozen=True, eq=False)
class BVH:
    """levels: depth of the leaves; node_min/node_max (nodes, 3); the instance slots in leaf
    order (2^levels * LEAF_SIZE, an empty slot has scale 0): positions (S, 3), scales (S,),
    rotations (S, 4) unit quaternions with w >= 0, materials (S,) (-1: the shape's own),
    index (S,) the instance each slot holds (-1 when empty)."""

    levels: int
    node_min: np.ndarray
    node_max: np.ndarray
    positions: np.ndarray
    scales: np.ndarray
    rotations: np.ndarray
    materials: np.ndarray
    index: np.ndarray

    @property
    def first_leaf(self) -> int:
        return (1 << self.levels) - 1

    def textures(self) -> tuple[np.ndarray, np.ndarray]:
        """(instances, nodes) as RGBA float32 images of TEXTURE_WIDTH texels a row:
        instance slot i = texels 2i (position, scale) and 2i+1 (rotation xyz, material);
        node n = texels 2n (box min) and 2n+1 (box max)."""
        slots = np.concatenate([self.positions, self.scales[:, None], self.rotations[:, :3],
                                self.materials[:, None]], axis=1)  # fmt: skip
        nodes = np.concatenate([self.node_min, np.zeros((len(self.node_min), 1), np.float32),
                                self.node_max, np.zeros((len(self.node_max), 1), np.float32)],
                               axis=1)  # fmt: skip
        return _image(slots.reshape(-1, 4)), _image(nodes.reshape(-1, 4))


def _image(texels: np.ndarray) -> np.ndarray:
    rows = -(-len(texels) // TEXTURE_WIDTH)
    out = np.zeros((rows * TEXTURE_WIDTH, 4), np.float32)
    out[: len(texels)] = texels
    return out.reshape(rows, TEXTURE_WIDTH, 4)


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """10-bit integers with two zero bits after each bit (for 3-D Morton codes)."""
    v = v.astype(np.uint64) & np.uint64(0x3FF)
    for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


def morton_order(points: np.ndarray) -> np.ndarray:
    """The order of the points along a Z-order curve over their bounding box."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    q = np.clip((points - lo) / span * 1023.0, 0, 1023).astype(np.uint64)
    code = (_spread_bits(q[:, 0]) << np.uint64(2)) | (_spread_bits(q[:, 1]) << np.uint64(1)) \
        | _spread_bits(q[:, 2])  # fmt: skip
    return np.argsort(code, kind="stable")


def build_bvh(positions, scales, radius: float, rotations=None, materials=None) -> BVH:
    """The BVH of N copies of a shape that fits in a ball of `radius` about its origin, copy i
    at positions[i] (N, 3) scaled by scales[i] (N,)."""
    positions = np.asarray(positions, np.float32)
    scales = np.asarray(scales, np.float32)
    n = len(positions)
    leaves = -(-n // LEAF_SIZE)
    levels = max(0, int(np.ceil(np.log2(leaves)))) if leaves > 1 else 0
    if levels > MAX_LEVELS:
        raise ValueError(f"too many instances for one tree: {n}")
    slots = (1 << levels) * LEAF_SIZE
    order = morton_order(positions)

    def slotted(values, fill, width=None):
        shape = (slots,) if width is None else (slots, width)
        out = np.full(shape, fill, np.float32)
        out[:n] = values[order]
        return out

    index = np.full(slots, -1, np.int64)
    index[:n] = order
    pos = slotted(positions, 0.0, 3)
    scale = slotted(scales, 0.0)
    ball = scale * np.float32(radius)
    rot = slotted(np.zeros((n, 4), np.float32) if rotations is None else rotations, 0.0, 4)
    rot[:n, 3] = 1.0 if rotations is None else rot[:n, 3]
    mats = slotted(np.full(n, -1.0, np.float32) if materials is None else materials, -1.0)
    lo = np.where(index[:, None] >= 0, pos - ball[:, None], EMPTY)
    hi = np.where(index[:, None] >= 0, pos + ball[:, None], -EMPTY)
    level_min = [lo.reshape(-1, LEAF_SIZE, 3).min(axis=1)]
    level_max = [hi.reshape(-1, LEAF_SIZE, 3).max(axis=1)]
    while len(level_min[0]) > 1:  # pairs of boxes, up to the root
        level_min.insert(0, level_min[0].reshape(-1, 2, 3).min(axis=1))
        level_max.insert(0, level_max[0].reshape(-1, 2, 3).max(axis=1))
    return BVH(levels, np.concatenate(level_min).astype(np.float32),
               np.concatenate(level_max).astype(np.float32), pos, scale, rot, mats,
               index)  # fmt: skip
