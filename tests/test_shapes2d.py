"""2D shapes and the solids made of them (sdfray/scene/shapes2d.py, library/shapes2d.glsl/.py).

- every 2D shape against a closed form written here in float64 on random points: the exact
  ones to float32 precision, the ellipse (a bound) never above the truth;
- 2D booleans, round and shell as their closed forms; the smooth ones below the hard union;
- extrude and revolve of exact profiles are exact: revolved circle = torus, extruded rectangle
  = box, extruded hexagon = hex_prism; twisted and morphing extrusions stay lower bounds;
- a 2D shape is refused where a solid is expected, with one clear line;
- GL against NumPy, and the composed shaders compile for GLSL 4.30 and ES 3.00.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from _oracle import compare_distances
from _util import glslang_check

import sdfray as sr
from sdfray import codegen
from sdfray.scene.errors import SceneError
from sdfray.scene.shapes2d import MAX_POLYGON_VERTICES

RNG = np.random.default_rng(20261217)
N = 4000
F32_TOL = 3e-6  # float32 precision on shapes of size ~1 at points within |p| < 3


def points2d(n=N, half=2.5):
    return RNG.uniform(-half, half, (n, 2))


def dist2d(shape, xy):
    """The 2D distance at xy: the shape extruded very tall, evaluated on z = 0."""
    p = np.column_stack([xy, np.zeros(len(xy))])
    return sr.Scene(shape.extrude(1e3)).distance(p).astype(np.float64)


# ---- closed forms in float64 ------------------------------------------------------------------


def segment_distance(xy, a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    pa, ba = xy - a, b - a
    h = np.clip(pa @ ba / (ba @ ba), 0.0, 1.0)
    return np.linalg.norm(pa - h[:, None] * ba, axis=1)


def polygon_distance(xy, verts):
    """Signed distance to a simple polygon: nearest edge, inside by the winding number (the
    sum of the angles the edges subtend, a different method from the shader's crossing count)."""
    verts = np.asarray(verts, float)
    nxt = np.roll(verts, -1, axis=0)
    d = np.min([segment_distance(xy, a, b) for a, b in zip(verts, nxt)], axis=0)
    angles = np.zeros(len(xy))
    for a, b in zip(verts, nxt):
        u, v = a - xy, b - xy
        angles += np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], (u * v).sum(axis=1))
    inside = np.abs(angles) > math.pi
    return np.where(inside, -d, d)


def regular_vertices(n, r):
    """Vertices of the regular n-gon of circumradius r with a side facing -y."""
    a = -math.pi / 2 + math.pi / n + 2 * math.pi * np.arange(n) / n
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def rect_vertices(w, h):
    return [(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)]


def arc_distance(xy, radius, angle, width):
    """Arc open at -y: the nearest point of the circle within the arc, or an end point."""
    half = math.radians(angle) / 2
    phi = np.arctan2(xy[:, 0], xy[:, 1])  # angle from +y
    on_arc = np.abs(phi) <= half
    rho = np.linalg.norm(xy, axis=1)
    ends = [radius * np.array([s * math.sin(half), math.cos(half)]) for s in (-1, 1)]
    to_end = np.min([np.linalg.norm(xy - e, axis=1) for e in ends], axis=0)
    return np.where(on_arc, np.minimum(np.abs(rho - radius), to_end), to_end) - width / 2


STAR = [(math.cos(a) * r, math.sin(a) * r) for a, r in zip(
    np.linspace(0, 2 * math.pi, 10, endpoint=False), [1.0, 0.4] * 5)]
L_SHAPE = [(0, 0), (1.2, 0), (1.2, 0.4), (0.4, 0.4), (0.4, 1.0), (0, 1.0)]

def poly(verts):
    return lambda xy: polygon_distance(xy, verts)


