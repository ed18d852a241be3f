#!/usr/bin/env bash
# Replay rate of the full Intel Research Lab log (910 scans; two laser logical sensors with ray
# free space; configs/intel_lab.yaml's fusion; building-sized global maps), end to end through the CLI,
# median of R runs on one thread and on one per core, with peak memory, next to `gridfuse validate`
# of the same session (which parses the whole log) as the same-run baseline. The three commands
# take turns, so their medians sample the same stretch of time (`--json`: no progress lines).
# An untimed run comes first, so that every timed run follows another one. Last, one two-thread
# run after 3 s without work: on a virtual machine whose kernel hands freed memory back to the
# host (free page reporting, /sys/module/page_reporting), a run after a pause finds its memory
# taken back and every first touch of a page faults on the host as well; the script prints that
# run next to the median, with how much memory the kernel reported to the host during the pause.
# Before and after, the state of the machine's two cores (gridfuse_cores_bench, when built): a
# cache line's round trip between them, and how much longer overwriting a local grid's bytes
# takes when the other core read them last — the hand-over the two-thread run pays every cycle.
# Usage: bench/replay_timing.sh [build-dir] [runs]
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build}/apps/gridfuse/gridfuse"
cores_bench="${1:-build}/bench/gridfuse_cores_bench"
runs=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cores() {
  [ -x "$cores_bench" ] && [ "$(nproc)" -ge 2 ] || return 0
  "$cores_bench" --benchmark_repetitions=3 --benchmark_min_time=0.1 2>&1 | sed 's/\x1b\[[0-9;]*m//g' |
    awk -v when="$1" '/^LineRoundTrip.*_median/ {rt = $2} /^RewriteReadElsewhere +RewriteReadHere/ {r = $3}
      END {printf "cores %s: cache-line round trip %s ns; overwriting 640 KB after the other core read it: %sx as long as after this core did\n", when, rt, r}'
}
cores before
: > "$out/b.txt"; : > "$out/t1.txt"; : > "$out/tn.txt"
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN {print b - a}'; }
"$cli" run configs/intel_lab.yaml --threads 0 --json --out "$out/warm-up" > /dev/null
for i in $(seq "$runs"); do
  t0=$(date +%s.%N); "$cli" validate configs/intel_lab.yaml > /dev/null; t1=$(date +%s.%N)
  "$cli" run configs/intel_lab.yaml --threads 1 --json --out "$out/one$i" > /dev/null; t2=$(date +%s.%N)
  "$cli" run configs/intel_lab.yaml --threads 0 --json --out "$out/all$i" > /dev/null; t3=$(date +%s.%N)
  elapsed "$t0" "$t1" >> "$out/b.txt"
  elapsed "$t1" "$t2" >> "$out/t1.txt"
  elapsed "$t2" "$t3" >> "$out/tn.txt"
done
med() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
reported=/sys/module/page_reporting/parameters/reported_kib
kib() { if [ -r "$reported" ]; then cat "$reported"; else echo -1; fi; }
k0=$(kib); sleep 3; k1=$(kib)
t0=$(date +%s.%N); "$cli" run configs/intel_lab.yaml --threads 0 --json --out "$out/idle" > /dev/null
t1=$(date +%s.%N)
python3 - "$out" "$(med < "$out/b.txt")" "$(med < "$out/t1.txt")" "$(med < "$out/tn.txt")" \
  "$(nproc)" "$(elapsed "$t0" "$t1")" "$k0" "$k1" <<'PY'
import json, sys
out, base, one, alln, cores = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
idle, k0, k1 = float(sys.argv[6]), int(sys.argv[7]), int(sys.argv[8])
print(f"validate (parse only): {base:.2f} s")
for label, run, prefix in (("1 thread", one, "one"), (f"{cores} threads", alln, "all")):
    m = json.load(open(f"{out}/{prefix}1/manifest.json"))
    print(f"{label}: {m['cycles']} scans in {run:.2f} s median = {m['cycles'] / run:.0f} scans/s end "
          f"to end, {run / base:.1f}x validate; peak memory {m['peak_rss_mb']:.0f} MB; split:",
          {k: round(v, 2) for k, v in m["timing_s"].items()})
m = json.load(open(f"{out}/idle/manifest.json"))
given = (f"; the kernel reported {(k1 - k0) / 1024:.0f} MiB of freed memory to the host meanwhile"
         if k0 >= 0 and k1 >= 0 else "")
print(f"{cores} threads after 3 s without work: {idle:.2f} s = {m['cycles'] / idle:.0f} scans/s, "
      f"{idle / alln:.2f}x the median{given}; split:",
      {k: round(v, 2) for k, v in m["timing_s"].items()})
PY
cores after
