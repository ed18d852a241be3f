#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install packages, check formatting, build,
# run clang-tidy, test the plugin SDK against an installed copy, run every test of the build (one
# that hangs fails after 15 minutes), then fuzz the CLI's inputs for four minutes under the
# sanitizers.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
scripts/tidy.sh "${BUILD_DIR:-build}"
scripts/sdk-test.sh "${BUILD_DIR:-build}"
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 900
scripts/fuzz-sanitized.sh
