"""Collect issue 20's sector study (preset `range-mixed`) into the repository and summarise it.

  python3 scripts/range-mixed-collect.py SWEEP_OUT docs/genetics/range-mixed COLONY_BINARY

For every finished task of SWEEP_OUT (its done.json), copies the small files that `colony figures` needs to redraw
panel gen3 without trajectories (config.toml, done.json, run/run.json, run/analysis/summary.json, frames.csv,
order.csv, strains.csv) to DEST/tasks/NNNN/, adds the last frame's strain_sectors.csv, strain_heterozygosity.csv
and strain_front.csv of `colony analyze strains RUN --spatial --frames -1` (docs/ANALYSIS.md "Sectors versus
radius", "Heterozygosity on rings", "Strains at the front"; measured once, kept), writes DEST/colonies.csv (one row
per colony: aspect ratio, seed, cells, radius, time, steps, wall time, the sectors at each ring) over every colony
collected into DEST (so a study grown on several machines accumulates there), and prints
docs/GENETICS.md's tables: per aspect ratio the mean ± standard error, over the colonies whose ring is inside (≥
half of its points in a rod), of the number of sectors at rings r = 4, 6, … l0, of H/H_mix at the lags
HET_LAGS, and of H/H_mix at the first lag on each colony's outermost ring inside (colonies.csv: r_outer,
h_ratio_outer), and of H/H_mix at the first lag against the expansion r − R0, R0 = √(mask area/π) at the first
frame with the strains assigned (colonies.csv: r0), in bins of EXPANSION_BIN l0 (each colony's rings in a bin
averaged first). Standard library only."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from sweep_tables import collect_finished, collected, mean_se

src, dest, colony = sys.argv[1], sys.argv[2], sys.argv[3]
SPATIAL = ["strain_sectors.csv", "strain_heterozygosity.csv", "strain_front.csv"]
HET_LAGS = [1 / 32, 1 / 8]  # turns: the two lags of the heterozygosity tables
MIN_COVERED = 0.5  # as panel gen3 (crates/figures/src/range_panels.rs)
EXPANSION_BIN = 2.0  # l0: the bins of r − R0


def assignment_radius(analysis, at_cells):
    """√(mask area/π) at the first frame of frames.csv with at least at_cells cells (the strains' assignment)."""
    with open(os.path.join(analysis, "frames.csv")) as f:
        for r in csv.DictReader(f):
            if int(r["n_cells"]) >= at_cells and r["mask_area"]:
                return math.sqrt(float(r["mask_area"]) / math.pi)
    return float("nan")


def spatial(run_dir, out_analysis):
    """The last frame's sector and front tables, measured once into out_analysis."""
    if all(os.path.isfile(os.path.join(out_analysis, f)) for f in SPATIAL):
        return
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([colony, "analyze", "strains", run_dir, "--spatial", "--frames", "-1", "--out", tmp, "--quiet"],
                       check=True)
        for f in SPATIAL:
            shutil.copyfile(os.path.join(tmp, f), os.path.join(out_analysis, f))


collect_finished(src, dest, lambda task, out: spatial(os.path.join(task, "run"), os.path.join(out, "run", "analysis")))

# the tables cover every colony collected into DEST, from this SWEEP_OUT or an earlier one (another machine)
rows = []
for name, out in collected(dest):
    analysis = os.path.join(out, "run", "analysis")
    run = json.load(open(os.path.join(out, "run", "run.json")))
    p = run["params"]
    with open(os.path.join(analysis, "strain_sectors.csv")) as f:
        rings = {float(r["r"]): (float(r["covered"]), int(r["sectors"])) for r in csv.DictReader(f)}
    with open(os.path.join(analysis, "strain_front.csv")) as f:
        front = list(csv.DictReader(f))[-1]
    het = {}
    with open(os.path.join(analysis, "strain_heterozygosity.csv")) as f:
        for h in csv.DictReader(f):
            if h["h"] and h["h_mixed"] and float(h["h_mixed"]) > 0 and float(h["covered"]) >= MIN_COVERED:
                het[(float(h["r"]), float(h["lag"]))] = float(h["h"]) / float(h["h_mixed"])
    names = [s["name"] for s in p["strains"]]
    rows.append({
        "task": name,
        "aspect_ratio": p["aspect_ratio"],
        "seed": p["seed"],
        "cells": run["cells"],
        "edge_radius": float(front["edge_radius"]),
        "strains_at_front": sum(1 for n in names if int(front[f"front_{n}"]) > 0),
        "time": run["time"],
        "steps": run["steps"],
        "wall_time_s": round(run["wall_time_s"], 1),
        "r0": round(assignment_radius(analysis, p["assign_strains"]["at_cells"]), 3),
        "rings": rings,
        "het": het,
    })
    # the outermost ring inside the colony (covered ≥ half) and H/H_mix there at the first lag
    inside = [r for (r, lag) in het if lag == HET_LAGS[0]]
    rows[-1]["r_outer"] = max(inside) if inside else ""
    rows[-1]["h_ratio_outer"] = het[(max(inside), HET_LAGS[0])] if inside else ""

radii = sorted({r for row in rows for r, (cov, _) in row["rings"].items() if cov >= MIN_COVERED})
with open(os.path.join(dest, "colonies.csv"), "w", newline="") as f:
    w = csv.writer(f)
    keys = [k for k in rows[0] if k not in ("rings", "het")] if rows else ["task"]
    w.writerow(keys + [f"sectors_r{r:g}" for r in radii])
    for row in rows:
        ring = [row["rings"][r][1] if r in row["rings"] and row["rings"][r][0] >= MIN_COVERED else "" for r in radii]
        w.writerow([row[k] for k in keys] + ring)


def cell(x, digits=2):
    """A table cell: mean ± s.e. (count) of the numbers x, or – for none."""
    return "–" if not x else f"{{:.{digits}f}} ± {{:.{digits}f}} ({{}})".format(*mean_se(x), len(x))


def colonies_of(a):
    return [r for r in rows if r["aspect_ratio"] == a]


show = [r for r in radii if r >= 4 and r % 2 == 0]
aspects = sorted({r["aspect_ratio"] for r in rows})
print("| a | colonies | edge radius, mean (l0) | " + " | ".join(f"r = {r:g}" for r in show) + " |")
print("|---|---|---|" + "---|" * len(show))
for a in aspects:
    v = colonies_of(a)
    cells = [cell([row["rings"][r][1] for row in v if r in row["rings"] and row["rings"][r][0] >= MIN_COVERED], 1)
             for r in show]
    edge = sum(r["edge_radius"] for r in v) / len(v)
    print(f"| {a:g} | {len(v)} | {edge:.1f} | " + " | ".join(cells) + " |")
for lag in HET_LAGS:
    print(f"\nH/H_mix at a lag of 1/{1 / lag:g} turn")
    print("| a | colonies | " + " | ".join(f"r = {r:g}" for r in show) + " |")
    print("|---|---|" + "---|" * len(show))
    for a in aspects:
        v = colonies_of(a)
        cells = [cell([row["het"][(r, lag)] for row in v if (r, lag) in row["het"]]) for r in show]
        print(f"| {a:g} | {len(v)} | " + " | ".join(cells) + " |")

print(f"\nH/H_mix at a lag of 1/{1 / HET_LAGS[0]:g} turn on each colony's outermost ring inside")
print("| a | colonies | ring radius, mean (l0) | H/H_mix there, mean ± s.e. |")
print("|---|---|---|---|")
for a in aspects:
    v = [r for r in rows if r["aspect_ratio"] == a and r["r_outer"] != ""]
    if v:
        print("| {:g} | {} | {:.1f} | {:.2f} ± {:.2f} |".format(
            a, len(v), sum(r["r_outer"] for r in v) / len(v), *mean_se([r["h_ratio_outer"] for r in v])))

print(f"\nH/H_mix at a lag of 1/{1 / HET_LAGS[0]:g} turn against the expansion r − R0 (bins of {EXPANSION_BIN:g} l0)")
bins = sorted({math.floor((r - row["r0"]) / EXPANSION_BIN) for row in rows for (r, lag) in row["het"]
               if lag == HET_LAGS[0] and r >= row["r0"]})
print("| a | R0, mean (l0) | " + " | ".join(f"{b * EXPANSION_BIN:g}–{(b + 1) * EXPANSION_BIN:g}" for b in bins) + " |")
print("|---|---|" + "---|" * len(bins))
for a in aspects:
    v = colonies_of(a)
    cells = []
    for b in bins:
        x = []
        for row in v:
            h = [val for (r, lag), val in row["het"].items()
                 if lag == HET_LAGS[0] and r >= row["r0"] and math.floor((r - row["r0"]) / EXPANSION_BIN) == b]
            if h:
                x.append(sum(h) / len(h))
        cells.append(cell(x))
    print("| {:g} | {:.1f} | ".format(a, sum(r["r0"] for r in v) / len(v)) + " | ".join(cells) + " |")
