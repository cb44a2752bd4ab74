"""Each setting, toggle and view mode is declared once (sdfray/scene/settings.py and the fields of
Shading, Fog and Scene); the GLSL, the uniform values, the panel, the CLI flags, the contact
sheet and the NumPy twin's constants all follow from that one declaration."""

from __future__ import annotations

import dataclasses
import re

import sdfray as sr
from sdfray import cli, codegen
from sdfray.library import uniforms as twin_uniforms
from sdfray.scene import settings
from sdfray.scene.scene import Fog, Scene, Shading, declared_settings
from sdfray.scene.settings import VIEW_MODES, VIEWS, feature_bits, toggles_of
from sdfray.viewer import controls as ctl


def _declarations(text: str) -> dict[str, str]:
    return dict((name, kind) for kind, name in re.findall(r"^uniform (\w+) (\w+);", text, re.M))


def test_every_shading_field_is_a_declared_setting_or_toggle():
    for f in dataclasses.fields(Shading):
        assert ("setting" in f.metadata) != ("toggle" in f.metadata), f.name
    assert Shading.TOGGLES == tuple(f.name for f, _ in toggles_of(Shading))
    for cls in (Fog, Scene):
        assert any("setting" in f.metadata for f in dataclasses.fields(cls))


def test_the_generated_glsl_declares_every_knob_with_its_type():
    glsl = codegen.library_source("settings")
    declared = _declarations(glsl)
    knobs = [(path, f, s) for path, f, s, _ in declared_settings() if s.uniform]
    assert len(knobs) >= 20
    for path, f, s in knobs:
        assert declared[s.uniform] == settings.glsl_type(f, s), path
        assert f"{s.uniform};  // {path}:" in glsl
    assert len(declared) == len(knobs)  # nothing declared that is not a knob
    # the hand-written part never declares a knob a second time
    assert not set(_declarations(codegen.library_source("uniforms"))) & set(declared)


def test_defines_follow_the_declarations_on_both_sides():
    glsl = codegen.library_source("settings")
    defines = {k: int(v) for k, v in re.findall(r"^#define (\w+) (\d+)$", glsl, re.M)}
    assert defines["MAX_LIGHTS"] == settings.MAX_LIGHTS == sr.MAX_LIGHTS
    for name, bit in feature_bits(Shading).items():
        assert defines[f"FEATURE_{name.upper()}"] == bit
        assert getattr(twin_uniforms, f"FEATURE_{name.upper()}") == bit
    for i, v in enumerate(VIEW_MODES):
        assert defines[v.define] == i
        assert getattr(twin_uniforms, v.define) == i
    assert sorted(feature_bits(Shading).values()) == [1 << i for i in range(len(Shading.TOGGLES))]


def test_scene_uniforms_carry_each_declared_value():
    scene = sr.Scene(sr.sphere(1), fog=sr.Fog(0.25, (0.1, 0.2, 0.3)), ambient=0.5,
                     background=(0.4, 0.5, 0.6), shading=sr.Shading(ao_samples=7, gamma=1.8))
    u = codegen.scene_uniforms(scene, codegen.compile_sdf(scene.sdf), 2, 2)
    for path, _, s, value in declared_settings(scene):
        if s.uniform:
            assert u[s.uniform] == value, path
    assert (u["u_aoSamples"], u["u_gamma"], u["u_fogDensity"]) == (7, 1.8, 0.25)
    assert u["u_ambient"] == (0.5, 0.5, 0.5) and u["u_background"] == (0.4, 0.5, 0.6)


def test_the_panel_has_a_control_for_every_declared_knob_and_toggle():
    scene = sr.Scene(sr.sphere(1))
    desc = ctl.build_controls(scene)
    by_path = {c["path"]: (section["id"], c) for section in desc["sections"]
               for c in section["controls"]}
    for path, _, s, value in declared_settings(scene):
        section, c = by_path[path]
        assert section == s.section and c["label"] == s.label and c["help"] == s.help, path
        assert c["value"] == (list(value) if s.color else value)
        if not s.color:
            assert c["min"] <= value <= c["max"]
    for f, t in toggles_of(Shading):
        section, c = by_path[f"shading.{f.name}"]
        assert (section, c["label"], c["kind"]) == ("features", t.label, "toggle")


def test_a_value_outside_the_declared_range_widens_its_slider():
    scene = sr.Scene(sr.sphere(1), shading=sr.Shading(max_steps=5000, ao_strength=40.0))
    controls = {c["path"]: c for c in ctl.iter_controls(ctl.build_controls(scene))}
    assert controls["shading.max_steps"]["max"] == 5000
    assert controls["shading.ao_strength"]["max"] == 80.0  # a round number above twice the value


