"""The `sdfray` command. Each subcommand is a (configure, run) pair in COMMANDS; a user mistake
prints one line and exits with status 2, never a traceback."""

from __future__ import annotations

import argparse
import re
import sys
import time
import traceback
from importlib.util import find_spec
from pathlib import Path

from . import __version__
from .scene.errors import SceneError
from .scene.scene import PRESETS, WHOLE_RANGES, Shading, unused_setting
from .scene.settings import VIEWS, toggles_of

EXIT_USAGE = 2
VIEWER_MODULES = ("starlette", "uvicorn", "websockets", "watchfiles")

_verbosity = 0   # -1 with -q, 1 with -v; main sets it for the one command it runs


def quiet() -> bool:
    return _verbosity < 0


def info(message: str) -> None:
    """A result line on stdout, like `wrote out.png (...)`; -q silences it."""
    if _verbosity >= 0:
        print(message)


def detail(message: str) -> None:
    """A diagnostic line on stderr, only with -v."""
    if _verbosity > 0:
        print(f"sdfray: {message}", file=sys.stderr)


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not usage + error
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_USAGE)


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1280x720, got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"width and height must be 1..16384, got {text!r}")
    return w, h


def toggle_flag(name: str, on: bool) -> str:
    """The flag that sets toggle `name` to `on`: --improved-shadows, --no-ao."""
    return f"--{'' if on else 'no-'}{name.replace('_', '-')}"


#: flag -> (shading field, value), from the declared toggles: --no-NAME turns off a feature
#: that is on by default, --NAME turns on one that is off by default
TOGGLE_FLAGS = {toggle_flag(f.name, not f.default): (f.name, not f.default)
                for f, _ in toggles_of(Shading)}
#: the other way: --improved-shadows, --no-hard-shadows (a scene or preset may have flipped one)
TOGGLE_BACK_FLAGS = {toggle_flag(f.name, f.default): (f.name, f.default)
                     for f, _ in toggles_of(Shading)}


def add_scene_arguments(p: argparse.ArgumentParser) -> None:
    """SCENE, --set, --preset, the feature toggles and --backend: shared by every rendering
    command."""
    p.add_argument("scene", nargs="?", metavar="SCENE",
                   help="a .py file defining `scene`, or a .json scene file "
                        "(default: the built-in still life)")
    p.add_argument("--params", metavar="FILE",
                   help="apply values saved by the viewer (<scene>.view.json: camera, lights, "
                        "materials, params), before --set")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="override a value, e.g. lights[0].position=3,5,-2 or shading.shadow_k=16 "
                        "or params.radius=0.5 (repeatable)")
    p.add_argument("--preset", dest="shading_preset", choices=tuple(PRESETS), default=None,
                   help="chapter: the chapter's code literally (six-tap normals, k*h/t shadow, "
                        "5-sample AO, pow(1/gamma), one ray per pixel); library: the library's "
                        "defaults for the same settings. Applied before --set and the toggles")
    lo, hi = WHOLE_RANGES["aa"]
    p.add_argument("--aa", type=int, choices=range(lo, hi + 1), default=None, metavar="N",
                   help="anti-aliasing: N x N samples per pixel on a rotated grid, refined at "
                        "edges only unless --no-aa-edges (sets shading.aa; default 2, 1 = off)")
    labels = {f.name: t.label for f, t in toggles_of(Shading)}
    features = p.add_argument_group(
        "features", "each technique on or off, in pairs: the first flips the library's "
        "default, the second sets it back where a scene or --preset chapter flipped it")
    for flags in zip(TOGGLE_FLAGS.items(), TOGGLE_BACK_FLAGS.items()):
        for flag, (name, value) in flags:
            what = f"use {labels[name]}" if value else f"turn {labels[name]} off"
            features.add_argument(flag, dest=f"toggle_{name}", action="store_const",
                                  const=value, default=None, help=what)
    p.add_argument("--load-timeout", type=parse_seconds, default=30.0, metavar="SECONDS",
                   help="give up on a scene file that takes longer to load (an endless loop, "
                        "a wait for input; default: 30)")
    p.add_argument("--backend", default="gl",
                   choices=("gl", "gl-compute", "gl-fragment", "numpy", "auto"),
                   help="gl: OpenGL compute shader (fragment when GL < 4.3); numpy: no GL "
                        "needed; auto: gl when a context can be made, else numpy")


