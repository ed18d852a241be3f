#!/usr/bin/env bash
# What a live view costs a run: the thesis lab session and the Intel replay (configs/intel_lab.yaml),
# each run plain, with `--live` and nobody watching, and with Foxglove's mcap-record subscribed to
# every channel at the sink's default 10 frames/s — interleaved, the median of REPS runs of the
# run's own wall time (manifest.json: from the first cycle, so without the wait for the recorder),
# as ratios to the plain runs. Needs node/npm (the recorder is installed into BUILD/live-bench like
# the live test's) and, for Intel, the logs (GRIDFUSE_DATA_PATH).
# Usage: bench/live_timing.sh [build-dir] [reps]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build} reps=${2:-3}
cli="$build/apps/gridfuse/gridfuse"
work="$build/live-bench"
mkdir -p "$work"
cp tests/live/package.json tests/live/package-lock.json "$work/"
[ -d "$work/node_modules/@foxglove/ws-protocol-examples" ] ||
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error)
recorder="$work/node_modules/@foxglove/ws-protocol-examples/dist/cjs/ws-protocol-examples/src/index.js"

wall() { sed -n 's/^  "wall_time_s": \([0-9.e+-]*\),*$/\1/p' "$work/out/manifest.json"; }
listening() { (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }
watched() {  # a run that waits for the recorder; the recorder ends when the run closes it
  local port=$((30000 + RANDOM % 20000))
  "$cli" run "$1" --out "$work/out" --force --live "127.0.0.1:$port" \
    --set 'sinks[live].params.wait_for_client_s=60' > /dev/null 2>&1 &
  local run=$!
  for _ in $(seq 200); do listening "$port" && break; sleep 0.05; done
  node "$recorder" mcap-record "ws://127.0.0.1:$port" -o "$work/rec.mcap" -n > /dev/null 2>&1 &
  local rec=$!
  wait "$run"
  wait "$rec" || true
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

for s in configs/thesis_lab.yaml configs/intel_lab.yaml; do
  "$cli" validate "$s" > /dev/null 2>&1 || { echo "$s: not valid here (logs missing?), skipped"; continue; }
  : > "$work/plain"; : > "$work/idle"; : > "$work/watched"
  for _ in $(seq "$reps"); do
    "$cli" run "$s" --out "$work/out" --force > /dev/null 2>&1; wall >> "$work/plain"
    "$cli" run "$s" --out "$work/out" --force --live 127.0.0.1:0 > /dev/null 2>&1; wall >> "$work/idle"
    watched "$s"; wall >> "$work/watched"
  done
  p=$(median < "$work/plain") i=$(median < "$work/idle") w=$(median < "$work/watched")
  awk -v s="$s" -v p="$p" -v i="$i" -v w="$w" -v n="$reps" 'BEGIN {
    printf "%-26s plain %.3f s; --live, no client %.3f s (%.2f x); recorded by mcap-record %.3f s (%.2f x); median of %d\n",
           s, p, i, i / p, w, w / p, n}'
done
