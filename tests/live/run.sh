#!/usr/bin/env bash
# Installs the pinned npm packages of the live-view test into WORK (not the source tree) and runs
# it: bash tests/live/run.sh WORK GRIDFUSE SESSION LAYOUT
set -euo pipefail
work=$1 gridfuse=$2 session=$3 layout=$4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
cp "$here/package.json" "$here/package-lock.json" "$here/foxglove_client_test.mjs" "$work/"
if ! cmp -s "$here/package-lock.json" "$work/node_modules/.package-lock.json.installed" 2>/dev/null; then
  (cd "$work" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$here/package-lock.json" "$work/node_modules/.package-lock.json.installed"
fi
cd "$work"
node foxglove_client_test.mjs "$gridfuse" "$session" "$work/runs" "$layout"
