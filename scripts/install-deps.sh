#!/usr/bin/env bash
# Installs the Debian 12 packages trailswarm needs to build and test. Idempotent: prints nothing
# and changes nothing when every package is already present. CI checks that the list is complete
# by running the README's two commands in a bare Debian root (.ci/bare-root.sh).
set -euo pipefail
# shellcheck source-path=SCRIPTDIR
source "$(dirname "$0")/lib/packages.sh"
need_packages build-essential cmake ninja-build pkg-config \
  "${TRAILSWARM_LIBRARY_PACKAGES[@]}" libbenchmark-dev "${TRAILSWARM_PYTHON_PACKAGES[@]}"
