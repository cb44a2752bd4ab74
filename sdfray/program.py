"""The scene tree lowered once into a Program: flat lists of steps, one per generated function.

Every decision about the tree is taken here and nowhere else: which GLSL function implements a
node (the OpSpec registry says), hard or smooth boolean, the limited variant of a domain
operator, which point a distance bound reads, and the material numbering. sdfray.codegen
prints a Program as GLSL; sdfray.library.evaluate runs the same steps through the NumPy twins
found by the GLSL names the steps carry, so the oracle runs the generated program itself.

There are two "algebras", the types a generated function carries through the tree:
``sceneSDF`` carries vec2(distance, material id) through opUnion & co (cheap: it runs in every
march step), ``sceneMaterial`` carries a Surface through surfUnion & co (blended materials; it
runs once per pixel). Both are the same steps; only the combinations' names differ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .grid import Grid
from .grid_gpu import build_instances_grid
from .scene.errors import SceneError
from .scene.instances import unique_rows
from .scene.material import DEFAULT_MATERIAL, Material
from .scene.params import Param
from .scene.sdf import SDF, Scaled, deep_recursion
from .scene.shapes2d import lower_sweep


@dataclass(frozen=True)
class Slot:
    """A value computed by an earlier step, or the input point ``p``, by its GLSL name."""

    name: str


P = Slot("p")


@dataclass(frozen=True)
class Algebra:
    """What one generated function carries through the tree."""

    type: str       # the GLSL type of a value: "vec2" or "Surface"
    dist: str       # the field holding its distance: "x" or "d"
    prefix: str     # how its combinations are named: "op" (opUnion) or "surf" (surfUnion)

    def combine_fn(self, glsl: str) -> str:
        """The algebra's variant of a combination named in the registry as opXxx."""
        return glsl if self.prefix == "op" else self.prefix + glsl[2:]


SDF_ALGEBRA = Algebra("vec2", "x", "op")
SURFACE_ALGEBRA = Algebra("Surface", "d", "surf")


@dataclass(frozen=True)
class Step:
    """``out = fn(*args)``: one statement of a generated function.

    kind: "leaf"     a primitive's distance, tagged with `material` as a value of the algebra
          "point"    the mapped point (vec3) a domain operator's child is evaluated at
          "point2", "pair2", "dist2"  a 2D profile's point (vec2), a polygon's running
                     (squared distance, sign) (vec2) and a 2D distance (float); see
                     sdfray.scene.shapes2d
          "combine"  a hard boolean of two values
          "smooth"   a smooth boolean of two values; its last argument is k
          "bound"    a copy of the value args[0] whose distance is replaced by
                     fn(distance of args[0], *args[1:])
          "instances" the nearest of an InstanceSet's copies (fn = sceneInstances<j>):
                     vec2(distance, material id) in either algebra
    args: the Slots first, then the values (numbers, Params, Scaled or tuples of them).
    """

    kind: str
    fn: str
    args: tuple
    out: str
    material: int = 0


@dataclass(frozen=True)
class Function:
    """One generated function: its algebra, its steps in order, the slot it returns."""

    algebra: Algebra
    steps: tuple[Step, ...]
    result: str


@dataclass(frozen=True, eq=False)
class InstanceSet:
    """The copies of one instances node: the shape (in its own frame, as a Function of the vec2
    algebra) and the grid that places them, which is data (textures), not code."""

    index: int          # j of sceneInstances<j>, instanceShape<j>, u_inst<j>...
    shape: Function
    radius: float       # a ball of this radius about the shape's origin holds it
    grid: Grid
    solid: bool = False  # the shape is that ball (sr.spheres): a copy's distance is its ball's
    k: float = 0.0      # > 0: a smooth union of the copies (the grid's lists reach k farther)


@dataclass(frozen=True)
class Program:
    """A scene tree, lowered: what codegen prints and the NumPy backend runs."""

    sdf: Function                   # sceneSDF(p) -> vec2(distance, material id)
    material: Function | None       # sceneMaterial(p) -> Surface; None when only hard
    #                                 booleans are used: the nearest side's id from sceneSDF
    materials: tuple[Material, ...]  # the material table: id -> Material, 0 the default
    used_materials: frozenset[int]  # the ids some primitive is drawn with
    params: tuple[Param, ...]       # the tree's Params, first use first
    primitives: int                 # how many leaves: getNormal unrolls small scenes
    instances: tuple[InstanceSet, ...] = ()


