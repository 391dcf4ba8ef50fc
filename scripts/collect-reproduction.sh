#!/usr/bin/env bash
# Copy the small outputs of a sweep's finished tasks into the repository (issue 18), so the study
# accumulates across sessions without its trajectories:
#   bash scripts/collect-reproduction.sh SWEEP_ROOT DEST      e.g. … /work/study/paper-implicit docs/reproduction/paper-implicit
# Per finished task (done.json present): config.toml, done.json, run/run.json and the per-run tables
# of run/analysis (summary.json, params.json, frames.csv, order.csv, mixing.csv, tau_time.csv,
# ftle.csv, msd_*.csv, distributions/); defects.csv and tracks.csv only at aspect ratio 10 (the
# defect statistics of Fig. 4). Not copied: trajectory.gsd, lineage.csv, checkpoint.bin, grids/,
# tau_cells.csv (tens of MB per colony).
set -euo pipefail
src=${1:?sweep root}; dest=${2:?destination}
mkdir -p "$dest"
[ -f "$src/manifest.toml" ] && cp "$src/manifest.toml" "$dest/" || true
n=0
for t in "$src"/tasks/*/; do
  [ -f "$t/done.json" ] || continue
  id=$(basename "$t"); out="$dest/tasks/$id"
  [ -f "$out/done.json" ] && cmp -s "$t/done.json" "$out/done.json" && continue
  mkdir -p "$out/run/analysis"
  cp "$t/config.toml" "$t/done.json" "$out/"
  cp "$t/run/run.json" "$out/run/"
  a="$t/run/analysis"
  for f in summary.json params.json frames.csv order.csv mixing.csv tau_time.csv ftle.csv msd_plus.csv msd_minus.csv; do
    [ -f "$a/$f" ] && cp "$a/$f" "$out/run/analysis/"
  done
  [ -d "$a/distributions" ] && cp -r "$a/distributions" "$out/run/analysis/"
  if grep -Eq '^aspect_ratio *= *10(\.0)?$' "$t/config.toml"; then
    for f in defects.csv tracks.csv; do [ -f "$a/$f" ] && cp "$a/$f" "$out/run/analysis/"; done
  fi
  n=$((n + 1))
done
echo "collected $n new task(s) into $dest ($(du -sh "$dest" | cut -f1))"
