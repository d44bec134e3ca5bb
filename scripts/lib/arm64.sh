# shellcheck shell=bash
# Sourced by the scripts that cross-build for arm64 (scripts/test-arm64.sh, scripts/package.sh):
# the sysroot of Debian 12 arm64 packages the cross build compiles and links against.
# Needs scripts/lib/packages.sh sourced first.

# The arm64 libraries live in a sysroot: installed beside the amd64 ones (multiarch), apt would
# remove the native OpenCV, as libopencv-imgcodecs406 depends through libgdal32 on packages that
# are not Multi-Arch: same (gdal-plugins, libarmadillo11, ...).
TRAILSWARM_ARM64_SYSROOT=${TRAILSWARM_ARM64_SYSROOT:-$HOME/.cache/trailswarm/sysroot-arm64}

# arm64_sysroot: unpacks (once; again when the package list changes) the library and Python
# packages of scripts/lib/packages.sh with libc6-dev and libstdc++-12-dev into
# $TRAILSWARM_ARM64_SYSROOT (with its python3.11, which runs under qemu-aarch64 -L), and
# writes their package database to $TRAILSWARM_ARM64_SYSROOT/var/lib/dpkg. mmdebstrap's extract
# variant runs no maintainer script and records nothing (it cannot run arm64 programs here), so
# the database is made from the .deb files themselves, for dpkg-query and dpkg-shlibdeps
# (DPKG_ADMINDIR): each package's control fields, its symbols and shlibs files, and its files
# under their place in the sysroot (which is why the sysroot must not move).
arm64_sysroot() {
  local sysroot=$TRAILSWARM_ARM64_SYSROOT
  local packages=(libc6-dev libstdc++-12-dev "${TRAILSWARM_LIBRARY_PACKAGES[@]}"
    "${TRAILSWARM_PYTHON_PACKAGES[@]}")
  local marker="${packages[*]} (with its package database)"
  [ "$(cat "$sysroot/.packages" 2>/dev/null)" = "$marker" ] && return 0
  echo "arm64 sysroot: unpacking Debian 12 arm64 packages into $sysroot: ${packages[*]}" >&2
  local partial=$sysroot.partial
  rm -rf "$partial"
  mkdir -p "$(dirname "$sysroot")"
  mmdebstrap --variant=extract --architectures=arm64 --skip=cleanup/apt/cache \
    --include="$(IFS=,; echo "${packages[*]}")" bookworm "$partial" >"$sysroot.log" 2>&1 || {
    cat "$sysroot.log"
    return 1
  }
  # The extract variant runs no maintainer scripts: make the links update-alternatives would.
  local library
  for library in blas/libblas.so.3 lapack/liblapack.so.3; do
    ln -s "$library" "$partial/usr/lib/aarch64-linux-gnu/${library#*/}"
  done
  local db=$partial/var/lib/dpkg deb name control
  mkdir -p "$db/info" "$db/updates" "$db/triggers"
  printf 'amd64\narm64\n' >"$db/arch"
  echo 1 >"$db/info/format"
  control=$(mktemp -d)
  for deb in "$partial"/var/cache/apt/archives/*.deb; do
    # dpkg names a Multi-Arch: same package's files pkg:arch.*, any other's pkg.*
    name=$(dpkg-deb -f "$deb" Package)
    [ "$(dpkg-deb -f "$deb" Multi-Arch)" = same ] && name+=:$(dpkg-deb -f "$deb" Architecture)
    dpkg-deb -f "$deb" | sed '1a Status: install ok installed' >>"$db/status"
    echo >>"$db/status"
    dpkg-deb --fsys-tarfile "$deb" | tar -t | sed -n "s|^\./\(..*\)|$sysroot/\1|p" |
      sed 's|/$||' >"$db/info/$name.list"
    rm -rf "$control" && dpkg-deb --control "$deb" "$control"
    for file in symbols shlibs; do
      [ ! -f "$control/$file" ] || cp "$control/$file" "$db/info/$name.$file"
    done
  done
  rm -rf "$control" "$partial"/var/cache/apt/archives/*.deb
  echo "$marker" >"$partial/.packages"
  rm -rf "$sysroot"
  mv "$partial" "$sysroot"
}
