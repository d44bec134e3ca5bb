#!/usr/bin/env bash
# CI stage "bare root": the README's two commands (its Quick start block: `bash scripts/demo.sh`
# then `bash scripts/test.sh`), exactly, as root in a bare Debian 12 root made by `mmdebstrap
# --variant=apt bookworm` (apt, dpkg and Debian's essential packages: no compiler, no git, no
# sudo, no python3), on a clean copy of the commit under test (`git archive`), with the real data
# bind-mounted read-only at ../shared/data beside the checkout. Whatever the build or
# the tests need beyond that root must come from scripts/install-deps.sh, so a package missing
# from its list fails this stage even when the CI machine happens to have it.
#
# Cache (${XDG_CACHE_HOME:-$HOME/.cache}/trailswarm-ci, or $TRAILSWARM_CI_CACHE):
#   bookworm-apt.tar  the bare mmdebstrap root, remade when older than BARE_ROOT_MAX_AGE_DAYS (7)
#   apt-archives/     downloaded .deb files, bind-mounted at the root's /var/cache/apt/archives
# Neither can hide a missing package. The tarball is mmdebstrap's output and nothing else: no
# project package is ever installed into it (each run unpacks it into a new tmpfs and throws that
# away). The .deb files are only a download cache: dpkg knows nothing of them, apt
# installs one only when install-deps.sh asks for it or for something that depends on it, and
# install-deps.sh decides what to ask for from the root's dpkg database, which starts bare every
# run. So every package is still *installed* from scratch each run; it is just not re-downloaded.
#
# Compiler cache: when the caller builds through ccache (CMAKE_CXX_COMPILER_LAUNCHER=ccache, as
# .ci/run sets it), the README's commands do too, with the caller's cache bind-mounted at the
# root's /work/ccache: ccache is installed in the root before them (with libhiredis0.14, the only
# package it brings that the bare root lacks; nothing of the project's uses either), so CI
# compiles the Release build once, here, and its later Release builds of the same sources (the
# native tool of scripts/test-arm64.sh, the amd64 package) take the objects from the cache. A hit
# cannot hide a missing package: ccache hashes every header a cached object was compiled from
# and, when one is absent or different in the root, runs the preprocessor and the compiler for
# real; configuring, linking and the tests are never cached.
#
# Mounts (/proc, /sys, /dev, the data, the apt cache) are made inside a private mount and PID
# namespace (unshare), so they exist only for the processes of this stage and vanish with them:
# a failure, Ctrl-C or kill cannot leave a mounted /proc or data folder behind on the host, and
# no process from the root outlives the stage (not even a kill -9 of this script). The root itself
# is a tmpfs mounted in that namespace, so it is gone with it too.
#
# With --deb F.deb, the stage installs that package instead (CI's package stage, .ci/package.sh):
# `apt-get install ./F.deb` in a bare root, then the installed tool (`trailswarm --version`,
# `trailswarm demo`), the Python module with /usr/bin/python3, and examples/ built against the
# installed package with CMake and with pkg-config. apt may bring in only what the package
# depends on; the examples' compiler, CMake, pkg-config and the OpenCV videoio headers they use
# themselves are installed after the package's own checks.
#
# Usage: bash .ci/bare-root.sh [--deb F.deb]   (root; BARE_ROOT_REV=<commit> to test another
#        commit than HEAD)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
source scripts/lib/packages.sh

say() { echo "bare-root: $*" >&2; }
[ "$(id -u)" -eq 0 ] || { say "needs root (mmdebstrap, mount, chroot)"; exit 1; }
need_packages mmdebstrap
deb=
if [ "${1:-}" = --deb ]; then
  [ -f "${2:-}" ] || { say "--deb needs a .deb file, got '${2:-}'"; exit 2; }
  deb=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
