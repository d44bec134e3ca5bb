#!/usr/bin/env bash
# The robustness stages of CI (docs/robustness.md), each in its own build folder:
#   asan  gcc, ASan + UBSan (no recovery, leak check on): the unit tests          -> build-asan
#   tsan  gcc, TSan, with oneTBB itself rebuilt under TSan: the detector and      -> build-tsan
#         stream tests (Detector.*, Stream.*, LatestFrameGrabber.*)
#   fuzz  clang, libFuzzer + ASan + UBSan: each target for FUZZ_SECONDS (60) from -> build-fuzz
#         the committed corpus
# Usage: bash .ci/robustness.sh asan|tsan|fuzz
set -euo pipefail
cd "$(dirname "$0")/.."
stage=${1:?usage: robustness.sh asan|tsan|fuzz}
jobs=$(nproc)

# need_packages: installs Debian packages only CI's sanitizer stages need (the build itself needs
# scripts/install-deps.sh).
source scripts/lib/packages.sh

# The test executables listed in tests/CMakeLists.txt (so new test files are picked up).
test_targets() {
  sed -n '/set(TRAILSWARM_TESTS/,/)/p' tests/CMakeLists.txt | grep -oE 'test_[a-z0-9_]+'
}

configure() {  # build-dir, sanitizer flags, extra cmake arguments...
  local dir=$1 flags=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS="$flags -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" \
    -DTRAILSWARM_BUILD_BENCH=OFF "$@" >"$dir.configure.log" 2>&1 || {
    cat "$dir.configure.log"
    exit 1
  }
}

# oneTBB, from Debian's source package of the installed version, built with -fsanitize=thread:
# TSan cannot see the synchronisation inside an uninstrumented libtbb and would report every
# hand-over between tasks as a race.
build_tsan_tbb() {
  local prefix=$PWD/build-tsan/tbb
  [ -f "$prefix/lib/cmake/TBB/TBBConfig.cmake" ] && return 0
  local version
  version=$(dpkg-query -W -f='${source:Version}' libtbb-dev)
  if ! apt-get source --print-uris -qq "onetbb=$version" >/dev/null 2>&1; then
    echo "robustness: adding Debian source lists to fetch onetbb $version" >&2
    if [ -f /etc/apt/sources.list.d/debian.sources ]; then
      sed -e 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources \
        >/etc/apt/sources.list.d/trailswarm-deb-src.sources
    else
      sed -n -e 's/^deb /deb-src /p' /etc/apt/sources.list >/etc/apt/sources.list.d/trailswarm-deb-src.list
    fi
    apt-get update -qq
  fi
  mkdir -p build-tsan/tbb-src
  (cd build-tsan/tbb-src && apt-get source -qq --download-only "onetbb=$version" >/dev/null 2>&1 &&
    tar xf onetbb_*.orig.tar.xz)
  local src
  src=$(find build-tsan/tbb-src -maxdepth 1 -type d -name 'oneTBB-*' | head -1)
  cmake -S "$src" -B build-tsan/tbb-build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
    -DTBB_SANITIZE=thread -DCMAKE_INSTALL_PREFIX="$prefix" >build-tsan/tbb.log 2>&1 &&
    cmake --build build-tsan/tbb-build --parallel "$jobs" >>build-tsan/tbb.log 2>&1 &&
    cmake --install build-tsan/tbb-build >>build-tsan/tbb.log 2>&1 || {
    cat build-tsan/tbb.log
    exit 1
  }
}

case $stage in
  asan)
    echo "== ASan + UBSan: unit tests (build-asan)"
    # vptr off: oneTBB's flow graph frees its tasks with a downcast after the destructor ran
    # (_flow_graph_impl.h destruct_and_deallocate), which the vptr check reports.
    configure build-asan "-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined"
    # shellcheck disable=SC2046
    cmake --build build-asan --parallel "$jobs" --target trailswarm_cli $(test_targets)
    # Soak and the accuracy runs (real data, the 240-frame demo) are long and add no code path;
    # the install and Python tests need targets this build does not make.
    ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build-asan --output-on-failure --parallel "$jobs" \
      -E '^(Soak|RealData|EvalRealData)\.|DemoSuccess|install_consumer|python'
    ;;
  tsan)
    echo "== TSan: detector, stream and video writer tests (build-tsan)"
    mkdir -p build-tsan
    build_tsan_tbb
    configure build-tsan "-fsanitize=thread" -DTBB_DIR="$PWD/build-tsan/tbb/lib/cmake/TBB"
    cmake --build build-tsan --parallel "$jobs" --target test_detector test_stream
    # DemoSuccess (240 frames, accuracy) and TwoRunsAreIdentical (determinism) take minutes under
    # TSan and run no code path the other detector tests do not.
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/.ci/tsan.supp" \
      ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" \
      -R '^(Detector|Stream|LatestFrameGrabber|VideoWriterThread)\.' -E 'DemoSuccess|TwoRunsAreIdentical'
    ;;
  fuzz)
    echo "== libFuzzer + ASan + UBSan: ${FUZZ_SECONDS:-60} s per target (build-fuzz)"
    need_packages clang-14 libclang-rt-14-dev  # only this stage needs them
    cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 >build-fuzz.configure.log \
      2>&1 || {
      cat build-fuzz.configure.log
      exit 1
    }
    cmake --build build-fuzz --parallel "$jobs"
    # A fixed seed makes a red run reproducible here; exploratory runs use random seeds
    # (FUZZ_SEED=0) and their findings go into the corpus (docs/robustness.md). The targets run
    # at the same time, one per core (each libFuzzer process is single-threaded, and the
    # detector target runs the engine on one thread): each still gets its FUZZ_SECONDS.
    targets=(config detector) pids=()
    trap 'kill "${pids[@]}" 2>/dev/null || true' EXIT  # none outlives the stage when it is stopped
    for target in "${targets[@]}"; do
      # a scratch copy: new inputs found here are not written into the checkout
      rm -rf "build-fuzz/corpus-$target" && cp -r "fuzz/corpus/$target" "build-fuzz/corpus-$target"
      ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "build-fuzz/fuzz_$target" "build-fuzz/corpus-$target" -max_total_time="${FUZZ_SECONDS:-60}" \
        -seed="${FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build-fuzz/$target-" \
        2>"build-fuzz/$target.log" &
      pids+=($!)
    done
    failed=0
    for i in "${!targets[@]}"; do
      target=${targets[i]}
      if wait "${pids[i]}"; then
        grep -E '^stat::number_of_executed_units|^Done' "build-fuzz/$target.log" | tr '\n' ' '
        echo "(fuzz_$target)"
      else
        echo "== fuzz_$target FAILED (build-fuzz/$target.log):"
        tail -60 "build-fuzz/$target.log"
        failed=1
      fi
    done
    exit "$failed"
    ;;
  *)
    echo "usage: robustness.sh asan|tsan|fuzz" >&2
    exit 2
    ;;
esac
