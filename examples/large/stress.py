"""A million spheres on a rippled sheet: sdfray render examples/large/stress.py

A 1000 x 1000 lattice of touching balls whose heights follow the ripples of two stones
dropped into a pond, coloured by height through a 32-colour palette. Built with NumPy alone
(meshgrid, no loop per sphere or per row): one instance set of 1,000,000 copies, whose shader
is byte for byte the one of ten. Loading builds the grid (about 8 s of NumPy on 2 CPU cores);
on llvmpipe it takes about 17 s in all at 640x360 (9 s of it the frame), 25 s at 960x540.
"""

import numpy as np

import sdfray as sr

SIDE = 1000                    # SIDE x SIDE spheres
SPACING = 0.08
RADIUS = 0.045                 # a little over half the spacing: neighbours touch
FLOOR_Y = -2.9                 # below the deepest trough (the amplitudes sum to 2.3)
STONES = np.array([            # x, z, amplitude, wavelength
    [-6.0, 4.0, 1.0, 4.0], [14.0, -18.0, 1.3, 5.5],
])


def sheet(side: int = SIDE):
    """Centres (side * side, 3) and heights (side * side,) of the lattice."""
    u = (np.arange(side) - (side - 1) / 2) * SPACING
    x, z = (a.ravel() for a in np.meshgrid(u, u))
    y = np.zeros_like(x)
    for sx, sz, amp, wave in STONES:    # each stone over the whole lattice at once
        r = np.hypot(x - sx, z - sz)
        y += amp * np.cos(2 * np.pi * r / wave) * np.exp(-r / 14.0)
    return np.stack([x, y, z], axis=1), y


def palette(k: int) -> np.ndarray:
    """k colours, low to high: deep teal, sea green, sand, coral (linear RGB)."""
    stops = np.array([[0.004, 0.01, 0.15], [0.0, 0.12, 0.5], [0.0, 0.4, 0.3],
                      [0.9, 0.45, 0.02], [0.7, 0.02, 0.02]])
    return sr.color_ramp(stops, k)


def colour_by_height(heights: np.ndarray) -> np.ndarray:
    """A palette colour (linear RGB) per ball; the palette spans most heights, not the peaks."""
    lo, hi = np.percentile(heights, [2, 98])
    level = (np.clip((heights - lo) / (hi - lo), 0.0, 1.0) * 31.999).astype(int)
    return palette(32)[level]


def ripple(centres: np.ndarray, colours: np.ndarray, inline=None) -> sr.Scene:
    """The scene of the balls at centres with their colours."""
    # a faint, broad highlight: the balls are a few pixels wide, and a sharp white one on each
    # washed the colours out into a pastel sheen
    balls = sr.spheres(centres, RADIUS, colors=colours, inline=inline).material(
        specular=0.1, shininess=12)
    floor = sr.plane(y=FLOOR_Y).material(color="#20242a")
    return sr.Scene(
        balls | floor,
        camera=sr.Camera(position=(5.0, 3.6, 33.0), target=(-2.0, -0.8, 12.0), fov=45),
        lights=[sr.DirectionalLight(direction=(-0.5, -0.8, -0.4), color=(1.0, 0.95, 0.85),
                                    intensity=0.85),
                sr.DirectionalLight(direction=(0.6, -0.3, 0.5), color=(0.5, 0.6, 0.8),
                                    intensity=0.3)],
        fog=sr.Fog(0.006, (0.62, 0.68, 0.78)),
        ambient=0.15,
        shading=sr.Shading(max_steps=512, max_dist=150.0),
    )


centres, heights = sheet()
colours = colour_by_height(heights)
scene = ripple(centres, colours)
