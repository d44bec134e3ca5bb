#!/usr/bin/env bash
# CI stage "package": the Debian packages of scripts/package.sh, then
#   amd64  installed with `apt-get install ./trailswarm_*_amd64.deb` in a bare Debian 12 root,
#          where the tool, the Python module (/usr/bin/python3) and examples/ built against the
#          installed package must work (.ci/bare-root.sh --deb);
#   arm64  checked without running it: its architecture, that it depends on the arm64 builds of
#          the libraries it links, and its contents (the same files as the amd64 package, under
#          aarch64-linux-gnu, less the Python module; an arm64 ELF tool; no path of the sysroot
#          it was built against).
# Usage: bash .ci/package.sh   (root, for the bare root)
set -euo pipefail
cd "$(dirname "$0")/.."
say() { echo "package: $*" >&2; }
fail() { say "FAILED: $*"; exit 1; }

rm -f dist/trailswarm_*.deb
bash scripts/package.sh amd64 arm64
version=$(sed -n 's/^project(trailswarm VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
amd64=dist/trailswarm_${version}_amd64.deb arm64=dist/trailswarm_${version}_arm64.deb
{ [ -f "$amd64" ] && [ -f "$arm64" ]; } || fail "expected $amd64 and $arm64, found: $(ls dist)"

# The arm64 package.
[ "$(dpkg-deb -f "$arm64" Architecture)" = arm64 ] || fail "$arm64 is not Architecture: arm64"
depends=$(dpkg-deb -f "$arm64" Depends)
for package in libc6 libstdc++6 libopencv-core406 libtbb12 libhwy1 libopencv-core-dev libtbb-dev; do
  [[ ", $depends," == *", $package "* || ", $depends," == *", $package,"* ]] ||
    fail "$arm64 does not depend on $package: $depends"
done
contents() { dpkg-deb --fsys-tarfile "$1" | tar -t | grep -v '/$' | sed 's|^\./||' | sort; }
expected=$(contents "$amd64" | grep -v '^usr/lib/python3/' | sed 's|x86_64-linux-gnu|aarch64-linux-gnu|')
diff -u <(echo "$expected") <(contents "$arm64") || fail "$arm64 holds other files than $amd64"
unpacked=$(mktemp -d)
trap 'rm -rf "$unpacked"' EXIT
dpkg-deb -x "$arm64" "$unpacked"
file "$unpacked/usr/bin/trailswarm" | grep -q "ELF 64-bit LSB .*ARM aarch64" ||
  fail "usr/bin/trailswarm is not an arm64 program: $(file "$unpacked/usr/bin/trailswarm")"
sysroot=${TRAILSWARM_ARM64_SYSROOT:-$HOME/.cache/trailswarm/sysroot-arm64}
! grep -rlF "$sysroot" "$unpacked" || fail "these files name the build's sysroot $sysroot"
say "$arm64: Architecture arm64, $(contents "$arm64" | wc -l) files, Depends: $depends"

bash .ci/bare-root.sh --deb "$amd64"
