"""NumPy twins of instances.glsl, and the twin of the sceneInstances<j> that codegen writes.

A texture is an (rows, width, 4) float32 array, as uploaded. The search is the shader's, turned
breadth first so that it runs on many points at once: every (point, node) pair whose box is
nearer than the point's best distance so far (or holds the point) is opened, level by level,
and the leaves reached are evaluated. It finds the same minimum as the depth-first shader
(each copy's distance is taken as at least the distance to its bounding ball, so a pruned node
can hold no nearer copy, whatever the order), with the same tie rule (the lower slot wins).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..bvh import LEAF_SIZE, TEXTURE_SHIFT, TEXTURE_WIDTH
from .operators import cross
from .primitives import _f, dot, length

F32 = np.float32
#: points searched together: bounds the (point, node) pairs held at once
SEARCH_BATCH = 4096


def texelOf(i) -> tuple[np.ndarray, np.ndarray]:
    i = np.asarray(i)
    return i & (TEXTURE_WIDTH - 1), i >> TEXTURE_SHIFT


def fetchTexel(t: np.ndarray, i) -> np.ndarray:
    # texelOf's (x, y) of a row-by-row texture is entry i of the flattened texels
    return t.reshape(-1, 4)[i]


def boxDistance(p, lo, hi) -> np.ndarray:
    return length(np.maximum(np.maximum(_f(lo) - _f(p), _f(p) - _f(hi)), F32(0.0)))


def nodeDistance(nodes: np.ndarray, n, p) -> np.ndarray:
    n = np.asarray(n)
    return boxDistance(p, fetchTexel(nodes, 2 * n)[..., :3], fetchTexel(nodes, 2 * n + 1)[..., :3])


def quatRotate(q, v) -> np.ndarray:
    q, v = _f(q), _f(v)
    t = F32(2.0) * cross(q[..., :3], v)
    return v + q[..., 3:4] * t + cross(q[..., :3], t)


def instanceLocal(a, b, p) -> np.ndarray:
    a, b, p = _f(a), _f(b), _f(p)
    w = np.sqrt(np.maximum(F32(1.0) - dot(b[..., :3], b[..., :3]), F32(0.0)))
    q = np.concatenate([-b[..., :3], w[..., None]], axis=-1)
    return quatRotate(q, p - a[..., :3]) / a[..., 3:4]


def _leaf_candidates(data, first_leaf, p, pts, node, radius, shape):
    """(point, distance, material, slot) of every filled slot of the leaves `node`."""
    slot = ((node - first_leaf) * LEAF_SIZE)[:, None] + np.arange(LEAF_SIZE)
    pts, slot = np.repeat(pts, LEAF_SIZE), slot.reshape(-1)
    a, b = fetchTexel(data, 2 * slot), fetchTexel(data, 2 * slot + 1)
    filled = a[:, 3] != 0.0
    pts, slot, a, b = pts[filled], slot[filled], a[filled], b[filled]
    q = p[pts]
    d = shape(instanceLocal(a, b, q))
    dist = np.maximum(d[:, 0] * a[:, 3], length(q - a[:, :3]) - a[:, 3] * F32(radius))
    return pts, dist, np.where(b[:, 3] < 0.0, d[:, 1], b[:, 3]), slot


def _nearest(p, pts, dist, mat, slot, best):
    """Fold candidates into best = (distance, material, slot) per point: lower distance wins,
    then the lower slot."""
    d = best[:, 0].copy()
    np.minimum.at(d, pts, dist)
    tied = dist == d[pts]
    s = np.where(d < best[:, 0], np.inf, best[:, 2]).astype(F32)  # a nearer one: old slot out
    slot = slot.astype(F32)
    np.minimum.at(s, pts[tied], slot[tied])
    win = tied & (slot == s[pts])
    best[pts[win], 1] = mat[win]
    best[:, 0], best[:, 2] = d, s


def nearestInstance(p, data: np.ndarray, nodes: np.ndarray, levels: int, radius: float,
                    shape: Callable) -> np.ndarray:
    """vec2(distance, material id) of the nearest copy at points p (N, 3): the twin of the
    generated sceneInstances<j>; shape(q) is the copied shape's vec2 function."""
    p = _f(p)
    out = np.empty(p.shape[:-1] + (2,), F32)
    flat, flat_out = p.reshape(-1, 3), out.reshape(-1, 2)
    for i in range(0, len(flat), SEARCH_BATCH):
        flat_out[i : i + SEARCH_BATCH] = _search(flat[i : i + SEARCH_BATCH], data, nodes,
                                                 levels, radius, shape)  # fmt: skip
    return out


def _search(p, data, nodes, levels, radius, shape) -> np.ndarray:
    n = len(p)
    first_leaf = (1 << levels) - 1
    best = np.tile(np.array([1e30, 0.0, np.inf], F32), (n, 1))
    # a first leaf by the nearer child at every level: a good bound to prune with
    node = np.zeros(n, np.int64)
    for _ in range(levels):
        child = 2 * node + 1
        node = np.where(nodeDistance(nodes, child, p) <= nodeDistance(nodes, child + 1, p),
                        child, child + 1)  # fmt: skip
    _nearest(p, *_leaf_candidates(data, first_leaf, p, np.arange(n), node, radius, shape), best)
    pts, node = np.arange(n), np.zeros(n, np.int64)
    for level in range(levels + 1):
        box = nodeDistance(nodes, node, p[pts])
        keep = (box < best[pts, 0]) | (box <= 0.0)  # inside a copy: a deeper one may be here
        pts, node = pts[keep], node[keep]
        if level < levels:
            pts, node = np.repeat(pts, 2), (2 * np.repeat(node, 2) + 1) + np.tile([0, 1], len(node))
    if len(pts):
        _nearest(p, *_leaf_candidates(data, first_leaf, p, pts, node, radius, shape), best)
    return best[:, :2]
