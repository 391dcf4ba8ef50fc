"""A mutant sector in a range expansion (docs/GENETICS.md, "Range expansions"): per frame the colony's front radius R
and the mutant's share of the front's angle, the log-spiral fit share = a + (tan θ/π)·ln(R/R0) from the first frame
with the strains assigned (R0), and the front speed dR/dt over a range of R.
  python scripts/range-expansion.py RUN [RUN ...] [--speed-range LO HI] [--fit-from R] [--mutant K]
R: the 99th percentile of the centres' distance from their centroid. The front's angle: 180 bins of angle about the
centroid; in each, the cells whose centres lie within 1 l0 of the bin's outermost centre; the bin is the mutant's when
most of those are of strain K (default 1). A run without strains reports R and dR/dt only (a pure colony's speed).
`measure` is imported by scripts/huygens-table.py. Needs numpy and gsd (.venv-test has both)."""
import argparse

import gsd.hoomd
import numpy as np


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


def front_rows(run, bins=180, mutant=1):
    """One run's front per frame of ≥ 50 cells: an array of rows (time, N, R, the mutant's share of the front's
    angle; nan where the frame has no mutant)."""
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
            share = front_share(p, typ, c, r, bins, mutant) if (typ == mutant).any() else np.nan
            rows.append((float(f.log["time"][0]), n, float(np.quantile(r, 0.99)), share))
    return np.array(rows, dtype=float)


def measure_rows(a, speed_range=(8.0, 12.0), fit_from=0.0, fit_to=np.inf):
    """The measures of `front_rows`' array `a`: a dict of N and R at the first row and at the last, the speed dR/dt
    over speed_range (nan with fewer than four frames in it), and where the mutant is present its share at R0 and at
    the end and the log-spiral fit over fit_from ≤ R ≤ fit_to (tan_theta, nan with fewer than four frames there;
    the fit's R range)."""
    lo, hi = speed_range
    m = (a[:, 2] >= lo) & (a[:, 2] <= hi)
    out = {"n0": a[0, 1], "n_end": a[-1, 1], "r_first": a[0, 2], "r_end": a[-1, 2], "speed_frames": int(m.sum()),
           "speed": np.polyfit(a[m, 0], a[m, 2], 1)[0] if m.sum() > 3 else np.nan}
    s = ~np.isnan(a[:, 3])
    if s.sum() > 3:
        out["r0"], out["share0"] = a[s][0, 2], a[s][0, 3]
        s &= (a[:, 2] >= fit_from) & (a[:, 2] <= fit_to)
        x, y = np.log(a[s, 2] / out["r0"]), a[s, 3]
        coef = np.polyfit(x, y, 1) if s.sum() > 3 else (np.nan, np.nan)
        out.update(share_end=y[-1], fit_lo=a[s][0, 2], intercept=coef[1], slope=coef[0], tan_theta=np.pi * coef[0])
    return out


def measure(run, speed_range=(8.0, 12.0), fit_from=0.0, bins=180, mutant=1, fit_to=np.inf):
    """`measure_rows` of the run's `front_rows`."""
    return measure_rows(front_rows(run, bins, mutant), speed_range, fit_from, fit_to)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--speed-range", nargs=2, type=float, default=(8.0, 12.0))
    ap.add_argument("--mutant", type=int, default=1)
    ap.add_argument("--bins", type=int, default=180)
    ap.add_argument("--fit-from", type=float, default=0.0, help="fit the log spiral over R ≥ this (l0) only")
    args = ap.parse_args()
    for run in args.runs:
        m = measure(run, tuple(args.speed_range), args.fit_from, args.bins, args.mutant)
        lo, hi = args.speed_range
        print(f"{run}: N {m['n0']:.0f} → {m['n_end']:.0f}, R {m['r_first']:.2f} → {m['r_end']:.2f}; "
              f"dR/dt over R ∈ [{lo:g}, {hi:g}]: {m['speed']:.3f} ({m['speed_frames']} frames)")
        if "tan_theta" in m:
            print(f"  front share {m['share0']:.3f} at R0 = {m['r0']:.2f} (assigned) → {m['share_end']:.3f} at R = "
                  f"{m['r_end']:.2f}; fit over R ∈ [{m['fit_lo']:.2f}, {m['r_end']:.2f}]: {m['intercept']:.4f} + "
                  f"{m['slope']:.4f}·ln(R/R0), tan θ = π·slope = {m['tan_theta']:.3f}")


if __name__ == "__main__":
    main()
