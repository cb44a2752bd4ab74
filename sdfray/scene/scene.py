"""Scene: the SDF tree plus camera, lights, fog and shading settings."""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field

from .camera import Camera
from .color import parse_color
from .errors import SceneError
from .light import DirectionalLight, PointLight
from .material import DEFAULT_MATERIAL, Material
from .params import Param, check_number, value_of
from .paths import set_path
from .sdf import SDF, require_sdf
from .settings import MAX_LIGHTS, feature_bits, setting, settings_of, toggle, toggles_of


@dataclass
class Fog:
    """Exponential fog: fogAmount = 1 - exp(-density * distance)."""

    density: float = setting(0.0, "u_fogDensity", "density", section="fog", hi=0.3,
                             nice_max=True, step=0.001,
                             help="fogAmount = 1 - exp(-density * distance)")
    color: tuple = setting((0.6, 0.7, 0.8), "u_fogColor", "colour", section="fog", color=True,
                           help="the fog's colour")

    def validate(self, where="fog"):
        self.density = float(value_of(check_number(self.density, f"{where}.density",
                                                   nonnegative=True)))
        self.color = parse_color(value_of(self.color), f"{where}.color")


_MARCH = dict(group="Sphere tracing", positive=True)
_SHADOW = dict(group="Shadow march", positive=True)
_AO = dict(group="Ambient occlusion")
_OUTPUT = dict(group="Output", positive=True)
_REFERENCE = dict(group="Monte Carlo reference", positive=True)


@dataclass
class Shading:
    """Every constant of the chapter (defaults = the chapter's code) and a toggle per feature.
    Each field declares its uniform, label, help and slider range once (see settings.py)."""

    # feature toggles: one bit of u_features each, in this order
    diffuse: bool = toggle(True, "diffuse", "Lambert: max(dot(n, l), 0)",
                           on="with diffuse", off="no diffuse")
    specular: bool = toggle(True, "specular", "Blinn-Phong: pow(max(dot(n, h), 0), shininess)",
                            on="with specular", off="no specular")
    shadows: bool = toggle(True, "shadows",
                           "march toward each light; soft unless 'hard shadows' is on",
                           on="with shadows", off="no shadows")
    hard_shadows: bool = toggle(False, "hard shadows",
                                "any hit on the way to the light is full shadow",
                                on="hard shadows", off="soft shadows")
    ao: bool = toggle(True, "ambient occlusion", "5 samples along the normal, 1 - strength * occ",
                      on="with AO", off="no AO")
    fog: bool = toggle(True, "fog", "mix toward the fog colour by 1 - exp(-density * distance)",
                       on="with fog", off="no fog")
    # sphere tracing
    max_steps: int = setting(256, "u_maxSteps", "steps", lo=8, hi=1024,
                             help="sphere-tracing iteration cap", **_MARCH)
    max_dist: float = setting(100.0, "u_maxDist", "max distance", lo=1.0, hi=500.0, log=True,
                              help="rays stop (miss) beyond this distance", **_MARCH)
    hit_eps: float = setting(0.001, "u_hitEps", "hit epsilon", lo=1e-5, hi=0.05, log=True,
                             help="|d| below this is a hit", **_MARCH)
    # normals: central differences
    normal_eps: float = setting(0.001, "u_normalEps", "epsilon", lo=1e-5, hi=0.05, log=True,
                                group="Normals", positive=True,
                                help="central differences, six taps (chapter: 0.001)")
    # soft shadows: res = min(res, k*h/t); t += clamp(h, min_step, max_step)
    shadow_k: float = setting(8.0, None, "default k", section="shadows", lo=1.0, hi=64.0,
                              positive=True,
                              help="soft shadow k of the lights set to 'auto' (no k of their "
                                   "own): res = min(res, k*h/t)")
    shadow_steps: int = setting(64, "u_shadowSteps", "steps", lo=1, hi=256,
                                help="chapter: 64", **_SHADOW)
    shadow_offset: float = setting(2.0, "u_shadowOffset", "offset", lo=0.0, hi=10.0,
                                   group="Shadow march",
                                   help="the shadow ray starts this many hit epsilons off the "
                                        "surface, along the normal (0: the chapter's ro = p, "
                                        "which speckles where the hit lies inside the surface)")
    shadow_mint: float = setting(0.02, "u_shadowMint", "start (mint)", lo=0.001, hi=0.5,
                                 log=True, help="where the shadow ray starts", **_SHADOW)
    shadow_maxt: float = setting(20.0, "u_shadowMaxDist", "max t (sun)", lo=1.0, hi=200.0,
                                 log=True, help="how far a directional light's shadow ray goes "
                                                "(point lights: their distance)", **_SHADOW)
    shadow_min_step: float = setting(0.02, "u_shadowMinStep", "min step", lo=0.001, hi=0.5,
                                     log=True, help="t += clamp(h, min step, max step)",
                                     **_SHADOW)
    shadow_max_step: float = setting(0.1, "u_shadowMaxStep", "max step", lo=0.01, hi=2.0,
                                     log=True, help="t += clamp(h, min step, max step)",
                                     **_SHADOW)
    shadow_hit_eps: float = setting(0.001, "u_shadowHitEps", "hit epsilon", lo=1e-5, hi=0.05,
                                    log=True, help="h below this stops the shadow ray",
                                    **_SHADOW)
    # ambient occlusion: h = start + step*i, weight *= decay, 1 - strength*occ
    ao_samples: int = setting(5, "u_aoSamples", "samples", lo=1, hi=16, help="chapter: 5", **_AO)
    ao_start: float = setting(0.01, "u_aoStart", "start", lo=0.0, hi=0.2,
                              help="h = start + step * i", **_AO)
    ao_step: float = setting(0.12, "u_aoStep", "step", lo=0.005, hi=0.5,
                             help="h = start + step * i", **_AO)
    ao_decay: float = setting(0.95, "u_aoDecay", "decay", lo=0.5, hi=1.0,
                              help="weight *= decay (chapter: 0.95)", **_AO)
    ao_strength: float = setting(3.0, "u_aoStrength", "strength", section="ao", hi=10.0,
                                 nice_max=True, help="ao = 1 - strength * occ")
    # output
    gamma: float = setting(2.2, "u_gamma", "gamma", lo=1.0, hi=3.0,
                           help="2.2; 1.0 = linear output", **_OUTPUT)
    depth_max: float = setting(20.0, "u_depthMax", "depth white at", lo=1.0, hi=200.0, log=True,
                               help="the distance the depth view shows as white", **_OUTPUT)
    # the Monte Carlo reference (sdfray reference) and the error views that compare with it
    reference_samples: int = setting(16, "u_refSamples", "samples per frame", lo=1, hi=256,
                                     help="reference samples per pixel and light in the error "
                                          "views (sdfray reference --samples: many more)",
                                     **_REFERENCE)
    reference_ao_distance: float = setting(0.5, "u_refAoDistance", "AO distance", lo=0.05,
                                           hi=5.0, log=True,
                                           help="the reference AO: the cosine-weighted share of "
                                                "the hemisphere with no surface this near (the "
                                                "chapter's AO samples reach 0.49)",
                                           **_REFERENCE)
    reference_steps: int = setting(1024, "u_refSteps", "steps", lo=16, hi=4096,
                                   help="sphere-tracing steps of a reference ray; one still "
                                        "grazing a surface after them counts as blocked",
                                   **_REFERENCE)
    reference_seed: int = setting(0, "u_refSeed", "seed", lo=0, hi=1000, step=1,
                                  help="the reference's random numbers: same seed, same samples",
                                  group="Monte Carlo reference")
    error_range: float = setting(0.5, "u_errorRange", "error at full colour", lo=0.01, hi=1.0,
                                 log=True, help="the shadow-error and ao-error views saturate "
                                                "at this signed difference", **_REFERENCE)

    def validate(self, where="shading"):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            w = f"{where}.{f.name}"
            if "toggle" in f.metadata:
                if not isinstance(v, bool):
                    raise SceneError(f"must be true or false, got {v!r}", w)
                continue
            positive = f.metadata["setting"].positive
            v = value_of(check_number(v, w, positive=positive, nonnegative=True))
            if isinstance(f.default, int):
                if v != int(v):
                    raise SceneError(f"must be a whole number, got {v}", w)
                v = int(v)
                if v > 100000:
                    raise SceneError(f"must be at most 100000, got {v}", w)
            setattr(self, f.name, v if isinstance(f.default, int) else float(v))

    @property
    def features(self) -> int:
        """The u_features bitmask (a FEATURE_<NAME> bit per toggle)."""
        return sum(bit for name, bit in feature_bits(self).items() if getattr(self, name))


