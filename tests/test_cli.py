"""The `sdfray` command: exit codes, outputs, options, and one-line errors for bad input
(a mistake prints one line saying where, like `scene.py:12: ...`, and exits with status 2, no
traceback; outputs are written atomically).

Most cases call `sdfray.cli.main([...])` in-process (fast, shares the GL context); a few run the
real entry points in a subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _util import one_line_error, run_cli

import sdfray as sr
from sdfray import cli
from sdfray.render.gl import GLRenderer
from sdfray.render.image import read_png

SMALL = ["--size", "48x27"]

SCENE_PY = """import sdfray as sr

scene = sr.Scene(
    sr.sphere(1).material(color="#cc8040") | sr.plane(y=-1),
    camera=sr.Camera(position=(0, 1, 5), target=(0, 0, 0), fov=45),
    lights=[sr.PointLight(position=(3, 4, 2))],
)
"""


run = run_cli


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.py").write_text(SCENE_PY)
    return tmp_path


# ---- rendering ----------------------------------------------------------------------------------


def test_a_set_that_changes_nothing_says_so(folder, capsys, gl):
    code, _, err = run(["render", "-o", "a.png", *SMALL, "--set", "shading.shadow_k=16"], capsys)
    assert code == 0
    assert err == ("sdfray: note: shading.shadow_k changes nothing here (each light sets its own "
                   "shadow_k; set lights[0].shadow_k instead)\n")
    code, _, err = run(["render", "-o", "b.png", *SMALL, "--set", "lights[0].shadow_k=16"],
                       capsys)
    assert (code, err) == (0, "")


def test_render_a_python_scene(folder, capsys, gl):
    code, out, err = run(["render", "scene.py", "-o", "a.png", *SMALL], capsys)
    assert (code, err) == (0, "")
    assert out.startswith("wrote a.png (48x27, beauty, ")
    img = read_png(folder / "a.png")
    assert img.shape == (27, 48, 3)
    from sdfray.loader import load_scene

    assert np.array_equal(
        img, load_scene("scene.py").render(48, 27, specialize=True)
    )  # the scene, exactly


def test_render_the_default_scene(folder, capsys, gl):
    code, out, _ = run(["render", "-o", "d.png", "--size", "64x36"], capsys)
    assert code == 0
    from sdfray.default_scene import default_scene

    assert np.array_equal(
        read_png(folder / "d.png"), default_scene().render(64, 36, specialize=True)
    )


def test_render_a_json_scene(folder, capsys, gl):
    from sdfray.loader import load_scene

    (folder / "scene.json").write_text(load_scene("scene.py").to_json())
    assert run(["render", "scene.json", "-o", "j.png", *SMALL], capsys)[0] == 0
    assert run(["render", "scene.py", "-o", "p.png", *SMALL], capsys)[0] == 0
    assert np.array_equal(read_png(folder / "j.png"), read_png(folder / "p.png"))


def test_a_bare_shape_is_a_scene(folder, capsys, gl):
    (folder / "shape.py").write_text("import sdfray as sr\nscene = sr.sphere(1)\n")
    assert run(["render", "shape.py", "-o", "s.png", *SMALL], capsys)[0] == 0
    assert read_png(folder / "s.png").shape == (27, 48, 3)


def test_size_sets_the_image_size(folder, capsys, gl):
    for size, shape in (("17x9", (9, 17, 3)), ("9X17", (17, 9, 3))):
        assert run(["render", "scene.py", "-o", "s.png", "--size", size], capsys)[0] == 0
        assert read_png(folder / "s.png").shape == shape


def test_views(folder, capsys, gl):
    images = {}
    for view in ("beauty", "normals", "depth"):
        assert (
            run(["render", "scene.py", "-o", f"{view}.png", "--view", view, *SMALL], capsys)[0] == 0
        )
        images[view] = read_png(folder / f"{view}.png")
    assert not np.array_equal(images["beauty"], images["normals"])
    assert not np.array_equal(images["normals"], images["depth"])


def test_set_changes_the_image(folder, capsys, gl):
    assert run(["render", "scene.py", "-o", "base.png", *SMALL], capsys)[0] == 0
    base = read_png(folder / "base.png")
    for setting in (
        "lights[0].position=-3,4,2",
        "camera.fov=30",
        "shading.shadow_k=2",
        "fog.density=0.3",
    ):
        code, _, err = run(
            ["render", "scene.py", "-o", "set.png", "--set", setting, *SMALL], capsys
        )
        assert (code, err) == (0, "")
        assert not np.array_equal(read_png(folder / "set.png"), base), setting
    # repeatable, and the same as setting the values in Python
    code, _, _ = run(
        [
            "render",
            "scene.py",
            "-o",
            "two.png",
            "--set",
            "camera.fov=30",
            "--set",
            "ambient=0.4",
            *SMALL,
        ],
        capsys,
    )
    assert code == 0
    from sdfray.loader import load_scene

    scene = load_scene("scene.py")
    scene.camera.fov = 30.0
    scene.ambient = 0.4
    scene.validate()
    assert np.array_equal(read_png(folder / "two.png"), scene.render(48, 27, specialize=True))


@pytest.mark.parametrize("flag", list(cli.TOGGLE_FLAGS))
def test_each_toggle_changes_the_image(folder, capsys, gl, flag):
    """On the default scene, which uses every technique."""
    size = ["--size", "96x54"]
    assert run(["render", "-o", "base.png", *size], capsys)[0] == 0
    assert run(["render", "-o", "toggled.png", flag, *size], capsys)[0] == 0
    base, toggled = read_png(folder / "base.png"), read_png(folder / "toggled.png")
    changed = np.any(base != toggled, axis=-1).mean()
    # tetrahedral and central normals are two estimates of one gradient (67 dB apart in
    # benchmarks/techniques.py): they differ in the last bit of a few pixels only
    least = 0.002 if flag == "--no-tetra-normals" else 0.02
    assert changed > least, f"{flag} changed only {changed:.1%} of the pixels"


def test_toggle_flags_map_to_shading():
    args = cli.build_parser().parse_args(["render", "--no-ao", "--hard-shadows"])
    scene = cli.scene_from_args(args)
    assert scene.shading.ao is False and scene.shading.hard_shadows is True
    assert scene.shading.fog is True and scene.shading.shadows is True
    # each has its way back, for scenes and presets that flipped it
    args = cli.build_parser().parse_args(["render", "--preset", "chapter",
                                          "--improved-shadows", "--cone-ao"])
    scene = cli.scene_from_args(args)
    assert scene.shading.improved_shadows is True and scene.shading.cone_ao is True
    assert scene.shading.tetra_normals is False   # the rest of the preset stays


def test_a_toggle_flag_that_changes_nothing_says_why(folder, capsys):
    args = cli.build_parser().parse_args(["render", "--preset", "chapter", "--no-cone-ao",
                                          "--aa-outliers", "--improved-shadows"])
    cli.scene_from_args(args)
    assert capsys.readouterr().err.splitlines() == [
        "sdfray: note: --no-cone-ao: cone AO is already off here",
        "sdfray: note: --aa-outliers changes nothing here (it needs aa>1)"]


def test_info_prints_the_gl_renderer(capsys, gl):
    code, out, err = run(["info"], capsys)
    assert (code, err) == (0, "")
    assert f"GL renderer: {GLRenderer.shared().info['renderer']}\n" in out
    assert "GL version:  " in out and "compute shaders: " in out
    assert out.startswith(f"sdfray {sr.__version__}, Python ")


@pytest.mark.parametrize("argv", [["--help"], ["render", "--help"], ["info", "--help"],
                                  ["mesh", "--help"], ["animate", "--help"]])
def test_help(capsys, argv):
    code, out, err = run(argv, capsys)
    assert code == 0 and err == "" and out.startswith("usage: sdfray")
    if "render" in argv or "animate" in argv:
        for option in ("--size", "--set", "-o", "--preset", "--aa", *cli.TOGGLE_FLAGS):
            assert option in out
    if "mesh" in argv:   # shading means nothing to a mesh: not offered (still taken)
        for option in ("--aa", "--preset", *cli.TOGGLE_FLAGS):
            assert f"{option} " not in out and f"{option}\n" not in out, option
    if "animate" in argv:
        assert "--encoder-preset" in out and "--shading-preset" not in out


# ---- bad input: exit 2, one line ---------------------------------------------------------------

FILES = {
    "name.py": "import sdfray as sr\n\nscene = sr.Scene(sphre(1))\n",
    "syntax.py": "import sdfray as sr\nscene = sr.Scene(\n    sr.sphere(1)\n",
    "indent.py": "import sdfray as sr\n  scene = 1\n",
    "noscene.py": "import sdfray as sr\nshape = sr.sphere(1)\n",
    "wrongtype.py": "scene = 42\n",
    "bad_radius.py": "import sdfray as sr\n\n\ndef make():\n    return sr.sphere(-2)\n\n\n"
    "scene = sr.Scene(make())\n",
    "bad_import.py": "import sdfray as sr\nimport no_such_module_here\n",
    "zero.py": "x = 1 / 0\n",
    "exits.py": "raise SystemExit(3)\n",
    "genexit.py": "raise GeneratorExit\n",
    "bad.json": '{"schema": "sdfray.scene",\n  "version": 1,\n  oops}\n',
    "other.json": '{"schema": "sdfray.scene", "version": 1, "sdf": {"op": "spere"}}',
    "scene.txt": "hello\n",
}

BAD_INPUT = [
    ("missing file", ["render", "missing.py"], "sdfray: missing.py: no such file"),
    (
        "name error",
        ["render", "name.py"],
        "sdfray: name.py:3: NameError: name 'sphre' is not defined",
    ),
    ("syntax error", ["render", "syntax.py"], "sdfray: syntax.py:2: SyntaxError: "),
    ("indentation", ["render", "indent.py"], "sdfray: indent.py:2: IndentationError: "),
    ("no scene", ["render", "noscene.py"], "sdfray: noscene.py: defines no module-level `scene`"),
    (
        "wrong type",
        ["render", "wrongtype.py"],
        "sdfray: wrongtype.py: `scene` is an int (42), expected an sdfray.Scene or a shape",
    ),
    ("no message", ["render", "genexit.py"], "sdfray: genexit.py:1: GeneratorExit"),
    ("empty output name", ["render", "-o", ""], "sdfray: -o: the output file name is empty"),
    ("empty reference name", ["reference", "-o", " "], "sdfray: -o: the output file name is "
     "empty; give one like reference.png"),
    (
        "scene error in the file",
        ["render", "bad_radius.py"],
        "sdfray: bad_radius.py:5: sphere.radius: must be positive",
    ),
    (
        "import error",
        ["render", "bad_import.py"],
        "sdfray: bad_import.py:2: ModuleNotFoundError: No module named 'no_such_module_here'",
    ),
    ("zero division", ["render", "zero.py"], "sdfray: zero.py:1: ZeroDivisionError: "),
    ("exit in the file", ["render", "exits.py"],
     "sdfray: exits.py:1: the scene file called exit()"),
    ("bad json", ["render", "bad.json"], "sdfray: bad.json: line 3: invalid JSON: "),
    (
        "bad json node",
        ["render", "other.json"],
        "sdfray: other.json: sdf: unknown operation 'spere'",
    ),
    (
        "not a scene file",
        ["render", "scene.txt"],
        "sdfray: scene.txt: expected a .py or .json scene file",
    ),
    ("a folder as scene", ["render", "."], "sdfray: .: is a folder"),
    (
        "bad --set path",
        ["render", "--set", "camera.fovv=3"],
        "sdfray: camera.fovv: no such setting (known: position, target, up, fov)",
    ),
    (
        "bad --set value",
        ["render", "--set", "shading.shadow_k=soft"],
        "sdfray: shading.shadow_k: expected a number",
    ),
    (
        "bad --set range",
        ["render", "--set", "camera.fov=180"],
        "sdfray: camera.fov: must be between 0 and 180",
    ),
    (
        "--set without =",
        ["render", "--set", "camera.fov"],
        "sdfray: --set needs PATH=VALUE, got 'camera.fov'",
    ),
    (
        "--set too many lights",
        ["render", "--set", "lights[3].position=1,2,3"],
        "sdfray: lights[3].position: no such light: the scene has 2 (lights[0] to lights[1])",
    ),
    ("bad --size", ["render", "--size", "12"], "argument --size: size must look like 1280x720"),
    ("bad --size letters", ["render", "--size", "axb"], "argument --size: size must look like"),
    ("zero --size", ["render", "--size", "0x5"], "argument --size: width and height must be"),
    ("huge --size", ["render", "--size", "20000x10"], "argument --size: width and height must"),
    ("unknown option", ["render", "--shadows-off"], "unrecognized arguments: --shadows-off"),
    ("unknown view", ["render", "--view", "xray"], "argument --view: invalid choice: 'xray'"),
    ("unknown command", ["paint"], "argument COMMAND: invalid choice: 'paint'"),
    (
        "missing folder",
        ["render", "-o", "nowhere/out.png"],
        "sdfray: nowhere/out.png: folder 'nowhere' does not exist",
    ),
    ("output is a folder", ["render", "-o", "."], "sdfray: .: is a folder"),
    (
        "output under a file",
        ["render", "-o", "scene.txt/out.png"],
        "sdfray: scene.txt/out.png: 'scene.txt' is not a folder",
    ),
]


@pytest.mark.parametrize(
    ("argv", "message"), [(a, m) for _, a, m in BAD_INPUT], ids=[name for name, _, _ in BAD_INPUT]
)
def test_bad_input_exits_2_with_one_line(folder, capsys, argv, message):
    for name, text in FILES.items():
        (folder / name).write_text(text)
    (folder / "out.png").write_bytes(b"the old picture")
    before = sorted(os.listdir(folder))
    code, out, err = run(argv + SMALL, capsys)
    line = one_line_error(err)
    assert code == 2
    assert message in line, line
    if message.startswith("sdfray: "):
        assert line.startswith(message)
    assert out == ""
    # nothing written, nothing destroyed
    assert sorted(os.listdir(folder)) == before
    assert (folder / "out.png").read_bytes() == b"the old picture"


def test_the_file_position_is_the_innermost_frame_in_user_code(folder, capsys):
    """The helper module the scene imports, not the scene file's call of it."""
    (folder / "helper.py").write_text("def broken():\n    return undefined_name\n")
    (folder / "deep.py").write_text("import helper\n\nscene = helper.broken()\n")
    code, _, err = run(["render", "deep.py"], capsys)
    assert code == 2
    assert (
        one_line_error(err)
        == "sdfray: helper.py:2: NameError: name 'undefined_name' is not defined"
    )


