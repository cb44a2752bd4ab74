"""Test fixtures: one GL context for the whole session (per xdist worker), checked for GL
errors around every test that uses it, `backend`, a render function on each backend, and
`browser`, one headless Chromium for the session (Playwright's sync API allows one per process).

Markers (registered in pyproject.toml) follow from the fixtures a test uses, so a new test
cannot forget them: `gl` for the GL context (the gl or gl_renderer fixture, or the "gl" case of
backend), `browser` for Chromium (the browser fixture). Shared helpers live in _util.py."""

from __future__ import annotations

import pytest


def pytest_addoption(parser):
    parser.addoption(
        "--regen-golden",
        action="store_true",
        default=False,
        help="rewrite the stored images in tests/golden/ instead of comparing",
    )


@pytest.hookimpl(tryfirst=True)  # before -m deselects by marker
def pytest_collection_modifyitems(items):
    for item in items:
        used = set(getattr(item, "fixturenames", ()))
        if used & {"gl", "gl_renderer"}:
            item.add_marker(pytest.mark.gl)
        if "browser" in used:
            item.add_marker(pytest.mark.browser)


@pytest.fixture(scope="session")
def gl_renderer():
    from sdfray.render.gl import GLRenderer

    return GLRenderer.shared()


@pytest.fixture
def gl(gl_renderer):
    """The shared GLRenderer; fails the test if it leaves a GL error behind."""
    gl_renderer.ctx.error  # clear any earlier error  # noqa: B018
    yield gl_renderer
    err = gl_renderer.ctx.error
    assert err == "GL_NO_ERROR", f"GL error after test: {err}"


@pytest.fixture(params=[pytest.param("gl", marks=pytest.mark.gl), "numpy"])
def backend(request):
    """render(scene, width, height, view="beauty") on each backend in turn (Scene.render's
    backend=); its .name is the backend's. The GL case is checked for GL errors as `gl` is."""
    name = request.param
    if name == "gl":
        request.getfixturevalue("gl")

    def render(scene, width, height, view="beauty"):
        return scene.render(width, height, view=view, backend=name)

    render.name = name
    return render


@pytest.fixture(scope="session")
def browser():
    """Debian's /usr/bin/chromium driven by Playwright (sdfray/viewer/headless.py)."""
    from playwright.sync_api import sync_playwright

    from sdfray.viewer import headless

    pw = sync_playwright().start()
    b = headless.launch(pw)
    yield b
    b.close()
    pw.stop()
