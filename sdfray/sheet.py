"""Contact sheets and sweeps: many renders of one scene in one labelled PNG.

    contact_sheet(scene)                     every view, then beauty with each feature toggled
    sweep(scene, "shading.shadow_k", [2, 8, 32])    one tile per value of a setting path

All tiles of a sheet are drawn by one compiled program: views, toggles and every setting a path
can reach are uniforms, so switching them never recompiles. Labels are drawn with Pillow, in
DejaVu Sans where Debian's fonts-dejavu-core is installed, else Pillow's own font at the same size.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .scene.errors import SceneError
from .scene.paths import get_path
from .scene.scene import Scene, Shading, unused_setting
from .scene.settings import VIEWS, toggles_of

FONT_DIR = Path("/usr/share/fonts/truetype/dejavu")
FONT_REGULAR = FONT_DIR / "DejaVuSans.ttf"
FONT_BOLD = FONT_DIR / "DejaVuSans-Bold.ttf"

BACKGROUND = (30, 31, 34)  # sheet background: reads on light and dark pages
TEXT = (236, 236, 236)
DIM_TEXT = (170, 172, 178)
PAD = 6  # pixels between tiles and around the sheet


# ---- fonts -------------------------------------------------------------------------------


@lru_cache(maxsize=32)
def load_font(size: int, bold: bool = False):
    """DejaVu Sans at `size` pixels; Pillow's bundled font at the same size when it is missing."""
    path = FONT_BOLD if bold else FONT_REGULAR
    for candidate in (path, FONT_REGULAR):
        try:
            return ImageFont.truetype(str(candidate), size)
        except OSError:
            continue
    try:
        return ImageFont.load_default(size=size)  # Pillow >= 10.1 with FreeType
    except TypeError:  # pragma: no cover - very old Pillow: a small bitmap font
        return ImageFont.load_default()


def _text_width(font, text: str) -> float:
    return font.getlength(text)


def fit_text(text: str, size: int, width: int, *, bold: bool = False, min_size: int = 10):
    """(font, text) that fits `width` pixels: shrink the font down to min_size, then cut the
    text with an ellipsis. A glyph is at least a pixel wide, so only the first `width`
    characters can show; the cut is found by bisection (a 100,000-character title costs as
    much as a short one)."""
    text = text[:width + 1]
    for s in range(size, min_size - 1, -1):
        font = load_font(s, bold)
        if _text_width(font, text) <= width:
            return font, text
    font = load_font(min_size, bold)
    lo, hi = 1, len(text)   # the longest prefix that fits with its ellipsis, in lo
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if _text_width(font, text[:mid] + "…") <= width:
            lo = mid
        else:
            hi = mid - 1
    return font, text[:lo].rstrip() + "…"


# ---- colour maps (the same formulas as views.glsl) -----------------------------------------


def heat_ramp(x) -> np.ndarray:
    """views.glsl heatRamp: black, blue, magenta, orange, yellow (float RGB in 0..1)."""
    x = np.clip(np.asarray(x, np.float32), 0.0, 1.0)
    c = np.stack([1.5 * x, 2.0 * x - 0.75, 0.5 + 1.5 * x - 2.5 * x * x], -1)
    return np.clip(c, 0.0, 1.0) * np.minimum(1.0, 6.0 * x)[..., None]


def steps_scale(steps, max_steps: int):
    """views.glsl stepsScale: log(steps) / log(max_steps)."""
    return np.log(np.maximum(steps, 1.0)) / math.log(max(float(max_steps), 2.0))


# ---- the sheet ---------------------------------------------------------------------------


@dataclass
class Cell:
    """One tile of a sheet: what it shows and where (x, y, width, height in sheet pixels)."""

    label: str
    detail: str
    view: str
    box: tuple[int, int, int, int]  # the rendered image
    label_box: tuple[int, int, int, int]  # the caption band under it
    legend: str | None = None  # "steps" or "depth" when a scale is drawn


@dataclass
class Sheet:
    image: np.ndarray  # uint8 (height, width, 3), row 0 = top
    cells: list[Cell] = field(default_factory=list)
    title: str = ""
    columns: int = 1
    tile: tuple[int, int] = (0, 0)
    notes: list[str] = field(default_factory=list)  # things a user should know (CLI prints)

    def tile_image(self, i: int) -> np.ndarray:
        x, y, w, h = self.cells[i].box
        return self.image[y : y + h, x : x + w]

    def save(self, path) -> None:
        """Write the picture atomically, in the 8-bit format of path's extension (.png, .jpg,
        .webp, .tif, .bmp)."""
        from .render.image import check_format, write_image

        check_format(path, floats=False)
        write_image(path, self.image)


