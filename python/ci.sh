#!/usr/bin/env bash
# The Python package's CI step (run by .ci/run after `make test`): `pip install ./python` in a
# fresh venv, reusing the cargo target directory so that only the binding crate is compiled;
# then pytest (with mypy: the stubs and the types; with Pinocchio from scripts/robots.sh, which
# checks the robot model of the TX90 and the UR5), the numpy IBVS example and the tour
# notebook, executed headless.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
venv="$(mktemp -d)/v"
trap 'rm -rf "$(dirname "$venv")"' EXIT
start=$SECONDS
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet ./python
echo "python: pip install ./python took $((SECONDS - start)) s"
"$venv/bin/pip" install --quiet pytest mypy matplotlib nbclient nbformat ipykernel
scripts/imaging/install_python.sh "$venv/bin/pip"
scripts/robots.sh "$venv"
VS6D_REQUIRE_PINOCCHIO=1 "$venv/bin/python" -m pytest python/tests -q -p no:cacheprovider
"$venv/bin/python" python/examples/ibvs_numpy.py
"$venv/bin/python" - <<'PY'
import nbclient, nbformat
nb = nbformat.read("python/examples/tour.ipynb", as_version=4)
nbclient.NotebookClient(nb, timeout=900, kernel_name="python3",
                        resources={"metadata": {"path": "python/examples"}}).execute()
print("python: python/examples/tour.ipynb executed,", sum(c.cell_type == "code" for c in nb.cells), "code cells")
PY
echo "python: the whole step took $((SECONDS - start)) s"
