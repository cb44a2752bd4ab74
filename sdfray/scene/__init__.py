"""The scene layer: pure Python objects, no GL."""

from .camera import Camera
from .errors import SceneError
from .light import DirectionalLight, PointLight
from .material import DEFAULT_MATERIAL, Material, material
from .operators import difference, intersection, union
from .params import Param
from .primitives import (
    box,
    box_frame,
    capped_torus,
    capsule,
    cone,
    cylinder,
    ellipsoid,
    hex_prism,
    link,
    octahedron,
    plane,
    pyramid,
    rounded_box,
    sphere,
    torus,
    tri_prism,
)
from .scene import Fog, Scene, Shading
from .sdf import OPS, SDF
from .settings import MAX_LIGHTS, VIEWS
from .transforms import (
    bend,
    elongate,
    mirror,
    orient,
    repeat,
    rotate,
    round,
    scale,
    shell,
    translate,
    twist,
)

__all__ = [
    "Camera",
    "SceneError",
    "MAX_LIGHTS",
    "DirectionalLight",
    "PointLight",
    "DEFAULT_MATERIAL",
    "Material",
    "material",
    "difference",
    "intersection",
    "union",
    "Param",
    "box",
    "box_frame",
    "capped_torus",
    "capsule",
    "cone",
    "cylinder",
    "ellipsoid",
    "hex_prism",
    "link",
    "octahedron",
    "plane",
    "pyramid",
    "rounded_box",
    "sphere",
    "torus",
    "tri_prism",
    "VIEWS",
    "Fog",
    "Scene",
    "Shading",
    "OPS",
    "SDF",
    "bend",
    "elongate",
    "mirror",
    "orient",
    "repeat",
    "rotate",
    "round",
    "scale",
    "shell",
    "translate",
    "twist",
]
