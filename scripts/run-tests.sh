#!/usr/bin/env bash
# README command 2: install dependencies, build, and run the whole test suite.
#   scripts/run-tests.sh [--sanitize]   (ASan + UBSan build in build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir=build
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  export ASAN_OPTIONS=detect_leaks=0   # llvmpipe/glvnd keep process-lifetime allocations
  bash scripts/build.sh --sanitize
else
  bash scripts/build.sh
fi
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" --timeout 900
