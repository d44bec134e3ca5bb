#!/usr/bin/env bash
# Makes the Debian packages with CPack's DEB generator (cmake/debian_package.cmake):
#   dist/trailswarm_<version>_amd64.deb  from a native build in build-deb/
#   dist/trailswarm_<version>_arm64.deb  from an arm64 cross build in build-deb-arm64/, against
#                                        the sysroot of scripts/lib/arm64.sh
# Each holds the trailswarm tool (/usr/bin), the static library, the public headers, the CMake
# package and trailswarm.pc (under /usr/lib/<multiarch>/), and the Python module
# (/usr/lib/python3/dist-packages, where Debian's python3 finds it; the arm64 one built against
# the sysroot's Python and NumPy). Dependencies are computed: dpkg-shlibdeps for the shared
# libraries, the owners of the files the build found for the development packages and NumPy,
# and the Python version the module was built for.
# Release builds with neither tests nor benchmarks; with CMAKE_CXX_COMPILER_LAUNCHER=ccache in the
# environment (as CI sets it) they reuse the objects of build/ and build-arm64/.
# Usage: bash scripts/package.sh [amd64] [arm64]   (both when none is given)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/arm64.sh
architectures=("$@")
[ ${#architectures[@]} -gt 0 ] || architectures=(amd64 arm64)
bash scripts/install-deps.sh
need_packages dpkg-dev file # dpkg-shlibdeps and dpkg-architecture; CPack finds ELF files with file

deb_options=(-G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr
  -DTRAILSWARM_DEB_PACKAGE=ON -DTRAILSWARM_BUILD_TESTS=OFF -DTRAILSWARM_BUILD_BENCH=OFF
  -DTRAILSWARM_PYTHON_INSTALL_DIR=lib/python3/dist-packages)
mkdir -p dist

# package ARCH BUILD_DIR CMAKE_OPTION...: configures, builds and packs; the .deb goes to dist/.
package() {
  local arch=$1 dir=$2
  shift 2
  echo "package: $arch in $dir" >&2
  cmake -S . -B "$dir" "${deb_options[@]}" \
    "-DCMAKE_INSTALL_LIBDIR=lib/$(dpkg-architecture -a"$arch" -qDEB_HOST_MULTIARCH 2>/dev/null)" \
    "$@" >"$dir.configure.log" 2>&1 || {
    cat "$dir.configure.log"
    return 1
  }
  grep -h "Debian package:" "$dir.configure.log" >&2
  cmake --build "$dir" --parallel "$(nproc)"
  rm -rf "$dir/cpack"
  (cd "$dir" && cpack -G DEB -B "$PWD/cpack" >cpack.log 2>&1) || {
    cat "$dir/cpack.log"
    return 1
  }
  local deb
  deb=$(find "$dir/cpack" -maxdepth 1 -name "trailswarm_*_$arch.deb")
  [ -n "$deb" ] || { echo "package: no trailswarm_*_$arch.deb in $dir/cpack" >&2; return 1; }
  mv "$deb" dist/
  echo "package: dist/$(basename "$deb"): $(dpkg-deb -f "dist/$(basename "$deb")" Depends)" >&2
}

for arch in "${architectures[@]}"; do
  case $arch in
    amd64) package amd64 build-deb ;;
    arm64)
      need_packages g++-aarch64-linux-gnu mmdebstrap
      arm64_sysroot
      # dpkg-query and dpkg-shlibdeps ask the sysroot's package database, for arm64 (which also
      # makes dpkg-shlibdeps read the binaries with aarch64-linux-gnu-objdump).
      DPKG_ADMINDIR=$TRAILSWARM_ARM64_SYSROOT/var/lib/dpkg DEB_HOST_ARCH=arm64 \
        package arm64 build-deb-arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
        -DCMAKE_SYSROOT="$TRAILSWARM_ARM64_SYSROOT"
      ;;
    *)
      echo "package: unknown architecture '$arch' (amd64, arm64)" >&2
      exit 2
      ;;
  esac
done
