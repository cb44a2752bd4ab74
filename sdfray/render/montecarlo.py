"""The Monte Carlo reference: ground truth for the chapter's soft shadow and AO, computed by
sdfray/library/montecarlo.glsl (or its NumPy twin) and compared with the approximations.

    shadow   the visible fraction of each light, a sphere of radius ``lights[i].radius``
             (directional lights: a disc of that angular radius), luminance-weighted over the
             lights as the shadow view is; misses 0
    ao       the cosine-weighted fraction of the hemisphere that sees no surface within
             ``shading.reference_ao_distance``; misses 0
    shadow-error, ao-error
             the approximation as the scene's settings compute it (the shadow / ao view) minus
             the reference: a float per pixel, or as a picture the error view's blue-white-red
             map with its colour bar (the same map the live shadow-error / ao-error views draw
             with a few samples per frame)

The GL runtime runs main_reference.glsl, a compute shader that adds one batch of samples per
dispatch to an RGBA32F accumulator (sum of shadow, sum of AO, sample count); batches are short,
so a progress bar moves and no driver watchdog fires. Samples are numbered and hashed, so a
reference is the same for any batch size, on GL and in NumPy.
"""

from __future__ import annotations

import io

import numpy as np

from .. import codegen
from ..grid import off_powers_of_two
from ..scene.errors import SceneError

#: what a reference can hold
LAYERS = ("shadow", "ao", "shadow-error", "ao-error")
#: each error layer compares this view of the approximation with this reference layer
ERROR_OF = {"shadow-error": "shadow", "ao-error": "ao"}
REF_SHADOW, REF_AO = 1, 2  # main_reference's u_refLayers bits (montecarlo.glsl REF_*)
TILE = 2048          # largest tile edge of one dispatch
PIXEL_SAMPLES_PER_DISPATCH = 1 << 21   # pixels x samples per dispatch (GL)
MAX_BATCH = 64
#: llvmpipe ends an invocation's loops after 65535 iterations in all (render/gl.py), which 64
#: exactly marched shadow rays through an instance set's searches can reach
MAX_BATCH_SOFTWARE = 8


def _bits(layers) -> int:
    base = {ERROR_OF.get(a, a) for a in layers}
    return (REF_SHADOW if "shadow" in base else 0) | (REF_AO if "ao" in base else 0)


def check_layers(layers) -> tuple[str, ...]:
    layers = tuple(dict.fromkeys(layers))
    if not layers:
        raise SceneError("name at least one layer (shadow, ao, shadow-error, ao-error)", "layers")
    for a in layers:
        if a not in LAYERS:
            raise SceneError(f"unknown layer {a!r} (choose from {', '.join(LAYERS)})", "layers")
    return layers


def reference_sums(scene, width: int, height: int, *, samples: int, layers=("shadow", "ao"),
                   backend: str = "gl", batch: int | None = None, progress=None) -> np.ndarray:
    """float32 (height, width, 3), row 0 = top: per pixel the sum over `samples` samples of the
    shadow visibility and of the AO visibility, and the number of samples (0: the camera ray
    hit nothing). progress(fraction) is called after each batch."""
    for name, v in (("width", width), ("height", height)):
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= 16384:
            raise SceneError(f"must be a whole number from 1 to 16384, got {v!r}", name)
    if not isinstance(samples, int) or isinstance(samples, bool) or not 1 <= samples <= 10**7:
        raise SceneError(f"must be a whole number from 1 to 10000000, got {samples!r}",
                         "samples")
    if batch is not None and (not isinstance(batch, int) or not 1 <= batch <= 4096):
        raise SceneError(f"must be a whole number from 1 to 4096, got {batch!r}", "batch")
    bits = _bits(check_layers(layers))
    if backend == "auto":
        from .gl import GLRenderer, GLUnavailable

        try:
            backend = "gl" if GLRenderer.shared().has_compute else "numpy"
        except GLUnavailable:
            backend = "numpy"
    if backend == "numpy":
        return _numpy_sums(scene, width, height, samples, bits, batch, progress)
    if backend not in ("gl", "gl-compute"):
        raise SceneError(f"the Monte Carlo reference runs on gl (a compute shader) or numpy, "
                         f"not {backend!r}", "backend")
    return _gl_sums(scene, width, height, samples, bits, batch, progress)


def _batches(samples: int, batch: int):
    return [(first, min(batch, samples - first)) for first in range(0, samples, batch)]


