#!/usr/bin/env bash
# Installs the build dependencies (once) and builds trailswarm into build/: everything, or the
# targets given (scripts/test-arm64.sh needs only the tool).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 ||
  { cat build-configure.log; exit 1; }
rm -f build-configure.log
cmake --build build --parallel "$(nproc)" ${1:+--target "$@"}
