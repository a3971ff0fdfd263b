#!/usr/bin/env bash
# The main job: builds the sample game and plays the scripted evening at the inn headless, with
# pictures: six NPCs round a table are scared, amused, insulted and given bad news, and sweat, cry,
# flush, pale, pant and sob. Writes playthrough/ (frames at each beat, close-ups, contact_sheet.png,
# summary.json, and playthrough.mp4 when ffmpeg is installed) and prints where they are.
# Needs no display: it renders with EGL on Mesa's surfaceless platform (llvmpipe on a CPU).
# Does its own set-up on a fresh Debian 12. Extra arguments go to the game (--fps 0: no video;
# --size WxH; --beats 1,5,9; --seconds S; extreme_face_game --help for the rest).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
bash scripts/setup-deps.sh
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release > /dev/null
# Only what the game needs (not the tests, benchmarks or tools).
cmake --build --preset release -j "$jobs" --target extreme_face_game
built=$SECONDS
./build/release/sample_game/extreme_face_game --playthrough playthrough "$@"
echo "demo: build $((built - start)) s, playthrough $((SECONDS - built)) s, total $((SECONDS - start)) s"
