# shellcheck shell=bash
# Sourced by the scripts that need Debian 12 packages: the libraries trailswarm builds and tests
# against, and the one helper that installs what is missing.

# The engine's, the command line's and the tests' libraries: installed for the native build
# (scripts/install-deps.sh) and unpacked into the arm64 sysroot (scripts/test-arm64.sh).
# shellcheck disable=SC2034 # used by the scripts that source this file
TRAILSWARM_LIBRARY_PACKAGES=(
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  libopencv-video-dev libopencv-calib3d-dev libopencv-features2d-dev libopencv-contrib-dev
  libeigen3-dev libtbb-dev libhwy-dev libgtest-dev nlohmann-json3-dev libcli11-dev
)
# The Python module's: Python's headers, NumPy (with its headers) and pybind11. Installed for the
# native build and unpacked into the arm64 sysroot, where the cross build finds the target's
# python3-config, NumPy headers and pybind11 package (python/CMakeLists.txt).
# shellcheck disable=SC2034 # used by the scripts that source this file
TRAILSWARM_PYTHON_PACKAGES=(python3-dev python3-numpy pybind11-dev)

# need_packages PACKAGE...: installs those not yet installed with apt-get (via sudo when not
# root), saying which on stderr; prints nothing and changes nothing when all are present.
need_packages() {
  local missing=() package label
  label=$(basename "$0" .sh)
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$package")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "$label: installing ${missing[*]}" >&2
  # env after sudo: sudo's env_reset would drop an exported DEBIAN_FRONTEND
  local apt=(env DEBIAN_FRONTEND=noninteractive apt-get -qq -o DPkg::Lock::Timeout=600)
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || {
      echo "$label: not root and sudo is not installed; as root run: apt-get install ${missing[*]}" >&2
      return 1
    }
    apt=(sudo "${apt[@]}")
  fi
  "${apt[@]}" update
  "${apt[@]}" install -y --no-install-recommends "${missing[@]}" >/dev/null
}
