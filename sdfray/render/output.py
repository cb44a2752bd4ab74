"""What an image file holds, rendered for its format.

8-bit formats (.png, .jpg, ...) hold the picture as the renderer stores it: encoded (the sRGB
curve, or the chapter's pow(1/gamma) with sRGB off), rounded to 8 bits. Float formats (.exr,
.npy, .npz) hold float32 layers for compositing:

    rgb      the view's colour, linear: rendered with no output encoding (sRGB off, gamma 1;
             tone mapping, when on, stays) and never rounded, so the encoding of rgb is the
             PNG's picture. Clamped to 0..1, as the PNG is (the shader clamps before encoding).
    depth    distance along the ray from the camera to the surface, in scene units (the depth
             view with its white point at shading.max_dist); rays that hit nothing: max_dist.
    normals  the world-space unit normal (x, y, z) of the surface (the normals view, n*0.5+0.5,
             decoded); rays that hit nothing: (0, 0, 0).
"""

from __future__ import annotations

import copy

import numpy as np

from . import render_scene
from .image import check_format, is_float_format


def linear_variant(scene):
    """A copy of `scene` that renders linear colour (sRGB off, gamma 1); it shares the SDF
    tree, so it compiles to the same program."""
    s = copy.deepcopy(scene, memo={id(scene.sdf): scene.sdf})
    s.shading.srgb = False
    s.shading.gamma = 1.0
    return s


def render_layers(scene, width: int, height: int, *, view: str = "beauty", aovs=(),
                  backend: str = "gl", specialize: bool = False, progress=None) -> dict:
    """Float32 layers: "rgb" (height, width, 3), and "depth" (height, width), "normals"
    (height, width, 3) when asked in aovs. One render per layer; progress(fraction) covers
    them all."""
    passes = [("rgb", view), *((a, a) for a in aovs)]
    base = linear_variant(scene)
    layers = {}
    for i, (name, pass_view) in enumerate(passes):
        s = base
        if name == "depth":   # white (1.0) at max_dist: value * max_dist is the distance
            s = copy.deepcopy(base, memo={id(base.sdf): base.sdf})
            s.shading.depth_max = s.shading.max_dist
        step = None if progress is None else (
            lambda f, i=i: progress((i + f) / len(passes)))
        v = render_scene(s, width, height, view=pass_view, backend=backend,
                         specialize=specialize, progress=step, dtype="float32")
        if name == "depth":
            v = v[..., 0] * np.float32(s.shading.max_dist)
        elif name == "normals":
            hit = np.any(v != 0.0, axis=-1, keepdims=True)  # a unit normal is never (-1,-1,-1)
            v = np.where(hit, v * np.float32(2.0) - np.float32(1.0), np.float32(0.0))
        layers[name] = v
        if progress is not None:
            progress((i + 1) / len(passes))
    return layers


def render_for_file(path, scene, width: int, height: int, *, view: str = "beauty", aovs=(),
                    backend: str = "gl", specialize: bool = False, progress=None):
    """What image.write_image(path, ...) takes for `path`'s format: the uint8 picture for an
    8-bit format, the float layers (render_layers) for .exr, .npy, .npz."""
    check_format(path, aovs=aovs)
    if is_float_format(path):
        return render_layers(scene, width, height, view=view, aovs=aovs, backend=backend,
                             specialize=specialize, progress=progress)
    image = render_scene(scene, width, height, view=view, backend=backend,
                         specialize=specialize, progress=progress)
    if progress is not None:
        progress(1.0)
    return image


def save_render(path, scene, width: int, height: int, **kwargs) -> None:
    """Render for `path`'s format and write it atomically (keywords as render_for_file)."""
    from .image import write_image

    check_format(path, aovs=kwargs.get("aovs", ()))   # before the render, which may be long
    write_image(path, render_for_file(path, scene, width, height, **kwargs))