#: instance sets of at most this many copies are lowered as an ordinary union of their copies:
#: faster below this size on both an H100 and llvmpipe (benchmarks/instances.py)
INLINE_INSTANCES = 32


def copies_as_union(shape: SDF, data, k: float = 0.0) -> SDF:
    """The copies of an instances node written out as the tree they stand for: each scaled,
    turned (axis and angle of its quaternion), moved and coloured, then a union of them all."""
    from .scene.operators import union

    copies = []
    for i in range(len(data)):
        s = shape.scale(float(data.scales[i])) if data.scales[i] != 1.0 else shape
        if data.rotations is not None:
            x, y, z, w = (float(v) for v in data.rotations[i])
            axis_length = math.sqrt(x * x + y * y + z * z)
            if axis_length > 1e-12:
                angle = math.degrees(2.0 * math.atan2(axis_length, w))
                s = s.rotate(angle, (x / axis_length, y / axis_length, z / axis_length))
        s = s.translate(tuple(float(v) for v in data.positions[i]))
        if data.colors is not None:
            s = s.material(color=tuple(float(v) for v in data.colors[i]))
        copies.append(s)
    return copies[0] if len(copies) == 1 else union(*copies, k=k)


#: a hard union of more than this many moved copies of one shape becomes an instance set: the
#: union written out is faster to draw on llvmpipe, but its compile time and the driver's memory
#: grow with it (1,000 spheres: 37 s to compile on llvmpipe; 5,000 crashed its compiler)
UNION_AS_INSTANCES = 500


def union_operands(node: SDF) -> list[SDF]:
    """The shapes of a chain of hard unions (`a | b | c ...`, any nesting), in order; found
    without recursion, since a chain of thousands is as deep as it is long."""
    out, stack = [], [node]
    while stack:
        n = stack.pop()
        if n.op == "union" and not is_smooth(n.args["k"]):
            stack.extend(reversed(n.children))
        else:
            out.append(n)
    return out


def copies_as_instances(shapes: list[SDF]) -> list[SDF]:
    """The shapes with each large group of moved copies of one shape (and one material),
    `shape.translate(offset)`, replaced by one instances node: a union of thousands of spheres
    written in Python becomes scene data, as sr.spheres would make it."""
    from .scene.errors import SceneError
    from .scene.instances import instances

    groups: dict[tuple, list[int]] = {}
    for i, s in enumerate(shapes):
        key = _copy_key(s)
        if key is not None:
            groups.setdefault(key, []).append(i)
    replaced: dict[int, SDF | None] = {}
    for (template, material), members in groups.items():
        if len(members) <= UNION_AS_INSTANCES:
            continue
        offsets = [_moved(shapes[i]).args["offset"] for i in members]
        try:
            copies = instances(template, offsets, inline=False)
        except SceneError:  # unbounded shapes stay as they are
            continue
        replaced[members[0]] = copies if material is None else copies.material(material)
        replaced.update({i: None for i in members[1:]})
    return [replaced.get(i, s) for i, s in enumerate(shapes) if replaced.get(i, s) is not None]


def _moved(s: SDF) -> SDF:
    return s.children[0] if s.op == "material" else s


def _copy_key(s: SDF):
    """(shape, material) of a moved copy `[material(]shape.translate(numbers)[)]`, else None."""
    material = s.args["material"] if s.op == "material" else None
    moved = _moved(s)
    if moved.op != "translate" or any(isinstance(v, (Param, Scaled)) for v in moved.args["offset"]):
        return None
    return moved.children[0], material


#: the last few trees lowered, by identity: a frame asks for the same tree's Program several
#: times (codegen, the material table, the panel) and trees are never changed in place
_RECENT: list[tuple[SDF, Program]] = []
_RECENT_SIZE = 8


def lower(sdf: SDF) -> Program:
    """The Program of a scene tree (walked once, depth first, children in order)."""
    for tree, program in _RECENT:
        if tree is sdf:
            return program
    program = _lower(sdf)
    _RECENT.insert(0, (sdf, program))
    del _RECENT[_RECENT_SIZE:]
    return program


