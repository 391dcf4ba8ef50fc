"""scripts/range-mixed-collect.py and scripts/genetics-collect.py over a study grown on two machines: what the second
collection writes covers the colonies of the first too. Run by crates/cli/tests/analysis_scripts.rs (pytest)."""
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(__file__)
SCRIPT = os.path.join(HERE, "..", "range-mixed-collect.py")
sys.path.insert(0, os.path.join(HERE, ".."))
from sweep_tables import SMALL  # noqa: E402


def write_task(sweep, dest, index, seed, sectors):
    """A finished sweep task of SWEEP_OUT with its spatial tables already measured in DEST (so no binary runs)."""
    name = f"{index:04d}"
    task = os.path.join(sweep, "tasks", name)
    analysis = os.path.join(task, "run", "analysis")
    os.makedirs(analysis)
    open(os.path.join(task, "config.toml"), "w").write("")
    open(os.path.join(task, "done.json"), "w").write("{}")
    run = {"params": {"aspect_ratio": 10.0, "seed": seed, "strains": [{"name": "A"}, {"name": "B"}],
                      "assign_strains": {"at_cells": 1000}},
           "cells": 10000, "time": 50.0, "steps": 100, "wall_time_s": 3.0}
    json.dump(run, open(os.path.join(task, "run", "run.json"), "w"))
    for f in SMALL:
        open(os.path.join(analysis, f), "w").write("")
    with open(os.path.join(analysis, "frames.csv"), "w") as f:
        f.write("n_cells,mask_area\n10,1.0\n1000,314.159\n")
    measured = os.path.join(dest, "tasks", name, "run", "analysis")
    os.makedirs(measured)
    with open(os.path.join(measured, "strain_sectors.csv"), "w") as f:
        f.write(f"r,covered,sectors\n4,1.0,{sectors}\n")
    with open(os.path.join(measured, "strain_front.csv"), "w") as f:
        f.write("edge_radius,front_A,front_B\n15.0,3,4\n")
    with open(os.path.join(measured, "strain_heterozygosity.csv"), "w") as f:
        f.write("r,lag,h,h_mixed,covered\n12,0.03125,0.25,0.5,1.0\n")


def test_a_second_collection_keeps_the_colonies_of_the_first(tmp_path):
    dest = tmp_path / "dest"
    for machine, index, seed, sectors in [("one", 0, 1, 4), ("two", 1, 2, 8)]:
        write_task(str(tmp_path / machine), str(dest), index, seed, sectors)
        out = subprocess.run([sys.executable, SCRIPT, str(tmp_path / machine), str(dest), "/nonexistent/colony"],
                             capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(open(dest / "colonies.csv")))
    assert [(r["task"], r["seed"], r["sectors_r4"]) for r in rows] == [("0000", "1", "4"), ("0001", "2", "8")]
    # the table of sectors: two colonies, mean 6 ± 2 at r = 4
    assert "| 10 | 2 | 15.0 | 6.0 ± 2.0 (2) |" in out
    # R0 = √(314.159/π) = 10 l0: the ring at r = 12 is in the bin 2–4 l0 past it, H/H_mix = 0.5 in both
    assert "| 10 | 10.0 | 0.50 ± 0.00 (2) |" in out


def test_genetics_collect_keeps_the_colonies_of_an_earlier_collection(tmp_path):
    script = os.path.join(HERE, "..", "genetics-collect.py")
    dest = tmp_path / "dest"
    for machine, index, fraction in [("one", 0, 0.25), ("two", 1, 0.75)]:
        write_task(str(tmp_path / machine), str(dest), index, index + 1, 4)
        task = tmp_path / machine / "tasks" / f"{index:04d}"
        run = json.load(open(task / "run" / "run.json"))
        run["params"]["strains"] = [{"name": "wild", "growth_factor": 1.0}, {"name": "mutant", "growth_factor": 1.1}]
        run["params"]["assign_strains"]["mutant"] = 1
        json.dump(run, open(task / "run" / "run.json", "w"))
        summary = {"strains": {"fates": {"mutant": {"final_count": 1, "final_fraction": fraction}}}}
        json.dump(summary, open(task / "run" / "analysis" / "summary.json", "w"))
        out = subprocess.run([sys.executable, script, str(tmp_path / machine), str(dest)],
                             capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(open(dest / "colonies.csv")))
    assert [(r["task"], r["mutant_fraction"]) for r in rows] == [("0000", "0.25"), ("0001", "0.75")]
    assert "| 10 | 1.1 | 2 | 0.5000 ± 0.2500 |" in out
