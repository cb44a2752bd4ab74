"""The README's picture of a mesh: examples/bracket.py exported by sdfray's mesher and drawn as
the triangles it is (not raymarched): flat-shaded, painter's order, with Pillow.

    python docs/render_mesh.py        # writes docs/images/mesh-bracket.png

Left: marching cubes at 256 voxels across; right: the same simplified to 8,000 triangles,
their edges drawn.
"""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from sdfray.mesh import report_of

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "images" / "mesh-bracket.png"
W, H, SS = 640, 400, 2   # one panel; drawn at SS times the size, then downsampled


def look_at(eye, target, up=(0.0, 1.0, 0.0)):
    f = np.asarray(target, float) - eye
    f /= np.linalg.norm(f)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    return r, np.cross(r, f), f


def draw(mesh, camera, light, edges: bool) -> Image.Image:
    eye = np.asarray(camera.position, float)
    right, up, fwd = look_at(eye, camera.target, camera.up)
    rel = mesh.vertices - eye
    x, y, z = rel @ right, rel @ up, rel @ fwd
    focal = 0.5 * H * SS / np.tan(np.radians(camera.fov) / 2)
    px = W * SS / 2 + focal * x / z
    py = H * SS / 2 - focal * y / z
    tri = mesh.faces
    normals = mesh.face_normals
    centres = mesh.triangles_center
    facing = np.einsum("ij,ij->i", normals, eye - centres) > 0   # back faces culled
    depth = np.linalg.norm(centres - eye, axis=1)
    base = np.asarray(mesh.visual.face_colors[:, :3], float) / 255
    lam = np.clip(normals @ light, 0, None)
    shade = np.clip(base * (0.25 + 0.8 * lam[:, None]), 0, 1) ** (1 / 1.2)
    colors = (shade * 255).astype(int)
    img = Image.new("RGB", (W * SS, H * SS), (42, 46, 53))
    d = ImageDraw.Draw(img)
    outline = (24, 26, 30)
    for i in np.argsort(-depth):
        if not facing[i]:
            continue
        a, b, c = tri[i]
        pts = [(px[a], py[a]), (px[b], py[b]), (px[c], py[c])]
        fill = tuple(colors[i])
        d.polygon(pts, fill=fill, outline=outline if edges else fill)
    return img.resize((W, H), Image.LANCZOS)


def main():
    ns = runpy.run_path(str(ROOT / "examples" / "bracket.py"))
    scene = ns["scene"]
    light = np.array([3.0, 6.0, 3.0]) - np.array([0.0, 0.4, 0.0])
    light /= np.linalg.norm(light)
    fine = scene.mesh(resolution=256)
    coarse = scene.mesh(resolution=256, faces=8000)
    panels = [(fine, False), (coarse, True)]
    sheet = Image.new("RGB", (2 * W, H + 28), (255, 255, 255))
    font = ImageFont.load_default()
    for k, (mesh, edges) in enumerate(panels):
        sheet.paste(draw(mesh, scene.camera, light, edges), (k * W, 28))
        r = report_of(mesh)
        tight = "watertight" if r.watertight else "NOT watertight"
        label = (f"sdfray mesh --resolution 256: {r.triangles:,} triangles, {tight}" if k == 0
                 else f"--faces 8000: {r.triangles:,} triangles, {tight}")
        ImageDraw.Draw(sheet).text((k * W + 10, 8), label, fill=(20, 20, 20), font=font)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    sheet.save(OUT)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