def scene_from_args(args):
    """Load SCENE and apply --params, --set and the toggles."""
    from .loader import load_scene

    scene = load_scene(args.scene, timeout=getattr(args, "load_timeout", 30.0))
    if getattr(args, "params", None):
        from .viewfile import apply_view_file

        apply_view_file(scene, args.params)
    if getattr(args, "shading_preset", None):
        scene.shading.use_preset(args.shading_preset)
    if getattr(args, "aa", None):
        scene.shading.aa = args.aa
    for item in args.set:
        if "=" not in item:
            raise SceneError(f"--set needs PATH=VALUE, got {item!r}")
        path, value = item.split("=", 1)
        if not path.strip():
            raise SceneError(f"--set needs PATH=VALUE, got {item!r}")
        scene.set(path.strip(), value)
        why = unused_setting(scene, path.strip())
        if why:
            print(f"sdfray: note: {path.strip()} changes nothing here ({why})", file=sys.stderr)
    given = {}
    for name, _value in TOGGLE_FLAGS.values():
        v = getattr(args, f"toggle_{name}")
        if v is not None:
            given[name] = v == getattr(scene.shading, name)   # already so?
            setattr(scene.shading, name, v)
    for f, toggle in toggles_of(Shading):   # a flag that changes nothing says why
        if f.name not in given:
            continue
        flag = toggle_flag(f.name, getattr(scene.shading, f.name))
        if given[f.name]:
            print(f"sdfray: note: {flag}: {toggle.label} is already "
                  f"{'on' if getattr(scene.shading, f.name) else 'off'} here", file=sys.stderr)
        elif not toggle.matters(scene.shading):
            print(f"sdfray: note: {flag} changes nothing here (it needs "
                  f"{' and '.join(toggle.needs)})", file=sys.stderr)
    args.scene_loaded = True
    return scene


def check_output(path: str, *, aovs=(), floats: bool = True) -> Path:
    """The output path, checked before any rendering: its folder exists and sdfray writes
    its format (floats=False: 8-bit pictures only) with the layers asked for."""
    from .render.image import check_format, output_target

    out = Path(named(path))
    if path == "-":   # stdout: a PNG
        check_format(path, aovs=aovs, floats=floats)
        return path
    target = output_target(out)   # a folder, a device, a FIFO, a name too long: refused
    if not target.parent.exists():
        raise SceneError(f"folder {str(target.parent)!r} does not exist", str(out))
    if not target.parent.is_dir():
        raise SceneError(f"{str(target.parent)!r} is not a folder", str(out))
    check_format(out, aovs=aovs, floats=floats)
    return out


def parse_seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not 0 < v <= 86400:
        raise argparse.ArgumentTypeError(f"must be above 0 and at most 86400, got {text!r}")
    return v


def layer_list(text: str, choices, *, empty_ok: bool) -> tuple[str, ...]:
    """Comma-separated layer names, each one of choices, repeats dropped."""
    names = tuple(dict.fromkeys(a.strip() for a in text.split(",") if a.strip()))
    for a in names or (() if empty_ok else ("",)):
        if a not in choices:
            raise argparse.ArgumentTypeError(f"unknown layer {a!r} (choose from "
                                             f"{', '.join(choices)})")
    return names


def parse_aovs(text: str) -> tuple[str, ...]:
    from .render.image import AOVS

    return layer_list(text, AOVS, empty_ok=True)


# ---- render ------------------------------------------------------------------------------

def configure_render(p):
    add_scene_arguments(p)
    p.add_argument("-o", "--output", default=None,
                   help="image to write, in the format of its extension (.png .jpg .webp .tif "
                        ".bmp; linear float .exr .npy .npz), replaced if it exists (a "
                        "symlink's target is replaced; - writes a PNG to stdout) "
                        "(default: out.png, or the next "
                        "free out-1.png, out-2.png, ... when out.png exists)")
    p.add_argument("--size", type=parse_size, default=(1280, 720), metavar="WxH",
                   help="image size in pixels (default: 1280x720)")
    p.add_argument("--view", default="beauty", choices=VIEWS,
                   help="what to show: the lit picture or one technique alone; slice: the "
                        "distance field on the plane shading.slice_axis (0 x, 1 y, 2 z) = "
                        "shading.slice_offset, as contour lines every shading.slice_spacing")
    p.add_argument("--aovs", type=parse_aovs, default=(), metavar="depth,normals",
                   help="extra layers in an .exr (channels Z, N.X, N.Y, N.Z) or .npz (arrays "
                        "depth, normals): distance from the camera, world-space normal")
    p.add_argument("--specialize", action=argparse.BooleanOptionalAction, default=True,
                   help="bake the scene's scalar settings into the GL shader as constants "
                        "(default: on; one frame per run has no program to reuse, and the "
                        "frame is faster); --no-specialize keeps them uniforms")


