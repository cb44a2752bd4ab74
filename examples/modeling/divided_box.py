"""A divided box and its lid, after the customizable box of fogleman/sdf's README (its text
left out). The plan views are 2D rounded rectangles made solid with extrude; the fillets are
smooth intersections with half-spaces; the dividers are repeats. Sizes are the original's
(inches); y is up here, where the original has z.

    sdfray view examples/modeling/divided_box.py
"""

import sdfray as sr

WIDTH, HEIGHT, DEPTH = 12.0, 6.0, 2.0  # the box's outside: along x, along z, tall (y)
ROWS, COLS = 3, 5
WALL = 0.25  # wall thickness
WALL_RADIUS = 0.5  # the corners of the plan view
BOTTOM_RADIUS = 0.25  # the fillet where the walls meet the floor
TOP_FILLET = 0.125  # the rounding of the walls' top edge
DIVIDER = 0.2  # divider thickness
ROW_DIVIDER_DEPTH, COL_DIVIDER_DEPTH = 1.75, 1.5
DIVIDER_FILLET = 0.1
LID_THICKNESS, LID_DEPTH, LID_RADIUS = 0.25, 0.75, 0.125


def above(y: float) -> sr.SDF:
    """The half-space y >= y0."""
    return sr.plane((0, -1, 0), -y)


def below(y: float) -> sr.SDF:
    """The half-space y <= y0."""
    return sr.plane(y=y)


def tub(width: float, height: float, fillet: float) -> sr.SDF:
    """A plan view extruded upward from y = WALL / 2 (tall enough to be cut), its bottom edge
    rounded by `fillet`."""
    plan = sr.rounded_rectangle((width, height), WALL_RADIUS).extrude(100).rotate(-90, "x")
    return sr.intersection(plan, above(WALL / 2), k=fillet)


def dividers() -> sr.SDF:
    col_spacing, row_spacing = WIDTH / COLS, HEIGHT / ROWS
    cols = sr.rounded_box((DIVIDER, COL_DIVIDER_DEPTH, HEIGHT), DIVIDER_FILLET)
    cols = cols.translate(y=COL_DIVIDER_DEPTH / 2).repeat((col_spacing, 0, 0))
    rows = sr.rounded_box((WIDTH, ROW_DIVIDER_DEPTH, DIVIDER), DIVIDER_FILLET)
    rows = rows.translate(y=ROW_DIVIDER_DEPTH / 2).repeat((0, 0, row_spacing))
    if COLS % 2:
        cols = cols.translate(x=col_spacing / 2)
    if ROWS % 2:
        rows = rows.translate(z=row_spacing / 2)
    return cols | rows


def box() -> sr.SDF:
    inside = tub(WIDTH - WALL, HEIGHT - WALL, BOTTOM_RADIUS)
    walls = sr.intersection(inside.shell(WALL), below(DEPTH), k=TOP_FILLET)
    return walls | (dividers() & inside)


def lid() -> sr.SDF:
    inside = tub(WIDTH + WALL, HEIGHT + WALL, LID_RADIUS)
    return sr.intersection(inside.shell(LID_THICKNESS), below(LID_DEPTH), k=TOP_FILLET)


wood = dict(color="#c8a27a", shininess=16, specular=0.15)
scene = sr.Scene(
    box().translate(z=2.5).material(**wood)
    | lid().rotate(180, "x").translate(y=LID_DEPTH, z=-5.0).material(color="#9fb7c8", shininess=32,
                                                                    specular=0.3)
    | below(0.0).material(color="#d8d4cc", specular=0.05),
    camera=sr.Camera(position=(9.0, 11.0, 14.0), target=(0, 0.5, 0), fov=40),
    lights=[sr.PointLight(position=(8, 20, 10), shadow_k=12)],
    fog=sr.Fog(density=0.005, color=(0.8, 0.84, 0.9)),
)
