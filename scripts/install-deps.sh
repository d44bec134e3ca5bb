#!/usr/bin/env bash
# Installs the Debian 12 packages trailswarm needs to build and test. Idempotent: prints nothing
# and changes nothing when every package is already present. CI checks that the list is complete
# by running the README's two commands in a bare Debian root (.ci/bare-root.sh).
set -euo pipefail
source "$(dirname "$0")/lib/packages.sh"
packages=(
  build-essential cmake ninja-build pkg-config
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libopencv-video-dev libopencv-calib3d-dev libopencv-features2d-dev libopencv-contrib-dev
  libeigen3-dev libtbb-dev libhwy-dev libbenchmark-dev libgtest-dev
  pybind11-dev python3-dev python3-numpy
)
need_packages install-deps "${packages[@]}"
