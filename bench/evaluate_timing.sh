#!/usr/bin/env bash
# Sessions per second of `gridfuse evaluate` on the full extended-framework design (49 sessions
# x 4 algorithms) at 1 and 2 jobs, in the same run; target: under 30 s at 2 jobs on 2 cores.
# Usage: bench/evaluate_timing.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build}/apps/gridfuse/gridfuse"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for jobs in 1 2; do
  t0=$(date +%s.%N)
  "$cli" evaluate configs/experiments/extended_framework.yaml --jobs "$jobs" --out "$out/j$jobs" > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v j="$jobs" 'BEGIN {printf "jobs %d: %.1f s, %.2f sessions/s\n", j, b - a, 49 / (b - a)}' | tee -a "$out/t.txt"
done
cmp -s "$out/j1/measures.csv" "$out/j2/measures.csv" && echo "measures.csv identical for 1 and 2 jobs"
awk '/jobs 1/ {a = $3} /jobs 2/ {b = $3} END {printf "speed-up 2 jobs / 1 job: %.2f (target: 2 jobs under 30 s)\n", a / b}' "$out/t.txt"
