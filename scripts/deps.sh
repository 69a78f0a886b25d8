#!/usr/bin/env bash
# Installs the Debian 12 packages Parallax Lab builds, tests and runs with (as root, or via sudo),
# skipping the apt calls when they are all present already. Sourced by scripts/run and scripts/test.
set -euo pipefail
PLAB_PACKAGES=(
  cmake ninja-build g++ pkg-config git
  libglm-dev libosmesa6-dev libglfw3-dev libimgui-dev libstb-dev python3-glad
  libopenimageio-dev nlohmann-json3-dev libcli11-dev libfmt-dev libfontconfig-dev libpugixml-dev libegl-dev libegl-mesa0
  libassimp-dev assimp-testmodels
  libgtest-dev libgmock-dev libbenchmark-dev glslang-tools python3-jsonschema
  glslang-dev spirv-tools libspirv-cross-c-shared-dev
  xvfb xauth fonts-dejavu-core
  clang libclang-rt-14-dev
  chromium
)
# The real-client test (tests/web): Node.js and npm install the pinned three.js. The machines here
# come with their own; Debian's are installed only where there is none.
command -v npm > /dev/null 2>&1 || PLAB_PACKAGES+=(nodejs npm)
missing=()
for p in "${PLAB_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "plab: installing ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
