"""Headless OpenGL runtime: one shared EGL context per process (and one per EGL device or
thread where asked for), a program cache keyed by source hash, compute dispatch (GL 4.3) with a
fragment fallback, tiled rendering and RGBA8 readback."""

from __future__ import annotations

import threading

import numpy as np

from .. import codegen
from ..grid import off_powers_of_two
from ..scene.errors import SceneError
from ..scene.scene import Shading
from ..scene.settings import feature_bits

TILE = 4096          # largest tile edge: bounds GPU memory per dispatch and watchdog time
LOCAL_SIZE = 8       # main_compute.glsl's local_size_x/y

VERTEX_SHADER = """#version 430
// full-screen triangle from gl_VertexID; no vertex buffers needed
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
"""

NO_GL_HELP = ("no OpenGL context could be created through EGL ({}). Install Mesa's EGL and "
              "software GL (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri), "
              "or render with --backend numpy")


def software_rasteriser(ctx) -> bool:
    """A CPU rasteriser (Mesa llvmpipe, softpipe)."""
    name = ctx.info.get("GL_RENDERER", "").lower()
    return "llvmpipe" in name or "softpipe" in name


class GLUnavailable(SceneError):
    """No usable GL context on this machine (a setup problem, reported as one line)."""


class ShaderBuildError(RuntimeError):
    """A generated shader failed to compile: a bug in sdfray, with the driver's log."""


_current = threading.local()   # .renderer: the renderer whose context this thread has current