def test_view_keys_cover_every_view_and_never_repeat():
    keys = [settings.view_key(i) for i in range(len(VIEWS))]
    assert all(keys) and len(set(keys)) == len(keys)
    assert keys[:10] == list("1234567890")
    assert settings.view_key(len(settings.VIEW_KEYS)) == ""  # past the last key: no shortcut
    view = next(c for c in ctl.iter_controls(ctl.build_controls(sr.Scene(sr.sphere(1))))
                if c["path"] == "view")
    assert view["options"] == list(VIEWS) and view["keys"] == keys
    assert view["labels"] == [v.label for v in VIEW_MODES]


def test_cli_flags_follow_the_toggles_defaults():
    assert set(cli.TOGGLE_FLAGS.values()) == {(f.name, not f.default)
                                              for f, _ in toggles_of(Shading)}
    assert cli.TOGGLE_FLAGS["--no-ao"] == ("ao", False)
    assert cli.TOGGLE_FLAGS["--hard-shadows"] == ("hard_shadows", True)
    assert set(cli.TOGGLE_BACK_FLAGS.values()) == {(f.name, f.default)
                                                   for f, _ in toggles_of(Shading)}
    assert cli.TOGGLE_BACK_FLAGS["--ao"] == ("ao", True)
    assert cli.TOGGLE_BACK_FLAGS["--no-hard-shadows"] == ("hard_shadows", False)


def test_shadow_offset_is_a_setting_and_zero_is_the_chapters_speckled_form():
    """The shadow ray starts shadow_offset * hit_eps off the surface; at 0 it starts on the hit
    point itself (the chapter's ro = p), which may lie inside the surface: self-shadow specks on
    a lit floor that the default offset does not have."""
    floor = sr.plane(y=0)
    light = sr.DirectionalLight(direction=(1.0, -0.02, 0.0))  # grazing: specks show
    cam = sr.Camera(position=(0, 2, 5), target=(0, 0, 0))

    def render(offset, view):
        scene = sr.Scene(floor, camera=cam, lights=[light],
                         shading=sr.Shading(shadow_offset=offset, hard_shadows=True))
        return scene.render(96, 54, view=view, backend="numpy")[..., 0]

    on_floor = render(2.0, "depth") < 255  # misses are white in the depth view
    assert on_floor.mean() > 0.3
    lit, chapter = render(2.0, "shadow")[on_floor], render(0.0, "shadow")[on_floor]
    assert (lit == 255).all()  # nothing stands on the floor: lit everywhere
    assert (chapter < 255).mean() > 0.05  # the chapter's literal form shadows itself
    u = codegen.scene_uniforms(sr.Scene(floor), codegen.compile_sdf(floor), 1, 1)
    assert u["u_shadowOffset"] == 2.0


def test_the_readme_lists_every_view_and_its_key():
    """The README's keys table follows the declared views (a new view adds its key there)."""
    from pathlib import Path

    readme = (Path(__file__).parent.parent / "README.md").read_text()
    keys = [settings.view_key(i) for i in range(len(VIEWS))]
    digits = [k for k in keys if k.isdigit()]
    named = [f"`{k}`" for k in digits[:-1]]
    spelled = f"{named[0]}–{named[-1]}, " + ", ".join(f"`{k}`" for k in keys[len(digits) - 1:])
    assert f"| {spelled} | view modes: {', '.join(VIEWS)} |" in readme


def test_each_toggles_needs_name_declared_settings():
    """A toggle's needs are terms on Shading's own fields ("name", "!name", "name>number"),
    and the viewer gets them as paths."""
    names = {f.name for f in dataclasses.fields(Shading)}
    needing = {}
    for f, t in toggles_of(Shading):
        for term in t.needs:
            name = re.split(r">", term.lstrip("!"))[0]
            assert name in names and name != f.name, (f.name, term)
            needing[f.name] = True
    assert {"aa_edges", "aa_outliers", "two_sided_shadows", "cone_ao"} <= set(needing)
    chapter = Shading.chapter()
    matters = {f.name: t.matters(chapter) for f, t in toggles_of(Shading)}
    assert not matters["aa_edges"] and not matters["two_sided_shadows"] and matters["cone_ao"]
    scene = sr.Scene(sr.sphere(1))
    toggles = {c["path"]: c for c in ctl.iter_controls(ctl.build_controls(scene))
               if c["kind"] == "toggle"}
    assert toggles["shading.aa_edges"]["needs"] == ["shading.aa>1"]
    assert toggles["shading.improved_shadows"]["needs"] == ["shading.shadows",
                                                            "!shading.hard_shadows"]
