"""JSON scene files holding instanced shapes: the arrays are stored inline as base64 of
little-endian float32 with their dtype and shape, the copied shape as an ordinary subtree. A
round trip gives the same arrays bit for bit, the same shader and the same picture; a bad array
in a file gets one SceneError line naming its JSON path (exit status 2 from the CLI)."""

from __future__ import annotations

import base64
import copy
import json
import time

import numpy as np
import pytest
from _util import one_line_error, run_cli

import sdfray as sr
from sdfray import codegen
from sdfray.render.image import read_png
from sdfray.scene.serialize import decode_array, encode_array

PALETTE = np.array([[0.8, 0.2, 0.1], [0.2, 0.4, 0.9], [0.9, 0.9, 0.9]])


def instance_scene(n_spheres: int = 2000, n_boxes: int = 60, seed: int = 0) -> sr.Scene:
    """Spheres with radii and colours, turned and scaled boxes with a material and colours, a
    few inline copies and a plane: every array an instances node can hold."""
    rng = np.random.default_rng(seed)
    centers = rng.uniform(-3, 3, (n_spheres, 3)) * (1, 0.15, 1) + (0, 0.4, 0)
    atoms = sr.spheres(centers, rng.uniform(0.05, 0.15, n_spheres),
                       colors=PALETTE[rng.integers(0, 3, n_spheres)], inline=False)
    rocks = sr.instances(sr.rounded_box(0.3, 0.05).material(color="#c08040", specular=0.2),
                         rng.uniform(-3, 3, (n_boxes, 3)) * (1, 0, 1),
                         rotations=rng.normal(size=(n_boxes, 4)),
                         scales=rng.uniform(0.5, 1.5, n_boxes),
                         colors=PALETTE[rng.integers(0, 3, n_boxes)], inline=False)
    few = sr.instances(sr.torus(0.3, 0.08), [[-2, 1.2, 0], [0, 1.2, 0], [2, 1.2, 0]],
                       scales=0.8)   # inline=None: written out as a union
    return sr.Scene(atoms | rocks | few | sr.plane(y=0),
                    camera=sr.Camera(position=(0, 4, 7), target=(0, 0.3, 0)),
                    lights=[sr.PointLight(position=(3, 6, 4))])


def instance_nodes(scene):
    return [n for n in scene.sdf.walk() if n.op == "instances"]


def walk_json(node):
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        stack.extend(n.get("children", []))


# ---- the round trip -----------------------------------------------------------------------------


def test_round_trip_gives_the_same_arrays_and_the_same_shader():
    scene = instance_scene()
    text = scene.to_json()
    back = sr.Scene.from_json(text)
    before, after = instance_nodes(scene), instance_nodes(back)
    assert len(before) == len(after) == 3
    for a, b in zip(before, after):
        for name in ("positions", "scales", "rotations", "colors"):
            x, y = getattr(a.args["data"], name), getattr(b.args["data"], name)
            assert (x is None) == (y is None), name
            if x is not None:   # bit for bit, not close
                assert y.dtype == np.float32 and y.shape == x.shape, name
                assert x.tobytes() == y.tobytes(), name
        assert b.args["radius"] == a.args["radius"] and b.args["inline"] == a.args["inline"]
        assert b.children == a.children   # the copied shape, material and all
    assert back.sdf == scene.sdf
    assert back.to_json() == text   # a fixed point
    a, b = codegen.compile_sdf(scene.sdf), codegen.compile_sdf(back.sdf)
    assert a.glsl == b.glsl and a.materials == b.materials
    assert codegen.scene_uniforms(back, b, 48, 27) == codegen.scene_uniforms(scene, a, 48, 27)


