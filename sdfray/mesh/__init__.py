"""Meshes: a scene or shape as a closed triangle mesh (trimesh.Trimesh), and mesh files.

    to_mesh(thing, resolution=256 | voxel=..., bounds=None, sharp=False, faces=None)
    write_mesh(mesh, "part.stl")      .stl (binary) .obj .ply .glb .3mf .off, atomically
    check_mesh(mesh, scene, voxel)    watertight? manifold? max |sdf| at the vertices, volume

The pipeline: bounds (bounds.py: a box per node of the tree; the ground plane left out) ->
a grid of bricks, sampled on the GPU only where the surface can be (sample.py) -> marching
cubes per brick, welded, or dual contouring for sharp edges (extract.py) -> optional
simplification to a triangle count (trimesh / fast-simplification) -> per-vertex colours from
the materials -> the quality report.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..scene.errors import SceneError
from .bounds import parse_bounds, shape_box, without_ground
from .extract import DualContouring, MarchingCubes
from .sample import MAX_BATCH_SAMPLES, Grid, Sampler, active_bricks, plan_grid

#: extension -> trimesh's file type
FORMATS = {".stl": "stl", ".obj": "obj", ".ply": "ply", ".glb": "glb", ".3mf": "3mf",
           ".off": "off"}
#: formats that keep per-vertex colours
COLOR_FORMATS = (".ply", ".glb", ".obj")
MAX_FACES = 1 << 31


@dataclass
class MeshReport:
    """What to_mesh made and how good it is (mesh.metadata["sdfray"] holds it as a dict)."""

    triangles: int = 0
    vertices: int = 0
    watertight: bool | None = False   # every edge shared by exactly two triangles, one winding
                                      # (None: not checked)
    manifold: bool | None = None      # manifold3d accepts it (None: manifold3d not installed)
    max_abs_sdf: float = math.nan     # the largest |sceneSDF| at a vertex, in scene units
    voxel: float = math.nan
    volume: float = math.nan
    seconds: float = 0.0              # making the mesh (sampling, extraction, colours)
    check_seconds: float = 0.0        # the checks of this report
    samples: int = 0                  # distance evaluations
    bricks: int = 0                   # bricks sampled
    bricks_total: int = 0             # bricks of the whole grid
    resolution: tuple = ()            # voxels per axis of the grid
    device: str = ""
    method: str = "marching cubes"
    notes: list = field(default_factory=list)

    @property
    def max_abs_sdf_voxels(self) -> float:
        return self.max_abs_sdf / self.voxel

    @property
    def within_half_voxel(self) -> bool:
        return bool(self.max_abs_sdf <= 0.5 * self.voxel)

    def summary(self) -> str:
        """One line: triangles, watertight, max |sdf|, time."""
        tight = {True: "watertight", False: "NOT watertight", None: "not checked"}[
            self.watertight]
        if self.manifold is False:
            tight += ", NOT manifold"
        return (f"{self.triangles:,} triangles, {tight}, max |sdf| "
                f"{self.max_abs_sdf_voxels:.3f} voxel ({self.max_abs_sdf:.3g}), "
                f"{self.seconds:.2f} s + {self.check_seconds:.2f} s checks")


def meshable(scene, bounds=None, ground: bool = False):
    """(the scene to mesh, its box (lo, hi), notes): the render scene's ground plane left out
    unless `ground`, the shape clipped to `bounds` (x0,y0,z0,x1,y1,z1) when given, else its
    box from the tree. SceneError for an unbounded shape without bounds."""
    from ..scene.primitives import box as box_shape
    from ..scene.scene import Scene

    sdf, notes, dropped = scene.sdf, [], 0
    if not ground:
        sdf, dropped = without_ground(sdf)
        if sdf is None:
            raise SceneError("the scene is only a ground plane, which is left out of meshes "
                             "(give ground=True / --ground and bounds to mesh it)", "mesh")
        if dropped:
            notes.append(f"left out {dropped} ground plane{'s' * (dropped > 1)} "
                         "(--ground keeps it)")
    if bounds is not None:
        lo, hi = parse_bounds(bounds, "bounds")
        # clipped by a box: the cut is capped, so the mesh stays closed
        sdf = sdf & box_shape(tuple(hi - lo)).translate(tuple((lo + hi) / 2))
        box = (lo, hi)
    else:
        values = {p.name: p.value for p in scene.params()}
        box = shape_box(sdf, values)
        if box is None:
            raise SceneError("the shape is unbounded (a plane or an infinite repeat); give "
                             "bounds x0,y0,z0,x1,y1,z1 (--bounds) to mesh a piece of it", "mesh")
    names = {p.name for p in sdf.params()}
    values = {k: v for k, v in scene.param_values.items() if k in names}
    # at the scene's time: the new Scene evaluates the tree's animations again, at its own time
    out = Scene(sdf, default_material=scene.default_material, param_values=dict(values),
                time=scene.time)
    pinned = {path: None for path, anim in scene.animations.items()
              if anim is None and path in out.animations
              # material ids count the tree's materials: a dropped ground may renumber them
              and (path.startswith(("params.", "instances[")) or not dropped)}
    if pinned:   # values set by hand (Scene.set, --set) stay as set
        out.animations.update(pinned)
        out.param_values.update(values)
        out.validate()
    return out, box, notes


def _field(sampler: Sampler, grid: Grid):
    """The distance at points in grid index units."""
    return lambda index_points: sampler.at(grid.origin + grid.voxel * index_points)[:, 0]


def _gradient(sampler: Sampler, grid: Grid):
    """Unit SDF gradients at points in grid index units (central differences, 6 taps)."""
    h = 0.02   # voxels: well inside a cell, far above float32 rounding

    def gradient(index_points):
        p = grid.origin + grid.voxel * index_points
        taps = np.concatenate([p + s * h * grid.voxel * e
                               for e in np.eye(3) for s in (1.0, -1.0)])
        d = sampler.at(taps)[:, 0].astype(np.float64).reshape(6, -1)
        g = np.stack([d[0] - d[1], d[2] - d[3], d[4] - d[5]], axis=1)
        return g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-30)

    return gradient


def _workers(requested) -> int:
    """Processes for marching cubes: one per core up to 16; one on a machine of two cores or
    fewer, where forking and copying the bricks cost more than the second core gives back
    (measured: the sphere at 256^3 took 2.7 s with two processes, 1.25 s with one)."""
    if requested is not None:
        return max(1, int(requested))
    cores = os.cpu_count() or 1
    return 1 if cores <= 2 else min(16, cores)


def to_mesh(thing, *, resolution: int | None = None, voxel: float | None = None,
            bounds=None, sharp: bool = False, faces: int | None = None, ground: bool = False,
            colors: bool = True, backend: str = "auto", workers: int | None = None,
            progress=None, renderer=None, check: bool = True):
    """The surface of a Scene or shape as a closed trimesh.Trimesh in scene units.

    resolution: voxels along the longest side of the box (default 256; 8..4096), or voxel: the
    voxel's edge. bounds: x0,y0,z0,x1,y1,z1 (needed for unbounded shapes; the shape is cut to
    it and the cut capped). sharp: dual contouring, which keeps edges and corners sharp
    (default: marching cubes, smooth). faces: simplify to about this many triangles.
    ground: keep the planes of the top-level union (by default a render scene's ground plane
    is left out). colors: per-vertex colours from the materials. backend: "auto", "gl" or
    "numpy"; renderer: a GLRenderer other than the shared one. workers: processes for
    marching cubes (default: one per core). progress(fraction). check=False skips the
    watertight and manifold checks (seconds on millions of triangles; they read None).
    The quality report (MeshReport) is in mesh.metadata["sdfray"], as a dict."""
    import trimesh

    from ..scene.scene import as_scene

    t0 = time.perf_counter()
    scene = as_scene(thing)
    if faces is not None and (not isinstance(faces, (int, np.integer)) or isinstance(faces, bool)
                              or not 4 <= faces < MAX_FACES):
        raise SceneError(f"must be a whole number of at least 4, got {faces!r}", "faces")
    target, box, notes = meshable(scene, bounds, ground)
    grid = plan_grid(box, resolution, voxel)
    sampler = Sampler(target, backend, renderer)
    active = active_bricks(sampler, grid)
    if sharp:
        extractor = DualContouring(grid, _field(sampler, grid), _gradient(sampler, grid))
    else:
        extractor = MarchingCubes(grid, _workers(workers) if len(active) > 64 else 1)
    batch = max(1, MAX_BATCH_SAMPLES // grid.side**3)
    try:
        for i in range(0, len(active), batch):
            chunk = active[i : i + batch]
            values, near = sampler.bricks(grid, chunk)
            extractor.add(values, chunk, near)
            if progress is not None:
                progress(min(1.0, (i + len(chunk)) / max(1, len(active))) * 0.9)
        index_verts, tris = extractor.mesh()
    finally:
        if hasattr(extractor, "close"):
            extractor.close()
    mesh = trimesh.Trimesh(grid.origin + grid.voxel * index_verts, tris, process=False)
    if faces is not None and len(mesh.faces) > faces:
        mesh = simplify(mesh, faces)
    if len(mesh.vertices) == 0:
        notes.append("the surface is empty at this resolution")
    at = sampler.at(mesh.vertices) if len(mesh.vertices) else np.zeros((0, 2), np.float32)
    if colors and len(mesh.vertices):
        mesh.visual.vertex_colors = vertex_colors(target, at[:, 1])
    t1 = time.perf_counter()
    report = check_mesh(mesh, distances=at[:, 0], voxel=grid.voxel, topology=check)
    report.seconds, report.check_seconds = t1 - t0, time.perf_counter() - t1
    report.samples = sampler.evaluations
    report.bricks, report.bricks_total = len(active), grid.brick_count
    report.resolution = tuple(b * grid.brick for b in grid.bricks)
    report.device = sampler.device
    report.method = "dual contouring" if sharp else "marching cubes"
    report.notes = notes
    mesh.metadata["sdfray"] = asdict(report)
    if progress is not None:
        progress(1.0)
    return mesh


def report_of(mesh) -> MeshReport:
    """The MeshReport that to_mesh stored in mesh.metadata."""
    return MeshReport(**mesh.metadata["sdfray"])


def simplify(mesh, faces: int):
    """Quadric decimation to about `faces` triangles (trimesh through fast-simplification)."""
    try:
        out = mesh.simplify_quadric_decimation(face_count=int(faces))
    except ImportError:
        raise SceneError("simplifying needs fast-simplification: pip install "
                         "fast-simplification", "faces") from None
    return out


def vertex_colors(scene, ids) -> np.ndarray:
    """uint8 RGBA (V, 4), sRGB: each vertex's material colour."""
    table = np.array([m.color for m in scene.materials()], np.float64)
    ids = np.clip(np.asarray(ids, np.int64), 0, len(table) - 1)
    c = np.clip(table[ids], 0.0, 1.0)
    srgb = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    rgba = np.full((len(ids), 4), 255, np.uint8)
    rgba[:, :3] = np.rint(srgb * 255)
    return rgba


