"""The chapter scene in plain NumPy, as a Python user would write it: every pixel at once, and
the marching loops work on the indices of the rays still going (so finished rays cost nothing).
Same objects and constants as chapter.glsl."""

from __future__ import annotations

import numpy as np

F = np.float32
CAM = np.array([0.0, 1.5, 6.0], F)
TARGET = np.array([0.0, 0.0, 0.0], F)
FOV = 45.0
LIGHT = np.array([4.0, 5.0, 3.0], F)
FOG_COLOR = np.array([0.6, 0.7, 0.8], F)
ALBEDO = np.array([[0.7, 0.7, 0.7], [0.8, 0.3, 0.2], [0.2, 0.5, 0.8], [0.9, 0.8, 0.3]], F)


def norm(v):
    return np.sqrt(np.sum(v * v, axis=-1))


def object_distances(p):
    """Ground plane, unit sphere, box, small sphere."""
    d0 = p[..., 1] + F(1.0)
    d1 = norm(p) - F(1.0)
    q = np.abs(p - np.array([-2.2, -0.4, 0.3], F)) - F(0.6)
    d2 = norm(np.maximum(q, F(0))) + np.minimum(np.max(q, axis=-1), F(0))
    d3 = norm(p - np.array([1.7, -0.6, 0.9], F)) - F(0.4)
    return d0, d1, d2, d3


def scene_sdf(p):
    d0, d1, d2, d3 = object_distances(p)
    return np.minimum(np.minimum(d0, d1), np.minimum(d2, d3))


def scene_sdf_id(p):
    ds = np.stack(object_distances(p))
    return ds.min(axis=0), ds.argmin(axis=0)


def get_normal(p):
    e = F(0.001)
    n = np.stack(
        [
            scene_sdf(p + np.array(v, F) * e) - scene_sdf(p - np.array(v, F) * e)
            for v in ((1, 0, 0), (0, 1, 0), (0, 0, 1))
        ],
        axis=-1,
    )
    return n / norm(n)[..., None]


def soft_shadow(ro, rd, mint, maxt, k):
    res = np.ones(len(ro), F)
    t = np.full(len(ro), mint, F)
    idx = np.arange(len(ro))
    for _ in range(64):
        h = scene_sdf(ro[idx] + rd[idx] * t[idx, None])
        res[idx] = np.minimum(res[idx], k * h / t[idx])
        t[idx] += np.clip(h, F(0.02), F(0.1))
        idx = idx[~((h < F(0.001)) | (t[idx] > maxt[idx]))]
        if len(idx) == 0:
            break
    return np.clip(res, F(0), F(1))


def ambient_occlusion(p, n):
    occ = np.zeros(len(p), F)
    scale = F(1.0)
    for i in range(5):
        h = F(0.01 + 0.12 * i)
        d = scene_sdf(p + n * h)
        occ += (h - d) * scale
        scale *= F(0.95)
    return np.clip(F(1) - F(3) * occ, F(0), F(1))


def render(width: int, height: int) -> np.ndarray:
    forward = (TARGET - CAM) / norm(TARGET - CAM)
    right = np.cross(forward, np.array([0, 1, 0], F))
    right /= norm(right)
    up = np.cross(right, forward)
    ys, xs = np.mgrid[0:height, 0:width].astype(F)
    fx, fy = xs + F(0.5), F(height) - ys - F(0.5)
    u = (F(2) * fx - F(width)) / F(height)
    v = (F(2) * fy - F(height)) / F(height)
    focal = F(1.0 / np.tan(np.radians(FOV) * 0.5))
    rd = u[..., None] * right + v[..., None] * up + focal * forward
    rd = (rd / norm(rd)[..., None]).reshape(-1, 3).astype(F)
    n_rays = len(rd)
    t = np.zeros(n_rays, F)
    hit = np.zeros(n_rays, bool)
    idx = np.arange(n_rays)
    for _ in range(256):
        h = scene_sdf(CAM + rd[idx] * t[idx, None])
        hit[idx[h < F(0.001)]] = True
        idx = idx[h >= F(0.001)]
        t[idx] += h[h >= F(0.001)]
        idx = idx[t[idx] <= F(100.0)]
        if len(idx) == 0:
            break
    color = np.tile(FOG_COLOR, (n_rays, 1))
    idx = np.nonzero(hit)[0]
    p = CAM + rd[idx] * t[idx, None]
    n = get_normal(p)
    albedo = ALBEDO[scene_sdf_id(p)[1]]
    to_light = LIGHT - p
    dist = norm(to_light)
    ldir = to_light / dist[:, None]
    diffuse = np.maximum(np.sum(n * ldir, -1), F(0))
    view = -rd[idx]
    half = ldir + view
    half /= norm(half)[:, None]
    spec = np.maximum(np.sum(n * half, -1), F(0)) ** F(32)
    shadow = soft_shadow(p + n * F(0.002), ldir, F(0.02), dist, F(8))
    ao = ambient_occlusion(p, n)
    c = albedo * F(0.15) * ao[:, None] + shadow[:, None] * (
        albedo * diffuse[:, None] + F(0.5) * spec[:, None]
    )
    fog = (F(1) - np.exp(F(-0.05) * t[idx]))[:, None]
    color[idx] = c * (F(1) - fog) + FOG_COLOR * fog
    color = np.clip(color, F(0), F(1)) ** F(1 / 2.2)
    return (color * F(255) + F(0.5)).astype(np.uint8).reshape(height, width, 3)
