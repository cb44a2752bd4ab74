"""The instances grid built on the GPU: GL 4.3 compute shaders (sdfray/library/grid_build.glsl)
beside the NumPy build of sdfray/grid.py, whose Grid (and textures) it returns.

What stays in NumPy: the cheap decisions, all taken as build_grid takes them: the Morton order
of the slots, the ladder of cell sizes h and margins m, the grid's and the outer grid's
geometry. What the GPU does: for each (h, m) tried, how many list entries the balls' boxes
grown by m make and, where that is not too many, the count per cell, the longest list and the
cells that list something (a few integers read back per trial); then for the one taken, an
exclusive prefix sum of the counts (the lists' starts), the scatter of the slots into the
lists, each list sorted nearest first by key |x - c| - scale * radius (x its cell's centre, the
shader's key), an exact Euclidean distance transform of the cells that list something (three
separable passes, lower envelopes of parabolas) for the empty cells' bound, near, and the
outer grid's lists: the 16 nearest centres of each outer cell's centre by brute force over all
copies (a thread per cell and part of the copies, then a merge per cell).

How it differs from build_grid, and why it is still valid. The lists are margin lists only:
no nearest lists for small grids, no pruning of solid balls, and the outer lists keep all 16
found (build_grid drops the found that cannot be nearest). A list holding a copy too many
changes no distance, so every bound keeps build_grid's argument (the margin lists' bound
m + (edt - sqrt 3) h, the outer grid's bound of the copies not found); the values are
computed in float32 and rounded down by more than float32 can err (and the balls' boxes are
grown by the rounding of their inputs, so a cell may list a copy more than build_grid's). The
empty cells' bound is the exact distance transform at full resolution (build_grid's large
grids take it over blocks of 2^3 cells): where the same cells list something, never lower.

Falls back to build_grid (the same Grid build_grid returns, or its SceneError) where the GPU
path cannot serve: no context or one without compute shaders (GL < 4.3), no cell size of the
ladder that keeps every list within MAX_CANDIDATES without pruning (dense solid balls: the
NumPy build prunes them), or more than MAX_ENTRIES entries at every cell size.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import struct
import threading
import time
import weakref
from importlib import resources

import numpy as np

from .grid import (
    EXACT,
    MARGINS,
    MAX_CANDIDATES,
    MAX_ENTRIES,
    OUTER_CELLS,
    REACH,
    SLACK,
    TARGET_CANDIDATES,
    TEXTURE_WIDTH,
    Grid,
    _dims,
    _image,
    _pads,
    build_grid,
    max_cells,
    outer_lists,
    slots,
    texture_rows,
)

GL_NEAREST = 0x2600  # the textures' filter (moderngl.NEAREST; moderngl loads with the renderer)
WORKGROUP = 256  # grid_build.glsl's local_size_x
KEEP = 17  # the nearest centres an outer cell finds: 16 listed, the 17th bounds the rest
PART_THREADS = 1 << 18  # the outer search is cut into parts to give the GPU this many threads
PASSES = ("ZERO", "EXTENT", "COUNT", "STATS", "SCAN", "SCAN_ADD", "SCATTER", "SORT", "EDT", "CELLS",
          "OUTER_PART", "OUTER_MERGE")  # fmt: skip


#: the builder of sr.instances / sr.spheres grids (build_instances_grid): "numpy" (build_grid),
#: "gpu" (build_grid_gpu on the shared GL context, made if need be) or "auto": the GPU where the
#: shared context already exists, has compute shaders, is not a CPU rasteriser and the set has
#: at least GPU_MIN_COPIES copies; the NumPy build everywhere else. "numpy" by default until
#: benchmarks/grid_build.py has timed the GPU build on a GPU (on llvmpipe it is no faster)
BUILDER = os.environ.get("SDFRAY_GRID_BUILDER", "numpy")
GPU_MIN_COPIES = 20_000


def build_instances_grid(positions, scales, radius: float, rotations=None, materials=None, *,
                         solid: bool = False, blend: float = 0.0) -> Grid:
    """The grid of an instance set, by the builder BUILDER names."""
    from .render import gl

    before = getattr(gl._current, "renderer", None)  # lowering may run inside another's frame
    try:
        ctx = _gpu_context(len(positions))
        if ctx is not None:
            with _current(ctx):
                return build_grid_gpu(ctx, positions, scales, radius, rotations, materials,
                                      solid=solid, blend=blend)  # fmt: skip
    finally:
        if before is not None:
            before.make_current()
    return build_grid(positions, scales, radius, rotations, materials, solid=solid, blend=blend)


def _gpu_context(n: int):
    from .render import gl

    if BUILDER not in ("gpu", "auto"):
        return None
    shared = gl.GLRenderer._shared
    if BUILDER == "gpu" and shared is None and threading.current_thread() is \
            threading.main_thread():
        shared = gl.GLRenderer.shared()
    # a GL context is current on one thread at a time, so the shared one builds only on the
    # thread it was last made current on: a scene file loads on a thread of its own, and the
    # NumPy build serves there
    if shared is None or shared.thread != threading.get_ident():
        return None
    if BUILDER == "gpu":
        return shared.ctx
    if n < GPU_MIN_COPIES:
        return None
    return shared.ctx if shared.has_compute and not _software(shared.ctx) else None


def has_compute(ctx) -> bool:
    return ctx is not None and getattr(ctx, "version_code", 0) >= 430


class _Builder:
    """The passes' programs and the buffers they share, per context (kept between builds, so
    an animation that rebuilds every frame compiles once and reallocates only to grow)."""

    def __init__(self, ctx):
        self.ctx = ctx
        source = resources.files("sdfray").joinpath("library", "grid_build.glsl").read_text()
        self.programs = {p: ctx.compute_shader(f"#version 430\n#define PASS_{p}\n{source}")
                         for p in PASSES}  # fmt: skip
        self.buffers: dict[str, object] = {}
        self.profile: dict[str, float] | None = None  # pass -> seconds, where asked for

    def buffer(self, name: str, nbytes: int, clear: bool = False):
        """The buffer of that name, at least nbytes; clear: its first nbytes set to zero."""
        nbytes = max(16, int(nbytes))
        buf = self.buffers.get(name)
        if buf is None or buf.size < nbytes:
            if buf is not None:
                buf.release()
            buf = self.buffers[name] = self.ctx.buffer(reserve=nbytes)
        if clear:
            self.bind(b1=buf)
            self.run("ZERO", nbytes // 4, u_count=nbytes // 4)
        return buf

    def bind(self, **bindings) -> None:
        """bindings: b<index>=buffer."""
        for key, buf in bindings.items():
            buf.bind_to_storage_buffer(int(key[1:]))

    def run(self, name: str, threads: int, groups_y: int | None = None, **uniforms) -> None:
        if self.profile is not None:  # each pass on its own: finish before and after
            self.ctx.finish()
            t0 = time.perf_counter()
            self._run(name, threads, groups_y, **uniforms)
            self.ctx.finish()
            self.profile[name] = self.profile.get(name, 0.0) + time.perf_counter() - t0
        else:
            self._run(name, threads, groups_y, **uniforms)

    def _run(self, name: str, threads: int, groups_y: int | None = None, **uniforms) -> None:
        prog = self.programs[name]
        for key, value in uniforms.items():
            if key in prog:  # inactive uniforms are optimised away
                prog[key].value = value
        groups = max(1, -(-int(threads) // WORKGROUP))
        if groups_y is not None:  # a grid of (threads, groups_y)
            prog.run(groups, groups_y)
        else:  # 1-D work over a 2-D dispatch: at most 65535 groups a side
            gx = min(groups, 65535)
            prog.run(gx, -(-groups // gx))
        self.ctx.memory_barrier()

    def scan(self, src, dst, n: int, depth: int = 0) -> None:
        """dst[i] = src[0] + ... + src[i - 1] (uint32) over n values."""
        groups = -(-n // 1024)
        sums = self.buffer(f"sums{depth}", 4 * groups)
        self.bind(b1=src, b3=dst, b4=sums)
        prog = self.programs["SCAN"]
        prog["u_count"].value = n
        prog.run(groups)
        self.ctx.memory_barrier()
        if groups > 1:
            scanned = self.buffer(f"scanned{depth}", 4 * groups)
            self.scan(sums, scanned, groups, depth + 1)
            self.bind(b3=dst, b4=scanned)
            self.run("SCAN_ADD", n, u_count=n)

    def stats(self) -> tuple[int, int, int, int]:
        return struct.unpack("4I", self.buffers["stats"].read(16))


_builders: dict[int, tuple[object, _Builder]] = {}


def _builder(ctx) -> _Builder:
    known = _builders.get(id(ctx))
    if known is None or known[0] is not ctx:
        known = _builders[id(ctx)] = (ctx, _Builder(ctx))
    return known[1]


class GPUGrid(Grid):
    """build_grid's Grid whose cells and lists stay on the GPU, in the two textures the
    renderer binds (gl_textures: no read-back, no upload); start, count, bound, near and
    candidates are read back from them the first time anything reads one (the NumPy twin, the
    browser's payload, a pickle, which makes a plain Grid). The textures are released with
    the grid."""

    def __init__(self, ctx, cells_texture, list_texture, cells: int, entries: int, **fields):
        for key, value in fields.items():
            object.__setattr__(self, key, value)
        object.__setattr__(self, "_gpu", (ctx, cells_texture, list_texture, cells, entries))
        object.__setattr__(self, "_read", None)
        object.__setattr__(self, "_data_texture", None)
        weakref.finalize(self, _release, ctx, cells_texture, list_texture)

    def _arrays(self) -> dict:
        if self._read is None:
            ctx, cells_texture, list_texture, cells, entries = self._gpu
            with _current(ctx):
                texels = np.frombuffer(cells_texture.read(), np.int32).reshape(-1, 4)[:cells]
                candidates = np.frombuffer(list_texture.read(), np.int32)[:entries].copy()
            read = dict(start=texels[:, 0].copy(), count=texels[:, 1].copy(),
                        bound=texels[:, 2].copy().view(np.float32), candidates=candidates,
                        near=texels[:, 3].copy().view(np.float32))  # fmt: skip
            object.__setattr__(self, "_read", read)
        return self._read

    start = property(lambda self: self._arrays()["start"])
    count = property(lambda self: self._arrays()["count"])
    bound = property(lambda self: self._arrays()["bound"])
    near = property(lambda self: self._arrays()["near"])
    candidates = property(lambda self: self._arrays()["candidates"])

    def gl_textures(self, ctx) -> tuple | None:
        """(data, cells, list) textures for ctx, the context it was built on (None for any
        other): the cells and lists as built, the copies' data uploaded once."""
        if ctx is not self._gpu[0]:
            return None
        if self._data_texture is None:
            slots = np.concatenate([self.positions, self.scales[:, None], self.rotations[:, :3],
                                    self.materials[:, None]], axis=1)  # fmt: skip
            img = _image(slots.reshape(-1, 4))
            tex = ctx.texture((img.shape[1], img.shape[0]), 4, data=img.tobytes(), dtype="f4")
            tex.filter = (GL_NEAREST, GL_NEAREST)
            object.__setattr__(self, "_data_texture", tex)
            weakref.finalize(self, _release, ctx, tex)
        return self._data_texture, self._gpu[1], self._gpu[2]

    def __reduce__(self):  # a plain Grid of the read-back arrays
        return Grid, tuple(getattr(self, f.name) for f in dataclasses.fields(Grid))


@contextlib.contextmanager
def _current(ctx):
    """ctx current on this thread for the block (GL calls go to the current context), then
    the one that was current before."""
    from .render import gl

    before = getattr(gl._current, "renderer", None)
    shared = gl.GLRenderer._shared
    if shared is not None and shared.ctx is ctx:
        shared.make_current()
    try:
        yield
    finally:
        if before is not None:
            before.make_current()


def _release(ctx, *objects) -> None:
    try:
        with _current(ctx):
            for obj in objects:
                obj.release()
    except Exception:  # the context is gone (interpreter exit): nothing left to free
        pass


def _texture_of(ctx, buf, texels: int, components: int):
    """A texture of TEXTURE_WIDTH texels a row (int32, components a texel) holding the first
    texels of buf, copied on the GPU (buf holds whole rows)."""
    tex = ctx.texture((TEXTURE_WIDTH, texture_rows(texels)), components, dtype="i4")
    tex.write(buf)
    tex.filter = (GL_NEAREST, GL_NEAREST)
    return tex


def _rows(texels: int) -> int:
    """Texels in the whole texture rows that hold them (as _texture_of's texture)."""
    return texture_rows(texels) * TEXTURE_WIDTH


def build_grid_gpu(ctx, positions, scales, radius: float, rotations=None, materials=None, *,
                   solid: bool = False, blend: float = 0.0, outer: str = "auto") -> Grid:
    """build_grid's Grid of the same copies (positions (N, 3), scales (N,), the shape's ball
    radius, rotations (N, 4), materials (N,); solid: the shape is its ball; blend: a smooth
    set's k), its lists built by compute shaders on ctx (a moderngl context of GL 4.3, e.g.
    GLRenderer.shared().ctx): a GPUGrid, whose textures the renderer binds as they are and
    whose arrays are read back when read; outer: start_grid_gpu's. Falls back to build_grid
    where the GPU path cannot serve (the module's docstring says where)."""
    build = start_grid_gpu(ctx, positions, scales, radius, rotations, materials, solid=solid,
                           blend=blend, outer=outer)  # fmt: skip
    if build is None:
        return build_grid(positions, scales, radius, rotations, materials, solid=solid,
                          blend=blend)  # fmt: skip
    return build


def start_grid_gpu(ctx, positions, scales, radius: float, rotations=None, materials=None, *,
                   solid: bool = False, blend: float = 0.0,
                   outer: str = "auto") -> GPUGrid | None:  # fmt: skip
    """build_grid_gpu's GPUGrid, or None where the GPU path cannot serve. outer: how the outer
    grid's lists are found, "gpu" (brute force), "numpy" (build_grid's k-d tree) or "auto"
    (the k-d tree on a CPU rasteriser, where the brute force is slow)."""
    n = len(positions)
    if n == 0 or not has_compute(ctx):
        return None
    b = _builder(ctx)
    order, pos, scale, rot, mats, ball = slots(positions, scales, radius, rotations, materials,
                                               blend)  # fmt: skip
    box_lo = (pos - ball[:, None]).min(axis=0)
    box_hi = (pos + ball[:, None]).max(axis=0)
    span = box_hi - box_lo
    ladder = _ladder(span, ball, n)

    balls = b.buffer("balls", 16 * n)
    balls.write(np.concatenate([pos, ball.astype(np.float32)[:, None]], axis=1).tobytes())
    scale_buf = b.buffer("scales", 4 * n)
    scale_buf.write(scale.tobytes())
    stats = b.buffer("stats", 16)
    built = None
    for i, (h, m) in enumerate(ladder):  # the first (h, m) whose lists are short enough
        h = float(np.float32(h))  # the values the shader sees
        dims = _dims(span, h, m)
        cells = math.prod(dims)
        lo = (box_lo - _pads(span, h, m) * h).astype(np.float32).astype(np.float64)
        common = dict(u_lo=tuple(map(float, lo)), u_h=h, u_dims=dims,
                      u_grow=m * (1.0 + SLACK) + 1e-6 * h)  # fmt: skip
        stats.clear()
        b.bind(b0=balls, b2=stats)
        b.run("EXTENT", n, u_count=n, **common)
        total, wrapped, _, _ = b.stats()
        if wrapped or total > MAX_ENTRIES or (i < len(ladder) - 1 and total
                                              > TARGET_CANDIDATES * cells):  # fmt: skip
            continue  # too many, or a mean over the cells that list something surely too long
        counts = b.buffer("counts", 4 * cells, clear=True)
        b.bind(b0=balls, b1=counts, b2=stats)
        b.run("COUNT", n, u_count=n, **common)
        b.run("STATS", cells, u_count=cells)
        _, _, longest, used = b.stats()
        built = (h, m, dims, lo, common, total, longest)
        if longest <= MAX_CANDIDATES and total / max(1, used) <= TARGET_CANDIDATES:
            break
    if built is None or built[-1] > MAX_CANDIDATES:
        return None
    h, m, dims, lo, common, total, _ = built
    cells = math.prod(dims)

    # the outer grid's geometry, as build_grid's
    pad = float(_pads(span, h, m).min() * h)
    reach = max(REACH, float(span.max()))
    span_o = span + 2 * reach
    h_o = float(np.float32(span_o.max() / OUTER_CELLS))
    dims_o = tuple(int(d) for d in np.ceil(span_o / h_o).astype(np.int64) + 2)
    lo_o = (box_lo - reach - h_o).astype(np.float32).astype(np.float64)
    cells_o = math.prod(dims_o)
    listed = n if n <= KEEP else KEEP - 1

    on_gpu = outer == "gpu" or (outer == "auto" and not _software(ctx))
    counts = b.buffers["counts"]
    starts = b.buffer("starts", 4 * cells)
    b.scan(counts, starts, cells)
    cursors = b.buffer("cursors", 4 * cells, clear=True)
    lists = b.buffer("list", 4 * _rows(total + KEEP * cells_o))  # outer lists: at most KEEP
    keys = b.buffer("keys", 4 * total)
    b.bind(b0=balls, b3=starts, b4=cursors, b5=lists, b6=keys, b7=scale_buf)
    b.run("SCATTER", n, u_count=n, u_radius=float(radius), **common)
    b.bind(b1=counts, b3=starts, b5=lists, b6=keys)
    b.run("SORT", cells, u_count=cells)
    # the distance transform, one axis after another: counts -> A -> B -> A, each distance
    # with the cell it is to (near_a, near_b)
    edt_a, edt_b = b.buffer("edt_a", 4 * cells), b.buffer("edt_b", 4 * cells)
    near_a, near_b = b.buffer("near_a", 4 * cells), b.buffer("near_b", 4 * cells)
    b.bind(b1=counts, b10=b.buffer("edt_v", 4 * cells), b11=b.buffer("edt_z", 4 * cells))
    for axis, (src, dst) in enumerate([(edt_b, edt_a), (edt_a, edt_b), (edt_b, edt_a)]):
        b.bind(b8=src, b9=dst, b13=near_b if src is edt_b else near_a,
               b14=near_a if dst is edt_a else near_b)
        lines = cells // dims[axis]
        b.run("EDT", lines, u_count=lines, u_axis=axis, u_dims=dims)
    texels = b.buffer("cells", 16 * _rows(cells + cells_o))
    b.bind(b1=counts, b3=starts, b8=edt_a, b12=texels, b13=near_a)
    b.run("CELLS", cells, u_count=cells, u_margin=float(m), u_h=h)

    if not on_gpu:  # the k-d tree of build_grid, on the CPU while the GPU builds the lists
        texels_o, slots_o = _outer_numpy(pos, ball, lo_o, h_o, dims_o, box_lo, box_hi, pad, h,
                                         solid, blend, total)  # fmt: skip
        outer_entries = len(slots_o)
        texels.write(texels_o.tobytes(), offset=16 * cells)
        lists.write(slots_o.tobytes(), offset=4 * total)
    else:  # the nearest centres by brute force, in parts, then a merge per cell
        outer_entries = listed * cells_o
        parts = max(1, min(-(-PART_THREADS // cells_o), -(-n // 256), 65535))
        per = -(-n // parts)
        parts = -(-n // per)
        part_d = b.buffer("part_d", 4 * KEEP * parts * cells_o)
        part_s = b.buffer("part_s", 4 * KEEP * parts * cells_o)
        geometry = dict(u_outerLo=tuple(map(float, lo_o)), u_outerH=h_o, u_outerDims=dims_o,
                        u_parts=parts, u_balls=n, u_per=per)  # fmt: skip
        b.bind(b0=balls, b13=part_d, b14=part_s)
        b.run("OUTER_PART", cells_o, groups_y=parts, u_count=cells_o, **geometry)
        up = np.float32(np.inf)
        b.bind(b0=balls, b5=lists, b7=scale_buf, b12=texels, b13=part_d, b14=part_s)
        b.run("OUTER_MERGE", cells_o, u_count=cells_o, u_listed=listed, u_listFirst=total,
              u_cellFirst=cells, u_ballMax=float(np.nextafter(np.float32(ball.max()), up)),
              u_boxLo=tuple(map(float, np.nextafter(box_lo.astype(np.float32), -up))),
              u_boxHi=tuple(map(float, np.nextafter(box_hi.astype(np.float32), up))),
              u_pad=pad, u_blend=float(blend), u_solid=bool(solid), u_innerH=h,
              u_radius=float(radius), **geometry)  # fmt: skip
    fields = dict(lo=lo.astype(np.float32), dims=dims, cell=float(h), margin=float(m), pad=pad,
                  outer_lo=lo_o.astype(np.float32), outer_dims=dims_o, outer_cell=h_o,
                  outer_pad=reach + h_o, outer_first=cells, positions=pos, scales=scale,
                  rotations=rot, materials=mats, index=order.astype(np.int64))  # fmt: skip
    return GPUGrid(ctx, _texture_of(ctx, texels, cells + cells_o, 4),
                   _texture_of(ctx, lists, total + outer_entries, 1), cells + cells_o,
                   total + outer_entries, **fields)  # fmt: skip


def _software(ctx) -> bool:
    """A CPU rasteriser: its brute force is far slower than a k-d tree."""
    from .render.gl import software_rasteriser

    return software_rasteriser(ctx)


def _outer_numpy(pos, ball, lo_o, h_o, dims_o, box_lo, box_hi, pad, h, solid, blend, first):
    """build_grid's outer grid (its k-d tree's nearest lists): the cells' texels (start from
    first on) and the lists' slots."""
    bound_o, cell_o, slot_o, near_o = outer_lists(pos, ball, lo_o, h_o, dims_o, box_lo, box_hi,
                                                  pad, solid, blend)  # fmt: skip
    count_o = np.bincount(cell_o, minlength=math.prod(dims_o))
    start_o = first + np.cumsum(count_o) - count_o
    near_o = np.minimum(near_o, EXACT)
    near_o = (near_o - 1e-6 * np.abs(near_o) - 1e-6 * h).astype(np.float32)
    bound_o = np.minimum(bound_o, EXACT).astype(np.float32)
    texels = np.stack([start_o.astype(np.int32), count_o.astype(np.int32), bound_o.view(np.int32),
                       near_o.view(np.int32)], axis=1)  # fmt: skip
    return np.ascontiguousarray(texels), slot_o.astype(np.int32)


def _ladder(span, ball, n) -> list[tuple[float, float]]:
    """build_grid's trials (h, m): the coarsest cells first, the widest margin first at each."""
    h_cap = (np.prod(span) / max_cells(n)) ** (1 / 3)
    while math.prod(_dims(span, h_cap, MARGINS[0] * h_cap)) > max_cells(n):
        h_cap *= 1.05
    h0 = max(2.0 * float(np.median(ball)), h_cap)
    ladder, h = [], h0
    while math.prod(_dims(span, h, MARGINS[0] * h)) <= max_cells(n) and h >= 0.05 * h0:
        ladder += [(h, f * h) for f in MARGINS]
        h /= 2 ** (1 / 3)
    return ladder
