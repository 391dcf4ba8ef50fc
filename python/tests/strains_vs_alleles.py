"""Issue 19's check that the strain analysis agrees with the allele analysis (run by
crates/cli/tests/python_package.rs): python strains_vs_alleles.py COLONY_BINARY WORK_DIR.

Two neutral strains assigned at N0 = 100, each cell independently with probability 1/2, are the same random process
as the allele analysis's assignment at n_min = 100: colonies grown this way must give the same H0 = C_BY/A_B from
their strain labels (colony.analysis.mixing) as `colony analyze` gives from its own allele ensemble, within the
seed-to-seed error. Eight colonies to 1,000 rods; a paired comparison over colonies."""
import json
import os
import subprocess
import sys

import numpy as np

import colony

binary, work = sys.argv[1], sys.argv[2]
by_strain, by_allele = [], []
for seed in range(1, 9):
    out = os.path.join(work, f"neutral{seed}")
    run = colony.run(out, progress=False, seed=seed, max_cells=1000, aspect_ratio=5,
                     strains=[{"name": "blue"}, {"name": "yellow"}],
                     assign_strains={"mode": "fractions", "fractions": [0.5, 0.5]})
    by_strain.append(colony.analysis.mixing(run.frame(-1), run.diameter)["H0"])
    subprocess.run([binary, "analyze", out, "-q"], check=True, capture_output=True)
    summary = json.load(open(os.path.join(out, "analysis", "summary.json")))
    by_allele.append(summary["H0_mean"])
s, a = np.array(by_strain), np.array(by_allele)
d = s - a
se = d.std(ddof=1) / np.sqrt(len(d))
print(f"H0 from strains {s.mean():.4f} ± {s.std(ddof=1) / np.sqrt(len(s)):.4f}, from the allele ensemble "
      f"{a.mean():.4f} ± {a.std(ddof=1) / np.sqrt(len(a)):.4f}; paired difference {d.mean():+.4f} ± {se:.4f}")
assert abs(d.mean()) < 3 * se, "strain H0 and allele H0 disagree beyond 3 standard errors"
assert abs(s.mean() / a.mean() - 1) < 0.15, "strain H0 and allele H0 differ by more than 15 %"
print("ok")
