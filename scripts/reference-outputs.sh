#!/usr/bin/env bash
# Checksums of every output of the reference runs: the thesis lab session, the shipped experiment
# designs and the real-data replays (when the logs are present). A change that must not alter
# results (a refactor, a speed-up) is checked by running this before and after and comparing:
#
#   scripts/reference-outputs.sh build /tmp/before > /tmp/before.sha
#   ... change, rebuild ...
#   scripts/reference-outputs.sh build /tmp/after > /tmp/after.sha && diff /tmp/before.sha /tmp/after.sha
#
# Wall times, peak memory and absolute paths in manifest.json are the only fields left out (they
# describe the machine and the folder, not the results).
# Usage: scripts/reference-outputs.sh [build-dir] [out-dir] [jobs]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-$(mktemp -d)}
jobs=${3:-2}
cli="$build/apps/gridfuse/gridfuse"
mkdir -p "$out"

run() { "$cli" "$@" > /dev/null; }
run run configs/thesis_lab.yaml --out "$out/thesis-lab"
for d in configs/experiments/*.yaml; do
  n=$(basename "$d" .yaml)
  grep -q 'base_session: \.\./thesis_lab' "$d" || continue  # real-data designs are slow; run them by name
  run evaluate "$d" --out "$out/design-$n" --jobs "$jobs"
done
for s in intel_lab aces uob_trace0; do
  if "$cli" validate "configs/$s.yaml" > /dev/null 2>&1; then
    run run "configs/$s.yaml" --out "$out/replay-$s"
  fi
done

# manifest.json without the fields that describe the machine or the folder.
normalise() {
  /usr/bin/python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for k in ("wall_time_s", "peak_rss_mb", "timing_s", "config_file"):
    m.pop(k, None)
print(json.dumps(m, indent=1, sort_keys=True))
PY
}
cd "$out"
find . -type f ! -name '*.tmp.*' | LC_ALL=C sort | while read -r f; do
  if [ "$(basename "$f")" = manifest.json ]; then
    printf '%s  %s\n' "$(normalise "$f" | sha256sum | cut -d' ' -f1)" "$f (normalised)"
  else
    sha256sum "$f"
  fi
done
