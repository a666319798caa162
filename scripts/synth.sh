#!/usr/bin/env bash
# Synthesize every RTL unit configuration the cosimulation verilates (rtl_ref/CMakeLists.txt,
# FXR_RTL_VARIANTS, without the raster pipelines, whose framebuffer memories are not logic) to
# Yosys's generic gates, and report per configuration: cells (`stat`), of which flip-flops, and
# logic levels (`ltp -noff`: the longest path of gates between flip-flops). docs/rtl.md,
# "Synthesis", tabulates the output.
#
#   scripts/synth.sh [-o FILE.md] [-j N] [VARIANT ...]
#
# Yosys 0.23 (Debian `yosys`, scripts/install-deps.sh). The table goes to stdout, or to FILE.md
# (written to a temporary beside it and renamed). Exit 1 when Yosys fails on a unit, 2 on a bad
# option or an unknown variant.
set -euo pipefail
cd "$(dirname "$0")/.."
out="" jobs=2
variants=()
while [ $# -gt 0 ]; do
  case "$1" in
    -o) [ $# -ge 2 ] || { echo "synth.sh: -o needs a file" >&2; exit 2; }; out="$2"; shift 2 ;;
    -j) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "synth.sh: -j needs a positive integer" >&2; exit 2; }
        jobs="$2"; shift 2 ;;
    -*) echo "synth.sh: unknown option $1" >&2; exit 2 ;;
    *) variants+=("$1"); shift ;;
  esac
done
command -v yosys > /dev/null || { echo "synth.sh: yosys not found (scripts/install-deps.sh)" >&2; exit 1; }

# "name|top|K=V,..." lines of FXR_RTL_VARIANTS (the raster pipelines excluded).
mapfile -t all < <(sed -n '/^set(FXR_RTL_VARIANTS/,/)$/p' rtl_ref/CMakeLists.txt |
                   grep -o '"[a-z0-9_]*|fxr_[a-z]*|[A-Z0-9_=,]*"' | tr -d '"' | grep -v '|fxr_raster_top|')
[ ${#all[@]} -gt 0 ] || { echo "synth.sh: no variants found in rtl_ref/CMakeLists.txt" >&2; exit 1; }
sel=()
if [ ${#variants[@]} -eq 0 ]; then
  sel=("${all[@]}")
else
  for v in "${variants[@]}"; do
    hit=""
    for a in "${all[@]}"; do [ "${a%%|*}" = "$v" ] && hit="$a"; done
    [ -n "$hit" ] || { echo "synth.sh: unknown variant '$v' (known: $(printf '%s ' "${all[@]%%|*}"))" >&2; exit 2; }
    sel+=("$hit")
  done
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
synth_one() {  # name top params -> $work/name.row
  local name=$1 top=$2 params=$3 cp=""
  for kv in ${params//,/ }; do cp+=" -set ${kv%%=*} ${kv#*=}"; done
  local log="$work/$name.log"
  if ! yosys -q -l "$log" -p "read_verilog -sv rtl_ref/rtl/$top.sv rtl_ref/rtl/fxr_pipe_ctrl.sv;
        chparam$cp $top; hierarchy -top $top; synth -top $top -flatten; tee -o $work/$name.stat stat;
        tee -o $work/$name.ltp ltp -noff" > /dev/null 2>&1; then
    echo "synth.sh: yosys failed on $name (log: $log)" >&2
    cp "$log" "/tmp/synth-$name.log" 2> /dev/null || true
    return 1
  fi
  local cells ff levels
  cells=$(grep -m1 'Number of cells:' "$work/$name.stat" | awk '{print $4}')
  ff=$(grep -E '^\s+\$_(S?DFFE?|DFF|ALDFF|DFFSR|SDFFCE|SDFFE|DFFE)_' "$work/$name.stat" | awk '{s += $2} END {print s + 0}')
  levels=$(grep -m1 'Longest topological path' "$work/$name.ltp" | sed 's/.*length=\([0-9]*\).*/\1/')
  echo "| \`$name\` | \`$top\` | ${params//,/, } | $cells | $ff | $((cells - ff)) | $levels |" > "$work/$name.row"
}
export -f synth_one
export work
pids=() names=()
fail=0
for v in "${sel[@]}"; do
  IFS='|' read -r name top params <<< "$v"
  synth_one "$name" "$top" "$params" &
  pids+=($!) names+=("$name")
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || fail=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[ $fail -eq 0 ] || exit 1

table="$work/table.md"
{
  echo "| configuration | unit | parameters | cells | flip-flops | logic cells | logic levels |"
  echo "|---|---|---|---|---|---|---|"
  for n in "${names[@]}"; do cat "$work/$n.row"; done
} > "$table"
if [ -n "$out" ]; then
  tmp="$(dirname "$out")/.$(basename "$out").tmp.$$"
  cp "$table" "$tmp" && mv -f "$tmp" "$out"
  echo "synth.sh: wrote $out (${#names[@]} configurations)"
else
  cat "$table"
fi