def linear_u8(srgb) -> np.ndarray:
    """sRGB uint8 -> linear uint8, through a table of the one sRGB curve (scene/color.py)."""
    from ..scene.color import srgb_to_linear

    table = np.array([round(srgb_to_linear(i / 255) * 255) for i in range(256)], np.uint8)
    return table[np.asarray(srgb, np.uint8)]


def check_mesh(mesh, scene=None, voxel: float = math.nan, distances=None,
               topology: bool = True) -> MeshReport:
    """How good a mesh is: watertight and consistently wound (trimesh), manifold
    (manifold3d, when installed), the largest |sceneSDF| at its vertices (from `distances`,
    or evaluated in `scene`), its volume."""
    if distances is None:
        distances = (scene.distance(mesh.vertices) if scene is not None and len(mesh.vertices)
                     else np.zeros(0))
    d = np.abs(np.asarray(distances, np.float64))
    r = MeshReport(triangles=len(mesh.faces), vertices=len(mesh.vertices), voxel=float(voxel))
    r.max_abs_sdf = float(d.max()) if len(d) else 0.0
    if len(mesh.faces):
        r.volume = volume(mesh)
        if topology:
            r.watertight = bool(mesh.is_watertight and mesh.is_winding_consistent)
            r.manifold = _manifold(mesh)
        else:
            r.watertight = None
    return r