#: the deepest nesting of operators lowering takes (chains of hard unions are lowered as lists
#: and do not count): it recurses once per level, and Python's stack ends near 10,000 levels
MAX_DEPTH = 5000
#: the most steps a shader's scene function may have. Measured on llvmpipe (2 cores), the
#: compile's memory grows faster than the steps: 750 steps (250 different spheres) 0.7 GB and
#: 15 s, 1,500 steps 1.9 GB and 42 s, 3,000 steps (1,000 spheres) 6.2 GB and 150 s; twice that
#: is beyond most machines (the compiler then dies of it: a segfault or the OOM killer)
MAX_SHADER_STEPS = 3000


def check_depth(sdf: SDF) -> None:
    """SceneError, before any recursion, for a tree nested deeper than MAX_DEPTH."""
    stack, deepest = [(sdf, 1)], 0
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if deepest > MAX_DEPTH:
            raise SceneError(f"the shape tree nests more than {MAX_DEPTH:,} operators deep; "
                             f"sdfray lowers at most that many (combine shapes side by side "
                             f"with sr.union(a, b, c, ...) rather than inside each other)", "sdf")
        chain = node.op == "union" and not is_smooth(node.args.get("k", 0))
        stack.extend((c, depth + (0 if chain and c.op == "union" else 1))
                     for c in node.children)


def check_shader_budget(program: Program) -> None:
    """SceneError, before a GL compile, for a scene function over MAX_SHADER_STEPS."""
    n = len(program.sdf.steps)
    if n > MAX_SHADER_STEPS:
        raise SceneError(
            f"the shader would have {n:,} steps ({program.primitives:,} primitives); the GL "
            f"compiler's memory grows faster than that (3,000 steps took 6 GB), so sdfray "
            f"stops at {MAX_SHADER_STEPS:,}: make copies of one shape an instance set "
            f"(sr.instances, sr.spheres), or render a still with --backend numpy (slow, "
            f"little memory)", "sdf")


def _lower(sdf: SDF) -> Program:
    check_depth(sdf)
    lowering = _Lowering()
    with deep_recursion():  # `a | b | c | ...` trees are as deep as they are long
        result = lowering.node(sdf, P, 0)
    steps = tuple(lowering.steps)
    scene_sdf = Function(SDF_ALGEBRA, steps, result.name)
    blends = any(step.kind == "smooth" for step in steps)  # a smooth boolean mixes materials
    return Program(
        sdf=scene_sdf,
        material=in_algebra(scene_sdf, SURFACE_ALGEBRA) if blends else None,
        materials=tuple(lowering.materials),
        used_materials=frozenset(s.material for s in steps if s.kind == "leaf")
        | lowering.instance_materials,
        params=tuple(sdf.params()),
        # the cost of a scene: its leaves and its 2D profiles' steps (a polygon's edges)
        primitives=sum(1 for s in steps if s.kind in ("leaf", "dist2", "pair2")),
        instances=tuple(lowering.instance_sets),
    )


def in_algebra(function: Function, algebra: Algebra) -> Function:
    """The same steps carrying another type: only the combinations change name."""
    steps = tuple(replace(s, fn=algebra.combine_fn(s.fn)) if s.kind in ("combine", "smooth")
                  else s for s in function.steps)  # fmt: skip
    return Function(algebra, steps, function.result)


def is_smooth(k) -> bool:
    """A boolean with this k is smooth: k > 0, or a Param (its value may become > 0 live)."""
    return isinstance(k, Param) or k > 0.0


