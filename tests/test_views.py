"""Each view mode shows one technique alone, with a known answer (views.glsl), and the feature
toggles change only what they should. Small images; everything on the shared GL context."""

from __future__ import annotations

import math

import numpy as np
import pytest
from _util import Pinhole

import sdfray as sr
from sdfray.default_scene import default_scene
from sdfray.scene.settings import VIEWS

W, H = 96, 64


def render(gl, scene, view="beauty", size=(W, H)):
    return np.array(gl.render(scene, size[0], size[1], view=view), dtype=np.int32)


def lone_sphere(**shading):
    return sr.Scene(
        sr.sphere(1.0),
        camera=sr.Camera(position=(0, 0, 4), target=(0, 0, 0), fov=40),
        lights=[sr.PointLight(position=(0, 0, 5))],
        shading=sr.Shading(**shading),
    )


# ---- normals ---------------------------------------------------------------------------------


def test_normals_view_of_a_sphere(gl):
    h = w = 97  # odd: the centre pixel looks straight at it
    img = render(gl, lone_sphere(), "normals", (w, h))
    c = h // 2
    assert np.abs(img[c, c] - [127.5, 127.5, 255]).max() <= 2.0, img[c, c]
    row = img[c]
    hit = np.nonzero(row.sum(1) > 0)[0]
    left, right = hit[0], hit[-1]
    col = img[:, c]
    hit_col = np.nonzero(col.sum(1) > 0)[0]
    top, bottom = hit_col[0], hit_col[-1]
    # right edge: n ~ +x, reddish; left edge ~ -x; top ~ +y, greenish; bottom ~ -y
    assert img[c, right, 0] > 220 and img[c, right, 1] < 150, img[c, right]
    assert img[c, left, 0] < 35, img[c, left]
    assert img[top, c, 1] > 220 and img[top, c, 0] < 150, img[top, c]
    assert img[bottom, c, 1] < 35, img[bottom, c]
    assert img[0, 0].tolist() == [0, 0, 0]  # a miss shows black


def test_normals_view_of_a_floor_is_plus_y(gl):
    scene = sr.Scene(sr.plane(y=0), camera=sr.Camera(position=(0, 2, 4), target=(0, 0, 0)))
    img = render(gl, scene, "normals")
    assert np.abs(img[-1] - [127.5, 255, 127.5]).max() <= 1.0


# ---- shadow ----------------------------------------------------------------------------------


def occluder_scene(**shading):
    """A ball floating above the origin of a floor, a light straight above it."""
    return sr.Scene(
        sr.plane(y=0) | sr.sphere(0.5).translate(y=1.5),
        camera=sr.Camera(position=(0, 1, 6), target=(0, 0, 0), fov=40),
        lights=[sr.PointLight(position=(0, 6, 0))],
        shading=sr.Shading(**shading),
    )


@pytest.mark.parametrize("hard", [False, True])
def test_shadow_view_is_one_where_lit_and_lower_under_an_occluder(gl, hard):
    scene = occluder_scene(hard_shadows=hard)
    img = render(gl, scene, "shadow")
    assert np.all(img[:, :, 0] == img[:, :, 1]) and np.all(img[:, :, 1] == img[:, :, 2])
    under = Pinhole(scene.camera, W, H).pixel((0, 0, 0))
    assert img[under[1], under[0], 0] < 40, img[under[1], under[0]]
    # the floor in the near corners is far from the ball's shadow: exactly 1
    for col in (0, W - 1):
        assert img[H - 1, col, 0] == 255
    # turned off, the shadow view is 1 on every hit
    off = render(gl, occluder_scene(shadows=False), "shadow")
    hits = render(gl, scene, "depth")[:, :, 0] < 255
    assert np.all(off[hits] == 255)


def test_soft_shadow_edge_is_wider_for_small_k(gl):
    def grey_levels(k):
        img = render(gl, occluder_scene(shadow_k=k), "shadow")[:, :, 0]
        return int(np.sum((img > 10) & (img < 245)))

    assert grey_levels(2.0) > grey_levels(32.0) > 0


# ---- ambient occlusion -----------------------------------------------------------------------


