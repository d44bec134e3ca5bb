#!/usr/bin/env bash
# CI stage "package": the Debian packages of scripts/package.sh, then
#   amd64  installed with `apt-get install ./trailswarm_*_amd64.deb` in a bare Debian 12 root,
#          where the tool, the Python module (/usr/bin/python3) and examples/ built against the
#          installed package must work (.ci/bare-root.sh --deb);
#   arm64  checked without installing it: its architecture, that it depends on the arm64 builds
#          of the libraries it links and on Python and NumPy, and its contents (the same files as
#          the amd64 package, under aarch64-linux-gnu; an arm64 ELF tool and Python module; no
#          path of the sysroot it was built against); then its Python module, run under
#          qemu-user with the sysroot's python3, must give the amd64 module's results.
# Usage: bash .ci/package.sh   (root, for the bare root)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/arm64.sh # TRAILSWARM_ARM64_SYSROOT, which scripts/package.sh fills
need_packages qemu-user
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
for package in libc6 libstdc++6 libopencv-core406 libtbb12 libhwy1 libopencv-core-dev libtbb-dev \
  python3 python3-numpy; do
  [[ ", $depends," == *", $package "* || ", $depends," == *", $package,"* ]] ||
    fail "$arm64 does not depend on $package: $depends"
done
contents() { dpkg-deb --fsys-tarfile "$1" | tar -t | grep -v '/$' | sed 's|^\./||' | sort; }
expected=$(contents "$amd64" | sed 's|x86_64-linux-gnu|aarch64-linux-gnu|' | sort)
diff -u <(echo "$expected") <(contents "$arm64") || fail "$arm64 holds other files than $amd64"
unpacked=$(mktemp -d)
trap 'rm -rf "$unpacked"' EXIT
dpkg-deb -x "$arm64" "$unpacked"
python_dir=$unpacked/usr/lib/python3/dist-packages
for binary in "$unpacked/usr/bin/trailswarm" "$python_dir"/trailswarm.cpython-*-aarch64-linux-gnu.so; do
  file "$binary" | grep -q "ELF 64-bit LSB .*ARM aarch64" ||
    fail "${binary#"$unpacked/"} is not an arm64 binary: $(file "$binary")"
done
sysroot=$TRAILSWARM_ARM64_SYSROOT
! grep -rlF "$sysroot" "$unpacked" || fail "these files name the build's sysroot $sysroot"
# The module as Debian's arm64 python3 loads it (the sysroot's Python and NumPy, on a Raspberry
# Pi 4's CPU) detects as the amd64 one does under /usr/bin/python3: the same version and, on the
# demo's first frames, the same results (bit-identical across architectures, docs/platforms.md).
mkdir "$unpacked/amd64"
dpkg-deb -x "$amd64" "$unpacked/amd64"
detect="import sys; sys.path.insert(0, sys.argv[1]); import trailswarm
assert trailswarm.__file__.startswith(sys.argv[1]), trailswarm.__file__
print(trailswarm.__version__)
detector = trailswarm.Detector({'seed': 3})
for frame, _ in trailswarm.DemoSequence(8):
    r = detector.process(frame)
    print(r.frame_index, r.found, r.centroid, r.confidence, float(r.maps['field'].sum()))"
on_amd64=$(/usr/bin/python3 -c "$detect" "$unpacked/amd64/usr/lib/python3/dist-packages") ||
  fail "the amd64 Python module does not import and detect under /usr/bin/python3"
on_arm64=$(QEMU_CPU=cortex-a72 qemu-aarch64 -L "$sysroot" "$sysroot/usr/bin/python3" -c "$detect" \
  "$python_dir") || fail "the arm64 Python module does not import and detect under qemu-aarch64"
diff -u <(echo "$on_amd64") <(echo "$on_arm64") ||
  fail "the arm64 Python module's results differ from the amd64 one's"
say "$arm64: Architecture arm64, $(contents "$arm64" | wc -l) files, Depends: $depends"
say "$arm64: its Python module (trailswarm $(head -1 <<<"$on_arm64")) under qemu-aarch64 gives the amd64 one's results"

bash .ci/bare-root.sh --deb "$amd64"
