#!/usr/bin/env bash
# Create (or update) the project's test virtualenv at <workspace root>/.venv-test.
#
# Usage: scripts/setup-python.sh [EXTRA_PIP_PACKAGE ...]
#   Always installs: gsd numpy pandas. Extra arguments are additional pip package
#   names (e.g. freud-analysis). Idempotent: when every requested package is already
#   importable/installed in the venv, it exits quickly without touching pip's network.
#
# Environment:
#   COLONY_VENV   override the venv location (default: <root>/.venv-test)
#   PYTHON        interpreter used to create the venv (default: python3)
# Tests find the interpreter via COLONY_TEST_PYTHON (default <root>/.venv-test/bin/python).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${COLONY_VENV:-$ROOT/.venv-test}"
PY="${PYTHON:-python3}"
PACKAGES=(gsd numpy pandas "$@")

if ! command -v "$PY" >/dev/null 2>&1; then
    echo "setup-python.sh: '$PY' not found; install Python 3 (e.g. apt-get install python3 python3-venv)" >&2
    exit 1
fi

if [[ ! -x "$VENV/bin/python" ]]; then
    echo "setup-python.sh: creating venv at $VENV"
    if ! "$PY" -m venv "$VENV"; then
        echo "setup-python.sh: '$PY -m venv' failed; on Debian install python3-venv" >&2
        exit 1
    fi
fi

# Fast path: one interpreter start asks importlib.metadata (offline) which requested
# distributions are missing; version specifiers/extras are stripped for this check.
mapfile -t missing < <("$VENV/bin/python" - "${PACKAGES[@]}" <<'PY'
import re, sys
from importlib import metadata
for spec in sys.argv[1:]:
    name = re.split(r"[<>=!~;\[ ]", spec, maxsplit=1)[0]
    try:
        metadata.distribution(name)
    except metadata.PackageNotFoundError:
        print(spec)
PY
)

if [[ ${#missing[@]} -eq 0 ]]; then
    echo "setup-python.sh: $VENV already has: ${PACKAGES[*]}"
    exit 0
fi

echo "setup-python.sh: installing into $VENV: ${missing[*]}"
"$VENV/bin/python" -m pip install --disable-pip-version-check -q "${missing[@]}"
"$VENV/bin/python" -c 'import gsd.hoomd, gsd.version, numpy, pandas; print("setup-python.sh: gsd", gsd.version.version, "numpy", numpy.__version__, "pandas", pandas.__version__)'
