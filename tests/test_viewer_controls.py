"""The viewer's controls description, the view file (Save / `render --params`) and the exports,
without a browser: every control maps to a Scene.set path and to the uniform it names; the
exported GLSL compiles in glslangValidator."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from _util import glslang_check

import sdfray as sr
from sdfray import codegen, viewfile
from sdfray.cli import main
from sdfray.default_scene import default_scene
from sdfray.export import glsl_source, html_source, shadertoy_source
from sdfray.render.image import read_png
from sdfray.viewer import controls as ctl
from sdfray.viewer.server import BadMessage, parse_message

PARAM_SCENE = """\
import sdfray as sr

radius = sr.Param("radius", 0.8, 0.3, 1.2)
ball = sr.sphere(radius).translate(y=1.0).material(color="#d9772b", shininess=64, specular=0.6)
plain = sr.box((0.6, 0.6, 0.6)).translate(x=2.0, y=0.3)          # the default material
floor = sr.plane(y=0).material(color="#b8b4ac", shininess=8, specular=0.05)
scene = sr.Scene(ball | plain | floor,
                 camera=sr.Camera(position=(0.0, 3.0, 7.0), target=(0.0, 0.6, 0.0), fov=45),
                 lights=[sr.PointLight(position=(0.5, 6.0, 2.0)),
                         sr.DirectionalLight(direction=(0.3, -1.0, -0.2), intensity=0.3,
                                             shadow_k=4)],
                 fog=sr.Fog(density=0.04))
