"""Collect issue 19's study (preset `genetics`) into the repository and summarise it.

  python3 scripts/genetics-collect.py SWEEP_OUT docs/genetics/sweep

For every finished task of SWEEP_OUT (its done.json), copies the small files that `colony figures` needs to
redraw the study's panel without trajectories (config.toml, done.json, run/run.json and run/analysis/
summary.json, frames.csv, order.csv, strains.csv) to DEST/tasks/NNNN/, writes DEST/colonies.csv (one row per
colony: aspect ratio, growth factor f, seed, cells, mutant cells and fraction, time, steps, wall time), and prints
the per-(a, f) table of docs/GENETICS.md: the mean final mutant fraction ± its standard error against the
well-mixed law (1/N0)(N/N0)^(f-1). Standard library only."""
import csv
import json
import math
import os
import shutil
import sys

src, dest = sys.argv[1], sys.argv[2]
SMALL = ["summary.json", "frames.csv", "order.csv", "strains.csv"]
rows = []
for name in sorted(os.listdir(os.path.join(src, "tasks"))):
    task = os.path.join(src, "tasks", name)
    if not os.path.isfile(os.path.join(task, "done.json")):
        continue
    out = os.path.join(dest, "tasks", name)
    os.makedirs(os.path.join(out, "run", "analysis"), exist_ok=True)
    for f in ["config.toml", "done.json"]:
        shutil.copyfile(os.path.join(task, f), os.path.join(out, f))
    shutil.copyfile(os.path.join(task, "run", "run.json"), os.path.join(out, "run", "run.json"))
    for f in SMALL:
        shutil.copyfile(os.path.join(task, "run", "analysis", f), os.path.join(out, "run", "analysis", f))
    run = json.load(open(os.path.join(task, "run", "run.json")))
    summary = json.load(open(os.path.join(task, "run", "analysis", "summary.json")))
    p = run["params"]
    k = p["assign_strains"]["mutant"]
    strain = p["strains"][k]
    fate = summary["strains"]["fates"][strain["name"]]
    rows.append({
        "task": name,
        "aspect_ratio": p["aspect_ratio"],
        "growth_factor": strain["growth_factor"],
        "seed": p["seed"],
        "n0": p["assign_strains"]["at_cells"],
        "cells": run["cells"],
        "mutant_cells": fate["final_count"],
        "mutant_fraction": fate["final_fraction"],
        "time": run["time"],
        "steps": run["steps"],
        "wall_time_s": round(run["wall_time_s"], 1),
    })
with open(os.path.join(dest, "colonies.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["task"])
    w.writeheader()
    w.writerows(rows)

print("| a | f | colonies | mutant fraction at the end, mean ± s.e. | well-mixed (1/N0)(N/N0)^(f−1) | ratio |")
print("|---|---|---|---|---|---|")
groups = sorted({(r["aspect_ratio"], r["growth_factor"]) for r in rows})
for a, g in groups:
    v = [r for r in rows if r["aspect_ratio"] == a and r["growth_factor"] == g]
    x = [r["mutant_fraction"] for r in v]
    m = sum(x) / len(x)
    se = math.sqrt(sum((y - m) ** 2 for y in x) / (len(x) - 1) / len(x)) if len(x) > 1 else float("nan")
    n = sum(r["cells"] for r in v) / len(v)
    n0 = v[0]["n0"]
    law = (1 / n0) * (n / n0) ** (g - 1)
    print(f"| {a:g} | {g:g} | {len(v)} | {m:.4f} ± {se:.4f} | {law:.4f} | {m / law:.2f} |")
