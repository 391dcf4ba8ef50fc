"""Per-seed results of scripts/shape-mixture.sh: `colony analyze strains RUN --frames last --spatial` on every
finished seed (its analysis/ written beside it), one CSV row per seed, then mean ± s.e. over the seeds.
  python3 scripts/shape-mixture-collect.py COLONY_BINARY RUNS_DIR OUT_CSV
Strains `long` (aspect ratio 10) and `short` (aspect ratio 2); rho_* = mean r/R over the strain's rods,
index_long_minus_short = rho_long − rho_short (> 0: the long cells lie further out; the table's
segregation_index is its negative, short − long, as `short` is the second strain); rim = the last bin,
r/R >= 0.9."""
import csv
import math
import os
import subprocess
import sys

binary, runs, out_csv = sys.argv[1:4]


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


out = []
for name in sorted(os.listdir(runs), key=lambda n: (len(n), n)):
    d = os.path.join(runs, name)
    if not (os.path.isdir(d) and os.path.exists(os.path.join(d, "DONE"))):
        continue
    a = os.path.join(d, "analysis")
    subprocess.run([binary, "analyze", "strains", d, "--frames", "last", "--spatial", "--out", a, "--quiet"], check=True)
    space = rows(os.path.join(a, "strain_space.csv"))[-1]
    radial = [r for r in rows(os.path.join(a, "strain_radial.csv")) if r["frame"] == space["frame"]]
    pair = [r for r in rows(os.path.join(a, "strain_pairs.csv")) if r["frame"] == space["frame"] and r["a"] != r["b"]][0]
    rim = radial[-1]
    n_long = sum(int(r["count_long"]) for r in radial)
    area_long, area_short = float(pair["area_a"]), float(pair["area_b"])
    out.append({
        "seed": int(name[1:]),
        "n_cells": int(space["n_cells"]),
        "time": float(space["time"]),
        "fraction_long": n_long / int(space["n_cells"]),
        "area_fraction_long": area_long / (area_long + area_short),
        "R": float(space["R"]),
        "rho_long": float(space["mean_r_long"]),
        "rho_short": float(space["mean_r_short"]),
        "index_long_minus_short": float(space["mean_r_long"]) - float(space["mean_r_short"]),
        "rim_fraction_long": float(rim["fraction_long"]),
        "rim_area_fraction_long": float(rim["area_fraction_long"]),
        "H0_total": float(space["H0_total"]),
    })
keys = list(out[0].keys())
with open(out_csv, "w", newline="") as f:
    w = csv.DictWriter(f, keys, lineterminator="\n")
    w.writeheader()
    for r in out:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
n = len(out)
for k in keys[3:]:
    v = [r[k] for r in out]
    m = sum(v) / n
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1) / n) if n > 1 else float("nan")
    print(f"{k}: {m:.4f} ± {se:.4f} (s.e., {n} seeds)")
print("seeds with index_long_minus_short > 0:", sum(r["index_long_minus_short"] > 0 for r in out), "of", n)
print("seeds with rim_area_fraction_long > area_fraction_long:",
      sum(r["rim_area_fraction_long"] > r["area_fraction_long"] for r in out), "of", n)