EXACT = [
    ("circle", sr.circle(0.7), lambda xy: np.linalg.norm(xy, axis=1) - 0.7),
    ("rectangle", sr.rectangle((1.6, 0.6)), poly(rect_vertices(1.6, 0.6))),
    ("square", sr.rectangle(1.0), poly(rect_vertices(1.0, 1.0))),
    ("rounded_rectangle", sr.rounded_rectangle((1.6, 1.0), 0.3),
     lambda xy: _rounded(xy, (1.6, 1.0), 0.3)),
    ("triangle", sr.regular_polygon(3, 0.9), poly(regular_vertices(3, 0.9))),
    ("pentagon", sr.regular_polygon(5, 0.8), poly(regular_vertices(5, 0.8))),
    ("hexagon", sr.hexagon(0.8), poly(regular_vertices(6, 0.8))),
    ("octagon", sr.regular_polygon(8, 1.1), poly(regular_vertices(8, 1.1))),
    ("star", sr.polygon(STAR), lambda xy: polygon_distance(xy, STAR)),
    ("star_clockwise", sr.polygon(STAR[::-1]), lambda xy: polygon_distance(xy, STAR)),
    ("l_shape", sr.polygon(np.array(L_SHAPE)), lambda xy: polygon_distance(xy, L_SHAPE)),
    ("segment", sr.segment((-0.5, -0.2), (0.8, 0.6), 0.2),
     lambda xy: segment_distance(xy, (-0.5, -0.2), (0.8, 0.6)) - 0.1),
    ("arc", sr.arc(0.8, 250, 0.12), lambda xy: arc_distance(xy, 0.8, 250, 0.12)),
    ("arc_small", sr.arc(1.0, 40, 0.3), lambda xy: arc_distance(xy, 1.0, 40, 0.3)),
]


def _rounded(xy, size, r):
    """The rounded rectangle is the inner rectangle grown by r: its distance minus r."""
    w, h = size[0] - 2 * r, size[1] - 2 * r
    d = np.abs(xy) - [w / 2, h / 2]
    outside = np.linalg.norm(np.maximum(d, 0.0), axis=1)
    return outside + np.minimum(d.max(axis=1), 0.0) - r


@pytest.mark.parametrize("name,shape,truth", EXACT, ids=[e[0] for e in EXACT])
def test_exact_shapes_match_their_closed_form(name, shape, truth):
    xy = np.concatenate([points2d(), points2d(1000, 1.0)])
    got, want = dist2d(shape, xy), truth(xy)
    worst = int(np.argmax(np.abs(got - want)))
    assert abs(got[worst] - want[worst]) <= F32_TOL, (
        f"{name}: {got[worst]} != {want[worst]} at {xy[worst]}")


def ellipse_truth(xy, a, b, n=20000):
    """Distance to the ellipse x^2/a^2 + y^2/b^2 = 1 from a dense sampling of it (an
    overestimate by at most the sampling's half gap), signed by the implicit equation."""
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    curve = np.column_stack([a * np.cos(t), b * np.sin(t)])
    d = np.empty(len(xy))
    for i in range(0, len(xy), 256):
        diff = xy[i:i + 256, None, :] - curve[None]
        d[i:i + 256] = np.sqrt((diff ** 2).sum(-1).min(axis=1))
    gap = 0.5 * 2 * math.pi * max(a, b) / n
    inside = (xy[:, 0] / a) ** 2 + (xy[:, 1] / b) ** 2 < 1
    return np.where(inside, -d, d), gap


def test_ellipse_is_a_bound_and_exact_for_a_circle():
    xy = points2d(1500)
    got = dist2d(sr.ellipse((1.6, 0.8)), xy)
    truth, gap = ellipse_truth(xy, 0.8, 0.4)
    assert np.all(np.sign(got) == np.sign(truth))
    assert np.all(np.abs(got) <= np.abs(truth) + gap + 1e-6)  # never above the truth
    assert np.mean(np.abs(got) >= 0.5 * np.abs(truth)) > 0.8  # and not uselessly small
    circle = dist2d(sr.ellipse((1.2, 1.2)), xy)
    np.testing.assert_allclose(circle, np.linalg.norm(xy, axis=1) - 0.6, atol=F32_TOL)


