"""Render a colony run of two rods with OVITO's Tachyon renderer and check that they are drawn as rods.

Usage: python ovito_render_check.py RUN_DIR OUT_PNG. The run holds a horizontal rod at x < 0 and a vertical one at
x > 0, both of length 1 and diameter 0.1. Exits 1 with the reason when a check fails."""
import sys

import numpy as np
from ovito.io import import_file
from ovito.qt_compat import QtGui
from ovito.vis import TachyonRenderer, Viewport

# loaded from its file, as OVITO's GUI loads it: the module needs neither the package's Rust extension nor an
# installed `colony` in OVITO's Python
import importlib.util  # noqa: E402

_spec = importlib.util.spec_from_file_location("colony_ovito", __file__.rsplit("/tests/", 1)[0] + "/colony/ovito.py")
rods = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(rods)

run, out = sys.argv[1], sys.argv[2]
pipeline = import_file(f"{run}/trajectory.gsd")
pipeline.modifiers.append(rods.rods_modifier)


def hide_cell(frame, data):
    if data.cell is not None:
        data.cell_.vis.enabled = False


pipeline.modifiers.append(hide_cell)
pipeline.add_to_scene()
vp = Viewport(type=Viewport.Type.Top)
vp.zoom_all()
vp.render_image(size=(800, 400), filename=out, background=(1, 1, 1), renderer=TachyonRenderer())

img = QtGui.QImage(out)
w, h = img.width(), img.height()
rgb = np.array([[QtGui.QColor(img.pixel(x, y)).getRgb()[:3] for x in range(w)] for y in range(h)], dtype=int)
ink = rgb.sum(axis=2) < 600  # not the white background
ys, xs = np.nonzero(ink)
fails = []
boxes = {}
for name, side in (("horizontal", xs < w // 2), ("vertical", xs >= w // 2)):
    if not side.any():
        fails.append(f"the {name} rod is not drawn")
        continue
    bw, bh = xs[side].max() - xs[side].min() + 1, ys[side].max() - ys[side].min() + 1
    boxes[name] = (bw, bh)
    print(f"{name} rod: {bw} × {bh} px")
if len(boxes) == 2:
    (hw, hh), (vw, vh) = boxes["horizontal"], boxes["vertical"]
    # tip-to-tip length over diameter is 10; shading at the rims may eat a pixel or two
    if not (8 <= hw / hh <= 12):
        fails.append(f"the horizontal rod is {hw} × {hh} px, expected 10 times longer along x than along y")
    if not (8 <= vh / vw <= 12):
        fails.append(f"the vertical rod is {vw} × {vh} px, expected 10 times longer along y than along x")
    # coloured by orientation: θ = 0 and θ = π/2 get different hues
    hc = rgb[ys[xs < w // 2], xs[xs < w // 2]].mean(axis=0)
    vc = rgb[ys[xs >= w // 2], xs[xs >= w // 2]].mean(axis=0)
    if np.abs(hc - vc).max() < 40:
        fails.append(f"both rods have the same colour ({hc.round()} and {vc.round()}), expected different hues")
if fails:
    print("\n".join(fails))
    sys.exit(1)
print("ok")
