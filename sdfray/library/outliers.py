"""NumPy twin of outliers.glsl: the outlier pass's test, over a whole picture (h, w, 3) at
once where the GLSL reads a 5 x 5 block per pixel."""

from __future__ import annotations

import numpy as np

from .primitives import _f
from .uniforms import Globals


def aaIsolated(g: Globals, first) -> np.ndarray:
    """(h, w) bool: the pixels of the first picture (h, w, 3) that differ from all 8 of their
    neighbours by more than u_aaOutlier in their most different channel (never one on the
    border)."""
    first = _f(first)
    h, w = first.shape[:2]
    out = np.zeros((h, w), bool)
    if h < 3 or w < 3:
        return out
    centre = first[1:-1, 1:-1]
    inner = np.ones((h - 2, w - 2), bool)
    for k in range(9):
        if k == 4:
            continue
        dy, dx = k // 3 - 1, k % 3 - 1
        d = np.abs(centre - first[1 + dy : h - 1 + dy, 1 + dx : w - 1 + dx]).max(axis=-1)
        inner &= ~(d <= g.u_aaOutlier)
    out[1:-1, 1:-1] = inner
    return out


def aaNearOutlier(g: Globals, first) -> np.ndarray:
    """(h, w) bool: the pixels that are an outlier or beside one (shaded again)."""
    isolated = aaIsolated(g, first)
    h, w = isolated.shape
    padded = np.pad(isolated, 1)
    near = np.zeros((h, w), bool)
    for k in range(9):
        dy, dx = k // 3 - 1, k % 3 - 1
        near |= padded[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]
    return near
