"""Render the README's gallery ("The chapter, technique by technique", the 2D shapes and the
slice view) into docs/images/.

    .venv/bin/python docs/render_gallery.py            # every image
    .venv/bin/python docs/render_gallery.py chapter-fog    # only the names given

Each image is made by running exactly the `sdfray` command the README prints under it
(GALLERY below), so the pictures and the commands cannot drift apart.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IMAGES = "docs/images"
CHAPTER = "examples/chapter"

# name -> the command line (without the leading `sdfray`), output under docs/images/<name>.png
GALLERY = {
    "chapter-normals": f"sweep {CHAPTER}/01_surface_normals.py --view normals "
    "--param shading.normal_eps=0.001,0.05,0.2 --tile 288x162",
    "chapter-diffuse": f"sweep {CHAPTER}/02_diffuse.py --view beauty,diffuse "
    "--param 'lights[0].position=-4,3,3;0,4,4;4,1,2;4,2,-3' --tile 216x162",
    "chapter-specular": f"sweep {CHAPTER}/03_specular.py --view beauty,specular "
    "--param 'lights[0].position=-4,3,4;0,3,5;4,3,4' --tile 288x162",
    "chapter-shadows-k": f"sweep {CHAPTER}/04_soft_shadows.py --view beauty,shadow "
    "--param shading.shadow_k=2,8,32 --tile 288x162",
    "chapter-shadows-hard": f"sweep {CHAPTER}/04_soft_shadows.py --view beauty "
    "--param shading.hard_shadows=true,false --tile 432x243",
    "chapter-ao": f"sweep {CHAPTER}/05_ambient_occlusion.py --view beauty,ao "
    "--param shading.ao=false,true --tile 432x243",
    "chapter-fog": f"sweep {CHAPTER}/06_fog.py --view beauty,fog "
    "--param fog.density=0,0.03,0.1,0.3 --tile 216x162",
    "chapter-full": f"sheet {CHAPTER}/07_full_lighting.py --tile 216x122",
    # the 2D shapes and the slice view, under "Shapes"
    "shapes2d": "render examples/shapes2d.py --size 800x300",
    "slice-view": "render examples/params_blend.py --view slice "
    "--set shading.slice_offset=0.1 --size 480x270",
}


def command(name: str) -> list[str]:
    """The argv of the `sdfray` command that makes docs/images/<name>.png."""
    return shlex.split(GALLERY[name]) + ["-o", f"{IMAGES}/{name}.png"]


def readme_command(name: str) -> str:
    """The command as the README shows it."""
    return "sdfray " + GALLERY[name] + f" -o {IMAGES}/{name}.png"


def main(argv: list[str]) -> int:
    import os

    from sdfray.cli import main as sdfray

    os.chdir(ROOT)
    names = argv or list(GALLERY)
    unknown = [n for n in names if n not in GALLERY]
    if unknown:
        print(
            f"render_gallery: unknown image {unknown[0]!r} (known: {', '.join(GALLERY)})",
            file=sys.stderr,
        )
        return 2
    Path(IMAGES).mkdir(parents=True, exist_ok=True)
    for name in names:
        rc = sdfray(command(name))
        if rc:
            return rc
        size = (ROOT / IMAGES / f"{name}.png").stat().st_size
        print(f"  {name}.png: {size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