def volume(mesh) -> float:
    """The enclosed volume: the signed tetrahedra from the origin to each triangle (what
    trimesh's mass properties give, without the inertia it also computes)."""
    a, b, c = (mesh.vertices[mesh.faces[:, i]].T for i in range(3))   # (3, F) each
    det = (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2])
           + a[2] * (b[0] * c[1] - b[1] * c[0]))   # written out: np.cross copies its input
    return float(det.sum() / 6.0)


def _manifold(mesh) -> bool | None:
    try:
        import manifold3d
    except ImportError:
        return None
    m = manifold3d.Mesh(vert_properties=np.ascontiguousarray(mesh.vertices, np.float32),
                        tri_verts=np.ascontiguousarray(mesh.faces, np.uint32))
    try:
        return manifold3d.Manifold(m).status() == manifold3d.Error.NoError
    except manifold3d.ManifoldError:   # some versions raise where others return a status
        return False


# ---- files ------------------------------------------------------------------------------

def check_mesh_path(path) -> str:
    """The extension of `path` when sdfray writes meshes of that format, else SceneError."""
    ext = Path(path).suffix.lower()
    if ext not in FORMATS:
        raise SceneError(f"unknown mesh format {ext or '(none)'!r} (use "
                         f"{', '.join(FORMATS)})", str(path))
    return ext