"""


@pytest.fixture
def param_scene_file(tmp_path):
    p = tmp_path / "balls.py"
    p.write_text(PARAM_SCENE)
    return p


def load(path):
    from sdfray.loader import load_scene

    return load_scene(str(path))


def uniforms_of(scene, w=64, h=36, view="beauty"):
    return codegen.scene_uniforms(scene, codegen.compile_sdf(scene.sdf), w, h, view)


def paths_of(desc):
    return [c["path"] for c in ctl.iter_controls(desc)]


def test_panel_has_every_knob_of_the_issue(param_scene_file):
    scene = load(param_scene_file)
    desc = ctl.build_controls(scene)
    paths = paths_of(desc)
    for i in range(2):
        assert f"lights[{i}].color" in paths
        assert f"lights[{i}].intensity" in paths
        assert f"lights[{i}].shadow_k" in paths
    assert "lights[0].position" in paths and "lights[1].direction" in paths
    # materials actually used: the default one (the box), the ball's and the floor's
    for i in (0, 1, 2):
        for f in ("color", "shininess", "specular"):
            assert f"materials[{i}].{f}" in paths
    for name in sr.Shading.TOGGLES:
        assert f"shading.{name}" in paths
    for p in (
        "shading.shadow_k",
        "shading.ao_strength",
        "fog.density",
        "fog.color",
        "view",
        "shading.max_steps",
        "shading.hit_eps",
        "shading.normal_eps",
        "params.radius",
    ):
        assert p in paths
    radius = next(c for c in ctl.iter_controls(desc) if c["path"] == "params.radius")
    assert (radius["label"], radius["min"], radius["max"], radius["value"]) == (
        "radius",
        0.3,
        1.2,
        0.8,
    )
    advanced = next(s for s in desc["sections"] if s["id"] == "advanced")
    assert {c["path"] for c in advanced["controls"]} >= {"shading.max_steps", "shading.hit_eps"}
    assert not advanced["open"]
    assert len(paths) == len(set(paths))
    json.dumps(desc)  # the page gets it as JSON


def test_unused_default_material_gets_no_controls():
    desc = ctl.build_controls(default_scene())
    assert not any(p.startswith("materials[0].") for p in paths_of(desc))


def _perturbed(c):
    v = c["value"]
    if c["kind"] == "toggle":
        return not v
    if c["kind"] == "select":
        return c["options"][1]
    if c["kind"] == "color":
        return [0.9, 0.1, 0.3]
    if isinstance(v, list):
        return [x + 0.5 for x in v]
    if v is None:  # a light k that follows shading.shadow_k
        return 21.0
    if c["kind"] == "int":  # within the slider (a setting may take only a few values)
        return min(int(v) + 3, c["max"]) if int(v) < c["max"] else int(v) - 1
    return v * 1.5 + 0.01


@pytest.mark.parametrize("scene_name", ["param", "default"])
def test_each_control_changes_exactly_its_uniform(scene_name, param_scene_file):
    """Apply one control's new value to the Scene through its path: the uniforms that change
    are the one the control names (and nothing else)."""
    make = (lambda: load(param_scene_file)) if scene_name == "param" else default_scene
    base = uniforms_of(make())
    desc = ctl.build_controls(make())
    for c in ctl.iter_controls(desc):
        if c.get("scene", True) is False:  # the view mode is a render argument
            continue
        scene = make()
        viewfile.apply_values(scene, {c["path"]: _perturbed(c)})
        after = uniforms_of(scene)
        changed = {k for k in base if base[k] != after[k]}
        named = {b["u"] for b in c["bind"]}
        if c["path"].startswith("materials[0]."):
            # the default material can only change by giving those shapes a material node,
            # which compile_sdf numbers after its built-in default: the table shifts by one
            named |= {"u_matColor", "u_matShininess", "u_matSpecular"}
        assert changed, f"{c['path']}: no uniform changed"
        assert changed <= named, f"{c['path']} changed {changed}, its bindings name {named}"
        assert c["uniform"].split("[")[0].split(" ")[0] in named


def test_own_values_round_trip_exactly(param_scene_file):
    scene = load(param_scene_file)
    values = ctl.control_values(ctl.build_controls(scene))
    other = load(param_scene_file)
    viewfile.apply_values(other, values)
    assert uniforms_of(other) == uniforms_of(scene)
    assert codegen.compile_sdf(other.sdf).glsl == codegen.compile_sdf(scene.sdf).glsl


@pytest.mark.gl  # renders on GL
def test_material_values_follow_compile_order(param_scene_file):
    scene = load(param_scene_file)
    viewfile.apply_values(
        scene,
        {
            "materials[1].shininess": 5.0,
            "materials[0].color": [1.0, 0, 0],
            "materials[2].specular": 0.0,
        },
    )
    mats = scene.materials()
    assert len(mats) == len(codegen.compile_sdf(scene.sdf).materials)  # ids never shift
    shininess = {m.shininess for m in mats}
    assert 5.0 in shininess and 64.0 not in shininess
    assert any(m.color == (1.0, 0.0, 0.0) for m in mats)
    # the box (no material of its own, right of centre) now has the red default
    before = load(param_scene_file)
    viewfile.apply_values(before, {"materials[1].shininess": 5.0, "materials[2].specular": 0.0})
    a, b = before.render(96, 54).astype(int), scene.render(96, 54).astype(int)
    changed = np.abs(a - b).max(axis=2) > 10
    assert changed.any() and not changed[:, :48].any()
    assert (b - a)[changed][:, 0].mean() > 0 > (b - a)[changed][:, 1].mean()


def test_bad_values_name_the_path(param_scene_file):
    scene = load(param_scene_file)
    with pytest.raises(sr.SceneError, match=r"lights\[5\]"):
        viewfile.apply_values(scene, {"lights[5].position": [1, 2, 3]})
    with pytest.raises(sr.SceneError, match=r"materials\[9\]"):
        viewfile.apply_values(scene, {"materials[9].shininess": 3})
    with pytest.raises(sr.SceneError, match=r"materials\[1\].shininess.*positive"):
        viewfile.apply_values(scene, {"materials[1].shininess": -3})
    with pytest.raises(sr.SceneError, match=r"x.view.json: materials\[1\].glow"):
        viewfile.apply_values(scene, {"materials[1].glow": 3}, "x.view.json")


def _view_doc(scene, **changes):
    values = ctl.control_values(ctl.build_controls(scene))
    values.update(changes)
    camera = viewfile.camera_dict(scene.camera)
    camera["position"] = [1.5, 2.5, 6.0]
    return viewfile.view_document(values, camera, "beauty", "balls.py")


@pytest.mark.gl  # renders on GL
def test_render_params_applies_the_saved_file(param_scene_file, tmp_path, capsys):
    scene = load(param_scene_file)
    doc = _view_doc(
        scene,
        **{
            "params.radius": 1.1,
            "lights[0].position": [3.0, 5.0, 1.0],
            "materials[1].color": [0.1, 0.2, 0.9],
            "shading.ao": False,
        },
    )
    view_file = viewfile.view_file_for(param_scene_file)
    assert view_file == tmp_path / "balls.view.json"
    view_file.write_text(viewfile.view_json(doc))
    out = tmp_path / "out.png"
    assert (
        main(
            [
                "render",
                str(param_scene_file),
                "--params",
                str(view_file),
                "-o",
                str(out),
                "--size",
                "96x54",
            ]
        )
        == 0
    )
    expected = load(param_scene_file)
    viewfile.apply_view_document(expected, doc)
    assert expected.camera.position == (1.5, 2.5, 6.0)
    assert np.array_equal(read_png(out), expected.render(96, 54, specialize=True))
    assert not np.array_equal(read_png(out), load(param_scene_file).render(96, 54))
    # --set comes after --params
    assert (
        main(
            [
                "render",
                str(param_scene_file),
                "--params",
                str(view_file),
                "--set",
                "params.radius=0.5",
                "-o",
                str(out),
                "--size",
                "96x54",
            ]
        )
        == 0
    )
    expected.set("params.radius", 0.5)
    assert np.array_equal(read_png(out), expected.render(96, 54, specialize=True))


@pytest.mark.parametrize(
    "content, message",
    [
        ("{nope", r"bad.view.json:1: invalid JSON"),
        ('{"schema": "other"}', r"bad.view.json: not an sdfray view file"),
        (
            '{"schema": "sdfray.view", "version": 1, "values": {"lights[3].color": [1,1,1]}}',
            r"bad.view.json: lights\[3\]\.color: no such light: the scene has",
        ),
        (
            '{"schema": "sdfray.view", "version": 1, "camera": {"fov": 400}}',
            r"bad.view.json: camera.fov: must be between",
        ),
    ],
)
def test_render_params_errors_are_one_line(param_scene_file, tmp_path, capsys, content, message):
    bad = tmp_path / "bad.view.json"
    bad.write_text(content)
    assert (
        main(["render", str(param_scene_file), "--params", str(bad), "-o", str(tmp_path / "x.png")])
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert re.search(message, err), err
    assert not (tmp_path / "x.png").exists()


def test_render_params_needs_no_viewer(param_scene_file, tmp_path):
    """--params reads the view file without importing the viewer or its web stack."""
    view_file = viewfile.view_file_for(param_scene_file)
    view_file.write_text(viewfile.view_json(_view_doc(load(param_scene_file))))
    code = (
        "import sys\n"
        "from sdfray.cli import _Parser, add_scene_arguments, scene_from_args\n"
        "p = _Parser(); add_scene_arguments(p)\n"
        f"scene_from_args(p.parse_args([{str(param_scene_file)!r}, '--params', "
        f"{str(view_file)!r}]))\n"
        "print(sorted(m for m in sys.modules if m.startswith(('sdfray.viewer', 'starlette'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr


# ---- websocket message validation ------------------------------------------------------------


def _save(**kw):
    msg = {"type": "save", "values": {"fog.density": 0.1}, "camera": {"fov": 40}, "view": "ao"}
    msg.update(kw)
    return json.dumps(msg)


@pytest.mark.parametrize(
    "text, why",
    [
        (b"\x00\x01", "text"),
        ("not json", "JSON"),
        ("[1, 2]", "object"),
        ('{"type": 3}', "object"),
        ('{"type": "shutdown"}', "unknown message type"),
        ("[" * 5000 + "]" * 5000, "JSON|object"),
        ("x" * 70000, "over"),
        (_save(values=[1]), "values"),
        (_save(values={"fog.density": "DROP"}), "value must be"),
        (_save(values={"fog.density": float("nan")}), "value must be"),
        (_save(values={"fog.density": {"a": 1}}), "value must be"),
        (_save(values={"p" * 300: 1}), "path too long"),
        (_save(camera={"position": [1, 2]}), "camera.position"),
        (_save(camera={"eval": 1}), "camera"),
        (_save(view="x-ray"), "view must be"),
        (_save(extra=1), "unexpected field"),
    ],
)
def test_bad_messages_are_refused_with_a_reason(text, why):
    with pytest.raises(BadMessage, match=why):
        parse_message(text)


def test_good_messages_parse():
    assert parse_message('{"type": "ping"}') == {"type": "ping"}
    msg = parse_message(_save())
    assert msg["values"] == {"fog.density": 0.1} and msg["view"] == "ao"


# ---- exports ----------------------------------------------------------------------------------

SHADERTOY_HEADER = """#version 300 es
precision highp float;
precision highp int;
uniform vec3 iResolution;
uniform float iTime;
uniform vec4 iMouse;
out vec4 sdfrayShadertoyOut;
"""
SHADERTOY_FOOTER = "\nvoid main() { mainImage(sdfrayShadertoyOut, gl_FragCoord.xy); }\n"


def _validate(path):
    glslang_check(path, "frag")


def test_exported_glsl_and_shadertoy_compile(param_scene_file, tmp_path, capsys):
    frag, toy = tmp_path / "s.frag", tmp_path / "s.glsl"
    assert (
        main(
            [
                "export",
                str(param_scene_file),
                "--glsl",
                str(frag),
                "--shadertoy",
                str(toy),
                "--set",
                "params.radius=1.0",
            ]
        )
        == 0
    )
    assert "wrote" in capsys.readouterr().out
    text = frag.read_text()
    assert text.startswith("#version 430\n")
    header = [line for line in text.splitlines() if line.startswith("//   ")]
    for name in (
        "u_camPos",
        "u_lightPos[MAX_LIGHTS]",
        "u_matColor[3]",
        "u_fogDensity",
        "prm_radius",
    ):
        assert any(f" {name} = " in line for line in header), name
    assert any(line.endswith("prm_radius = 1") for line in header)
    _validate(frag)
    st = toy.read_text()
    assert "#version" not in st and "void mainImage(out vec4 fragColor, in vec2 fragCoord)" in st
    code = "\n".join(line.split("//")[0] for line in st.splitlines())
    assert not re.search(r"\buniform\b", code)
    features = f"const int u_features = {sr.Shading().features};"  # every default toggle
    assert "const float prm_radius = 1.0;" in st and features in st
    for name in ("iResolution", "iMouse", "iTime"):
        assert name in code
    wrapped = tmp_path / "shadertoy.frag"
    wrapped.write_text(SHADERTOY_HEADER + st + SHADERTOY_FOOTER)
    _validate(wrapped)


def test_webgl_shader_of_default_scene_is_valid_essl(tmp_path):
    scene = default_scene()
    src = tmp_path / "webgl.frag"
    src.write_text(codegen.compose(codegen.compile_sdf(scene.sdf), "webgl"))
    _validate(src)
    # the same text the export functions build from
    assert "mainImage" in shadertoy_source(scene)
    assert glsl_source(scene).startswith("#version 430")


def test_exported_html_is_self_contained(param_scene_file, tmp_path):
    scene = load(param_scene_file)
    html = html_source(scene, "balls.py")
    assert "/static/" not in html and 'src="' not in html and '<link rel="stylesheet"' not in html
    m = re.search(r'<script type="application/json" id="sdfray-embed">(.*?)</script>', html, re.S)
    payload = json.loads(m.group(1))
    assert payload["name"] == "balls.py" and payload["shader"].startswith("#version 300 es")
    assert "prm_radius" in payload["uniforms"]
    assert '<script type="module">' in html and "<style>" in html


def test_export_needs_an_output(capsys):
    assert main(["export"]) == 2
    assert "--html" in capsys.readouterr().err
