#!/usr/bin/env bash
# CI check of `colony sweep` (issue 6): a tiny sweep (2 aspect ratios x 2 seeds, 50-cell colonies) run
# locally and through a real single-node SLURM on localhost (scripts/slurm-local.sh), then compared task by
# task: same seeds must give byte-identical trajectory.gsd and lineage.csv. SLURM is torn down at the end.
#
#   scripts/ci-sweep.sh
#
# Environment:
#   COLONY_SWEEP_MODE  real | driver | fake | auto (default auto). real: the `colony` binary (crates/cli)
#                      with `colony sweep` mounted. driver: the `colony-sweep` driver (crates/cli) running
#                      the real `colony run`. fake: the driver with
#                      crates/cli/tests/fake-colony.sh standing in for `colony`. auto: the first of
#                      real, driver, fake that the built binary allows (fake is said loudly).
#   CI_SWEEP_TIMEOUT   bound on waiting for the SLURM jobs, seconds (default 600)
#   CI_SWEEP_KEEP=1    keep the work directory (printed) instead of deleting it
#   CARGO_TARGET_DIR   as usual (default: target/ in the workspace)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MODE="${COLONY_SWEEP_MODE:-auto}"
TIMEOUT="${CI_SWEEP_TIMEOUT:-600}"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
BIN="$TARGET/release"
PASSED=0
FAILED=0

say() { echo "[ci-sweep] $*" >&2; }
check() { # check DESCRIPTION COMMAND...: runs COMMAND, counts and reports the result
    local what="$1"; shift
    if "$@"; then PASSED=$((PASSED + 1)); say "ok: $what"; else FAILED=$((FAILED + 1)); say "FAILED: $what"; fi
}
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

WORK="$(mktemp -d /tmp/ci-sweep.XXXXXX)"
SLURM_STARTED=0
cleanup() {
    local rc=$?
    if (( SLURM_STARTED )); then "$ROOT/scripts/slurm-local.sh" stop || true; fi
    if [[ "${CI_SWEEP_KEEP:-0}" == 1 ]]; then say "work directory kept: $WORK"; else rm -rf "$WORK"; fi
    exit $rc
}
trap cleanup EXIT

# --- build -------------------------------------------------------------------------------------------
t0=$(now)
has_sub() { [[ -x "$BIN/colony" ]] && "$BIN/colony" "$1" --help >/dev/null 2>&1; }
if [[ "$MODE" != fake ]]; then
    say "building colony (release)"
    if ! (cd "$ROOT" && cargo build --release -q -p colony-cli); then
        [[ "$MODE" == auto ]] || { say "cargo build -p colony-cli failed"; exit 1; }
    fi
    if [[ "$MODE" == auto ]]; then
        if has_sub run && has_sub sweep; then MODE=real
        elif has_sub run; then MODE=driver
        else say "NOTE: $BIN/colony has no working 'run' yet: testing the SLURM path with the FAKE colony"; MODE=fake
        fi
    fi
    has_sub run || { say "$BIN/colony has no 'run'"; exit 1; }
    [[ "$MODE" != real ]] || has_sub sweep || { say "$BIN/colony has no 'sweep' mounted"; exit 1; }
fi
case "$MODE" in
    real) DRIVER=("$BIN/colony" sweep) ;;
    driver | fake)
        (cd "$ROOT" && cargo build --release -q -p colony-cli --bin colony-sweep)
        if [[ "$MODE" == fake ]]; then COLONY="$ROOT/crates/cli/tests/fake-colony.sh"; else COLONY="$BIN/colony"; fi
        DRIVER=("$BIN/colony-sweep" --colony-exe "$COLONY") ;;
    *) say "unknown COLONY_SWEEP_MODE=$MODE"; exit 2 ;;
esac
if [[ "$MODE" == fake ]]; then
    ANALYZE=true
elif has_sub analyze; then
    ANALYZE=true # analysis lands separately: included once `colony analyze` exists
else
    ANALYZE=false
