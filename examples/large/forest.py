"""A forest of 100,000 fir trees over rolling hills: sdfray render examples/large/forest.py

One small shape tree (two cones on a cylinder trunk) is instanced 100,000 times: positions
drawn where a smooth random density field allows (so the forest has clearings and thick
stands), each tree standing on the hills' surface, scaled and turned about y at random, in one
of six greens and autumn tones. A low sun from the side and a bluish haze give the depth. The
trees are one instance set (data, not code). On llvmpipe (2 CPU cores): about 25 s at
640x360 with the default 2x2 samples at edges.
"""

import numpy as np

import sdfray as sr

TREES = 100_000
X_SPAN, Z_SPAN = (-60.0, 60.0), (-110.0, 80.0)   # the forest's extent
HILLS = np.array([             # x, z, radius, height above the plain (sphere caps)
    [-30.0, -20.0, 70.0, 5.0], [25.0, -60.0, 90.0, 9.0], [45.0, 10.0, 50.0, 3.0],
    [-35.0, -75.0, 80.0, 10.0], [-5.0, 30.0, 40.0, 1.5],
])
PALETTE = np.array([           # linear RGB
    [0.05, 0.2, 0.05], [0.08, 0.26, 0.06], [0.04, 0.15, 0.07],
    [0.14, 0.28, 0.05], [0.5, 0.25, 0.03], [0.55, 0.42, 0.05],
])
SHARES = [0.27, 0.25, 0.22, 0.14, 0.06, 0.06]


def ground_height(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The terrain's height at (x, z): the plane y = 0 and the sphere caps of HILLS."""
    hx, hz, r, h = (HILLS[:, i, None] for i in range(4))
    inside = r * r - (x - hx) ** 2 - (z - hz) ** 2
    cap = np.sqrt(np.maximum(inside, 0.0)) - (r - h)    # sphere centred r - h below the plain
    return np.maximum(cap.max(axis=0), 0.0)


def density(x: np.ndarray, z: np.ndarray, rng) -> np.ndarray:
    """A smooth field in [0, 1]: a sum of a few random waves, so trees gather in stands."""
    k = rng.normal(0.0, 0.07, (8, 2))
    phase = rng.uniform(0, 2 * np.pi, 8)
    waves = np.cos(x[:, None] * k[:, 0] + z[:, None] * k[:, 1] + phase).sum(axis=1)
    return np.clip(0.5 + 0.4 * waves, 0.0, 1.0) ** 2


def forest(n: int = TREES, seed: int = 11):
    rng = np.random.default_rng(seed)
    cand = rng.uniform((X_SPAN[0], Z_SPAN[0]), (X_SPAN[1], Z_SPAN[1]), (4 * n, 2))
    keep = rng.uniform(size=len(cand)) < density(cand[:, 0], cand[:, 1], rng)
    x, z = cand[keep][:n].T
    if len(x) < n:
        raise RuntimeError("not enough accepted candidates; draw more")
    y = ground_height(x, z)
    angle = rng.uniform(0.0, 2 * np.pi, n)
    turns = np.stack([np.zeros(n), np.sin(angle / 2), np.zeros(n), np.cos(angle / 2)], axis=1)
    scales = rng.lognormal(0.0, 0.22, n)
    colours = PALETTE[rng.choice(len(PALETTE), n, p=SHARES)]
    return np.stack([x, y, z], axis=1), turns, scales, colours


# the template, 1.7 units tall, its origin halfway up (the copies' bounding balls are about the
# origin: centred, they overlap less); the upper cone leans off the axis so the turns show
MID = 0.85
trunk = sr.cylinder(0.07, 0.5).translate(y=0.25 - MID)
crown = sr.cone(0.95, 0.42, 0.0).translate(y=0.8 - MID) | sr.cone(0.7, 0.3, 0.0).translate(
    x=0.04, y=1.32 - MID)
tree = trunk | crown
positions, rotations, scales, colours = forest()
positions[:, 1] += MID * scales
trees = sr.instances(tree, positions, rotations=rotations, scales=scales, colors=colours)
ground = sr.plane(y=0)
for hx, hz, r, h in HILLS:
    ground = ground | sr.sphere(r).translate((hx, h - r, hz))
ground = ground.material(color="#6b6a3a")
haze = (0.55, 0.65, 0.8)
scene = sr.Scene(
    trees | ground,
    camera=sr.Camera(position=(6.0, 12.0, 86.0), target=(-4.0, 0.0, 40.0), fov=45),
    lights=[sr.DirectionalLight(direction=(0.9, -0.45, 0.05), color=(1.0, 0.88, 0.7),
                                intensity=1.6, shadow_k=6.0)],
    fog=sr.Fog(0.005, haze),
    ambient=(0.22, 0.26, 0.32),
    shading=sr.Shading(max_steps=512, max_dist=250.0, shadow_maxt=40.0),
)
