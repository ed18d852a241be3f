#!/usr/bin/env bash
# Whole-command time of the shipped real-log designs (configs/experiments/*_heldout.yaml and
# *_published_protocol.yaml) with --jobs 2, each next to `gridfuse validate` of its base session
# (which parses the whole log) as the same-run baseline. Target: every design under 5 minutes on
# the 2-core machine. Needs the logs: GRIDFUSE_DATA_PATH (scripts/get-datasets.sh).
# Usage: bench/heldout_timing.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build}/apps/gridfuse/gridfuse"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for d in intel_heldout aces_heldout fr079_heldout intel_published_protocol fr079_published_protocol; do
  base=configs/experiments/$(sed -n 's/^  base_session: //p' "configs/experiments/$d.yaml")
  t0=$(date +%s.%N); "$cli" validate "$base" > /dev/null; t1=$(date +%s.%N)
  "$cli" evaluate "configs/experiments/$d.yaml" --jobs 2 --out "$out/$d" > /dev/null
  t2=$(date +%s.%N)
  sessions=$(($(wc -l < "$out/$d/measures.csv") - 1))
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v d="$d" -v n="$sessions" 'BEGIN {
    printf "%-26s %6.1f s (%s rows of measures.csv); validate %.2f s, ratio %.0f; %s\n", d, c - b, n,
           b - a, (c - b) / (b - a), (c - b) < 300 ? "under 5 min" : "OVER 5 min"}'
done