fi
say "mode $MODE, analyze=$ANALYZE, build $(since "$t0") s"

# --- the sweep ---------------------------------------------------------------------------------------
write_manifest() { # NAME
    cat >"$WORK/$1.toml" <<EOF
name = "ci-$1"
out = "$1-out"
analyze = $ANALYZE

[base]
max_cells = 50
max_time = 20.0
stiffness_ratio = 5e-7
frame_interval = 0.05

[axes]
aspect_ratio = [2.0, 10.0]
seed = [1, 2]

[slurm]
time = "00:10:00"
cpus_per_task = 1
EOF
}
write_manifest local
write_manifest slurm
cd "$WORK"

t0=$(now)
check "local sweep runs (colony sweep run -j 2)" "${DRIVER[@]}" run local.toml --jobs 2
say "local sweep: $(since "$t0") s"

t0=$(now)
"$ROOT/scripts/slurm-local.sh" install
say "slurm install: $(since "$t0") s"
t0=$(now)
SLURM_STARTED=1
"$ROOT/scripts/slurm-local.sh" start
say "slurm start: $(since "$t0") s"

t0=$(now)
AGG_FLAG=()
[[ "$ANALYZE" == true ]] || AGG_FLAG=(--no-aggregate)
"${DRIVER[@]}" slurm slurm.toml --submit "${AGG_FLAG[@]}" | tee "$WORK/submit.txt"
ARRAY_JOB=$(sed -n 's/^submitted array job \([0-9]*\).*/\1/p' "$WORK/submit.txt")
AGG_JOB=$(sed -n 's/^submitted aggregation job \([0-9]*\).*/\1/p' "$WORK/submit.txt")
[[ -n "$ARRAY_JOB" ]] || { say "no array job id in sbatch output"; exit 1; }
JOBS="$ARRAY_JOB${AGG_JOB:+,$AGG_JOB}"
deadline=$(( $(date +%s) + TIMEOUT ))
while [[ -n "$(squeue -h -j "$JOBS" 2>/dev/null)" ]]; do
    if (( $(date +%s) >= deadline )); then
        say "SLURM jobs $JOBS still queued after ${TIMEOUT}s:"; squeue -j "$JOBS" >&2 || true
        scancel "$ARRAY_JOB" ${AGG_JOB:+"$AGG_JOB"} || true
        FAILED=$((FAILED + 1))
        break
    fi
    sleep 1
done
say "SLURM array (+aggregation) from submission to empty queue: $(since "$t0") s"

job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
check "every array task COMPLETED (scontrol: $(job_state "$ARRAY_JOB"))" test "$(job_state "$ARRAY_JOB")" == "COMPLETED "
check "colony sweep status: all tasks done" "${DRIVER[@]}" status slurm.toml --no-squeue

# --- compare the two sweeps task by task --------------------------------------------------------------
same_outputs() {
    local ok=0 t f
    for t in local-out/tasks/*/; do
        t=$(basename "$t")
        for f in run/trajectory.gsd run/lineage.csv; do
            if cmp -s "local-out/tasks/$t/$f" "slurm-out/tasks/$t/$f"; then
                say "  task $t $f identical ($(sha256sum <"local-out/tasks/$t/$f" | cut -c1-16))"
            else
                say "  task $t $f DIFFERS or missing"; ok=1
            fi
        done
    done
    [[ $(ls -d local-out/tasks/*/ | wc -l) -eq 4 ]] || ok=1
    return $ok
}
check "local and SLURM runs give identical trajectory.gsd and lineage.csv" same_outputs

if [[ "$ANALYZE" == true ]]; then
    check "aggregation job COMPLETED after the array (afterok)" test "$(job_state "$AGG_JOB")" == "COMPLETED "
    check "local aggregate" "${DRIVER[@]}" aggregate local.toml
    check "SLURM aggregate.csv equals the local one" cmp slurm-out/aggregate/aggregate.csv local-out/aggregate/aggregate.csv
fi

echo "ci-sweep: $PASSED passed, $FAILED failed"
(( FAILED == 0 ))
