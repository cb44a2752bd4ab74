"""Run one peer at one size in this process and print one JSON line. The runner starts a new
process per peer so that no peer warms another's caches.

    python -m benchmarks.peer sdfray-compute 1920x1080 --scene chapter --repeats 20 --image out.npy
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

# honest compile times: no driver shader caches between runs
os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
os.environ.setdefault("__GL_SHADER_DISK_CACHE", "0")

from . import timing  # noqa: E402

PEERS = (
    "sdfray-compute",
    "sdfray-compute-baked",
    "sdfray-fragment",
    "hand-compute",
    "hand-fragment",
    "numpy",
    "numba",
    "sdfray-numpy",
)
HERE = Path(__file__).parent


def make_scene(name: str, max_steps: int | None):
    from .chapter_scene import chapter_scene, sphere_field

    if name == "chapter":
        scene = chapter_scene()
    elif name == "default":
        from sdfray.default_scene import default_scene

        scene = default_scene()
    elif name.startswith("field:"):
        scene = sphere_field(int(name.split(":")[1]))
    else:
        raise SystemExit(f"unknown scene {name!r}")
    if max_steps:
        scene.shading.max_steps = max_steps
    return scene


def run_sdfray_gl(mode, scene, w, h, repeats, specialize=False):
    from sdfray.render.gl import GLRenderer

    r = GLRenderer()
    t0 = time.perf_counter()
    frame = r.prepare(scene, w, h, mode=mode, specialize=specialize)
    frame.draw(0)
    r.ctx.finish()
    compile_ms = (time.perf_counter() - t0) * 1e3
    render, host = [], []
    for _ in range(repeats):
        if len(frame.tiles) == 1:
            render.append(timing.time_gl(r.ctx, lambda: frame.draw(0)))
            host.append(timing.time_wall(lambda: frame.read(0)))
        else:  # tiled: time all tiles' draws, then all reads
            render.append(
                sum(
                    timing.time_gl(r.ctx, lambda i=i: frame.draw(i))
                    for i in range(len(frame.tiles))
                )
            )
            host.append(
                timing.time_wall(lambda: r.render(scene, w, h, mode=mode, specialize=specialize))
                - render[-1]
            )
    image = r.render(scene, w, h, mode=mode, specialize=specialize)
    return image, compile_ms, render, host, r.info["renderer"]


def run_hand_gl(mode, w, h, repeats):
    import moderngl

    from sdfray.render.gl import VERTEX_SHADER

    ctx = moderngl.create_context(standalone=True, backend="egl")
    src = (HERE / "peers" / "chapter.glsl").read_text()
    t0 = time.perf_counter()
    tex = ctx.texture((w, h), 4, dtype="f1")
    if mode == "compute":
        prog = ctx.compute_shader("#version 430\n#define COMPUTE\n" + src)
        prog["iResolution"].value = (w, h)

        def draw():
            tex.bind_to_image(0, read=False, write=True)
            prog.run((w + 7) // 8, (h + 7) // 8)
    else:
        prog = ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader="#version 430\n" + src)
        prog["iResolution"].value = (w, h)
        fbo = ctx.framebuffer(color_attachments=[tex])
        vao = ctx.vertex_array(prog, [])

        def draw():
            fbo.use()
            ctx.viewport = (0, 0, w, h)
            vao.render(moderngl.TRIANGLES, vertices=3)

    draw()
    ctx.finish()
    compile_ms = (time.perf_counter() - t0) * 1e3
    rgba = np.empty((h, w, 4), np.uint8)

    def read():
        ctx.memory_barrier()
        tex.read_into(rgba)

    render = [timing.time_gl(ctx, draw) for _ in range(repeats)]
    host = [timing.time_wall(read) for _ in range(repeats)]
    read()
    image = rgba[:, :, :3] if mode == "compute" else rgba[::-1, :, :3]
    return image, compile_ms, render, host, ctx.info["GL_RENDERER"]


def run_cpu(fn, w, h, repeats):
    t0 = time.perf_counter()
    fn(min(w, 64), min(h, 36))  # JIT / warm-up
    compile_ms = (time.perf_counter() - t0) * 1e3
    render, image = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        image = fn(w, h)
        render.append((time.perf_counter() - t0) * 1e3)
    return image, compile_ms, render, [0.0] * repeats, "cpu"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks.peer")
    ap.add_argument("peer", choices=PEERS)
    ap.add_argument("size")
    ap.add_argument("--scene", default="chapter")
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--max-steps", type=int, default=None)
    ap.add_argument("--image", help="save the image as .npy here")
    a = ap.parse_args(argv)
    w, h = (int(v) for v in a.size.split("x"))
    peer = a.peer
    if peer.startswith("sdfray-") and peer != "sdfray-numpy":
        scene = make_scene(a.scene, a.max_steps)
        image, comp, render, host, renderer = run_sdfray_gl(
            peer.split("-")[1], scene, w, h, a.repeats, specialize=peer.endswith("-baked")
        )
    elif peer.startswith("hand-"):
        if a.scene != "chapter":
            raise SystemExit("the hand-written peers exist for the chapter scene only")
        image, comp, render, host, renderer = run_hand_gl(peer.split("-")[1], w, h, a.repeats)
    else:
        if peer == "numpy":
            from .peers.numpy_chapter import render as fn
        elif peer == "numba":
            from .peers.numba_chapter import render as fn
        else:
            from sdfray.library import render_reference

            scene = make_scene(a.scene, a.max_steps)
            fn = lambda w, h: render_reference(scene, w, h)  # noqa: E731
        if peer in ("numpy", "numba") and a.scene != "chapter":
            raise SystemExit("the NumPy and Numba peers exist for the chapter scene only")
        image, comp, render, host, renderer = run_cpu(fn, w, h, a.repeats)
    if a.image:
        np.save(a.image, np.ascontiguousarray(image))
    print(
        json.dumps(
            {
                "peer": peer,
                "size": a.size,
                "scene": a.scene,
                "renderer": renderer,
                "compile_ms": comp,
                "render_ms": timing.summary(render),
                "to_host_ms": timing.summary(host),
                "max_steps": a.max_steps,
            }
        )
    )
    sys.stdout.flush()


if __name__ == "__main__":
    main()