def test_booleans_round_and_shell_are_their_closed_forms():
    a, b = sr.circle(0.6).translate(x=-0.3), sr.rectangle((1.0, 0.5)).rotate(30)
    xy = points2d()
    da, db = dist2d(a, xy), dist2d(b, xy)
    np.testing.assert_allclose(dist2d(a | b, xy), np.minimum(da, db), atol=1e-6)
    np.testing.assert_allclose(dist2d(a & b, xy), np.maximum(da, db), atol=1e-6)
    np.testing.assert_allclose(dist2d(a - b, xy), np.maximum(da, -db), atol=1e-6)
    np.testing.assert_allclose(dist2d(a.round(0.1), xy), da - 0.1, atol=1e-6)
    np.testing.assert_allclose(dist2d(a.shell(0.1), xy), np.abs(da) - 0.05, atol=1e-6)
    np.testing.assert_allclose(dist2d(a.scale(2.0), xy),
                               2.0 * dist2d(a, xy / 2.0), atol=2e-6)
    smooth = dist2d(sr.union(a, b, k=0.2), xy)
    assert np.all(smooth <= np.minimum(da, db) + 1e-6)  # a smooth union only adds material
    assert np.all(smooth >= np.minimum(da, db) - 0.05 - 1e-6)  # by at most k/4
    assert np.all(dist2d(a.intersection(b, k=0.2), xy) >= np.maximum(da, db) - 1e-6)
    assert np.all(dist2d(a.difference(b, k=0.2), xy) >= np.maximum(da, -db) - 1e-6)


def test_transforms_move_the_shape():
    xy = points2d()
    moved = dist2d(sr.rectangle((1.0, 0.4)).rotate(90).translate((0.5, -0.2)), xy)
    want = polygon_distance(xy - [0.5, -0.2], rect_vertices(0.4, 1.0))
    np.testing.assert_allclose(moved, want, atol=F32_TOL)


# ---- solids --------------------------------------------------------------------------------


def points3d(n=N, half=2.5):
    return RNG.uniform(-half, half, (n, 3))


def distance(shape, p):
    return sr.Scene(shape).distance(p).astype(np.float64)


def test_revolved_circle_is_a_torus():
    p = points3d()
    got = distance(sr.circle(0.3).revolve(1.2), p)
    rho = np.hypot(p[:, 0], p[:, 2])
    np.testing.assert_allclose(got, np.hypot(rho - 1.2, p[:, 1]) - 0.3, atol=F32_TOL)


def test_extruded_rectangle_is_a_box():
    p = points3d()
    got = distance(sr.rectangle((1.0, 0.6)).extrude(1.4), p)
    q = np.abs(p) - [0.5, 0.3, 0.7]
    box = np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
    np.testing.assert_allclose(got, box, atol=F32_TOL)


def test_extruded_hexagon_is_the_hex_prism():
    p = points3d()
    got = distance(sr.hexagon(0.8).extrude(1.2), p)
    want = distance(sr.hex_prism(0.8 * math.cos(math.pi / 6), 1.2), p)
    np.testing.assert_allclose(got, want, atol=F32_TOL)


def test_revolved_rectangle_is_a_tube():
    """A rectangle beside the axis turned about y: a tube with flat ends (exact)."""
    p = points3d()
    got = distance(sr.rectangle((0.4, 1.0)).revolve(0.8), p)
    rho = np.hypot(p[:, 0], p[:, 2])
    q = np.column_stack([np.abs(rho - 0.8) - 0.2, np.abs(p[:, 1]) - 0.5])
    want = np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
    np.testing.assert_allclose(got, want, atol=F32_TOL)


def _other_sign_bound(shape, label):
    """|d(p)| never exceeds the distance from p to a sampled point of the other sign."""
    cloud = (RNG.uniform(-1.6, 1.6, (3, 8000, 3)) * [[[1.0]], [[0.6]], [[0.3]]]).reshape(-1, 3)
    dc = distance(shape, cloud)
    queries = points3d(300, 2.0)
    dq = distance(shape, queries)
    for mask, other in ((dq > 0, cloud[dc <= 0]), (dq < 0, cloud[dc > 0])):
        diff = queries[mask][:, None, :] - other[None]
        nearest = np.sqrt((diff ** 2).sum(-1).min(axis=1))
        excess = np.abs(dq[mask]) - nearest
        assert excess.max(initial=0.0) <= 1e-3, f"{label}: overestimates by {excess.max()}"


@pytest.mark.parametrize("label,shape", [
    ("twist", sr.rectangle((1.2, 0.3)).extrude(1.6, twist=120)),
    ("morph", sr.rectangle(1.0).extrude_to(sr.circle(0.2), 1.5)),
    ("morph_smooth", sr.hexagon(0.9).extrude_to(sr.rectangle((0.2, 1.4)), 1.0, "smoothstep")),
    ("polygon", sr.polygon(STAR).extrude(0.5)),
])
def test_extrusions_are_lower_bounds(label, shape):
    _other_sign_bound(shape, label)


