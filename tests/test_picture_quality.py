"""Picture quality: what the library's techniques beside the chapter's fix, each checked against a
known answer. A long shadow reaches the floor position the geometry predicts; the horizon is a
straight row; '#cc8040' lit fully displays as (204, 128, 64); the default scene has no
isolated speckle pixels; anti-aliasing lowers the error at edges; the cone AO, the improved
soft shadow, tetrahedral normals and the output curves have their closed-form values; and every
new GLSL function agrees with its NumPy twin, called at the same inputs through a compute
shader. Shading.chapter() keeps the chapter's code one preset away (checked here where its
answer differs).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from _util import Pinhole, one_line_error, psnr, run_cli

import sdfray as sr
from sdfray import codegen
from sdfray.library import antialias as A
from sdfray.library import evaluate
from sdfray.library import march as M
from sdfray.library import shading as S
from sdfray.render.image import read_png, speckle_count, speckle_mask
from sdfray.scene.color import parse_color
from sdfray.scene.scene import PRESETS

F32 = np.float32


# ---- the long shadow: a 6-unit post's shadow reaches where the geometry puts it ---------------

POST_HEIGHT = 6.0
SUN_SLOPE = 0.5  # tan(elevation): the shadow is POST_HEIGHT / SUN_SLOPE = 12 units long


def post_scene(**shading):
    """A thin 6-unit post at the origin on a floor, the sun low in -x, seen from straight above
    the shadow's line (+x)."""
    post = sr.box((0.3, POST_HEIGHT, 0.3)).translate(y=POST_HEIGHT / 2)
    sun = (1.0, -SUN_SLOPE, 0.0)  # the direction the light travels
    return sr.Scene(
        post | sr.plane(y=0),
        camera=sr.Camera(position=(7.0, 40.0, 0.001), target=(7.0, 0.0, 0.0), fov=24),
        # a sun small enough for the post to hide all of it 12 units away: its angular radius
        # 1/k is well under the post's half-width seen from there (0.15 / 12.5)
        lights=[sr.DirectionalLight(direction=sun, shadow_k=256)],
        fog=sr.Fog(density=0.0),
        shading=sr.Shading(**shading) if "preset" not in shading else shading["preset"],
    )


def shadow_along_the_line(gl, scene, xs):
    w, h = 240, 160
    img = gl.render(scene, w, h, view="shadow")[:, :, 0]
    cam = Pinhole(scene.camera, w, h)
    return [int(img[cam.pixel((x, 0.0, 0.0))[::-1]]) for x in xs]


def test_a_long_shadow_reaches_the_floor_where_the_geometry_puts_it(gl):
    end = POST_HEIGHT / SUN_SLOPE  # 12: where the top of the post's shadow lands
    inside = shadow_along_the_line(gl, post_scene(), [1.0, 4.0, 8.0, end - 1.0])
    beyond = shadow_along_the_line(gl, post_scene(), [end + 1.0, end + 2.0])
    assert all(v < 40 for v in inside), inside
    assert all(v > 215 for v in beyond), beyond


def test_the_chapters_fixed_step_clamp_ends_the_shadow_short(gl):
    """64 steps of at most 0.1 travel 6.4 units: from x = 8 the post is 8.9 units away along
    the ray, so the chapter's march never reaches it (the reason shadow_step_growth exists)."""
    near, far = shadow_along_the_line(gl, post_scene(preset=sr.Shading.chapter()), [4.0, 8.0])
    assert near < 40 and far > 215, (near, far)


# ---- the horizon: a straight row -----------------------------------------------------------


def test_the_horizon_is_straight_within_one_pixel(gl):
    """An endless floor seen with a wide lens: the last row of floor in each column. A cut at a
    distance along each ray (the old march) bends it by several pixels at this size; the far
    plane keeps it straight."""
    scene = sr.Scene(
        sr.plane(y=0),
        camera=sr.Camera(position=(0, 2.0, 0), target=(0, 1.0, -10), fov=70),
        shading=sr.Shading(aa=1),
    )
    img = gl.render(scene, 320, 180, view="material")
    hit = img.max(axis=-1) > 0
    top = hit.argmax(axis=0)  # first floor row from the top, per column
    assert hit.any(axis=0).all()
    assert top.max() - top.min() <= 1, (top.min(), top.max())