def test_arrays_are_stored_as_base64_float32_with_dtype_and_shape():
    scene = instance_scene(n_spheres=500, n_boxes=7)
    d = json.loads(scene.to_json())
    nodes = [n for n in walk_json(d["sdf"]) if n["op"] == "instances"]
    spheres = next(n for n in nodes if n["args"]["positions"]["shape"] == [500, 3])
    assert set(spheres["args"]) == {"positions", "scales", "colors", "radius", "inline"}
    assert spheres["children"] == [{"op": "sphere", "args": {"radius": 1.0}}]
    pos = spheres["args"]["positions"]
    assert pos["dtype"] == "float32" and set(pos) == {"dtype", "shape", "base64"}
    raw = base64.b64decode(pos["base64"])
    data = instance_nodes(scene)
    want = next(n for n in data if len(n.args["data"]) == 500).args["data"].positions
    assert raw == want.astype("<f4").tobytes()   # little-endian, C order
    assert spheres["args"]["scales"]["shape"] == [500]
    rocks = next(n for n in nodes if n["args"]["positions"]["shape"] == [7, 3])
    assert rocks["args"]["rotations"]["shape"] == [7, 4]
    assert rocks["children"][0]["op"] == "material"


def test_saved_rotations_load_to_the_last_bit():
    """sr.instances normalizes quaternions again in float64; for about 1 row in 70 that moves
    the last bit of a float32 normalized when the scene was built. The file's must stay."""
    rng = np.random.default_rng(3)
    node = sr.instances(sr.box(0.2), rng.normal(size=(20_000, 3)),
                        rotations=rng.normal(size=(20_000, 4)), inline=False)
    q = node.args["data"].rotations
    again = sr.instances(sr.box(0.2), node.args["data"].positions, rotations=q,
                         inline=False).args["data"].rotations
    assert not np.array_equal(again, q)   # the reason for the care: renormalizing moves bits
    back = instance_nodes(sr.Scene.from_json(sr.Scene(node).to_json()))[0]
    assert back.args["data"].rotations.tobytes() == q.tobytes()
    assert back.args["data"] == node.args["data"]


def test_a_file_with_quaternions_that_are_not_unit_gets_them_normalized():
    scene = sr.Scene(sr.instances(sr.box(0.2), [[0, 0, 0], [1, 0, 0]],
                                  rotations=[[0, 0, 0, 1], [0, 1, 0, 1]], inline=False))
    d = json.loads(scene.to_json())
    d["sdf"]["args"]["rotations"] = encode_array(np.array([[0, 0, 0, 2], [0, 0, 0, -3]],
                                                          np.float32))
    q = instance_nodes(sr.Scene.from_json(json.dumps(d)))[0].args["data"].rotations
    assert q.tolist() == [[0, 0, 0, 1], [0, 0, 0, 1]]


def test_a_hand_written_file_may_give_the_arrays_as_json_numbers():
    doc = {"schema": "sdfray.scene", "version": 1,
           "sdf": {"op": "instances",
                   "args": {"positions": [[0, 0, 0], [1.5, 0, 0]], "scales": 0.5,
                            "colors": "#ff8000", "inline": False},
                   "children": [{"op": "sphere", "args": {"radius": 1.0}}]}}
    node = sr.Scene.from_json(json.dumps(doc)).sdf
    want = sr.instances(sr.sphere(1.0), [[0, 0, 0], [1.5, 0, 0]], scales=0.5, colors="#ff8000",
                        inline=False)
    assert node == want


def test_a_million_spheres_save_and_load_in_seconds():
    rng = np.random.default_rng(1)
    n = 1_000_000
    centers = rng.uniform(-50, 50, (n, 3)).astype(np.float32)
    radii = rng.uniform(0.05, 0.2, n).astype(np.float32)
    colors = PALETTE[rng.integers(0, 3, n)]
    t0 = time.perf_counter()
    scene = sr.Scene(sr.spheres(centers, radii, colors=colors))
    t1 = time.perf_counter()
    text = scene.to_json()
    t2 = time.perf_counter()
    back = sr.Scene.from_json(text)
    t3 = time.perf_counter()
    build, save, load = t1 - t0, t2 - t1, t3 - t2
    print(f"1,000,000 spheres: build {build:.2f} s, save {save:.2f} s ({len(text) / 1e6:.1f} "
          f"MB), load {load:.2f} s")
    a, b = scene.sdf.args["data"], back.sdf.args["data"]
    assert a.positions.tobytes() == b.positions.tobytes() == centers.tobytes()
    assert a.scales.tobytes() == b.scales.tobytes() == radii.tobytes()
    assert a.colors.tobytes() == b.colors.tobytes()
    assert len(text) < 45e6   # about 4/3 of 28 MB of float32
    # no loop per row: saving is base64 of the bytes, loading that plus sr.instances' own
    # checks, which building the scene in Python runs too (a shared 2-core machine: generous)
    assert save < 5.0, save
    assert load < 2.0 * build + 3.0, (load, build)