def run_render(args):
    from .progress import fraction_callback, progress_bar
    from .render.image import write_image
    from .render.output import render_for_file

    t_load = time.perf_counter()
    scene = scene_from_args(args)
    detail(f"scene loaded in {time.perf_counter() - t_load:.2f} s")
    args.output = default_output(args.output)
    out = check_output(args.output, aovs=args.aovs)
    w, h = args.size
    describe_backend(args.backend)
    t0 = time.perf_counter()
    with progress_bar(f"rendering {w}x{h}", w * h, unit="px", enabled=not quiet()) as bar:
        image = render_for_file(out, scene, w, h, view=args.view, aovs=args.aovs,
                                backend=args.backend, specialize=args.specialize,
                                progress=fraction_callback(bar))
    detail(f"rendered in {time.perf_counter() - t0:.2f} s (compile included)")
    try:
        write_image(out, image)
    except OSError as e:   # permissions, a full disk: the old file is kept (atomic write)
        raise SceneError(f"cannot write: {e.strerror or e}", str(out)) from None
    done = f"({w}x{h}, {args.view}, {time.perf_counter() - t0:.2f} s)"
    if out == "-":   # stdout holds the picture: the line goes to stderr
        detail(f"wrote the picture to stdout {done}")
    else:
        info(f"wrote {out} {done}")


def named(path: str, example: str = "out.png") -> str:
    """`path`, unless it is empty: Path("") would be ".", the current folder."""
    if not str(path).strip():
        raise SceneError(f"the output file name is empty; give one like {example}", "-o")
    return path


def default_output(requested: str | None, default: str = "out.png") -> str:
    """-o as given (the user asked for that name, so it is replaced); without -o, out.png or,
    when that exists, the next free out-1.png, out-2.png, ...: a bare `sdfray render` never
    replaces an earlier picture."""
    if requested is not None:
        return named(requested, default)
    first = path = Path(default)
    n = 0
    while path.exists():
        n += 1
        path = first.with_name(f"{first.stem}-{n}{first.suffix}")
    if n and not quiet():
        print(f"sdfray: {first} exists, writing {path} (-o {first} replaces it)",
              file=sys.stderr)
    return str(path)


def describe_backend(backend: str) -> None:
    """With -v: which renderer draws (the GL context is made here rather than in the render:
    it is shared, so this costs nothing extra)."""
    if _verbosity <= 0:
        return
    if backend == "numpy":
        detail("backend: NumPy (no GL)")
        return
    from .render.gl import GLRenderer, GLUnavailable

    try:
        gl = GLRenderer.shared().info
    except GLUnavailable as e:   # the render says what to do about it
        detail(f"GL unavailable: {e}")
        return
    compute = "compute shader" if gl["compute"] else "fragment shader (GL < 4.3)"
    detail(f"GL renderer: {gl['renderer']}, {gl['version']}; {compute}")


# ---- info --------------------------------------------------------------------------------

def configure_info(p):
    pass


def run_info(args):
    import platform
    from importlib.metadata import PackageNotFoundError, version

    from . import __version__

    print(f"sdfray {__version__}, Python {platform.python_version()} on {platform.machine()}")
    for pkg in ("numpy", "moderngl", "glcontext", "pillow", "jinja2"):
        try:
            print(f"  {pkg} {version(pkg)}")
        except PackageNotFoundError:
            print(f"  {pkg}: not installed")
    from .render.gl import GLRenderer, GLUnavailable

    try:
        info = GLRenderer.shared().info
    except GLUnavailable as e:
        print(f"GL: unavailable: {e}")
        return
    print(f"GL renderer: {info['renderer']}")
    print(f"GL version:  {info['version']} ({info['vendor']})")
    print(f"compute shaders: {'yes' if info['compute'] else 'no (fragment fallback)'}")


# ---- sheet and sweep ---------------------------------------------------------------------

def parse_tile(text: str) -> tuple[int, int]:
    w, h = parse_size(text)
    if not (16 <= w <= 4096 and 16 <= h <= 4096):
        raise argparse.ArgumentTypeError(f"tile width and height must be 16..4096, got {text!r}")
    return w, h


def parse_views(text: str) -> list[str]:
    views = [v.strip() for v in text.split(",")]
    for v in views:
        if v not in VIEWS:
            raise argparse.ArgumentTypeError(f"unknown view {v!r} (choose from "
                                             f"{', '.join(VIEWS)})")
    return views


def _add_sheet_output(p, default: str, tile: str):
    p.add_argument("-o", "--output", default=default,
                   help=f"picture to write, in the format of its extension (.png .jpg .webp "
                        f".tif .bmp; default: {default})")
    p.add_argument("--tile", type=parse_tile, default=parse_size(tile), metavar="WxH",
                   help=f"size of each tile in pixels (default: {tile})")
    p.add_argument("--title", default=None, help="text drawn above the tiles")


