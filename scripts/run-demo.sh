#!/usr/bin/env bash
# README command 1: install dependencies, build, and run the main job on the
# built-in default (the demo suite). Outputs go to demo-out/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/apps/sfsat demo -o "${1:-demo-out}"
