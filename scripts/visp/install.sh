#!/usr/bin/env bash
# Installs Debian's ViSP development packages (and pkg-config, g++) for the ViSP oracle
# (tests/visp/oracle.cpp, built by scripts/visp/build.sh), once: nothing to do when every
# package is already installed; otherwise, as root, apt-get update and install; otherwise a
# message saying what to run. Called by .ci/run before `make test`.
set -euo pipefail
PKGS=(libvisp-vs-dev libvisp-robot-dev libvisp-visual-features-dev pkg-config g++)
visp_version() {
    dpkg-query -W -f='${Version}' libvisp-core-dev 2>/dev/null || echo 'not installed'
}
missing=()
for p in "${PKGS[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "visp/install: already installed: ${PKGS[*]} (ViSP $(visp_version))"
    exit 0
fi
if [ "$(id -u)" != 0 ]; then
    echo "visp/install: missing ${missing[*]}; as root: apt-get update && apt-get install -y --no-install-recommends ${PKGS[*]}" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
echo "visp/install: installing ${missing[*]}"
apt-get update -q
apt-get install -y -q --no-install-recommends "${PKGS[@]}"
echo "visp/install: installed ${missing[*]} (ViSP $(visp_version))"
