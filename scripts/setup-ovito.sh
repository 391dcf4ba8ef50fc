#!/usr/bin/env bash
# OVITO for the rods-in-OVITO test (issue 21): PyPI `ovito` in its own virtualenv (<root>/.venv-ovito, apart from
# the test venv, which other tests use while this one installs), and the Vulkan loader and software driver that
# OVITO's module links against (Debian: libvulkan1 mesa-vulkan-drivers).
#   bash scripts/setup-ovito.sh        prints the venv's python on its last line
# Exit 3 when the Vulkan driver is missing and cannot be installed here (no root, no sudo, no apt-get): the test
# then skips, saying so. Environment: COLONY_OVITO_VENV overrides the venv location.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${COLONY_OVITO_VENV:-$ROOT/.venv-ovito}"

have_vulkan() { ldconfig -p 2>/dev/null | grep -q 'libvulkan\.so\.1' && ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; }
if ! have_vulkan; then
    apt=(env DEBIAN_FRONTEND=noninteractive apt-get install -y -q libvulkan1 mesa-vulkan-drivers)
    if [[ $(id -u) -ne 0 ]]; then
        if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then apt=(sudo "${apt[@]}"); else apt=(); fi
    fi
    if [[ ${#apt[@]} -eq 0 ]] || ! command -v apt-get >/dev/null 2>&1; then
        echo "setup-ovito.sh: the Vulkan driver (libvulkan1 mesa-vulkan-drivers) is missing and this user cannot install it" >&2
        exit 3
    fi
    if ! "${apt[@]}" >/dev/null 2>&1; then
        update=(apt-get update -q); [[ $(id -u) -ne 0 ]] && update=(sudo "${update[@]}")
        "${update[@]}" >/dev/null 2>&1 || true
        "${apt[@]}" >/dev/null 2>&1 || { echo "setup-ovito.sh: apt-get could not install libvulkan1 mesa-vulkan-drivers" >&2; exit 3; }
    fi
    have_vulkan || { echo "setup-ovito.sh: libvulkan1 installed but no Vulkan driver found" >&2; exit 3; }
fi
COLONY_VENV="$VENV" bash "$ROOT/scripts/setup-python.sh" ovito >&2
"$VENV/bin/python" -c 'import ovito; print("setup-ovito.sh: ovito", ovito.version_string)' >&2
echo "$VENV/bin/python"