class GLRenderer:
    """Renders scenes with one standalone EGL context, created once and reused."""

    _shared: GLRenderer | None = None

    def __init__(self, device_index: int | None = None):
        """device_index: the EGL device to use, by its index among the devices EGL lists (every
        GPU of a host is visible to every process: an animation's Ray workers pick theirs so);
        None: EGL's default device."""
        try:
            import moderngl
        except ImportError as e:  # pragma: no cover - moderngl is a hard dependency
            raise GLUnavailable(NO_GL_HELP.format(e)) from None
        device = {} if device_index is None else {"device_index": int(device_index)}
        self.device_index = device_index
        try:
            # ask for 4.3 core (compute shaders); NVIDIA's EGL gives 3.3 unless asked
            self.ctx = moderngl.create_context(standalone=True, backend="egl", require=430,
                                               **device)
        except Exception:
            try:
                self.ctx = moderngl.create_context(standalone=True, backend="egl", **device)
            except Exception as e:
                first = str(e).splitlines()[0] if str(e) else repr(e)
                raise GLUnavailable(NO_GL_HELP.format(first)) from None
        _current.renderer = self   # a new context is made current on the thread that made it
        self.thread = threading.get_ident()   # the thread it was last made current on
        self.moderngl = moderngl
        self.has_compute = self.ctx.version_code >= 430
        # llvmpipe cuts every loop of an invocation short once its loops have run 65535
        # iterations in all, so there the compute path shades a pixel's samples one dispatch
        # each (main_compute.glsl)
        self.split_samples = software_rasteriser(self.ctx)
        self.programs: dict[str, object] = {}   # source hash -> program
        self.compile_count = 0
        self._textures: dict[tuple[int, int], object] = {}
        self._framebuffers: dict[tuple[int, int], object] = {}
        self._lists: dict[tuple[int, int], object] = {}   # pixel lists, per tile size
        self._vaos: dict[int, object] = {}      # id(program) -> empty vertex array
        # (grid, textures, whether they are the grid's own), newest first
        self._instance_textures: list[tuple[object, tuple, bool]] = []

    @classmethod
    def shared(cls) -> GLRenderer:
        if cls._shared is None:
            cls._shared = cls()
        cls._shared.make_current()
        return cls._shared

    def make_current(self) -> None:
        """Make this context the calling thread's current one. GL calls go to whichever context
        is current, and a process may hold several (an animation worker's on another EGL
        device, a check's own on a loader thread): each entry point calls this first."""
        if getattr(_current, "renderer", None) is not self:
            self.ctx.__enter__()   # eglMakeCurrent; the matching __exit__ is never needed
            _current.renderer = self
            self.thread = threading.get_ident()

    @property
    def info(self) -> dict:
        i = self.ctx.info
        return {"renderer": i["GL_RENDERER"], "version": i["GL_VERSION"],
                "vendor": i["GL_VENDOR"], "compute": self.has_compute}

    # ---- programs ------------------------------------------------------------------------
    def program(self, compiled: codegen.CompiledScene, mode: str, constants: dict | None = None):
        self.make_current()
        entry = "compute" if mode == "compute" else "fragment"
        source = codegen.compose(compiled, entry, constants)
        key = codegen.source_hash(source + entry)
        prog = self.programs.get(key)
        if prog is None:
            try:
                if mode == "compute":
                    prog = self.ctx.compute_shader(source)
                else:
                    prog = self.ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader=source)
            except Exception as e:
                raise ShaderBuildError(f"generated {entry} shader failed to compile "
                                       f"(a bug in sdfray): {e}") from None
            self.programs[key] = prog
            self.compile_count += 1
        return prog

    @staticmethod
    def set_uniforms(prog, uniforms: dict) -> None:
        for name, value in uniforms.items():
            if name not in prog:      # inactive uniforms are optimised away by the driver
                continue
            member = prog[name]
            if isinstance(value, list) and getattr(member, "array_length", 1) == 1:
                value = value[0]
            elif isinstance(value, list) and len(value) > member.array_length:
                value = value[: member.array_length]
            member.value = value

    # ---- rendering -----------------------------------------------------------------------
    def resolve_mode(self, mode: str) -> str:
        if mode == "auto":
            return "compute" if self.has_compute else "fragment"
        if mode == "compute" and not self.has_compute:
            raise GLUnavailable(f"compute shaders need GL 4.3; this context is "
                                f"{self.info['version']}")
        return mode

    def render(self, scene, width: int, height: int, *, view: str = "beauty",
               mode: str = "auto", compiled: codegen.CompiledScene | None = None,
               specialize: bool = False, progress=None, out: np.ndarray | None = None
               ) -> np.ndarray:
        """uint8 (height, width, 3), row 0 = top. Large images are rendered in tiles. `out`:
        an RGBA (height, width, 4) uint8 array the read-back may go into (then the result is
        a view of it; Frame.read says when)."""
        frame = self.prepare(scene, width, height, view=view, mode=mode, compiled=compiled,
                             specialize=specialize)
        if len(frame.tiles) == 1:
            frame.draw(0)
            return frame.read(0, out)[:, :, :3]   # a view of the RGBA read-back
        return frame.draw_all(width, height, np.uint8, progress)

    def prepare(self, scene, width: int, height: int, *, view: str = "beauty",
                mode: str = "auto", compiled: codegen.CompiledScene | None = None,
                specialize: bool = False) -> Frame:
        """Compile (or fetch from the cache) and set every uniform; drawing comes after.
        specialize=True bakes every scalar setting into the program (one compile per set of
        values; faster frames, see README "Performance")."""
        self.make_current()
        mode = self.resolve_mode(mode)
        compiled = compiled or codegen.compile_sdf(scene.sdf)
        uniforms = codegen.scene_uniforms(scene, compiled, width, height, view)
        constants = codegen.scalar_uniforms(uniforms) if specialize else None
        prog = self.program(compiled, mode, constants)
        self.set_uniforms(prog, uniforms)
        self.bind_instances(compiled.program)
        tiles = [(x0, y0, min(TILE, width - x0), min(TILE, height - y0))
                 for y0 in range(0, height, TILE) for x0 in range(0, width, TILE)]
        frame = Frame(self, prog, mode, tiles)
        frame.aa_side = int(uniforms.get("u_aa", 1)) if view == "beauty" else 1
        if mode == "compute" and self.split_samples and frame.aa_side > 1:
            frame.aa_passes = frame.aa_side ** 2 + 1
        # the outlier pass (outliers.glsl): its condition is aaOutlierPass()'s
        bit = feature_bits(Shading)["aa_outliers"]
        if frame.aa_side > 1 and uniforms["u_features"] & bit:
            frame.outlier_side = int(uniforms["u_aaOutlierSide"])
            frame.outlier_rounds = int(uniforms["u_aaOutlierRounds"])
            frame.outlier_contrast = float(uniforms["u_aaOutlier"])
        return frame

    def bind_instances(self, program) -> None:
        """Bind each instance set's three textures (data, grid cells, candidate lists) to the
        units its uniforms name (3j, 3j + 1, 3j + 2). The textures are uploaded once per grid
        and kept for the last few."""
        for s in program.instances:
            for unit, texture in enumerate(self._instance_data(s.grid)):
                texture.use(location=3 * s.index + unit)

    def _instance_data(self, grid) -> tuple:
        for known, textures, _ in self._instance_textures:
            if known is grid:
                return textures
        # a grid built on this context's GPU (sdfray/grid_gpu.py) brings its own textures,
        # which it releases itself: no read-back, no upload
        own = getattr(grid, "gl_textures", None)
        textures = own(self.ctx) if own is not None else None
        owned = textures is not None
        if not owned:
            textures = tuple(
                self.ctx.texture((img.shape[1], img.shape[0]), img.shape[2], data=img.tobytes(),
                                 dtype="f4" if img.dtype == np.float32 else "i4")
                for img in grid.textures())  # data RGBA32F, cells RGBA32I, list R32I
            for t in textures:
                t.filter = (self.moderngl.NEAREST, self.moderngl.NEAREST)
        self._instance_textures.insert(0, (grid, textures, owned))
        for _, old, theirs in self._instance_textures[4:]:
            if not theirs:
                for t in old:
                    t.release()
        del self._instance_textures[4:]
        return textures

    def _texture(self, w, h, dtype="f1", role="target"):
        """An RGBA texture per size, texel type and role (the target; the split samples'
        plan and sum) holding a w x h tile at its corner: its own sizes are never powers of
        two (grid.off_powers_of_two: on llvmpipe a 256 x 128 image after a 320 x 180 one
        compiled the program again), so the shaders take the tile's size from u_tileSize."""
        tex = self._textures.get((w, h, dtype, role))
        if tex is None:
            tex = self.ctx.texture((off_powers_of_two(w), off_powers_of_two(h)), 4, dtype=dtype)
            self._textures[(w, h, dtype, role)] = tex
        return tex

    def outliers_program(self):
        """The outlier pass's pass 0 (main_outliers.glsl), one per context."""
        prog = self.programs.get("outliers")
        if prog is None:
            prog = self.programs["outliers"] = self.ctx.compute_shader(codegen.outliers_source())
        return prog

    def _pixel_list(self, w, h):
        """A list of pixels of a w x h tile, for the passes that shade only some (the split
        samples, the outlier pass: main_compute.glsl's PixelList: the dispatch's group counts,
        the count, then an ivec2 per pixel), bound to binding 4."""
        buf = self._lists.get((w, h))
        if buf is None:
            buf = self._lists[(w, h)] = self.ctx.buffer(reserve=16 + 8 * w * h)
        buf.bind_to_storage_buffer(4)
        return buf

    def _framebuffer(self, w, h, dtype="f1", role="target"):
        fbo = self._framebuffers.get((w, h, dtype, role))
        if fbo is None:
            fbo = self.ctx.framebuffer(color_attachments=[self._texture(w, h, dtype, role)])
            self._framebuffers[(w, h, dtype, role)] = fbo
        return fbo

    # ---- float output (.exr, .npy): the values before the 8-bit store ---------------------
    def render_float(self, scene, width: int, height: int, *, view: str = "beauty",
                     specialize: bool = False, progress=None) -> np.ndarray:
        """float32 (height, width, 3), row 0 = top: what render() would store as RGBA8,
        unquantized. Drawn by the fragment path into an RGBA32F framebuffer (same GLSL), since
        the compute entry point's output image is rgba8; on llvmpipe by the compute path's
        split samples (even one), whose last pass leaves the mean in its RGBA32F sum."""
        split = self.split_samples and self.has_compute
        frame = self.prepare(scene, width, height, view=view,
                             mode="compute" if split else "fragment", specialize=specialize)
        frame.dtype = "f4"
        if split:
            frame.aa_passes = frame.aa_side ** 2 + 1
        return frame.draw_all(width, height, np.float32, progress)