def configure_sheet(p):
    add_scene_arguments(p)
    _add_sheet_output(p, "sheet.png", "320x180")
    p.add_argument("--columns", type=int, default=4, metavar="N",
                   help="tiles per row (default: 4)")
    p.epilog = ("Tiles: every view (" + ", ".join(VIEWS) + "), then the beauty image with each "
                "feature toggled. One compiled shader draws them all.")


def run_sheet(args):
    from .progress import fraction_callback, progress_bar
    from .sheet import contact_sheet

    scene = scene_from_args(args)
    out = check_output(args.output, floats=False)
    describe_backend(args.backend)
    if not 1 <= args.columns <= 64:
        raise SceneError(f"must be 1..64, got {args.columns}", "--columns")
    t0 = time.perf_counter()
    title = args.title
    if title is None:
        name = Path(args.scene).name if args.scene else "still life"
        title = f"{name}: every view, each feature toggled"
    tiles = len(VIEWS) + len(TOGGLE_FLAGS)   # every view, then each toggle flipped
    with progress_bar("contact sheet", tiles, unit="tile", enabled=not quiet()) as bar:
        sheet = contact_sheet(scene, args.tile, columns=args.columns, title=title,
                              backend=args.backend, progress=fraction_callback(bar))
    sheet.save(out)
    h, w = sheet.image.shape[:2]
    info(f"wrote {out} ({len(sheet.cells)} tiles, {w}x{h}, {time.perf_counter() - t0:.2f} s)")


def configure_sweep(p):
    add_scene_arguments(p)
    p.add_argument("--param", required=True, metavar="PATH=V1,V2,...",
                   help="the setting to sweep and its values, e.g. shading.shadow_k=2,8,32, "
                        "params.radius=0.5,1, shading.hard_shadows=true,false; separate vector "
                        "values with ';': 'lights[0].position=1,4,2;4,4,2;-3,4,2'")
    p.add_argument("--view", type=parse_views, default=["beauty"], metavar="VIEW[,VIEW...]",
                   help="what each row shows (default: beauty); several views give several rows")
    _add_sheet_output(p, "sweep.png", "320x180")


def run_sweep(args):
    from .progress import fraction_callback, progress_bar
    from .sheet import parse_sweep, sweep

    scene = scene_from_args(args)
    out = check_output(args.output, floats=False)
    describe_backend(args.backend)
    path, values = parse_sweep(args.param, scene)
    t0 = time.perf_counter()
    title = args.title
    if title is None:
        title = f"{Path(args.scene).name if args.scene else 'still life'}: sweep of {path}"
    tiles = len(values) * len(args.view)
    with progress_bar(f"sweep of {path}", tiles, unit="tile", enabled=not quiet()) as bar:
        sheet = sweep(scene, path, values, args.tile, views=args.view, title=title,
                      backend=args.backend, progress=fraction_callback(bar))
    sheet.save(out)
    for note in sheet.notes:
        print(f"sdfray: note: {note}", file=sys.stderr)
    h, w = sheet.image.shape[:2]
    info(f"wrote {out} ({len(sheet.cells)} tiles, {w}x{h}, {time.perf_counter() - t0:.2f} s)")


# ---- view / export ----------------------------------------------------------------------

def _hide_backend(p):
    """view and export draw in the browser: --backend (shared with render) means nothing."""
    for action in p._actions:
        if "--backend" in action.option_strings:
            action.help = argparse.SUPPRESS


def configure_view(p):
    add_scene_arguments(p)
    _hide_backend(p)
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=8800, help="port (default 8800; 0: any free one)")
    p.add_argument("--no-browser", action="store_true", help="do not open a browser")


def run_view(args):
    if not 0 <= args.port <= 65535:
        raise SceneError(f"must be 0..65535, got {args.port}", "--port")
    # base dependencies, but a hand-made environment may still lack one: say which
    missing = [name for name in VIEWER_MODULES if find_spec(name) is None]
    if missing:
        raise SceneError(f"the viewer needs {', '.join(missing)}, not installed here: "
                         f"pip install {' '.join(missing)}")
    from .viewer.server import serve

    serve(args.scene, lambda: scene_from_args(args), host=args.host, port=args.port,
          open_browser=not args.no_browser)


