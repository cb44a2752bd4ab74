"""The Monte Carlo reference (sdfray/library/montecarlo.glsl, its twin montecarlo.py, the
runtime sdfray/render/montecarlo.py, `sdfray reference`): it converges at the Monte Carlo
rate, it agrees with closed forms, GL and NumPy draw the same samples, the error views are the
approximation minus the reference, and bad input gets one line and exit status 2."""

from __future__ import annotations

import numpy as np
import pytest

import sdfray as sr
from sdfray import cli
from sdfray.library import evaluate, quantize
from sdfray.library.montecarlo import REF_AO, REF_SHADOW, referenceSums, sampleRandom
from sdfray.render import render_scene
from sdfray.render.montecarlo import monte_carlo, reference_sums
from sdfray.scene.errors import SceneError

F32 = np.float32


def sphere_on_floor(radius=0.5, seed=0, **shading):
    return sr.Scene(
        sr.sphere(1).translate(y=1) | sr.plane(),
        camera=sr.Camera(position=(0, 3, 6), target=(0, 0.5, 0)),
        lights=[sr.PointLight(position=(3, 6, 2), radius=radius)],
        shading=sr.Shading(reference_seed=seed, **shading),
    )


def floor_only(**light):
    """A plane seen from above, nothing else: every shaded point sees the whole sky."""
    return sr.Scene(sr.plane(), camera=sr.Camera(position=(0, 4, 3), target=(0, 0, 0)),
                    lights=[sr.PointLight(position=(0, 5, 0), **light)],
                    shading=sr.Shading(reference_ao_distance=2.0))


def rmse(a, b, mask):
    return float(np.sqrt(np.mean((a[mask] - b[mask]) ** 2)))


@pytest.mark.usefixtures("gl")
def test_error_halves_when_samples_quadruple():
    """Monte Carlo error ~ 1/sqrt(N): against an independent 2048-sample run (another seed),
    16 -> 64 samples halves the RMSE (expected ratio 1.97 with the high run's own noise)."""
    w, h = 96, 54
    high = monte_carlo(sphere_on_floor(seed=1), w, h, samples=2048)
    for layer in ("shadow", "ao"):
        errors = {}
        for n in (16, 64):
            low = monte_carlo(sphere_on_floor(seed=0), w, h, samples=n, layers=(layer,))
            errors[n] = rmse(low[layer], high[layer], high["hit"])
        assert errors[16] > 0.005, (layer, errors)   # there is something to converge
        ratio = errors[16] / errors[64]
        assert 1.6 < ratio < 2.5, (layer, errors, ratio)


@pytest.mark.parametrize("backend", ["gl", "numpy"])
def test_a_sphere_light_over_an_open_plane_is_fully_visible(backend, request):
    if backend == "gl":
        request.getfixturevalue("gl")
    ref = monte_carlo(floor_only(radius=1.0), 32, 18, samples=64, backend=backend)
    assert ref["hit"].mean() > 0.9
    assert np.all(ref["shadow"][ref["hit"]] == 1.0)
    assert np.all(ref["ao"][ref["hit"]] == 1.0)   # an unoccluded plane: AO 1


@pytest.mark.parametrize("backend", ["gl", "numpy"])
def test_inside_a_lights_ball_the_two_sided_shadow_is_fully_lit(backend, request):
    """A point whose distance to the light is under its radius has the light all round: the
    reference says 1, and so must the approximation (its disc mapping would read 0.5)."""
    if backend == "gl":
        request.getfixturevalue("gl")
    scene = sr.Scene(sr.plane(), camera=sr.Camera(position=(0, 4, 4), target=(0, 0, 0)),
                     lights=[sr.PointLight(position=(0, 1, 0), radius=1.5)])
    shadow = scene.render(33, 19, view="shadow", backend=backend)[..., 0].astype(int)
    assert shadow[9, 16] == 255   # the floor under the light, inside its ball
    ref = monte_carlo(scene, 33, 19, samples=64, backend=backend)
    assert ref["shadow"][9, 16] == 1.0


@pytest.mark.usefixtures("gl")
def test_inside_a_closed_box_ao_is_zero_and_the_light_is_hidden():
    # a cavity 4 units wide in a solid block; the light is outside the block
    scene = sr.Scene(sr.box(8) - sr.box(4),
                     camera=sr.Camera(position=(0, 0, 1.5), target=(0, 0, -2)),
                     lights=[sr.PointLight(position=(0, 10, 0), radius=1.0)],
                     shading=sr.Shading(reference_ao_distance=10.0))
    ref = monte_carlo(scene, 24, 16, samples=32)
    assert ref["hit"].all()
    assert np.all(ref["ao"] == 0.0) and np.all(ref["shadow"] == 0.0)
    # the twin at the cavity's centre itself, any normal
    g = evaluate.scene_globals(scene)
    p = np.zeros((3, 3), F32)
    n = np.eye(3, dtype=F32)
    sums = referenceSums(g, p, n, np.full((3, 2), 0.5, F32), 0, 64, REF_SHADOW | REF_AO)
    assert np.all(sums[:, :2] == 0.0) and np.all(sums[:, 2] == 64)


