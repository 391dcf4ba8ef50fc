"""A mutant sector in a range expansion (docs/GENETICS.md, "Range expansions"): per frame the colony's front radius R
and the mutant's share of the front's angle, the log-spiral fit share = a + (tan θ/π)·ln(R/R0) from the first frame
with the strains assigned (R0), and the front speed dR/dt over a range of R.
  python scripts/range-expansion.py RUN [RUN ...] [--speed-range LO HI] [--fit-from R] [--mutant K]
R: the 99th percentile of the centres' distance from their centroid. The front's angle: 180 bins of angle about the
centroid; in each, the cells whose centres lie within 1 l0 of the bin's outermost centre; the bin is the mutant's when
most of those are of strain K (default 1). A run without strains reports R and dR/dt only (a pure colony's speed).
Needs numpy and gsd (.venv-test has both)."""
import argparse

import gsd.hoomd
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("runs", nargs="+")
ap.add_argument("--speed-range", nargs=2, type=float, default=(8.0, 12.0))
ap.add_argument("--mutant", type=int, default=1)
ap.add_argument("--bins", type=int, default=180)
ap.add_argument("--fit-from", type=float, default=0.0, help="fit the log spiral over R ≥ this (l0) only")
args = ap.parse_args()


def front_share(p, typ, c, r, bins, mutant):
    ang = np.arctan2(p[:, 1] - c[1], p[:, 0] - c[0])
    b = ((ang + np.pi) / (2 * np.pi) * bins).astype(int) % bins
    own, seen = 0, 0
    for k in range(bins):
        sel = b == k
        if not sel.any():
            continue
        rk = r[sel]
        front = rk > rk.max() - 1.0
        seen += 1
        own += (typ[sel][front] == mutant).mean() > 0.5
    return own / seen


for run in args.runs:
    rows = []
    with gsd.hoomd.open(f"{run}/trajectory.gsd") as traj:
        for f in traj:
            n = f.particles.N
            if n < 50:
                continue
            p = f.particles.position[:, :2].astype(float)
            c = p.mean(0)
            r = np.hypot(p[:, 0] - c[0], p[:, 1] - c[1])
            typ = f.particles.typeid
            share = front_share(p, typ, c, r, args.bins, args.mutant) if (typ == args.mutant).any() else np.nan
            rows.append((float(f.log["time"][0]), n, float(np.quantile(r, 0.99)), share))
    a = np.array(rows)
    lo, hi = args.speed_range
    m = (a[:, 2] >= lo) & (a[:, 2] <= hi)
    speed = np.polyfit(a[m, 0], a[m, 2], 1)[0] if m.sum() > 3 else np.nan
    print(f"{run}: N {a[0,1]:.0f} → {a[-1,1]:.0f}, R {a[0,2]:.2f} → {a[-1,2]:.2f}; dR/dt over R ∈ [{lo:g}, {hi:g}]: {speed:.3f} ({m.sum()} frames)")
    s = ~np.isnan(a[:, 3])
    if s.sum() > 3:
        R0 = a[s][0, 2]
        s &= a[:, 2] >= args.fit_from
        x, y = np.log(a[s, 2] / R0), a[s, 3]
        coef = np.polyfit(x, y, 1)
        print(f"  front share {a[~np.isnan(a[:, 3])][0, 3]:.3f} at R0 = {R0:.2f} (assigned) → {y[-1]:.3f} at R = {a[-1,2]:.2f}; "
              f"fit over R ∈ [{a[s][0, 2]:.2f}, {a[-1, 2]:.2f}]: {coef[1]:.4f} + {coef[0]:.4f}·ln(R/R0), tan θ = π·slope = {np.pi * coef[0]:.3f}")
