#!/usr/bin/env bash
# Records one `vs6d-sim bench --json` as docs/bench/<UTC date>.json, with the date, the git
# revision, the machine (CPU model, cores, OS; no host name) and the load average before the
# run, so docs/performance.md (generated from the newest record by
# `VS6D_BLESS_DOCS=1 cargo test --release --test docs_pages`) says when and where its figures
# were measured. Usage: scripts/bench/record.sh [--quick]
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v jq >/dev/null || { echo "record.sh: needs jq" >&2; exit 1; }
date_utc=$(date -u +%Y-%m-%dT%H:%M:%SZ)
out="docs/bench/${date_utc%%T*}.json"
# A second record of the same day keeps the first: it is named by the time too (and sorts
# after it, so it is the newest).
[[ -e "$out" ]] && out="docs/bench/${date_utc//:/}.json"
revision=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
dirty=$(git diff --quiet HEAD -- 2>/dev/null && echo false || echo true)
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//' || true)
os=$(uname -sr)
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)
bench=$(cargo run --release --quiet -- bench --json "$@")
jq -n --arg date "$date_utc" --arg rev "$revision" --argjson dirty "$dirty" \
    --arg cpu "${cpu:-unknown}" --arg os "$os" --arg load "$load" \
    --arg args "bench --json $*" --argjson bench "$bench" \
    '{date_utc: $date, git_revision: $rev, git_dirty: $dirty,
      machine: {cpu: $cpu, cores: $bench.cores, os: $os, load_average_before: $load},
      command: ("vs6d-sim " + ($args | rtrimstr(" "))), bench: $bench}' >"$out.partial"
mv "$out.partial" "$out"
echo "record.sh: wrote $out" >&2
