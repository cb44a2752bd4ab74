"""NumPy twins of instances.glsl, and the twin of the sceneInstances<j> that codegen writes.

A texture is an (rows, width, channels) array, as uploaded (float32 data, int32 cells and
lists). nearestInstance follows the generated GLSL line by line, over many points at once: a
point's cell, its bound, then its candidates, nearest first, each step under the mask of the
points it still applies to (the shader's `if`s and `break`), with the same tie rule (the lower
slot wins).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..grid import TEXTURE_SHIFT, TEXTURE_WIDTH
from ..scene.instances import BLEND_MAX
from .operators import cross, opSmoothUnion
from .primitives import _f, dot, length

F32 = np.float32


def texelOf(i) -> tuple[np.ndarray, np.ndarray]:
    i = np.asarray(i)
    return i & (TEXTURE_WIDTH - 1), i >> TEXTURE_SHIFT


def fetchTexel(t: np.ndarray, i) -> np.ndarray:
    # texelOf's (x, y) of a row-by-row texture is entry i of the flattened texels
    return t.reshape(-1, t.shape[-1])[i]


def fetchCell(t: np.ndarray, i) -> np.ndarray:
    return t.reshape(-1, 4)[i]


def fetchCandidate(t: np.ndarray, i) -> np.ndarray:
    return t.reshape(-1)[i]


def gridCoord(p, lo, h, dims) -> np.ndarray:
    dims = np.asarray(dims).astype(np.int64)
    return np.clip(np.floor((_f(p) - _f(lo)) / _f(h)).astype(np.int64), 0, dims - 1)


def boxDistance(p, lo, hi) -> np.ndarray:
    return length(np.maximum(np.maximum(_f(lo) - _f(p), _f(p) - _f(hi)), F32(0.0)))


def quatRotate(q, v) -> np.ndarray:
    q, v = _f(q), _f(v)
    t = F32(2.0) * cross(q[..., :3], v)
    return v + q[..., 3:4] * t + cross(q[..., :3], t)


def instanceLocal(a, b, p) -> np.ndarray:
    a, b, p = _f(a), _f(b), _f(p)
    w = np.sqrt(np.maximum(F32(1.0) - dot(b[..., :3], b[..., :3]), F32(0.0)))
    q = np.concatenate([-b[..., :3], w[..., None]], axis=-1)
    return quatRotate(q, p - a[..., :3]) / a[..., 3:4]


def blendInsert(w: np.ndarray, d: np.ndarray) -> None:
    """In place, per row: d takes the last place of the ascending w if nearer, then sinks."""
    take = d < w[:, -1]
    w[take, -1] = d[take]
    for i in range(w.shape[1] - 1, 0, -1):
        swap = w[:, i] < w[:, i - 1]
        w[swap, i], w[swap, i - 1] = w[swap, i - 1], w[swap, i]


def blendFold(w: np.ndarray, k) -> np.ndarray:
    res = w[:, 0].copy()
    for i in range(1, w.shape[1]):
        kept = w[:, i] < F32(1e29)
        pair = opSmoothUnion(_vec2(res[kept]), _vec2(w[kept, i]), F32(k))
        res[kept] = pair[:, 0]
    return res


def _vec2(d: np.ndarray) -> np.ndarray:
    return np.stack([d, np.zeros_like(d)], axis=-1)


def _cells_of(flat, cells, lo, hi, dims, h, outer_lo, outer_hi, outer_dims, outer_h,
              outer_first):
    """Where the points (N, 3) are in an instance set's grids, as sceneInstances<j> finds it:
    outside (the outer box's distance, -1 in the inner box), the indices of the points inside
    the outer box, and for those: the points, whether in the inner grid, their grid's corner,
    cell edge and dims, cell coordinates, cell texel, cell centre, distance to it and the
    rounding tolerance."""
    inner = boxDistance(flat, lo, hi) <= F32(0.0)
    outside = np.where(inner, F32(-1.0), boxDistance(flat, outer_lo, outer_hi))
    inside = np.flatnonzero(~(outside > F32(0.0)))
    q, at_inner = flat[inside], inner[inside]
    # the grid of each point: the inner one in its box, else the outer one
    g_lo = np.where(at_inner[:, None], _f(lo), _f(outer_lo))
    g_h = np.where(at_inner, F32(h), F32(outer_h))[:, None]
    g_dims = np.where(at_inner[:, None], np.asarray(dims), np.asarray(outer_dims)).astype(np.int64)
    g = gridCoord(q, g_lo, g_h, g_dims)
    first = np.where(at_inner, 0, int(outer_first))
    cell = fetchCell(cells, first + g[:, 0] + g_dims[:, 0] * (g[:, 1] + g_dims[:, 1] * g[:, 2]))
    x = g_lo + (g.astype(F32) + F32(0.5)) * g_h
    sep = length(q - x)
    tol = F32(1e-5) * (np.abs(x).sum(axis=1, dtype=F32) + g_h[:, 0])
    return outside, inside, q, at_inner, g_lo, g_h, g_dims, g, cell, x, sep, tol


def nearestInstance(p, data: np.ndarray, cells: np.ndarray, candidates: np.ndarray, lo, hi,
                    dims, h: float, outer_lo, outer_hi, outer_dims, outer_h: float,
                    outer_pad: float, outer_first: int, pad: float, radius: float,
                    shape: Callable, solid: bool = False, k: float = 0.0) -> np.ndarray:
    """vec2(distance, material id) of the nearest copy at points p (..., 3), or with k > 0 of
    the smooth union of the copies: the twin of the generated sceneInstances<j>; shape(q) is
    the copied shape's vec2 function; solid: the shape is its ball (the search codegen writes
    for sr.spheres)."""
    p = _f(p)
    flat = p.reshape(-1, 3)
    radius, K = F32(radius), F32(k)
    outside, inside, q, at_inner, g_lo, g_h, g_dims, g, cell, x, sep, tol = _cells_of(
        flat, cells, lo, hi, dims, h, outer_lo, outer_hi, outer_dims, outer_h, outer_first)
    best = np.stack([outside + F32(outer_pad) + K, np.zeros_like(outside)], axis=-1)
    beyond = np.where(at_inner, F32(-1e30), boxDistance(q, lo, hi) + F32(pad))
    bound = np.maximum(cell[:, 2].astype(np.int32).view(F32),
                       np.maximum(cell[:, 3].astype(np.int32).view(F32) - sep, beyond) - tol)
    b_in = np.stack([bound + F32(3.0) * K, np.zeros(len(q), F32)], axis=-1)
    best_slot = np.full(len(q), 1 << 30, np.int64)
    smooth = k > 0.0
    window = np.full((len(q), BLEND_MAX), F32(1e30), F32) if smooth else None
    end = cell[:, 0].astype(np.int64) + cell[:, 1]
    searching = np.ones(len(q), bool)  # not yet ended by the break
    for n in range(int(cell[:, 1].max(initial=0))):
        e = cell[:, 0] + n
        live = np.flatnonzero(searching & (e < end))  # for (e = cell.x; e < end; e++)
        if len(live) == 0:
            break
        slot = fetchCandidate(candidates, e[live]).astype(np.int64)
        a = fetchTexel(data, 2 * slot)
        reach = a[:, 3] * radius
        key = length(x[live] - a[:, :3]) - reach
        stop = key - sep[live] > b_in[live, 0] + K + tol[live] + F32(1e-5) * (
            np.abs(key) + np.abs(b_in[live, 0]))
        searching[live[stop]] = False  # break
        keep = ~stop
        live, slot, a, reach = live[keep], slot[keep], a[keep], reach[keep]
        ball = length(q[live] - a[:, :3]) - reach
        near = ball < b_in[live, 0] + K if smooth else ball <= b_in[live, 0]
        if solid:
            live, slot, dist, mat = live[near], slot[near], ball[near], None
        else:
            live, slot, a, ball = live[near], slot[near], a[near], ball[near]
            if len(live) == 0:
                continue
            b = fetchTexel(data, 2 * slot + 1)
            d = shape(instanceLocal(a, b, q[live]))
            dist = np.maximum(d[:, 0] * a[:, 3], ball)
            mat = np.where(b[:, 3] < F32(0.0), d[:, 1], b[:, 3])
        if smooth:
            inside_k = dist < b_in[live, 0] + K
            live, slot, dist = live[inside_k], slot[inside_k], dist[inside_k]
            mat = None if mat is None else mat[inside_k]
            part = window[live]
            blendInsert(part, dist)
            window[live] = part
        win = (dist < b_in[live, 0]) | ((dist == b_in[live, 0]) & (slot < best_slot[live]))
        b_in[live[win], 0] = dist[win]
        if mat is not None:
            b_in[live[win], 1] = mat[win]
        best_slot[live[win]] = slot[win]
    if solid:  # the winner's material
        won = np.flatnonzero(best_slot < 1 << 30)
        m = fetchTexel(data, 2 * best_slot[won] + 1)[:, 3]
        own = shape(np.zeros((1, 3), F32))[0, 1]
        b_in[won, 1] = np.where(m < F32(0.0), own, m)
    if smooth:  # the fold; beyond the bound a copy not listed could blend in
        field = blendFold(window, K)
        unsure = b_in[:, 0] + K > bound + F32(3.0) * K
        field[unsure] = np.minimum(field[unsure], bound[unsure])
        b_in[:, 0] = field
    best[inside] = b_in
    return best.reshape(p.shape[:-1] + (2,))


def nearestInstanceShadow(p, data: np.ndarray, cells: np.ndarray, candidates: np.ndarray, lo,
                          hi, dims, h: float, outer_lo, outer_hi, outer_dims, outer_h: float,
                          outer_pad: float, outer_first: int, pad: float, radius: float,
                          shape: Callable, solid: bool = False, k: float = 0.0,
                          margin: float = 0.0, limit=np.inf) -> np.ndarray:
    """vec2(step, penumbra) at points p (..., 3): the twin of the generated
    sceneInstancesShadow<j> (codegen.INSTANCE_SHADOW_SEARCH). The step is nearestInstance's
    distance; the penumbra the nearest copy found: an inner cell's list searched past the bound
    (nearest first, until no later copy can be nearer); in an empty inner cell, where its bound
    is below limit (one value, or one per point), the copy of the nearest ball among the first
    of each list of the 2 x 2 x 2 cells nearest p where its bound is the margin, else (or where
    they list none) the first copy of the nearest cell that lists one (an empty cell's start
    is that cell's: grid._nearest_listing). In the outer grid and for smooth sets
    (k > 0) the penumbra is the step."""
    box = (lo, hi, dims, h, outer_lo, outer_hi, outer_dims, outer_h, outer_pad, outer_first,
           pad, radius, shape, solid, k)  # fmt: skip
    step = nearestInstance(p, data, cells, candidates, *box)[..., 0]
    if k > 0.0:
        return np.stack([step, step], axis=-1)
    flat, step_flat = _f(p).reshape(-1, 3), step.reshape(-1)
    outside, inside, q, at_inner, g_lo, g_h, g_dims, g, cell, x, sep, tol = _cells_of(
        flat, cells, lo, hi, dims, h, outer_lo, outer_hi, outer_dims, outer_h, outer_first)
    radius = F32(radius)
    # in the inner grid searched past the bound, in the outer one from it
    found = np.where(at_inner, F32(1e30), step_flat[inside]).astype(F32)
    end = cell[:, 0].astype(np.int64) + cell[:, 1]
    searching = np.ones(len(q), bool)
    for n in range(int(cell[:, 1].max(initial=0))):
        e = cell[:, 0] + n
        live = np.flatnonzero(searching & (e < end))
        if len(live) == 0:
            break
        slot = fetchCandidate(candidates, e[live]).astype(np.int64)
        a = fetchTexel(data, 2 * slot)
        reach = a[:, 3] * radius
        key = length(x[live] - a[:, :3]) - reach
        fl = found[live]
        stop = key - sep[live] > fl + tol[live] + F32(1e-5) * (np.abs(key) + np.abs(fl))
        searching[live[stop]] = False  # break
        keep = ~stop
        live, slot, a, reach = live[keep], slot[keep], a[keep], reach[keep]
        ball = length(q[live] - a[:, :3]) - reach
        if not solid:
            near = ball < found[live]
            live, slot, a, ball = live[near], slot[near], a[near], ball[near]
            if len(live) == 0:
                continue
            b = fetchTexel(data, 2 * slot + 1)
            ball = np.maximum(shape(instanceLocal(a, b, q[live]))[:, 0] * a[:, 3], ball)
        found[live] = np.minimum(found[live], ball)
    # an empty inner cell: beside listing cells the nearest ball of the first copy of each list
    # of the 2 x 2 x 2 cells nearest p (in the shader's order; the first of equal balls wins),
    # then its copy's distance; else the first copy of the nearest cell that lists one
    limit_in = np.broadcast_to(_f(limit), step_flat.shape)[inside]  # one per point inside
    empty = np.flatnonzero((cell[:, 1] == 0) & at_inner & (step_flat[inside] < limit_in))
    if len(empty):
        ge, qe = g[empty], q[empty]
        ball = np.full(len(empty), F32(1e30), F32)
        best = np.full(len(empty), -1, np.int64)
        beside = cell[empty, 2].astype(np.int32).view(F32) <= F32(margin)
        sign = np.where(qe >= x[empty], 1, -1)
        top = np.asarray(dims, np.int64)
        for i in range(1, 8):
            nb = ge + sign * np.array([i & 1, (i >> 1) & 1, i >> 2])
            ok = np.flatnonzero(beside & ((nb >= 0) & (nb < top)).all(axis=1))
            c = fetchCell(cells, nb[ok, 0] + top[0] * (nb[ok, 1] + top[1] * nb[ok, 2]))
            ok, c = ok[c[:, 1] > 0], c[c[:, 1] > 0]
            s = fetchCandidate(candidates, c[:, 0]).astype(np.int64)
            an = fetchTexel(data, 2 * s)
            bn = length(qe[ok] - an[:, :3]) - an[:, 3] * radius
            win = bn < ball[ok]
            ball[ok[win]], best[ok[win]] = bn[win], s[win]
        far = np.flatnonzero(best < 0)  # the first copy of the nearest list (its start)
        best[far] = fetchCandidate(candidates, cell[empty[far], 0]).astype(np.int64)
        an = fetchTexel(data, 2 * best[far])
        ball[far] = length(qe[far] - an[:, :3]) - an[:, 3] * radius
        if not solid:
            a, b = fetchTexel(data, 2 * best), fetchTexel(data, 2 * best + 1)
            d = shape(instanceLocal(a, b, qe))[:, 0] * a[:, 3]
            ball = np.maximum(d, ball)
        found[empty] = ball
    pen = step_flat.copy()
    s_in = step_flat[inside]
    pen[inside] = np.where(found < F32(1e29), np.maximum(found, s_in), s_in)
    return np.stack([step_flat, pen], axis=-1).reshape(step.shape + (2,))


def shadow_scene(program, g) -> Callable:
    """The twin of the generated sceneShadowSDF (codegen.shadow_scene_glsl) for the Globals g
    of scene_globals: points (..., 3) -> vec2(step, penumbra). sceneSDF's distance twice
    without instance sets; else its steps, each instance set from nearestInstanceShadow, and
    the steps that read one also on the penumbra values; run(p, limit) as
    sceneShadowSDF(p, limit)."""
    from . import evaluate  # evaluate imports this module

    function = program.sdf
    if not program.instances:
        sdf = evaluate._executable(function, g)

        def plain(p, limit=np.inf):
            d = sdf(evaluate._soa(p))[..., 0]
            return np.stack([d, d], axis=-1)

        return plain
    sets = {f"sceneInstances{s.index}": _shadow_set(s, g, evaluate) for s in program.instances}
    calls, pen = [], set()
    for step in function.steps:
        slots = tuple(a.name for a in step.args if isinstance(a, evaluate.Slot))
        values = tuple(evaluate._value(a, g) for a in step.args
                       if not isinstance(a, evaluate.Slot))  # fmt: skip
        if step.kind == "instances":
            calls.append((step.out, sets[step.fn], slots, values, True))
            pen.add(step.out)
            continue
        kernel = evaluate._kernel(step, function.algebra, g)
        calls.append((step.out, kernel, slots, values, False))
        if any(s in pen for s in slots):
            calls.append((step.out + "Pen", kernel,
                          tuple(s + "Pen" if s in pen else s for s in slots), values, False))
            pen.add(step.out)
    result = function.result
    penumbra = result + "Pen" if result in pen else result

    def run(p, limit=np.inf):
        r = {"p": evaluate._soa(p)}
        for out, kernel, ins, values, pair in calls:
            v = kernel(*[r[i] for i in ins], *values, limit) if pair else kernel(
                *[r[i] for i in ins], *values)
            if pair:  # vec2(s.x, 0.0) and vec2(s.y, 0.0)
                zero = np.zeros_like(v[..., 0])
                r[out] = np.stack([v[..., 0], zero], axis=-1)
                r[out + "Pen"] = np.stack([v[..., 1], zero], axis=-1)
            else:
                r[out] = v
        return np.stack([r[result][..., 0], r[penumbra][..., 0]], axis=-1)

    return run


def _shadow_set(s, g, evaluate) -> Callable:
    """nearestInstanceShadow of instance set s with its textures and g's uniforms."""
    data, cells, candidates = s.grid.textures()
    j, shape = s.index, evaluate._executable(s.shape, g)
    box = tuple(getattr(g, f"u_inst{j}{name}") for name in (
        "Lo", "Hi", "Dims", "Cell", "OuterLo", "OuterHi", "OuterDims", "OuterCell", "OuterPad",
        "OuterFirst", "Pad"))  # fmt: skip
    margin = getattr(g, f"u_inst{j}Margin")
    return lambda p, limit=np.inf: nearestInstanceShadow(
        p, data, cells, candidates, *box, s.radius, shape, s.solid, s.k, margin, limit)
