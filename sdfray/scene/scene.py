"""Scene: the SDF tree plus camera, lights, fog and shading settings."""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field

from .camera import Camera
from .color import parse_color
from .errors import SceneError
from .light import MAX_LIGHTS, DirectionalLight, PointLight
from .material import DEFAULT_MATERIAL, Material
from .params import Param, check_number, value_of
from .paths import set_path
from .sdf import SDF, require_sdf


@dataclass
class Fog:
    """Exponential fog: fogAmount = 1 - exp(-density * distance)."""

    density: float = 0.0
    color: tuple = (0.6, 0.7, 0.8)

    def validate(self, where="fog"):
        self.density = float(value_of(check_number(self.density, f"{where}.density",
                                                   nonnegative=True)))
        self.color = parse_color(value_of(self.color), f"{where}.color")


@dataclass
class Shading:
    """Every constant of the chapter (defaults = the chapter's code) and a toggle per feature."""

    # feature toggles
    diffuse: bool = True
    specular: bool = True
    shadows: bool = True
    hard_shadows: bool = False
    ao: bool = True
    fog: bool = True
    # normals: central differences
    normal_eps: float = 0.001
    # soft shadows: res = min(res, k*h/t); t += clamp(h, min_step, max_step)
    shadow_k: float = 8.0
    shadow_steps: int = 64
    shadow_mint: float = 0.02
    shadow_maxt: float = 20.0        # for directional lights; point lights use their distance
    shadow_min_step: float = 0.02
    shadow_max_step: float = 0.1
    shadow_hit_eps: float = 0.001
    # ambient occlusion: h = start + step*i, weight *= decay, 1 - strength*occ
    ao_samples: int = 5
    ao_start: float = 0.01
    ao_step: float = 0.12
    ao_decay: float = 0.95
    ao_strength: float = 3.0
    # sphere tracing
    max_steps: int = 256
    max_dist: float = 100.0
    hit_eps: float = 0.001
    # output
    gamma: float = 2.2
    depth_max: float = 20.0          # distance drawn white in the depth view

    TOGGLES = ("diffuse", "specular", "shadows", "hard_shadows", "ao", "fog")
    POSITIVE = ("normal_eps", "shadow_k", "shadow_steps", "shadow_min_step", "shadow_max_step",
                "shadow_hit_eps", "shadow_mint", "max_steps", "max_dist", "hit_eps", "gamma",
                "depth_max")

    def validate(self, where="shading"):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            w = f"{where}.{f.name}"
            if f.name in self.TOGGLES:
                if not isinstance(v, bool):
                    raise SceneError(f"must be true or false, got {v!r}", w)
                continue
            v = value_of(check_number(v, w, positive=f.name in self.POSITIVE, nonnegative=True))
            if isinstance(f.default, int):
                if v != int(v):
                    raise SceneError(f"must be a whole number, got {v}", w)
                v = int(v)
                if v > 100000:
                    raise SceneError(f"must be at most 100000, got {v}", w)
            setattr(self, f.name, v if isinstance(f.default, int) else float(v))

    @property
    def features(self) -> int:
        """The u_features bitmask (FEATURE_* in uniforms.glsl)."""
        return sum(1 << i for i, name in enumerate(self.TOGGLES) if getattr(self, name))


VIEWS = ("beauty", "normals", "diffuse", "specular", "shadow", "ao", "fog", "depth", "steps",
         "material")


