#!/usr/bin/env bash
# Cross-builds trailswarm for arm64 and tests it under qemu-user on the NEON and SVE targets
# (docs/platforms.md). A second run installs and downloads nothing.
#   host     Debian's aarch64 cross compiler, qemu-user and mmdebstrap (installed when missing)
#   sysroot  the Debian 12 arm64 packages of scripts/lib/packages.sh, unpacked once by mmdebstrap
#            into $TRAILSWARM_ARM64_SYSROOT (default ~/.cache/trailswarm/sysroot-arm64;
#            scripts/lib/arm64.sh)
#   build    build-arm64/: Release, cmake/aarch64-linux-gnu.cmake, the emulated tests only
#   checks   per emulated CPU: ctest (the NEON CPU the emulated suite, the SVE CPUs the SIMD
#            identity tests), then a real sequence's frames.jsonl and (NEON, SVE2) the demo's
#            frames.csv against the native build's, timing aside
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/packages.sh
source scripts/lib/arm64.sh
need_packages g++-aarch64-linux-gnu qemu-user mmdebstrap
bash scripts/build.sh trailswarm_cli # the native tool whose outputs the arm64 ones must equal
jobs=$(nproc)
stage() { echo "== test-arm64 ($((SECONDS / 60)) min $((SECONDS % 60)) s): $*"; }

arm64_sysroot # scripts/lib/arm64.sh
sysroot=$TRAILSWARM_ARM64_SYSROOT

# The test executables run emulated: the kernels', the stages' and the detector's. Left out:
# test_cli, test_bench, test_eval and test_robustness_inputs start the CLI as a child process,
# which an emulated program cannot do without binfmt_misc; test_real_data, test_robustness_scenes
# and test_robustness_soak run for minutes emulated.
emulated=(test_swarm test_ego_mask test_receptive_field test_config test_rng test_conspicuity test_field
  test_motion test_appearance test_blob test_detector test_simd test_resample test_stream
  test_allocations)
stage "cross-building build-arm64"
cmake -S . -B build-arm64 -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DCMAKE_SYSROOT="$sysroot" \
  -DTRAILSWARM_BUILD_BENCH=OFF >build-arm64.configure.log 2>&1 || {
  cat build-arm64.configure.log
  exit 1
}
cmake --build build-arm64 --parallel "$jobs" --target trailswarm_cli "${emulated[@]}"

# The emulated suite: those executables' tests (ctest labels them by executable), less the runs
# of a hundred frames or iterations and more (accuracy, determinism, thread counts, pipelining,
# steady-state allocations, field convergence), minutes each emulated and independent of the SIMD
# target: the output comparisons below check whole runs against x86-64 instead.
suite=(-L "^($(IFS='|'; echo "${emulated[*]}"))\$" -E '^(Stream\.PipelinedResultsEqual|Allocations\.PrepareAndFinish|NeuralField\.(ConstantInputConverges|NegativeRestingLevel)|Detector\.(DemoSuccess|TwoRunsAreIdentical|DifferentSeeds|ResultsDoNotDependOnTheThreadCount|BaseModelNeverLearns|ResetStartsTheSequenceAgain))')
# The SIMD identity tests: every kernel and the whole detector on every target this CPU has
# against the scalar target, the Philox kernel against philox4x32, the swarm against the
# sequential reference.
identity=(-R '^(Simd|PhiloxBlocks|BufferedRngStream)\.|^Swarm\.BatchOneIsBitIdenticalToReference')

# Emulated CPUs: name, QEMU_CPU, the target Highway dispatches to there, the tests, the outputs
# compared. cortex-a72 (Raspberry Pi 4) has NEON only; qemu's max has SVE2, at 512 bits or at
# the length given (the identity tests also run the SVE and SVE2 targets at that length). The
# demo (a minute emulated) runs on NEON and SVE2, the real frames on every CPU.
cpus=(
  "neon cortex-a72 NEON suite demo,real"
  "sve2-512 max SVE2 identity demo,real"
  "sve-256 max,sve256=on SVE_256 identity real"
  "sve2-128 max,sve128=on SVE2_128 identity real"
)

# The outputs compared with x86-64's, timing aside: the demo's frames.csv, and frames.jsonl
# (all values, the homography to 9 digits) of the real ORFD frames when the data are there.
data=${TRAILSWARM_DATA_DIR:-../shared/data}/orfd_sequence
outputs() { # which (demo, real or both), out dir, trailswarm command...
  local which=$1 out=$2
  shift 2
  : >"$out.log"
  if [[ $which == *demo* ]]; then
    "$@" demo --frames 60 --no-video --out "$out/demo" >>"$out.log" 2>&1 || {
      cat "$out.log"
      return 1
    }
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = $i !~ /^ms_/ }
      { row = ""; for (i = 1; i <= NF; ++i) if (keep[i]) row = row (row == "" ? "" : ",") $i
        print row }' "$out/demo/frames.csv" >"$out.csv"
  fi
  if [[ $which == *real* && -d $data ]]; then
    "$@" run --input "$data" --no-video --out "$out/real" --jsonl "$out/real/frames.jsonl" \
      >>"$out.log" 2>&1 || {
      cat "$out.log"
      return 1
    }
    sed 's/,"ms":{[^}]*}//' "$out/real/frames.jsonl" >"$out.jsonl"
  fi
}
compare=build-arm64/compare
rm -rf "$compare"
mkdir -p "$compare"
outputs demo,real "$compare/x86-64" build/trailswarm
[ -d "$data" ] || echo "test-arm64: $data is absent: no real frames compared" >&2

for cpu in "${cpus[@]}"; do
  read -r name qemu_cpu target tests which <<<"$cpu"
  stage "arm64 $name (qemu-aarch64 -cpu $qemu_cpu, dispatching to $target): the $tests tests"
  export QEMU_CPU=$qemu_cpu
  selection=("${identity[@]}")
  [ "$tests" = suite ] && selection=("${suite[@]}")
  ctest --test-dir build-arm64 --output-on-failure --parallel "$jobs" "${selection[@]}"
  # TRAILSWARM_SIMD fails if this CPU lacks the target, so the comparison runs on it.
  outputs "$which" "$compare/$name" env TRAILSWARM_SIMD="$target" qemu-aarch64 -L "$sysroot" \
    build-arm64/trailswarm
  for file in frames.csv frames.jsonl; do
    [ -f "$compare/$name.${file#*.}" ] || continue
    diff -u "$compare/x86-64.${file#*.}" "$compare/$name.${file#*.}" || {
      echo "test-arm64: $file on $name ($target) differs from x86-64's" >&2
      exit 1
    }
    echo "arm64 $name: $file equals x86-64's"
  done
done
stage "done"
