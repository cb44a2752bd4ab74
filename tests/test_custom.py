"""Custom shapes (sdfray/scene/custom.py): the user's GLSL with its NumPy twin.

- a custom sphere is the sphere, on NumPy and on GL; its Params are uniforms and sliders;
- a twin that disagrees with its GLSL is refused with one line (the CLI: exit 2);
- a GLSL syntax error names the scene file's line; GLSL 4.30 and ES 3.00 are both checked;
- the other mistakes (parameters, names, twins that fail or claim too much) each get one line.
"""

from __future__ import annotations

import textwrap

import numpy as np
import pytest
from _util import one_line_error, run_cli

import sdfray as sr
from sdfray import codegen
from sdfray.render.points import gl_scene_sdf
from sdfray.scene.errors import SceneError
from sdfray.viewer.controls import build_controls, iter_controls

SPHERE_GLSL = """
float sdMySphere(vec3 p, float r) {
    return length(p) - r;
}"""


def sphere_np(p, r):
    return np.linalg.norm(p, axis=-1) - r


def my_sphere(r=0.7):
    return sr.custom(glsl=SPHERE_GLSL, numpy=sphere_np, params={"r": r}, radius=2.0)


RNG = np.random.default_rng(7)
POINTS = RNG.uniform(-2, 2, (2000, 3)).astype(np.float32)


def test_a_custom_sphere_is_the_sphere():
    got = sr.Scene(my_sphere(0.7)).distance(POINTS)
    want = sr.Scene(sr.sphere(0.7)).distance(POINTS)
    np.testing.assert_allclose(got, want, atol=1e-6)


def test_gl_runs_the_glsl(gl):
    scene = sr.Scene(my_sphere(0.7).translate(x=0.3) | sr.box(0.5))
    got = gl_scene_sdf(scene, POINTS, renderer=gl)[:, 0]
    np.testing.assert_allclose(got, scene.distance(POINTS), atol=1e-5)


def test_params_are_uniforms_and_sliders():
    scene = sr.Scene(my_sphere(0.7))
    assert [p.name for p in scene.params()] == ["r"]
    compiled = codegen.compile_sdf(scene.sdf)
    assert "uniform float prm_r;" in compiled.glsl
    assert "sdMySphere(p, prm_r)" in compiled.glsl and "// custom shape sdMySphere" in compiled.glsl
    paths = [c["path"] for c in iter_controls(build_controls(scene))]
    assert "params.r" in paths
    scene.set("params.r", 0.5)  # a uniform: the same source, another distance
    assert codegen.compile_sdf(scene.sdf).glsl == compiled.glsl
    assert scene.distance([[1.0, 0.0, 0.0]])[0] == pytest.approx(0.5)
    ranged = sr.custom(glsl=SPHERE_GLSL, numpy=sphere_np, params={"r": sr.Param("size", 1, 0, 3)})
    assert sr.Scene(ranged).params() == [sr.Param("size", 1.0, 0.0, 3.0)]


def test_helpers_and_library_functions_may_be_used():
    glsl = """
    float bump(float x) { return 0.1 * x; }
    float sdRounded(vec3 p, float s, float r) {
        return sdBox(p, vec3(s)) - r + bump(0.0);
    }"""

    def twin(p, s, r):
        q = np.abs(p) - s
        return np.linalg.norm(np.maximum(q, 0), axis=-1) + np.minimum(q.max(axis=-1), 0) - r

    shape = sr.custom(glsl=glsl, numpy=twin, params={"s": 0.5, "r": 0.1})
    want = sr.Scene(sr.rounded_box(1.2, 0.1)).distance(POINTS)
    np.testing.assert_allclose(sr.Scene(shape).distance(POINTS), want, atol=1e-6)


def _scene_file(tmp_path, body: str):
    path = tmp_path / "scene.py"
    path.write_text(textwrap.dedent(body).lstrip())
    return path


def test_a_twin_that_disagrees_is_refused_in_one_line(tmp_path, capsys):
    path = _scene_file(tmp_path, '''
        import numpy as np
        import sdfray as sr

        scene = sr.custom(glsl="""
        float sdWrong(vec3 p, float r) {
            return length(p) - r;
        }""", numpy=lambda p, r: np.linalg.norm(p, axis=-1) - 2.0 * r, params={"r": 0.5})
    ''')
    code, _, err = run_cli(["render", str(path), "-o", str(tmp_path / "out.png"), "-q"], capsys)
    line = one_line_error(err)
    assert code == 2
    assert "scene.py:4: custom sdWrong: its GLSL and its NumPy twin disagree" in line
    assert not (tmp_path / "out.png").exists()


def test_a_glsl_error_names_the_users_line(tmp_path, capsys):
    path = _scene_file(tmp_path, '''
        import numpy as np
        import sdfray as sr

        scene = sr.custom(
            glsl="""
        float sdTypo(vec3 p, float r) {
            float d = length(p);
            return d - radius;
        }""",
            numpy=lambda p, r: np.linalg.norm(p, axis=-1) - r,
            params={"r": 0.5},
        )
    ''')
    code, _, err = run_cli(["render", str(path), "-o", str(tmp_path / "out.png"), "-q"], capsys)
    line = one_line_error(err)
    assert code == 2
    assert "its GLSL does not compile as GLSL 4.30" in line
    # `return d - radius;` is line 8 of scene.py and line 4 of the GLSL string
    assert "scene.py:8 (line 4 of the GLSL): 'radius' : undeclared identifier" in line