def _gl_sums(scene, width, height, samples, bits, batch, progress) -> np.ndarray:
    from .gl import LOCAL_SIZE, GLRenderer, GLUnavailable, ShaderBuildError

    r = GLRenderer.shared()
    if not r.has_compute:
        raise GLUnavailable(f"the Monte Carlo reference needs compute shaders (GL 4.3); this "
                            f"context is {r.info['version']}: use --backend numpy")
    compiled = codegen.compile_sdf(scene.sdf)
    uniforms = codegen.scene_uniforms(scene, compiled, width, height)
    source = codegen.compose(compiled, "reference")
    key = codegen.source_hash(source + "reference")
    prog = r.programs.get(key)
    if prog is None:
        try:
            prog = r.ctx.compute_shader(source)
        except Exception as e:
            raise ShaderBuildError(f"generated reference shader failed to compile (a bug in "
                                   f"sdfray): {e}") from None
        r.programs[key] = prog
        r.compile_count += 1
    r.set_uniforms(prog, uniforms)
    r.bind_instances(compiled.program)
    prog["u_refLayers"].value = bits
    out = np.zeros((height, width, 3), np.float32)
    tiles = [(x0, y0, min(TILE, width - x0), min(TILE, height - y0))
             for y0 in range(0, height, TILE) for x0 in range(0, width, TILE)]
    done, total = 0, len(tiles) * samples
    for x0, y0, w, h in tiles:
        most = MAX_BATCH_SOFTWARE if r.split_samples else MAX_BATCH
        per = batch or max(1, min(most, PIXEL_SAMPLES_PER_DISPATCH // (w * h)))
        # sized off the powers of two, as the renderer's images (llvmpipe compiles a variant
        # of the program per class of image size): the tile at its corner, u_tileSize its size
        pw, ph = off_powers_of_two(w), off_powers_of_two(h)
        accum = r.ctx.texture((pw, ph), 4, dtype="f4")
        try:
            accum.bind_to_image(0, read=True, write=True)
            prog["u_tileSize"].value = (w, h)
            if "u_tileOffset" in prog:
                prog["u_tileOffset"].value = (x0, y0)
            for first, count in _batches(samples, per):
                prog["u_refFirst"].value = first
                prog["u_refCount"].value = count
                prog.run((w + LOCAL_SIZE - 1) // LOCAL_SIZE, (h + LOCAL_SIZE - 1) // LOCAL_SIZE)
                r.ctx.memory_barrier()
                done += count
                if progress is not None:
                    r.ctx.finish()   # the bar shows work done, not work queued
                    progress(done / total)
            sums = np.frombuffer(accum.read(), np.float32).reshape(ph, pw, 4)[:h, :w]
        finally:
            accum.release()
        out[y0 : y0 + h, x0 : x0 + w] = sums[:, :, :3]
    return out


def _numpy_sums(scene, width, height, samples, bits, batch, progress) -> np.ndarray:
    """The twin: referencePixel's march and normal once per pixel, then referenceSums per batch
    of samples (the same sums as the GL runtime's dispatches)."""
    from ..library import evaluate
    from ..library.march import cameraRay, march
    from ..library.montecarlo import referenceSums
    from ..library.shading import getNormal

    compiled = codegen.compile_sdf(scene.sdf)
    g = evaluate.scene_globals(scene, compiled, codegen.scene_uniforms(scene, compiled, width,
                                                                       height))
    F32 = np.float32
    px, py = np.meshgrid(np.arange(width, dtype=F32), np.arange(height, dtype=F32))
    fragCoord = np.stack([px + 0.5, g.u_resolution[1] - py - 0.5], axis=-1).reshape(-1, 2)
    rd = cameraRay(g, fragCoord)
    hit = march(g, g.u_camPos, rd)
    i = np.nonzero(~(hit[:, 0] < 0.0))[0]
    out = np.zeros((width * height, 3), F32)
    p = g.u_camPos + rd[i] * hit[i, 0:1]
    n = getNormal(g, p)
    for first, count in _batches(samples, batch or 16):
        if i.size:
            out[i] += referenceSums(g, p, n, fragCoord[i], first, count, bits)
        if progress is not None:
            progress((first + count) / samples)
    return out.reshape(height, width, 3)


def monte_carlo(scene, width: int, height: int, *, samples: int = 4096,
                layers=("shadow", "ao"), backend: str = "gl", batch: int | None = None,
                progress=None) -> dict:
    """The reference's layers as float32 (height, width) arrays by name, plus "hit" (bool: the
    camera ray hit a surface). An error layer is the approximation (the scene's own shadow or
    ao view) minus the reference, 0 where nothing is hit."""
    layers = check_layers(layers)
    sums = reference_sums(scene, width, height, samples=samples, layers=layers,
                          backend=backend, batch=batch, progress=progress)
    count = sums[..., 2]
    hit = count > 0
    safe = np.where(hit, count, np.float32(1.0))
    ref = {"shadow": np.where(hit, sums[..., 0] / safe, 0.0).astype(np.float32),
           "ao": np.where(hit, sums[..., 1] / safe, 0.0).astype(np.float32)}
    out = {"hit": hit}
    for a in layers:
        if a in ERROR_OF:
            approx = approximation(scene, width, height, ERROR_OF[a], backend)
            out[a] = np.where(hit, approx - ref[ERROR_OF[a]], 0.0).astype(np.float32)
        else:
            out[a] = ref[a]
    return out


def approximation(scene, width: int, height: int, view: str, backend: str = "gl") -> np.ndarray:
    """The scene's shadow or ao view as float32 (height, width): what the reference judges.
    One ray per pixel (shading.aa = 1), since the reference shades each pixel's centre."""
    import copy

    from . import render_scene

    if getattr(scene.shading, "aa", 1) != 1:
        scene = copy.copy(scene)
        scene.shading = copy.copy(scene.shading)
        scene.shading.aa = 1
    gl = backend if backend in ("numpy", "auto") else "gl"
    return render_scene(scene, width, height, view=view, backend=gl, dtype="float32")[..., 0]


def error_picture(error: np.ndarray, hit: np.ndarray, error_range: float,
                  counted: np.ndarray | None = None) -> np.ndarray:
    """uint8 (height, width, 3): a signed error as the error views draw it (errorRamp of
    error / error_range, misses black, the colour bar at the right edge), through the views'
    NumPy twins. Surface pixels outside `counted` (if given) are dark grey."""
    from ..library import quantize
    from ..library.views import colorBar, errorRamp, inColorBar

    h, w = error.shape
    F32 = np.float32
    color = np.where(hit[..., None], errorRamp(error.astype(F32) / F32(error_range)), F32(0.0))
    if counted is not None:
        color = np.where((hit & ~counted)[..., None], F32(0.3), color)

    class Frame:   # the two uniforms the colour bar reads
        u_resolution = np.array([w, h], F32)

    px, py = np.meshgrid(np.arange(w, dtype=F32), np.arange(h, dtype=F32))
    frag = np.stack([px + 0.5, F32(h) - py - 0.5], axis=-1).reshape(-1, 2)
    bar = inColorBar(Frame, frag)
    flat = color.reshape(-1, 3)
    flat[bar] = colorBar(Frame, frag[bar])
    return quantize(flat.reshape(h, w, 3))


def layer_picture(name: str, value: np.ndarray, hit: np.ndarray, scene) -> np.ndarray:
    """A layer as an 8-bit picture: shadow / ao as grey (the value, linear, as their views),
    an error layer as the error view's heat map."""
    from ..library import quantize

    if name in ERROR_OF:
        return error_picture(value, hit, scene.shading.error_range)
    return quantize(np.repeat(value[..., None], 3, axis=-1))


def save_reference(path, scene, width: int, height: int, *, samples: int = 4096,
                   layers=("shadow",), backend: str = "gl", batch: int | None = None,
                   progress=None) -> None:
    """Compute the reference and write it atomically: .png (and the other 8-bit formats) one
    layer as a picture; .npy one layer as float32 (height, width); .npz every layer and "hit"."""
    from .image import FLOAT_FORMATS, PILLOW_FORMATS, atomic_write_bytes, image_bytes

    layers = check_layers(layers)
    ext = check_reference_path(path, layers)
    result = monte_carlo(scene, width, height, samples=samples, layers=layers, backend=backend,
                         batch=batch, progress=progress)
    if ext in PILLOW_FORMATS:
        data = image_bytes(layer_picture(layers[0], result[layers[0]], result["hit"], scene), ext)
    else:
        assert ext in FLOAT_FORMATS
        buf = io.BytesIO()
        if ext == ".npy":
            np.save(buf, result[layers[0]])
        else:
            np.savez(buf, **{a.replace("-", "_"): result[a] for a in layers}, hit=result["hit"])
        data = buf.getvalue()
    atomic_write_bytes(path, data)


def check_reference_path(path, layers) -> str:
    from pathlib import Path

    from .image import PILLOW_FORMATS

    ext = Path(path).suffix.lower()
    known = [*PILLOW_FORMATS, ".npy", ".npz"]
    if ext not in known:
        raise SceneError(f"a reference is written as {', '.join(known)}", str(path))
    if len(layers) > 1 and ext != ".npz":
        raise SceneError(f"holds one layer; write {' and '.join(layers)} to .npz", str(path))
    return ext
