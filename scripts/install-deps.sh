#!/usr/bin/env bash
# Installs the Debian 12 packages trailswarm needs to build and test. Idempotent: prints nothing
# and changes nothing when every package is already present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libopencv-video-dev libopencv-calib3d-dev libopencv-features2d-dev libopencv-contrib-dev
  libeigen3-dev libtbb-dev libhwy-dev libbenchmark-dev libgtest-dev nlohmann-json3-dev
  pybind11-dev python3-dev python3-numpy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
