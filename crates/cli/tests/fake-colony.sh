#!/bin/bash
# A stand-in for the `colony` binary, for testing the sweep (crates/cli/tests/sweep_*.rs, scripts/ci-sweep.sh fake mode):
#   fake-colony.sh run --config FILE --out DIR --force   -> DIR/{run.json,trajectory.gsd,lineage.csv}
#   fake-colony.sh analyze DIR --out DIR/analysis         -> DIR/analysis/summary.json
# Outputs are pure functions of the config. Knobs (environment): FAKE_CALLS, FAKE_PIDS, FAKE_SLEEP,
# FAKE_ENV, FAKE_FAIL_SEED, FAKE_NO_LINEAGE (see tests/sweep_common/mod.rs).
set -eu
cmd="$1"; shift
field() { sed -n "s/^$1 = //p" "$2" | head -1; }
case "$cmd" in
run)
    [ "$1" = --config ] && [ "$3" = --out ] && [ "$5" = --force ] || { echo "bad args: $*" >&2; exit 2; }
    cfg="$2"; out="$4"
    seed=$(field seed "$cfg")
    [ -n "${FAKE_CALLS:-}" ] && echo "run $cfg" >> "$FAKE_CALLS"
    [ -n "${FAKE_PIDS:-}" ] && echo "$$" >> "$FAKE_PIDS"
    [ -n "${FAKE_ENV:-}" ] && echo "RAYON_NUM_THREADS=${RAYON_NUM_THREADS:-unset}" >> "$FAKE_ENV"
    echo "fake colony running $cfg"
    if [ "${FAKE_FAIL_SEED:-}" = "$seed" ]; then echo "fake failure for seed $seed" >&2; exit 1; fi
    if [ -n "${FAKE_SLEEP:-}" ]; then
        sleep "$FAKE_SLEEP" & s=$!
        [ -n "${FAKE_PIDS:-}" ] && echo "$s" >> "$FAKE_PIDS"
        wait "$s"
    fi
    rm -rf "$out"; mkdir -p "$out"
    cp "$cfg" "$out/trajectory.gsd"
    [ -z "${FAKE_NO_LINEAGE:-}" ] && { echo "id,parent"; cat "$cfg"; } > "$out/lineage.csv"
    echo "{\"seed\": $seed}" > "$out/run.json"
    ;;
analyze)
    run="$1"; [ "$2" = --out ] || exit 2; out="$3"
    [ -n "${FAKE_CALLS:-}" ] && echo "analyze $run" >> "$FAKE_CALLS"
    ar=$(field aspect_ratio "$run/trajectory.gsd"); seed=$(field seed "$run/trajectory.gsd")
    mkdir -p "$out"
    awk -v a="$ar" -v s="$seed" 'BEGIN { printf "{\"tau_bar\": %.17g, \"H0\": %.17g, \"defects\": {\"plus\": %d, \"minus\": %d}, \"label\": \"x\"}\n", a * s, 1 / (a + s), s, s + 1 }' > "$out/summary.json"
    ;;
*) echo "unknown command $cmd" >&2; exit 2 ;;
esac
