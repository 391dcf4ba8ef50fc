#!/usr/bin/env bash
# Run the study's sweep (issue 18) in an order that gives every aspect ratio early (seed 1 of
# each, then seed 2, …; the slow a = 1 and 2 last), each task resumable and skipped when complete
# (`colony sweep task`), under nice so it only takes idle CPU:
#   COLONY=target/release/colony JOBS=2 NICE=19 bash scripts/study-drive.sh MANIFEST [LOG] [COLLECTED]
# The manifest's tasks are aspect_ratio (11 values) × seed (10), numbered aspect-major. Tasks
# already collected into the repository (COLLECTED/tasks/NNNN/done.json, default
# docs/reproduction/paper-implicit) are skipped, so the study accumulates across machines.
# JOBS lanes (default 1) run at once, one thread each; lane k takes the k-th, (k+JOBS)-th, …
# task left to do, so each lane's tasks run one after another.
set -u
C=${COLONY:-target/release/colony}; JOBS=${JOBS:-1}; NICE=${NICE:-19}
M=${1:?manifest}; LOG=${2:-study-drive.log}; COLLECTED=${3:-docs/reproduction/paper-implicit}
case $JOBS in ''|*[!0-9]*|0) echo "study-drive.sh: JOBS must be a positive integer, got '$JOBS'" >&2; exit 2;; esac
order=()
for s in 0 1 2 3 4 5 6 7 8 9; do for a in 8 6 4 2 9 10 7 5 3; do order+=($((a*10+s))); done; done
for a in 1 0; do for s in 0 1 2 3 4 5 6 7 8 9; do order+=($((a*10+s))); done; done
todo=()
for i in "${order[@]}"; do
  [ -f "$COLLECTED/tasks/$(printf %04d "$i")/done.json" ] || todo+=("$i")
done
lane() {
  local k=$1 j
  for ((j = k; j < ${#todo[@]}; j += JOBS)); do
    local i=${todo[$j]}
    echo "$(date -u +%FT%TZ) lane $k task $i" >> "$LOG"
    RAYON_NUM_THREADS=1 nice -n "$NICE" "$C" sweep task "$M" --index "$i" >> "$LOG" 2>&1
    echo "$(date -u +%FT%TZ) lane $k task $i exit $?" >> "$LOG"
  done
}
for ((k = 0; k < JOBS; k++)); do lane "$k" & done
wait