@dataclass
class _Tile:
    label: str
    detail: str
    view: str
    scene: Scene
    legend: str | None = None


def _sizes(tile_w: int) -> tuple[int, int]:
    """Label and detail font sizes for a tile width."""
    label = max(11, min(22, round(tile_w / 17)))
    return label, max(10, round(label * 0.8))


def _caption_height(tile_w: int) -> int:
    label, detail = _sizes(tile_w)
    return 4 + round(label * 1.25) + 2 + round(detail * 1.2) + 8 + 4


def _title_height(tile_w: int) -> int:
    return round(_sizes(tile_w)[0] * 1.3) + 2 * PAD


class _Renderer:
    """Renders every tile of a sheet; on GL, with one compiled program for all of them."""

    def __init__(self, scene: Scene, backend: str):
        self.backend = backend
        self.gl = None
        if backend in ("gl", "gl-compute", "gl-fragment", "auto"):
            from .render.gl import GLRenderer, GLUnavailable

            try:
                self.gl = GLRenderer.shared()
            except GLUnavailable:
                if backend != "auto":
                    raise
                self.backend = "numpy"
            else:
                self.mode = {
                    "gl": "auto",
                    "auto": "auto",
                    "gl-compute": "compute",
                    "gl-fragment": "fragment",
                }[backend]

    def __call__(self, scene: Scene, width: int, height: int, view: str) -> np.ndarray:
        if self.gl is not None:
            # every tile's tree compiles to the same source, so the GL program cache hands
            # back one program; each tile's own settings and materials become its uniforms
            return self.gl.render(scene, width, height, view=view, mode=self.mode)
        from .render import render_scene

        return render_scene(scene, width, height, view=view, backend=self.backend)


def _check_tile(tile) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in tile)
    except (TypeError, ValueError):
        raise SceneError(f"must be (width, height), got {tile!r}", "tile") from None
    if not (16 <= w <= 4096 and 16 <= h <= 4096):
        raise SceneError(f"width and height must be 16..4096, got {w}x{h}", "tile")
    return w, h


def _compose(
    tiles: list[_Tile], tile, columns: int, title: str, backend: str, base: Scene, progress=None
) -> Sheet:
    tw, th = _check_tile(tile)
    columns = max(1, min(columns, len(tiles)))
    rows = math.ceil(len(tiles) / columns)
    cap = _caption_height(tw)
    top = _title_height(tw) if title else PAD
    width = PAD + columns * (tw + PAD)
    height = top + rows * (th + cap + PAD)
    canvas = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(canvas)
    render = _Renderer(base, backend)
    label_size, detail_size = _sizes(tw)
    if title:
        font, text = fit_text(title, round(label_size * 1.15), width - 2 * PAD, bold=True)
        draw.text((PAD, PAD), text, font=font, fill=TEXT)
    cells = []
    for i, t in enumerate(tiles):
        r, c = divmod(i, columns)
        x = PAD + c * (tw + PAD)
        y = top + r * (th + cap + PAD)
        img = np.ascontiguousarray(render(t.scene, tw, th, t.view))
        canvas.paste(Image.fromarray(img), (x, y))
        label_box = (x, y + th, tw, cap)
        _draw_caption(canvas, draw, t, label_box, label_size, detail_size)
        cells.append(Cell(t.label, t.detail, t.view, (x, y, tw, th), label_box, t.legend))
        if progress is not None:
            progress((i + 1) / len(tiles))
    return Sheet(np.asarray(canvas), cells, title, columns, (tw, th))


def _draw_caption(canvas, draw, t: _Tile, box, label_size: int, detail_size: int):
    x, y, w, _h = box
    font, text = fit_text(t.label, label_size, w - 4, bold=True)
    draw.text((x + 2, y + 4), text, font=font, fill=TEXT)
    y2 = y + 4 + round(label_size * 1.25) + 2
    if t.legend is None:
        font, text = fit_text(t.detail, detail_size, w - 4)
        draw.text((x + 2, y2), text, font=font, fill=DIM_TEXT)
        return
    _draw_legend(canvas, draw, t.legend, t.scene, (x + 2, y2, w - 4), detail_size)