def configure_export(p):
    add_scene_arguments(p)
    _hide_backend(p)
    p.add_argument("--html", metavar="FILE", help="one self-contained HTML viewer (file:// ok)")
    p.add_argument("--shadertoy", metavar="FILE", help="a Shadertoy image shader (mainImage)")
    p.add_argument("--glsl", metavar="FILE", help="a GLSL 4.30 fragment shader")
    p.add_argument("--view", default="beauty", choices=VIEWS,
                   help="view mode baked into --shadertoy and --glsl")
    p.add_argument("--size", type=parse_size, default=(1280, 720), metavar="WxH",
                   help="image size listed in the --glsl header (default: 1280x720)")


def run_export(args):
    from .export import export_files

    scene = scene_from_args(args)
    name = Path(args.scene).name if args.scene else "default scene"
    for out in export_files(scene, name, html=args.html, shadertoy=args.shadertoy,
                            glsl=args.glsl, view=args.view, size=args.size):
        info(f"wrote {out}")


# ---- mesh -------------------------------------------------------------------------------

def configure_mesh(p):
    from .mesh import FORMATS
    from .mesh.sample import MAX_RESOLUTION, MIN_RESOLUTION

    add_scene_arguments(p)
    for action in p._actions:   # shading means nothing to a mesh; --backend narrows
        if action.dest.startswith("toggle_") or action.dest in ("shading_preset", "aa"):
            action.help = argparse.SUPPRESS   # still taken: a render's flags can be reused
    for group in p._action_groups:   # and their heading goes with them
        if group.title == "features":
            group.title = group.description = None
        if "--backend" in action.option_strings:
            action.choices, action.default = ("auto", "gl", "numpy"), "auto"
            action.help = ("where the distance field is sampled: gl (GPU compute shader), "
                           "numpy (no GL), auto (gl when a GL 4.3 context can be made)")
    p.add_argument("-o", "--output", default=None,
                   help=f"mesh file, in the format of its extension ({' '.join(FORMATS)}; "
                        ".stl is binary; .ply, .glb, .obj keep per-vertex colours), replaced "
                        "if it exists (default: mesh.stl, or the next free mesh-1.stl, ...)")
    size = p.add_mutually_exclusive_group()
    size.add_argument("--resolution", type=int, default=None, metavar="N",
                      help=f"voxels along the longest side of the shape's box "
                           f"({MIN_RESOLUTION}..{MAX_RESOLUTION}; default 256)")
    size.add_argument("--voxel", type=float, default=None, metavar="SIZE",
                      help="voxel edge in scene units (instead of --resolution)")
    p.add_argument("--bounds", default=None, metavar="x0,y0,z0,x1,y1,z1",
                   help="mesh inside this box (default: the shape's own box, from its tree); "
                        "needed for unbounded shapes (planes, infinite repeats): the cut is "
                        "capped, so the mesh stays closed")
    # `--bounds -1,-1,-1,1,1,1`: a value that starts with a minus is a value, not a flag
    p._negative_number_matcher = re.compile(r"^-[\d.][\d.,eE+-]*$")
    p.add_argument("--sharp", action="store_true",
                   help="dual contouring: keeps edges and corners sharp (default: marching "
                        "cubes, smooth)")
    p.add_argument("--faces", type=int, default=None, metavar="N",
                   help="simplify to about N triangles (quadric decimation)")
    p.add_argument("--ground", action="store_true",
                   help="keep the planes of the scene's top-level union (by default a render "
                        "scene's ground plane is left out); needs --bounds")
    p.add_argument("--no-colors", dest="colors", action="store_false",
                   help="no per-vertex colours from the materials")
    p.epilog = ("Prints one line: triangles, watertight (every edge shared by two triangles, "
                "one winding), max |sdf| at the vertices (in voxels), time.")


def run_mesh(args):
    from .mesh import check_mesh_path, report_of, to_mesh, write_mesh
    from .progress import fraction_callback, progress_bar

    args.output = default_output(args.output, "mesh.stl")
    out = Path(args.output)
    check_mesh_path(out)
    if out.is_dir():
        raise SceneError("is a folder; give a file name like part.stl", str(out))
    if not out.parent.is_dir():
        raise SceneError(f"folder {str(out.parent)!r} does not exist", str(out))
    scene = scene_from_args(args)
    with progress_bar("meshing", 1000, enabled=not quiet()) as bar:
        mesh = to_mesh(scene, resolution=args.resolution, voxel=args.voxel, bounds=args.bounds,
                       sharp=args.sharp, faces=args.faces, ground=args.ground,
                       colors=args.colors, backend=args.backend,
                       progress=fraction_callback(bar))
    report = report_of(mesh)
    write_mesh(mesh, out)   # first: an empty mesh is refused in one line
    for note in report.notes:
        print(f"sdfray: note: {note}", file=sys.stderr)
    detail(f"sampled {report.bricks} of {report.bricks_total} bricks, {report.samples:,} "
           f"distance evaluations on {report.device}")
    info(f"wrote {out} ({report.summary()})")


