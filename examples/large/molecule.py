"""A protein-like molecule of 12,000 atoms: sdfray render examples/large/molecule.py

Made procedurally (no coordinate file): a backbone of N-CA-C residues follows a random walk
that folds back on itself, and each residue carries a short side chain. Atoms are spheres with
their van der Waals radii and the usual CPK colours, blended where they meet (k = 0.04 nm);
they become one instance set (data, not code), so the shader is the same whatever the size.
On a CPU (llvmpipe, 2 cores): about 22 s a frame at 960x540, and about 2 GB of memory while
the instance grid is built.
"""

import numpy as np

import sdfray as sr

RESIDUES = 2000
K = 0.04  # nm: neighbouring atoms blend (a smooth union of the spheres, molecular-surface style)
ELEMENTS = {  # van der Waals radius (angstrom), CPK colour
    "C": (1.70, "#909090"),
    "N": (1.55, "#3050f8"),
    "O": (1.52, "#ff0d0d"),
    "S": (1.80, "#ffff30"),
}


def backbone(n: int, rng) -> np.ndarray:
    """Residue positions: a random walk of 3.8 A steps pulled back toward the centre, so the
    chain folds into a globule."""
    steps = rng.normal(size=(n, 3))
    pos = np.zeros((n, 3))
    for i in range(1, n):  # each step depends on the last: a short loop over residues
        d = steps[i] - 0.02 * pos[i - 1] + 0.6 * (pos[i - 1] - pos[max(i - 2, 0)]) / 3.8
        pos[i] = pos[i - 1] + 3.8 * d / np.linalg.norm(d)
    return pos


def molecule(residues: int = RESIDUES, seed: int = 3):
    rng = np.random.default_rng(seed)
    ca = backbone(residues, rng)
    tangent = np.gradient(ca, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    side = np.cross(tangent, rng.normal(size=(residues, 3)))
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    atoms = [(ca - 1.45 * tangent, "N"), (ca, "C"), (ca + 1.52 * tangent, "C"),
             (ca + 1.52 * tangent + 1.23 * side, "O"),
             (ca - 1.5 * side, "C"), (ca - 2.9 * side, rng.choice(["C", "O", "N", "S"],
                                                                   residues, p=[.6, .2, .15, .05]))]
    positions = np.concatenate([p for p, _ in atoms])
    names = np.concatenate([np.full(residues, e) if isinstance(e, str) else e for _, e in atoms])
    radii = np.array([ELEMENTS[e][0] for e in names])
    colours = np.array([sr.Material(color=ELEMENTS[e][1]).color for e in names])
    return positions / 10.0, radii / 10.0 * 0.8, colours  # nanometres, a little shrunk


positions, radii, colours = molecule()
positions -= positions.mean(axis=0)
floor_y = positions[:, 1].min() - 0.6
scene = sr.Scene(
    sr.spheres(positions, radii, colors=colours, k=K)
    | sr.plane(y=floor_y).material(color="#d8d4cc"),
    camera=sr.Camera(position=(0, 1.5, 9.5), target=(0, 0, 0), fov=40),
    lights=[sr.PointLight(position=(5, 8, 6), intensity=1.1),
            sr.DirectionalLight(direction=(-0.5, -0.6, -0.6), intensity=0.3)],
    fog=sr.Fog(0.006, (0.85, 0.85, 0.88)),
    ambient=0.25,
)
