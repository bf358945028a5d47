#!/usr/bin/env bash
# Checks that every figure panel docs/outputs.md names (results/figures/<name>.png) was drawn and
# is a non-empty PNG, and that docs/outputs.md names every panel `make figures` drew, so the page's
# list cannot drift from what the command makes. Run after `make figures`.
set -euo pipefail
cd "$(dirname "$0")/.."
fig_dir=results/figures
named=$(grep -o 'results/figures/[A-Za-z0-9_.-]*\.png' docs/outputs.md | sort -u || true)
[ -n "$named" ] || { echo "check_figures: docs/outputs.md names no results/figures/*.png panel" >&2; exit 1; }
status=0
for f in $named; do
    if [ ! -s "$f" ]; then
        echo "check_figures: docs/outputs.md names $f, which make figures did not draw" >&2
        status=1
    elif [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" != "89504e470d0a1a0a" ]; then
        echo "check_figures: $f is not a PNG file" >&2
        status=1
    fi
done
for f in "$fig_dir"/*.png; do
    [ -e "$f" ] || continue
    grep -qx "$f" <<<"$named" || { echo "check_figures: $f was drawn but docs/outputs.md does not name it" >&2; status=1; }
done
[ "$status" = 0 ] && echo "check_figures: all $(wc -l <<<"$named") panels docs/outputs.md names are in $fig_dir"
exit "$status"
