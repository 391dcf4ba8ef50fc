#!/usr/bin/env python3
"""The Huygens sector test drawn (docs/GENETICS.md, "Range expansions"): per aspect ratio, the mutant's share of the
front against ln(R/R0) for every sector colony (thin), their mean ± s.e. in bins of ln(R/R0) (where 80 % of the
colonies reach), and two lines of the
construction's slope tan θ/π (tan θ = √(ratio² − 1), the pure colonies' speed ratio over R ∈ [LO, HI]): from the
mean share at R0 (dotted) and from the mean share at R = LO (dashed), where the late fit of the tables starts.
    .venv-test/bin/python scripts/plot-huygens.py FRONTS.csv OUT.png --window A LO HI [--window ...]
FRONTS.csv: scripts/huygens-table.py --write-fronts (docs/genetics/huygens/fronts.csv). Needs numpy, gsd and matplotlib."""
import argparse
import math

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from huygens_fronts import construction, pure_speeds, read_fronts  # noqa: E402

BIN = 0.05
# the mean is drawn where at least this share of the colonies reach
MIN_SHARE = 0.8


def binned_mean(curves, bin_width=BIN, min_share=0.0):
    """Per bin of x (width `bin_width`, from 0): (centre, mean, s.e.) over the curves with a point in it, each
    curve's points in a bin averaged first; `curves` is a list of (x, y) arrays. Bins that fewer than `min_share` of
    the curves reach are left out (where the colonies end, the mean would follow the few that reach it)."""
    per_bin = {}
    for x, y in curves:
        k = np.floor(x / bin_width).astype(int)
        for b in np.unique(k):
            per_bin.setdefault(int(b), []).append(float(y[k == b].mean()))
    out = []
    for b in sorted(per_bin):
        v = np.array(per_bin[b])
        if len(v) < min_share * len(curves):
            continue
        se = v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else 0.0
        out.append(((b + 0.5) * bin_width, v.mean(), se))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fronts")
    ap.add_argument("out")
    ap.add_argument("--window", nargs=3, action="append", required=True, metavar=("A", "LO", "HI"))
    args = ap.parse_args()
    fronts = read_fronts(args.fronts)
    fig, axes = plt.subplots(1, len(args.window), figsize=(4.2 * len(args.window), 3.8), constrained_layout=True,
                             squeeze=False)
    for ax, (a, lo, hi) in zip(axes[0], args.window):
        lo, hi = float(lo), float(hi)
        curves = []
        for (ka, kind, _), rows in sorted(fronts.items()):
            if ka != a or kind != "sector":
                continue
            s = ~np.isnan(rows[:, 3])
            r0 = rows[s][0, 2]
            x, y = np.log(rows[s, 2] / r0), rows[s, 3]
            curves.append((x, y, r0))
            ax.plot(x, y, color="0.75", lw=0.6)
        if not curves:
            ax.set_title(f"l₀/d₀ = {a}: no sector colony")
            continue
        mean = binned_mean([(x, y) for x, y, _ in curves], min_share=MIN_SHARE)
        ax.fill_between(mean[:, 0], mean[:, 1] - mean[:, 2], mean[:, 1] + mean[:, 2], color="C0", alpha=0.3, lw=0)
        ax.plot(mean[:, 0], mean[:, 1], color="C0", lw=1.5, label=f"sectors, mean ± s.e. ({len(curves)} colonies)")
        v = pure_speeds(fronts, a, (lo, hi))
        tan = construction(np.mean(v["mutant"]) / np.mean(v["wild"])) if v["wild"] and v["mutant"] else np.nan
        if not math.isnan(tan):
            x_end = max(x[-1] for x, _, _ in curves)
            x_lo = float(np.mean([math.log(lo / r0) for _, _, r0 in curves]))
            at = lambda x0: float(np.interp(x0, mean[:, 0], mean[:, 1]))  # noqa: E731
            xs = np.array([0.0, x_end])
            ax.plot(xs, at(mean[0, 0]) + tan / math.pi * (xs - mean[0, 0]), color="C3", ls=":", lw=1.2,
                    label=f"construction from R₀, tan θ = {tan:.3f}")
            xs = np.array([x_lo, x_end])
            ax.plot(xs, at(x_lo) + tan / math.pi * (xs - x_lo), color="C3", ls="--", lw=1.2,
                    label=f"construction from R = {lo:g} l₀")
            ax.axvspan(x_lo, x_end, color="0.93", zorder=0)
        ax.set_xlabel("ln(R / R₀)")
        ax.set_ylabel("mutant share of the front")
        ax.set_title(f"l₀/d₀ = {a}: f = 1.5 sector, R₀ at 1,000 rods")
        ax.set_xlim(left=0)
        ax.legend(loc="upper left", fontsize=7, frameon=False)
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
