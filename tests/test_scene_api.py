"""The scene API: building trees (factories, methods, operators), Params, materials, lights,
camera, shading; validation errors that name the field; Scene.set paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _primitives import RECORDS

import sdfray as sr
from sdfray.scene.color import linear_to_srgb_hex, srgb_to_linear

NAN, INF = float("nan"), float("inf")


# ---- building trees -----------------------------------------------------------------------------


def test_operators_and_methods_build_the_same_nodes():
    a, b, c = sr.sphere(1), sr.box(1), sr.torus()
    assert (a | b) == sr.union(a, b) and (a | b).op == "union"
    assert (a & b) == sr.intersection(a, b) and (a - b) == sr.difference(a, b)
    assert (a | b).args == {"k": 0.0}
    assert sr.union(a, b, k=0.25).args == {"k": 0.25}
    assert a.translate(x=1) == sr.translate(a, (1, 0, 0))
    assert a.translate(x=1).args == {"offset": (1.0, 0.0, 0.0)}
    assert a.translate(x=1).children == (a,)
    # more than two shapes fold to the left
    assert sr.union(a, b, c) == (a | b) | c
    assert sr.union(a, b, c, k=0.1) == sr.union(sr.union(a, b, k=0.1), c, k=0.1)


def test_primitive_sizes_are_stored_as_given():
    assert sr.sphere(2).args == {"radius": 2.0}
    assert sr.box(1).args == {"size": (1.0, 1.0, 1.0)}  # a scalar is broadcast
    assert sr.box((1, 2, 3)).args == {"size": (1.0, 2.0, 3.0)}
    assert sr.plane(y=-1).args == {"normal": (0.0, 1.0, 0.0), "offset": -1.0}
    assert sr.plane(x=2).args == {"normal": (1.0, 0.0, 0.0), "offset": 2.0}
    assert sr.plane((0, 3, 4)).args["normal"] == (0.0, 0.6, 0.8)  # normalised


def test_every_primitive_factory_exists_with_defaults():
    names = [rec.name for rec in RECORDS]
    for name in names:
        node = getattr(sr, name)()
        assert isinstance(node, sr.SDF) and node.op == name and node.spec.kind == "primitive"
    assert sorted(n for n, s in sr.OPS.items() if s.kind == "primitive") == sorted(names)


def test_numpy_numbers_are_numbers():
    assert sr.sphere(np.float32(1.5)) == sr.sphere(1.5)
    assert sr.box(np.array([1, 2, 3], np.float32)) == sr.box((1, 2, 3))
    assert sr.sphere(1).translate(np.arange(3)) == sr.sphere(1).translate((0, 1, 2))
    assert sr.Param("r", np.float64(0.5), np.int64(0), 2).value == 0.5


def test_unknown_method_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no operation 'transalte'"):
        sr.sphere(1).transalte(x=1)
    with pytest.raises(AttributeError):  # primitives are not methods
        sr.sphere(1).box(1)


def test_rotate_euler_is_x_then_y_then_z():
    s = sr.box(1)
    assert s.rotate(euler=(10, 0, 30)) == s.rotate(10, "x").rotate(30, "z")
    assert s.rotate(euler=(0, 0, 0)) == s
    assert s.rotate(90, (0, 0, 2)) == s.rotate(90, "z")  # axis normalised


def test_orient_turns_y_onto_the_axis():
    s = sr.cylinder()
    assert s.orient("y") == s
    node = s.orient("x")
    assert node.op == "rotate" and node.args["angle"] == pytest.approx(90.0)
    assert node.args["axis"] == pytest.approx((0.0, 0.0, -1.0))
    assert s.orient((0, -1, 0)).args["angle"] == pytest.approx(180.0)


def test_mirror_forms():
    s = sr.sphere(1)
    assert s.mirror().args == {"axes": (1.0, 0.0, 0.0)}
    assert s.mirror("xz") == s.mirror(x=True, z=True) == s.mirror(axes=(1, 0, 1))


def test_materials():
    m = sr.sphere(1).material(color="#ffffff", shininess=8, specular=0.1)
    assert m.op == "material" and m.args["material"] == sr.Material((1, 1, 1), 8, 0.1)
    assert sr.sphere(1).material().args["material"] == sr.DEFAULT_MATERIAL
    given = sr.Material(color=(0.2, 0.3, 0.4))
    assert sr.sphere(1).material(given).args["material"] is given


def test_colours_hex_is_srgb_numbers_are_linear():
    assert sr.Material("#ffffff").color == (1.0, 1.0, 1.0)
    assert sr.Material("#000").color == (0.0, 0.0, 0.0)
    assert sr.Material("#808080").color == pytest.approx((srgb_to_linear(128 / 255),) * 3)
    assert srgb_to_linear(128 / 255) == pytest.approx(0.2158605, abs=1e-6)
    assert sr.Material((0.5, 0.25, 0)).color == (0.5, 0.25, 0.0)
    assert linear_to_srgb_hex(sr.Material("#cc8040").color) == "#cc8040"


def test_params_in_the_tree():
    r = sr.Param("r", 1.0, 0.5, 2.0)
    tree = sr.sphere(r).translate(x=r) | sr.box(sr.Param("s", 1.0))
    assert [p.name for p in tree.params()] == ["r", "s"]
    assert r.uniform == "prm_r" and float(r) == 1.0
    scene = sr.Scene(tree, param_values={"r": 1.5})
    assert [p.value for p in scene.params()] == [1.5, 1.0]
    with pytest.raises(sr.SceneError, match="two different Params are named 'r'"):
        (sr.sphere(r) | sr.sphere(sr.Param("r", 2.0))).params()


def test_shading_features_bitmask():
    # on by default: diffuse 1, specular 2, shadows 4, AO 16, fog 32, improved shadows 64,
    # the two-sided penumbra 128, tetra normals 256, cone AO 512, sRGB 1024, AA at edges only
    # 2048, the outlier pass 4096; hard shadows (8) off
    assert sr.Shading().features == (1 + 2 + 4 + 16 + 32 + 64 + 128 + 256 + 512 + 1024 + 2048
                                     + 4096)
    assert sr.Shading(hard_shadows=True, fog=False).features == 8183 + 8 - 32
    assert sr.Shading(two_sided_shadows=False).features == 8183 - 128


def test_chapter_defaults():
    sh = sr.Shading()
    assert (
        sh.normal_eps,
        sh.shadow_steps,
        sh.shadow_min_step,
        sh.shadow_max_step,
        sh.shadow_hit_eps,
    ) == (0.001, 64, 0.02, 0.1, 0.001)
    assert (sh.ao_samples, sh.ao_start, sh.ao_step, sh.ao_decay, sh.ao_strength) == (
        5,
        0.01,
        0.12,
        0.95,
        3.0,
    )


def test_bare_scene_defaults():
    scene = sr.Scene(sr.sphere(1))
    assert scene.lights == [sr.PointLight()] and scene.camera == sr.Camera()
    assert scene.background == scene.fog.color
    assert scene.ambient == (0.15, 0.15, 0.15)


# ---- validation: each error names its field ---------------------------------------------------

BAD = [
    ("negative radius", lambda: sr.sphere(-1), "sphere.radius: must be positive"),
    ("zero radius", lambda: sr.sphere(0), "sphere.radius: must be positive"),
    ("NaN radius", lambda: sr.sphere(NAN), "sphere.radius: must be finite"),
    ("inf size", lambda: sr.box((1, INF, 1)), "box.size[1]: must be finite"),
    ("string radius", lambda: sr.sphere("1"), "sphere.radius: expected a number"),
    ("bool radius", lambda: sr.sphere(True), "sphere.radius: expected a number"),
    ("short vector", lambda: sr.box((1, 2)), "box.size: expected 3 numbers, got 2"),
    ("not a vector", lambda: sr.translate(sr.sphere(1), "xyz"), "translate.offset"),
    ("rounded radius", lambda: sr.rounded_box(1, 0.6), "rounded_box.radius: radius 0.6 is more"),
    ("plane two axes", lambda: sr.plane(x=1, y=2), "plane: give one of x=, y=, z="),
    ("plane zero", lambda: sr.plane((0, 0, 0)), "plane.normal: normal must not be zero"),
    ("plane param normal", lambda: sr.plane((sr.Param("n", 1), 0, 0)), "plane.normal"),
    ("torus minor", lambda: sr.torus(1, -0.1), "torus.minor: must be positive"),
    ("cone radius", lambda: sr.cone(1, -0.5), "cone.radius1: must not be negative"),
    ("capped torus angle", lambda: sr.capped_torus(400), "capped_torus.angle: must be at most"),
    ("union k", lambda: sr.union(sr.sphere(1), sr.box(1), k=-1), "union.k: must not be negative"),
    ("union one shape", lambda: sr.union(sr.sphere(1)), "union needs at least two shapes"),
    ("union of a number", lambda: sr.sphere(1) | 3, "union[1]: expected an SDF shape, got int"),
    ("rotate no angle", lambda: sr.sphere(1).rotate(), "rotate: give an angle"),
    ("rotate both", lambda: sr.sphere(1).rotate(10, euler=(1, 2, 3)), "rotate: give an angle or"),
    ("rotate axis", lambda: sr.sphere(1).rotate(10, "w"), "rotate.axis: axis must be"),
    ("rotate zero axis", lambda: sr.sphere(1).rotate(10, (0, 0, 0)), "rotate.axis: axis must"),
    ("scale zero", lambda: sr.sphere(1).scale(0), "scale.factor: must be positive"),
    ("scale NaN", lambda: sr.sphere(1).scale(NAN), "scale.factor: must be finite"),
    ("repeat negative", lambda: sr.sphere(1).repeat(-1), "repeat.spacing[0]: must not be neg"),
    ("repeat count", lambda: sr.sphere(1).repeat(2, count=1.5), "repeat.count: counts must be"),
    ("mirror letters", lambda: sr.sphere(1).mirror("xw"), "mirror: axes must be letters"),
    ("mirror axes", lambda: sr.sphere(1).mirror(axes=(2, 0, 0)), "mirror.axes: axes must be"),
    ("twist NaN", lambda: sr.sphere(1).twist(NAN), "twist.k: must be finite"),
    ("shell zero", lambda: sr.sphere(1).shell(0), "shell.thickness: must be positive"),
    ("round negative", lambda: sr.sphere(1).round(-0.1), "round.radius: must not be negative"),
    ("elongate", lambda: sr.sphere(1).elongate((1, -1, 0)), "elongate.amount[1]"),
    ("orient zero", lambda: sr.sphere(1).orient((0, 0, 0)), "orient.axis: axis must not be"),
    ("transform of a number", lambda: sr.translate(5, (1, 2, 3)), "translate: expected an SDF"),
    ("material colour", lambda: sr.sphere(1).material(color="#12"), "material.color: colour"),
    ("material colour name", lambda: sr.sphere(1).material(color="red"), "material.color"),
    ("material negative colour", lambda: sr.Material((-1, 0, 0)), "material.color[0]: must not"),
    ("material colour NaN", lambda: sr.Material((NAN, 0, 0)), "material.color[0]: must be fin"),
    ("material shininess", lambda: sr.Material(shininess=0), "material.shininess: must be pos"),
    ("material specular", lambda: sr.Material(specular=-1), "material.specular: must not be"),
    ("param name", lambda: sr.Param("2x", 1.0), "Param name '2x' must be an identifier"),
    ("param NaN", lambda: sr.Param("r", NAN), "Param 'r': value must be a finite number"),
    ("param range", lambda: sr.Param("r", 1.0, 2.0, 1.0), "Param 'r': min 2.0 is above max"),
]


@pytest.mark.parametrize(
    ("build", "message"), [(b, m) for _, b, m in BAD], ids=[name for name, _, _ in BAD]
)
def test_bad_shapes_raise_scene_error_naming_the_field(build, message):
    with pytest.raises(sr.SceneError) as info:
        build()
    assert message in str(info.value)


S = sr.sphere(1)

BAD_SCENES = [
    ("fov zero", dict(camera=sr.Camera(fov=0)), "camera.fov: must be between 0 and 180"),
    ("fov 180", dict(camera=sr.Camera(fov=180)), "camera.fov: must be between 0 and 180"),
    ("fov negative", dict(camera=sr.Camera(fov=-30)), "camera.fov: must be between"),
    ("fov NaN", dict(camera=sr.Camera(fov=NAN)), "camera.fov: must be finite"),
    (
        "camera target",
        dict(camera=sr.Camera(position=(1, 1, 1), target=(1, 1, 1))),
        "camera: target must differ from position",
    ),
    (
        "camera up",
        dict(camera=sr.Camera(position=(0, 5, 0), target=(0, 0, 0))),
        "camera.up: up must not be parallel",
    ),
    ("camera position", dict(camera=sr.Camera(position=(0, NAN, 5))), "camera.position[1]"),
    (
        "five lights",
        dict(lights=[sr.PointLight() for _ in range(5)]),
        "lights: at most 4 lights, got 5",
    ),
    (
        "light colour",
        dict(lights=[sr.PointLight(), sr.PointLight(color="#gg0000")]),
        "lights[1].color: colour '#gg0000'",
    ),
    (
        "light colour count",
        dict(lights=[sr.PointLight(color=(1, 1))]),
        "lights[0].color: expected 3 numbers",
    ),
    (
        "light intensity",
        dict(lights=[sr.PointLight(intensity=-1)]),
        "lights[0].intensity: must not be negative",
    ),
    (
        "light shadow k",
        dict(lights=[sr.DirectionalLight(shadow_k=0)]),
        "lights[0].shadow_k: must be positive",
    ),
    (
        "light direction",
        dict(lights=[sr.DirectionalLight(direction=(0, 0, 0))]),
        "lights[0].direction: must not be zero",
    ),
    (
        "light position",
        dict(lights=[sr.PointLight(position=(1, 2))]),
        "lights[0].position: expected 3 numbers",
    ),
    ("not a light", dict(lights=["sun"]), "lights[0]: expected a PointLight or Directional"),
    ("fog density", dict(fog=sr.Fog(density=-0.1)), "fog.density: must not be negative"),
    ("fog colour", dict(fog=sr.Fog(color="grey")), "fog.color: colour 'grey'"),
    ("ambient", dict(ambient=-0.5), "ambient[0]: must not be negative"),
    ("background", dict(background=(1, 2)), "background: expected 3 numbers"),
    ("shading toggle", dict(shading=sr.Shading(ao="yes")), "shading.ao: must be true or false"),
    (
        "shading steps",
        dict(shading=sr.Shading(shadow_steps=10.5)),
        "shading.shadow_steps: must be a whole number",
    ),
    ("shading steps huge", dict(shading=sr.Shading(max_steps=10**7)), "shading.max_steps: must"),
    ("shading eps", dict(shading=sr.Shading(normal_eps=0)), "shading.normal_eps: must be pos"),
    ("shading gamma", dict(shading=sr.Shading(gamma=NAN)), "shading.gamma: must be finite"),
    ("shading type", dict(shading={"ao": False}), "shading: expected a Shading"),
    ("unknown param", dict(param_values={"nope": 1.0}), "params.nope: no Param named 'nope'"),
]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [(k, m) for _, k, m in BAD_SCENES],
    ids=[name for name, _, _ in BAD_SCENES],
)
def test_bad_scenes_raise_scene_error_naming_the_field(kwargs, message):
    with pytest.raises(sr.SceneError) as info:
        sr.Scene(S, **kwargs)
    assert message in str(info.value)


def test_scene_of_a_non_shape():
    with pytest.raises(sr.SceneError, match="scene.sdf: expected an SDF shape"):
        sr.Scene("sphere")


def test_four_lights_are_fine():
    scene = sr.Scene(S, lights=[sr.PointLight(), sr.DirectionalLight()] * 2)
    assert len(scene.lights) == 4


def test_scene_error_carries_where():
    with pytest.raises(sr.SceneError) as info:
        sr.Scene(S, camera=sr.Camera(fov=200))
    assert info.value.where == "camera.fov"
    assert isinstance(info.value, ValueError)


# ---- Scene.set: the --set paths ------------------------------------------------------------------


def scene_for_set():
    return sr.Scene(
        sr.sphere(sr.Param("radius", 1.0, 0.1, 2.0)),
        lights=[sr.PointLight(), sr.DirectionalLight()],
    )


def test_set_paths():
    scene = scene_for_set()
    scene.set("lights[0].position", "3,5,-2")
    scene.set("lights[1].intensity", "0.5")
    scene.set("lights[0].color", "#ff0000")
    scene.set("shading.shadow_k", "16")
    scene.set("shading.ao", "false")
    scene.set("shading.max_steps", "128")
    scene.set("camera.fov", "30")
    scene.set("fog.density", "0.1")
    scene.set("ambient", "0.2")
    scene.set("params.radius", "0.5")
    scene.set("shading.gamma", 1)  # a non-string is taken as is
    assert scene.lights[0].position == (3.0, 5.0, -2.0)
    assert scene.lights[1].intensity == 0.5 and scene.lights[0].color == (1.0, 0.0, 0.0)
    assert scene.shading.shadow_k == 16.0 and scene.shading.ao is False
    assert scene.shading.max_steps == 128 and isinstance(scene.shading.max_steps, int)
    assert scene.camera.fov == 30.0 and scene.fog.density == 0.1
    assert scene.ambient == (0.2, 0.2, 0.2) and scene.shading.gamma == 1.0
    assert scene.params()[0].value == 0.5


BAD_SETS = [
    ("lights[2].position", "1,2,3",
     "lights[2].position: no such light: the scene has 2 (lights[0] to lights[1])"),
    ("shading.shadowk", "3", "shading.shadowk: no such setting (known: diffuse,"),
    ("camera.fovv", "3", "camera.fovv: no such setting (known: position, target, up, fov)"),
    ("nothing", "3", "nothing: no such setting (known: camera, lights,"),
    ("sdf", "3", "sdf: no such setting (known: camera, lights,"),   # the tree is no setting
    ("camera.fov.x", "3", "camera.fov.x: no such setting (it has no fields)"),
    ("camera..fov", "3", "camera..fov: not a setting path"),
    ("", "3", "not a setting path"),
    ("[0].fov", "3", "[0].fov: not a setting path"),
    ("lights[x]", "3", "lights[x]: not a setting path"),
    ("camera.fov", "wide", "camera.fov: expected a number or numbers separated by commas"),
    ("lights[0].color", "red",
     "lights[0].color: expected numbers separated by commas or a '#rrggbb' colour, got 'red'"),
    ("camera.fov", "200", "camera.fov: must be between 0 and 180"),
    ("camera.fov", "nan", "camera.fov: must be finite"),
    ("camera.position", "1,2", "camera.position: expected 3 numbers, got 2"),
    ("shading.ao", "maybe", "shading.ao: expected true or false"),
    ("shading.max_steps", "1.5", "shading.max_steps: must be a whole number"),
    ("lights[0].color", "#zzzzzz", "lights[0].color: colour '#zzzzzz'"),
    ("lights[0]", "1", "lights[0]: is a group of settings: set one of them (known: position,"),
    ("ambient[0]", "1", "ambient[0]: set the whole value"),
    ("params.nope", "1", "params.nope: no Param named 'nope' (the scene has: radius)"),
    ("params.radius", "big", "params.radius: expected a number"),
]


@pytest.mark.parametrize(
    ("path", "value", "message"), BAD_SETS, ids=[f"{p or 'empty'}={v}" for p, v, _ in BAD_SETS]
)
def test_bad_set_raises_naming_the_path_and_changes_nothing(path, value, message):
    scene = scene_for_set()
    before = scene.to_json()
    camera, light = scene.camera, scene.lights[0]
    with pytest.raises(sr.SceneError) as info:
        scene.set(path, value)
    assert message in str(info.value)
    assert scene.to_json() == before  # a failed set loses nothing
    assert scene.camera is camera and scene.lights[0] is light
    scene.set("camera.fov", "40")  # and the scene still works
    assert scene.camera.fov == 40.0


def test_validate_normalises_types():
    cam = sr.Camera(position=[0, 1, 5], target=np.zeros(3), fov=np.float32(45))
    scene = sr.Scene(S, camera=cam, ambient=np.float64(0.25))
    assert scene.camera.position == (0.0, 1.0, 5.0) and scene.camera.target == (0.0, 0.0, 0.0)
    assert type(scene.camera.fov) is float and scene.ambient == (0.25, 0.25, 0.25)
    assert math.isclose(scene.camera.fov, 45.0)


def test_materials_are_settable_by_id_in_codegen_order():
    """materials[i].field paths (--set, sweep, the viewer's values) follow codegen's numbering;
    the default material (id 0) is a slot of its own, so setting it shifts no id."""
    from sdfray import codegen

    red = sr.sphere(1).material(color=(1.0, 0.0, 0.0), shininess=8)
    blue = sr.box(1).translate(x=2).material(color=(0.0, 0.0, 1.0))
    scene = sr.Scene(red | blue | sr.plane(y=-1))
    compiled = codegen.compile_sdf(scene.sdf)
    assert scene.materials() == list(compiled.materials)
    scene.set("materials[1].shininess", "64")
    scene.set("materials[0].color", "#ff8000")
    scene.set("materials[2].specular", "0")
    mats = scene.materials()
    assert mats[1].shininess == 64 and mats[1].color == (1.0, 0.0, 0.0)
    assert mats[2].specular == 0 and mats[0].color[0] == 1.0
    assert codegen.compile_sdf(scene.sdf).glsl == compiled.glsl       # uniforms only
    u = codegen.scene_uniforms(scene, codegen.compile_sdf(scene.sdf), 8, 8)
    assert u["u_matColor"][0] == mats[0].color and u["u_matShininess"][1] == 64
    assert sr.Scene.from_json(scene.to_json()).materials() == mats
    for path, value, message in [("materials[3].shininess", "1", "no such material"),
                                 ("materials[1].glow", "1", "not a material setting"),
                                 ("materials[1].shininess", "-1", "positive")]:
        with pytest.raises(sr.SceneError, match=message):
            scene.set(path, value)
    assert scene.materials() == mats                                   # failures change nothing
