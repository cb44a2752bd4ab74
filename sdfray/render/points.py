"""Point queries on the GPU: ``sceneSDF(p)`` for an array of points, through the compute entry
main_points.glsl (storage buffers in and out). The GL twin of Scene.distance / material_at,
used by the oracle tests to compare the generated GLSL with the NumPy evaluation directly.
Reuses the shared GLRenderer's context, program cache and uniform setter."""

from __future__ import annotations

import numpy as np

from .. import codegen
from .gl import GLRenderer, GLUnavailable, ShaderBuildError

LOCAL_SIZE = 64  # main_points.glsl's local_size_x
MAX_GROUPS = 65535  # the smallest GL_MAX_COMPUTE_WORK_GROUP_COUNT a GL 4.3 driver may have
CHUNK = LOCAL_SIZE * MAX_GROUPS


def points_program(renderer: GLRenderer, compiled: codegen.CompiledScene,
                   entry: str = "points"):
    """The compiled compute program of a point-query entry: "points" (main_points.glsl) or
    "bricks" (main_bricks.glsl, the grid sampling of mesh export)."""
    renderer.make_current()
    if not renderer.has_compute:
        raise GLUnavailable(
            f"point queries need compute shaders (GL 4.3); this context is "
            f"{renderer.info['version']}"
        )
    source = codegen.compose(compiled, entry)
    key = codegen.source_hash(source + entry)
    prog = renderer.programs.get(key)
    if prog is None:
        try:
            prog = renderer.ctx.compute_shader(source)
        except Exception as e:
            raise ShaderBuildError(
                f"generated points shader failed to compile (a bug in sdfray): {e}"
            ) from None
        renderer.programs[key] = prog
        renderer.compile_count += 1
    return prog


def gl_scene_sdf(
    scene,
    points,
    *,
    renderer: GLRenderer | None = None,
    compiled: codegen.CompiledScene | None = None,
) -> np.ndarray:
    """``sceneSDF(p)`` evaluated by the GPU at points (..., 3): float32 (..., 2) =
    (distance, material id)."""
    renderer = renderer or GLRenderer.shared()
    compiled = compiled or codegen.compile_sdf(scene.sdf)
    p = np.asarray(points, dtype=np.float32)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"points must have shape (..., 3), got {p.shape}")
    flat = p.reshape(-1, 3)
    prog = points_program(renderer, compiled)
    renderer.set_uniforms(prog, codegen.scene_uniforms(scene, compiled, 1, 1))
    renderer.bind_instances(compiled.program)
    ctx = renderer.ctx
    out = np.empty((flat.shape[0], 2), np.float32)
    for start in range(0, flat.shape[0], CHUNK):
        chunk = flat[start : start + CHUNK]
        n = chunk.shape[0]
        padded = np.zeros((n, 4), np.float32)  # std430 vec4: 16-byte stride
        padded[:, :3] = chunk
        src = ctx.buffer(padded.tobytes())
        dst = ctx.buffer(reserve=n * 8)
        try:
            src.bind_to_storage_buffer(0)
            dst.bind_to_storage_buffer(1)
            if "u_pointCount" in prog:
                prog["u_pointCount"].value = n
            prog.run((n + LOCAL_SIZE - 1) // LOCAL_SIZE)
            ctx.memory_barrier()
            out[start : start + n] = np.frombuffer(dst.read(), np.float32).reshape(n, 2)
        finally:
            src.release()
            dst.release()
    return out.reshape(p.shape[:-1] + (2,))