def test_the_background_shows_where_nothing_is_hit(gl):
    scene = sr.Scene(sr.sphere(0.5), background="#203040", fog=sr.Fog(density=0.05),
                     shading=sr.Shading(aa=1))
    img = gl.render(scene, 64, 36)
    assert tuple(img[0, 0]) == (0x20, 0x30, 0x40)


# ---- colour: exact sRGB out, tone mapping ----------------------------------------------------


def lit_plate(color, intensity=1.0, **shading):
    """A wall facing the camera, lit head-on by a sun of `intensity`: its colour times the
    intensity exactly (no ambient, specular, shadows, AO or fog)."""
    return sr.Scene(
        sr.plane((0, 0, 1), -3.0).material(color=color, specular=0.0),
        camera=sr.Camera(position=(0, 0, 0), target=(0, 0, -1), fov=30),
        lights=[sr.DirectionalLight(direction=(0, 0, -1), intensity=intensity)],
        ambient=0.0,
        shading=sr.Shading(ao=False, shadows=False, fog=False, **shading),
    )


def test_cc8040_fully_lit_displays_as_204_128_64(backend):
    img = backend(lit_plate("#cc8040"), 33, 17)
    assert tuple(int(c) for c in img[8, 16]) == (204, 128, 64)


def test_the_chapters_pow_curve_is_one_preset_away(backend):
    img = backend(lit_plate("#cc8040", **PRESETS["chapter"]), 33, 17)
    want = [round(255 * c ** (1 / 2.2)) for c in parse_color("#cc8040", "c")]
    assert [int(c) for c in img[8, 16]] == want == [203, 127, 66]


@pytest.mark.parametrize("tone_map, want", [(0, 1.0), (1, 0.75), (2, 22.68 / 23.78)])
def test_tone_mapping_of_a_light_of_intensity_3(backend, tone_map, want):
    """White lit by intensity 3: clipped to 1 (none), 3/(1+3) (Reinhard), and Narkowicz's ACES
    fit c(2.51c+0.03)/(c(2.43c+0.59)+0.14) = 22.68/23.78."""
    img = backend(lit_plate((1.0, 1.0, 1.0), intensity=3.0, tone_map=tone_map, srgb=False,
                            gamma=1.0), 33, 17)  # fmt: skip
    assert abs(img[8, 16, 0] / 255.0 - want) <= 1.0 / 255.0, img[8, 16]


def test_linear_to_srgb_inverts_the_hex_decoding_for_every_level():
    levels = np.arange(256)
    lin = np.array([parse_color(f"#{v:02x}{v:02x}{v:02x}", "c")[0] for v in levels], F32)
    back = np.rint(S.linearToSrgb(lin) * 255.0).astype(int)
    assert (back == levels).all()


def test_tone_map_setting_is_validated():
    with pytest.raises(sr.SceneError, match="tone_map"):
        sr.Shading(tone_map=3).validate()
    with pytest.raises(sr.SceneError, match="aa"):
        sr.Shading(aa=0).validate()


# ---- speckle ---------------------------------------------------------------------------------


def test_speckle_mask_counts_isolated_pixels_only():
    img = np.full((9, 9, 3), 100, np.uint8)
    assert speckle_count(img) == 0
    img[4, 4] = 200  # a dot
    img[1, 1:8] = 180  # a line: its pixels have neighbours like them
    mask = speckle_mask(img)
    assert mask[4, 4] and mask.sum() == 1
    ramp = np.tile(np.arange(0, 9 * 40, 40, dtype=np.uint8)[None, :, None], (9, 1, 3))
    assert speckle_count(ramp) == 0  # a steep ramp: each column has like neighbours above, below


def test_speckle_with_a_reference_skips_edges():
    """Along an anti-aliased high-contrast edge each pixel differs from all its neighbours;
    a reference picture that is not smooth there says it is an edge, not a speckle."""
    img = np.zeros((5, 12, 3), np.uint8)
    img[:, 6:] = 255
    img[2, 5] = 128  # an edge pixel between two sides, differing from every neighbour
    img[1, 5], img[3, 5] = 40, 220
    assert speckle_mask(img)[2, 5]
    assert not speckle_mask(img, reference=img)[2, 5]


