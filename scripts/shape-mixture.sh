#!/usr/bin/env bash
# Issue 19's shape-mixture validation: a 50/50 mixture of aspect ratio 2 and 10 at a shared diameter d0,
# assigned at N0 = 100 cells, grown to N rods, one run directory per seed (resumable: a seed whose
# directory holds DONE is skipped; an unfinished one is run again from scratch).
#   scripts/shape-mixture.sh COLONY_BINARY OUT_DIR [N=10000] [SEEDS=10]
# Then: scripts/shape-mixture-collect.sh COLONY_BINARY OUT_DIR CSV (the per-seed segregation index).
# The two strains have equal doubling times (growth_factor ∝ division_length: λ_s = λ·f_s/L_s, docs/MODEL.md
# "Strains"), so the mixture stays 50/50 in number and any sorting is mechanical, not selection.
set -euo pipefail
bin=$1 out=$2 n=${3:-10000} seeds=${4:-10}
mkdir -p "$out"
for seed in $(seq 1 "$seeds"); do
  d="$out/s$seed"
  [ -e "$d/DONE" ] && continue
  cfg="$out/s$seed.toml"
  cat >"$cfg" <<TOML
aspect_ratio = 10
max_cells = $n
frame_interval = 0.5
seed = $seed
integrator = "implicit"
[[strains]]
name = "long"
division_length = 1.0
growth_factor = 1.0
[[strains]]
name = "short"
division_length = 0.2
growth_factor = 0.2
[assign_strains]
mode = "fractions"
fractions = [0.5, 0.5]
at_cells = 100
TOML
  start=$(date +%s)
  RAYON_NUM_THREADS=1 nice -n 15 "$bin" run --config "$cfg" --out "$d" --force >"$out/s$seed.log" 2>&1
  echo "seed $seed: $(( $(date +%s) - start )) s" >>"$out/times.txt"
  touch "$d/DONE"
done
