"""The chapter scene with Numba: one pixel per iteration of a `prange` loop over rows, scalar
code straight from the chapter. Same objects and constants as chapter.glsl."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=False, fastmath=False)
def _sdf_id(x, y, z):
    d = y + 1.0
    mid = 0
    d1 = math.sqrt(x * x + y * y + z * z) - 1.0
    if d1 < d:
        d, mid = d1, 1
    qx, qy, qz = abs(x + 2.2) - 0.6, abs(y + 0.4) - 0.6, abs(z - 0.3) - 0.6
    mx, my, mz = max(qx, 0.0), max(qy, 0.0), max(qz, 0.0)
    d2 = math.sqrt(mx * mx + my * my + mz * mz) + min(max(qx, max(qy, qz)), 0.0)
    if d2 < d:
        d, mid = d2, 2
    dx, dy, dz = x - 1.7, y + 0.6, z - 0.9
    d3 = math.sqrt(dx * dx + dy * dy + dz * dz) - 0.4
    if d3 < d:
        d, mid = d3, 3
    return d, mid


@njit(cache=False)
def _sdf(x, y, z):
    return _sdf_id(x, y, z)[0]


@njit(parallel=True, cache=False)
def _render(width, height, out):
    cam = (0.0, 1.5, 6.0)
    light = (4.0, 5.0, 3.0)
    fog_c = (0.6, 0.7, 0.8)
    albedo = np.array([[0.7, 0.7, 0.7], [0.8, 0.3, 0.2], [0.2, 0.5, 0.8], [0.9, 0.8, 0.3]])
    fx, fy, fz = -cam[0], -cam[1], -cam[2]
    fl = math.sqrt(fx * fx + fy * fy + fz * fz)
    fx, fy, fz = fx / fl, fy / fl, fz / fl
    rx, ry, rz = -fz, 0.0, fx  # cross(forward, (0,1,0))
    rl = math.sqrt(rx * rx + rz * rz)
    rx, rz = rx / rl, rz / rl
    ux, uy, uz = ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx
    focal = 1.0 / math.tan(math.radians(45.0) * 0.5)
    for row in prange(height):
        for col in range(width):
            u = (2.0 * (col + 0.5) - width) / height
            v = (2.0 * (height - row - 0.5) - height) / height
            dx = u * rx + v * ux + focal * fx
            dy = u * ry + v * uy + focal * fy
            dz = u * rz + v * uz + focal * fz
            dl = math.sqrt(dx * dx + dy * dy + dz * dz)
            dx, dy, dz = dx / dl, dy / dl, dz / dl
            t = 0.0
            hit = False
            for _ in range(256):
                h = _sdf(cam[0] + dx * t, cam[1] + dy * t, cam[2] + dz * t)
                if h < 0.001:
                    hit = True
                    break
                t += h
                if t > 100.0:
                    break
            cr, cg, cb = fog_c
            if hit:
                px, py, pz = cam[0] + dx * t, cam[1] + dy * t, cam[2] + dz * t
                e = 0.001
                nx = _sdf(px + e, py, pz) - _sdf(px - e, py, pz)
                ny = _sdf(px, py + e, pz) - _sdf(px, py - e, pz)
                nz = _sdf(px, py, pz + e) - _sdf(px, py, pz - e)
                nl = math.sqrt(nx * nx + ny * ny + nz * nz)
                nx, ny, nz = nx / nl, ny / nl, nz / nl
                mid = _sdf_id(px, py, pz)[1]
                ar, ag, ab = albedo[mid, 0], albedo[mid, 1], albedo[mid, 2]
                lx, ly, lz = light[0] - px, light[1] - py, light[2] - pz
                ldist = math.sqrt(lx * lx + ly * ly + lz * lz)
                lx, ly, lz = lx / ldist, ly / ldist, lz / ldist
                diffuse = max(nx * lx + ny * ly + nz * lz, 0.0)
                hx, hy, hz = lx - dx, ly - dy, lz - dz
                hl = math.sqrt(hx * hx + hy * hy + hz * hz)
                spec = max((nx * hx + ny * hy + nz * hz) / hl, 0.0) ** 32.0
                # soft shadow
                ox, oy, oz = px + nx * 0.002, py + ny * 0.002, pz + nz * 0.002
                res, st = 1.0, 0.02
                for _ in range(64):
                    h = _sdf(ox + lx * st, oy + ly * st, oz + lz * st)
                    res = min(res, 8.0 * h / st)
                    st += min(max(h, 0.02), 0.1)
                    if h < 0.001 or st > ldist:
                        break
                shadow = min(max(res, 0.0), 1.0)
                # ambient occlusion
                occ, sc = 0.0, 1.0
                for i in range(5):
                    hh = 0.01 + 0.12 * i
                    occ += (hh - _sdf(px + nx * hh, py + ny * hh, pz + nz * hh)) * sc
                    sc *= 0.95
                ao = min(max(1.0 - 3.0 * occ, 0.0), 1.0)
                fog = 1.0 - math.exp(-0.05 * t)
                cr = (ar * 0.15 * ao + shadow * (ar * diffuse + 0.5 * spec)) * (1 - fog) + fog_c[
                    0
                ] * fog
                cg = (ag * 0.15 * ao + shadow * (ag * diffuse + 0.5 * spec)) * (1 - fog) + fog_c[
                    1
                ] * fog
                cb = (ab * 0.15 * ao + shadow * (ab * diffuse + 0.5 * spec)) * (1 - fog) + fog_c[
                    2
                ] * fog
            out[row, col, 0] = int(min(max(cr, 0.0), 1.0) ** (1 / 2.2) * 255 + 0.5)
            out[row, col, 1] = int(min(max(cg, 0.0), 1.0) ** (1 / 2.2) * 255 + 0.5)
            out[row, col, 2] = int(min(max(cb, 0.0), 1.0) ** (1 / 2.2) * 255 + 0.5)


def render(width: int, height: int) -> np.ndarray:
    out = np.empty((height, width, 3), np.uint8)
    _render(width, height, out)
    return out
