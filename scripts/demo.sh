#!/usr/bin/env bash
# Builds trailswarm and runs it on its embedded demo sequence; results go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
build/trailswarm demo --out out/demo --force "$@"