def test_speckle_with_a_reference_skips_the_scenes_own_dots():
    """A dot the reference has too, at a contrast below its 2 * threshold smoothness bound (a
    sphere as wide as a pixel), is the scene's detail, not a speckle; the same dot missing
    from the reference is one."""
    img = np.full((9, 9, 3), 100, np.uint8)
    img[4, 4] = 140
    assert speckle_mask(img)[4, 4]
    assert not speckle_mask(img, reference=img)[4, 4]
    assert speckle_mask(img, reference=np.full_like(img, 100))[4, 4]


def test_the_default_scene_has_no_speckle(gl):
    """The default scene with default settings: no isolated pixels where a 16-sample render
    is smooth (the target, measured at 1280x720 in benchmarks/techniques.py, is the same)."""
    from sdfray.default_scene import default_scene

    w, h = 640, 360
    img = default_scene().render(w, h)
    ref_scene = default_scene()
    ref_scene.shading.aa, ref_scene.shading.aa_edges = 4, False
    ref = ref_scene.render(w, h)
    assert speckle_count(img, reference=ref) == 0


def test_the_chapters_soft_shadow_speckles_in_contact_shadows(gl):
    """The cause the preset keeps: the k*h/t loop stops at h < 0.001 with res = k*h/t > 0, and
    where the 0.02 minimum step lands decides that h, so dots of light scatter through a contact
    shadow (the output curve lifts a few 1/255 into visible dots); softShadowImproved returns 0
    at a hit and has none."""
    scene = sr.Scene(
        sr.sphere(1.0).translate(y=1.0) | sr.plane(y=0),
        camera=sr.Camera(position=(0, 2.2, 7), target=(0, 0.8, 0), fov=40),
        lights=[sr.PointLight(position=(3, 5, 4))],
    )
    scene.shading.aa_outliers = False   # the shadow's dots, not what more samples make of them
    counts = {}
    for improved in (False, True):
        scene.shading.improved_shadows = improved
        scene.shading.aa, scene.shading.aa_edges = 4, False
        ref = gl.render(scene, 640, 360)
        scene.shading.aa, scene.shading.aa_edges = 2, True
        counts[improved] = speckle_count(gl.render(scene, 640, 360), reference=ref)
    assert counts[True] == 0 and counts[False] > 0, counts


# ---- anti-aliasing ---------------------------------------------------------------------------


def disc_scene(**shading):
    return sr.Scene(
        sr.sphere(1.0).material(color="#e0e0e0", specular=0.0),
        camera=sr.Camera(position=(0, 0, 4), target=(0, 0, 0), fov=40),
        lights=[sr.DirectionalLight(direction=(0, 0, -1))],
        background="#101010", ambient=0.0,
        shading=sr.Shading(shadows=False, ao=False, fog=False, **shading),
    )


def test_anti_aliasing_lowers_the_error_at_edges(gl):
    """Against an 8x box-filtered render, the silhouette pixels' error falls with more
    samples, and refining edges only matches refining every pixel."""
    w, h, k = 80, 45, 8
    big = gl.render(disc_scene(aa=1), w * k, h * k).astype(np.float64)
    truth = big.reshape(h, k, w, k, 3).mean(axis=(1, 3))
    edge = np.abs(truth - truth.mean(axis=-1, keepdims=True)).max(-1) >= 0  # every pixel...
    one = gl.render(disc_scene(aa=1), w, h).astype(np.float64)
    edge = np.abs(one - truth).max(-1) > 8  # ...where one ray per pixel is visibly off
    assert edge.sum() > 50
    err = {n: np.sqrt(np.mean((gl.render(disc_scene(aa=n), w, h)[edge] - truth[edge]) ** 2))
           for n in (1, 2, 4)}  # fmt: skip
    assert err[4] < err[2] < 0.6 * err[1], err
    full = gl.render(disc_scene(aa=4, aa_edges=False), w, h)
    assert psnr(gl.render(disc_scene(aa=4), w, h), full) > 40


