#!/usr/bin/env bash
# Builds ExtremeFace and runs the whole test suite. Does its own set-up on a fresh Debian 12.
#   bash scripts/test.sh            # release build with tests (build/release)
#   bash scripts/test.sh asan       # the same suite under AddressSanitizer + UBSan (build/asan)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
bash scripts/setup-deps.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs" --timeout 900
