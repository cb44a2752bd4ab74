"""Write tests/malformed/cases.json: malformed inputs to the `sdfray` command, each with the exit
status it must give (2) and the text that must name the fault's location in its one line
(file:line, JSON path or option). Run it after changing the rules below:

    .venv/bin/python tests/malformed/make_corpus.py

Cases come from rules, never from running sdfray: a JSON scene with one field replaced by a
value of the wrong kind (its JSON path is the expected location), a Python scene whose line K
is wrong (scene.py:K), every primitive given bad arguments at a known line, bad option values
(the option's name), and bad files. test_reliability_corpus.py runs them all. Each case:

    name      unique, says what is wrong
    argv      the command line, run in a folder holding `files`
    files     name -> text (or {"bytes_hex": ...}, or {"fifo": true})
    exit      the exit status (2)
    where     text the one stderr line must contain
"""

from __future__ import annotations

import copy
import inspect
import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))

import sdfray as sr  # noqa: E402
from sdfray.scene.sdf import OPS  # noqa: E402
from sdfray.scene.serialize import scene_to_dict  # noqa: E402

SMALL = ["--size", "16x16", "-q"]
LOAD = ["--load-timeout", "2"]
cases: list[dict] = []


def case(name, argv, where, files=None, exit=2):
    cases.append({"name": name, "argv": argv, "files": files or {}, "exit": exit,
                  "where": where})


# ---- JSON scenes: one field replaced ------------------------------------------------------

BASE = scene_to_dict(sr.Scene(
    sr.union(sr.sphere(sr.Param("r", 0.8, 0.2, 1.5)).translate(y=0.5),
             sr.box((1.0, 0.2, 1.0)).material(color=(0.7, 0.3, 0.2))),
    lights=[sr.PointLight(), sr.DirectionalLight()]))

RAW = "\u0000raw:"   # a value written into the JSON text as is (an integer of 400 digits)
NOT_A_NUMBER = ["a", None, [], {}, True, 1e39, -1e39, RAW + "1" * 400]
NOT_A_VECTOR = ["a", None, {}, [1.0], [1.0, 2.0, 3.0, 4.0, 5.0], [1.0, "a", 3.0],
                [1.0, None, 3.0], [1.0, 1e39, 3.0], 1e39]
NOT_A_LIST = [5, None, "a", {}, True]
NOT_AN_OBJECT = [5, None, "a", [], True]


def _raw_fix(text: str) -> str:
    """A RAW value written without its quotes (json.dumps escapes the marker as \\u0000)."""
    return re.sub(r'"\\u0000raw:([^"]*)"', r"\1", text)


def json_case(name, doc, where):
    case(f"json: {name}", ["render", "scene.json", *SMALL], f"scene.json: {where}",
         {"scene.json": _raw_fix(json.dumps(doc, indent=1))})