@pytest.mark.gl
def test_the_loaded_scene_draws_the_same_picture(gl):
    scene = instance_scene(n_spheres=300, n_boxes=20)
    back = sr.Scene.from_json(scene.to_json())
    a, b = gl.render(scene, 48, 27), gl.render(back, 48, 27)
    assert np.array_equal(a, b)
    plain = gl.render(sr.Scene(sr.plane(y=0), camera=scene.camera, lights=scene.lights), 48, 27)
    assert (np.abs(a.astype(int) - plain).max(axis=2) > 20).mean() > 0.05  # the copies show


def test_cli_renders_a_json_scene_with_instances(tmp_path, monkeypatch, capsys, gl):
    monkeypatch.chdir(tmp_path)
    scene = instance_scene(n_spheres=300, n_boxes=20)
    (tmp_path / "scene.json").write_text(scene.to_json())
    code, out, err = run_cli(["render", "scene.json", "-o", "j.png", "--size", "48x27"], capsys)
    assert (code, err) == (0, ""), err
    assert np.array_equal(read_png(tmp_path / "j.png"), gl.render(scene, 48, 27))


# ---- what is refused ----------------------------------------------------------------------------


def test_moving_instances_are_refused_in_one_line():
    moving = sr.moving_instances(sr.sphere(0.1), lambda t: [[t, 0, 0], [0, t, 0]])
    with pytest.raises(sr.SceneError) as e:
        sr.Scene(moving | sr.plane()).to_json()
    assert "moving instances cannot be saved as JSON" in str(e.value)
    assert "\n" not in str(e.value)


