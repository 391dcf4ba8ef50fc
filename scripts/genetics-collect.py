"""Collect issue 19's study (preset `genetics`) into the repository and summarise it.

  python3 scripts/genetics-collect.py SWEEP_OUT docs/genetics/sweep [COLONY_BINARY] [--front]

For every finished task of SWEEP_OUT (its done.json), copies the small files that `colony figures` needs to redraw
the study's panel without trajectories (config.toml, done.json, run/run.json and run/analysis/summary.json,
frames.csv, order.csv, strains.csv) to DEST/tasks/NNNN/, writes DEST/colonies.csv (one row per colony collected into
DEST, from this SWEEP_OUT or an earlier one: aspect ratio, growth factor f, seed, cells, mutant cells and fraction,
time, steps, wall time), and prints the per-(a, f) table of docs/GENETICS.md: the mean final mutant fraction ± its
standard error against the well-mixed law (1/N0)(N/N0)^(f-1). With COLONY_BINARY, also the mutant clone's shape at
the last frame (`colony analyze strains RUN --spatial`, docs/ANALYSIS.md "Strains in space": area, perimeter, radial
extent, compactness 4πA/P²), kept in DEST/tasks/NNNN/clone.json so that it is measured once. With --front (the range
preset's surfing study, docs/GENETICS.md "Range expansions"), also the mutant at the last frame in the outermost
radial bin (r/R ≥ 0.9, `strain_radial.csv`) and at the front (its rods within 1 l0 of the colony's edge and its share
of the edge's angle, `strain_front.csv`, docs/ANALYSIS.md "Strains at the front"; the table is copied to
DEST/tasks/NNNN/run/analysis/ for panel gen2), and per aspect ratio the share of colonies whose mutant is still there
(it surfed) by both criteria with Wilson 95 % intervals, the same share at the front as the colony's edge passes
R = q·R0 for q in EXPANSION (R0 its edge radius at the assignment), the radius at which each mutant lost by the end
was last at the front, and Fisher's exact test of the surfed share between every pair of aspect ratios (two-sided,
not corrected for the number of pairs). Standard library only."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

from sweep_tables import (at_front_by_expansion, collect_finished, collected, fisher_exact, last_at_front, mean_se,
                          wilson)

front = "--front" in sys.argv
argv = [a for a in sys.argv if a != "--front"]
src, dest = argv[1], argv[2]
colony = argv[3] if len(argv) > 3 else None
EXPANSION = [1.25, 1.5, 2.0, 2.5]  # R/R0: where the survival table looks at the mutant


def clone_shape(run_dir, out, name):
    """The mutant clone's row of strain_clones.csv at the last frame, cached in out/clone.json."""
    cache = os.path.join(out, "clone.json")
    if os.path.isfile(cache):
        shape = json.load(open(cache))
        if not front or "edge_cells" in shape:
            return shape
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([colony, "analyze", "strains", run_dir, "--spatial", "--out", tmp, "--quiet"], check=True)
        with open(os.path.join(tmp, "strain_clones.csv")) as f:
            rows = [r for r in csv.DictReader(f) if r["strain"] == name]
        with open(os.path.join(tmp, "strain_radial.csv")) as f:
            radial = list(csv.DictReader(f))
        if front:
            with open(os.path.join(tmp, "strain_front.csv")) as f:
                edge = list(csv.DictReader(f))
            shutil.copyfile(os.path.join(tmp, "strain_front.csv"), os.path.join(out, "run", "analysis", "strain_front.csv"))
    last = max(rows, key=lambda r: int(r["frame"]))
    shape = {k: float(last[k]) for k in ["area", "perimeter", "r_min", "r_max", "compactness"]}
    if front:
        frame = max(int(r["frame"]) for r in radial)
        outer = [r for r in radial if int(r["frame"]) == frame][-1]
        shape["front_cells"] = int(outer[f"count_{name}"])
        shape["front_total"] = int(outer["cells"])
        last_edge = max(edge, key=lambda r: int(r["frame"]))
        shape["edge_cells"] = int(last_edge[f"front_{name}"])
        shape["edge_total"] = int(last_edge["front_cells"])
        shape["edge_arc"] = float(last_edge[f"arc_{name}"])
    json.dump(shape, open(cache, "w"))
    return shape

collect_finished(src, dest)

# the tables cover every colony collected into DEST, from this SWEEP_OUT or an earlier one (another machine,
# whose clone shapes are in DEST's clone.json)
rows = []
for name, out in collected(dest):
    run = json.load(open(os.path.join(out, "run", "run.json")))
    summary = json.load(open(os.path.join(out, "run", "analysis", "summary.json")))
    p = run["params"]
    k = p["assign_strains"]["mutant"]
    strain = p["strains"][k]
    fate = summary["strains"]["fates"][strain["name"]]
    shape = clone_shape(os.path.join(src, "tasks", name, "run"), out, strain["name"]) if colony else {}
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
        **{f"clone_{k}": v for k, v in shape.items()},
    })
    if front:
        with open(os.path.join(out, "run", "analysis", "strain_front.csv")) as f:
            table = list(csv.DictReader(f))
        _, rows[-1]["at_front"] = at_front_by_expansion(table, strain["name"], rows[-1]["n0"], EXPANSION)
        rows[-1]["last_at_front"] = last_at_front(table, strain["name"], rows[-1]["n0"])
