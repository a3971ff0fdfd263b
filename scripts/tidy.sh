#!/usr/bin/env bash
# clang-tidy (the checks in .clang-tidy) over the library, system and tool sources, with the
# compile commands of the release build (configure it first: cmake --preset release). Fails on any
# finding. Usage: bash scripts/tidy.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
if [[ ! -f "$build/compile_commands.json" ]]; then
  echo "tidy: $build/compile_commands.json is missing (configure with: cmake --preset release)" >&2
  exit 2
fi
jobs=$(nproc 2>/dev/null || echo 2)
run-clang-tidy -p "$build" -j "$jobs" -quiet "$(pwd)/(modules|systems)/.*\.cpp$"
