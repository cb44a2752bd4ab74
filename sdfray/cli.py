"""The `sdfray` command. Each subcommand is a (configure, run) pair in COMMANDS; a user mistake
prints one line and exits with status 2, never a traceback."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .scene.errors import SceneError
from .scene.scene import VIEWS

EXIT_USAGE = 2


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


TOGGLE_FLAGS = {  # flag -> (shading field, value)
    "--no-diffuse": ("diffuse", False),
    "--no-specular": ("specular", False),
    "--no-shadows": ("shadows", False),
    "--hard-shadows": ("hard_shadows", True),
    "--no-ao": ("ao", False),
    "--no-fog": ("fog", False),
}


def add_scene_arguments(p: argparse.ArgumentParser) -> None:
    """SCENE, --set, the feature toggles and --backend: shared by every rendering command."""
    p.add_argument("scene", nargs="?", metavar="SCENE",
                   help="a .py file defining `scene`, or a .json scene file "
                        "(default: the built-in still life)")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="override a value, e.g. lights[0].position=3,5,-2 or shading.shadow_k=16 "
                        "or params.radius=0.5 (repeatable)")
    for flag, (name, value) in TOGGLE_FLAGS.items():
        what = "use hard shadows" if value else f"turn {name.replace('_', ' ')} off"
        p.add_argument(flag, dest=f"toggle_{name}", action="store_const", const=value,
                       default=None, help=what)
    p.add_argument("--backend", default="gl",
                   choices=("gl", "gl-compute", "gl-fragment", "numpy", "auto"),
                   help="gl: OpenGL compute shader (fragment when GL < 4.3); numpy: no GL "
                        "needed; auto: gl when a context can be made, else numpy")


def scene_from_args(args):
    """Load SCENE and apply --set and the toggles."""
    from .loader import load_scene

    scene = load_scene(args.scene)
    for item in args.set:
        if "=" not in item:
            raise SceneError(f"--set needs PATH=VALUE, got {item!r}")
        path, value = item.split("=", 1)
        scene.set(path.strip(), value)
    for _, (name, _value) in TOGGLE_FLAGS.items():
        v = getattr(args, f"toggle_{name}")
        if v is not None:
            setattr(scene.shading, name, v)
    return scene


def check_output(path: str) -> Path:
    out = Path(path)
    if out.is_dir():
        raise SceneError("is a folder; give a file name like out.png", str(out))
    if not out.parent.exists():
        raise SceneError(f"folder {str(out.parent)!r} does not exist", str(out))
    return out


# ---- render ------------------------------------------------------------------------------

def configure_render(p):
    add_scene_arguments(p)
    p.add_argument("-o", "--output", default="out.png", help="PNG to write (default: out.png)")
    p.add_argument("--size", type=parse_size, default=(1280, 720), metavar="WxH",
                   help="image size in pixels (default: 1280x720)")
    p.add_argument("--view", default="beauty", choices=VIEWS,
                   help="what to show: the lit picture or one technique alone")


def run_render(args):
    from .render import render_scene
    from .render.image import write_png

    scene = scene_from_args(args)
    out = check_output(args.output)
    w, h = args.size
    t0 = time.perf_counter()
    image = render_scene(scene, w, h, view=args.view, backend=args.backend)
    write_png(out, image)
    print(f"wrote {out} ({w}x{h}, {args.view}, {time.perf_counter() - t0:.2f} s)")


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


COMMANDS = {
    "render": (configure_render, run_render, "render a scene to a PNG"),
    "info": (configure_info, run_info, "GL renderer and version, compute support, packages"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="sdfray", description="Shade raymarched signed-distance-field scenes.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (configure, _run, help_text) in COMMANDS.items():
        configure(sub.add_parser(name, help=help_text, description=help_text))
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        args = parser.parse_args(["render", *(argv or [])]) if argv else parser.parse_args(
            ["render"])
    _configure, run, _help = COMMANDS[args.command]
    try:
        run(args)
    except SceneError as e:
        print(f"sdfray: {e}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("sdfray: interrupted", file=sys.stderr)
        return 130
    return 0
