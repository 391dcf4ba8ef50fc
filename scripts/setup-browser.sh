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
    apt=(env DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium)
    if [[ $(id -u) -ne 0 ]]; then
        if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then apt=(sudo "${apt[@]}"); else apt=(); fi
    fi
    if [[ ${#apt[@]} -eq 0 ]] || ! command -v apt-get >/dev/null 2>&1; then
        echo "setup-browser.sh: chromium is missing and this user cannot install it (apt-get install chromium)" >&2
        exit 3
    fi
    if ! "${apt[@]}" >/dev/null 2>&1; then
        update=(apt-get update -q); [[ $(id -u) -ne 0 ]] && update=(sudo "${update[@]}")
        "${update[@]}" >/dev/null 2>&1 || true
        "${apt[@]}" >/dev/null 2>&1 || { echo "setup-browser.sh: apt-get could not install chromium" >&2; exit 3; }
    fi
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
