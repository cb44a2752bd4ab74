"""NumPy twin of uniforms.glsl and of the generated settings part: the GLSL globals every twin
reads.

GLSL functions read uniforms (``u_maxSteps``) and call the generated ``sceneSDF`` as globals.
Their twins take one explicit first argument ``g`` instead, a :class:`Globals` holding the same
names: ``u_maxSteps`` in GLSL is ``g.u_maxSteps`` in NumPy, ``sceneSDF(p)`` is
``g.sceneSDF(p)``. The values come from :func:`sdfray.codegen.scene_uniforms`, the one dict both
backends consume; each is converted as the GL driver stores it (int uniforms as Python ints,
everything else as float32 scalars or arrays).
"""

from __future__ import annotations

import re

import numpy as np

from .. import codegen

F32 = np.float32

#: the #defines of the generated "settings" part (MAX_LIGHTS, FEATURE_<NAME>, VIEW_<NAME>), read
#: from the same text the GLSL gets, so both sides see one declaration
DEFINES = {name: int(v) for name, v in
           re.findall(r"^#define (\w+) (\d+)$", codegen.library_source("settings"), re.M)}
globals().update(DEFINES)

# A zero the compiler cannot see through (GLSL: min(u_maxSteps, 0)); here simply 0.
ZERO = 0


def _glsl_int_uniforms() -> frozenset[str]:
    text = codegen.library_source("settings") + codegen.library_source("uniforms")
    return frozenset(re.findall(r"^\s*uniform\s+int\s+(\w+)", text, re.MULTILINE))


#: uniforms declared ``int`` in the settings and uniforms parts (all others are float, vecN or
#: arrays of them)
INT_UNIFORMS = _glsl_int_uniforms()


class Globals:
    """The uniforms of one frame as attributes, plus what codegen generates: the scene
    functions (``sceneSDF``, ``sceneMaterial``) and the ``#define``s of the scene code
    (``UNROLL_NORMALS``), set by
    :func:`sdfray.library.evaluate.scene_globals`."""

    UNROLL_NORMALS = 1

    def __init__(self, uniforms: dict):
        for name, value in uniforms.items():
            if name in INT_UNIFORMS:
                setattr(self, name, int(value))
            else:
                v = np.asarray(value, dtype=F32)
                setattr(self, name, v[()] if v.ndim == 0 else v)
        self.sceneSDF = None
        self.sceneMaterial = None
        self.sceneShadowSDF = None


def featureOn(g: Globals, bit: int) -> bool:
    return (g.u_features & bit) != 0
