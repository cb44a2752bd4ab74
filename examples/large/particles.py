"""A particle fountain of 12,000 spheres: sdfray render examples/large/particles.py

A NumPy simulation, vectorised over the particles: a nozzle sprays them upward with a little
swirl, one after another, and every step applies gravity and air drag and bounces them off the
floor (losing energy and sliding to rest). The frame is the state after 4 s; each particle is a
sphere coloured by its speed (slow: deep blue, fast: hot orange), quantised to a 32-colour
palette since an instance set takes at most 64 distinct colours. On llvmpipe (2 CPU cores):
about 7 s at 640x360 (4.8 s of it the frame), 9 s at 960x540.
"""

import numpy as np

import sdfray as sr

PARTICLES = 12_000
RADIUS = 0.045                 # about 11 pixels across at 1280x720
STEPS, DT = 400, 0.01          # 4 s of simulated time
GRAVITY = np.array([0.0, -9.81, 0.0])
DRAG = 0.25                    # per second, proportional to velocity
RESTITUTION, FRICTION = 0.45, 0.7


def simulate(n: int = PARTICLES, seed: int = 7, radius: float = RADIUS):
    """Positions (n, 3) and speeds (n,) after STEPS steps of DT."""
    rng = np.random.default_rng(seed)
    born = np.sort(rng.uniform(0.0, STEPS * DT, n))    # each particle's emission time
    angle = rng.uniform(0.0, 2 * np.pi, n)
    spread = rng.normal(0.0, 0.12, n)                   # radians off the vertical
    speed = rng.normal(6.0, 0.35, n)
    up = np.cos(spread)
    out = np.sin(np.abs(spread)) + 0.08                 # outward share of the jet
    vel = speed[:, None] * np.stack([out * np.cos(angle), up, out * np.sin(angle)], axis=1)
    swirl = 1.2 * np.stack([-np.sin(angle), np.zeros(n), np.cos(angle)], axis=1)
    vel += swirl                                        # tangential: the jet turns as it rises
    pos = np.zeros((n, 3))
    pos[:, 1] = 0.45                                    # the nozzle's mouth
    for step in range(STEPS):   # one vectorised update of every live particle per time step
        live = born <= step * DT
        v = vel[live]
        v += (GRAVITY - DRAG * v) * DT
        p = pos[live] + v * DT
        below = p[:, 1] < radius
        p[below, 1] = radius
        v[below, 1] *= -RESTITUTION
        v[below, 0::2] *= FRICTION
        pos[live], vel[live] = p, v
    return pos, np.linalg.norm(vel, axis=1)


def palette(k: int) -> np.ndarray:
    """k colours from deep blue through cyan and yellow to orange (linear RGB)."""
    stops = np.array([[0.02, 0.05, 0.35], [0.0, 0.45, 0.9], [0.3, 0.9, 0.9],
                      [1.0, 0.85, 0.2], [1.0, 0.3, 0.02]])
    return sr.color_ramp(stops, k)


def fountain(positions, speeds, radius: float = RADIUS, specular: float = 0.25,
             shininess: float = 12.0) -> sr.Scene:
    """The scene of the balls at positions (simulated with this radius). The balls are a few
    pixels wide, so their look is set for that size: a broad, faint highlight (specular 0.25,
    shininess 12; the default 0.5 and 32 made a highlight narrower than a pixel, a lone bright
    dot on many balls)."""
    colours = palette(32)
    level = np.clip(speeds / 6.5, 0.0, 1.0) ** 0.7 * 31.999  # slow ones differ more
    particles = sr.spheres(positions, radius, colors=colours[level.astype(int)]).material(
        specular=specular, shininess=shininess)
    nozzle = sr.cylinder(0.12, 0.9).material(color="#3a3a40", shininess=64)
    floor = sr.plane(y=0).material(color="#b9b4aa")
    return sr.Scene(
        particles | nozzle | floor,
        camera=sr.Camera(position=(0.0, 2.6, 6.8), target=(0.0, 0.9, 0.0), fov=45),
        lights=[sr.DirectionalLight(direction=(-0.4, -1.0, -0.5), intensity=0.9),
                sr.PointLight(position=(-3.0, 4.0, 4.0), intensity=0.4)],
        fog=sr.Fog(0.05, (0.05, 0.06, 0.09)),
        ambient=0.3,
    )


positions, speeds = simulate()
scene = fountain(positions, speeds)