def numeric_leaves(value, path):
    """(path, kind) of every number and number vector under `value` (kind: number/vector)."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return
    if isinstance(value, (int, float)):
        yield path, "number"
    elif isinstance(value, list) and value and all(isinstance(x, (int, float)) for x in value):
        yield path, "vector"
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from numeric_leaves(v, f"{path}.{k}" if path else k)


def set_path(doc, keys, value):
    d = doc
    for k in keys[:-1]:
        d = d[k]
    d[keys[-1]] = value


def json_cases():
    # settings, camera, fog, material: every numeric field, every wrong kind of value
    for top in ("camera", "fog", "shading", "default_material"):
        for path, kind in numeric_leaves(BASE[top], top):
            keys = path.split(".")
            for i, bad in enumerate(NOT_A_NUMBER if kind == "number" else NOT_A_VECTOR):
                doc = copy.deepcopy(BASE)
                set_path(doc, keys, bad)
                json_case(f"{path} = {str(bad)[:30]!s} ({i})", doc, path)
    # lights: each field of each light
    for li, light in enumerate(BASE["lights"]):
        for field, v in light.items():
            if field == "type" or v is None:
                continue
            kinds = NOT_A_NUMBER if isinstance(v, (int, float)) else NOT_A_VECTOR
            for i, bad in enumerate(kinds):
                if bad is True and isinstance(v, (int, float)):
                    continue
                doc = copy.deepcopy(BASE)
                doc["lights"][li][field] = bad
                json_case(f"lights[{li}].{field} = {str(bad)[:30]} ({i})", doc,
                          f"lights[{li}].{field}")
        for i, bad in enumerate([5, None, "spot", [], {}]):
            doc = copy.deepcopy(BASE)
            doc["lights"][li]["type"] = bad
            json_case(f"lights[{li}].type = {bad} ({i})", doc, f"lights[{li}]")
        doc = copy.deepcopy(BASE)
        doc["lights"][li]["bogus"] = 1
        json_case(f"lights[{li}] unknown field", doc, f"lights[{li}]")
    for i, bad in enumerate(NOT_A_LIST):
        doc = copy.deepcopy(BASE)
        doc["lights"] = bad
        json_case(f"lights = {bad} ({i})", doc, "lights")
    for i, bad in enumerate([5, "a", [], True, None]):
        doc = copy.deepcopy(BASE)
        doc["lights"] = [bad]
        json_case(f"lights[0] = {bad} ({i})", doc, "lights[0]")
    for top in ("camera", "fog", "shading", "default_material"):
        for i, bad in enumerate(NOT_AN_OBJECT):
            doc = copy.deepcopy(BASE)
            doc[top] = bad
            json_case(f"{top} = {bad} ({i})", doc, top)
        doc = copy.deepcopy(BASE)
        doc[top]["bogus_field"] = 1
        json_case(f"{top} unknown field", doc, top)
    for i, bad in enumerate(["a", None, [], {}, [1.0, 2.0], [1.0, "a", 3.0], 1e39]):
        for top in ("ambient", "background"):
            if top == "background" and bad is None:
                continue   # null: the fog colour
            doc = copy.deepcopy(BASE)
            doc[top] = bad
            json_case(f"{top} = {str(bad)[:20]} ({i})", doc, top)
    for i, bad in enumerate([5, "a", [], True]):
        doc = copy.deepcopy(BASE)
        doc["params"] = bad
        json_case(f"params = {bad} ({i})", doc, "params")
    for i, bad in enumerate(["a", None, [], {}, 1e39]):
        doc = copy.deepcopy(BASE)
        doc["params"] = {"r": bad}
        json_case(f"params.r = {bad} ({i})", doc, "params.r")
    doc = copy.deepcopy(BASE)
    doc["params"] = {"nope": 1.0}
    json_case("params of no Param", doc, "params.nope")
    # the document itself
    for i, bad in enumerate([True, 2, "1", None, 1.5, 0, -1, [1]]):
        doc = copy.deepcopy(BASE)
        doc["version"] = bad
        json_case(f"version = {bad} ({i})", doc, "version")
    for i, bad in enumerate(["other", None, 5, [], "SDFRAY.SCENE"]):
        doc = copy.deepcopy(BASE)
        doc["schema"] = bad
        json_case(f"schema = {bad} ({i})", doc, "schema")
    doc = copy.deepcopy(BASE)
    doc["extra"] = 1
    json_case("unknown top field", doc, "extra")
    doc = copy.deepcopy(BASE)
    del doc["sdf"]
    json_case("no sdf", doc, "sdf")
    # the node tree: every node, every way a node can be wrong
    node_paths = []

    def walk(node, path):
        node_paths.append(path)
        for i, c in enumerate(node.get("children", [])):
            walk(c, f"{path}.children[{i}]")

    walk(BASE["sdf"], "sdf")

    def node_at(doc, path):
        n = doc["sdf"]
        for part in path.split(".")[1:]:
            n = n["children"][int(part[len("children["):-1])]
        return n

    for path in node_paths:
        for i, bad in enumerate([["sphere"], {"a": 1}, 5, None, True, "spere", "orient", ""]):
            doc = copy.deepcopy(BASE)
            node_at(doc, path)["op"] = bad
            json_case(f"{path}.op = {bad} ({i})", doc, path)
        for i, bad in enumerate(NOT_A_LIST[:3] + [True]):
            doc = copy.deepcopy(BASE)
            node_at(doc, path)["children"] = bad
            json_case(f"{path}.children = {bad} ({i})", doc, path)
        for i, bad in enumerate([5, "a", [1], True]):
            doc = copy.deepcopy(BASE)
            node_at(doc, path)["args"] = bad
            json_case(f"{path}.args = {bad} ({i})", doc, path)
        doc = copy.deepcopy(BASE)
        node_at(doc, path)["extra"] = 1
        json_case(f"{path} unknown field", doc, path)
        doc = copy.deepcopy(BASE)
        node_at(doc, path)["args"]["bogus"] = 1
        json_case(f"{path}.args unknown argument", doc, path)
        node = node_at(BASE, path)
        for arg, v in node.get("args", {}).items():
            if node["op"] == "material" or not isinstance(v, (int, float, list, dict)):
                continue
            for i, bad in enumerate(["a", {"x": 1}, {"param": "q"}, {"param": "q", "value": "a"},
                                     {"param": "bad name", "value": 1},
                                     {"param": "q", "value": 1, "bogus": 2},
                                     1e39, RAW + "9" * 400]):
                doc = copy.deepcopy(BASE)
                node_at(doc, path)["args"][arg] = bad
                json_case(f"{path}.{arg} = {str(bad)[:30]} ({i})", doc, f"{path}.{arg}")
    # nesting too deep and other unreadable text
    deep = '{"schema": "sdfray.scene", "version": 1, "sdf": ' + "[" * 5000 + "]" * 5000 + "}"
    case("json: nested 5000 deep", ["render", "scene.json", *SMALL], "scene.json",
         {"scene.json": deep})
    tree = ('{"op": "translate", "args": {"offset": [0.01, 0, 0]}, "children": [' * 2000
            + '{"op": "sphere"}' + "]}" * 2000)
    case("json: a tree 2000 nodes deep", ["render", "scene.json", *SMALL], "scene.json",
         {"scene.json": '{"schema": "sdfray.scene", "version": 1, "sdf": ' + tree + "}"})
    case("json: integer of 5000 digits", ["render", "scene.json", *SMALL], "scene.json",
         {"scene.json": '{"schema": "sdfray.scene", "version": 1, "x": ' + "7" * 5000 + "}"})
    for i, text in enumerate(["", "{", "[1, 2]", "null", '"a"', "{'a': 1}", "{\"a\": NaN",
                              '{"schema": "sdfray.scene",}', "\ufeff{}", "1e999"]):
        case(f"json: unreadable text {i}", ["render", "scene.json", *SMALL], "scene.json",
             {"scene.json": text})
    case("json: not UTF-8", ["render", "scene.json", *SMALL], "scene.json",
         {"scene.json": {"bytes_hex": "ff fe 00 7b".replace(" ", "")}})


# ---- Python scenes: line K is wrong ------------------------------------------------------

HEADER = "import sdfray as sr\nimport math\n\n"   # the bad line is line 4
K = 4


def py_case(name, line, where=None, after="", extra_files=None, argv_extra=()):
    files = {"scene.py": HEADER + line + "\n" + after, **(extra_files or {})}
    case(f"py: {name}", ["render", "scene.py", *LOAD, *SMALL, *argv_extra],
         where or f"scene.py:{K}", files)


def python_cases():
    bad_numbers = ["'a'", "float('nan')", "float('inf')", "1e39", "10**400", "None", "[]",
                   "True", "sr.Param('x', 'a')", "sr.Param('x', 1e39)"]
    bad_vectors = ["'a'", "(1, 'a', 3)", "(1, float('nan'), 3)", "(1, 2, 3, 4, 5)",
                   "(1, 1e39, 3)", "object()"]
    for name, spec in sorted(OPS.items()):
        if spec.kind != "primitive":
            continue
        for pname, param in inspect.signature(spec.factory).parameters.items():
            default = param.default
            if isinstance(default, bool) or default is None:
                continue
            if isinstance(default, (int, float)):
                values = bad_numbers
            elif isinstance(default, tuple):
                values = bad_vectors
            else:
                continue
            for i, v in enumerate(values):
                if isinstance(default, (int, float)) and v == "True":
                    continue
                py_case(f"sr.{name}({pname}={v}) ({i})", f"scene = sr.{name}({pname}={v})")
    plain = [
        ("NameError", "scene = sr.sphre(1)"),
        ("TypeError", "scene = sr.sphere(1) + 1"),
        ("ZeroDivisionError", "scene = 1 / 0"),
        ("AttributeError", "scene = sr.sphere(1).no_such_op()"),
        ("KeyError", "scene = {}['a']"),
        ("IndexError", "scene = [][1]"),
        ("ValueError", "scene = int('x')"),
        ("ImportError", "import no_such_module_anywhere"),
        ("assert", "assert False, 'a scene check'"),
        ("RecursionError", "def f(n): return f(n + 1)\nscene = f(0)"),
        ("MemoryError raised", "raise MemoryError('pretend')"),
        ("GeneratorExit", "raise GeneratorExit('bye')"),
        ("BaseException", "raise BaseException('odd')"),
        ("SystemExit via exit()", "exit(3)"),
        ("sys.exit(0)", "import sys; sys.exit(0)"),
        ("os._exit(0)", "import os; os._exit(0)"),
        ("message with newlines", "raise ValueError('one\\ntwo\\nthree')"),
        ("SceneError", "raise sr.SceneError('my own check failed')"),
        ("union of one", "scene = sr.union(sr.sphere(1))"),
        ("bad translate", "scene = sr.sphere(1).translate('a')"),
        ("bad rotate", "scene = sr.sphere(1).rotate('a')"),
        ("bad scale", "scene = sr.sphere(1).scale(0)"),
        ("bad smooth k", "scene = sr.union(sr.sphere(1), sr.box(1), k=-1)"),
        ("bad material colour", "scene = sr.sphere(1).material(color='nope')"),
        ("bad light", "scene = sr.Scene(sr.sphere(1), lights=[sr.PointLight(position='a')])"),
        ("five lights", "scene = sr.Scene(sr.sphere(1), lights=[sr.PointLight()] * 5)"),
        ("bad camera", "scene = sr.Scene(sr.sphere(1), camera=sr.Camera(fov=500))"),
        ("bad fog", "scene = sr.Scene(sr.sphere(1), fog=sr.Fog(density=-1))"),
        ("two Params one name",
         "scene = sr.sphere(sr.Param('r', 1.0, 0, 2)) | sr.box(sr.Param('r', 0.5, 0, 2))"),
        ("hangs", "import time\nwhile True:\n    time.sleep(0.05)"),
        ("waits for input", "import threading\nthreading.Event().wait()"),
    ]
    for name, line in plain:
        whole = ("hangs", "waits for input", "two Params one name")   # no one line to blame
        where = "scene.py" if name in whole else f"scene.py:{K}"
        py_case(name, line, where)
    for name, text, where in [
        ("SyntaxError", HEADER + "scene = sr.sphere(1\n", "scene.py:4"),
        ("IndentationError", HEADER + "  scene = 1\n", "scene.py:4"),
        ("NUL byte", HEADER + "scene = sr.sphere(1)\x00\n", "scene.py"),
        ("no scene", HEADER + "shape = sr.sphere(1)\n", "scene.py"),
        ("scene is a number", HEADER + "scene = 5\n", "scene.py"),
        ("scene is None", HEADER + "scene = None\n", "scene.py"),
        ("scene is a list", HEADER + "scene = [sr.sphere(1)]\n", "scene.py"),
        ("empty file", "", "scene.py"),
    ]:
        case(f"py: {name}", ["render", "scene.py", *SMALL], where, {"scene.py": text})
    case("py: not UTF-8", ["render", "scene.py", *SMALL], "scene.py",
         {"scene.py": {"bytes_hex": "73636e203d20ff0a"}})
    # the mistake in a module the scene imports: that module's line
    py_case("error in an imported helper", "from helper import shape\nscene = shape",
            "helper.py:2", extra_files={"helper.py": "import sdfray as sr\nshape = sr.sphre(1)\n"})
    py_case("syntax error in an imported helper", "from helper import shape\nscene = shape",
            "helper.py:1", extra_files={"helper.py": "shape = (\n"})


# ---- options -------------------------------------------------------------------------------

GOOD_PY = "import sdfray as sr\nscene = sr.sphere(1)\n"


def option_cases():
    g = {"good.py": GOOD_PY}
    for i, v in enumerate(["0x10", "10", "axb", "-5x5", "16385x10", "10x", "x10", "1.5x2", "",
                           "10x10x10", "99999999999999999999x1"]):
        case(f"opt: render --size {v!r} ({i})", ["render", "good.py", "--size", v, "-q"],
             "--size", g)
    for cmd in ("sheet", "sweep"):
        extra = ["--param", "shading.shadow_k=2,8"] if cmd == "sweep" else []
        for i, v in enumerate(["8x8", "5000x10", "a", "0x0"]):
            case(f"opt: {cmd} --tile {v!r} ({i})", [cmd, "good.py", *extra, "--tile", v, "-q"],
                 "--tile", g)
        for i, v in enumerate(["out.exr", "out.npy", "out.txt", "missing/out.png", "."]):
            case(f"opt: {cmd} -o {v} ({i})", [cmd, "good.py", *extra, "-o", v, "-q"], v, g)
    for i, v in enumerate(["0", "65", "-1", "a", "1e3"]):
        case(f"opt: sheet --columns {v!r} ({i})", ["sheet", "good.py", "--columns", v, "-q"],
             "--columns", g)
    for i, v in enumerate(["nope", "beauty,nope", "", "BEAUTY"]):
        case(f"opt: sweep --view {v!r} ({i})",
             ["sweep", "good.py", "--param", "shading.shadow_k=2,8", "--view", v, "-q"],
             "--view", g)
    for i, v in enumerate(["nope", "beauty2", ""]):
        case(f"opt: render --view {v!r} ({i})", ["render", "good.py", "--view", v, "-q"],
             "--view", g)
    for i, v in enumerate(["x", "depth,x", "normals,,x"]):
        case(f"opt: render --aovs {v!r} ({i})", ["render", "good.py", "--aovs", v, "-q"],
             "--aovs", g)
    case("opt: --aovs into a png", ["render", "good.py", "--aovs", "depth", "-o", "o.png", "-q"],
         "o.png", g)
    for i, v in enumerate(["0", "-1", "a", "nan", "inf", "1e9"]):
        case(f"opt: --load-timeout {v!r} ({i})",
             ["render", "good.py", "--load-timeout", v, "-q"], "--load-timeout", g)
    for i, v in enumerate(["nope", "nope=1", "shading.nope=1", "shading.shadow_k=a",
                           "shading.shadow_k=1e39", "shading.shadow_k=-1", "lights=1",
                           "lights[9].position=1,2,3", "lights[0].position=1,2",
                           "lights[0].position=a,b,c", "camera.fov=500", "camera.fov=",
                           "params.nope=1", "materials[99].color=1,0,0", "shading.max_steps=a",
                           "shading.max_steps=1e400", "shading.shadow_k=" + "9" * 400,
                           "shading.shadow_k=1e308", "fog.density=-1", "=1", "shading=1",
                           "shading.diffuse=maybe", "ambient=a", "background=1,2"]):
        where = "--set" if "=" not in v or v.startswith("=") else v.split("=", 1)[0].strip()
        where = where or "--set"
        case(f"opt: --set {v[:40]!r} ({i})", ["render", "good.py", "--set", v, *SMALL],
             where, g)
    for i, v in enumerate(["nope", "shading.nope=1,2", "shading.shadow_k=", "shading.shadow_k=a,b",
                           "shading.shadow_k", "=1,2"]):
        case(f"opt: sweep --param {v!r} ({i})", ["sweep", "good.py", "--param", v, "-q"],
             "--param" if "=" not in v or v.startswith("=") else v.split("=")[0], g)
    for i, v in enumerate(["70000", "-1", "a", "99999"]):
        case(f"opt: view --port {v!r} ({i})", ["view", "good.py", "--port", v, "--no-browser"],
             "--port", g)
    for i, v in enumerate(["999.1.1.1", "no.such.host.invalid", "256.0.0.1"]):
        case(f"opt: view --host {v!r} ({i})", ["view", "good.py", "--host", v, "--no-browser",
                                               "--port", "0"], "--host", g)
    for i, argv in enumerate([["render", "--nope"], ["nope"], ["render", "-q", "-v"],
                              ["render", "--size"], ["bench", "--repeats", "0"],
                              ["bench", "--repeats", "a"], ["completion", "fish"],
                              ["render", "good.py", "extra.py"], ["export", "good.py"],
                              ["sweep", "good.py"]]):
        where = {0: "--nope", 1: "nope", 2: "-q", 3: "--size", 4: "--repeats", 5: "--repeats",
                 6: "fish", 7: "extra.py", 8: "--html", 9: "--param"}[i]
        case(f"opt: {' '.join(argv)} ({i})", argv, where, g)


# ---- files: scenes, outputs, --params -----------------------------------------------------

def file_cases():
    g = {"good.py": GOOD_PY}
    long = "a" * 300
    for name, argv, where, files in [
        ("missing scene", ["render", "missing.py"], "missing.py", {}),
        ("scene is a folder", ["render", "sub"], "sub", {"sub/x.txt": "x"}),
        ("scene of unknown type", ["render", "scene.txt"], "scene.txt", {"scene.txt": "x"}),
        ("scene name too long", ["render", long + ".py"], "aaaa", {}),
        ("scene is a FIFO", ["render", "pipe.py"], "pipe.py", {"pipe.py": {"fifo": True}}),
        ("JSON scene is a FIFO", ["render", "pipe.json"], "pipe.json",
         {"pipe.json": {"fifo": True}}),
        ("output is a folder", ["render", "good.py", "-o", "sub"], "sub", {**g, "sub/x": "x"}),
        ("output folder missing", ["render", "good.py", "-o", "no/out.png"], "no/out.png", g),
        ("output under a file", ["render", "good.py", "-o", "good.py/out.png"],
         "good.py/out.png", g),
        ("output of unknown format", ["render", "good.py", "-o", "out.gif"], "out.gif", g),
        ("output has no extension", ["render", "good.py", "-o", "out"], "out", g),
        ("output name too long", ["render", "good.py", "-o", long + ".png"], "aaaa", g),
        ("output is a device", ["render", "good.py", "-o", "/dev/null"], "/dev/null", g),
        ("output is a FIFO", ["render", "good.py", "-o", "pipe.png"], "pipe.png",
         {**g, "pipe.png": {"fifo": True}}),
        ("output link to a device", ["render", "good.py", "-o", "link.png"], "link.png",
         {**g, "link.png": {"symlink": "/dev/null"}}),
        ("export nothing", ["export", "good.py"], "--html", g),
        ("export into a missing folder", ["export", "good.py", "--html", "out.html",
                                          "--glsl", "missing/x.frag"], "missing/x.frag", g),
        ("export over a folder", ["export", "good.py", "--shadertoy", "sub"], "sub",
         {**g, "sub/x": "x"}),
        ("export to a device", ["export", "good.py", "--html", "/dev/null"], "/dev/null", g),
        ("--params missing", ["render", "good.py", "--params", "no.view.json"],
         "no.view.json", g),
        ("--params is a FIFO", ["render", "good.py", "--params", "v.view.json"], "v.view.json",
         {**g, "v.view.json": {"fifo": True}}),
    ]:
        case(f"file: {name}", argv + SMALL, where, files)
    view = {"schema": "sdfray.view", "version": 1, "scene": "good.py", "view": "beauty",
            "camera": {"position": [0, 1, 6], "target": [0, 0, 0], "up": [0, 1, 0],
                       "fov": 45.0},
            "values": {"shading.shadow_k": 8.0}}
    bad_views = [
        ("not JSON", "{"), ("a list", "[]"), ("wrong schema", {**view, "schema": "x"}),
        ("version true", {**view, "version": True}), ("version 2", {**view, "version": 2}),
        ("values a list", {**view, "values": [1]}),
        ("unknown value path", {**view, "values": {"nope.x": 1}}),
        ("value not a number", {**view, "values": {"shading.shadow_k": "a"}}),
        ("value beyond float32", {**view, "values": {"shading.shadow_k": 1e39}}),
        ("value 1e308", {**view, "values": {"shading.shadow_k": 1e308}}),
        ("camera unknown field", {**view, "camera": {"fvo": 1}}),
        ("camera fov 500", {**view, "camera": {"fov": 500}}),
        ("camera position short", {**view, "camera": {"position": [1, 2]}}),
        ("camera a number", {**view, "camera": 5}),
        ("nested 5000 deep", '{"values": ' + "[" * 5000 + "]" * 5000 + "}"),
        ("integer of 5000 digits", '{"values": ' + "7" * 5000 + "}"),
        ("integer of 400 digits", '{"schema": "sdfray.view", "version": 1, "values": '
                                  '{"shading.shadow_k": ' + "7" * 400 + "}}"),
    ]
    for name, doc in bad_views:
        text = doc if isinstance(doc, str) else json.dumps(doc)
        case(f"file: --params {name}", ["render", "good.py", "--params", "v.view.json", *SMALL],
             "v.view.json", {**g, "v.view.json": text})


json_cases()
python_cases()
option_cases()
file_cases()

if __name__ == "__main__":
    names = [c["name"] for c in cases]
    assert len(names) == len(set(names)), "case names must be unique"
    out = HERE / "cases.json"
    out.write_text(json.dumps({"about": "malformed inputs to sdfray, written by "
                               "make_corpus.py; run by test_reliability_corpus.py",
                               "cases": cases}, indent=1, ensure_ascii=True) + "\n")
    print(f"wrote {out} ({len(cases)} cases)")