def configure_animate(p):
    add_scene_arguments(p)
    p.add_argument("-o", "--output", default="out.mp4",
                   help="the film, by its extension: .mp4 (H.264, yuv420p: even sizes), .webm "
                        "(VP9), .gif (one palette, looping), or a PNG sequence like "
                        "frames/%%05d.png (default: out.mp4)")
    p.add_argument("--duration", type=float, default=None, metavar="SECONDS",
                   help="length in seconds (default: the scene's own: its longest keyframe "
                        "track or orbit period)")
    p.add_argument("--fps", type=float, default=30.0, help="frames per second (default: 30)")
    p.add_argument("--size", type=parse_size, default=(640, 360), metavar="WxH",
                   help="frame size in pixels (default: 640x360)")
    p.add_argument("--frames", default=None, metavar="A:B",
                   help="render only frames A to B-1 (frame n shows t = n / fps; either end "
                        "may be left out: 30: or :60)")
    # `--frames -3:5` is a (wrong) value, checked with its own message, not an unknown flag
    p._negative_number_matcher = re.compile(r"^-[\d.][\d.,:eE+-]*$")
    p.add_argument("--view", default="beauty", choices=VIEWS, help="what each frame shows")
    p.add_argument("--frame-dir", default=None, metavar="DIR",
                   help="where the frames are kept (default: OUTPUT.frames beside the output; "
                        "a PNG sequence is its own). Running the same command again renders "
                        "only the frames missing there or changed by an edit of the scene")
    p.add_argument("--encoder-preset", default=None, metavar="NAME",
                   help="libx264's speed/size trade-off, for .mp4 only: ultrafast, superfast, "
                        "veryfast, faster, fast, medium, slow, slower, veryslow (default: "
                        "medium)")
    p.add_argument("--crf", type=int, default=None,
                   help="quality of .mp4 (H.264: 0 lossless .. 51, default 18) or .webm (VP9: "
                        "0 .. 63, default 30); lower is better")
    p.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                   help="render the frames on Ray workers, each with its own GL context: "
                        "without ADDRESS a local Ray starts here; with one (ray://host:10001 "
                        "or auto) the frames go to that cluster. Same frames, byte for byte")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="Ray workers (default: one per GPU with --gpus, else per 2 CPUs)")
    p.add_argument("--gpus", type=float, default=0, metavar="G",
                   help="GPUs each Ray worker asks for (1: one worker per GPU, each on its "
                        "own EGL device, by index; default: 0, CPU rendering)")
    p.epilog = ("A value of the scene may move with time: sr.Keyframes({0: 0, 2: 1}, "
                "ease='smooth'), sr.orbit(...), sr.turntable(...), or any function of t. "
                "Ctrl-C stops and writes a film of the frames done; run the command again to "
                "go on (README 'Animation').")


def run_animate(args):
    from .animate import Interrupted, animate, describe, parse_frames

    scene = scene_from_args(args)
    frames = parse_frames(args.frames) if args.frames else None
    if args.workers is not None and not 1 <= args.workers <= 4096:
        raise SceneError(f"must be 1..4096, got {args.workers}", "--workers")
    if args.ray is None and (args.workers is not None or args.gpus):
        raise SceneError("--workers and --gpus are for Ray: add --ray")
    describe_backend(args.backend)
    try:
        result = animate(scene, args.output, duration=args.duration, fps=args.fps,
                         size=args.size, frames=frames, frame_dir=args.frame_dir,
                         view=args.view, backend=args.backend, ray=args.ray,
                         workers=args.workers, gpus=args.gpus,
                         encoder_preset=args.encoder_preset,
                         crf=args.crf, progress=not quiet(),
                         paths=[str(Path(args.scene).parent)] if args.scene else [],
                         log=None if quiet() else lambda line: print(f"sdfray: {line}",
                                                                     file=sys.stderr))
    except Interrupted as e:
        r = e.result
        if r.output is not None:
            print(f"sdfray: interrupted: {describe(r)[len('wrote '):]} written; run the same "
                  "command again to go on", file=sys.stderr)
            e.reported = True   # main() need not say "interrupted" again
        raise
    info(describe(result))


# ---- reference -----------------------------------------------------------------------------

def parse_reference_layers(text: str) -> tuple[str, ...]:
    from .render.montecarlo import LAYERS

    return layer_list(text, LAYERS, empty_ok=False)


