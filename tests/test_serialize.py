"""Scene <-> JSON: round trips of scenes using every primitive, operator and transform, Params
and materials (_trees.everything); bad JSON gives a SceneError that says where."""

from __future__ import annotations

import dataclasses
import json

import pytest
from _trees import everything

import sdfray as sr
from sdfray import codegen
from sdfray.scene import serialize
from sdfray.scene.serialize import SCHEMA, VERSION
from sdfray.scene.shapes2d import OPS2

P = sr.Param


def full_scene():
    return sr.Scene(
        everything(),
        camera=sr.Camera(position=(1, 2, 7), target=(0, 0.5, 0), up=(0, 1, 0.1), fov=55),
        lights=[
            sr.PointLight(position=(3, 5, 2), color="#ffeecc", intensity=1.2, shadow_k=16),
            sr.DirectionalLight(direction=(0.5, -1, -0.2), color=(0.5, 0.6, 0.9), intensity=0.3),
        ],
        fog=sr.Fog(density=0.04, color="#a0b0c0"),
        shading=sr.Shading(
            hard_shadows=True, ao=False, shadow_k=12, ao_samples=7, gamma=2.4, max_steps=300
        ),
        ambient=(0.1, 0.12, 0.15),
        background=(0.02, 0.03, 0.05),
        param_values={"radius": 0.75, "angle": -45.0},
    )


def test_every_operation_is_in_the_round_trip_scene():
    ops = {node.op for node in everything().walk() if node.dim == 3}
    flat = {node.op for node in everything().walk() if node.dim == 2}  # the 2D shapes' ops
    assert flat == set(OPS2), sorted(set(OPS2) - flat)
    # instances round-trip with their arrays in test_instances_json.py; custom shapes are not
    # saved as JSON (test_custom.py)
    registered = {name for name, spec in sr.OPS.items()
                  if spec.kind not in ("method", "instances", "custom")}
    # orient and rotate(euler=...) are conveniences that build rotate nodes
    assert ops == registered, sorted(registered - ops)


def test_round_trip_keeps_everything():
    scene = full_scene()
    text = scene.to_json()
    back = sr.Scene.from_json(text)
    assert back.sdf == scene.sdf
    assert back.camera == scene.camera
    assert back.lights == scene.lights
    assert [type(light) for light in back.lights] == [sr.PointLight, sr.DirectionalLight]
    assert back.fog == scene.fog and back.shading == scene.shading
    assert back.ambient == scene.ambient and back.background == scene.background
    assert back.param_values == scene.param_values
    assert back.params() == scene.params()
    assert back.to_json() == text  # a fixed point
    a, b = codegen.compile_sdf(scene.sdf), codegen.compile_sdf(back.sdf)
    assert a.glsl == b.glsl and a.materials == b.materials  # the same shader
    assert codegen.scene_uniforms(back, b, 64, 32) == codegen.scene_uniforms(scene, a, 64, 32)


def test_json_is_versioned_and_readable():
    d = json.loads(full_scene().to_json())
    assert d["schema"] == SCHEMA == "sdfray.scene" and d["version"] == VERSION == 1
    assert d["lights"][0]["type"] == "point" and d["lights"][1]["type"] == "directional"
    assert d["params"] == {"radius": 0.75, "angle": -45.0}
    radius = next(n for n in walk_json(d["sdf"]) if n["op"] == "sphere")["args"]["radius"]
    assert radius == {"param": "radius", "value": 0.5, "min": 0.1, "max": 1.0}


def walk_json(node):
    yield node
    for child in node.get("children", []):
        yield from walk_json(child)


@pytest.mark.parametrize(
    "tree",
    [
        sr.sphere(1).mirror("xz"),
        sr.sphere(1).mirror(),
        sr.box(1).mirror(x=False, y=True),
        sr.sphere(1).repeat(2),
        sr.capped_torus(90),
        sr.plane(z=2),
        sr.union(sr.sphere(1), sr.box(1), k=P("k", 0.2, 0.0, 1.0)),
    ],
    ids=["mirror-xz", "mirror-x", "mirror-y", "repeat", "capped_torus", "plane"] + ["smooth"],
)
def test_single_node_round_trips(tree):
    back = serialize.node_from_json(json.loads(json.dumps(serialize.node_to_json(tree))))
    assert back == tree


def test_default_scene_round_trips():
    from sdfray.default_scene import default_scene

    scene = default_scene()
    assert sr.Scene.from_json(scene.to_json()).to_json() == scene.to_json()


def test_animations_round_trip_as_data():
    r = sr.Param("r", sr.Keyframes({0: 0.6, 2: 1.0}, ease="smooth"), 0.3, 1.5)
    scene = sr.Scene(
        sr.sphere(r).material(color=sr.Keyframes({0: "#ff0000", 2: "#0000ff"})) | sr.plane(y=-1),
        camera=sr.turntable(period=4),
        lights=[sr.PointLight(position=(sr.Keyframes({0: -3, 2: 3}), 5, 2),
                              intensity=sr.Keyframes({0: 1, 1: 2}, loop=True))],
        fog=sr.Fog(density=sr.Keyframes({0: 0.0, 2: 0.1})))
    text = scene.at(0.5).to_json()
    back = sr.Scene.from_json(text)
    assert back.time == 0.5 and back.to_json() == text
    assert sorted(back.animations) == sorted(scene.animations)
    for t in (0.0, 0.7, 1.3, 2.5):   # every value at every time, as in Python
        a, b = scene.at(t), back.at(t)
        assert a.camera == b.camera and a.lights == b.lights and a.fog == b.fog
        assert a.param_values == b.param_values
        assert [dataclasses.asdict(m) for m in a.materials()] == \
            [dataclasses.asdict(m) for m in b.materials()]