with open(os.path.join(dest, "colonies.csv"), "w", newline="") as f:
    # at_front and last_at_front (the survival tables') are not columns
    columns = [k for k in rows[0] if k not in ("at_front", "last_at_front")] if rows else ["task"]
    w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)

print("| a | f | colonies | mutant fraction at the end, mean ± s.e. | well-mixed (1/N0)(N/N0)^(f−1) | ratio |")
print("|---|---|---|---|---|---|")
groups = sorted({(r["aspect_ratio"], r["growth_factor"]) for r in rows})
for a, g in groups:
    v = [r for r in rows if r["aspect_ratio"] == a and r["growth_factor"] == g]
    m, se = mean_se([r["mutant_fraction"] for r in v])
    n = sum(r["cells"] for r in v) / len(v)
    n0 = v[0]["n0"]
    law = (1 / n0) * (n / n0) ** (g - 1)
    print(f"| {a:g} | {g:g} | {len(v)} | {m:.4f} ± {se:.4f} | {law:.4f} | {m / law:.2f} |")

if colony:
    print()
    print("| a | f | colonies | mutant clone's compactness 4πA/P², mean ± s.e. | its radial extent r_max − r_min (l0), mean ± s.e. |")
    print("|---|---|---|---|---|")
    for a, g in groups:
        v = [r for r in rows if r["aspect_ratio"] == a and r["growth_factor"] == g]

        def ms(x):
            return "{:.3f} ± {:.3f}".format(*mean_se(x))

        comp = ms([r["clone_compactness"] for r in v])
        ext = ms([r["clone_r_max"] - r["clone_r_min"] for r in v])
        print(f"| {a:g} | {g:g} | {len(v)} | {comp} | {ext} |")

if front:

    print()
    print("| a | colonies | in the outer bin r/R ≥ 0.9 | share, Wilson 95 % | within 1 l0 of the edge (surfed) | share, Wilson 95 % | its rods there, mean (surfers) | its share of the edge's angle, mean (surfers) |")
    print("|---|---|---|---|---|---|---|---|")
    for a in sorted({r["aspect_ratio"] for r in rows}):
        v = [r for r in rows if r["aspect_ratio"] == a]
        k = sum(1 for r in v if r["clone_front_cells"] > 0)
        lo, hi = wilson(k, len(v))
        surf = [r for r in v if r["clone_edge_cells"] > 0]
        ke = len(surf)
        elo, ehi = wilson(ke, len(v))
        cells = f"{sum(r['clone_edge_cells'] for r in surf) / ke:.1f}" if surf else "–"
        arc = f"{sum(r['clone_edge_arc'] for r in surf) / ke:.4f}" if surf else "–"
        print(f"| {a:g} | {len(v)} | {k} | {k / len(v):.2f} [{lo:.2f}, {hi:.2f}] | {ke} | {ke / len(v):.2f} [{elo:.2f}, {ehi:.2f}] | {cells} | {arc} |")

    # the same as the colony expands: at the front at the first frame whose edge radius reaches q·R0
    aspects = sorted({r["aspect_ratio"] for r in rows})
    print()
    print("| a | colonies | " + " | ".join(f"at the front at R = {q:g} R0" for q in EXPANSION) + " |")
    print("|---|---|" + "---|" * len(EXPANSION))
    for a in aspects:
        v = [r for r in rows if r["aspect_ratio"] == a]
        cells = []
        for j in range(len(EXPANSION)):
            at = [r["at_front"][j] for r in v if r["at_front"][j] is not None]
            cells.append("{}/{} [{:.2f}, {:.2f}]".format(sum(at), len(at), *wilson(sum(at), len(at))) if at else "–")
        print(f"| {a:g} | {len(v)} | " + " | ".join(cells) + " |")

    # the mutants not at the front at the end: where they were last there, and how far the colony grew after
    lost = [r for r in rows if r["clone_edge_cells"] == 0]
    if lost:
        print()
        print("| a | seed | task | last at the front at R = | the colony's end |")
        print("|---|---|---|---|---|")
        for r in sorted(lost, key=lambda r: (r["aspect_ratio"], r["seed"])):
            seen, end = r["last_at_front"]
            seen = "never" if seen is None else f"{seen:.2f} R0"
            print(f"| {r['aspect_ratio']:g} | {r['seed']} | {r['task']} | {seen} | {end:.2f} R0 |")

    # every pair of aspect ratios, surfed (within 1 l0 of the edge) against not: no correction for the pairs
    surfed = {a: [r["clone_edge_cells"] > 0 for r in rows if r["aspect_ratio"] == a] for a in aspects}
    print()
    print("| a against a | surfed | Fisher's exact test, two-sided p |")
    print("|---|---|---|")
    for i, a in enumerate(aspects):
        for b in aspects[i + 1:]:
            ka, na, kb, nb = sum(surfed[a]), len(surfed[a]), sum(surfed[b]), len(surfed[b])
            print(f"| {a:g} against {b:g} | {ka}/{na} against {kb}/{nb} | {fisher_exact(ka, na, kb, nb):.3f} |")
