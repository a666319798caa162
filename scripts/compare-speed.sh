#!/usr/bin/env bash
# Side-by-side host speed of two or more builds of `fxraster` on the scenes of scenes/: each
# binary renders each scene with `--repeat N` (default 20), alternating binary by binary, under
# eight sizes of environment (0, 8, ..., 56 bytes of an unused variable), each run from a fresh
# copy of the binary, and the figure is `stats.host.repeat.back_end_s.min` of the main pass: its
# median (and range) over all the runs.
#
#   scripts/compare-speed.sh [-r ROUNDS] [-n REPEAT] -s "SCENE..." BIN_A BIN_B [BIN...]
#   e.g. scripts/compare-speed.sh -s "fx-bump-displace default" old/fxraster build/model/fxraster
#
# With -b FILTER instead of -s the binaries are builds of bench/'s `fxr_bench`, run the same way
# with --benchmark_filter=FILTER (--benchmark_min_time=0.3); the figure is each matched
# benchmark's real time per iteration:
#   scripts/compare-speed.sh -b 'BM_GouraudClipMesh8192|BM_GridMesh8192$' old/fxr_bench \
#       build/bench/fxr_bench
#
# Why the environment sizes (docs/performance.md, "Twelfth round"): the size of the environment
# and of argv moves the initial stack, and with it the alignment of every stack frame; on the
# 2-core AMD EPYC machine (CPU family 26) the same binary read 19.40-19.68 ms on
# fx-bump-displace.json under four names of different lengths, and two builds compared under one
# name each can read several per cent apart for that reason alone. Why the fresh copies
# ("Thirteenth round"): five copies of one binary, each run from its own file, read 19.85-20.95 ms
# on the same scene (likely where a file's pages lie in physical memory, which moves the hot
# code's cache sets; not proven); run from a fresh copy each time, the five read 19.92-19.97 ms.
# (The twelfth round's four names were four copies too, so its spread may have been this rather
# than the stack.) The copies all have paths of one length.
# Run it on an idle machine (no build, no CI beside it). Prints one line per scene: each
# binary's median [min-max] in ms, then each one's ratio to the first.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
usage="usage: $0 [-r ROUNDS] [-n REPEAT] (-s \"SCENE...\" | -b FILTER) BIN_A BIN_B [BIN...]"
rounds=1
repeat=20
scenes=""
filter=""
while getopts "r:n:s:b:" opt; do
  case "$opt" in
    r) rounds="$OPTARG" ;;
    n) repeat="$OPTARG" ;;
    s) scenes="$OPTARG" ;;
    b) filter="$OPTARG" ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if { [ -z "$scenes" ] && [ -z "$filter" ]; } || { [ -n "$scenes" ] && [ -n "$filter" ]; } ||
  [ $# -lt 2 ]; then
  echo "$usage" >&2
  exit 2
fi
for b in "$@"; do
  [ -x "$b" ] || { echo "compare-speed: $b is not an executable" >&2; exit 2; }
done
for s in $scenes; do
  [ -f "$root/scenes/$s.json" ] || { echo "compare-speed: no scenes/$s.json" >&2; exit 2; }
done
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# One run of binary number $2 (a fresh copy at $1) under environment padding $3 on item $4 (a
# scene, or the benchmark filter): appends "KEY INDEX MILLISECONDS" lines to $tmp/times.
measure() {
  local copy="$1" i="$2" p="$3" item="$4"
  rm -rf "$tmp/out"
  if [ -n "$filter" ]; then
    env FXR_COMPARE_PAD="$p" "$copy" --benchmark_filter="$item" --benchmark_min_time=0.3 \
      --benchmark_format=json > "$tmp/bench.json" 2> /dev/null || true
    if ! grep -q '"real_time"' "$tmp/bench.json"; then
      echo "compare-speed: --benchmark_filter='$item' matched no benchmark of ${bins[$i]}" >&2
      exit 1
    fi
    python3 -c 'import json,sys
scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    print(b["name"], sys.argv[2], b["real_time"] * scale[b["time_unit"]])' \
      "$tmp/bench.json" "$i" >> "$tmp/times"
  else
    env FXR_COMPARE_PAD="$p" "$copy" render "$root/scenes/$item.json" --repeat "$repeat" \
      -o "$tmp/out" > /dev/null
    python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
print(sys.argv[3], sys.argv[2], d["stats"]["host"]["repeat"]["back_end_s"]["min"] * 1e3)' \
      "$tmp/out/$item.stats.json" "$i" "$item" >> "$tmp/times"
  fi
}

bins=("$@")
items="$scenes"
[ -n "$filter" ] && items="$filter"
run=0
for item in $items; do
  : > "$tmp/times"
  for _ in $(seq "$rounds"); do
    for pad in 0 8 16 24 32 40 48 56; do
      p="$(printf '%*s' "$pad" '' | tr ' ' x)"
      # Each run takes a fresh copy of each binary (its pages newly placed in memory: copies of
      # one binary read up to 5 % apart), at a path of one length for all (the stack again);
      # the previous run's copies are removed only after, so that the new ones get other pages.
      run=$((run + 1))
      i=0
      for b in "$@"; do
        copy="$(printf '%s/c%06d-%02d' "$tmp" "$run" "$i")"
        cp "$b" "$copy"
        measure "$copy" "$i" "$p" "$item"
        i=$((i + 1))
      done
      rm -f "$(printf '%s/c%06d-' "$tmp" "$((run - 1))")"*
    done
  done
  python3 - "$#" "$tmp/times" <<'PY'
import statistics, sys
n, path = int(sys.argv[1]), sys.argv[2]
runs = {}  # key -> per binary, its figures
for line in open(path):
    key, i, v = line.split()
    runs.setdefault(key, [[] for _ in range(n)])[int(i)].append(float(v))
for key, per in runs.items():
    if any(not r for r in per):
        print(f"{key}: not measured by every binary")
        continue
    med = [statistics.median(r) for r in per]
    cells = [f"{m:.3f} [{min(r):.2f}-{max(r):.2f}]" for m, r in zip(med, per)]
    ratios = [f"{med[0] / m:.3f}x" for m in med[1:]]
    print(f"{key}: " + "  ".join(cells) + "  (first / each: " + " ".join(ratios) + ")")
PY
done