class Frame:
    """One prepared image: draw(i) runs tile i on the GPU, read(i) brings it to the host as
    RGBA8 (height, width, 4), row 0 = top."""

    dtype = "f1"   # the target's texel type; "f4" (RGBA32F): render_float
    aa_side = 1    # samples per side of a pixel
    aa_passes = 0  # compute path: 0, one dispatch per tile; else this many (split samples)
    outlier_side = 0   # the outlier pass's samples per side; 0: no outlier pass
    outlier_rounds = 0  # ... its rounds
    outlier_contrast = 0.0  # ... and u_aaOutlier
    picture = "sum"     # compute path: the float image the last pass left the picture in

    def __init__(self, renderer: GLRenderer, prog, mode: str, tiles: list):
        self.renderer, self.prog, self.mode, self.tiles = renderer, prog, mode, tiles

    def draw_all(self, width: int, height: int, dtype, progress=None) -> np.ndarray:
        """Every tile drawn and read into one (height, width, 3) image."""
        out = np.empty((height, width, 3), dtype)
        for i, (x0, y0, tw, th) in enumerate(self.tiles):
            self.draw(i)
            out[y0 : y0 + th, x0 : x0 + tw] = self.read(i)[:, :, :3]
            if progress is not None:
                progress((i + 1) / len(self.tiles))
        return out

    def draw(self, i: int = 0) -> None:
        r, prog = self.renderer, self.prog
        r.make_current()
        x0, y0, w, h = self.tiles[i]
        if "u_tileOffset" in prog:
            prog["u_tileOffset"].value = (x0, y0)
        rounds = self.outlier_rounds if self.outlier_side else 0
        # the picture's float images: stage 0 writes picture 0, round r of the outlier pass
        # reads picture (r - 1) % 2 and writes picture r % 2
        pictures = ("sum", "next")
        if "u_tileSize" in prog:
            prog["u_tileSize"].value = (w, h)
        if self.mode == "compute":
            r._texture(w, h).bind_to_image(0, read=False, write=True)
            groups = ((w + LOCAL_SIZE - 1) // LOCAL_SIZE, (h + LOCAL_SIZE - 1) // LOCAL_SIZE)
            if "u_aaPass" in prog:
                # float output: the last pass leaves the mean in the picture image
                prog["u_aaFloat"].value = int(bool(self.aa_passes) and self.dtype == "f4")
                r._texture(w, h, "f4", "plan").bind_to_image(1, read=True, write=True)
            for stage in range(rounds + 1):
                if "u_aaStage" in prog:
                    prog["u_aaStage"].value = min(stage, 1)
                if "u_aaPass" in prog:
                    read = max(stage - 1, 0) % 2   # stage 0 writes picture 0 (its u_sum)
                    for binding, k in ((2, read), (3, 1 - read)):
                        r._texture(w, h, "f4", pictures[k]).bind_to_image(binding, read=True,
                                                                         write=True)
                if not stage and not self.aa_passes:   # the picture in one dispatch
                    if "u_aaPass" in prog:
                        prog["u_aaPass"].value = -1
                    prog.run(*groups)
                    r.ctx.memory_barrier()
                    continue
                # pass 0 over the tile lists the pixels with samples left (the outlier pass's
                # by a program of its own); then those alone
                listed = r._pixel_list(w, h)
                listed.write(np.array([0, 1, 1, 0], np.uint32).tobytes())
                if stage:
                    first = r.outliers_program()
                    first["u_aaOutlier"].value = self.outlier_contrast
                    first["u_tileSize"].value = (w, h)
                    first.run(*groups)
                else:
                    prog["u_aaPass"].value = 0
                    prog.run(*groups)
                r.ctx.memory_barrier()
                side = self.outlier_side if stage else self.aa_side
                for p in range(1, side ** 2 + 1) if self.aa_passes else (-1,):
                    prog["u_aaPass"].value = p
                    prog.run_indirect(listed)
                    r.ctx.memory_barrier()  # the next pass reads what this one stored
            self.picture = pictures[rounds % 2]
            return
        vao = r._vaos.get(id(prog))
        if vao is None:
            vao = r._vaos[id(prog)] = r.ctx.vertex_array(prog, [])
        # an outlier pass's pictures go to float targets, the last draw to the target. The
        # instance sets' units start at 0; moderngl binds each texture it creates on its
        # default unit (the last one), so u_first takes the one before and is bound after
        # the target exists
        unit = min(r.ctx.info["GL_MAX_TEXTURE_IMAGE_UNITS"], r.ctx.default_texture_unit) - 1
        for stage in range(rounds + 1):
            if "u_aaStage" in prog:
                prog["u_aaStage"].value = min(stage, 1)
            last = stage == rounds
            fbo = r._framebuffer(w, h, self.dtype if last else "f4",
                                 "target" if last else pictures[stage % 2])
            if stage:
                r._texture(w, h, "f4", pictures[(stage + 1) % 2]).use(location=unit)
                prog["u_first"].value = unit
            fbo.use()
            r.ctx.viewport = (0, 0, w, h)
            vao.render(r.moderngl.TRIANGLES, vertices=3)

    def read(self, i: int = 0, out: np.ndarray | None = None) -> np.ndarray:
        """Tile i as RGBA (h, w, 4), read into `out` if given (compute path: a C-contiguous
        array of that shape and the target's type, e.g. memory shared with another process)."""
        r = self.renderer
        r.make_current()
        _, _, w, h = self.tiles[i]
        if out is not None and self.mode == "compute":
            rgba = out
        else:
            rgba = np.empty((h, w, 4), np.float32 if self.dtype == "f4" else np.uint8)
        # glReadPixels through a framebuffer, for both paths: on an H100 it took 0.87 ms at
        # 1080p where glGetTexImage (texture.read) took 3.1 ms
        if self.mode == "compute":
            r.ctx.memory_barrier()
        role = self.picture if self.mode == "compute" and self.dtype == "f4" else "target"
        r._framebuffer(w, h, self.dtype, role).read_into(rgba, viewport=(0, 0, w, h), components=4,
                                                         dtype=self.dtype)  # fmt: skip
        # compute writes image row 0 = top; a fragment pass stores the bottom row first
        return rgba if self.mode == "compute" else rgba[::-1]
