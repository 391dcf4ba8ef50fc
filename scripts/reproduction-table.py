#!/usr/bin/env python3
"""The table of finished study tasks (docs/reproduction/README.md) from the collected outputs:
    python3 scripts/reproduction-table.py docs/reproduction/paper-implicit
One row per task: aspect ratio, seed, τ̄ of the final frame, the ensemble-mean H0 (per l0), the
correlation length averaged over frames (l0), and the run's size, steps and wall time."""
import glob, json, sys, tomllib

root = sys.argv[1]
rows = []
for d in sorted(glob.glob(f"{root}/tasks/*")):
    cfg = tomllib.load(open(f"{d}/config.toml", "rb"))
    s = json.load(open(f"{d}/run/analysis/summary.json"))
    r = json.load(open(f"{d}/run/run.json"))
    rows.append((cfg["aspect_ratio"], cfg["seed"], d.split("/")[-1], s["tau_bar"], s["H0_mean"],
                 s["correlation_length_mean"], r["cells"], r["steps"], r["wall_time_s"]))
rows.sort()
print("| a = l0/d0 | seed | task | τ̄ (final frame) | H0 (ensemble mean, 1/l0) | correlation length, mean over frames (l0) | cells | steps | run wall time (s) |")
print("|---|---|---|---|---|---|---|---|---|")
for a, sd, task, tau, h0, xi, n, st, w in rows:
    xi = "—" if xi is None else f"{xi:.2f}"  # undefined where the correlation never falls to its threshold
    print(f"| {a:g} | {sd} | {task} | {tau:.2f} | {h0:.3f} | {xi} | {n} | {st} | {w:.0f} |")
print(f"\n{len(rows)} tasks.")
