"""Analytic checks of each technique of the chapter, rendered on each backend (GL and NumPy).

Scenes are chosen so the answer is known in closed form; gamma = 1, ambient = 0 and the feature
toggles isolate one term; the views (normals, diffuse, specular, shadow, ao, fog) read a term
back alone. Images are tiny and odd-sized so the centre pixel's ray is exactly the camera axis.
Normals are checked more precisely than 8 bits allow with a compute shader that calls the
library's getNormal at given points.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _util import Pinhole, unit

import sdfray as sr
from sdfray import codegen

F32 = np.float32
LSB = 1.0 / 255.0


def isolated(**toggles) -> sr.Shading:
    """Linear output, one ray per pixel (each pixel is the value at its centre's ray) and every
    feature off except those named."""
    kw = {name: False for name in sr.Shading.TOGGLES}
    kw.update(toggles)
    return sr.Shading(gamma=1.0, aa=1, **kw)


def value(img) -> np.ndarray:
    return img.astype(np.float64) / 255.0


def sphere_hits(cam: Pinhole, radius=1.0):
    """Ray/sphere (centre origin) intersections: hit mask and the points."""
    rd = cam.rays()
    b = rd @ cam.pos
    c = cam.pos @ cam.pos - radius * radius
    disc = b * b - c
    mask = disc > 0
    t = -b - np.sqrt(np.where(mask, disc, 0.0))
    return mask, cam.pos + rd * t[..., None], rd


# --------------------------------------------------------------------------------------------
# Normals: getNormal at given points, through a compute shader
# --------------------------------------------------------------------------------------------

NORMALS_MAIN = """
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };
layout(std430, binding = 1) writeonly buffer Normals { vec4 normals[]; };
uniform int u_count;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i < u_count) normals[i] = vec4(getNormal(points[i].xyz), 0.0);
}
"""


def gl_normals(ctx, tree: sr.SDF, points, eps=0.001) -> np.ndarray:
    """The library's getNormal(p) (central differences, six taps) at each point."""
    text = "#version 430\n"
    for name in ("conventions", "settings", "uniforms", "primitives", "operators", None, "march",
                 "shading"):
        text += (
            codegen.compile_sdf(tree).glsl if name is None else codegen.library_source(name)
        ) + "\n"
    prog = ctx.compute_shader(text + NORMALS_MAIN)
    pts = np.zeros((len(points), 4), F32)
    pts[:, :3] = points
    prog["u_count"].value = len(pts)
    prog["u_normalEps"].value = eps
    src, dst = ctx.buffer(pts.tobytes()), ctx.buffer(reserve=pts.nbytes)
    try:
        src.bind_to_storage_buffer(0)
        dst.bind_to_storage_buffer(1)
        prog.run((len(pts) + 63) // 64)
        ctx.memory_barrier()
        return np.frombuffer(dst.read(), F32).reshape(-1, 4)[:, :3].astype(np.float64)
    finally:
        src.release()
        dst.release()
        prog.release()


@pytest.mark.parametrize(
    ("radius", "centre", "scale"),
    [
        (1.0, (0.0, 0.0, 0.0), 1.0),
        (0.35, (1.0, -2.0, 0.5), 1.0),
        (0.5, (-0.5, 0.25, 2.0), 3.0),  # through translate and scale
    ],
)
def test_sphere_normals_are_radial_within_1e3(gl, radius, centre, scale):
    tree = sr.sphere(radius).scale(scale).translate(centre)
    rng = np.random.default_rng(3)
    dirs = unit(rng.normal(size=(2000, 3)))
    r = radius * scale
    # on the surface, and off it on both sides (the gradient is radial everywhere)
    offsets = np.concatenate([np.zeros(1000), rng.uniform(-0.5 * r, r, 1000)])
    pts = np.asarray(centre) + dirs * (r + offsets)[:, None]
    n = gl_normals(gl.ctx, tree, pts)
    err = np.linalg.norm(n - dirs, axis=1)
    assert err.max() < 1e-3, f"worst normal error {err.max():.2e}"


def test_normals_of_a_large_scene_match_a_small_one(gl):
    """Large scenes may get another form of getNormal (codegen's UNROLL_NORMALS): the same
    six taps, so the same normals."""
    far = [sr.sphere(0.1).translate(x=20.0 + i, y=5.0) for i in range(40)]
    large = sr.union(sr.sphere(1.0), *far)
    assert "#define UNROLL_NORMALS 0" in codegen.compile_sdf(large).glsl
    dirs = unit(np.random.default_rng(5).normal(size=(500, 3)))
    small_n = gl_normals(gl.ctx, sr.sphere(1.0), dirs)
    large_n = gl_normals(gl.ctx, large, dirs)
    # bit-equal on llvmpipe; a GPU driver may round length() differently in the two programs,
    # which the finite difference magnifies (3.7e-5 seen on an NVIDIA H200)
    assert np.abs(large_n - small_n).max() < 1e-4
    assert np.linalg.norm(large_n - dirs, axis=1).max() < 1e-3


def test_normal_eps_is_a_uniform_of_getnormal(gl):
    """A larger eps on a box edge averages the two faces: the normal tilts (the knob works)."""
    tree = sr.box(1.0)
    edge = [(0.5, 0.5 - 0.01, 0.0)]  # on the +x face, 0.01 below the top edge
    fine = gl_normals(gl.ctx, tree, edge, eps=0.001)[0]
    coarse = gl_normals(gl.ctx, tree, edge, eps=0.05)[0]
    np.testing.assert_allclose(fine, (1, 0, 0), atol=1e-6)
    assert coarse[1] > 0.2 and coarse[0] > 0.5


def test_normals_view_shows_n_half_plus_half(backend):
    cam = sr.Camera(position=(0, 0, 4), target=(0, 0, 0), fov=40)
    scene = sr.Scene(sr.sphere(1.0), camera=cam, lights=[], shading=isolated(), ambient=0.0)
    w = h = 65
    img = value(backend(scene, w, h, view="normals"))
    mask, hits, rd = sphere_hits(Pinhole(cam, w, h))
    inner = mask & (np.sum(hits * -rd, axis=-1) > 0.3)  # away from the silhouette
    expected = hits * 0.5 + 0.5
    assert np.abs(img[inner] - expected[inner]).max() <= 1.5 * LSB
    np.testing.assert_allclose(img[32, 32], (0.5, 0.5, 1.0), atol=LSB)  # facing the camera
    assert img[32, 50, 0] > 0.8 and img[32, 14, 0] < 0.2  # right side: +x is red
    assert img[14, 32, 1] > 0.8 and img[50, 32, 1] < 0.2  # top: +y is green


# --------------------------------------------------------------------------------------------
# Diffuse (Lambert)
# --------------------------------------------------------------------------------------------

ALBEDO = (0.5, 0.25, 0.75)


def lambert_scene(light, albedo=ALBEDO, **kw):
    return sr.Scene(
        sr.sphere(1.0).material(color=albedo, specular=0.0),
        camera=sr.Camera(position=(0, 0, 5), target=(0, 0, 0), fov=30),
        lights=[light],
        shading=isolated(diffuse=True, **kw),
        ambient=0.0,
    )


@pytest.mark.parametrize(
    "light",
    [
        sr.PointLight(position=(0, 0, 5), color=(1, 1, 1), intensity=0.8),
        sr.DirectionalLight(direction=(0, 0, -1), color=(1, 1, 1), intensity=0.8),
    ],
    ids=["point", "directional"],
)
def test_head_on_lambert_at_the_centre_is_albedo_times_intensity(backend, light):
    img = value(backend(lambert_scene(light), 33, 33))
    np.testing.assert_allclose(img[16, 16], np.multiply(ALBEDO, 0.8), atol=0.6 * LSB)


def test_head_on_lambert_with_shadows_and_specular_off_by_material(backend):
    """Shadows on: nothing occludes, so the centre is unchanged; light colour multiplies."""
    light = sr.PointLight(position=(0, 0, 5), color=(1.0, 0.5, 1.0), intensity=1.0)
    img = value(backend(lambert_scene(light, shadows=True), 33, 33))
    np.testing.assert_allclose(img[16, 16], np.multiply(ALBEDO, (1.0, 0.5, 1.0)), atol=0.6 * LSB)


def test_gamma_is_applied_last(backend):
    """With gamma 2.2 the head-on centre is (albedo * intensity) ** (1 / 2.2)."""
    scene = lambert_scene(sr.PointLight(position=(0, 0, 5), intensity=0.8))
    scene.shading.gamma = 2.2
    img = value(backend(scene, 33, 33))
    np.testing.assert_allclose(img[16, 16], np.multiply(ALBEDO, 0.8) ** (1 / 2.2), atol=0.6 * LSB)


def test_lambert_cosine_law(backend):
    """A light 60 degrees off the normal gives half the head-on brightness."""
    a = math.radians(60)
    light = sr.DirectionalLight(direction=(-math.sin(a), 0, -math.cos(a)), intensity=1.0)
    img = value(backend(lambert_scene(light, albedo=(0.8, 0.8, 0.8)), 33, 33))
    np.testing.assert_allclose(img[16, 16], (0.4, 0.4, 0.4), atol=0.6 * LSB)


def test_diffuse_view_is_max_n_dot_l_over_the_sphere(backend):
    cam = sr.Camera(position=(0, 0, 5), target=(0, 0, 0), fov=30)
    light_pos = np.array([4.0, 2.0, 3.0])
    scene = sr.Scene(
        sr.sphere(1.0),
        camera=cam,
        lights=[sr.PointLight(position=light_pos)],
        shading=isolated(diffuse=True),
        ambient=0.0,
    )
    w = h = 65
    img = value(backend(scene, w, h, view="diffuse"))[..., 0]
    mask, hits, rd = sphere_hits(Pinhole(cam, w, h))
    l = unit(light_pos - hits)
    expected = np.clip(np.sum(hits * l, axis=-1), 0, 1)
    inner = mask & (np.sum(hits * -rd, axis=-1) > 0.3)  # away from the silhouette
    assert np.abs(img[inner] - expected[inner]).max() <= 1.5 * LSB
    assert expected[inner].min() == 0.0 and expected[inner].max() > 0.95  # both ends seen


# --------------------------------------------------------------------------------------------
# Specular (Blinn-Phong)
# --------------------------------------------------------------------------------------------


def test_blinn_phong_peak_is_where_n_is_the_half_vector(backend):
    C = np.array([0.0, 0.0, 5.0])
    L = np.array([4.0, 3.0, 5.0])
    cam = sr.Camera(position=tuple(C), target=(0, 0, 0), fov=30)
    scene = sr.Scene(
        sr.sphere(1.0).material(color=(0.5, 0.5, 0.5), shininess=200, specular=1),
        camera=cam,
        lights=[sr.PointLight(position=tuple(L))],
        shading=isolated(specular=True),
        ambient=0.0,
    )
    w = h = 129
    img = backend(scene, w, h, view="specular")[..., 0]
    # the point of the unit sphere where n = normalize(l + v) (a fixed point; it converges)
    n = unit(C)
    for _ in range(100):
        n = unit(unit(L - n) + unit(C - n))
    pin = Pinhole(cam, w, h)
    col, row = pin.project(n)
    rows, cols = np.nonzero(img == img.max())
    assert img.max() >= 240
    assert np.hypot(cols.mean() - col, rows.mean() - row) <= 1.0, (cols, rows, col, row)
    # the test tells the half vector apart from its neighbours: n = l and n = v lie far away
    for other in (unit(L), unit(C)):
        oc, orow = pin.project(other)
        assert np.hypot(oc - col, orow - row) > 10


@pytest.mark.parametrize("shininess", [4.0, 32.0, 256.0])
def test_specular_view_is_the_blinn_phong_formula(backend, shininess):
    C, L = np.array([0.0, 1.0, 5.0]), np.array([-3.0, 4.0, 2.0])
    cam = sr.Camera(position=tuple(C), target=(0, 0, 0), fov=30)
    scene = sr.Scene(
        sr.sphere(1.0).material(shininess=shininess, specular=0.75),
        camera=cam,
        lights=[sr.PointLight(position=tuple(L))],
        shading=isolated(specular=True),
        ambient=0.0,
    )
    w = h = 65
    img = value(backend(scene, w, h, view="specular"))[..., 0]
    mask, hits, rd = sphere_hits(Pinhole(cam, w, h))
    half = unit(unit(L - hits) - rd)
    expected = 0.75 * np.maximum(np.sum(hits * half, axis=-1), 0.0) ** shininess
    inner = mask & (np.sum(hits * -rd, axis=-1) > 0.2)  # away from the silhouette
    assert np.abs(img[inner] - expected[inner]).max() <= 2.0 * LSB


def test_higher_shininess_gives_a_tighter_highlight(backend):
    def lit_area(shininess):
        scene = sr.Scene(
            sr.sphere(1.0).material(shininess=shininess, specular=1.0),
            camera=sr.Camera(position=(0, 0, 5), target=(0, 0, 0), fov=30),
            lights=[sr.PointLight(position=(2, 2, 5))],
            shading=isolated(specular=True),
            ambient=0.0,
        )
        return int((backend(scene, 65, 65, view="specular")[..., 0] > 128).sum())

    areas = [lit_area(s) for s in (8.0, 32.0, 128.0)]
    assert areas[0] > areas[1] > areas[2] > 0, areas


# --------------------------------------------------------------------------------------------
# Shadows
# --------------------------------------------------------------------------------------------

SHADOW_CAM = sr.Camera(position=(0, 6, 6), target=(0, 0, 0), fov=50)
OCCLUDER = sr.sphere(0.5).translate(y=1.5)


def shadow_scene(k=8.0, occluder=True, **toggles):
    sdf = sr.plane(y=0) | OCCLUDER if occluder else sr.plane(y=0)
    return sr.Scene(
        sdf,
        camera=SHADOW_CAM,
        lights=[sr.PointLight(position=(0, 5, 0), shadow_k=k)],
        shading=isolated(shadows=True, diffuse=True, **toggles),
        ambient=0.0,
    )


def test_a_point_under_an_occluder_is_in_shadow(backend):
    """The floor's origin lies right under the sphere (and is the centre pixel)."""
    c = 64
    shadowed = backend(shadow_scene(), 129, 129, view="shadow")
    open_floor = backend(shadow_scene(occluder=False), 129, 129, view="shadow")
    assert shadowed[c, c, 0] <= 3
    assert open_floor[c, c, 0] == 255
    assert shadowed[c, 120, 0] == 255  # far from the occluder: lit
    lit = backend(shadow_scene(), 129, 129)
    lit_open = backend(shadow_scene(occluder=False), 129, 129)
    assert lit[c, c, 0] <= 1 and lit_open[c, c, 0] > 100  # the beauty image agrees


def test_hard_shadow_is_all_or_nothing(backend):
    img = backend(shadow_scene(hard_shadows=True), 129, 129, view="shadow")
    assert set(np.unique(img)) == {0, 255}
    assert img[64, 64, 0] == 0


def penumbra_width(img) -> int:
    """Pixels of the centre row, right of the centre, partly shadowed (0.1 < s < 0.9)."""
    row = value(img[64, 64:, 0])
    return int(((row > 0.1) & (row < 0.9)).sum())


def test_shadow_softens_as_k_falls(backend):
    widths = [
        penumbra_width(backend(shadow_scene(k), 129, 129, view="shadow")) for k in (32.0, 8.0, 2.0)
    ]
    assert widths[0] < widths[1] < widths[2], widths
    assert widths[2] > 4 * widths[1]
    # k is a per-light uniform: shading.shadow_k applies when the light has none
    scene = shadow_scene(None)
    scene.shading.shadow_k = 2.0
    assert penumbra_width(backend(scene, 129, 129, view="shadow")) == widths[2]


# --------------------------------------------------------------------------------------------
# Ambient occlusion
# --------------------------------------------------------------------------------------------


def ao_of_gap(w):
    """The chapter's AO for a point whose neighbour plane is w away, at right angles."""
    occ = sum((h - np.minimum(h, w)) * 0.95**i for i, h in enumerate(0.01 + 0.12 * np.arange(5)))
    return np.clip(1.0 - 3.0 * occ, 0.0, 1.0)


def corner_scene():
    """Floor y = 0 meeting a wall x = -1, AO alone."""
    return sr.Scene(
        sr.plane(y=0) | sr.plane(x=-1),
        camera=sr.Camera(position=(2, 2.5, 3), target=(-0.5, 0, 0), fov=50),
        lights=[],
        shading=isolated(ao=True),
        ambient=0.0,
    )


def test_ao_is_lower_in_a_concave_corner_than_on_an_open_plane(backend):
    """Along the floor, AO follows the chapter's sum with d = min(h, distance to the wall); far
    from the wall it is 1."""
    scene = corner_scene()
    w = h = 129
    img = value(backend(scene, w, h, view="ao"))[..., 0]
    pin = Pinhole(scene.camera, w, h)
    rd = pin.rays()
    with np.errstate(divide="ignore", invalid="ignore"):
        t_floor = np.where(rd[..., 1] < 0, -pin.pos[1] / rd[..., 1], np.inf)
        t_wall = np.where(rd[..., 0] < 0, (-1.0 - pin.pos[0]) / rd[..., 0], np.inf)
    t = np.minimum(t_floor, t_wall)
    hit = pin.pos + rd * t[..., None]
    gap = np.where(t_floor < t_wall, hit[..., 0] + 1.0, hit[..., 1])  # to the other plane
    ok = np.isfinite(t) & (t < 50) & (gap > 0.01)
    expected = ao_of_gap(gap)
    assert np.abs(img[ok] - expected[ok]).max() <= 0.02
    # the claim itself, at two points of the floor: 0.3 from the wall and 1.5 from it
    (cc, cr), (oc, orow) = pin.pixel((-0.7, 0.0, 0.0)), pin.pixel((0.5, 0.0, 0.5))
    corner, open_ = img[cr, cc], img[orow, oc]
    assert abs(gap[cr, cc] - 0.3) < 0.05
    assert corner < 0.6 and open_ == 1.0


def test_ao_strength_is_a_uniform(backend):
    base = corner_scene()
    strong = backend(base, 33, 33, view="ao").astype(int)
    base.shading.ao_strength = 1.0
    weak = backend(base, 33, 33, view="ao").astype(int)
    assert (weak >= strong).all() and (weak > strong).sum() > 20


# --------------------------------------------------------------------------------------------
# Fog
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("density", "distance"), [(0.05, 4.0), (0.2, 3.0), (0.5, 7.5)])
def test_fog_fraction_for_a_plane_at_known_distance(backend, density, distance):
    """A wall at z = -distance seen from the origin: fog = 1 - exp(-rho * t) per pixel, with
    t = distance / cos(angle to the axis); a black wall in linear output shows fogColor * fog."""
    cam = sr.Camera(position=(0, 0, 0), target=(0, 0, -1), fov=60)
    wall = sr.plane(normal=(0, 0, 1), offset=-distance).material(color=(0, 0, 0), specular=0)
    fog_color = (1.0, 0.5, 0.25)
    scene = sr.Scene(
        wall,
        camera=cam,
        lights=[],
        fog=sr.Fog(density=density, color=fog_color),
        shading=isolated(fog=True),
        ambient=0.0,
    )
    w, h = 33, 21
    t = distance / (Pinhole(cam, w, h).rays() @ np.array([0.0, 0.0, -1.0]))
    expected = 1.0 - np.exp(-density * t)
    fog_view = value(backend(scene, w, h, view="fog"))
    beauty = value(backend(scene, w, h))
    assert fog_view[10, 16, 0] == pytest.approx(1.0 - math.exp(-density * distance), abs=0.6 * LSB)
    assert np.abs(fog_view[..., 0] - expected).max() <= 0.6 * LSB
    assert np.abs(beauty - expected[..., None] * fog_color).max() <= 0.6 * LSB
    scene.shading.fog = False
    assert backend(scene, w, h).max() == 0  # fog off: the black wall alone


