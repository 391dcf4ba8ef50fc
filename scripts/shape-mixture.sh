#!/usr/bin/env bash
# Issue 19's shape-mixture validation: a 50/50 mixture of aspect ratio 2 and 10 at a shared diameter d0,
# assigned at N0 = 100 cells, grown to N rods, one run directory per seed (resumable: a seed whose
# directory holds DONE is skipped; an unfinished one is run again from scratch).
#   scripts/shape-mixture.sh COLONY_BINARY OUT_DIR [N=10000] [SEEDS=10] [FIRST_SEED=1] [SHORT_LENGTH=0.2]
# SHORT_LENGTH = 1.0 is the control: two strains of one shape (aspect ratio 10), labels only.
# Then: python3 scripts/shape-mixture-collect.py COLONY_BINARY OUT_DIR CSV (the per-seed segregation index).
# The two strains have equal doubling times (growth_factor ∝ division_length: λ_s = λ·f_s/L_s, docs/MODEL.md
# "Strains"), so their shares stay what they are just after the assignment and any sorting is mechanical, not
# selection. Each cell at N0 is one strain or the other with probability ½; a cell made short divides at once down
# to the short length, so from then on the areas are ≈ 50/50 and the numbers ≈ 1 long : 6 short.
set -euo pipefail
bin=$1 out=$2 n=${3:-10000} seeds=${4:-10} first=${5:-1} short=${6:-0.2}
mkdir -p "$out"
for seed in $(seq "$first" $((first + seeds - 1))); do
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
division_length = $short
growth_factor = $short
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