def test_only_the_beauty_view_is_anti_aliased(gl):
    depth = [gl.render(disc_scene(aa=n), 48, 27, view="depth") for n in (1, 4)]
    np.testing.assert_array_equal(depth[0], depth[1])


@pytest.mark.parametrize("n", [2, 3, 4])
def test_sample_offsets_are_n_rooks_inside_the_pixel(n):
    off = np.array([A.aaOffset(i, j, n) for j in range(n) for i in range(n)])
    assert (np.abs(off) < 0.5).all()
    cells = np.floor((off + 0.5) * n).astype(int)  # each column and row of the sub-grid once
    assert sorted(cells[:, 0]) == sorted(cells[:, 1]) == sorted(list(range(n)) * n)
    sub = np.floor((off + 0.5) * n * n).astype(int)
    assert len(set(sub[:, 0])) == len(set(sub[:, 1])) == n * n


# ---- closed forms of the new techniques --------------------------------------------------------


def globals_of(scene, **settings):
    g = evaluate.scene_globals(scene, width=64, height=36)
    for k, v in settings.items():
        setattr(g, k, v)
    return g


def test_cone_ao_is_one_on_an_open_plane_and_about_half_at_a_wall():
    scene = sr.Scene(sr.plane(y=0) | sr.plane((0, 0, 1), -1.0))
    g = globals_of(scene)
    up = np.array([[0.0, 1.0, 0.0]], F32)
    open_ = S.ambientOcclusionCone(g, np.array([[0.0, 0.0, 2.0]], F32), up)
    corner = S.ambientOcclusionCone(g, np.array([[0.0, 0.0, -0.98]], F32), up)
    assert open_[0] == pytest.approx(1.0, abs=1e-6)
    # the wall hides half the hemisphere; the cosine-weighted share hidden is near 1/2
    assert 0.3 < corner[0] < 0.7, corner


def test_improved_shadow_is_one_in_the_open_and_zero_under_an_occluder():
    scene = sr.Scene(sr.plane(y=0) | sr.sphere(0.5).translate(y=1.5))
    g = globals_of(scene)
    up = np.array([[0.0, 1.0, 0.0]], F32)
    ro = np.array([[0.0, 0.002, 0.0], [3.0, 0.002, 0.0]], F32)
    got = S.softShadowImproved(g, ro, np.repeat(up, 2, axis=0), F32(0.02), F32(20.0), F32(8.0))
    assert got[0] == 0.0 and got[1] == 1.0


def test_improved_shadow_does_not_shadow_a_ray_leaving_a_plane_straight_up():
    """h = ph + s at every step (the spheres touch behind the previous sample): the circle is
    not between the samples, so it must not count (iq's y = h^2/(2 ph) gives d = 0 there)."""
    g = globals_of(sr.Scene(sr.plane(y=0)))
    ro = np.array([[0.0, 0.002, 0.0]], F32)
    up = np.array([[0.0, 1.0, 0.0]], F32)
    assert S.softShadowImproved(g, ro, up, F32(0.02), F32(20.0), F32(16.0))[0] == 1.0


