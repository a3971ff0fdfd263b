#!/usr/bin/env bash
# Installs ExtremeFace's build and test dependencies from Debian 12 packages. Idempotent: installs
# only what is missing, and runs apt-get update only when something is. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  python3                         # scripts/make_test_heads.py, tests/data/hostile/make_hostile.py (stdlib only)
  libglm-dev                      # vector maths
  libtinygltf-dev nlohmann-json3-dev  # glTF 2.0 (we compile its implementation ourselves, with Draco)
  libdraco-dev draco              # Draco mesh decoding (library) and draco_decoder/encoder tools
  libmeshoptimizer-dev            # EXT_meshopt_compression decoding
  libstb-dev                      # stb_image / stb_image_write (PNG)
  libglfw3-dev libepoxy-dev libgl-dev libegl-dev  # window, GL context, GL loader
  libimgui-dev                    # live tuning panel (Dear ImGui with GLFW/OpenGL3 backends)
  libgtest-dev libgmock-dev googletest libbenchmark-dev  # tests and benchmarks
  xvfb xauth libgl1-mesa-dri mesa-utils  # headless rendering: Xvfb + Mesa llvmpipe
  clang-format                    # .ci/run checks the formatting (.clang-format)
  clang-tidy                      # .ci/run runs scripts/tidy.sh (.clang-tidy)
  clang libclang-rt-14-dev        # scripts/fuzz.sh: clang 14 and its libFuzzer/ASan/UBSan runtimes (only recommended by clang)
  libegl-mesa0 fonts-dejavu-core  # the playthrough: EGL on Mesa's surfaceless platform (no display), the HUD's font
  ffmpeg                          # the playthrough's MP4 (optional: without it, pictures only)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
