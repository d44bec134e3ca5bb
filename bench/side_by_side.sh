#!/usr/bin/env bash
# Two builds of trailswarm side by side in one run: `trailswarm bench` of each, alternated
# (A B A B ...) for a number of rounds, so that both see the same machine as its load drifts;
# prints each figure's median per build and the ratio A / B (bench/README.md).
#   bash bench/side_by_side.sh A_BINARY B_BINARY [ROUNDS] [-- BENCH_OPTIONS...]
# e.g. bash bench/side_by_side.sh build/trailswarm ../old/build/trailswarm 5 -- --frames 1000 --threads 1
set -euo pipefail
usage() {
  echo "usage: bash bench/side_by_side.sh A_BINARY B_BINARY [ROUNDS] [-- BENCH_OPTIONS...]" >&2
  exit 2
}
[ $# -ge 2 ] || usage
a=$1 b=$2
shift 2
rounds=3
if [ $# -gt 0 ] && [ "$1" != -- ]; then
  rounds=$1
  shift
fi
[ $# -eq 0 ] || { [ "$1" = -- ] && shift; } || usage
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "side_by_side: ROUNDS must be a positive integer, got '$rounds'" >&2; exit 2; }
for binary in "$a" "$b"; do
  [ -x "$binary" ] || { echo "side_by_side: '$binary' is not an executable" >&2; exit 2; }
done

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((round = 1; round <= rounds; ++round)); do
  for which in a b; do
    binary=$a
    [ $which = b ] && binary=$b
    "$binary" bench "$@" --json "$out/$which.$round.json" >"$out/$which.$round.log" 2>&1 || {
      cat "$out/$which.$round.log" >&2
      echo "side_by_side: $binary bench failed (round $round)" >&2
      exit 1
    }
  done
  echo "side_by_side: round $round of $rounds done" >&2
done

python3 - "$out" "$rounds" "$a" "$b" <<'EOF'
import json, statistics, sys
out, rounds, a, b = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
runs = {w: [json.load(open(f"{out}/{w}.{r}.json")) for r in range(1, rounds + 1)] for w in "ab"}
def figures(report):
    values = {k: report[k] for k in ("fps", "latency_ms_p50", "latency_ms_p99", "floor_ms")}
    values.update({f"stage {k} ms": v for k, v in report["stages_ms"].items()})
    return values
medians = {}
for w in "ab":
    per_run = [figures(r) for r in runs[w]]
    keys = sorted(set().union(*per_run), key=lambda k: (k.startswith("stage"), k))
    medians[w] = {k: statistics.median(p[k] for p in per_run if k in p) for k in keys
                  if all(k in p for p in per_run)}
print(f"A: {a}\nB: {b}\n{rounds} rounds, medians; mode {runs['a'][0]['mode']}, "
      f"threads {runs['a'][0]['threads']}, frames {runs['a'][0]['frames']}, input {runs['a'][0]['input']}")
print(f"| figure | A | B | A / B |\n|---|---:|---:|---:|")
for k in sorted(set(medians["a"]) | set(medians["b"]), key=lambda k: (k.startswith("stage"), k)):
    va, vb = medians["a"].get(k), medians["b"].get(k)
    fa = "—" if va is None else f"{va:.3f}"
    fb = "—" if vb is None else f"{vb:.3f}"
    ratio = f"{va / vb:.3f}" if va is not None and vb else "—"
    print(f"| {k} | {fa} | {fb} | {ratio} |")
EOF
