"""Everyday use outside the CLI's own tests: a bare shape in a notebook, the setting paths that
--set offers, and the viewer's packages as base dependencies."""

from __future__ import annotations

import io
import re
from importlib.metadata import metadata, requires

import numpy as np
import pytest
from PIL import Image

import sdfray as sr
from sdfray.cli import VIEWER_MODULES
from sdfray.scene.errors import SceneError
from sdfray.scene.paths import get_path
from sdfray.scene.scene import as_scene

# ---- a bare shape in a notebook ------------------------------------------------------------------


def test_a_bare_shape_shows_its_picture_in_a_notebook(gl):
    shape = sr.sphere(1) | sr.box(0.7).translate(x=2)
    data = shape._repr_png_()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    with Image.open(io.BytesIO(data)) as im:
        assert im.size == (640, 360)
        picture = np.asarray(im.convert("RGB"))
    # the default camera and light, the same picture as the Scene a scene file's shape makes
    assert np.array_equal(picture, sr.Scene(shape).render(640, 360))
    assert picture.std() > 5   # not a blank frame


def test_as_scene_keeps_a_scene_and_wraps_a_shape():
    scene = sr.Scene(sr.sphere(1), camera=sr.Camera(position=(0, 0, 9)))
    assert as_scene(scene) is scene
    wrapped = as_scene(sr.sphere(1))
    assert isinstance(wrapped, sr.Scene) and wrapped.sdf == sr.sphere(1)
    assert wrapped.camera == sr.Camera() and wrapped.lights == [sr.PointLight()]
    with pytest.raises(SceneError, match="expected an SDF shape, got int"):
        as_scene(42)


# ---- setting paths -------------------------------------------------------------------------------


def test_default_material_is_materials_0():
    scene = sr.Scene(sr.sphere(1) | sr.plane(y=-1).material(color="#00ff00"))
    scene.set("default_material.color", "#ff0000")
    assert scene.default_material.color == sr.Material(color="#ff0000").color
    assert get_path(scene, "default_material.color") == get_path(scene, "materials[0].color")
    scene.set("default_material.shininess", 7)
    assert scene.materials()[0].shininess == 7
    assert scene.materials()[1].color == sr.Material(color="#00ff00").color   # untouched
    with pytest.raises(SceneError, match="default_material.specular: "):
        scene.set("default_material.specular", -1)
    assert scene.default_material.shininess == 7


def _refusal(scene, path: str) -> str:
    with pytest.raises(SceneError) as e:
        scene.set(path, "1")
    return str(e.value)


def _offered(scene, prefix: str) -> tuple[list[str], list[str]]:
    """(groups, values) one level below prefix, as the error for an unknown name there lists
    them: 'known: ...' and 'there are N' name groups or values, 'fields: ...' and 'the scene
    has: ...' name values."""
    message = _refusal(scene, f"{prefix}.no_such_name" if prefix else "no_such_name")
    if m := re.search(r"known: ([\w, ]+)\)", message):
        return [f"{prefix}.{n}" if prefix else n for n in m.group(1).split(", ")], []
    if m := re.search(r"there are (\d+)\)", message):
        return [f"{prefix}[{i}]" for i in range(int(m.group(1)))], []
    if m := re.search(r"fields: ([\w, ]+)\)", message):
        fields = m.group(1).split(", ")
        if prefix != "materials":
            return [], [f"{prefix}.{f}" for f in fields]
        count = len(scene.materials())
        return [], [f"materials[{i}].{f}" for i in range(count) for f in fields]
    if m := re.search(r"the scene has: ([\w, ]+)\)", message):
        return [], [f"params.{n}" for n in m.group(1).split(", ") if n != "none"]
    assert "it has no fields" in message, message   # prefix names a value itself
    return [], [prefix]


def _as_text(value) -> str:
    """A value as one would type it after --set PATH=."""
    if value is None:   # an 'auto' value (a light's shadow_k) takes a number
        return "8"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, tuple):
        return ",".join(repr(v) for v in value)
    return repr(value)


def test_every_path_that_set_offers_can_be_set():
    scene = sr.Scene(
        sr.sphere(sr.Param("radius", 1.0, 0.5, 2.0)).material(color="#cc8040")
        | sr.plane(y=-1),
        lights=[sr.PointLight(), sr.DirectionalLight(shadow_k=4)],
        fog=sr.Fog(density=0.05, color=(0.6, 0.7, 0.8)),
    )
    todo, values = [""], []
    while todo:
        groups, leaves = _offered(scene, todo.pop())
        todo += groups
        values += leaves
    for must in ("camera.fov", "lights[1].direction", "shading.shadow_k", "fog.color",
                 "ambient", "background", "params.radius", "materials[1].shininess",
                 "default_material.color"):
        assert must in values
    for path in values:
        text = _as_text(get_path(scene, path))
        scene.set(path, text)   # raises SceneError where an offered path does not work
        assert _as_text(get_path(scene, path)) == text or text == "8", path


# ---- install -------------------------------------------------------------------------------------


def test_the_viewers_packages_are_base_dependencies():
    """As installed from pyproject.toml: `pip install .` then `sdfray view` works."""
    base = {re.split(r"[<>=!~\[ ;]", d, maxsplit=1)[0].lower()
            for d in requires("sdfray") if "extra ==" not in d}
    assert set(VIEWER_MODULES) <= base
    assert "shtab" in base
    # the old extra still resolves, so `pip install 'sdfray[viewer]'` keeps working
    assert "viewer" in metadata("sdfray").get_all("Provides-Extra")
