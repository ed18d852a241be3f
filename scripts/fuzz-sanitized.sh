#!/usr/bin/env bash
# The long fuzz run: builds the CLI and the plugins the fuzzed sessions name (those of
# configs/thesis_lab.yaml, configs/experiments/ and scripts/fuzz.py) with AddressSanitizer,
# UndefinedBehaviorSanitizer and float-cast-overflow into ${SAN_BUILD_DIR:-build-san} (no tests,
# -O1), then runs scripts/fuzz.py against it for ${FUZZ_SECONDS:-240} seconds. Any sanitizer
# report, crash, hang, unclear error or write outside a case's folder fails it; failing inputs are
# kept in ${SAN_BUILD_DIR}/fuzz-failures.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${SAN_BUILD_DIR:-build-san}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DGRIDFUSE_SANITIZE=ON -DGRIDFUSE_BUILD_TESTS=OFF -DGRIDFUSE_BUILD_BENCH=OFF \
  -DGRIDFUSE_SIMD_CLONES=OFF > /dev/null
plugins=$(grep -ho 'plugin: *[a-z0-9_]*' configs/thesis_lab.yaml configs/experiments/*.yaml scripts/fuzz.py |
  awk '{print "gridfuse_" $2}' | sort -u)
# shellcheck disable=SC2086 # one target per word
cmake --build "$build" -j "$(nproc)" --target gridfuse $plugins
# Allocations beyond 4 GiB fail (the CLI must refuse such sizes before allocating); leaks count.
export ASAN_OPTIONS=detect_leaks=1:max_allocation_size_mb=4096:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1
rm -rf "$build/fuzz-failures"
/usr/bin/python3 scripts/fuzz.py --gridfuse "$build/apps/gridfuse/gridfuse" --seed "${FUZZ_SEED:-1}" \
  --cases 100000 --time "${FUZZ_SECONDS:-240}" --timeout 120 --keep "$build/fuzz-failures"