def test_morph_ends_are_its_profiles():
    xy = points2d(500, 1.5)
    morph = sr.rectangle(1.0).extrude_to(sr.circle(0.3), 2.0)
    for z, profile in ((-1.0, sr.rectangle(1.0)), (1.0, sr.circle(0.3))):
        p = np.column_stack([xy, np.full(len(xy), z - 1e-4 * np.sign(z))])
        inside = dist2d(profile, xy) < 0
        assert np.array_equal(distance(morph, p) < 0, inside)


def test_bounding_radius_holds_the_solids():
    from sdfray.scene.sdf import bounding_radius

    for shape in (sr.polygon(STAR).extrude(0.5), sr.circle(0.3).revolve(1.0),
                  sr.rectangle(1).extrude_to(sr.circle(0.8), 2.0),
                  sr.arc(1.0, 100, 0.2).extrude(0.2, twist=40)):
        r = bounding_radius(shape)
        dirs = RNG.normal(size=(500, 3))
        far = dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * r * 1.001
        assert (distance(shape, far) > 0).all(), shape.op


# ---- mistakes -----------------------------------------------------------------------------


def test_a_2d_shape_is_not_a_solid():
    c = sr.circle(1)
    with pytest.raises(SceneError, match=r"circle is a 2D shape: make it a solid first with "
                                         r"\.extrude\(height\) or \.revolve\(offset\)"):
        sr.Scene(c)
    with pytest.raises(SceneError, match="circle is a 2D shape"):
        sr.sphere(1) | c
    with pytest.raises(SceneError, match="circle is a 2D shape"):
        sr.union(sr.sphere(1), c, k=0.1)
    with pytest.raises(SceneError, match="sphere is a 3D shape; union takes 2D shapes"):
        c | sr.sphere(1)
    with pytest.raises(SceneError, match="sphere is a 3D shape; extrude takes 2D shapes"):
        sr.sphere(1).extrude(1)
    with pytest.raises(AttributeError, match="a 2D shape has no operation 'twist'.*extrude"):
        c.twist(1)
    with pytest.raises(AttributeError, match="no operation 'material'"):
        c.material(color="#ff0000")  # a solid has a material: c.extrude(1).material(...)
    with pytest.raises(SceneError, match="circle is a 2D shape"):
        sr.translate(c, x=1)