def test_depth_view_for_a_plane_at_known_distance(backend):
    cam = sr.Camera(position=(0, 0, 0), target=(0, 0, -1), fov=60)
    scene = sr.Scene(
        sr.plane(normal=(0, 0, 1), offset=-5.0), camera=cam, lights=[], shading=isolated()
    )
    scene.shading.depth_max = 10.0
    assert value(backend(scene, 33, 21, view="depth"))[10, 16, 0] == pytest.approx(0.5, abs=LSB)


# --------------------------------------------------------------------------------------------
# Coordinates: right-handed, +y up; a camera on +z sees +x on the right, +y at the top
# --------------------------------------------------------------------------------------------


def test_camera_on_plus_z_sees_plus_x_right_and_plus_y_up(backend):
    red = sr.sphere(0.4).translate(x=1.5).material(color=(1, 0, 0))
    green = sr.sphere(0.4).translate(y=1.0).material(color=(0, 1, 0))
    blue = sr.sphere(0.4).translate(z=1.5).material(color=(0, 0, 1))  # toward the camera
    cam = sr.Camera(position=(0, 0, 6), target=(0, 0, 0), fov=45)
    scene = sr.Scene(
        red | green | blue,
        camera=cam,
        lights=[],
        shading=isolated(),
        ambient=1.0,
        background=(0, 0, 0),
    )
    w, h = 96, 64
    img = backend(scene, w, h)
    assert img.shape == (h, w, 3) and img.dtype == np.uint8

    def centroid(channel):
        rows, cols = np.nonzero((img[..., channel] > 200) & (img.sum(axis=-1) < 300))
        return cols.mean(), rows.mean()

    pin = Pinhole(cam, w, h)
    for channel, centre in ((0, (1.5, 0, 0)), (1, (0, 1.0, 0)), (2, (0, 0, 1.5))):
        col, row = centroid(channel)
        ec, er = pin.project(centre)
        assert abs(col - ec) < 1.0 and abs(row - er) < 1.0, (channel, col, row, ec, er)
    rc, rr = centroid(0)
    gc, gr = centroid(1)
    assert rc > w / 2 + 10 and abs(rr - (h - 1) / 2) < 1  # +x: right of centre
    assert gr < h / 2 - 10 and abs(gc - (w - 1) / 2) < 1  # +y: above centre (row 0 = top)
