"""Experiment: what do uniforms cost? The chapter scene rendered by sdfray's compute shader as
is (every knob a uniform), with groups of scalar uniforms baked into constants, and by the
hand-written shader, in one process, interleaved. Prints median ms per variant.

    python -m benchmarks.uniform_cost [WxH]
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import numpy as np

from sdfray import codegen
from sdfray.render.gl import GLRenderer

from . import timing
from .chapter_scene import chapter_scene

LOOP_COUNTS = ["u_maxSteps", "u_shadowSteps", "u_aoSamples", "u_lightCount"]
MARCH_SHADOW_FLOATS = [
    "u_shadowMint",
    "u_shadowMinStep",
    "u_shadowMaxStep",
    "u_shadowHitEps",
    "u_hitEps",
    "u_maxDist",
]
GROUPS = {
    "loop counts": LOOP_COUNTS,
    "march+shadow floats": MARCH_SHADOW_FLOATS,
    "features+view": ["u_features", "u_view"],
    "march/shadow/AO constants": LOOP_COUNTS
    + MARCH_SHADOW_FLOATS
    + [
        "u_normalEps",
        "u_aoStart",
        "u_aoStep",
        "u_aoDecay",
        "u_aoStrength",
        "u_shadowMaxDist",
    ],
}


# structural experiments: what else costs, beyond uniforms (text substitutions)
STRUCTURAL = {
    "no shadow view sum": (
        "    r.shadow = shadowWeight > 0.0 ? r.shadow / shadowWeight : 1.0;",
        "    r.shadow = 1.0;",
    ),
}


def bake(source: str, uniforms: dict, names) -> str:
    for name in names:
        m = re.search(rf"uniform (float|int) {name};", source)
        if not m:
            continue
        v = uniforms[name]
        lit = str(int(v)) if m.group(1) == "int" else codegen.glsl_float(v)
        source = source.replace(m.group(0), f"const {m.group(1)} {name} = {lit};")
    return source


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks.uniform_cost",
                                 description="What do uniforms cost? The chapter scene with "
                                 "every knob a uniform, with groups baked in, and hand-written.")
    ap.add_argument("size", nargs="?", default="640x360", help="WxH (default: 640x360)")
    w, h = (int(v) for v in ap.parse_args(argv).size.split("x"))
    r = GLRenderer.shared()
    ctx = r.ctx
    scene = chapter_scene()
    compiled = codegen.compile_sdf(scene.sdf)
    base = codegen.compose(compiled, "compute")
    u = codegen.scene_uniforms(scene, compiled, w, h)
    scalars = [n for n, v in u.items() if isinstance(v, (int, float))]
    hand = (
        "#version 430\n#define COMPUTE\n"
        + (Path(__file__).parent / "peers" / "chapter.glsl").read_text()
    )
    variants = {"sdfray (uniforms)": base}
    variants.update({f"baked: {k}": bake(base, u, v) for k, v in GROUPS.items()})
    variants["baked: all scalars"] = bake(base, u, scalars)
    for name, (old, new) in STRUCTURAL.items():
        if old in base:
            variants[f"baked + {name}"] = bake(base.replace(old, new), u, scalars)
            variants[f"uniforms + {name}"] = base.replace(old, new)
    variants["hand-written"] = hand
    tex = ctx.texture((w, h), 4, dtype="f1")
    progs = {}
    for name, src in variants.items():
        prog = ctx.compute_shader(src)
        if name == "hand-written":
            prog["iResolution"].value = (w, h)
        else:
            r.set_uniforms(prog, u)
            if "u_tileOffset" in prog:
                prog["u_tileOffset"].value = (0, 0)
        progs[name] = prog

    def draw(prog):
        tex.bind_to_image(0, read=False, write=True)
        prog.run((w + 7) // 8, (h + 7) // 8)

    samples = {k: [] for k in progs}
    for _ in range(3):
        for prog in progs.values():
            draw(prog)
    for _ in range(15):
        for name, prog in progs.items():
            samples[name].append(timing.time_gl(ctx, lambda p=prog: draw(p)))
    print(f"{r.info['renderer']}, {w}x{h}")
    hand_ms = np.median(samples["hand-written"])
    for name, s in samples.items():
        print(f"  {name:28s} {np.median(s):8.3f} ms  x{np.median(s) / hand_ms:.2f}")
    readback(ctx, tex, w, h)


def readback(ctx, tex, w, h):
    """Frame-to-host: the ways to bring an RGBA8 image into a NumPy array."""
    fbo = ctx.framebuffer(color_attachments=[tex])
    pbo = ctx.buffer(reserve=w * h * 4)
    out = np.empty((h, w, 4), np.uint8)
    ways = {
        "texture.read_into (glGetTexImage)": lambda: tex.read_into(out),
        "framebuffer.read_into (glReadPixels)": lambda: fbo.read_into(out, components=4),
        "glReadPixels -> PBO -> map": lambda: (
            fbo.read_into(pbo, components=4),
            pbo.read_into(out),
        ),
    }
    for name, fn in ways.items():
        fn()
        ms = [timing.time_wall(fn) for _ in range(15)]
        print(f"  {name:40s} {np.median(ms):7.3f} ms")


if __name__ == "__main__":
    main()