def test_a_failed_write_keeps_the_old_file(folder, capsys, gl, monkeypatch):
    """An error while writing (here: the encoder fails) leaves the old output and no
    temporary file behind."""
    from sdfray.render import image

    (folder / "out.png").write_bytes(b"the old picture")

    def broken(*_args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(image, "image_bytes", broken)
    code, _, err = run(["render", "scene.py", "-o", "out.png", *SMALL], capsys)
    assert code == 2
    assert one_line_error(err) == "sdfray: out.png: cannot write: No space left on device"
    assert (folder / "out.png").read_bytes() == b"the old picture"
    assert sorted(os.listdir(folder)) == ["out.png", "scene.py"]


def test_an_interrupted_write_removes_its_temporary_file(folder, capsys, gl, monkeypatch):
    from sdfray.render import image

    (folder / "out.png").write_bytes(b"the old picture")

    def interrupted(src, dst):
        assert Path(src).read_bytes().startswith(b"\x89PNG")  # the complete new file
        raise KeyboardInterrupt

    monkeypatch.setattr(image.os, "replace", interrupted)
    code, _, err = run(["render", "scene.py", "-o", "out.png", *SMALL], capsys)
    assert code == 130 and one_line_error(err) == "sdfray: interrupted"
    assert (folder / "out.png").read_bytes() == b"the old picture"
    assert sorted(os.listdir(folder)) == ["out.png", "scene.py"]


def test_a_successful_render_replaces_the_old_file(folder, capsys, gl):
    """-o names the file: the user asked for it to be replaced."""
    (folder / "out.png").write_bytes(b"the old picture")
    assert run(["render", "scene.py", "-o", "out.png", *SMALL], capsys)[0] == 0
    assert read_png(folder / "out.png").shape == (27, 48, 3)
    assert sorted(os.listdir(folder)) == ["out.png", "scene.py"]


# ---- the real entry points ----------------------------------------------------------------------


def sdfray_script() -> str:
    script = Path(sys.executable).with_name("sdfray")
    assert script.exists(), f"the console script is not installed next to {sys.executable}"
    return str(script)


@pytest.mark.gl  # renders on GL
def test_console_script_renders_the_default_scene_to_out_png(tmp_path):
    p = subprocess.run(
        [sdfray_script(), "render", "--size", "40x24"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("wrote out.png (40x24, beauty, ")
    assert read_png(tmp_path / "out.png").shape == (24, 40, 3)


def test_python_m_sdfray_reports_a_name_error_in_one_line(tmp_path):
    (tmp_path / "broken.py").write_text(FILES["name.py"])
    (tmp_path / "out.png").write_bytes(b"the old picture")
    p = subprocess.run(
        [sys.executable, "-m", "sdfray", "render", "broken.py"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == "sdfray: broken.py:3: NameError: name 'sphre' is not defined\n"
    assert (tmp_path / "out.png").read_bytes() == b"the old picture"


def test_python_m_sdfray_bad_option(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "sdfray", "render", "--size", "big"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2 and p.stdout == ""
    assert len(p.stderr.splitlines()) == 1 and "--size" in p.stderr
    assert not (tmp_path / "out.png").exists()


def test_json_output_of_the_api_is_a_cli_input(folder, capsys, gl):
    scene = sr.Scene(sr.box(1).rotate(30, "y") | sr.plane(y=-0.5))
    (folder / "box.json").write_text(scene.to_json())
    assert json.loads((folder / "box.json").read_text())["schema"] == "sdfray.scene"
    assert run(["render", "box.json", "-o", "box.png", *SMALL], capsys)[0] == 0
    assert np.array_equal(read_png(folder / "box.png"), scene.render(48, 27, specialize=True))


def test_a_syntax_error_in_an_imported_module_names_that_module(folder, capsys):
    (folder / "helper2.py").write_text("def f(:\n    pass\n")
    (folder / "uses.py").write_text("import sdfray as sr\n\nimport helper2\n")
    code, _, err = run(["render", "uses.py"], capsys)
    line = one_line_error(err)
    assert code == 2
    assert line.startswith("sdfray: helper2.py:1: SyntaxError: "), line


@pytest.mark.gl  # renders on GL
def test_render_specializes_by_default_and_can_keep_uniforms(folder):
    """One frame per run: the CLI bakes the settings (same picture as the API's specialised
    render); --no-specialize gives exactly the live-uniform program's picture."""
    assert cli.main(["render", "-o", str(folder / "baked.png"), "--size", "64x36"]) == 0
    assert (
        cli.main(["render", "-o", str(folder / "live.png"), "--size", "64x36", "--no-specialize"])
        == 0
    )
    from sdfray.default_scene import default_scene

    scene = default_scene()
    assert np.array_equal(read_png(folder / "baked.png"), scene.render(64, 36, specialize=True))
    assert np.array_equal(read_png(folder / "live.png"), scene.render(64, 36))


# ---- everyday use: errors in helper modules, --traceback, --version, completion, -q/-v -------

HELPERS_PY = "def radius():\n    one = 1\n    return one / 0\n"
USES_HELPERS_PY = ("import sdfray as sr\nimport everyday_helpers\n\n"
                   "scene = sr.sphere(everyday_helpers.radius())\n")


@pytest.fixture
def helper_modules():
    """The scene files here import modules of their own, which stay in sys.modules: drop
    them afterwards, so the next test imports its own file of that name."""
    yield
    for name in ("everyday_helpers", "everyday_parts"):
        sys.modules.pop(name, None)


def test_an_error_in_a_helper_module_names_the_helpers_line(folder, capsys, helper_modules):
    (folder / "everyday_helpers.py").write_text(HELPERS_PY)
    (folder / "uses.py").write_text(USES_HELPERS_PY)
    code, out, err = run(["render", "uses.py"], capsys)
    assert code == 2 and out == ""
    assert (
        one_line_error(err) == "sdfray: everyday_helpers.py:3: ZeroDivisionError: division by zero"
    )


def test_a_scene_error_raised_by_sdfray_in_a_helper_names_the_helpers_call(
    folder, capsys, helper_modules
):
    """sdfray's own frames are skipped: the line is the helper's call of sr.sphere."""
    (folder / "lib").mkdir()
    (folder / "lib" / "everyday_parts.py").write_text(
        "import sdfray as sr\n\n\ndef ball():\n    return sr.sphere(-1)\n"
    )
    (folder / "lib" / "scene.py").write_text(
        "import everyday_parts\n\nscene = everyday_parts.ball()\n"
    )
    code, _, err = run(["render", "lib/scene.py"], capsys)
    assert code == 2
    assert one_line_error(err).startswith(
        "sdfray: lib/everyday_parts.py:5: sphere.radius: must be positive"
    )


@pytest.mark.parametrize("where", ["before", "after"])
def test_traceback_flag_shows_the_full_traceback(folder, capsys, helper_modules, where):
    (folder / "everyday_helpers.py").write_text(HELPERS_PY)
    (folder / "uses.py").write_text(USES_HELPERS_PY)
    argv = ["--traceback", "render", "uses.py"] if where == "before" else [
        "render", "uses.py", "--traceback"]
    code, out, err = run(argv, capsys)
    assert code == 2 and out == ""
    assert "Traceback (most recent call last)" in err
    assert f'{folder / "everyday_helpers.py"}", line 3, in radius' in err
    assert 'uses.py", line 4' in err
    assert err.rstrip().endswith("everyday_helpers.py:3: ZeroDivisionError: division by zero")


@pytest.mark.parametrize("path", ["default_material.color", "materials[0].color"])
def test_set_default_material_color(folder, capsys, gl, path):
    """scene.py's floor has no material of its own: it turns red."""
    code, _, err = run(["render", "scene.py", "-o", "red.png", "--set", f"{path}=#ff0000",
                        *SMALL], capsys)
    assert code == 0, err
    assert run(["render", "scene.py", "-o", "plain.png", *SMALL], capsys)[0] == 0
    red, plain = read_png(folder / "red.png"), read_png(folder / "plain.png")
    floor = (slice(24, 27), slice(None))
    assert red[floor][..., 0].mean() > plain[floor][..., 0].mean() + 10
    assert red[floor][..., 1].mean() < plain[floor][..., 1].mean() - 10


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("default_material=1", "sdfray: default_material: not a material setting"),
        ("default_material.gloss=1", "sdfray: default_material.gloss: not a material setting"),
        ("sdf=1", "sdfray: sdf: no such setting (known: camera, lights,"),
        ("camera=1", "sdfray: camera: is a group of settings: set one of them (known: position"),
        ("lights=1", "sdfray: lights: is a group of settings"),
        ("params=1", "sdfray: params: not a Param setting (like params.radius"),
    ],
)
def test_set_of_a_group_or_a_non_setting_is_one_line(folder, capsys, setting, message):
    code, out, err = run(["render", "--set", setting, *SMALL], capsys)
    assert code == 2 and out == ""
    assert one_line_error(err).startswith(message)


def test_version_prints_the_package_version(capsys):
    code, out, err = run(["--version"], capsys)
    assert code == 0 and err == ""
    assert out == f"sdfray {sr.__version__}\n"


@pytest.mark.parametrize("shell", ["bash", "zsh"])
def test_completion_prints_a_script_that_knows_the_commands(capsys, shell):
    code, out, err = run(["completion", shell], capsys)
    assert code == 0 and err == ""
    for command in cli.COMMANDS:
        assert command in out
    assert "--size" in out and "--traceback" in out
    if shell == "bash":
        check = subprocess.run(["bash", "-n"], input=out, text=True, capture_output=True)
        assert check.returncode == 0, check.stderr


def test_render_without_o_never_replaces_an_earlier_picture(folder, capsys, gl):
    code, out, err = run(["render", "scene.py", *SMALL], capsys)
    assert code == 0 and err == "" and out.startswith("wrote out.png ")
    first = (folder / "out.png").read_bytes()
    (folder / "out.png").write_bytes(first + b"")   # same bytes; the name is what counts
    code, out, err = run(["render", "scene.py", "--size", "32x18"], capsys)
    assert code == 0 and out.startswith("wrote out-1.png ")
    assert "out-1.png" in one_line_error(err)
    assert (folder / "out.png").read_bytes() == first
    assert read_png(folder / "out-1.png").shape == (18, 32, 3)
    assert run(["render", "scene.py", *SMALL], capsys)[0] == 0
    assert sorted(p.name for p in folder.glob("out*.png")) == ["out-1.png", "out-2.png", "out.png"]


@pytest.mark.parametrize("argv", [["-q", "render"], ["render", "--quiet"]])
def test_quiet_render_prints_nothing(folder, capsys, gl, argv):
    (folder / "out.png").write_bytes(b"an earlier picture")
    code, out, err = run([*argv, "scene.py", *SMALL], capsys)
    assert code == 0 and out == "" and err == ""
    assert read_png(folder / "out-1.png").shape == (27, 48, 3)


def test_quiet_still_prints_errors(folder, capsys):
    code, _, err = run(["-q", "render", "missing.py"], capsys)
    assert code == 2 and one_line_error(err) == "sdfray: missing.py: no such file"


def test_verbose_render_names_the_gl_renderer_and_timings(folder, capsys, gl):
    code, out, err = run(["render", "-v", "scene.py", "-o", "v.png", *SMALL], capsys)
    assert code == 0 and out.startswith("wrote v.png ")
    assert f"sdfray: GL renderer: {gl.info['renderer']}" in err
    assert "sdfray: rendered in " in err and "sdfray: render took " in err


def test_quiet_and_verbose_together_is_a_usage_error(folder, capsys):
    code, out, err = run(["-q", "render", "-v"], capsys)
    assert code == 2 and out == "" and "-q and -v" in one_line_error(err)


@pytest.mark.parametrize(
    ("argv", "form"), [(["bench"], "QUICK"), (["bench", "--full"], "FULL")]
)
def test_bench_is_quick_by_default_and_long_with_full(capsys, monkeypatch, argv, form):
    from sdfray import bench

    calls = []
    monkeypatch.setattr(bench, "run_bench", lambda repeats, sizes: calls.append((sizes, repeats)))
    assert run(argv, capsys)[0] == 0
    assert calls == [getattr(bench, form)]
    assert run([*argv, "--repeats", "2"], capsys)[0] == 0
    assert calls[1] == (getattr(bench, form)[0], 2)
    assert max(w * h for w, h in bench.QUICK[0]) < max(w * h for w, h in bench.FULL[0])


def test_view_without_its_modules_says_what_to_install(folder, capsys, monkeypatch):
    real = cli.find_spec
    monkeypatch.setattr(cli, "find_spec", lambda name: None if name == "uvicorn" else real(name))
    code, out, err = run(["view", "scene.py", "--no-browser"], capsys)
    assert code == 2 and out == ""
    assert one_line_error(err) == (
        "sdfray: the viewer needs uvicorn, not installed here: pip install uvicorn"
    )