def _draw_legend(canvas, draw, kind: str, scene: Scene, box, size: int):
    """A colour bar with ticks: the steps heat ramp (log scale) or the depth grey ramp."""
    x, y, w = box
    font = load_font(max(9, size - 1))
    unit = "steps" if kind == "steps" else "distance"
    unit_w = round(_text_width(font, unit)) + 6
    bar_w = max(20, w - unit_w)
    bar_h = 6
    s = np.linspace(0.0, 1.0, bar_w, dtype=np.float32)
    if kind == "steps":
        n = scene.shading.max_steps
        rgb = heat_ramp(s)
        ticks, v = [], 1
        while v < n:
            ticks.append(v)
            v *= 4
        if ticks and steps_scale(ticks[-1], n) > 0.85:
            ticks.pop()
        ticks.append(n)
        positions = [float(steps_scale(v, n)) for v in ticks]
    else:
        dm = scene.shading.depth_max
        rgb = np.repeat(s[:, None], 3, 1)
        ticks = [0.0, dm / 2, dm]
        positions = [0.0, 0.5, 1.0]
    bar = (np.clip(rgb, 0, 1) * 255 + 0.5).astype(np.uint8)[None].repeat(bar_h, 0)
    canvas.paste(Image.fromarray(bar), (x, y))
    draw.text((x + bar_w + 6, y - 3), unit, font=font, fill=DIM_TEXT)
    ty = y + bar_h + 1
    for v, p in zip(ticks, positions):
        label = f"{v:g}"
        lw = _text_width(font, label)
        tx = x + p * (bar_w - 1)
        draw.line([(tx, y + bar_h), (tx, y + bar_h + 1)], fill=TEXT)
        tx = min(max(tx - lw / 2, x), x + bar_w - lw)
        draw.text((tx, ty), label, font=font, fill=DIM_TEXT)


# ---- what a contact sheet holds --------------------------------------------------------------


def _variant(scene: Scene) -> Scene:
    """A copy that shares the (immutable) SDF tree, so settings can change without touching
    the original and the tree compiles once."""
    return copy.deepcopy(scene, memo={id(scene.sdf): scene.sdf})


def _view_detail(scene: Scene, view: str, n_materials: int) -> str:
    sh, fog = scene.shading, scene.fog
    if view == "beauty":   # the shorter list, so it fits the tile
        on = [name.replace("_", " ") for name in sh.TOGGLES if getattr(sh, name)]
        off = [name.replace("_", " ") for name in sh.TOGGLES if not getattr(sh, name)]
        if not off:
            return "every feature on"
        return "on: " + (", ".join(on) or "nothing") if len(on) <= len(off) else \
            "all on but " + ", ".join(off)
    if view == "normals":
        return "n·0.5+0.5: R=+x  G=+y  B=+z"
    if view == "diffuse":
        return "Σ light·max(n·l, 0)" if sh.diffuse else "diffuse is off"
    if view == "specular":
        return "Σ light·spec·max(n·h, 0)^shininess" if sh.specular else "specular is off"
    if view == "shadow":
        if not sh.shadows:
            return "shadows are off (1 everywhere)"
        if sh.hard_shadows:
            return "hard shadows: lit 1, hit 0"
        two_sided = sh.improved_shadows and sh.two_sided_shadows
        method = ("two-sided penumbra" if two_sided else "improved soft" if sh.improved_shadows
                  else "k·h/t soft")
        ks = sorted({f"r {light.radius:g}" if two_sided and light.radius > 0 else
                     f"k {sh.shadow_k if light.shadow_k is None else light.shadow_k:g}"
                     for light in scene.lights})   # a sized light's penumbra is its size's
        return f"{method}, {', '.join(ks)} (1 = lit)"
    if view == "ao":
        if not sh.ao:
            return "AO is off (1 everywhere)"
        if sh.cone_ao:
            return (f"cone AO: {sh.ao_directions} cones, reach {sh.ao_radius:g} (1 = open)")
        return f"1 − {sh.ao_strength:g}·occ, {sh.ao_samples} samples (1 = open)"
    if view in ("shadow-error", "ao-error"):
        return f"red too bright, blue too dark, ±{sh.error_range:g}"
    if view == "fog":
        if not sh.fog:
            return "fog is off (0 everywhere)"
        return f"1 − exp(−{fog.density:g}·distance)"
    if view == "material":
        return f"{n_materials} materials, a colour each"
    if view == "slice":
        return (f"distance on {'xyz'[sh.slice_axis]} = {sh.slice_offset:g}, a line every "
                f"{sh.slice_spacing:g}")
    return ""