def spheres_doc() -> dict:
    return json.loads(sr.Scene(sr.spheres([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [0.3, 0.4, 0.5],
                                          colors=PALETTE, inline=False)
                               | sr.plane(y=-1)).to_json())


def f32(rows) -> dict:
    return encode_array(np.array(rows, np.float32))


def _set(doc, field, value):
    """The doc with the spheres' args[field] (a dotted path into it) set to value."""
    doc = copy.deepcopy(doc)
    node = doc["sdf"]["children"][0]
    keys = field.split(".")
    target = node
    for k in keys[:-1]:
        target = target[k]
    if value is DELETE:
        del target[keys[-1]]
    else:
        target[keys[-1]] = value
    return doc


DELETE = object()
NAN_ROW = [[0, 0, 0], [1, float("nan"), 0], [0, 1, 0]]
S = "sdf.children[0]"

BAD = [
    ("malformed base64", "args.positions.base64", "AAAA!!!", f"{S}.positions.base64",
     "not valid base64"),
    ("base64 padding", "args.positions.base64", "AAA", f"{S}.positions.base64",
     "not valid base64"),
    ("base64 not a string", "args.positions.base64", 12, f"{S}.positions.base64",
     "expected a base64 string"),
    ("shape does not match the bytes", "args.positions.shape", [4, 3], f"{S}.positions",
     "holds 36 bytes, but shape [4, 3] of float32 needs 48"),
    ("shape of three axes", "args.positions.shape", [3, 3, 1], f"{S}.positions.shape",
     "expected [rows] or [rows, columns]"),
    ("shape negative", "args.positions.shape", [-3, 3], f"{S}.positions.shape",
     "whole numbers >= 0"),
    ("shape not whole", "args.positions.shape", [3.0, 3], f"{S}.positions.shape",
     "whole numbers >= 0"),
    ("wrong dtype", "args.positions.dtype", "float64", f"{S}.positions.dtype",
     'dtype must be "float32"'),
    ("missing dtype", "args.positions.dtype", DELETE, f"{S}.positions", "needs 'dtype'"),
    ("unknown array field", "args.positions.order", "F", f"{S}.positions",
     "unknown field 'order'"),
    ("NaN position", "args.positions", f32(NAN_ROW), f"{S}.positions", "row 1 is not finite"),
    ("inf position", "args.positions", f32([[0, 0, 0], [0, 0, 0], [np.inf, 0, 0]]),
     f"{S}.positions", "row 2 is not finite"),
    ("NaN position as JSON numbers", "args.positions", NAN_ROW, f"{S}.positions",
     "row 1 is not finite"),
    ("beyond float32 range", "args.positions", f32([[0, 0, 0], [0, 0, 0], [0, 1e35, 0]]),
     f"{S}.positions", "float32 range"),
    ("positions of two columns", "args.positions", f32([[0, 0], [1, 0], [0, 1]]),
     f"{S}.positions", "must have shape (N, 3), got (3, 2)"),
    ("no positions", "args.positions", f32(np.zeros((0, 3))), f"{S}.positions",
     "needs at least one position"),
    ("negative radius", "args.scales", f32([0.3, -0.5, 0.5]), f"{S}.scales",
     "must be > 0, row 1 is -0.5"),
    ("zero scale", "args.scales", f32([0.3, 0.0, 0.5]), f"{S}.scales", "must be > 0, row 1"),
    ("fewer scales than positions", "args.scales", f32([0.3, 0.4]), f"{S}.scales",
     "has 2 rows but there are 3 positions"),
    ("more colours than positions", "args.colors", f32(np.ones((4, 3))), f"{S}.colors",
     "has 4 rows but there are 3 positions"),
    ("negative colour", "args.colors", f32([[1, 0, 0], [0, -1, 0], [0, 0, 1]]),
     f"{S}.colors", "colours must be >= 0"),
    ("zero quaternion", "args.rotations", f32(np.zeros((3, 4))), f"{S}.rotations",
     "row 0 is not a rotation"),
    ("positions missing", "args.positions", DELETE, S, 'instances needs "positions"'),
    ("unknown argument", "args.blend", 0.5, S, "unknown field 'blend' of instances"),
    ("k negative", "args.k", -0.5, f"{S}.k", "must not be negative"),
    ("inline a number", "args.inline", 1, f"{S}.inline", "must be null, true or false"),
    ("radius negative", "args.radius", -1.0, f"{S}.radius", "must be positive"),
    ("an array that is an object", "args.positions", {"a": 1}, f"{S}.positions",
     "unknown field 'a' of an array"),
    ("no shape to copy", "children", [], S, "instances takes 1 children, got 0"),
    ("an unbounded shape and no radius", "children", [{"op": "plane"}], f"{S}.children[0]",
     "give radius="),
    ("a 2D shape", "children", [{"op": "2d.circle", "args": {"radius": 1.0}}],
     f"{S}.children[0]", "is a 2D shape"),
]


@pytest.mark.parametrize("name, field, value, where, message", BAD, ids=[b[0] for b in BAD])
def test_a_bad_array_in_a_file_is_one_line_naming_its_path(name, field, value, where, message):
    doc = _set(spheres_doc(), field, value)
    if name == "an unbounded shape and no radius":
        del doc["sdf"]["children"][0]["args"]["radius"]
    text = json.dumps(doc)
    with pytest.raises(sr.SceneError) as e:
        sr.Scene.from_json(text)
    line = str(e.value)
    assert line.startswith(f"{where}: ") and message in line, line
    assert "\n" not in line


def test_the_unchanged_document_loads():   # so each refusal above is the change it makes
    sr.Scene.from_json(json.dumps(spheres_doc()))


@pytest.mark.parametrize("field, value, message", [
    ("args.positions.base64", "@@@@", "sdf.children[0].positions.base64: is not valid base64"),
    ("args.scales", f32([0.3, -0.5, 0.5]), "sdf.children[0].scales: must be > 0, row 1 is -0.5"),
])
def test_the_command_prints_one_line_and_exits_2(tmp_path, monkeypatch, capsys, field, value,
                                                 message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "scene.json").write_text(json.dumps(_set(spheres_doc(), field, value)))
    code, out, err = run_cli(["render", "scene.json", "-o", "x.png", "--size", "16x16", "-q"],
                             capsys)
    assert code == 2
    assert one_line_error(err) == f"sdfray: scene.json: {message}"
    assert not (tmp_path / "x.png").exists()


def test_decode_array_takes_what_encode_array_writes():
    a = np.arange(12, dtype=np.float32).reshape(4, 3) - 5.5
    b = decode_array(encode_array(a), "x")
    assert b.dtype == np.float32 and b.shape == (4, 3) and b.tobytes() == a.tobytes()