def test_two_sided_shadow_matches_a_disc_light_across_a_slab_edge():
    """A sun of angular radius 0.05 overhead, and a slab (heights 2 to 2.5) whose edge runs along
    z above x = 0. At floor point x the edge that bounds the sky is the slab's top corner outside
    (x > 0) and its bottom corner inside: the light's centre lies sigma = atan(x / 2.5) or
    atan(x / 2) from it, and the visible fraction of the sun's disc is the area beyond a chord,
    discVisible(sigma / 0.05). The two-sided shadow with k = 1 / 0.05 follows it through the
    whole penumbra; the one-sided improved shadow ends the penumbra at the edge, where half
    the sun is still seen."""
    slab = sr.box((20.0, 0.5, 20.0)).translate(x=-10.0, y=2.25)
    g = globals_of(sr.Scene(slab | sr.plane(y=0)))
    xs = np.linspace(-0.3, 0.3, 25)
    sigma = np.where(xs > 0, np.arctan(xs / 2.5), np.arctan(xs / 2.0))
    c = np.clip(sigma / 0.05, -1.0, 1.0)
    truth = 0.5 + (np.arcsin(c) + c * np.sqrt(1.0 - c * c)) / math.pi
    ro = np.column_stack([xs, np.full(25, 0.002), np.zeros(25)]).astype(F32)
    up = np.repeat(np.array([[0.0, 1.0, 0.0]], F32), 25, axis=0)
    two = S.softShadowTwoSided(g, ro, up, F32(0.02), F32(20.0), F32(20.0))
    one = S.softShadowImproved(g, ro, up, F32(0.02), F32(20.0), F32(20.0))
    assert np.abs(two - truth).max() < 0.06 and np.abs(two - truth).mean() < 0.015
    assert two[0] == 0.0 and two[-1] == 1.0
    assert np.abs(one - truth).max() > 0.4  # the edge itself: 0 for 0.5
    s = np.linspace(-1.0, 1.0, 4001)
    exact = 0.5 + (np.arcsin(s) + s * np.sqrt(1.0 - s * s)) / math.pi
    assert np.abs(S.discVisible(s.astype(F32)) - exact).max() < 1e-6


def test_the_two_sided_penumbra_does_not_depend_on_where_the_steps_fall():
    """The slab edge again, the shadow rays slanted (they near the slab's face in ever shorter
    steps, then cross it at the min step) and started a little later each time (mint), so the
    first sample inside lands at another depth each time. The probes start from the face found
    between the last two samples, not from that sample (up to a min step deep, which drew
    stripes across penumbras, worst where a distance is a lower bound)."""
    slab = sr.box((20.0, 0.5, 20.0)).translate(x=-10.0, y=2.25)
    g = globals_of(sr.Scene(slab | sr.plane(y=0)))
    # floor points whose rays enter the slab just inside its edge, where the probes decide
    xs = np.linspace(-1.58, -1.53, 8)
    ro = np.column_stack([xs, np.full(8, 0.002), np.zeros(8)]).astype(F32)
    rd = np.repeat(np.array([[0.6, 0.8, 0.0]], F32), 8, axis=0)
    seen = np.stack([S.softShadowTwoSided(g, ro, rd, F32(mint), F32(20.0), F32(20.0))
                     for mint in np.linspace(0.02, 0.04, 9)])  # fmt: skip
    assert 0.15 < seen.min() and seen.max() < 0.45  # in the penumbra
    assert (seen.max(axis=0) - seen.min(axis=0)).max() < 0.004


def test_a_light_with_a_radius_casts_the_penumbra_of_its_size():
    """The same slab edge, the sun now given its angular radius (0.05) and no k: shadowFactor
    takes k = 1 / tan(0.05) from it and matches the disc's visible fraction; a point light of
    radius r at distance D takes k = sqrt(D^2 - r^2) / r, and radius 0 keeps the light's k."""
    slab = sr.box((20.0, 0.5, 20.0)).translate(x=-10.0, y=2.25)
    scene = sr.Scene(slab | sr.plane(y=0), lights=[
        sr.DirectionalLight(direction=(0, -1, 0), radius=0.05),
        sr.PointLight(position=(0, 5, 0), radius=0.4), sr.PointLight(position=(0, 5, 0))],
        shading=sr.Shading(two_sided_shadows=True))
    g = globals_of(scene)
    xs = np.linspace(-0.3, 0.3, 25)
    sigma = np.where(xs > 0, np.arctan(xs / 2.5), np.arctan(xs / 2.0))
    c = np.clip(sigma / math.atan(0.05), -1.0, 1.0)
    truth = 0.5 + (np.arcsin(c) + c * np.sqrt(1.0 - c * c)) / math.pi
    p = np.column_stack([xs, np.zeros(25), np.zeros(25)]).astype(F32)
    n = np.repeat(np.array([[0.0, 1.0, 0.0]], F32), 25, axis=0)
    got = S.shadowFactor(g, 0, p, n, S.lightDirection(g, 0, p))
    assert np.abs(got - truth).max() < 0.06
    assert S.lightK(g, 1, np.array([5.0], F32))[0] == pytest.approx(math.sqrt(25 - 0.16) / 0.4)
    assert S.lightK(g, 2, np.array([5.0], F32))[0] == g.u_lightK[2] == 8.0


