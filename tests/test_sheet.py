"""Contact sheets, sweeps, their CLI commands, the chapter examples and the README gallery."""

from __future__ import annotations

import importlib.util
import re
import shlex
from pathlib import Path

import numpy as np
import pytest

import sdfray as sr
from sdfray import sheet as sheet_mod
from sdfray.cli import build_parser, main
from sdfray.default_scene import default_scene
from sdfray.render.image import read_png
from sdfray.scene.errors import SceneError
from sdfray.scene.settings import VIEWS
from sdfray.sheet import (
    BACKGROUND,
    PAD,
    contact_sheet,
    fit_text,
    load_font,
    parse_sweep,
    sweep,
    sweep_scenes,
)

ROOT = Path(__file__).resolve().parent.parent
TILE = (96, 54)


def small_scene():
    """A ball over a floor, one light whose shadow k comes from shading.shadow_k."""
    return sr.Scene(
        sr.plane(y=0) | sr.sphere(0.6).translate(y=0.9).material(color="#c05030"),
        camera=sr.Camera(position=(0, 1.6, 4.5), target=(0, 0.5, 0), fov=45),
        lights=[sr.PointLight(position=(-3, 4, 1))],
        fog=sr.Fog(density=0.05),
    )


def caption_ink(sheet, cell) -> int:
    x, y, w, h = cell.label_box
    band = sheet.image[y : y + h, x : x + w].astype(np.int32)
    return int(np.sum(np.abs(band - BACKGROUND).max(-1) > 60))


# ---- contact sheet -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def still_life_sheet(gl_renderer):
    return contact_sheet(default_scene(), TILE, columns=4, title="still life")


def test_contact_sheet_has_every_view_then_every_toggle(still_life_sheet):
    labels = [c.label for c in still_life_sheet.cells]
    assert labels[: len(VIEWS)] == list(VIEWS)
    assert labels[len(VIEWS) :] == [
        "beauty: no diffuse",
        "beauty: no specular",
        "beauty: no shadows",
        "beauty: hard shadows",
        "beauty: no AO",
        "beauty: no fog",
        "beauty: chapter shadow",
        "beauty: outer penumbra",
        "beauty: central normals",
        "beauty: chapter AO",
        "beauty: pow(1/gamma) output",
        "beauty: AA every pixel",
        "beauty: no outlier pass",
    ]
    toggled = ["beauty"] * len(sr.Shading.TOGGLES)
    assert [c.view for c in still_life_sheet.cells] == list(VIEWS) + toggled
    assert {c.legend for c in still_life_sheet.cells} == {None, "steps", "depth"}


def test_contact_sheet_leaves_out_toggles_that_change_nothing(gl):
    """Under the chapter's preset (aa 1, the chapter's shadow) the AA toggles and the
    two-sided penumbra change no pixel, so the sheet has no tile for them; the tiles it keeps
    do change the picture."""
    scene = small_scene()
    scene.shading = sr.Shading.chapter()
    labels = [c.label for c in contact_sheet(scene, (32, 24)).cells][len(VIEWS) :]
    left_out = {"aa_edges", "aa_outliers", "two_sided_shadows"}
    assert len(labels) == len(sr.Shading.TOGGLES) - len(left_out)
    assert not any("AA" in label or "penumbra" in label for label in labels)
    base = gl.render(scene, 64, 36)
    for name in sr.Shading.TOGGLES:
        flipped = small_scene()
        flipped.shading = sr.Shading.chapter()
        setattr(flipped.shading, name, not getattr(scene.shading, name))
        same = np.array_equal(gl.render(flipped, 64, 36), base)
        assert same == (name in left_out), name


