#!/usr/bin/env bash
# Installs Debian's chromium for the report's browser test (tests/report_browser.rs), once:
# nothing to do when `chromium` is already on PATH; otherwise, as root, apt-get update and
# install; otherwise a message saying what to run. Called by .ci/run before `make test`.
set -euo pipefail
if command -v chromium >/dev/null 2>&1; then
    echo "install_chromium: $(chromium --version 2>/dev/null | head -n1) already installed"
    exit 0
fi
if [ "$(id -u)" != 0 ]; then
    echo "install_chromium: chromium is missing; as root: apt-get update && apt-get install -y chromium" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q chromium
echo "install_chromium: $(chromium --version 2>/dev/null | head -n1) installed"