def test_tetrahedral_normals_of_a_sphere_are_radial():
    g = globals_of(sr.Scene(sr.sphere(1.0)))
    rng = np.random.default_rng(3)
    d = rng.normal(size=(200, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    n = S.getNormalTetra(g, (d * 1.0005).astype(F32))
    assert np.max(np.linalg.norm(n - d, axis=1)) < 1e-3


def test_over_relaxed_march_takes_fewer_steps_to_the_same_hits():
    from sdfray.default_scene import default_scene

    g = globals_of(default_scene())
    ys, xs = np.mgrid[0:36, 0:64]
    frag = np.stack([xs.ravel() + 0.5, 36 - ys.ravel() - 0.5], -1).astype(F32)
    rd = M.cameraRay(g, frag)
    g.u_marchRelax = F32(1.0)
    plain = M.march(g, g.u_camPos, rd)
    g.u_marchRelax = F32(1.6)
    relaxed = M.march(g, g.u_camPos, rd)
    assert ((plain[:, 0] < 0) == (relaxed[:, 0] < 0)).all()
    both = plain[:, 0] > 0
    p = g.u_camPos + rd * plain[:, :1]
    q = g.u_camPos + rd * relaxed[:, :1]
    # the same surface: each hit is within the hit epsilon of it, so they lie close together
    assert np.median(np.linalg.norm((p - q)[both], axis=1)) < 0.01
    assert relaxed[:, 1].sum() < 0.85 * plain[:, 1].sum()


# ---- every new GLSL function against its twin, at the same inputs -----------------------------

TWIN_MAIN = """
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Inputs { vec4 inputs[]; };   // 2 per item
layout(std430, binding = 1) writeonly buffer Outputs { vec4 outputs[]; };
uniform int u_count;
uniform int u_fn;
void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_count) return;
    vec3 a = inputs[2 * i].xyz;
    vec3 b = inputs[2 * i + 1].xyz;
    vec4 r = vec4(0.0);
    if (u_fn == 0) r.xyz = getNormalTetra(a);
    if (u_fn == 1) r.x = softShadowImproved(a, b, 0.02, inputs[2 * i].w, inputs[2 * i + 1].w);
    if (u_fn == 2) r.x = ambientOcclusionCone(a, b);
    if (u_fn == 3) r.xyz = linearToSrgb(a);
    if (u_fn == 4) r.xyz = toneMap(a);
    if (u_fn == 5) r.xy = march(a, b);
    if (u_fn == 6) r.x = shadowMaxStep(a.x);
    if (u_fn == 7) r.x = pixelCone(normalize(b));
    if (u_fn == 8) r.x = softShadowTwoSided(a, b, 0.02, inputs[2 * i].w, inputs[2 * i + 1].w);
    if (u_fn == 9) r.x = discVisible(a.x);
    outputs[i] = r;
}
"""
TWIN_FNS = ("getNormalTetra", "softShadowImproved", "ambientOcclusionCone", "linearToSrgb",
            "toneMap", "march", "shadowMaxStep", "pixelCone", "softShadowTwoSided", "discVisible")

TWIN_SCENE = sr.Scene(
    sr.union(sr.sphere(0.8), sr.box(0.9).translate(x=1.0, y=-0.3), k=0.2) | sr.plane(y=-1),
    camera=sr.Camera(position=(0, 1, 5), target=(0, 0, 0)),
    lights=[sr.PointLight(position=(3.0, 4.0, 2.0))],
    shading=sr.Shading(march_relax=1.6, tone_map=2, max_steps=128),
)


def _twin_program(ctx, scene):
    compiled = codegen.compile_sdf(scene.sdf)
    parts = codegen.LIBRARY[: codegen.LIBRARY.index("shading") + 1] + ("antialias_cone",)
    text = "#version 430\n"
    for name in parts:
        if name == "{scene}":
            text += compiled.glsl + "\n"
        elif name == "antialias_cone":  # pixelCone alone (renderAA needs the views)
            src = codegen.library_source("antialias")
            text += src[src.index("float pixelCone"):src.index("// Whether the four")] + "\n"
        else:
            text += codegen.library_source(name) + "\n"
    prog = ctx.compute_shader(text + TWIN_MAIN)
    return prog, codegen.scene_uniforms(scene, compiled, 64, 36)


def _inputs(rng, n):
    a = rng.uniform(-2, 2, (n, 3)).astype(F32)
    b = rng.normal(size=(n, 3)).astype(F32)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    return a, b


def test_every_new_glsl_function_agrees_with_its_twin(gl):
    from sdfray.render.gl import GLRenderer

    ctx = gl.ctx
    prog, u = _twin_program(ctx, TWIN_SCENE)
    GLRenderer.set_uniforms(prog, u)
    g = evaluate.scene_globals(TWIN_SCENE, width=64, height=36)
    rng = np.random.default_rng(11)
    n = 256
    a, b = _inputs(rng, n)
    maxt = rng.uniform(1.0, 12.0, n).astype(F32)
    k = np.full(n, F32(8.0))  # the twin takes one k (a uniform), as shadowFactor passes it
    on_surface = (a / np.maximum(np.linalg.norm(a, axis=1, keepdims=True), 1e-3)
                  * F32(0.8)).astype(F32)  # fmt: skip
    colors = rng.uniform(0.0, 4.0, (n, 3)).astype(F32)
    cases = {
        # differences of distances eps apart: the last bit of a distance is 1/eps larger here
        "getNormalTetra": (a, b, lambda: S.getNormalTetra(g, a), 1e-3),
        "softShadowImproved": (on_surface * F32(1.01), b,
                               lambda: S.softShadowImproved(g, on_surface * F32(1.01), b, F32(0.02),
                                                            maxt, F32(8.0)), 1e-4),
        "ambientOcclusionCone": (on_surface, b, lambda: S.ambientOcclusionCone(g, on_surface, b),
                                 1e-5),
        "linearToSrgb": (colors / F32(4.0), b, lambda: S.linearToSrgb(colors / F32(4.0)), 1e-6),
        "toneMap": (colors, b, lambda: S.toneMap(g, colors), 1e-6),
        "march": (np.repeat(g.u_camPos[None], n, 0), b, lambda: M.march(g, g.u_camPos, b), 1e-4),
        "shadowMaxStep": (np.abs(a) * F32(5.0), b, lambda: S.shadowMaxStep(g, np.abs(a[:, 0])
                                                                           * F32(5.0)), 1e-7),
        "pixelCone": (a, b, lambda: A.pixelCone(g, b), 1e-4),
        "softShadowTwoSided": (on_surface * F32(1.01), b,
                               lambda: S.softShadowTwoSided(g, on_surface * F32(1.01), b, F32(0.02),
                                                            maxt, F32(8.0)), 1e-4),
        "discVisible": (a * F32(0.6), b, lambda: S.discVisible(a[:, 0] * F32(0.6)), 1e-6),
    }
    for fn, (x, y, twin, tol) in cases.items():
        data = np.zeros((n, 2, 4), F32)
        data[:, 0, :3], data[:, 1, :3] = x, y
        data[:, 0, 3], data[:, 1, 3] = maxt, k
        src, dst = ctx.buffer(data.tobytes()), ctx.buffer(reserve=n * 16)
        try:
            src.bind_to_storage_buffer(0)
            dst.bind_to_storage_buffer(1)
            prog["u_count"].value = n
            prog["u_fn"].value = TWIN_FNS.index(fn)
            prog.run((n + 63) // 64)
            out = np.frombuffer(dst.read(), F32).reshape(n, 4)
        finally:
            src.release()
            dst.release()
        want = np.asarray(twin(), F32).reshape(n, -1)
        got = out[:, : want.shape[1]]
        if fn == "march":  # t and steps: a ray may end one step apart at an ulp of hitEps
            same = got[:, 1] == want[:, 1]
            assert same.mean() > 0.97, fn
            got, want = got[same], want[same]
        if fn.startswith("softShadow"):  # a near-hit may fall on either side of a threshold
            close = np.abs(got - want) <= tol
            assert close.mean() > 0.97, (fn, np.abs(got - want).max())
            continue
        np.testing.assert_allclose(got, want, atol=tol, rtol=1e-4, err_msg=fn)


def test_anti_aliased_pictures_agree_between_gl_and_numpy(gl):
    from sdfray.library import render_reference

    for shading in (dict(aa=2), dict(aa=3, aa_edges=False), dict(aa=2, march_relax=1.0)):
        scene = disc_scene(**shading)
        scene.sdf = scene.sdf | sr.box(0.5).translate(x=1.2, y=-0.4)
        a = gl.render(scene, 96, 54, mode="compute")
        b = render_reference(scene, 96, 54)
        assert psnr(a, b) > 40, shading


# ---- the preset and the flags ----------------------------------------------------------------


def test_the_chapter_preset_is_the_chapters_code():
    ch = sr.Shading.chapter()
    assert (ch.improved_shadows, ch.two_sided_shadows, ch.tetra_normals, ch.cone_ao,
            ch.srgb) == (False,) * 5  # fmt: skip
    assert (ch.march_relax, ch.shadow_step_growth, ch.shadow_offset, ch.aa) == (1.0, 0.0, 0.0, 1)
    assert (ch.shadow_steps, ch.shadow_min_step, ch.shadow_max_step, ch.ao_samples,
            ch.gamma) == (64, 0.02, 0.1, 5, 2.2)  # fmt: skip
    assert sr.Shading.chapter(shadow_k=4.0).shadow_k == 4.0
    s = sr.Shading(normal_eps=0.004)
    s.use_preset("chapter")
    assert s.normal_eps == 0.004 and not s.cone_ao  # other fields kept
    s.use_preset("library")
    assert s.cone_ao and s.aa == sr.Shading().aa


def test_chapter_examples_use_the_preset():
    from pathlib import Path

    from sdfray.loader import load_scene

    folder = Path(__file__).parent.parent / "examples" / "chapter"
    for path in sorted(folder.rglob("*.py")):   # the animated demos too
        sh = load_scene(str(path)).shading
        for name, value in PRESETS["chapter"].items():
            assert getattr(sh, name) == value, (path.name, name)


def test_cli_preset_and_aa_flags(capsys, tmp_path):
    out = tmp_path / "a.png"
    code, _, err = run_cli(["render", "--preset", "chapter", "--aa", "1", "--size", "48x27", "-q",
                            "-o", str(out)], capsys)  # fmt: skip
    assert code == 0, err
    chapter = read_png(out)
    code, _, err = run_cli(["render", "--size", "48x27", "-q", "-o", str(out)], capsys)
    assert code == 0, err
    assert psnr(read_png(out), chapter) < 40  # the library's defaults are another picture
    code, _, err = run_cli(["render", "--aa", "9", "-o", str(out)], capsys)
    assert code == 2 and "--aa" in one_line_error(err)
    code, _, err = run_cli(["render", "--preset", "nope", "-o", str(out)], capsys)
    assert code == 2 and "--preset" in one_line_error(err)


def test_the_preset_reaches_the_viewer_panel():
    from sdfray.viewer.controls import build_controls, iter_controls

    scene = sr.Scene(sr.sphere(1))
    preset = next(c for c in iter_controls(build_controls(scene)) if c["path"] == "preset")
    assert preset["options"] == ["scene", *PRESETS] and preset["scene"] is False
    assert preset["presets"]["chapter"]["shading.aa"] == 1
    assert preset["presets"]["chapter"]["shading.cone_ao"] is False
    paths = {c["path"] for c in iter_controls(build_controls(scene))}
    assert set(preset["presets"]["chapter"]) <= paths  # every value it sets has a control


def test_a_picture_quality_setting_is_a_uniform(gl):
    """Moving aa, tone_map or march_relax recompiles nothing."""
    scene = disc_scene()
    gl.render(scene, 32, 18)
    before = gl.compile_count
    for k, v in (("aa", 3), ("tone_map", 1), ("march_relax", 1.2), ("aa_edges", False)):
        setattr(scene.shading, k, v)
        gl.render(scene, 32, 18)
    assert gl.compile_count == before
    assert math.isfinite(before)