@dataclass
class Scene:
    """What to render. ``Scene(sdf, camera=..., lights=[...], fog=..., shading=...)``."""

    sdf: SDF
    camera: Camera = field(default_factory=Camera)
    lights: list = field(default_factory=lambda: [PointLight()])
    fog: Fog = field(default_factory=Fog)
    shading: Shading = field(default_factory=Shading)
    ambient: tuple | float = 0.15
    background: tuple | None = None      # None: the fog colour
    param_values: dict = field(default_factory=dict)   # overrides of Param values by name
    default_material: Material = DEFAULT_MATERIAL   # material 0: shapes that have none

    def __post_init__(self):
        self.validate()

    def validate(self):
        require_sdf(self.sdf, "scene.sdf")
        for name, cls in (("camera", Camera), ("fog", Fog), ("shading", Shading)):
            if not isinstance(getattr(self, name), cls):
                raise SceneError(f"expected a {cls.__name__}, got {getattr(self, name)!r}", name)
        if not isinstance(self.default_material, Material):
            raise SceneError(f"expected a Material, got {self.default_material!r}",
                             "default_material")
        self.camera.validate()
        self.fog.validate()
        self.shading.validate()
        self.lights = list(self.lights)
        if len(self.lights) > MAX_LIGHTS:
            raise SceneError(f"at most {MAX_LIGHTS} lights, got {len(self.lights)}", "lights")
        for i, light in enumerate(self.lights):
            if not isinstance(light, (PointLight, DirectionalLight)):
                raise SceneError(f"expected a PointLight or DirectionalLight, got {light!r}",
                                 f"lights[{i}]")
            light.validate(f"lights[{i}]")
        amb = value_of(self.ambient)
        if isinstance(amb, (int, float)) and not isinstance(amb, bool):
            amb = (amb, amb, amb)
        self.ambient = parse_color(amb, "ambient")
        self.background = (self.fog.color if self.background is None
                           else parse_color(value_of(self.background), "background"))
        params = {p.name: p for p in self.sdf.params()}
        for name, v in self.param_values.items():
            if name not in params:
                known = ", ".join(sorted(params)) or "none"
                raise SceneError(f"no Param named {name!r} (the scene has: {known})",
                                 f"params.{name}")
            self.param_values[name] = float(value_of(check_number(v, f"params.{name}")))

    # ---- parameters ---------------------------------------------------------------------
    def params(self) -> list[Param]:
        """The scene's Params with their current values."""
        return [dataclasses.replace(p, value=self.param_values.get(p.name, p.value))
                for p in self.sdf.params()]

    def set(self, path: str, value) -> None:
        """Set one value by path, as ``--set`` does: ``lights[0].position``, ``shading.shadow_k``,
        ``camera.fov``, ``fog.density``, ``ambient``, ``params.radius``, and
        ``materials[i].shininess`` (i = the material id, as `materials()` lists them). Strings
        are parsed. A value that fails validation raises SceneError and leaves the scene as
        it was."""
        trial = copy.copy(self)   # try it on a copy first: validate() may reject it
        for name in ("camera", "lights", "fog", "shading", "param_values"):
            setattr(trial, name, copy.deepcopy(getattr(self, name)))
        set_path(trial, path, value)
        set_path(self, path, value)

    def materials(self) -> list[Material]:
        """The material table: id 0 is the default material, then each material of the tree
        in the order codegen numbers them (first use, depth first)."""
        from ..program import lower  # the one numbering, shared with codegen

        return [self.default_material, *lower(self.sdf).materials[1:]]

    # ---- rendering (delegated to the runtimes) --------------------------------------------
    def render(self, width: int = 640, height: int = 360, *, view: str = "beauty",
               backend: str = "gl", specialize: bool = False):
        """The picture as a uint8 array (height, width, 3); row 0 is the top row.

        backend: "gl" (compute shader, fragment when GL < 4.3), "gl-compute", "gl-fragment",
        "numpy" (no GL) or "auto". specialize=True bakes every scalar setting into the GL
        program: faster frames, one compile per set of values (README "Performance")."""
        from ..render import render_scene

        return render_scene(self, width, height, view=view, backend=backend,
                            specialize=specialize)

    def save(self, path, width: int = 1280, height: int = 720, *, view: str = "beauty",
             backend: str = "gl", specialize: bool = False):
        """Render and write a PNG atomically (a temporary file, then rename)."""
        from ..render.image import write_png

        write_png(path, self.render(width, height, view=view, backend=backend,
                                    specialize=specialize))

    # ---- queries (NumPy, no GL) --------------------------------------------------------------
    def distance(self, points):
        """Signed distances at points, an array of shape (..., 3): float32, shape (...)."""
        from ..library import scene_distance

        return scene_distance(self, points)

    def material_at(self, points):
        """Material ids at points (..., 3): int32, shape (...); 0 is the default material."""
        from ..library import scene_material_at

        return scene_material_at(self, points)

    def _repr_png_(self):
        from ..render.image import png_bytes

        return png_bytes(self.render(640, 360))

    def to_json(self) -> str:
        from .serialize import scene_to_json

        return scene_to_json(self)

    @staticmethod
    def from_json(text: str) -> Scene:
        from .serialize import scene_from_json

        return scene_from_json(text)

