"""The fronts of the Huygens sector test's colonies (docs/GENETICS.md, "Range expansions"), shared by
scripts/huygens-table.py and scripts/plot-huygens.py: per colony — aspect ratio A, kind (sector, pure-wild,
pure-mutant), seed S, from a run directory named aA-KIND-sS — the rows of range-expansion.py's `front_rows` (time, N,
R, the mutant's share of the front), read from the trajectories or from a CSV of columns aspect_ratio, kind, seed,
time, n, R, share (docs/genetics/huygens/fronts.csv)."""
import glob
import importlib.util
import json
import math
import os
import re

import numpy as np

_spec = importlib.util.spec_from_file_location("range_expansion", os.path.join(os.path.dirname(__file__),
                                                                              "range-expansion.py"))
range_expansion = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(range_expansion)

KINDS = ("sector", "pure-wild", "pure-mutant")
COLUMNS = ["aspect_ratio", "kind", "seed", "time", "n", "R", "share"]


def complete(run):
    """Whether the run's run.json says it is complete."""
    try:
        return json.load(open(os.path.join(run, "run.json")))["status"] == "complete"
    except (OSError, ValueError, KeyError):
        return False


def fronts_from_runs(runs, aspect_ratios):
    """{(a, kind, seed): front rows} of the complete runs named aA-KIND-sS in the directory `runs`."""
    out = {}
    for a in aspect_ratios:
        for kind in KINDS:
            for r in glob.glob(f"{runs}/a{a}-{kind}-s*"):
                m = re.search(r"-s(\d+)$", r)
                if m and complete(r):
                    out[(a, kind, int(m.group(1)))] = range_expansion.front_rows(r)
    return out


def write_fronts(path, fronts):
    """`fronts` ({(a, kind, seed): rows}) as CSV, each number as the shortest text that reads back to it."""
    with open(path, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for (a, kind, seed), rows in sorted(fronts.items(), key=lambda e: (float(e[0][0]), e[0][1], e[0][2])):
            for t, n, r, share in rows:
                # repr of a Python float: the shortest text that reads back to the same double
                share = "nan" if math.isnan(share) else repr(float(share))
                f.write(f"{a},{kind},{seed},{float(t)!r},{int(n)},{float(r)!r},{share}\n")


def read_fronts(path):
    """The CSV of `write_fronts` as {(a, kind, seed): rows}; a file of other columns is refused."""
    rows = {}
    with open(path) as f:
        if f.readline().strip().split(",") != COLUMNS:
            raise SystemExit(f"{path}: expected the columns {','.join(COLUMNS)}")
        for line in f:
            a, kind, seed, *values = line.strip().split(",")
            rows.setdefault((a, kind, int(seed)), []).append([float(v) for v in values])
    return {k: np.array(v) for k, v in rows.items()}


def colonies(fronts, a, kind):
    """(seed, rows) of aspect ratio `a` and `kind` in `fronts`, by seed."""
    return sorted(((s, rows) for (ka, k, s), rows in fronts.items() if ka == a and k == kind), key=lambda e: e[0])


def pure_speeds(fronts, a, speed_range):
    """{"wild": [...], "mutant": [...]}: the front speed dR/dt over `speed_range` of each pure colony of `a`, by seed."""
    return {kind: [range_expansion.measure_rows(rows, speed_range)["speed"] for _, rows in
                   colonies(fronts, a, f"pure-{kind}")] for kind in ("wild", "mutant")}


def construction(ratio):
    """The Huygens construction's tan θ = √(ratio² − 1) for the speed ratio v_m/v_w; nan where ratio ≤ 1."""
    return math.sqrt(ratio * ratio - 1) if ratio > 1 else float("nan")
