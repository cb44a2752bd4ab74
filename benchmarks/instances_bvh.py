"""The BVH that instance sets used before the grid (sdfray/grid.py), kept as a benchmark peer
only: `python -m benchmarks.instances` measures it beside the grid in the same run.

The instances are sorted along a Morton curve and cut into leaves of LEAF_SIZE, the bottom of a
complete binary tree in heap order; the shader searches it depth first, stackless, nearer child
first, skipping boxes farther than the best distance so far (an exact minimum).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from sdfray import codegen
from sdfray.grid import _image, morton_order

LEAF_SIZE = 8  # instances per leaf: fewer levels, independent fetches within a leaf
MAX_LEVELS = 30  # the search keeps one bit per level in a 32-bit int
EMPTY = np.float32(1e18)  # the box of an empty leaf: farther than anything (squared: finite)


@dataclass(frozen=True, eq=False)
class BVH:
    """levels: depth of the leaves; node_min/node_max (nodes, 3); the instance slots in leaf
    order (2^levels * LEAF_SIZE, an empty slot has scale 0): positions (S, 3), scales (S,),
    rotations (S, 4) unit quaternions with w >= 0, materials (S,) (-1: the shape's own),
    index (S,) the instance each slot holds (-1 when empty)."""

    levels: int
    node_min: np.ndarray
    node_max: np.ndarray
    positions: np.ndarray
    scales: np.ndarray
    rotations: np.ndarray
    materials: np.ndarray
    index: np.ndarray

    @property
    def first_leaf(self) -> int:
        return (1 << self.levels) - 1

    def textures(self) -> tuple[np.ndarray, np.ndarray]:
        """(instances, nodes) as RGBA float32 images of TEXTURE_WIDTH texels a row:
        instance slot i = texels 2i (position, scale) and 2i+1 (rotation xyz, material);
        node n = texels 2n (box min) and 2n+1 (box max)."""
        slots = np.concatenate([self.positions, self.scales[:, None], self.rotations[:, :3],
                                self.materials[:, None]], axis=1)  # fmt: skip
        nodes = np.concatenate([self.node_min, np.zeros((len(self.node_min), 1), np.float32),
                                self.node_max, np.zeros((len(self.node_max), 1), np.float32)],
                               axis=1)  # fmt: skip
        return _image(slots.reshape(-1, 4)), _image(nodes.reshape(-1, 4))


def build_bvh(positions, scales, radius: float, rotations=None, materials=None) -> BVH:
    """The BVH of N copies of a shape that fits in a ball of `radius` about its origin, copy i
    at positions[i] (N, 3) scaled by scales[i] (N,)."""
    positions = np.asarray(positions, np.float32)
    scales = np.asarray(scales, np.float32)
    n = len(positions)
    leaves = -(-n // LEAF_SIZE)
    levels = max(0, int(np.ceil(np.log2(leaves)))) if leaves > 1 else 0
    if levels > MAX_LEVELS:
        raise ValueError(f"too many instances for one tree: {n}")
    slots = (1 << levels) * LEAF_SIZE
    order = morton_order(positions)

    def slotted(values, fill, width=None):
        shape = (slots,) if width is None else (slots, width)
        out = np.full(shape, fill, np.float32)
        out[:n] = values[order]
        return out

    index = np.full(slots, -1, np.int64)
    index[:n] = order
    pos = slotted(positions, 0.0, 3)
    scale = slotted(scales, 0.0)
    ball = scale * np.float32(radius)
    rot = slotted(np.zeros((n, 4), np.float32) if rotations is None else rotations, 0.0, 4)
    rot[:n, 3] = 1.0 if rotations is None else rot[:n, 3]
    mats = slotted(np.full(n, -1.0, np.float32) if materials is None else materials, -1.0)
    lo = np.where(index[:, None] >= 0, pos - ball[:, None], EMPTY)
    hi = np.where(index[:, None] >= 0, pos + ball[:, None], -EMPTY)
    level_min = [lo.reshape(-1, LEAF_SIZE, 3).min(axis=1)]
    level_max = [hi.reshape(-1, LEAF_SIZE, 3).max(axis=1)]
    while len(level_min[0]) > 1:  # pairs of boxes, up to the root
        level_min.insert(0, level_min[0].reshape(-1, 2, 3).min(axis=1))
        level_max.insert(0, level_max[0].reshape(-1, 2, 3).max(axis=1))
    return BVH(levels, np.concatenate(level_min).astype(np.float32),
               np.concatenate(level_max).astype(np.float32), pos, scale, rot, mats,
               index)  # fmt: skip


SEARCH = """#define INST_LEAF 8
uniform sampler2D u_inst0Data;
uniform sampler2D u_inst0Nodes;
uniform int u_inst0Levels;
uniform float u_inst0Radius;

float nodeDistance(sampler2D nodes, int n, vec3 p) {
    return boxDistance(p, fetchTexel(nodes, 2 * n).xyz, fetchTexel(nodes, 2 * n + 1).xyz);
}

// the slot that was nearest at the last evaluation: a ray moves a little between two, so its
// leaf is searched first and gives a close bound (a hint only: the search stays complete)
int inst0Hint = -1;

vec2 sceneInstances0(vec3 p) {
    // the nearest copy: depth first through the BVH, nearer child first, skipping nodes
    // farther than the best so far (each copy counts at least its bounding ball's distance).
    // No stack: the tree is complete and in heap order, so one bit per level (farSide: the
    // far child there is searched, or need not be) says where to go back to. Starting at the
    // hint's leaf, going back up visits every sibling subtree on its way to the root: the
    // whole tree.
    vec2 best = vec2(1e30, 0.0);
    int bestSlot = -1;
    int n = 0;
    int level = 0;
    int farSide = 0;
    float nodeDist = -1.0;  // the hint's leaf is searched whatever its distance
    if (inst0Hint >= 0 && u_inst0Levels > 0) {
        level = u_inst0Levels;
        n = (1 << level) - 1 + inst0Hint / INST_LEAF;
    } else {
        nodeDist = nodeDistance(u_inst0Nodes, 0, p);
    }
    // two loops, so that the costly leaf search runs once per leaf reached, not once per
    // node visited (lanes that run in step, on a GPU and in llvmpipe, wait less)
    while (true) {
        bool leaf = false;
        while (true) {  // to the next leaf worth searching, or to the end of the tree
            // a box holding p stays open while p is inside a copy: a deeper one may be in it
            bool open = nodeDist < best.x || nodeDist <= 0.0;
            if (open && level == u_inst0Levels) {
                leaf = true;
                break;
            }
            if (open) {  // down to the nearer child; a far child already too far stays shut
                int c = 2 * n + 1;
                float da = nodeDistance(u_inst0Nodes, c, p);
                float db = nodeDistance(u_inst0Nodes, c + 1, p);
                bool right = db < da;
                float far = right ? da : db;
                n = right ? c + 1 : c;
                nodeDist = right ? db : da;
                if (!(far < best.x || far <= 0.0)) farSide |= 1 << level;
                level++;
                continue;
            }
            while (level > 0 && (farSide & (1 << (level - 1))) != 0) {  // up past finished
                farSide &= ~(1 << (level - 1));
                n = (n - 1) / 2;
                level--;
            }
            if (level == 0) break;
            farSide |= 1 << (level - 1);
            n = (n & 1) == 1 ? n + 1 : n - 1;  // the sibling (left children are odd)
            nodeDist = nodeDistance(u_inst0Nodes, n, p);
        }
        if (!leaf) break;
        int base = (n - ((1 << level) - 1)) * INST_LEAF;
        // a constant bound: unrolled, so Mesa's llvmpipe does not count these iterations
        // against its cap on loop iterations per outermost loop (65535)
        for (int k = 0; k < INST_LEAF; k++) {
            int slot = base + k;
            vec4 a = fetchTexel(u_inst0Data, 2 * slot);  // no break: the loads overlap
            float ball = length(p - a.xyz) - a.w * u_inst0Radius;
            // a copy counts at least its ball's distance: one beyond the best cannot win
            // (scale 0 marks an empty slot)
            if (a.w > 0.0 && ball <= best.x) {
                vec4 b = fetchTexel(u_inst0Data, 2 * slot + 1);
                vec2 d = instanceShape0(instanceLocal(a, b, p));
                float dist = max(d.x * a.w, ball);
                if (dist < best.x || (dist == best.x && slot < bestSlot)) {
                    best = vec2(dist, b.w < 0.0 ? d.y : b.w);
                    bestSlot = slot;
                }
            }
        }
        nodeDist = 1e30;  // searched: the inner loop goes on from here
    }
    inst0Hint = bestSlot;
    return best;
}
"""


def compiled_with_bvh(compiled: codegen.CompiledScene) -> codegen.CompiledScene:
    """The scene's code with instance set 0 searched through the BVH instead of the grid."""
    from .instances import with_search

    glsl = re.sub(r"uniform sampler2D u_inst0Data;.*?(?=vec2 instanceShape0)", "", compiled.glsl,
                  count=1, flags=re.S)  # fmt: skip
    return with_search(codegen.CompiledScene(glsl, compiled.materials, compiled.params,
                                             compiled.program), SEARCH)  # fmt: skip


def bind(renderer, prog, bvh: BVH) -> list:
    """Upload the BVH's textures to units 0 and 1 and set its uniforms; returns the textures
    (release them after the measurement)."""
    textures = [renderer.ctx.texture((img.shape[1], img.shape[0]), 4, data=img.tobytes(),
                                     dtype="f4") for img in bvh.textures()]  # fmt: skip
    for unit, t in enumerate(textures):
        t.filter = (renderer.moderngl.NEAREST, renderer.moderngl.NEAREST)
        t.use(location=unit)
    prog["u_inst0Data"].value, prog["u_inst0Nodes"].value = 0, 1
    prog["u_inst0Levels"].value = bvh.levels
    return textures
