#!/usr/bin/env bash
# Headless Chromium for the report-in-a-browser test (issue 21): Debian's `chromium` package, and Playwright (PyPI)
# in its own virtualenv (<root>/.venv-browser) to drive it — Playwright's own browser download is not used.
#   bash scripts/setup-browser.sh      prints "PYTHON CHROMIUM" on its last line
# Exit 3 when Chromium is missing and cannot be installed here (no root, no sudo, no apt-get): the test then skips,
# saying so. Environment: COLONY_BROWSER_VENV overrides the venv location.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${COLONY_BROWSER_VENV:-$ROOT/.venv-browser}"

find_chromium() { command -v chromium || command -v chromium-browser || true; }
if [[ -z "$(find_chromium)" ]]; then
    bash "$ROOT/scripts/apt-install.sh" chromium
fi
CHROMIUM="$(find_chromium)"
[[ -n "$CHROMIUM" ]] || { echo "setup-browser.sh: chromium installed but not on PATH" >&2; exit 3; }
if [[ ! -x "$VENV/bin/python" ]]; then
    python3 -m venv "$VENV" >&2
fi
if ! "$VENV/bin/python" -c 'import playwright' 2>/dev/null; then
    "$VENV/bin/python" -m pip install --disable-pip-version-check -q playwright >&2
fi
echo "setup-browser.sh: $("$CHROMIUM" --version 2>/dev/null | head -1), playwright in $VENV" >&2
echo "$VENV/bin/python $CHROMIUM"
