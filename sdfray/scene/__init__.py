"""The scene layer: pure Python objects, no GL.

Every operation registered in OPS (each primitive, boolean and transform, by the decorator of its
factory) is exported here under its own name, so a new primitive needs no line in this file."""

from . import custom, instances, operators, primitives, shapes2d, transforms  # noqa: F401
from .animation import Keyframes, camera_path, moving_instances, orbit, turntable
from .camera import Camera
from .color import color_ramp
from .errors import SceneError
from .instances import spheres
from .light import DirectionalLight, PointLight
from .material import DEFAULT_MATERIAL, Material, material
from .params import Param
from .scene import Fog, Scene, Shading
from .sdf import OPS, SDF
from .settings import MAX_LIGHTS, VIEWS

#: the factories of the registered operations, by name: sphere, union, translate, orient, ...
OPERATIONS = {name: spec.factory for name, spec in OPS.items() if spec.kind != "material"}
globals().update(OPERATIONS)
# the 2D shapes (circle, rectangle, polygon, ...): their own registry, shapes2d.OPS2
OPERATIONS_2D = shapes2d.FACTORIES
globals().update(OPERATIONS_2D)

__all__ = [
    "Camera",
    "color_ramp",
    "Keyframes",
    "camera_path",
    "moving_instances",
    "orbit",
    "turntable",
    "SceneError",
    "MAX_LIGHTS",
    "DirectionalLight",
    "PointLight",
    "DEFAULT_MATERIAL",
    "Material",
    "material",
    "Param",
    "VIEWS",
    "Fog",
    "Scene",
    "Shading",
    "OPS",
    "SDF",
    "spheres",
    *OPERATIONS,
    *OPERATIONS_2D,
]
