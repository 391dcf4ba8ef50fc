#!/usr/bin/env bash
# Install Debian packages for a test's setup script (setup-ovito.sh, setup-browser.sh): as root, or with a
# password-less sudo; `apt-get update` once if the first try fails.
#   bash scripts/apt-install.sh PACKAGE...
# Exit 3 when they cannot be installed here (no root, no sudo, no apt-get, or apt-get fails): the caller's test
# then skips, saying so.
set -euo pipefail
sudo=()
if [[ $(id -u) -ne 0 ]]; then
    if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then sudo=(sudo); else
        echo "apt-install.sh: $* missing and this user cannot install them (not root, no password-less sudo)" >&2
        exit 3
    fi
fi
command -v apt-get >/dev/null 2>&1 || { echo "apt-install.sh: $* missing and there is no apt-get here" >&2; exit 3; }
install=("${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "$@")
if ! "${install[@]}" >/dev/null 2>&1; then
    "${sudo[@]}" apt-get update -q >/dev/null 2>&1 || true
    "${install[@]}" >/dev/null 2>&1 || { echo "apt-install.sh: apt-get could not install $*" >&2; exit 3; }
fi