elif [ $# -gt 0 ]; then
  say "unknown argument '$1' (usage: bash .ci/bare-root.sh [--deb F.deb])"
  exit 2
fi

rev=${BARE_ROOT_REV:-HEAD}
commit=$(git rev-parse --verify "$rev^{commit}")
cache=${TRAILSWARM_CI_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/trailswarm-ci}
tarball=$cache/bookworm-apt.tar
archives=$cache/apt-archives
data=${TRAILSWARM_DATA_DIR:-$repo/../shared/data}
mkdir -p "$cache" "$archives"
compiler_cache=
if [ -z "$deb" ] && [ "${CMAKE_CXX_COMPILER_LAUNCHER:-}" = ccache ]; then
  compiler_cache=$(ccache --get-config cache_dir)
  mkdir -p "$compiler_cache"
fi

# The bare root, made once a week (under a lock, so two CI runs on one machine do not both make it).
(
  flock 9
  if [ ! -s "$tarball" ] || [ -n "$(find "$tarball" -mtime +"${BARE_ROOT_MAX_AGE_DAYS:-7}")" ]; then
    say "making the bare root: mmdebstrap --variant=apt bookworm ($tarball)"
    rm -f "$cache/bookworm-apt.partial.tar"
    mmdebstrap --quiet --variant=apt --format=tar bookworm "$cache/bookworm-apt.partial.tar" || {
      say "mmdebstrap failed"
      exit 1
    }
    mv "$cache/bookworm-apt.partial.tar" "$tarball"
  fi
) 9>"$cache/lock"

work=$(mktemp -d "${TMPDIR:-/tmp}/trailswarm-bare-root.XXXXXX")
child=
cleanup() {
  # Stop the stage if it still runs (Ctrl-C, SIGTERM): killing unshare kills the namespace's first
  # process (--kill-child), and with it every process in the namespace, its mounts and the root.
  if [ -n "$child" ] && kill -0 "$child" 2>/dev/null; then
    kill -KILL "$child" 2>/dev/null || true
    wait "$child" 2>/dev/null || true
  fi
  # Only the namespace ever mounts anything under $work; should the host see a mount there all
  # the same, leave it (and say so) rather than remove files through it.
  if findmnt -rn -o TARGET | grep -qF "$work"; then
    say "something is still mounted under $work; not removing it"
  else
    rm -rf "$work"
  fi
}
trap cleanup EXIT
trap 'say "interrupted"; exit 130' INT
trap 'say "terminated"; exit 143' TERM

git archive --format=tar -o "$work/src.tar" "$commit"
if [ -z "$deb" ]; then
  # The commands: the README's quick-start block, as the commit under test has it.
  mapfile -t commands < <(git show "$commit:README.md" |
    awk '/^## Quick start/ { q = 1 } q && /^```sh/ { b = 1; next } b && /^```/ { exit } b' |
    sed -E 's/[[:space:]]+#.*$//; /^[[:space:]]*$/d')
  [ ${#commands[@]} -gt 0 ] || { say "no commands found in the README's Quick start block"; exit 1; }
  what="the README's two commands"
else
  cp "$deb" "$work/"
  name=$(basename "$deb")
  apt_install='DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends'
  # shellcheck disable=SC2016  # expanded in the root
  commands=(
    "apt-get update -qq && $apt_install ./$name"
    'trailswarm --version && trailswarm demo --frames 40 --out /tmp/demo'
    "/usr/bin/python3 -c \"import numpy, trailswarm; r = trailswarm.Detector().process(numpy.zeros((120, 160, 3), numpy.uint8)); print('python3: trailswarm', trailswarm.__version__, trailswarm.__file__, 'found', r.found)\""
    "$apt_install g++ cmake make pkg-config libopencv-videoio-dev"
    'cmake -S examples -B /tmp/examples -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/examples \
      && /tmp/examples/trail_overlay /tmp/demo/overlay.mp4 /tmp/overlay.mp4 \
      && /tmp/examples/trail_stream /tmp/demo/overlay.mp4'
    'g++ -O2 examples/trail_overlay.cpp -o /tmp/trail_overlay_pc $(pkg-config --cflags --libs trailswarm) \
      -lopencv_videoio && /tmp/trail_overlay_pc /tmp/demo/overlay.mp4 /tmp/overlay_pc.mp4'
  )
  what="the package $name"
fi
if [ "$rev" = HEAD ] && [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  say "testing commit ${commit:0:12}; uncommitted changes in the checkout are not part of the test"
fi
if [ -d "$data" ]; then
  data=$(cd "$data" && pwd)
else
  say "no real data at $data: the real-data tests will skip (set TRAILSWARM_DATA_DIR)"
  data=
fi
mkdir "$work/root"

say "commit ${commit:0:12} in a bare Debian 12 root"
# In the new namespaces: the root on a tmpfs (about 2 GB used; gone with the namespace, and no
# disk writes to wait for: dpkg syncs every file it unpacks), then the mounts, then each README
# command, then the checks. unshare runs in the background so that the INT and TERM traps run at
# once, not when it has finished, and gets SIGKILL should this script die without its traps
# (setpriv --pdeathsig).
# shellcheck disable=SC2016  # the script in quotes expands its own variables
setpriv --pdeathsig KILL -- nice unshare --mount --propagation private --pid --fork --kill-child -- \
  bash -euo pipefail -c '
    root=$1 tarball=$2 src=$3 archives=$4 data=$5 deb=$6 compiler_cache=$7
    shift 7
    fail() { echo "bare-root: FAILED in the bare Debian 12 root: $*" >&2; exit 1; }
    mount -t tmpfs -o size=8g,mode=0755 bare-root "$root"
    tar -xf "$tarball" -C "$root" --numeric-owner
    cp -L /etc/resolv.conf "$root/etc/resolv.conf"  # the network setting of this machine, not a package
    mkdir -p "$root/work/trailswarm" "$root/work/shared/data"
    tar -xf "$src" -C "$root/work/trailswarm"
    [ -z "$deb" ] || cp "$deb" "$root/work/trailswarm/"
    mount -t proc proc "$root/proc"
    mount --rbind /sys "$root/sys"
    mount --rbind /dev "$root/dev"
    mount --bind "$archives" "$root/var/cache/apt/archives"
    if [ -n "$data" ]; then
      mount --bind "$data" "$root/work/shared/data"
      mount -o remount,bind,ro "$root/work/shared/data"
      [ ! -w "$root/work/shared/data" ] || fail "the data mount is writable"
    fi
    environment=(HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
    if [ -n "$compiler_cache" ]; then
      mkdir "$root/work/ccache"
      mount --bind "$compiler_cache" "$root/work/ccache"
      echo "== bare-root: installing ccache (the compiler cache, $compiler_cache)" >&2
      chroot "$root" /usr/bin/env -i "${environment[@]}" /bin/bash -c "apt-get update -qq &&
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends ccache >/dev/null" ||
        fail "could not install ccache"
      environment+=(CMAKE_CXX_COMPILER_LAUNCHER=ccache CCACHE_DIR=/work/ccache CCACHE_BASEDIR=/work/trailswarm)
    fi
    for cmd in "$@"; do
      echo "== bare-root: $cmd" >&2
      t=$SECONDS
      chroot "$root" /usr/bin/env -i "${environment[@]}" \
        /bin/bash -c "cd /work/trailswarm && $cmd" 2>&1 | tee "$root/work/last.log" ||
        fail "\`$cmd\` (exit $?). A package missing from scripts/install-deps.sh, or a script or" \
          "test assuming something the machine does not have, is the likely cause; see above."
      echo "== bare-root: $cmd passed ($((SECONDS - t)) s)" >&2
    done
    if [ -z "$deb" ]; then
      # Two ways a missing package passes quietly: CMake skips the Python bindings without
      # python3-numpy, python3-dev or pybind11-dev, and a test skips (GTEST_SKIP) what it cannot run.
      # So their test must have passed in the last command (the test suite) and, with the real data
      # mounted (the only skips outside sanitizer builds are real-data tests without the data), no
      # test may skip.
      log=$root/work/last.log
      grep -qE "Test +#[0-9]+: python_bindings \.+ +Passed" "$log" ||
        fail "the Python bindings were not built and tested (CMake skips them when python3-dev," \
          "python3-numpy or pybind11-dev is missing)"
      skipped=$(sed -n "/The following tests did not run:/,\$p" "$log" | grep -c "(Skipped)" || true)
      if [ -n "$data" ] && [ "$skipped" -gt 0 ]; then
        fail "$skipped tests skipped although the real data are mounted (listed above)"
      fi
      echo "== bare-root: $(grep -E "tests passed, [0-9]+ tests failed out of" "$log" | tail -1)," \
        "$skipped skipped" >&2
      # The demo video must be a real MP4 (OpenCV videoio with FFmpeg from the packages; the demo
      # fails if the writer cannot open, CliTest.DemoWritesCsvVideoAndReportsSuccess decodes it).
      video=$root/work/trailswarm/out/demo/overlay.mp4
      if [ "$(head -c 8 "$video" 2>/dev/null | tail -c 4)" != ftyp ] || [ "$(stat -c %s "$video")" -lt 100000 ]; then
        fail "out/demo/overlay.mp4 is missing or not an MP4 file"
      fi
      echo "== bare-root: out/demo/overlay.mp4: MP4, $(stat -c %s "$video") bytes" >&2
    else
      # The installed tool and examples wrote real videos; the package brought the tool, the
      # library, the headers, the CMake package, trailswarm.pc and the Python module.
      for video in /tmp/demo/overlay.mp4 /tmp/overlay.mp4 /tmp/overlay_pc.mp4; do
        [ "$(head -c 8 "$root$video" 2>/dev/null | tail -c 4)" = ftyp ] || fail "$video is not an MP4 file"
      done
      installed=$(chroot "$root" dpkg -L trailswarm | grep -cE "^/usr/(bin/trailswarm|lib/python3/dist-packages/trailswarm\.cpython-.*\.so|lib/x86_64-linux-gnu/(libtrailswarm\.a|cmake/trailswarm/trailswarmConfig\.cmake|pkgconfig/trailswarm\.pc)|include/trailswarm/trailswarm\.hpp)$" || true)
      [ "$installed" -eq 6 ] || fail "dpkg -L trailswarm: $installed of the 6 expected files"
      echo "== bare-root: installed with apt-get, ran the tool, the Python module and the examples" >&2
    fi
    # Drop .deb files that the archive no longer offers (older versions), so the cache stays small.
    chroot "$root" apt-get autoclean -qq
  ' bare-root "$work/root" "$tarball" "$work/src.tar" "$archives" "$data" \
  "${deb:+$work/$(basename "$deb")}" "$compiler_cache" "${commands[@]}" &
child=$!
status=0
wait "$child" || status=$?
child=
if [ "$status" -ne 0 ]; then
  say "failed after $((SECONDS / 60)) min $((SECONDS % 60)) s"
  exit "$status"
fi
say "$what passed in a bare Debian 12 root ($((SECONDS / 60)) min $((SECONDS % 60)) s)"