def configure_reference(p):
    add_scene_arguments(p)
    for action in p._actions:   # a compute shader or its NumPy twin; no fragment path
        if "--backend" in action.option_strings:
            action.choices = ("gl", "numpy", "auto")
            action.help = ("gl: OpenGL compute shader (GL 4.3); numpy: its NumPy twin (small "
                           "images); auto: gl when a context can be made, else numpy")
    p.add_argument("-o", "--output", default=None,
                   help="file to write: .png (.jpg .webp .tif .bmp) one layer as a picture, "
                        ".npy one layer as float32 (height, width), .npz every layer and "
                        "'hit' (default: reference.png, or the next free reference-1.png, ...)")
    p.add_argument("--samples", type=int, default=4096, metavar="N",
                   help="samples per pixel, per light and for the AO (default: 4096; the error "
                        "falls as 1/sqrt(N))")
    p.add_argument("--size", type=parse_size, default=(640, 360), metavar="WxH",
                   help="image size in pixels (default: 640x360)")
    p.add_argument("--aovs", type=parse_reference_layers, default=("shadow",),
                   metavar="shadow,ao,...",
                   help="what to compute: shadow (visible fraction of the lights, each a sphere "
                        "of lights[i].radius), ao (cosine-weighted open fraction of the "
                        "hemisphere within shading.reference_ao_distance), shadow-error, "
                        "ao-error (the scene's approximation minus the reference; as a picture, "
                        "the error view's map); default: shadow")
    p.add_argument("--batch", type=int, default=None, metavar="N",
                   help="samples per dispatch (default: by image size; the result does not "
                        "depend on it)")
    p.epilog = ("Ground truth for the soft shadow and the AO: every sample is a ray marched "
                "exactly (sphere tracing to the hit epsilon). The same seed "
                "(shading.reference_seed) gives the same picture on gl and numpy.")


def run_reference(args):
    from .progress import fraction_callback, progress_bar
    from .render.montecarlo import check_reference_path, save_reference

    scene = scene_from_args(args)
    if not 1 <= args.samples <= 10**7:
        raise SceneError(f"must be 1..10000000, got {args.samples}", "--samples")
    if args.batch is not None and not 1 <= args.batch <= 4096:
        raise SceneError(f"must be 1..4096, got {args.batch}", "--batch")
    args.output = default_output(args.output, "reference.png")
    check_output(args.output)   # the folder exists; then the layers fit the format
    check_reference_path(args.output, args.aovs)
    w, h = args.size
    describe_backend(args.backend)
    t0 = time.perf_counter()
    label = f"reference {w}x{h}, {args.samples} samples"
    with progress_bar(label, args.samples, unit="sample", enabled=not quiet()) as bar:
        try:
            save_reference(args.output, scene, w, h, samples=args.samples, layers=args.aovs,
                           backend=args.backend, batch=args.batch,
                           progress=fraction_callback(bar))
        except OSError as e:   # permissions, a full disk: the old file is kept (atomic write)
            raise SceneError(f"cannot write: {e.strerror or e}", args.output) from None
    info(f"wrote {args.output} ({w}x{h}, {', '.join(args.aovs)}, {args.samples} samples, "
         f"{time.perf_counter() - t0:.2f} s)")


def configure_bench(p):
    p.add_argument("--full", action="store_true",
                   help="the long form: 640x360, 1280x720 and 1920x1080, 5 frames per cell "
                        "(default: a quick table at 320x180 and 640x360, 3 frames per cell)")
    p.add_argument("--repeats", type=int, default=None,
                   help="frames timed per cell (default: 3, or 5 with --full)")


def run_bench(args):
    from .bench import FULL, QUICK
    from .bench import run_bench as bench

    sizes, repeats = FULL if args.full else QUICK
    if args.repeats is not None:
        if not 1 <= args.repeats <= 1000:
            raise SceneError(f"must be 1..1000, got {args.repeats}", "--repeats")
        repeats = args.repeats
    bench(repeats, sizes)


def configure_completion(p):
    p.add_argument("shell", choices=("bash", "zsh"))
    p.epilog = ('bash: eval "$(sdfray completion bash)" in ~/.bashrc; zsh: sdfray completion '
                "zsh > a folder on $fpath, as _sdfray")


# arguments that name files: the shell completes them with file names
_FILE_ARGUMENTS = ("scene", "output", "params", "html", "shadertoy", "glsl", "frame_dir")


def run_completion(args):
    import shtab

    parser = build_parser()
    commands = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for p in [parser, *commands[0].choices.values()]:
        for action in p._actions:
            if action.dest in _FILE_ARGUMENTS:
                action.complete = shtab.FILE
    print(shtab.complete(parser, shell=args.shell))


