#!/usr/bin/env bash
# The project's test suite: what README.md tells a newcomer to run, and what CI runs.
# Checks formatting (rustfmt.toml) and lints (clippy, warnings are errors; the workspace's
# allowed lints are in Cargo.toml), installs the Python packages the interop tests use (into
# .venv-test, via scripts/setup-python.sh), then runs every crate's tests.
#   bash scripts/test.sh [extra cargo test arguments]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
cargo fmt --all --check
cargo clippy --workspace --all-targets -- -D warnings
bash scripts/setup-python.sh trackpy freud-analysis nbclient ipykernel matplotlib pytest
export COLONY_TEST_PYTHON="${COLONY_TEST_PYTHON:-$ROOT/.venv-test/bin/python}"
# the colony Python package (python/: pyo3 + maturin, which pip fetches), for crates/cli/tests/python_package.rs
"$COLONY_TEST_PYTHON" -m pip install --disable-pip-version-check -q "$ROOT/python"
cargo test --workspace "$@"
