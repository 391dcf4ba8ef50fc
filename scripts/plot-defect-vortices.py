#!/usr/bin/env python3
"""Mean vorticity in the frame of an isolated defect (x' along the +1/2 heading / a −1/2 radial-director axis),
from the .npz files of scripts/defect-vortices.py:
    .venv-test/bin/python scripts/plot-defect-vortices.py plus.npz minus.npz OUT.png  (needs matplotlib)"""
import sys
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

plus, minus, out = sys.argv[1:4]
rows = [(np.load(plus), "+1/2"), (np.load(minus), "−1/2")]
sig = ["sigma2", "sigma4", "sigma8"]
fig, axes = plt.subplots(2, 3, figsize=(10, 6.6), constrained_layout=True)
for (d, name), axrow in zip(rows, axes):
    g = d["grid"]
    for s, ax in zip(sig, axrow):
        w = d[s]
        lim = np.nanpercentile(np.abs(w), 99)
        im = ax.imshow(w, origin="lower", extent=[g[0], g[-1], g[0], g[-1]], cmap="RdBu_r", vmin=-lim, vmax=lim)
        ax.plot([0], [0], "ko", ms=4)
        ax.annotate("", xy=(0.8, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->", color="k"))
        ax.set_title(f"{name}: mean ω, σ = {s[5:]} d0")
        ax.set_xlabel("x' (l0)"); ax.set_ylabel("y' (l0)")
        fig.colorbar(im, ax=ax, label="ω (g/l0)", shrink=0.8)
fig.savefig(out, dpi=110)