COMMANDS = {
    "render": (configure_render, run_render,
               "render a scene to an image file (.png, .jpg, .exr, ...)"),
    "view": (configure_view, run_view, "live viewer in the browser, with a slider for every knob"),
    "export": (configure_export, run_export, "write an HTML viewer, Shadertoy or GLSL shader"),
    "animate": (configure_animate, run_animate,
                "render an animated scene to .mp4, .webm, .gif or PNG frames (resumable)"),
    "info": (configure_info, run_info, "GL renderer and version, compute support, packages"),
    "mesh": (configure_mesh, run_mesh,
             "export the scene's surface as a closed mesh (.stl .obj .ply .glb .3mf)"),
    "bench": (configure_bench, run_bench, "quick table of render times on this machine"),
    "sheet": (configure_sheet, run_sheet,
              "contact sheet: every view and each feature toggled, labelled, in one PNG"),
    "sweep": (configure_sweep, run_sweep,
              "a labelled strip of renders over the values of one setting"),
    "reference": (configure_reference, run_reference,
                  "Monte Carlo ground truth of the shadows and AO, and the error of the "
                  "approximations"),
    "completion": (configure_completion, run_completion,
                   "print a shell completion script (bash or zsh)"),
}


def add_global_flags(p: argparse.ArgumentParser, *, in_command: bool) -> None:
    """--traceback, -q and -v, taken before the command and after it (`sdfray -q render` and
    `sdfray render -q`). A command's copy has no default, so it never hides the other."""
    unset = {"default": argparse.SUPPRESS} if in_command else {}
    p.add_argument("--traceback", action="store_true", **unset,
                   help="on an error, print the full traceback instead of one line")
    loud = p.add_mutually_exclusive_group()
    loud.add_argument("-q", "--quiet", action="store_true", **unset,
                      help="no progress or info lines (errors still print)")
    loud.add_argument("-v", "--verbose", action="store_true", **unset,
                      help="also print the GL renderer and timings on stderr")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sdfray", description="Shade raymarched signed-distance-field scenes.")
    parser.add_argument("--version", action="version", version=f"sdfray {__version__}")
    add_global_flags(parser, in_command=False)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    parser.commands = {}
    for name, (configure, _run, help_text) in COMMANDS.items():
        command = parser.commands[name] = sub.add_parser(name, help=help_text,
                                                         description=help_text)
        configure(command)
        add_global_flags(command, in_command=True)
    return parser


def parse_command_line(parser, argv):
    """The parsed arguments; a word no command takes is refused by that command's parser, so
    the message points at its --help."""
    args, extra = parser.parse_known_args(argv)
    if extra:
        owner = parser.commands.get(args.command, parser)
        owner.error(f"unrecognized arguments: {' '.join(extra)}")
    return args


def main(argv=None) -> int:
    global _verbosity
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser()
    args = parse_command_line(parser, argv)
    if args.command is None:   # a bare `sdfray [flags]` renders
        args = parse_command_line(parser, ["render", *argv])
    if args.quiet and args.verbose:
        parser.error("-q and -v contradict each other; give one")
    _verbosity = -1 if args.quiet else 1 if args.verbose else 0
    _configure, run, _help = COMMANDS[args.command]
    t0 = time.perf_counter()
    try:
        run(args)
    except (SceneError, KeyboardInterrupt) as e:
        if args.traceback:   # the cause too: the loader's one-line error hides its context
            e.__suppress_context__ = False
            traceback.print_exception(e)
        elif isinstance(e, SceneError):
            # a fault of the whole shape tree ("sdf: ...", found once the scene has loaded, as
            # it compiles) is the scene file's: name it
            scene = getattr(args, "scene", None) if getattr(args, "scene_loaded", False) else None
            whole_tree = scene and (e.where == "sdf" or (e.where or "").startswith("sdf."))
            print(f"sdfray: {Path(scene).name + ': ' if whole_tree else ''}{e}", file=sys.stderr)
        elif not getattr(e, "reported", False):
            print("sdfray: interrupted", file=sys.stderr)
        return EXIT_USAGE if isinstance(e, SceneError) else 130
    except (MemoryError, RecursionError) as e:   # a scene too big for this machine, in a walk
        if args.traceback:                       # or buffer no budget foresaw: one line too
            traceback.print_exception(e)
        else:
            what = "out of memory" if isinstance(e, MemoryError) else "the scene is nested too deep"
            print(f"sdfray: {what} ({type(e).__name__}); make the scene smaller (sr.instances "
                  f"for copies of one shape) or the picture smaller", file=sys.stderr)
        return EXIT_USAGE
    detail(f"{args.command} took {time.perf_counter() - t0:.2f} s")
    return 0