def corner_scene(**shading):
    """A floor meeting a wall at z = -1: an inner corner along the x axis."""
    shape = sr.plane(y=0) | sr.plane((0, 0, 1), -1.0)
    return sr.Scene(
        shape,
        camera=sr.Camera(position=(0, 2, 4), target=(0, 0, -1), fov=45),
        shading=sr.Shading.chapter(**shading),  # the chapter's AO: its reach and darkness
    )


def test_ao_view_is_one_on_an_open_plane_and_lower_in_a_corner(gl):
    scene = corner_scene()
    img = render(gl, scene, "ao")
    assert np.all(img[:, :, 0] == img[:, :, 2])
    # the floor near the camera is farther than the AO reach (0.49) from the wall: exactly 1
    assert np.all(img[-3:, :, 0] == 255)
    col, row = Pinhole(scene.camera, W, H).pixel((0.0, 0.02, -0.98))
    assert img[row, col, 0] < 100, img[row - 2 : row + 3, col, 0]
    off = render(gl, corner_scene(ao=False), "ao")
    assert np.all(off == 255)


# ---- fog -------------------------------------------------------------------------------------


def wall_scene(distance, density, **shading):
    """A wall facing the camera at `distance` along -z."""
    return sr.Scene(
        sr.plane((0, 0, 1), -distance),
        camera=sr.Camera(position=(0, 0, 0), target=(0, 0, -1), fov=50),
        fog=sr.Fog(density=density),
        shading=sr.Shading(**shading),
    )


