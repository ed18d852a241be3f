#!/usr/bin/env bash
# clang-tidy (.clang-tidy) over every first-party source of a configured build (compile_commands
# .json); fails on any finding. Usage: scripts/tidy.sh [build-dir] [jobs]
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=${2:-$(nproc)}
log="$build/tidy.log"
if [ ! -f "$build/compile_commands.json" ]; then
  echo "tidy: $build/compile_commands.json not found (configure the build first)"
  exit 1
fi
# rosbag1 is left out: its third-party ROS headers are outside the check set.
git ls-files 'core/src/*.cpp' 'apps/*.cpp' 'plugins/*/src/*.cpp' 'drivers/*/src/*.cpp' |
  grep -v '^drivers/rosbag1/' |
  xargs -P "$jobs" -n 4 clang-tidy -p "$build" --quiet > "$log" 2> /dev/null
if grep -E "(warning|error):" "$log"; then
  echo "tidy: the findings above (full log: $log)"
  exit 1
fi
echo "tidy: ok"