class _Lowering:
    """One walk of the tree, appending steps in the order the GLSL statements run."""

    def __init__(self, materials: list[Material] | None = None):
        self.steps: list[Step] = []
        self.materials: list[Material] = [DEFAULT_MATERIAL] if materials is None else materials
        self.instance_sets: list[InstanceSet] = []
        self.instance_materials: frozenset[int] = frozenset()  # ids drawn by instances

    def step(self, kind: str, fn: str, args: list, prefix: str, material: int = 0) -> Slot:
        # slots are numbered in one sequence, points ("p") and values ("d") alike
        out = f"{prefix}{len(self.steps) + 1}"
        self.steps.append(Step(kind, fn, tuple(args), out, material))
        return Slot(out)

    def material_id(self, m: Material) -> int:
        # first use numbers a material; one equal to the default material is id 0
        if m not in self.materials:
            self.materials.append(m)
        return self.materials.index(m)

    def node(self, node: SDF, p: Slot, mat_id: int) -> Slot:
        spec = node.spec
        if spec.kind == "primitive":
            return self.step("leaf", spec.glsl, [p, *spec.pack(node.args)], "d", mat_id)
        if spec.kind == "material":
            return self.node(node.children[0], p, self.material_id(node.args["material"]))
        if node.op == "union" and not is_smooth(node.args["k"]):
            operands = union_operands(node)
            if len(operands) > UNION_AS_INSTANCES:  # many copies of one shape: instance them
                return self.union_of(copies_as_instances(operands), p, mat_id)
        if spec.kind == "combine":
            a = self.node(node.children[0], p, mat_id)
            b = self.node(node.children[1], p, mat_id)
            k = node.args["k"]
            if is_smooth(k):
                return self.step("smooth", spec.extra["smooth"], [a, b, k], "d")
            return self.step("combine", spec.glsl, [a, b], "d")
        if spec.kind == "domain":
            return self.domain(node, p, mat_id)
        if spec.kind == "instances":
            return self.instances(node, p, mat_id)
        if spec.kind == "sweep":  # a solid of 2D profiles: their steps, then its leaf
            return lower_sweep(self, node, p, mat_id)
        if spec.kind == "custom":  # the user's GLSL function (sdfray.scene.custom)
            a = node.args
            return self.step("leaf", a["name"], [p, *a["values"]], "d", mat_id)
        raise TypeError(f"cannot lower a {spec.kind!r} node ({node.op})")

    def union_of(self, shapes: list[SDF], p: Slot, mat_id: int) -> Slot:
        """A hard union of the shapes, folded left as `a | b | c` is."""
        out = self.node(shapes[0], p, mat_id)
        for s in shapes[1:]:
            out = self.step("combine", "opUnion", [out, self.node(s, p, mat_id)], "d")
        return out

    def domain(self, node: SDF, p: Slot, mat_id: int) -> Slot:
        """Map the point, evaluate the child there, correct the child's distance."""
        spec = node.spec
        q = p
        if spec.point:
            packed = spec.pack(node.args)
            fn = spec.point
            if spec.extra.get("limited") and len(packed) > 1:
                fn = spec.extra["limited"]
            q = self.step("point", fn, [p, *packed], "p")
        child = self.node(node.children[0], q, mat_id)
        if not spec.bound:
            return child
        uses_p = [p] if spec.bound_uses_p else []
        return self.step("bound", spec.bound, [child, *uses_p, *spec.bound_pack(node.args)], "d")

    def instances(self, node: SDF, p: Slot, mat_id: int) -> Slot:
        """The copied shape becomes a Function of its own (lowered with this material table);
        the copies' arrays become a grid of candidate lists; per-instance colours become
        materials. A few copies are faster written out as an ordinary union (measured: README
        "Large scenes")."""
        data = node.args["data"]
        inline, k = node.args.get("inline"), float(node.args.get("k", 0.0))
        # a smooth set written out would fold in the copies' order, not by distance: data
        if inline or (inline is None and k == 0.0 and len(data) <= INLINE_INSTANCES):
            return self.node(copies_as_union(node.children[0], data, k), p, mat_id)
        sub = _Lowering(self.materials)
        result = sub.node(node.children[0], P, mat_id)
        if sub.instance_sets:
            raise TypeError("instances of instances are not supported")
        shape = Function(SDF_ALGEBRA, tuple(sub.steps), result.name)
        ids = None
        if data.colors is None:
            used = {s.material for s in sub.steps if s.kind == "leaf"}
        else:  # one material per distinct colour, with the inherited material's highlight
            base = self.materials[mat_id]
            colours, inverse = unique_rows(data.colors)
            table = [self.material_id(replace(base, color=tuple(float(c) for c in colour)))
                     for colour in colours]  # fmt: skip
            ids = np.asarray(table, np.float32)[inverse.reshape(-1)]
            used = set(table)
        self.instance_materials |= frozenset(used)
        copied = node.children[0]  # a sphere filling its ball (sr.spheres): lists are pruned
        solid = copied.op == "sphere" and copied.args["radius"] == node.args["radius"]
        grid = build_instances_grid(data.positions, data.scales, node.args["radius"],
                                    data.rotations, ids, solid=solid, blend=k)  # fmt: skip
        j = len(self.instance_sets)
        self.instance_sets.append(InstanceSet(j, shape, node.args["radius"], grid, solid, k))
        return self.step("instances", f"sceneInstances{j}", [p], "d")