def test_bad_2d_arguments_say_where():
    with pytest.raises(SceneError, match="regular_polygon.sides: must be a whole number"):
        sr.regular_polygon(2)
    with pytest.raises(SceneError, match=r"polygon.vertices: vertices must have shape \(n, 2\)"):
        sr.polygon([(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    with pytest.raises(SceneError, match="polygon.vertices: a polygon needs 3 to"):
        sr.polygon(np.zeros((MAX_POLYGON_VERTICES + 1, 2)))
    with pytest.raises(SceneError, match="two consecutive vertices are equal"):
        sr.polygon([(0, 0), (0, 0), (1, 1)])
    with pytest.raises(SceneError, match="extrude_to.ease: ease must be one of linear"):
        sr.circle(1).extrude_to(sr.circle(2), 1, "cubic")
    with pytest.raises(SceneError, match="rounded_rectangle.radius"):
        sr.rounded_rectangle((1, 0.2), 0.3)


# ---- GL and the shader compilers ----------------------------------------------------------

SCENE = sr.Scene(
    sr.polygon(STAR).round(0.02).extrude(0.3, twist=sr.Param("twist", 30.0, -90, 90))
    .material(color="#e76f51")
    | sr.union(sr.hexagon(0.3), sr.circle(0.2).translate(x=0.3), k=0.1)
    .extrude_to(sr.rectangle(0.3), 0.8, "smoothstep").translate(x=-1.3)
    | sr.arc(0.4, 220, 0.08).shell(0.02).revolve(0.3).translate(x=1.3)
    | sr.ellipse((0.6, 0.3)).difference(sr.segment((0, 0), (0.3, 0), 0.1))
    .scale(1.2).extrude(0.2).translate(y=-0.8)
    | sr.plane(y=-1))


def test_gl_matches_numpy(gl):
    compare_distances("shapes2d", gl, SCENE, bounds=((-2, -1.2, -1), (2, 1, 1)))


@pytest.mark.parametrize("entry,stage", [("compute", None), ("webgl", "frag")])
def test_composed_shader_compiles(tmp_path, entry, stage):
    source = codegen.compose(codegen.compile_sdf(SCENE.sdf), entry)
    path = tmp_path / ("scene.comp" if entry == "compute" else "scene.frag")
    path.write_text(source)
    glslang_check(path, stage)


def test_a_long_polygon_is_one_statement_per_edge():
    verts = regular_vertices(200, 1.0)
    glsl = codegen.compile_sdf(sr.polygon(verts).extrude(0.2)).glsl
    assert glsl.count("polygonEdge(") == 200 and glsl.count("polygonDistance(") == 1


# ---- the slice view ------------------------------------------------------------------------


def test_slice_view_of_a_sphere_has_contours_at_the_right_radii(backend):
    """The plane y = 0.3 through a unit sphere: a dark line wherever the distance is a
    multiple of the spacing (circles of radius sqrt((1 + k s)^2 - 0.3^2)), white on the
    surface, blue inside, orange outside."""
    w, h, spacing, offset = 160, 90, 0.25, 0.3
    scene = sr.Scene(sr.sphere(1.0), camera=sr.Camera(position=(0, 0, 4), target=(0, 0, 0)))
    scene.set("shading.slice_axis", 1)
    scene.set("shading.slice_offset", offset)
    scene.set("shading.slice_spacing", spacing)
    img = backend(scene, w, h, view="slice").astype(np.float64) / 255.0
    half = 4.0 * math.tan(math.radians(scene.camera.fov) / 2)
    pixel = 2 * half / h
    cols, rows = np.meshgrid(np.arange(w) + 0.5, h - np.arange(h) - 0.5)
    x, z = (2 * cols - w) / h * half, -(2 * rows - h) / h * half  # looking down from +y
    d = np.sqrt(x ** 2 + offset ** 2 + z ** 2) - 1.0
    k = np.abs(d) / spacing
    line = np.abs(k - np.floor(k + 0.5)) * spacing / pixel  # pixels to the nearest contour
    colour = np.where((d > 0)[..., None], [0.90, 0.60, 0.30], [0.35, 0.60, 0.90])
    base = colour * (0.6 + 0.4 * np.exp(-np.abs(d) / (10 * spacing)))[..., None]
    ratio = img.sum(-1) / base.sum(-1)
    away = np.abs(d) > 2.5 * pixel
    on, off = away & (line < 0.3), away & (line > 1.7)
    assert on.sum() > 300 and off.sum() > 3000
    assert np.median(ratio[on]) < 0.55 and np.quantile(ratio[on], 0.95) < 0.7
    assert np.quantile(ratio[off], 0.05) > 0.9
    surface = np.abs(d) < 0.4 * pixel
    assert surface.sum() > 20 and img[surface].min() > 0.85
    inside, outside = d < -2.5 * pixel, d > 2.5 * pixel
    assert (img[inside][:, 2] > img[inside][:, 0]).all()
    assert (img[outside][:, 0] > img[outside][:, 2]).all()


def test_slice_settings_are_checked():
    scene = sr.Scene(sr.sphere(1.0))
    scene.set("shading.slice_offset", "-0.5")  # a position: negative is fine
    assert scene.shading.slice_offset == -0.5
    with pytest.raises(SceneError, match="shading.slice_axis: must be 0 to 2, got 3"):
        scene.set("shading.slice_axis", 3)
    with pytest.raises(SceneError, match="shading.slice_spacing: must be positive"):
        scene.set("shading.slice_spacing", 0)


# ---- the modeling examples ------------------------------------------------------------------

EXAMPLES = sorted((Path(__file__).parent.parent / "examples" / "modeling").glob("*.py"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_modeling_examples_load_and_render(gl, path):
    from sdfray.loader import load_scene

    scene = load_scene(str(path))
    img = scene.render(160, 90)
    centre = img[35:55, 70:90].astype(float)
    background = np.asarray(scene.background) ** (1 / 2.2) * 255  # gamma-corrected sky colour
    assert np.abs(centre - background).max() > 30, f"{path.name}: nothing at the centre"
    p = RNG.uniform(-1, 1, (500, 3)).astype(np.float32)
    from sdfray.render.points import gl_scene_sdf

    np.testing.assert_allclose(gl_scene_sdf(scene, p, renderer=gl)[:, 0], scene.distance(p),
                               atol=2e-5)
