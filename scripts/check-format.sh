#!/usr/bin/env bash
# Fails if any C++ file in the repository is not clang-formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
bad=$(git ls-files '*.cpp' '*.hpp' | xargs -r clang-format --dry-run --Werror 2>&1 | grep -c "error:" || true)
if [ "$bad" != "0" ]; then
  git ls-files '*.cpp' '*.hpp' | xargs -r clang-format --dry-run --Werror 2>&1 | grep "error:" | cut -d: -f1 | sort -u
  echo "check-format: the files above are not clang-formatted (run: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i)"
  exit 1
fi
echo "check-format: ok"