def test_glsl_es_is_checked_too():
    # an int where a float is meant: GLSL 4.30 converts it, GLSL ES 3.00 (WebGL2) refuses
    glsl = "float sdIntRadius(vec3 p, float r) {\n    float one = 1;\n    return length(p) - r;\n}"
    with pytest.raises(SceneError, match=r"not compile as GLSL ES 3\.00: .*line 2 of the GLSL"):
        sr.custom(glsl=glsl, numpy=sphere_np, params={"r": 0.5})


@pytest.mark.parametrize("kwargs,message", [
    (dict(params={"radius": 0.5}), r"params must name the function's float parameters in "
                                   r"order: \['r'\], got \['radius'\]"),
    (dict(params={}), r"params must name"),
    (dict(numpy="sphere"), r"numpy must be a function"),
    (dict(bound="upper"), r"bound must be 'exact' or 'lower'"),
    (dict(glsl="vec3 nothing(vec3 p) { return p; }"), r"glsl defines no function"),
    (dict(glsl="float sdSphere(vec3 p, float r) { return length(p) - r; }"),
     r"sdSphere is a name of the sdfray library"),
    (dict(numpy=lambda p, r: np.zeros(3)), r"must return one distance per point"),
    (dict(numpy=lambda p, r: 1 / 0), r"its NumPy twin failed: ZeroDivisionError"),
    (dict(numpy=lambda p, r: np.full(len(p), np.nan)), r"returned a NaN"),
])
def test_mistakes_get_one_clear_line(kwargs, message):
    args = dict(glsl=SPHERE_GLSL, numpy=sphere_np, params={"r": 0.5})
    args.update(kwargs)
    with pytest.raises(SceneError, match=message) as e:
        sr.custom(**args)
    assert "\n" not in str(e.value)


def test_exact_is_checked_lower_is_believed():
    glsl = "float sdFast(vec3 p, float r) {\n    return 2.0 * (length(p) - r);\n}"

    def twin(p, r):
        return 2.0 * (np.linalg.norm(p, axis=-1) - r)

    with pytest.raises(SceneError, match=r"claims bound='exact' but its distance changes 2 times"):
        sr.custom(glsl=glsl, numpy=twin, params={"r": 0.5})
    shape = sr.custom(glsl=glsl, numpy=twin, params={"r": 0.5}, bound="lower")
    assert shape.args["bound"] == "lower"


def test_custom_shapes_are_not_saved_as_json():
    with pytest.raises(SceneError, match="custom shapes cannot be saved as JSON"):
        sr.Scene(my_sphere()).to_json()


def test_two_functions_of_one_name_are_refused():
    other = sr.custom(glsl="float sdMySphere(vec3 p, float s) { return length(p) - 0.5 * s; }",
                      numpy=lambda p, s: np.linalg.norm(p, axis=-1) - 0.5 * s, params={"s": 1.0})
    with pytest.raises(SceneError, match="two different custom shapes are named sdMySphere"):
        codegen.compile_sdf(my_sphere() | other.translate(x=2))


def test_the_composed_webgl_shader_compiles(tmp_path):
    from _util import glslang_check

    source = codegen.compose(codegen.compile_sdf(my_sphere() | sr.box(1)), "webgl")
    path = tmp_path / "scene.frag"
    path.write_text(source)
    glslang_check(path, "frag")


def test_two_shapes_with_one_helper_name_are_refused():
    def shape(name, k):
        glsl = (f"float grow(float d) {{ return d - {k}; }}\n"
                f"float {name}(vec3 p, float r) {{ return grow(length(p) - r); }}")
        return sr.custom(glsl=glsl, numpy=lambda p, r: np.linalg.norm(p, axis=-1) - r - k,
                         params={"r": sr.Param(f"r{name}", 0.5)})

    a, b = shape("sdGrowA", 0.1), shape("sdGrowB", 0.2)
    with pytest.raises(SceneError, match="custom shapes sdGrowA and sdGrowB both define a "
                                         "function grow; rename one"):
        codegen.compile_sdf(a | b.translate(x=2))


# ---- in the browser: WebGL2 runs the custom and 2D shapes' GLSL, and the slice view ----------

BROWSER_SCENE = '''
import numpy as np
import sdfray as sr

ball = sr.custom(glsl="""
float sdBrowserBall(vec3 p, float r) {
    return length(p) - r;
}""", numpy=lambda p, r: np.linalg.norm(p, axis=-1) - r, params={"r": 0.6}, radius=2.0)
star = [(0.7 * r * np.cos(a * np.pi / 5), 0.7 * r * np.sin(a * np.pi / 5))
        for a, r in zip(range(10), [1.0, 0.45] * 5)]
scene = sr.Scene(
    ball.translate(x=-1.0).material(color="#d9772b")
    | sr.polygon(star).extrude(0.3, twist=40).translate(x=1.0).material(color="#2a9d8f")
    | sr.plane(y=-0.8).material(color="#b8b4ac"),
    camera=sr.Camera(position=(0.0, 1.5, 5.0), target=(0.0, 0.0, 0.0)),
)
'''


def test_the_viewer_draws_custom_and_2d_shapes_and_the_slice_view(browser, tmp_path):
    from test_viewer_browser import H, Page, W, assert_matches, new_context

    from sdfray.loader import load_scene
    from sdfray.viewer.server import Viewer, start_in_thread

    path = tmp_path / "custom_scene.py"
    path.write_text(BROWSER_SCENE)
    running = start_in_thread(Viewer(str(path)))
    page = Page(new_context(browser), running.url + f"#size={W}x{H}")
    try:
        scene = load_scene(str(path))
        for view in ("beauty", "slice"):
            page.js(f"window.sdfray.setValue('view', '{view}')")
            assert_matches(f"custom_2d_{view}", page.capture(), scene.render(W, H, view=view))
        assert page.errors == [], page.errors
    finally:
        page.close()
        running.stop()
