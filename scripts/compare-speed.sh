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
# Why the environment sizes (docs/performance.md, "Twelfth round"): the size of the environment
# and of argv moves the initial stack, and with it the alignment of every stack frame; on the
# 2-core Zen 4 machine the same binary read 19.40-19.68 ms on fx-bump-displace.json under four
# names of different lengths, and two builds compared under one name each can read several per
# cent apart for that reason alone. Why the fresh copies ("Thirteenth round"): five copies of one
# binary, each run from its own file, read 19.85-20.95 ms on the same scene (likely where a file's
# pages lie in physical memory, which moves the hot code's cache sets; not proven); run from a
# fresh copy each time, the five read 19.92-19.97 ms. (The twelfth round's four names were four
# copies too, so its spread may have been this rather than the stack.) The copies all have paths
# of one length.
# Run it on an idle machine (no build, no CI beside it). Prints one line per scene: each
# binary's median [min-max] in ms, then each one's ratio to the first.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rounds=1
repeat=20
scenes=""
while getopts "r:n:s:" opt; do
  case "$opt" in
    r) rounds="$OPTARG" ;;
    n) repeat="$OPTARG" ;;
    s) scenes="$OPTARG" ;;
    *) echo "usage: $0 [-r ROUNDS] [-n REPEAT] -s \"SCENE...\" BIN_A BIN_B [BIN...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ -z "$scenes" ] || [ $# -lt 2 ]; then
  echo "usage: $0 [-r ROUNDS] [-n REPEAT] -s \"SCENE...\" BIN_A BIN_B [BIN...]" >&2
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
run=0
for s in $scenes; do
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
        rm -rf "$tmp/out"
        env FXR_COMPARE_PAD="$p" "$copy" render "$root/scenes/$s.json" --repeat "$repeat" \
          -o "$tmp/out" > /dev/null
        python3 -c 'import json,sys; d=json.load(open(sys.argv[1]))
print(sys.argv[2], d["stats"]["host"]["repeat"]["back_end_s"]["min"] * 1e3)' \
          "$tmp/out/$s.stats.json" "$i" >> "$tmp/times"
        i=$((i + 1))
      done
      rm -f "$(printf '%s/c%06d-' "$tmp" "$((run - 1))")"*
    done
  done
  python3 - "$s" "$#" "$tmp/times" <<'PY'
import statistics, sys
scene, n, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
runs = [[] for _ in range(n)]
for line in open(path):
    i, v = line.split()
    runs[int(i)].append(float(v))
med = [statistics.median(r) for r in runs]
cells = [f"{m:.3f} [{min(r):.2f}-{max(r):.2f}]" for m, r in zip(med, runs)]
ratios = [f"{med[0] / m:.3f}x" for m in med[1:]]
print(f"{scene}: " + "  ".join(cells) + "  (first / each: " + " ".join(ratios) + ")")
PY
done
