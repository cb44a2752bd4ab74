"""Reliability rules one by one: atomic writes (symlinks followed, devices and FIFOs refused,
mode kept, fsync, all-or-nothing, SIGTERM and stale temporary files), the scene loader's
timeout and guards, the budget on a scene's size, long titles. The corpus of malformed inputs
is test_reliability_corpus.py; the viewer under attack is test_reliability_viewer.py."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _util import one_line_error, run_cli

import sdfray as sr
from sdfray import program, sheet
from sdfray.loader import load_scene
from sdfray.render.image import atomic_write_all, atomic_write_bytes

# ---- atomic writes -------------------------------------------------------------------------


def temps(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_a_symlink_is_followed_and_stays_a_link(tmp_path):
    target = tmp_path / "real.png"
    target.write_bytes(b"old")
    link = tmp_path / "link.png"
    link.symlink_to("real.png")
    atomic_write_bytes(link, b"new")
    assert link.is_symlink() and target.read_bytes() == b"new"
    assert temps(tmp_path) == []


def test_the_mode_of_an_existing_file_is_kept(tmp_path):
    out = tmp_path / "secret.png"
    out.write_bytes(b"old")
    out.chmod(0o600)
    atomic_write_bytes(out, b"new")
    assert stat.S_IMODE(out.stat().st_mode) == 0o600 and out.read_bytes() == b"new"


def test_a_new_file_gets_the_umask_permissions(tmp_path):
    out = tmp_path / "new.png"
    atomic_write_bytes(out, b"new")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~mask


@pytest.mark.parametrize("kind", ["device", "fifo", "link to a device"])
def test_anything_but_a_regular_file_is_refused(tmp_path, kind):
    if kind == "device":
        path = Path("/dev/null")
    elif kind == "fifo":
        path = tmp_path / "pipe.png"
        os.mkfifo(path)
    else:
        path = tmp_path / "null.png"
        path.symlink_to("/dev/null")
    with pytest.raises(sr.SceneError, match="not a regular file"):
        atomic_write_bytes(path, b"x")
    assert Path("/dev/null").is_char_device()
    assert temps(tmp_path) == []


def test_data_and_folder_are_fsynced(tmp_path, monkeypatch):
    synced = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real(fd)))
    atomic_write_bytes(tmp_path / "a.png", b"x")
    assert len(synced) == 2   # the temporary file, then the folder


def test_several_files_are_written_all_or_none(tmp_path):
    first, second = tmp_path / "a.html", tmp_path / "b.frag"
    first.write_text("old a")
    second.write_text("old b")

    def fails(tmp):
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError) as info:
        atomic_write_all([(first, lambda tmp: Path(tmp).write_text("new a")), (second, fails)])
    assert info.value.filename == str(second)   # the file asked for, not the temporary one
    assert first.read_text() == "old a" and second.read_text() == "old b"
    assert temps(tmp_path) == []


def test_a_failed_export_replaces_no_file(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("out.html").write_text("the old page")
    code, _, err = run_cli(["export", "--html", "out.html", "--glsl", "no/x.frag"], capsys)
    assert code == 2 and "no/x.frag" in one_line_error(err)
    assert Path("out.html").read_text() == "the old page"


def test_two_exports_to_one_file_are_refused(tmp_path, capsys, monkeypatch):
    """The second would silently replace the first: one line, and the old file stays."""
    monkeypatch.chdir(tmp_path)
    Path("st.glsl").write_text("the old shader")
    code, _, err = run_cli(["export", "--shadertoy", "st.glsl", "--glsl", "./st.glsl"], capsys)
    assert code == 2
    assert "--shadertoy and --glsl name the same file" in one_line_error(err)
    assert Path("st.glsl").read_text() == "the old shader"


def test_stale_temporary_files_of_dead_processes_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".out.png.sdfray-{dead}-abc.tmp"
    live = tmp_path / f".out.png.sdfray-{os.getppid()}-def.tmp"   # a live process's
    other = tmp_path / ".out.png.someone-else.tmp"                 # not our pattern
    for p in (stale, live, other):
        p.write_bytes(b"half")
    atomic_write_bytes(tmp_path / "out.png", b"new")
    assert not stale.exists() and live.exists() and other.exists()


def test_sigterm_during_a_write_leaves_no_temporary_file(tmp_path):
    script = (
        "import sys, time\n"
        "from pathlib import Path\n"
        "from sdfray.render.image import atomic_write\n"
        "def slow(tmp):\n"
        "    Path(tmp).write_bytes(b'half')\n"
        "    print('writing', flush=True)\n"
        "    time.sleep(30)\n"
        "atomic_write(sys.argv[1], slow)\n"
    )
    out = tmp_path / "out.png"
    out.write_bytes(b"old")
    proc = subprocess.Popen([sys.executable, "-c", script, str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    assert len(temps(tmp_path)) == 1
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=20)
    assert proc.returncode == 128 + signal.SIGTERM
    assert temps(tmp_path) == [] and out.read_bytes() == b"old"


def test_dash_writes_the_png_to_stdout(tmp_path):
    res = subprocess.run([sys.executable, "-m", "sdfray", "render", "-o", "-", "--size", "8x8",
                          "--backend", "numpy", "-q"], capture_output=True, cwd=tmp_path,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith(b"\x89PNG") and list(tmp_path.iterdir()) == []


# ---- loading -------------------------------------------------------------------------------


def test_a_scene_that_hangs_times_out_with_one_line(tmp_path):
    scene = tmp_path / "hangs.py"
    scene.write_text("import time\nwhile True:\n    time.sleep(0.05)\n")
    t0 = time.monotonic()
    with pytest.raises(sr.SceneError, match="still loading after 0.5 s"):
        load_scene(str(scene), timeout=0.5)
    assert time.monotonic() - t0 < 5


def test_os_exit_in_a_scene_is_an_error_and_os_exit_comes_back(tmp_path):
    scene = tmp_path / "exits.py"
    scene.write_text("import os\nos._exit(0)\n")
    real = os._exit
    with pytest.raises(sr.SceneError, match=r"exits.py:2: the scene file called os._exit\(\)"):
        load_scene(str(scene))
    assert os._exit is real


def test_os_exit_elsewhere_still_exits_while_a_hung_scene_is_left_behind(tmp_path):
    (tmp_path / "hangs.py").write_text("import time\nwhile True:\n    time.sleep(0.05)\n")
    script = ("import os, sys\nfrom sdfray.loader import load_scene\n"
              "try:\n    load_scene(sys.argv[1], timeout=0.3)\nexcept Exception as e:\n"
              "    print(e)\nos._exit(7)\n")
    res = subprocess.run([sys.executable, "-c", script, str(tmp_path / "hangs.py")],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 7 and "still loading" in res.stdout


def test_a_scene_that_hangs_exits_2_from_the_command(tmp_path):
    scene = tmp_path / "hangs.py"
    scene.write_text("import threading\nthreading.Event().wait()\n")
    res = subprocess.run([sys.executable, "-m", "sdfray", "render", str(scene),
                          "--load-timeout", "1", "-q"], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 2
    assert "still loading after 1 s" in one_line_error(res.stderr)


# ---- the size of a scene -------------------------------------------------------------------


def test_a_tree_nested_too_deep_is_refused_before_any_recursion():
    s = sr.sphere(0.5)
    for _ in range(program.MAX_DEPTH + 10):
        s = s.translate(x=1e-5)
    with pytest.raises(sr.SceneError, match="nests more than 5,000 operators deep"):
        program.lower(s)


def test_the_cli_names_the_scene_file_of_a_tree_too_deep(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "deep.py").write_text(
        "import sdfray as sr\ns = sr.sphere(0.5)\nfor _ in range(5010):\n"
        "    s = s.translate(x=1e-5)\nscene = s\n")
    code, _, err = run_cli(["render", "deep.py", "-o", "x.png", "--size", "8x8"], capsys)
    assert code == 2
    assert one_line_error(err).startswith("sdfray: deep.py: sdf: the shape tree nests more")
    code, _, err = run_cli(["render", "--set", "sdf=1", "-o", "x.png"], capsys)
    assert one_line_error(err).startswith("sdfray: sdf: no such setting")   # a path, no file


def test_a_long_chain_of_hard_unions_is_not_deep():
    shapes = [sr.sphere(0.01 + 1e-5 * i).translate(x=0.02 * i) for i in range(600)]
    s = shapes[0]
    for shape in shapes[1:]:   # a | b | c ...: 600 levels, lowered as one list
        s = s | shape
    program.check_depth(s)


def test_a_shader_over_the_budget_is_refused_in_one_line_but_numpy_takes_it(tmp_path, capsys,
                                                                            monkeypatch):
    from sdfray import codegen

    n = program.MAX_SHADER_STEPS // 3 + 10   # different spheres: no instance set
    scene = tmp_path / "many.py"
    scene.write_text("import sdfray as sr\nscene = sr.union(*[sr.sphere(0.01 + 1e-5 * i)"
                     f".translate(x=0.01 * i) for i in range({n})])\n")
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli(["render", "many.py", "--size", "16x9", "-q"], capsys)
    line = one_line_error(err)
    assert code == 2 and "sdf: the shader would have" in line and "sr.instances" in line
    compiled = codegen.compile_sdf(load_scene("many.py").sdf)   # what the NumPy twin runs
    assert len(compiled.program.sdf.steps) > program.MAX_SHADER_STEPS


def test_many_copies_of_one_shape_stay_under_the_budget():
    from sdfray import codegen

    s = sr.union(*[sr.sphere(0.05).translate(x=i * 0.01) for i in range(5000)])
    codegen.compose(codegen.compile_sdf(s), "compute")   # an instance set: a few steps


# ---- long titles ---------------------------------------------------------------------------


def test_a_long_title_is_cut_in_logarithmic_measurements(monkeypatch):
    calls = []
    real = sheet._text_width
    monkeypatch.setattr(sheet, "_text_width", lambda font, text: (calls.append(len(text)),
                                                                  real(font, text))[1])
    font, text = sheet.fit_text("W" * 100_000, 20, 600)
    assert text.endswith("…") and real(font, text) <= 600
    assert len(calls) < 40 and max(calls) <= 602   # never the whole 100,000 characters


# ---- the command's last lines of defence ---------------------------------------------------


@pytest.mark.parametrize("error", [MemoryError, RecursionError])
def test_out_of_memory_or_stack_anywhere_is_one_line_and_exit_2(error, capsys, monkeypatch):
    from sdfray import cli

    def boom(args):
        raise error()

    monkeypatch.setitem(cli.COMMANDS, "info", (cli.configure_info, boom, "info"))
    code, _, err = run_cli(["info"], capsys)
    assert code == 2 and error.__name__ in one_line_error(err)


def test_a_message_with_line_breaks_is_one_line():
    e = sr.SceneError("first\nsecond\n\nthird", "scene.py:3")
    assert str(e) == "scene.py:3: first / second / third"
