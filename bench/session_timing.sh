#!/usr/bin/env bash
# Whole-command timing of the thesis lab session (39 cycles, 52 camera frames, 7 logical
# sensors, 12 fusion instances), as a median of R runs and as a ratio against a baseline measured
# in the same run: `gridfuse validate` of the same session (process start, plugin loading, config).
# Prints the split (drivers = simulation, logical sensors = mapping incl. the camera pipeline,
# fusion, outputs) from manifest.json.  Usage: bench/session_timing.sh [build-dir] [runs]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-5}
cli="$build/apps/gridfuse/gridfuse"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
now() { date +%s.%N; }
: > "$out/run.txt"; : > "$out/base.txt"
for i in $(seq "$runs"); do
  t0=$(now); "$cli" validate configs/thesis_lab.yaml > /dev/null; t1=$(now)
  "$cli" run configs/thesis_lab.yaml --json --out "$out/s$i" > /dev/null; t2=$(now)  # --json: no progress lines
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}' >> "$out/base.txt"
  awk -v a="$t1" -v b="$t2" 'BEGIN {print b - a}' >> "$out/run.txt"
done
run=$(median < "$out/run.txt"); base=$(median < "$out/base.txt")
printf 'thesis lab session: median %.3f s over %d runs (target < 1 s); validate baseline %.3f s; ratio %.2f\n' \
  "$run" "$runs" "$base" "$(awk -v a="$run" -v b="$base" 'BEGIN {print a / b}')"
python3 - "$out" "$runs" <<'PY'
import json, sys, statistics
out, runs = sys.argv[1], int(sys.argv[2])
ms = [json.load(open(f"{out}/s{i}/manifest.json")) for i in range(1, runs + 1)]
print(f"cycles {ms[0]['cycles']}; median split:")
for k in ["drivers", "logical_sensors", "fusion", "outputs"]:
    print(f"  {k:16s} {statistics.median(m['timing_s'][k] for m in ms):.3f} s")
PY