@pytest.mark.usefixtures("gl")
def test_gl_and_the_numpy_twin_draw_the_same_samples():
    scene = sr.Scene(
        sr.union(sr.sphere(0.7).translate(x=-0.8, y=0.7),
                 sr.box((1, 1.4, 1)).translate(x=0.9, y=0.7), sr.plane()),
        camera=sr.Camera(position=(1, 2.5, 5), target=(0, 0.5, 0)),
        lights=[sr.PointLight(position=(2, 5, 3), radius=0.6),
                sr.DirectionalLight(direction=(1, -1, -0.5), intensity=0.5, radius=0.1)],
    )
    # 32 wide: the GL accumulator is 33 (sized off the powers of two), the tile at its corner
    a = reference_sums(scene, 32, 24, samples=24, layers=("shadow", "ao"), backend="gl")
    b = reference_sums(scene, 32, 24, samples=24, layers=("shadow", "ao"), backend="numpy")
    np.testing.assert_array_equal(a[..., 2], b[..., 2])   # the same hits
    diff = np.abs(a - b)
    # sin, cos and sqrt are the driver's: a ray that grazes a surface may go either way
    assert np.mean(diff[..., :2] > 1e-3) < 0.01 and diff.max() <= 2.0, diff.max()


@pytest.mark.usefixtures("gl")
def test_batches_do_not_change_the_sums():
    scene = sphere_on_floor()
    whole = reference_sums(scene, 32, 18, samples=20, batch=20)
    np.testing.assert_array_equal(reference_sums(scene, 32, 18, samples=20, batch=3), whole)
    fractions = []
    reference_sums(scene, 32, 18, samples=20, batch=8, progress=fractions.append)
    assert fractions == [0.4, 0.8, 1.0]


def test_samples_are_uniform_and_reproducible():
    g = evaluate.scene_globals(sphere_on_floor())
    frag = np.stack(np.meshgrid(np.arange(64) + 0.5, np.arange(64) + 0.5), -1).reshape(-1, 2)
    u = sampleRandom(g, frag, np.zeros(len(frag), np.int64), 0)
    assert u.shape == (4096, 2) and u.min() >= 0.0 and u.max() < 1.0
    assert abs(float(u.mean()) - 0.5) < 0.02
    hist = np.histogram(u[:, 0], bins=8, range=(0, 1))[0]
    assert hist.min() > 0.8 * 512 and hist.max() < 1.2 * 512
    np.testing.assert_array_equal(sampleRandom(g, frag, np.zeros(len(frag), np.int64), 0), u)
    assert not np.array_equal(sampleRandom(g, frag, np.ones(len(frag), np.int64), 0), u)


@pytest.mark.usefixtures("gl")
def test_the_error_view_is_the_approximation_minus_the_reference():
    """The shadow-error view on GL equals the NumPy twin's (to one level in a few values: the
    two-sided shadow's probes divide a distance's last bits by the light's footprint, which
    is small near contacts), and over the surface it is errorRamp((shadow view - reference) /
    error_range) with the reference of u_refSamples."""
    from sdfray.library.views import errorRamp

    scene = sphere_on_floor(reference_samples=8)
    for view, layer in (("shadow-error", "shadow"), ("ao-error", "ao")):
        on_gl = render_scene(scene, 48, 27, view=view).astype(int)
        off = np.abs(on_gl - render_scene(scene, 48, 27, view=view, backend="numpy"))
        assert off.max() <= 1 and (off > 0).mean() < 0.005, (view, off.max(), (off > 0).sum())
        ref = monte_carlo(scene, 48, 27, samples=8, layers=(layer,))
        approx = render_scene(scene, 48, 27, view=layer, dtype="float32")[..., 0]
        expect = errorRamp((approx - ref[layer]) / F32(0.5))
        if layer == "shadow":   # facing away from the light: dark grey, no shadow to judge
            facing = render_scene(scene, 48, 27, view="diffuse", dtype="float32")[..., 0] > 0
            assert (~facing & ref["hit"]).sum() > 10   # some of the ball faces away
            expect = np.where(facing[..., None], expect, F32(0.3))
        expect = quantize(expect)
        hit = ref["hit"].copy()
        hit[:, -6:] = False   # the colour bar
        close = np.abs(expect.astype(int) - on_gl.astype(int)).max(axis=-1) <= 1
        assert close[hit].mean() > 0.99, view


