"""The Huygens sector test per aspect ratio (docs/GENETICS.md, "Range expansions"): from a directory of runs of
docs/examples/range-sector.toml and its pure colonies, named aA-sector-sS, aA-pure-wild-sS and aA-pure-mutant-sS,
the pure colonies' front speeds over R ∈ [LO, HI], their ratio v_m/v_w and the construction's tan θ = √(ratio² − 1),
and every sector colony's log-spiral slope tan θ fitted from R0 and from R ≥ LO, with the mean ± s.e. (the
construction's own s.e. from the pure colonies' spread where there are two or more of each).
  python scripts/huygens-table.py RUNS --window A LO HI [--window A LO HI ...] [--split A R ...] [--write-fronts CSV]
  python scripts/huygens-table.py --fronts CSV --window A LO HI ...   (the same table from the fronts alone)
--split A R also fits each colony of aspect ratio A over LO ≤ R' < R and over R' ≥ R separately (mean ± s.e. of
each, and of the rise paired over colonies): whether the late slope still rises toward the construction.
Runs not yet complete (run.json status) are skipped. --write-fronts writes every colony's front per frame (columns
aspect_ratio, kind, seed, time, n, R, share; range-expansion.py's `front_rows`) to CSV, from which --fronts prints the
same table without the trajectories (docs/genetics/huygens/fronts.csv is that file for GENETICS.md's tables).
Needs numpy and gsd (.venv-test has both)."""
import argparse
import math

from huygens_fronts import (colonies, construction, fronts_from_runs, pure_speeds, range_expansion, read_fronts,
                            write_fronts)
from sweep_tables import mean_se


ap = argparse.ArgumentParser()
ap.add_argument("runs", nargs="?")
ap.add_argument("--fronts", help="read the colonies' fronts from this CSV (--write-fronts) instead of RUNS")
ap.add_argument("--write-fronts", help="write the colonies' fronts to this CSV")
ap.add_argument("--window", nargs=3, action="append", required=True, metavar=("A", "LO", "HI"),
                help="aspect ratio, and the R range (l0) of the speeds and of the late fit")
ap.add_argument("--split", nargs=2, action="append", default=[], metavar=("A", "R"),
                help="aspect ratio, and the radius (l0) at which the late fit is also split in two")
args = ap.parse_args()
if (args.runs is None) == (args.fronts is None):
    raise SystemExit("give RUNS or --fronts CSV")
splits = {a: float(r) for a, r in args.split}
fronts = read_fronts(args.fronts) if args.fronts else fronts_from_runs(args.runs, [w[0] for w in args.window])
if args.write_fronts:
    write_fronts(args.write_fronts, fronts)


measure = range_expansion.measure_rows
for a, lo, hi in args.window:
    lo, hi = float(lo), float(hi)
    speeds, errs, counts = {}, {}, {}
    for kind, v in pure_speeds(fronts, a, (lo, hi)).items():
        speeds[kind], errs[kind] = mean_se(v) if v else (float("nan"), float("nan"))
        counts[kind] = len(v)
    ratio = speeds["mutant"] / speeds["wild"]
    pred = construction(ratio)
    # standard errors propagated to first order (nan with one pure colony of a kind)
    ratio_se = ratio * math.hypot(errs["wild"] / speeds["wild"], errs["mutant"] / speeds["mutant"])
    pred_se = ratio / pred * ratio_se
    print(f"\na = {a}: pure colonies dR/dt over R ∈ [{lo:g}, {hi:g}]: wild {speeds['wild']:.3f} ± {errs['wild']:.3f} "
          f"({counts['wild']}), mutant {speeds['mutant']:.3f} ± {errs['mutant']:.3f} ({counts['mutant']}); ratio "
          f"{ratio:.3f} ± {ratio_se:.3f}; Huygens tan θ = √(ratio² − 1) = {pred:.3f} ± {pred_se:.3f}")
    print("| colony | dR/dt | mutant share of the front: at R0 → at the end | tan θ from R0 | over R ≥ LO |")
    print("|---|---|---|---|---|")
    early, late, halves = [], [], ([], [])
    for seed, rows in colonies(fronts, a, "sector"):
        if a in splits:
            halves[0].append(measure(rows, (lo, hi), lo, fit_to=splits[a])["tan_theta"])
            halves[1].append(measure(rows, (lo, hi), splits[a])["tan_theta"])
        m0 = measure(rows, (lo, hi), 0.0)
        m1 = measure(rows, (lo, hi), lo)
        early.append(m0["tan_theta"])
        late.append(m1["tan_theta"])
        print(f"| a{a}-sector-s{seed} | {m0['speed']:.3f} | {m0['share0']:.3f} → {m0['share_end']:.3f} "
              f"(R = {m0['r_end']:.1f}) | {m0['tan_theta']:.3f} | {m1['tan_theta']:.3f} |")
    if early:
        (me, se), (ml, sl) = mean_se(early), mean_se(late)
        print(f"| mean ± s.e. ({len(early)} colonies) | | | {me:.3f} ± {se:.3f} | {ml:.3f} ± {sl:.3f} |")
        both = math.hypot(sl, pred_se) if not math.isnan(pred_se) else sl
        print(f"late fit against the construction: ({ml:.3f} − {pred:.3f}) / {both:.3f} = {(ml - pred) / both:.1f} s.e. "
              "(the fit's and, where known, the construction's)")
    if a in splits and early:
        (m0, s0), (m1, s1) = mean_se(halves[0]), mean_se(halves[1])
        dm, ds = mean_se([b - e for e, b in zip(*halves)])
        print(f"split at R = {splits[a]:g}: tan θ over [{lo:g}, {splits[a]:g}) {m0:.3f} ± {s0:.3f}, over R ≥ {splits[a]:g} "
              f"{m1:.3f} ± {s1:.3f} ({len(halves[1])} colonies); the rise, paired over colonies, {dm:.3f} ± {ds:.3f}")