def test_fog_view_matches_exponential_falloff(gl):
    d, rho = 5.0, 0.1
    scene = wall_scene(d, rho)
    img = render(gl, scene, "fog")
    for col, row in ((W // 2, H // 2), (0, 0), (W - 1, H // 3)):
        rd = Pinhole(scene.camera, W, H).rays()[row, col]
        t = d / -rd[2]  # distance along the ray to the wall
        expected = (1.0 - math.exp(-rho * t)) * 255.0
        assert abs(img[row, col, 0] - expected) <= 1.0, (col, row, img[row, col], expected)
    assert img[0, 0, 0] > img[H // 2, W // 2, 0]  # corners are farther away: more fog
    off = render(gl, wall_scene(d, rho, fog=False), "fog")
    assert np.all(off == 0)


def test_fog_off_with_zero_density_changes_no_pixel(gl):
    scene = default_scene()
    scene.fog.density = 0.0
    on = render(gl, scene, "beauty")
    scene.shading.fog = False
    off = render(gl, scene, "beauty")
    assert np.array_equal(on, off)


# ---- depth -----------------------------------------------------------------------------------


def test_depth_view_is_monotonic_along_a_floor_and_exact_on_a_wall(gl):
    scene = sr.Scene(
        sr.plane(y=0),
        camera=sr.Camera(position=(0, 1.5, 0), target=(0, 0, -4)),
        shading=sr.Shading(depth_max=60.0),
    )
    img = render(gl, scene, "depth")[:, :, 0]
    column = img[::-1, W // 2]  # bottom (near) to top (far)
    hit = column < 255
    first_miss = np.argmin(hit) if not hit.all() else len(column)
    near_to_far = column[:first_miss]
    assert len(near_to_far) > H // 3
    assert np.all(np.diff(near_to_far) >= 0) and near_to_far[-1] > near_to_far[0]
    wall = wall_scene(5.0, 0.0, depth_max=10.0)
    centre = render(gl, wall, "depth", (97, 65))[32, 48, 0]
    assert abs(centre - 127.5) <= 1.0


# ---- steps -----------------------------------------------------------------------------------


def test_steps_view_is_hotter_near_silhouettes(gl):
    h = w = 97
    scene = lone_sphere()
    img = render(gl, scene, "steps", (w, h))
    normals = render(gl, scene, "normals", (w, h))
    c = h // 2
    hit = np.nonzero(normals[c].sum(1) > 0)[0]
    centre = img[c, c, 0]  # red grows with the step count
    edge = max(img[c, hit[0], 0], img[c, hit[-1], 0])
    assert edge > centre + 40, (centre, edge)


# ---- material --------------------------------------------------------------------------------


def test_material_view_tells_materials_apart(gl):
    left = sr.sphere(0.8).translate(x=-1.2).material(color="#ff0000")
    right = sr.sphere(0.8).translate(x=1.2).material(color="#0000ff")
    scene = sr.Scene(left | right, camera=sr.Camera(position=(0, 0, 5), target=(0, 0, 0)))
    img = render(gl, scene, "material")
    pin = Pinhole(scene.camera, W, H)
    (ca, ra), (cb, rb) = pin.pixel((-1.2, 0, 0.79)), pin.pixel((1.2, 0, 0.79))
    a, b = img[ra, ca], img[rb, cb]
    assert np.abs(a - b).max() > 40
    assert img[0, 0].tolist() == [0, 0, 0]


# ---- diffuse and specular --------------------------------------------------------------------


def test_diffuse_and_specular_views_peak_at_one_head_on(gl):
    # light and camera on +z: at the sphere's centre n = l = h, so both terms are exactly 1
    scene = sr.Scene(
        sr.sphere(1.0).material(color="#808080", specular=1.0, shininess=32),
        camera=sr.Camera(position=(0, 0, 4), target=(0, 0, 0), fov=40),
        lights=[sr.PointLight(position=(0, 0, 50))],
    )
    for view in ("diffuse", "specular"):
        img = render(gl, scene, view, (97, 97))
        assert img[48, 48].min() >= 253, (view, img[48, 48])
    # the specular falls off much faster than the cosine away from the centre
    dif = render(gl, scene, "diffuse", (97, 97))[48, 48 + 20, 0]
    spe = render(gl, scene, "specular", (97, 97))[48, 48 + 20, 0]
    assert spe < dif - 50


# ---- toggles change only what they should ------------------------------------------------------

UNAFFECTED = {  # toggle -> views that must not change when it flips
    "diffuse": ("specular", "shadow", "ao", "fog", "normals", "depth", "material"),
    "specular": ("diffuse", "shadow", "ao", "fog", "normals", "depth", "material"),
    "shadows": ("diffuse", "specular", "ao", "fog", "normals", "depth", "material"),
    "hard_shadows": ("diffuse", "specular", "ao", "fog", "normals", "depth", "material"),
    "ao": ("diffuse", "specular", "shadow", "fog", "normals", "depth", "material"),
    "fog": ("diffuse", "specular", "shadow", "ao", "normals", "depth", "material", "steps"),
}


@pytest.fixture(scope="module")
def still_life_views(gl_renderer):
    scene = default_scene()
    return scene, {v: render(gl_renderer, scene, v) for v in VIEWS}


@pytest.mark.parametrize("toggle", list(UNAFFECTED))
def test_toggle_changes_only_its_own_views(gl, still_life_views, toggle):
    scene, base = still_life_views
    flipped = default_scene()
    setattr(flipped.shading, toggle, not getattr(flipped.shading, toggle))
    assert not np.array_equal(render(gl, flipped, "beauty"), base["beauty"])
    for view in UNAFFECTED[toggle]:
        assert np.array_equal(render(gl, flipped, view), base[view]), view


def test_turning_shadows_off_never_darkens_a_pixel(gl):
    # pixel by pixel: the outlier pass picks its pixels from each picture's neighbourhoods,
    # so a pixel may take 16 samples in one picture and its own few in the other
    pictures = {}
    for shadows in (True, False):
        scene = default_scene()
        scene.shading.shadows, scene.shading.aa_outliers = shadows, False
        pictures[shadows] = render(gl, scene, "beauty")
    lit, shadowed = pictures[False], pictures[True]
    assert np.all(lit >= shadowed)
    assert np.any(lit > shadowed + 10)


# ---- views and toggles are uniforms: switching never recompiles ---------------------------------


def test_switching_views_and_toggles_reuses_the_compiled_program(gl):
    scene = default_scene()
    gl.render(scene, 32, 24)
    count = gl.compile_count
    for view in VIEWS:
        gl.render(scene, 32, 24, view=view)
    for toggle in UNAFFECTED:
        setattr(scene.shading, toggle, not getattr(scene.shading, toggle))
        gl.render(scene, 32, 24)
    scene.set("lights[0].position", "1,5,2")
    scene.set("fog.density", "0.2")
    gl.render(scene, 40, 30, view="fog")
    assert gl.compile_count == count