def test_light_radius_is_validated():
    with pytest.raises(SceneError, match=r"lights\[0\]\.radius: must not be negative"):
        sr.Scene(sr.sphere(1), lights=[sr.PointLight(radius=-1)])
    with pytest.raises(SceneError, match=r"lights\[0\]\.radius: is an angle in radians"):
        sr.Scene(sr.sphere(1), lights=[sr.DirectionalLight(radius=2.0)])
    scene = sr.Scene(sr.sphere(1))
    scene.set("lights[0].radius", "0.25")
    assert scene.lights[0].radius == 0.25
    assert sr.Scene.from_json(scene.to_json()).lights[0].radius == 0.25


@pytest.mark.parametrize("argv, message", [
    (["--samples", "0"], "sdfray: --samples: must be 1..10000000, got 0"),
    (["--aovs", "shadow,depth"], "unknown layer 'depth'"),
    (["--aovs", "shadow,ao", "-o", "{tmp}/r.png"], "holds one layer; write shadow and ao to .npz"),
    (["-o", "{tmp}/r.exr"], "a reference is written as .png"),
    (["-o", "{tmp}/nowhere/r.png"], "does not exist"),
    (["--backend", "gl-fragment"], "invalid choice: 'gl-fragment'"),
    (["--set", "lights[0].radius=-2"], "lights[0].radius: must not be negative"),
])
def test_bad_input_is_one_line_and_exit_2(argv, message, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    samples = [] if "--samples" in argv else ["--samples", "4"]
    try:
        code = cli.main(["reference", "--size", "16x9", *samples, *argv])
    except SystemExit as e:   # argparse's errors
        code = e.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []   # nothing written


@pytest.mark.usefixtures("gl")
def test_cli_writes_the_layers(tmp_path, capsys):
    out = tmp_path / "ref.npz"
    assert cli.main(["reference", "--size", "32x18", "--samples", "8", "--set",
                     "lights[0].radius=0.5", "--aovs", "shadow,ao,shadow-error", "-o",
                     str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    with np.load(out) as z:
        assert sorted(z.files) == ["ao", "hit", "shadow", "shadow_error"]
        assert z["shadow"].shape == (18, 32) and z["shadow"].dtype == np.float32
        assert 0.0 <= z["shadow"].min() and z["shadow"].max() <= 1.0
    png = tmp_path / "e.png"
    assert cli.main(["reference", "--size", "32x18", "--samples", "4", "--aovs", "ao-error",
                     "-o", str(png)]) == 0
    from sdfray.render.image import read_png

    assert read_png(png).shape == (18, 32, 3)


@pytest.mark.usefixtures("gl")
def test_the_approximations_benchmark_runs_and_writes_its_table(monkeypatch):
    """benchmarks/approximations.py on a cut-down corpus: every column and the k fit are there
    (the full run is `python -m benchmarks.approximations --report`)."""
    from benchmarks import approximations as bench

    monkeypatch.setattr(bench, "CORPUS", bench.CORPUS[:2])
    monkeypatch.setattr(bench, "RADII", (0.15, 0.3))
    monkeypatch.setattr(bench, "K_GRID", (8.0, 64.0))
    monkeypatch.setattr(bench, "STRENGTH_GRID", (0.5, 3.0))
    res, images = bench.measure((32, 18), 4, progress=False)
    res["machine"] = "test"
    text = bench.table(res)
    assert set(res["scenes"]) == {"chapter", "default"} and set(images) == set(res["scenes"])
    for row in res["scenes"].values():
        assert set(row["shadow"]) == {key for key, *_ in bench.SHADOWS}
        assert set(row["ao"]) == {key for key, *_ in bench.AOS}
        assert all(0.0 <= v["rmse"] <= 1.0 for v in row["shadow"].values())
    assert set(res["k_fit"]["chapter"]["k_best"].values()) <= {8.0, 64.0}
    assert "| chapter |" in text and "| **mean** |" in text and "k = " in text


@pytest.mark.browser
def test_the_live_viewer_draws_the_error_views_as_gl_does(browser):
    """The error views in the viewer's WebGL2 (SwiftShader) match the GL compute render: the
    same samples, the same colour map and bar."""
    import base64

    from _util import psnr

    from sdfray.default_scene import default_scene
    from sdfray.viewer.server import Viewer, start_in_thread

    w, h = 96, 54
    running = start_in_thread(Viewer(None))
    context = browser.new_context(viewport={"width": 1100, "height": 720},
                                  device_scale_factor=1)
    try:
        page = context.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(running.url + f"#size={w}x{h}")
        page.wait_for_function("() => window.sdfray && window.sdfray.frames > 0", timeout=60_000)
        for view in ("shadow-error", "ao-error"):
            page.evaluate(f"window.sdfray.setValue('view', '{view}')")
            c = page.evaluate("window.sdfray.capture()")
            shown = np.frombuffer(base64.b64decode(c["rgb"]), np.uint8).reshape(h, w, 3)
            assert psnr(shown, default_scene().render(w, h, view=view)) > 40, view
        assert errors == []
    finally:
        context.close()
        running.stop()
