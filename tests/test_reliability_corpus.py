"""The corpus of malformed inputs (tests/malformed/cases.json, written by tests/malformed/
make_corpus.py): every case exits with its status (2), prints exactly one line on stderr that
names the fault's location, no traceback, never hangs, never crashes, and leaves every file
of its folder as it was (no temporary file either). Most cases run in this process through
the CLI's main(argv) (700 interpreter starts would take minutes on 2 cores); a sample, and every
case that ends or blocks a process (os._exit, a hang, a FIFO), runs as a real `sdfray` process
too."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from _util import run_cli

CORPUS = Path(__file__).parent / "malformed"
CASES = json.loads((CORPUS / "cases.json").read_text())["cases"]
OLD = b"the old picture"   # out.png in every case's folder: it must survive
HANG = 60   # seconds after which a case counts as hung (the hanging scenes time out in 2)


def make_folder(folder: Path, files: dict) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "out.png").write_bytes(OLD)
    for name, content in files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, str):
            path.write_text(content)
        elif "bytes_hex" in content:
            path.write_bytes(bytes.fromhex(content["bytes_hex"]))
        elif "fifo" in content:
            os.mkfifo(path)
        elif "symlink" in content:
            path.symlink_to(content["symlink"])


def snapshot(folder: Path) -> dict:
    """name -> bytes of every regular file (a FIFO or link: its kind), recursively."""
    out = {}
    for p in sorted(folder.rglob("*")):
        rel = str(p.relative_to(folder))
        if p.is_symlink():
            out[rel] = ("link", os.readlink(p))
        elif p.is_fifo():
            out[rel] = "fifo"
        elif p.is_file():
            out[rel] = p.read_bytes()
        else:
            out[rel] = "folder"
    return out


def check(c, code, err, before, after) -> str | None:
    """What is wrong with a case's outcome, or None."""
    if "Traceback" in err:
        return f"traceback: {err[-300:]}"
    lines = err.splitlines()
    if code != c["exit"]:
        return f"exit {code}, expected {c['exit']}: {err[:200]}"
    if len(lines) != 1:
        return f"{len(lines)} lines on stderr: {err[:300]!r}"
    if c["where"] not in lines[0]:
        return f"{c['where']!r} not in {lines[0]!r}"
    if before != after:
        changed = sorted(set(before) ^ set(after) | {k for k in before if
                                                      before.get(k) != after.get(k)})
        return f"files changed: {changed[:5]}"
    return None


def test_the_corpus_is_big_enough_and_each_case_is_well_formed():
    assert len(CASES) >= 700
    names = [c["name"] for c in CASES]
    assert len(set(names)) == len(names)
    for c in CASES:
        assert c["exit"] == 2 and c["where"] and isinstance(c["argv"], list), c["name"]
    readme = (Path(__file__).parent.parent / "README.md").read_text()
    assert f"| {len(CASES):,} cases: 100% exit 2" in readme, "README's corpus count is stale"


def test_cases_json_is_what_make_corpus_writes():
    """The data file is the rules' output: edit make_corpus.py, then run it."""
    import runpy

    made = runpy.run_path(str(CORPUS / "make_corpus.py"), run_name="make_corpus")["cases"]
    assert made == CASES, "tests/malformed/cases.json is stale: run tests/malformed/make_corpus.py"


def test_every_case_in_process(tmp_path, capsys, monkeypatch):
    failures = []
    for i, c in enumerate(CASES):
        folder = tmp_path / f"case{i}"
        make_folder(folder, c["files"])
        monkeypatch.chdir(folder)
        before = snapshot(folder)
        result = {}

        def run(c=c, result=result):
            result["out"] = run_cli(c["argv"], capsys)

        t = threading.Thread(target=run, daemon=True)
        t.start()
        t.join(HANG)
        if t.is_alive():
            failures.append(f"{c['name']}: hung for {HANG} s")
            continue
        code, _out, err = result["out"]
        problem = check(c, code, err, before, snapshot(folder))
        if problem:
            failures.append(f"{c['name']}: {problem}")
    print(f"\ncorpus: {len(CASES)} cases in process, {len(failures)} failed")
    assert not failures, f"{len(failures)} of {len(CASES)} cases failed:\n" + "\n".join(
        failures[:40])


def _subprocess_sample() -> list[dict]:
    """The first case of each kind that would end or block a process if it went wrong, and
    one in 300."""
    special = ["os._exit", "sys.exit", "hangs", "waits for input", "scene is a FIFO",
               "output is a FIFO", "GeneratorExit", "nested 5000", "2000 nodes", "device"]
    sample = []
    for i, c in enumerate(CASES):
        kind = next((s for s in special if s in c["name"]), None)
        if kind:
            special.remove(kind)
        if kind or i % 300 == 0:
            sample.append(c)
    return sample


@pytest.mark.parametrize("c", _subprocess_sample(), ids=lambda c: c["name"])
def test_a_sample_as_real_processes(c, tmp_path):
    make_folder(tmp_path, c["files"])
    before = snapshot(tmp_path)
    res = subprocess.run([sys.executable, "-m", "sdfray", *c["argv"]], cwd=tmp_path,
                         capture_output=True, text=True, timeout=HANG)
    problem = check(c, res.returncode, res.stderr, before, snapshot(tmp_path))
    assert problem is None, problem
