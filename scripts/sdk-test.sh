#!/usr/bin/env bash
# The plugin SDK as an outside author sees it: install GridFuse to a temporary prefix, build the
# example plugin, the custom-reading example (a driver and a logical sensor exchanging a reading
# type of their own) and the four `new-plugin` skeletons against the installed package only, run
# their tests and sessions with the installed CLI, and check that nothing of the installed core
# was rebuilt or changed.  Usage: scripts/sdk-test.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-${BUILD_DIR:-build}}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
core_hashes() { find "$prefix/bin" "$prefix/lib" "$prefix/include" -type f -print0 | sort -z | xargs -0 sha256sum; }
core_hashes > "$work/before.txt"
python_note=""

gf="$prefix/bin/gridfuse"
"$gf" plugins > "$work/plugins.txt"
grep -q "sim_lab" "$work/plugins.txt" || { echo "sdk-test: the installed CLI does not find the installed plugins"; exit 1; }

cmake -S examples/plugin_template -B "$work/build-ext" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$work/ext.log"
cmake --build "$work/build-ext" >> "$work/ext.log"
ctest --test-dir "$work/build-ext" --output-on-failure
"$gf" run examples/plugin_template/session.yaml --plugin-path "$work/build-ext" --out "$work/out" > "$work/run.log"
grep -q '"plugin": "adpwa_median"' "$work/out/manifest.json" || { echo "sdk-test: example plugin not in the manifest"; exit 1; }
test -f "$work/out/global/AdpWA-median.png"

# A reading type the core has never seen, exchanged by an out-of-tree driver and logical sensor.
cmake -S examples/custom_reading -B "$work/build-cr" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$work/cr.log"
cmake --build "$work/build-cr" >> "$work/cr.log"
"$gf" run examples/custom_reading/session.yaml --plugin-path "$work/build-cr" --out "$work/out-cr" > "$work/run-cr.log"
grep -q '"plugin": "example_cloud_grid"' "$work/out-cr/manifest.json" ||
  { echo "sdk-test: the custom-reading session did not run"; exit 1; }
if ! grep -q '[1-9]' "$work/out-cr/global/OR.csv"; then
  echo "sdk-test: the custom reading produced an empty map"; exit 1
fi
if "$gf" validate examples/custom_reading/session.yaml --plugin-path "$work/build-cr/v2" \
    --plugin-path "$work/build-cr" > "$work/v2.log" 2>&1; then
  echo "sdk-test: a sensor built for reading version 2 was wired to a version-1 driver"; exit 1
fi
grep -q "carries example.PointCloud2D v1 but plugin 'example_cloud_grid' reads example.PointCloud2D v2" \
  "$work/v2.log" || { echo "sdk-test: unexpected version-mismatch message:"; cat "$work/v2.log"; exit 1; }

for kind in fusion logical-sensor driver sink; do
  name="my_${kind//-/_}"
  "$gf" new-plugin --kind "$kind" "$name" --dir "$work/skeletons" > /dev/null
  cmake -S "$work/skeletons/$name" -B "$work/skeletons/$name/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" > "$work/sk.log"
  cmake --build "$work/skeletons/$name/build" >> "$work/sk.log"
  ctest --test-dir "$work/skeletons/$name/build" --output-on-failure
  "$gf" plugins --plugin-path "$work/skeletons/$name/build" > "$work/plugins.txt"
  grep -q "  $name " "$work/plugins.txt" || { echo "sdk-test: $name not found"; exit 1; }
done

# The installed real-data configs find their logs through the data path: refused without it (the
# error lists the folders searched), valid with it.
data=""
for d in datasets ../*/datasets; do [ -d "$d/carmen_gmapping_corrected" ] && data=$(cd "$d" && pwd) && break; done
if [ -n "$data" ]; then
  if GRIDFUSE_DATA_PATH= "$gf" validate "$prefix/share/gridfuse/configs/intel_lab.yaml" > "$work/nodata.log" 2>&1; then
    echo "sdk-test: an installed real-data config validated without its data"; exit 1
  fi
  grep -q "share/gridfuse/data" "$work/nodata.log" || { echo "sdk-test: no search note:"; cat "$work/nodata.log"; exit 1; }
  GRIDFUSE_DATA_PATH="$data" "$gf" validate "$prefix/share/gridfuse/configs/intel_lab.yaml" > /dev/null
fi

# The installed Python package (when the build has one) finds the installed core and plugins, and
# runs a session with a rule written in Python.
py_pkg=$(find "$prefix/lib" -path '*-packages/gridfuse/__init__.py' -print -quit)
if [ -n "$py_pkg" ]; then
  PYTHONPATH="$(dirname "$(dirname "$py_pkg")")" GRIDFUSE_PLUGIN_PATH= /usr/bin/python3 - "$prefix" "$work" <<'PY'
import os, sys
import gridfuse
prefix, work = sys.argv[1:]
assert gridfuse.__file__.startswith(prefix), gridfuse.__file__
dirs = {os.path.dirname(p["file"]) for p in gridfuse.plugins()}
assert dirs == {os.path.join(prefix, "lib", "gridfuse", "plugins")}, dirs
s = gridfuse.Session("examples/python/lab_with_rule.yaml", overrides={"session.end.cycles": 3}).run()
assert s.cycle == 3 and (s.global_map("TrustMedian") > 0).sum() > 0
s.write(os.path.join(work, "out-py"))
PY
  python_note=", installed Python package with a Python rule"
fi

core_hashes > "$work/after.txt"
if ! cmp -s "$work/before.txt" "$work/after.txt"; then
  echo "sdk-test: installed core files changed:"; diff "$work/before.txt" "$work/after.txt" || true; exit 1
fi
echo "sdk-test: ok (installed package, example plugin and session, a custom reading type, 4 new-plugin skeletons, installed real-data config${data:+ with GRIDFUSE_DATA_PATH}${python_note:-}, installed core unchanged)"
