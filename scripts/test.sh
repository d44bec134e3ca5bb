#!/usr/bin/env bash
# Builds trailswarm and runs the whole test suite, the real-data tests included when the data
# are present (TRAILSWARM_DATA_DIR, default ../shared/data beside the checkout).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel 2 "$@"
