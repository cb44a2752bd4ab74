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
#: shading.tone_map values, in order
TONE_MAPS = ("none", "reinhard", "aces")
_REFERENCE = dict(group="Monte Carlo reference", positive=True)


#: whole-number settings and the values they may take (a slider may show fewer: aa's goes to 4)
WHOLE_RANGES = {"aa": (1, 8), "outlier_aa": (1, 8), "outlier_rounds": (1, 8),
                "tone_map": (0, len(TONE_MAPS) - 1), "slice_axis": (0, 2)}


@dataclass
class Shading:
    """Every constant of the chapter and a toggle per feature; the defaults are the library's
    (`Shading.chapter()` is the chapter's code). Each field declares its uniform, label, help
    and slider range once (see settings.py)."""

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
                                on="hard shadows", off="soft shadows",
                                needs=("shadows",))
    ao: bool = toggle(True, "ambient occlusion", "5 samples along the normal, 1 - strength * occ",
                      on="with AO", off="no AO")
    fog: bool = toggle(True, "fog", "mix toward the fog colour by 1 - exp(-density * distance)",
                       on="with fog", off="no fog")
    # techniques beside the chapter's (Shading.chapter() turns them all off)
    improved_shadows: bool = toggle(True, "improved soft shadow",
                                    "uses the previous step's distance to place the closest "
                                    "approach between samples (off: the chapter's k*h/t)",
                                    on="improved shadow", off="chapter shadow",
                                    needs=("shadows", "!hard_shadows"))
    # on by default: 9 dB closer to the Monte Carlo reference than the one-sided shadow (README
    # "Picture quality"); the dots it left in detailed instanced scenes the outlier pass takes
    two_sided_shadows: bool = toggle(True, "two-sided penumbra",
                                     "the improved shadow's penumbra reaches inside the hard "
                                     "shadow's edge, as an area light's does (off: it ends "
                                     "there, as the chapter's)", on="two-sided penumbra",
                                     off="outer penumbra",
                                     needs=("shadows", "!hard_shadows",
                                            "improved_shadows"))
    tetra_normals: bool = toggle(True, "tetrahedral normals",
                                 "4 taps on a tetrahedron (off: the chapter's 6 central "
                                 "differences)", on="tetra normals", off="central normals")
    cone_ao: bool = toggle(True, "cone AO",
                           "visible fraction along several cones around the normal (off: the "
                           "chapter's 5 samples along the normal)", on="cone AO",
                           off="chapter AO", needs=("ao",))
    srgb: bool = toggle(True, "sRGB output",
                        "the exact sRGB curve, the inverse of how '#rrggbb' colours are read "
                        "(off: pow(c, 1/gamma), the chapter's)", on="sRGB output",
                        off="pow(1/gamma) output")
    aa_edges: bool = toggle(True, "AA edges only",
                            "supersample only pixels whose samples differ in depth, plane or "
                            "material (off: every pixel)", on="AA edges only",
                            off="AA every pixel", needs=("aa>1",))
    aa_outliers: bool = toggle(True, "AA outliers",
                               "a pixel that differs from all 8 neighbours is shaded again, "
                               "with them, at 'outlier samples' (aa > 1)",
                               on="AA outliers", off="no outlier pass",
                               needs=("aa>1",))
    # sphere tracing
    max_steps: int = setting(256, "u_maxSteps", "steps", lo=8, hi=1024,
                             help="sphere-tracing iteration cap", **_MARCH)
    max_dist: float = setting(100.0, "u_maxDist", "max distance", lo=1.0, hi=500.0, log=True,
                              help="rays stop (miss) beyond this distance", **_MARCH)
    hit_eps: float = setting(0.001, "u_hitEps", "hit epsilon", lo=1e-5, hi=0.05, log=True,
                             help="|d| below this is a hit", **_MARCH)
    march_relax: float = setting(1.6, "u_marchRelax", "over-relaxation", lo=1.0, hi=1.9,
                                 help="step omega*h, back to h where the spheres stop "
                                      "overlapping (1: plain sphere tracing)", **_MARCH)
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
    shadow_step_growth: float = setting(0.1, "u_shadowStepGrowth", "max step growth", lo=0.0,
                                        hi=0.5, help="the max step grows to this fraction of "
                                                     "t, so the ray reaches max t (chapter: 0)",
                                        group="Shadow march")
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
    ao_radius: float = setting(0.5, "u_aoRadius", "cone reach", lo=0.05, hi=2.0, log=True,
                               positive=True, help="cone AO: how far the cones look",
                               group="Ambient occlusion")
    ao_directions: int = setting(5, "u_aoDirections", "cones", lo=1, hi=16,
                                 help="cone AO: the normal, then a ring 45 degrees off it",
                                 group="Ambient occlusion", positive=True)
    # output
    gamma: float = setting(2.2, "u_gamma", "gamma", lo=1.0, hi=3.0,
                           help="pow(c, 1/gamma) when sRGB output is off (the chapter's); "
                                "1.0 = linear output", **_OUTPUT)
    tone_map: int = setting(0, "u_toneMap", "tone mapping", lo=0, hi=2, group="Output",
                            help="0 none (clip at 1), 1 Reinhard c/(1+c), 2 ACES (Narkowicz's "
                                 "fit)")
    aa: int = setting(2, "u_aa", "anti-aliasing", lo=1, hi=4, group="Output", positive=True,
                      help="n x n samples per pixel (rotated grid); 1 = one ray per pixel")
    outlier_aa: int = setting(4, "u_aaOutlierSide", "outlier samples", lo=1, hi=8,
                              group="Output", positive=True,
                              help="n x n samples of an outlier pixel and of its 8 neighbours")
    outlier_rounds: int = setting(3, "u_aaOutlierRounds", "outlier rounds", lo=1, hi=4,
                                  group="Output", positive=True,
                                  help="how often the pass looks again: a pixel beside one "
                                       "shaded again can stand out in turn")
    outlier_contrast: float = setting(0.06, "u_aaOutlier", "outlier contrast", lo=0.01, hi=0.5,
                                      log=True, group="Output", positive=True,
                                      help="a pixel is an outlier where it differs from all 8 "
                                           "neighbours by more than this (0-1, its most "
                                           "different channel)")
    depth_max: float = setting(20.0, "u_depthMax", "depth white at", lo=1.0, hi=200.0, log=True,
                               help="the distance the depth view shows as white", **_OUTPUT)
    # the Monte Carlo reference (sdfray reference) and the error views that compare with it
    reference_samples: int = setting(16, "u_refSamples", "samples/frame", lo=1, hi=256,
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
    error_range: float = setting(0.5, "u_errorRange", "full-colour error", lo=0.01, hi=1.0,
                                 log=True, help="the shadow-error and ao-error views saturate "
                                                "at this signed difference", **_REFERENCE)
    # the slice view: the distance field on a plane, as contour lines
    # z by default: a vertical section facing the usual camera (looking along -z) cuts the
    # objects and the floor; the y = 0 plane lies along many scenes' floors, all surface
    slice_axis: int = setting(2, "u_sliceAxis", "plane faces", lo=0, hi=2, step=1,
                              group="Slice view", help="the slice view's plane is x = offset "
                                                       "(0), y = offset (1) or z = offset (2)")
    slice_offset: float = setting(0.0, "u_sliceOffset", "offset", lo=-5.0, hi=5.0, signed=True,
                                  group="Slice view", help="where the slice view's plane cuts "
                                                           "its axis")
    slice_spacing: float = setting(0.1, "u_sliceSpacing", "contour spacing", lo=0.01, hi=1.0,
                                   log=True, positive=True, group="Slice view",
                                   help="the slice view draws a contour line every this much "
                                        "distance")

    def validate(self, where="shading"):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            w = f"{where}.{f.name}"
            if "toggle" in f.metadata:
                if not isinstance(v, bool):
                    raise SceneError(f"must be true or false, got {v!r}", w)
                continue
            s = f.metadata["setting"]
            v = value_of(check_number(v, w, positive=s.positive, nonnegative=not s.signed))
            if isinstance(f.default, int):
                if v != int(v):
                    raise SceneError(f"must be a whole number, got {v}", w)
                v = int(v)
                if v > 100000:
                    raise SceneError(f"must be at most 100000, got {v}", w)
            setattr(self, f.name, v if isinstance(f.default, int) else float(v))
        for name, (lo, hi) in WHOLE_RANGES.items():
            if not lo <= getattr(self, name) <= hi:
                raise SceneError(f"must be {lo} to {hi}, got {getattr(self, name)}",
                                 f"{where}.{name}")

    @classmethod
    def chapter(cls, **overrides) -> Shading:
        """The chapter's code, literally: six-tap normals, the k*h/t soft shadow marched from
        ro = p with t += clamp(h, 0.02, 0.1) for 64 steps, 5-sample AO, plain sphere tracing,
        pow(1/2.2) output, one ray per pixel. The library's defaults differ where a measurement
        showed the chapter's choice speckles, cuts shadows short or aliases (README "Picture
        quality")."""
        return cls(**{**PRESETS["chapter"], **overrides})

    def use_preset(self, name: str) -> None:
        """Set the fields a preset names (``"chapter"``: the chapter's code; ``"library"``: the
        library's defaults for the same fields), keeping every other field."""
        if name not in PRESETS:
            raise SceneError(f"unknown preset {name!r} (choose from {', '.join(PRESETS)})",
                             "preset")
        for field_name, value in PRESETS[name].items():
            setattr(self, field_name, value)

    @property
    def features(self) -> int:
        """The u_features bitmask (a FEATURE_<NAME> bit per toggle)."""
        return sum(bit for name, bit in feature_bits(self).items() if getattr(self, name))


Shading.TOGGLES = tuple(f.name for f, _ in toggles_of(Shading))

#: named sets of shading values: the chapter's code literally, and the library's defaults for
#: the same fields (what `--preset` and the viewer's preset control apply)
PRESETS = {"chapter": dict(improved_shadows=False, two_sided_shadows=False, tetra_normals=False,
                           cone_ao=False, srgb=False, aa_edges=False, aa_outliers=False,
                           march_relax=1.0,
                           shadow_offset=0.0, shadow_step_growth=0.0, tone_map=0, aa=1)}
PRESETS["library"] = {name: next(f.default for f in dataclasses.fields(Shading)
                                 if f.name == name) for name in PRESETS["chapter"]}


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
    time: float = setting(0.0, "u_time", "time (s)", section="time", lo=0.0, hi=10.0,
                          nice_max=True, step=0.01,
                          help="seconds: every animated value shows its value at this time "
                               "(the GLSL library's u_time)")
    # setting path -> Animation of each animated value (scene/animation.py); None: pinned
    animations: dict = field(default_factory=dict, init=False, repr=False, compare=False)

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
        self.time = float(value_of(check_number(self.time, "time")))
        from .animation import collect

        collect(self)   # animated values: into self.animations, their values at self.time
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
        for name in ("camera", "lights", "fog", "shading", "param_values", "animations"):
            setattr(trial, name, copy.copy(getattr(self, name)) if name == "animations"
                    else copy.deepcopy(getattr(self, name)))
        pin = path.replace("default_material.", "materials[0].")
        for sc in (trial, self):
            if pin in sc.animations:   # a value set by hand stops moving
                sc.animations[pin] = None
        set_path(trial, path, value)
        set_path(self, path, value)

    def at(self, t: float) -> Scene:
        """The scene at time t (seconds): every animated value evaluated at t, `time` = t.
        The shape tree is shared (or differs only in material values), so it renders with the
        same compiled program: only uniforms change. A failing animation raises SceneError
        naming t and the setting."""
        s = copy.copy(self)
        for name in ("camera", "lights", "fog", "shading"):
            setattr(s, name, copy.deepcopy(getattr(self, name)))
        s.param_values = dict(self.param_values)
        s.animations = dict(self.animations)
        s.time = t
        s.validate()
        return s

    def animate(self, output, duration: float | None = None, fps: float = 30.0,
                size=(640, 360), **options):
        """Render frames 0 .. duration * fps and write `output` by its extension: .mp4 (H.264),
        .webm (VP9), .gif, or a PNG sequence ('frames/%05d.png'). Frames are kept in a frame
        folder (resumable: frames already done are not rendered again). Options: frames=(a, b),
        frame_dir, view, backend, ray (an address, or True for a local Ray), progress,
        encoder_preset (libx264's, for .mp4), crf (.mp4 0..51, .webm 0..63).
        Returns the animate.Result (frames rendered, reused, written). README "Animation"."""
        from ..animate import animate

        return animate(self, output, duration=duration, fps=fps, size=size, **options)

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

    # ---- meshes (sdfray/mesh) ------------------------------------------------------------------
    def mesh(self, **kwargs):
        """The scene's surface as a closed trimesh.Trimesh, its ground plane left out
        (keywords: resolution=256 or voxel=, bounds=, sharp=, faces=, ground=, colors=,
        backend=; see sdfray.mesh.to_mesh). Its quality report: mesh.metadata["sdfray"]."""
        from ..mesh import to_mesh

        return to_mesh(self, **kwargs)

    def save_mesh(self, path, **kwargs):
        """Mesh (keywords as mesh()) and write atomically in the format of the extension:
        .stl (binary), .obj, .ply, .glb, .3mf, .off. Returns the mesh."""
        from ..mesh import check_mesh_path, to_mesh, write_mesh

        check_mesh_path(path)   # before the work, which may be long
        mesh = to_mesh(self, **kwargs)
        write_mesh(mesh, path)
        return mesh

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

    def show(self, **kwargs):
        """The live viewer in a notebook cell (`sdfray.notebook.Widget`: every slider, orbit,
        view modes), displayed now and returned: ``w = scene.show(size=(640, 360))``."""
        from ..notebook import show

        return show(self, **kwargs)

    def to_json(self) -> str:
        from .serialize import scene_to_json

        return scene_to_json(self)

    @staticmethod
    def from_json(text: str) -> Scene:
        from .serialize import scene_from_json

        return scene_from_json(text)


def unused_setting(scene: Scene, path: str) -> str | None:
    """Why a setting changes nothing in this scene, or None: shading.shadow_k when every light
    sets its own (said by --set and by a sweep that found no difference)."""
    if path == "shading.shadow_k" and scene.lights and \
            all(light.shadow_k is not None for light in scene.lights):
        return "each light sets its own shadow_k; set lights[0].shadow_k instead"
    return None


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
