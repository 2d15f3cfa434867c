#!/usr/bin/env bash
# Configures and builds sfsat into build/ (or $SFSAT_BUILD_DIR).
#   scripts/build.sh [--sanitize] [--benchmarks] [extra cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${SFSAT_BUILD_DIR:-build}"
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
for arg in "$@"; do
  case "$arg" in
    --sanitize) build_dir="${SFSAT_BUILD_DIR:-build-asan}"; cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DSFSAT_SANITIZE=ON) ;;
    --benchmarks) cmake_args+=(-DSFSAT_BUILD_BENCHMARKS=ON) ;;
    *) cmake_args+=("$arg") ;;
  esac
done
cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
echo "built: $build_dir"