def contact_sheet(
    scene: Scene,
    tile=(320, 180),
    *,
    columns: int = 4,
    title: str | None = None,
    backend: str = "gl",
    progress=None,
) -> Sheet:
    """Every view mode, then the beauty image with each feature toggled (those that change it
    under the scene's settings: no AA toggles at aa 1), in a labelled grid.
    progress(fraction), if given, is called as each tile is drawn."""
    from . import codegen

    n_materials = len(codegen.compile_sdf(scene.sdf).materials)
    tiles = [
        _Tile(
            v, _view_detail(scene, v, n_materials), v, scene, v if v in ("steps", "depth") else None
        )
        for v in VIEWS
    ]
    for f, t in toggles_of(Shading):  # each declared toggle, flipped, where that shows
        if not t.matters(scene.shading):
            continue
        name = f.name
        was = getattr(scene.shading, name)
        s = _variant(scene)
        setattr(s.shading, name, not was)
        label = "beauty: " + (t.off_label if was else t.on_label)
        detail = f"shading.{name} = {str(not was).lower()}"
        tiles.append(_Tile(label, detail, "beauty", s))
    return _compose(tiles, tile, columns, title or "", backend, scene, progress)


# ---- sweeps ------------------------------------------------------------------------------


def parse_sweep(text: str, scene: Scene | None = None) -> tuple[str, list[str]]:
    """``PATH=V1,V2,...`` -> (PATH, [V1, V2, ...]). Vector values are separated by ``;``:
    ``lights[0].position=1,4,2;4,4,2``. Given the scene, a vector setting swept with ``,``
    is refused (each number would otherwise become a whole vector of that number)."""
    if "=" not in text:
        raise SceneError(
            f"needs PATH=V1,V2,... (like shading.shadow_k=2,8,32), got {text!r}", "--param"
        )
    path, values = (part.strip() for part in text.split("=", 1))
    if not path:
        raise SceneError(f"no setting path before '=' in {text!r}", "--param")
    sep = ";" if ";" in values else ","
    items = [v.strip() for v in values.split(sep)]
    if not values or any(not v for v in items):
        raise SceneError(f"empty value in {values!r} (separate values with '{sep}')", path)
    if scene is not None and sep == "," and not items[0].startswith("#"):
        current = _current_value(scene, path)
        if isinstance(current, (tuple, list)):
            raise SceneError(
                f"holds {len(current)} numbers: separate the values with ';' "
                "(like 1,4,2;4,4,2, or 0.2;0.5 for the same number in each)",
                path,
            )
    return path, items


def _current_value(scene: Scene, path: str):
    """The value a setting path names, or None where it names none (Scene.set will say why)."""
    try:
        return get_path(scene, path)
    except SceneError:
        return None


def _format_value(v) -> str:
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (tuple, list)):
        return ", ".join(_format_value(x) for x in v)
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def sweep_scenes(scene: Scene, path: str, values) -> list[Scene]:
    """One copy of `scene` per value, with `path` set (every value checked before any render)."""
    values = list(values)
    if not values:
        raise SceneError("needs at least one value", path)
    if len(values) > 64:
        raise SceneError(f"at most 64 values, got {len(values)}", path)
    out = []
    for v in values:
        s = _variant(scene)
        try:
            s.set(path, v)
        except SceneError as e:
            hint = ""
            if isinstance(v, str) and "," not in v and "expected 3 numbers" in str(e):
                hint = " (a vector sweep separates its values with ';', like 1,4,2;4,4,2)"
            raise SceneError(f"{e}{hint}") from None
        out.append(s)
    return out


def sweep(
    scene: Scene,
    path: str,
    values,
    tile=(320, 180),
    *,
    views=("beauty",),
    title: str | None = None,
    backend: str = "gl",
    progress=None,
) -> Sheet:
    """A labelled strip: one column per value of the setting `path`, one row per view.
    progress(fraction), if given, is called as each tile is drawn."""
    views = list(views)
    for v in views:
        if v not in VIEWS:
            raise SceneError(f"unknown view {v!r} (choose from {', '.join(VIEWS)})", "view")
    values = list(values)
    scenes = sweep_scenes(scene, path, values)
    tiles = []
    for view in views:
        for v, s in zip(values, scenes):
            label = f"{path} = {_format_value(v)}"
            tiles.append(_Tile(label, view, view, s, view if view in ("steps", "depth") else None))
    if title is None:
        title = f"sweep of {path}" + (f" ({', '.join(views)})" if views != ["beauty"] else "")
    sheet = _compose(tiles, tile, len(values), title, backend, scene, progress)
    n = len(values)
    if n > 1 and all(
        np.array_equal(sheet.tile_image(r * n), sheet.tile_image(r * n + i))
        for r in range(len(views))
        for i in range(1, n)
    ):
        note = f"{path}: every value gives the same picture"
        why = unused_setting(scene, path)
        sheet.notes.append(f"{note} ({why})" if why else note)
    return sheet
