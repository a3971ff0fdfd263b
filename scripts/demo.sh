#!/usr/bin/env bash
# The main job: builds ExtremeFace and runs the headless sample game (NPCs reacting to a scripted
# conversation: their faces move, they sweat, cry and blush), printing the world's state hash.
# Does its own set-up on a fresh Debian 12. Extra arguments go to the game.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release
cmake --build --preset release -j "$jobs" --target extreme_face_game
./build/release/sample_game/extreme_face_game --headless "$@"