Shading.TOGGLES = tuple(f.name for f, _ in toggles_of(Shading))


@dataclass
class Scene:
    """What to render. ``Scene(sdf, camera=..., lights=[...], fog=..., shading=...)``."""

    sdf: SDF
    camera: Camera = field(default_factory=Camera)
    lights: list = field(default_factory=lambda: [PointLight()])
    fog: Fog = field(default_factory=Fog)
    shading: Shading = field(default_factory=Shading)
    ambient: tuple | float = setting(0.15, "u_ambient", "ambient colour", section="ao", color=True,
                                     help="ambient light (scaled by AO)")
    background: tuple | None = setting(None, "u_background", "background", section="fog",
                                       color=True, help="what a ray that hits nothing sees "
                                                        "(None: the fog colour)")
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
        ``materials[i].shininess`` (i = the material id, as `materials()` lists them;
        ``default_material.color`` is ``materials[0].color``). Strings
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
             backend: str = "gl", specialize: bool = False, aovs=()):
        """Render and write atomically (a temporary file, then rename), in the format of the
        extension: .png, .jpg, .webp, .tif, .bmp (8-bit), or linear float32 .exr, .npy, .npz;
        aovs=("depth", "normals") adds those layers to an .exr or .npz (README "Command
        line" says what each holds)."""
        from ..render.output import save_render

        save_render(path, self, width, height, view=view, backend=backend,
                    specialize=specialize, aovs=tuple(aovs))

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


def as_scene(thing: Scene | SDF) -> Scene:
    """A Scene as it is; a bare shape in a Scene with the default camera and light (what a
    scene file's `scene = sr.sphere(1)` and a notebook's bare shape both mean)."""
    if isinstance(thing, Scene):
        return thing
    require_sdf(thing, "scene")
    return Scene(thing)


def declared_settings(scene: Scene | None = None):
    """Every declared knob as (setting path, field, Setting, value), in panel order: shading,
    fog, then the scene's own (ambient, background); value is None without a scene."""
    for attr, cls in (("shading", Shading), ("fog", Fog), (None, Scene)):
        owner = None if scene is None else (scene if attr is None else getattr(scene, attr))
        for f, s in settings_of(cls):
            path = f.name if attr is None else f"{attr}.{f.name}"
            yield path, f, s, (None if owner is None else getattr(owner, f.name))
