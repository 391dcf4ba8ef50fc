"""A first look at issue 19's study: one mutant (growth factor f) given to a random cell at N0 = 100, the colony
grown to N cells, its final fraction; aspect ratios × f × seeds. Resumable: a colony whose row is in the results
CSV is skipped, and each row is appended as soon as its colony is done.
  RAYON_NUM_THREADS=1 python scripts/genetics-first-look.py OUT_DIR RESULTS_CSV [N] [SEEDS]
Needs the colony package (python -m pip install ./python)."""
import csv
import os
import shutil
import sys

import colony

out, results = sys.argv[1], sys.argv[2]
n_final = int(sys.argv[3]) if len(sys.argv) > 3 else 10000
seeds = range(1, 1 + (int(sys.argv[4]) if len(sys.argv) > 4 else 5))
done = set()
if os.path.exists(results):
    with open(results) as f:
        done = {(r["aspect_ratio"], r["growth_factor"], r["seed"]) for r in csv.DictReader(f)}
new_file = not os.path.exists(results)
with open(results, "a", newline="") as f:
    w = csv.writer(f)
    if new_file:
        w.writerow(["aspect_ratio", "growth_factor", "seed", "cells", "mutant_cells", "mutant_fraction", "time", "steps"])
    for seed in seeds:
        for a in (2, 5, 10):
            for g in (0.9, 1.0, 1.1):
                key = (str(a), str(g), str(seed))
                if key in done:
                    continue
                d = os.path.join(out, f"a{a}_f{g}_s{seed}")
                run = colony.run(d, force=True, progress=False, seed=seed, aspect_ratio=a, max_cells=n_final,
                                 strains=[{"name": "wild"}, {"name": "mutant", "growth_factor": g}],
                                 assign_strains={"mode": "mutant", "place": "random", "mutant": "mutant"})
                last = run.frame(-1)
                m = int((last["strain"] == "mutant").sum())
                w.writerow([a, g, seed, len(last), m, m / len(last), last.attrs["time"], run.info["steps"]])
                f.flush()
                shutil.rmtree(d)  # the trajectory is not kept: the row is the result
