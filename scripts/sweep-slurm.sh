#!/usr/bin/env bash
# A sweep as a Slurm job array of N shards and a merge job that runs when all of them succeeded
# (docs/sweep.md, "Long sweeps"): the merged OUT holds the same sweep.csv / pareto.csv bytes as
# one unsharded run.
#
#   scripts/sweep-slurm.sh SPEC.json N OUT [--wait] [-- SBATCH_OPTION ...]
#
# Array task K runs `fxraster sweep SPEC -o OUT.shards/K --shard K/N`; its log is
# OUT.shards/slurm-K.out. The merge job (`--dependency=afterok:ARRAY`) writes OUT; its log is
# OUT.shards/slurm-merge.out. Prints the two job ids. --wait blocks until the merge job ends and
# exits with its status. SPEC, OUT and the binary (FXRASTER, default build/model/fxraster) must
# be on a file system every node sees; options after -- go to both sbatch calls (partition,
# time limit, account ...).
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 SPEC.json N OUT [--wait] [-- SBATCH_OPTION ...]" >&2; exit 2; }
spec="$(realpath "$1")" n="$2" out="$(realpath -m "$3")"
shift 3
wait=""
if [ "${1:-}" = "--wait" ]; then wait="--wait"; shift; fi
if [ "${1:-}" = "--" ]; then shift; fi
case "$n" in '' | *[!0-9]* | 0) echo "sweep-slurm: N must be a positive integer, got '$n'" >&2; exit 2 ;; esac
root="$(cd "$(dirname "$0")/.." && pwd)"
fx="$(realpath "${FXRASTER:-$root/build/model/fxraster}")"
[ -x "$fx" ] || { echo "sweep-slurm: $fx is not an executable (build it first)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "sweep-slurm: sbatch not found (is this a Slurm cluster?)" >&2; exit 2; }
shards="$out.shards"
mkdir -p "$shards"
array=$(sbatch --parsable "$@" --array=0-$((n - 1)) --job-name=fxr-sweep \
  --output="$shards/slurm-%a.out" \
  --wrap "exec '$fx' sweep '$spec' -o '$shards/'\$SLURM_ARRAY_TASK_ID --shard \$SLURM_ARRAY_TASK_ID/$n")
array="${array%%;*}"
dirs=""
for k in $(seq 0 $((n - 1))); do dirs="$dirs '$shards/$k'"; done
echo "sweep-slurm: array job $array ($n shards)"
set +e
merge=$(sbatch --parsable $wait "$@" --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
  --job-name=fxr-sweep-merge --output="$shards/slurm-merge.out" \
  --wrap "exec '$fx' sweep-merge -o '$out'$dirs")
status=$?
set -e
echo "sweep-slurm: merge job ${merge%%;*} -> $out"
exit $status