def mesh_bytes(mesh, ext: str) -> bytes:
    """The file's bytes for extension `ext` (.stl is binary). Vertex colours are sRGB, as .ply
    and .obj readers take them; glTF's COLOR_0 is linear, so .glb gets them decoded."""
    file_type = FORMATS[check_mesh_path(f"x{ext}")]
    if ext not in COLOR_FORMATS and mesh.visual.kind is not None:
        mesh = mesh.copy()
        mesh.visual = type(mesh.visual)()   # .stl and .3mf hold no vertex colours
    elif ext == ".glb" and mesh.visual.kind == "vertex":
        rgba = np.array(mesh.visual.vertex_colors, np.uint8)
        mesh = mesh.copy()
        mesh.visual.vertex_colors = np.concatenate([linear_u8(rgba[:, :3]), rgba[:, 3:]], axis=1)
    data = mesh.export(file_type=file_type)
    return data.encode() if isinstance(data, str) else bytes(data)


def write_mesh(mesh, path) -> Path:
    """Write in the format of the extension, atomically (the old file stays until the new
    one is complete)."""
    from ..render.image import atomic_write, output_target

    ext = check_mesh_path(path)
    if len(mesh.faces) == 0:   # an empty file over a good one helps no one
        raise SceneError("the mesh is empty (no surface inside the box at this resolution): "
                         "nothing written", str(path))
    target = output_target(path)
    if not target.parent.is_dir():
        raise SceneError(f"folder {str(target.parent)!r} does not exist", str(path))
    data = mesh_bytes(mesh, ext)

    def write(tmp):
        with open(tmp, "wb") as f:
            f.write(data)

    try:
        atomic_write(path, write)
    except OSError as e:
        raise SceneError(f"cannot write: {e.strerror or e}", str(path)) from None
    return Path(path)


__all__ = ["FORMATS", "MeshReport", "check_mesh", "meshable", "report_of", "simplify",
           "to_mesh", "write_mesh"]