def test_a_function_of_t_is_refused_as_json():
    scene = sr.Scene(sr.sphere(1), fog=sr.Fog(density=lambda t: 0.01 * t))
    with pytest.raises(sr.SceneError, match=r"^animations\.fog\.density: is a Python function"):
        scene.to_json()
    scene.set("fog.density", 0.02)   # pinned: a plain value again
    assert json.loads(scene.to_json())["fog"]["density"] == 0.02


def test_minimal_json_gets_defaults():
    scene = sr.Scene.from_json(
        json.dumps(
            {"schema": SCHEMA, "version": VERSION, "sdf": {"op": "sphere", "args": {"radius": 2}}}
        )
    )
    assert scene.sdf == sr.sphere(2)
    assert scene.camera == sr.Camera() and scene.fog == sr.Fog()
    assert scene.lights == sr.Scene(sr.sphere(1)).lights == [sr.PointLight()]  # as in Python


# ---- bad JSON ---------------------------------------------------------------------------------


def base(**changes) -> str:
    d = json.loads(sr.Scene(sr.sphere(1) | sr.box(1)).to_json())
    d.update(changes)
    return json.dumps(d, indent=2)


BAD = [
    ("not json", '{\n  "schema": "sdfray.scene",\n  oops\n}', "line 3: invalid JSON"),
    ("empty", "", "line 1: invalid JSON"),
    ("a list", "[1, 2]", "not an sdfray scene"),
    ("wrong schema", json.dumps({"schema": "other"}), "not an sdfray scene"),
    ("future version", base(version=2), "scene version 2 is not supported"),
    ("no sdf", base(sdf=None), "sdf: expected a node"),
    ("unknown op", base(sdf={"op": "spere", "args": {}}), "sdf: unknown operation 'spere'"),
    ("method op", base(sdf={"op": "orient", "args": {}}), "sdf: unknown operation 'orient'"),
    (
        "unknown op deep",
        base(sdf={"op": "union", "args": {"k": 0}, "children": [{"op": "sphere"}, {"op": "bx"}]}),
        "sdf.children[1]: unknown operation 'bx'",
    ),
    (
        "children count",
        base(sdf={"op": "union", "args": {}, "children": [{"op": "sphere"}]}),
        "sdf: union takes 2 children, got 1",
    ),
    ("unknown arg", base(sdf={"op": "sphere", "args": {"r": 1}}), "sdf: sphere: "),
    ("args not object", base(sdf={"op": "sphere", "args": [1]}), "sdf: args must be an object"),
    (
        "bad arg value",
        base(sdf={"op": "sphere", "args": {"radius": -1}}),
        "sdf.radius: must be positive",
    ),
    (
        "bad arg object",
        base(sdf={"op": "sphere", "args": {"radius": {"x": 1}}}),
        "sdf.radius: unexpected object",
    ),
    (
        "param without value",
        base(sdf={"op": "sphere", "args": {"radius": {"param": "r"}}}),
        "sdf.radius: a Param needs 'value'",
    ),
    ("unknown camera field", base(camera={"fvo": 30}), "camera: unknown field 'fvo'"),
    ("camera not object", base(camera=[1, 2]), "camera: expected an object"),
    ("bad fov", base(camera={"fov": 200}), "camera.fov: must be between 0 and 180"),
    ("light type", base(lights=[{"position": [1, 2, 3]}]), "lights[0]: type must be one of"),
    (
        "light field",
        base(lights=[{"type": "point", "pos": [1, 2, 3]}]),
        "lights[0]: unknown field 'pos'",
    ),
    ("light colour", base(lights=[{"type": "point", "color": "#12"}]), "lights[0].color: colour"),
    ("too many lights", base(lights=[{"type": "point"}] * 5), "lights: at most 4 lights"),
    ("shading type", base(shading={"ao": "yes"}), "shading.ao: must be true or false"),
    ("fog density", base(fog={"density": -1}), "fog.density: must not be negative"),
    ("ambient", base(ambient="dark"), "ambient: colour 'dark'"),
    ("params not object", base(params=[1, 2]), "params: expected an object"),
    ("unknown param", base(params={"nope": 1}), "params.nope: no Param named 'nope'"),
    ("animations not object", base(animations=[1]), "animations: expected an object"),
    ("animation kind", base(animations={"fog.density": {"spline": [1]}}),
     "animations.fog.density: expected {\"keyframes\": ...}"),
    ("keyframes lengths", base(animations={"fog.density": {"keyframes": {
        "times": [0, 1], "values": [0.1]}}}), "as many values as times"),
    ("keyframes ease", base(animations={"fog.density": {"keyframes": {
        "times": [0, 1], "values": [0, 0.1], "ease": "bouncy"}}}), "unknown ease 'bouncy'"),
    ("animated path", base(animations={"fog.dnsity": {"keyframes": {
        "times": [0, 1], "values": [0, 0.1]}}}), "dnsity"),
    ("animated value", base(animations={"fog.density": {"keyframes": {
        "times": [0, 1], "values": [-1, 0.1]}}}), "fog.density: must not be negative"),
    ("orbit field", base(animations={"camera.position": {"orbit": {"radius": 2, "speed": 1}}}),
     "animations.camera.position.orbit: expected an object of center"),
    ("animated clock", base(animations={"time": {"keyframes": {"times": [0], "values": [1]}}}),
     "animations.time: is the clock itself"),
]


@pytest.mark.parametrize(
    ("text", "message"), [(t, m) for _, t, m in BAD], ids=[name for name, _, _ in BAD]
)
def test_bad_json_gives_scene_error_with_a_location(text, message):
    with pytest.raises(sr.SceneError) as info:
        sr.Scene.from_json(text)
    assert message in str(info.value)
    assert "\n" not in str(info.value)
