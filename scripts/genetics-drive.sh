#!/usr/bin/env bash
# Run issue 19's study (preset `genetics`: aspect ratio 2, 5, 10 × mutant growth factor 0.9, 1, 1.1 × seeds 1–20)
# one task at a time in an order that completes whole seeds first (seed 1 of every aspect ratio and f, then seed 2, …),
# so a partial study is balanced; each task resumable and skipped when complete (`colony sweep task`), under nice:
#   COLONY=target/release/colony bash scripts/genetics-drive.sh OUT [LOG]
# A second worker on the other core can start from the last seed (SEED_ORDER=desc); the two meet in the
# middle, and a task the other worker holds is refused by its lock and left to it.
# Task numbering (aspect_ratio, seed, strains[1].growth_factor; the last fastest): a_idx·60 + (seed − 1)·3 + f_idx.
set -u
C=${COLONY:-target/release/colony}
OUT=${1:?sweep output directory}; LOG=${2:-genetics-drive.log}
seeds=$(seq 0 19); [ "${SEED_ORDER:-asc}" = desc ] && seeds=$(seq 19 -1 0)
for s in $seeds; do for a in 0 1 2; do for f in 0 1 2; do
  i=$((a * 60 + s * 3 + f))
  [ -f "$OUT/tasks/$(printf %04d "$i")/done.json" ] && continue
  echo "$(date -u +%FT%TZ) task $i" >> "$LOG"
  RAYON_NUM_THREADS=1 nice -n 19 "$C" sweep task --preset genetics --out "$OUT" --index "$i" >> "$LOG" 2>&1
  echo "$(date -u +%FT%TZ) task $i exit $?" >> "$LOG"
done; done; done
