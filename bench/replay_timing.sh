#!/usr/bin/env bash
# Replay rate of the full Intel Research Lab log (910 scans; two laser logical sensors with ray
# free space; configs/intel_lab.yaml's fusion; building-sized global maps), end to end through the CLI,
# median of R runs, with peak memory, next to `gridfuse validate` of the same session (which
# parses the whole log) as the same-run baseline.  Usage: bench/replay_timing.sh [build-dir] [runs]
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build}/apps/gridfuse/gridfuse"
runs=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
: > "$out/t.txt"; : > "$out/b.txt"
for i in $(seq "$runs"); do
  t0=$(date +%s.%N); "$cli" validate configs/intel_lab.yaml > /dev/null; t1=$(date +%s.%N)
  "$cli" run configs/intel_lab.yaml --out "$out/r$i" > /dev/null; t2=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {print b - a}' >> "$out/b.txt"
  awk -v a="$t1" -v b="$t2" 'BEGIN {print b - a}' >> "$out/t.txt"
done
med() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
run=$(med < "$out/t.txt"); base=$(med < "$out/b.txt")
python3 - "$out/r1/manifest.json" "$run" "$base" <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); run = float(sys.argv[2]); base = float(sys.argv[3])
print(f"intel log: {m['cycles']} scans in {run:.2f} s median = {m['cycles'] / run:.0f} scans/s end to end; "
      f"peak memory {m['peak_rss_mb']:.0f} MB; validate (parse only) {base:.2f} s, ratio {run / base:.1f}")
print("split:", {k: round(v, 2) for k, v in m["timing_s"].items()})
PY
