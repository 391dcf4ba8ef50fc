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
    bash "$ROOT/scripts/apt-install.sh" libvulkan1 mesa-vulkan-drivers
    have_vulkan || { echo "setup-ovito.sh: libvulkan1 installed but no Vulkan driver found" >&2; exit 3; }
fi
COLONY_VENV="$VENV" bash "$ROOT/scripts/setup-python.sh" ovito >&2
"$VENV/bin/python" -c 'import ovito; print("setup-ovito.sh: ovito", ovito.version_string)' >&2
echo "$VENV/bin/python"
