#!/usr/bin/env bash
# A sweep as N shards run by GNU parallel on this machine, then merged (docs/sweep.md, "Long
# sweeps"): the merged OUT holds the same sweep.csv / pareto.csv bytes as one unsharded run.
#
#   scripts/sweep-parallel.sh SPEC.json N OUT
#
# The shards go to OUT.shards/0 .. OUT.shards/N-1 (kept: rerunning resumes them); JOBS (default
# N) shards run at a time; FXRASTER overrides the binary (default build/model/fxraster).
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 SPEC.json N OUT" >&2; exit 2; }
spec="$1" n="$2" out="$3"
case "$n" in '' | *[!0-9]* | 0) echo "sweep-parallel: N must be a positive integer, got '$n'" >&2; exit 2 ;; esac
root="$(cd "$(dirname "$0")/.." && pwd)"
fx="${FXRASTER:-$root/build/model/fxraster}"
[ -x "$fx" ] || { echo "sweep-parallel: $fx is not an executable (build it first)" >&2; exit 2; }
command -v parallel >/dev/null || { echo "sweep-parallel: GNU parallel is not installed (scripts/install-deps.sh)" >&2; exit 2; }
shards="$out.shards"
mkdir -p "$shards"
seq 0 $((n - 1)) | parallel --will-cite --halt now,fail=1 -j "${JOBS:-$n}" \
  "$fx" sweep "$spec" -o "$shards/{}" --shard "{}/$n"
dirs=()
for k in $(seq 0 $((n - 1))); do dirs+=("$shards/$k"); done
"$fx" sweep-merge -o "$out" "${dirs[@]}"