def test_contact_sheet_grid_geometry(still_life_sheet):
    s = still_life_sheet
    tw, th = TILE
    cells = s.cells
    n = len(VIEWS) + len(sr.Shading.TOGGLES)  # every view, then every toggle flipped
    rows = -(-n // 4)
    assert len(cells) == n and s.columns == 4
    xs = sorted({c.box[0] for c in cells})
    ys = sorted({c.box[1] for c in cells})
    assert len(xs) == 4 and len(ys) == rows
    assert all(b - a == tw + PAD for a, b in zip(xs, xs[1:]))
    assert len({b - a for a, b in zip(ys, ys[1:])}) == 1
    assert xs[0] == PAD and ys[0] > PAD  # room for the title
    height, width = s.image.shape[:2]
    assert width == PAD + 4 * (tw + PAD)
    for i, c in enumerate(cells):
        x, y, w, h = c.box
        assert (w, h) == (tw, th)
        assert (x, y) == (xs[i % 4], ys[i // 4])  # row-major order
        lx, ly, lw, lh = c.label_box
        assert (lx, ly, lw) == (x, y + th, tw) and lh > 10
        assert ly + lh <= height and x + w <= width
    title = s.image[: ys[0], :].astype(np.int32)
    assert np.sum(np.abs(title - BACKGROUND).max(-1) > 60) > 50


def test_contact_sheet_tiles_are_the_renders_and_labels_are_drawn(gl, still_life_sheet):
    s = still_life_sheet
    scene = default_scene()
    for i in (VIEWS.index("normals"), VIEWS.index("depth")):
        expected = gl.render(scene, *TILE, view=s.cells[i].view)
        assert np.array_equal(s.tile_image(i), expected)
    no_fog = default_scene()
    no_fog.shading.fog = False
    fog_tile = [c.label for c in s.cells].index("beauty: no fog")
    assert np.array_equal(s.tile_image(fog_tile), gl.render(no_fog, *TILE))
    for c in s.cells:
        assert caption_ink(s, c) > 40, c.label
    # the steps legend carries the heat ramp: saturated colour in its caption
    steps = s.cells[VIEWS.index("steps")]
    x, y, w, h = steps.label_box
    band = s.image[y : y + h, x : x + w].astype(np.int32)
    assert np.any(band.max(-1) - band.min(-1) > 150)


def test_sheet_does_not_change_the_scene_and_reuses_the_program(gl):
    scene = small_scene()
    gl.render(scene, 16, 16)
    count = gl.compile_count
    contact_sheet(scene, (32, 24))
    sweep(scene, "shading.shadow_k", [2, 32], (32, 24), views=["beauty", "shadow"])
    sweep(scene, "lights[0].position", ["1,4,2", "4,4,2"], (32, 24))
    assert gl.compile_count == count
    assert scene.shading.fog and scene.shading.shadow_k == 8.0
    assert scene.lights[0].position == (-3.0, 4.0, 1.0)


# ---- sweep ---------------------------------------------------------------------------------


def test_sweep_strip_geometry_labels_and_effect(gl):
    s = sweep(small_scene(), "shading.shadow_k", ["2", "8", "32"], TILE, views=["beauty", "shadow"])
    assert s.columns == 3 and len(s.cells) == 6
    assert [c.label for c in s.cells[:3]] == [f"shading.shadow_k = {k}" for k in (2, 8, 32)]
    assert [c.view for c in s.cells] == ["beauty"] * 3 + ["shadow"] * 3
    assert len({c.box[1] for c in s.cells}) == 2 and len({c.box[0] for c in s.cells}) == 3
    for c in s.cells:
        assert caption_ink(s, c) > 40
    shadows = [s.tile_image(i) for i in (3, 4, 5)]
    assert not np.array_equal(shadows[0], shadows[2])
    assert s.notes == []


def test_sweep_of_a_vector_and_a_param(gl):
    scene = small_scene()
    scenes = sweep_scenes(scene, "lights[0].position", ["1,4,2", "4,4,2", "-3,4,2"])
    assert [x.lights[0].position for x in scenes] == [(1, 4, 2), (4, 4, 2), (-3, 4, 2)]
    blob = sr.Scene(sr.sphere(sr.Param("radius", 0.5, 0.1, 1.0)) | sr.plane(y=-1))
    s = sweep(blob, "params.radius", ["0.3", "0.9"], TILE)
    assert not np.array_equal(s.tile_image(0), s.tile_image(1))


def test_sweep_notes_when_every_value_gives_the_same_picture(gl):
    s = sweep(default_scene(), "shading.shadow_k", ["2", "32"], (32, 24))
    assert len(s.notes) == 1 and "lights[0].shadow_k" in s.notes[0]


@pytest.mark.parametrize(
    "text, path, values",
    [
        ("shading.shadow_k=2,8,32", "shading.shadow_k", ["2", "8", "32"]),
        (
            "lights[0].position=1,4,2;4,4,2; -3,4,2",
            "lights[0].position",
            ["1,4,2", "4,4,2", "-3,4,2"],
        ),
        ("fog.color=#ff0000,#00ff00", "fog.color", ["#ff0000", "#00ff00"]),
        ("shading.hard_shadows=true,false", "shading.hard_shadows", ["true", "false"]),
    ],
)
def test_parse_sweep(text, path, values):
    assert parse_sweep(text) == (path, values)


@pytest.mark.parametrize(
    "text, message",
    [
        ("shading.shadow_k", "--param: needs PATH=V1,V2"),
        ("=1,2", "no setting path"),
        ("shading.shadow_k=2,,8", "empty value"),
        ("shading.shadow_k=", "empty value"),
    ],
)
def test_parse_sweep_errors(text, message):
    with pytest.raises(SceneError, match=re.escape(message)):
        parse_sweep(text)


def test_parse_sweep_refuses_commas_for_a_vector_setting():
    scene = small_scene()
    with pytest.raises(SceneError, match=re.escape("lights[0].position: holds 3 numbers")):
        parse_sweep("lights[0].position=1,4,2", scene)
    with pytest.raises(SceneError, match=re.escape("fog.color: holds 3 numbers")):
        parse_sweep("fog.color=0.2,0.8", scene)
    assert parse_sweep("fog.color=0.2;0.8", scene) == ("fog.color", ["0.2", "0.8"])
    assert parse_sweep("fog.color=#ff0000,#00ff00", scene)[1] == ["#ff0000", "#00ff00"]
    assert parse_sweep("shading.shadow_k=2,8", scene)[1] == ["2", "8"]
    assert parse_sweep("params.nope=1,2", scene)[1] == ["1", "2"]  # Scene.set will say why


@pytest.mark.parametrize(
    "path, values, message",
    [
        ("shading.shadow_kk", ["1"], "shading.shadow_kk: no such setting"),
        ("shading.shadow_k", ["2", "x"], "shading.shadow_k: expected a number"),
        ("shading.shadow_k", ["-1"], "must be positive"),
        ("lights[5].position", ["1,2,3"], "lights[5].position: no such light: the scene has"),
        ("params.nope", ["1"], "no Param named 'nope'"),
    ],
)
def test_sweep_scenes_errors_name_the_path(path, values, message):
    with pytest.raises(SceneError, match=re.escape(message)):
        sweep_scenes(small_scene(), path, values)


# ---- labels --------------------------------------------------------------------------------


def test_labels_use_dejavu_or_a_readable_fallback(monkeypatch):
    font = load_font(15)
    assert font.size == 15
    if sheet_mod.FONT_REGULAR.exists():
        assert "DejaVu" in font.getname()[0]
    monkeypatch.setattr(sheet_mod, "FONT_REGULAR", Path("/nonexistent/a.ttf"))
    monkeypatch.setattr(sheet_mod, "FONT_BOLD", Path("/nonexistent/b.ttf"))
    load_font.cache_clear()
    try:
        fallback = load_font(15)
        assert getattr(fallback, "size", 15) == 15
        assert fallback.getbbox("Hg")[3] - fallback.getbbox("Hg")[1] >= 10
    finally:
        load_font.cache_clear()


def test_fit_text_shrinks_then_cuts():
    font, text = fit_text("short", 14, 200)
    assert text == "short" and font.size == 14
    long = "a very long label that will never fit in a narrow tile " * 3
    font, text = fit_text(long, 14, 120)
    assert text.endswith("…") and font.getlength(text) <= 120


# ---- CLI -----------------------------------------------------------------------------------


def test_cli_sheet_and_sweep_write_pngs(tmp_path, gl):
    out = tmp_path / "sheet.png"
    assert main(["sheet", "--tile", "48x32", "--columns", "8", "-o", str(out)]) == 0
    img = read_png(out)
    assert img.shape[1] == PAD + 8 * (48 + PAD)
    out2 = tmp_path / "sweep.png"
    assert (
        main(
            [
                "sweep",
                "--param",
                "lights[0].position=1,4,2;4,4,2",
                "--view",
                "beauty,diffuse",
                "--tile",
                "48x32",
                "-o",
                str(out2),
            ]
        )
        == 0
    )
    assert read_png(out2).shape[1] == PAD + 2 * (48 + PAD)
    assert not list(tmp_path.glob(".*.tmp"))  # written atomically: no temporary left


@pytest.mark.parametrize(
    "argv, message",
    [
        (["sweep", "--param", "shading.nope=1,2"], "sdfray: shading.nope: no such setting"),
        (["sweep", "--param", "shading.shadow_k=1,oops"], "sdfray: shading.shadow_k: expected"),
        (["sweep", "--param", "lights[0].position=1,2,3"], "separate the values with ';'"),
        (
            ["sweep", "--param", "shading.shadow_k=1,2", "--view", "beauty,xray"],
            "unknown view 'xray'",
        ),
        (["sweep"], "--param"),
        (["sheet", "--tile", "4x4"], "16..4096"),
        (["sheet", "--tile", "big"], "size must look like"),
        (["sheet", "--columns", "0"], "--columns: must be 1..64"),
    ],
)
def test_cli_errors_are_one_line_exit_2(tmp_path, capsys, argv, message):
    try:
        rc = main(argv + ["-o", str(tmp_path / "x.png")])
    except SystemExit as e:
        rc = e.code
    assert rc == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("command", ["sheet", "sweep"])
def test_cli_help(capsys, command):
    with pytest.raises(SystemExit) as e:
        main([command, "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert "--tile" in out and "--output" in out
    if command == "sweep":
        assert "--param" in out and "';'" in out


# ---- examples and the README gallery ---------------------------------------------------------

CHAPTER = sorted((ROOT / "examples" / "chapter").glob("*.py"))


def test_seven_chapter_examples_in_the_chapters_order():
    assert [p.name for p in CHAPTER] == [
        "01_surface_normals.py",
        "02_diffuse.py",
        "03_specular.py",
        "04_soft_shadows.py",
        "05_ambient_occlusion.py",
        "06_fog.py",
        "07_full_lighting.py",
    ]


@pytest.mark.parametrize(
    "path", CHAPTER + sorted((ROOT / "examples").glob("*.py")), ids=lambda p: p.name
)
def test_example_loads_renders_and_its_commands_parse(gl, path):
    from sdfray.loader import load_scene

    scene = load_scene(str(path))
    img = gl.render(scene, 48, 27)
    assert img.shape == (27, 48, 3) and img.std() > 3
    text = path.read_text()
    doc = text.split('"""')[1].replace("\\\n", " ")  # join continued lines
    commands = [" ".join(m.split()) for m in re.findall(r"^ +(sdfray .+)$", doc, re.M)]
    assert commands, f"{path.name}: no sdfray command in the docstring"
    rel = str(path.relative_to(ROOT))
    for c in commands:
        argv = shlex.split(c, comments=True)[1:]
        assert rel in argv, c
        args = build_parser().parse_args(argv)
        if args.command == "sweep":
            p, values = parse_sweep(args.param, scene)
            sweep_scenes(scene, p, values)  # the values are valid settings


def _gallery():
    spec = importlib.util.spec_from_file_location(
        "render_gallery", ROOT / "docs" / "render_gallery.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_readme_gallery_image_is_made_by_the_script():
    gallery = _gallery()
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## The chapter, technique by technique", 1)[1].split("\n## ")[0]
    shown = re.findall(r"!\[[^\]]*\]\((docs/images/[^)]+)\)", section)
    made = {f"docs/images/{n}.png" for n in gallery.GALLERY}
    assert set(shown) <= made
    assert {f"docs/images/{n}.png" for n in gallery.GALLERY if n.startswith("chapter-")} == set(
        shown)
    for name in gallery.GALLERY:
        assert gallery.readme_command(name) in readme, name
        build_parser().parse_args(gallery.command(name))
