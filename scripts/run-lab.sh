#!/usr/bin/env bash
# The thesis lab session on a fresh Debian 12 machine: install packages, build, run, show outputs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${OUT:-out/thesis-lab}
build/apps/gridfuse/gridfuse run configs/thesis_lab.yaml --out "$out"
