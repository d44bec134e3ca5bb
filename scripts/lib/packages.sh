# shellcheck shell=bash
# need_packages LABEL PACKAGE...: installs those of the Debian packages that are not installed
# (apt-get, via sudo when not root) and says so on stderr, prefixed with LABEL. Prints nothing and
# changes nothing when all are present. Sourced by scripts/install-deps.sh and the CI scripts.
need_packages() {
  local label=$1 p
  shift
  local missing=()
  for p in "$@"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" = "install ok installed" ] || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "$label: installing ${missing[*]}" >&2
  local sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || {
      echo "$label: not root and sudo is not installed; as root run: apt-get install ${missing[*]}" >&2
      return 1
    }
    sudo_cmd=(sudo)
  fi
  # env after sudo: sudo's env_reset would drop an exported DEBIAN_FRONTEND
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
    --no-install-recommends "${missing[@]}" >/dev/null
}
