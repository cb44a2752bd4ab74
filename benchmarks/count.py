"""Counted work: SDF evaluations per pixel in each stage, from an instrumented build of
sdfray's own shader (the sceneSDF it generates, wrapped to count calls)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from sdfray import codegen
from sdfray.render.gl import GLRenderer

STAGES = ("march", "normal", "shadow", "ao")


def instrumented_source(scene) -> str:
    compiled = codegen.compile_sdf(scene.sdf)
    counter = (
        "int g_evals = 0;\nvec2 sceneSDF(vec3 p) { g_evals++; return sceneSDFUncounted(p); }\n\n"
    )
    glsl = compiled.glsl.replace("vec2 sceneSDF(vec3 p) {", "vec2 sceneSDFUncounted(vec3 p) {")
    # the counting wrapper goes before sceneMaterial, which may call sceneSDF
    glsl = glsl.replace(
        "Surface sceneMaterial(vec3 p) {", counter + "Surface sceneMaterial(vec3 p) {"
    )
    if "g_evals++" not in glsl:
        raise RuntimeError("the generated scene no longer has the shape count.py expects")
    counted = replace(compiled, glsl=glsl)
    main = (Path(__file__).parent / "peers" / "count_main.glsl").read_text()
    parts = [
        ("scene", counted.glsl) if n == "{scene}" else (n, codegen.library_source(n))
        for n in codegen.LIBRARY
    ]
    return "#version 430\n" + "".join(f"// ==== {n} ====\n{t}\n" for n, t in parts) + main, counted


def count_evaluations(scene, width: int, height: int) -> dict:
    r = GLRenderer.shared()
    source, counted = instrumented_source(scene)
    prog = r.ctx.compute_shader(source)
    r.set_uniforms(prog, codegen.scene_uniforms(scene, counted, width, height))
    buf = r.ctx.buffer(reserve=width * height * 16)
    buf.bind_to_storage_buffer(1)
    prog.run((width + 7) // 8, (height + 7) // 8)
    r.ctx.memory_barrier()
    counts = np.frombuffer(buf.read(), np.uint32).reshape(height * width, 4).astype(np.int64)
    buf.release()
    per_stage = {s: float(counts[:, i].mean()) for i, s in enumerate(STAGES)}
    per_stage["total"] = float(counts.sum(axis=1).mean())
    return {"per_pixel": per_stage, "total": int(counts.sum()), "pixels": width * height}
