"""How the NumPy twins are found: a twin is a public function, named like its GLSL function,
defined in the ``.py`` beside the ``.glsl`` file. There is no hand-kept table to update."""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType


def twins_of(*modules: ModuleType) -> dict[str, Callable]:
    """{GLSL name: twin} of the functions the modules define (in definition order; a name
    defined in two modules is taken from the first)."""
    out: dict[str, Callable] = {}
    for module in modules:
        for name, obj in vars(module).items():
            if callable(obj) and getattr(obj, "__module__", None) == module.__name__ \
                    and not name.startswith("_") and name[0].islower():  # fmt: skip
                out.setdefault(name, obj)
    return out
