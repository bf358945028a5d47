#!/usr/bin/env bash
# OpenCV for the lens test (python/tests/test_lens_opencv.py): pip into the venv python/ci.sh
# made, given as $1 (its pip).
set -euo pipefail
"$1" install --quiet opencv-python-headless
