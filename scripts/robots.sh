#!/usr/bin/env bash
# The arms beyond the TX90 (issue 33). Installs PyPI's `pin` (Pinocchio) and
# `example-robot-data` into the Python venv given as $1, then copies the URDFs the project
# reads from that package to a cache directory: $VS6D_ROBOTS, default target/robots.
# Meshes are not copied: the project never opens them.
#   scripts/robots.sh VENV        (python/ci.sh calls it with its fresh venv)
set -euo pipefail
cd "$(dirname "$0")/.."
venv="${1:?usage: scripts/robots.sh VENV (a Python venv, made with python3 -m venv)}"
cache="${VS6D_ROBOTS:-$PWD/target/robots}"
# pin 4.1.0 ships wheels for CPython 3.11 (cp311) on x86-64 Linux.
"$venv/bin/pip" install --quiet "pin==4.1.0" "example-robot-data==6.0.0"
robots="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix/share/example-robot-data/robots"
mkdir -p "$cache"
for urdf in ur_description/urdf/ur5_robot.urdf panda_description/urdf/panda.urdf; do
    if [ ! -f "$robots/$urdf" ]; then
        echo "scripts/robots.sh: $robots/$urdf: not in example-robot-data" >&2
        exit 1
    fi
    cp "$robots/$urdf" "$cache/"
done
echo "robots: ur5_robot.urdf, panda.urdf in $cache"
