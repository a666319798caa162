#!/usr/bin/env bash
# Synthesize the RTL unit configurations the cosimulation verilates (rtl_ref/CMakeLists.txt,
# FXR_RTL_VARIANTS) to Yosys's generic gates, and report per configuration: cells (`stat`), of
# which flip-flops, and logic levels (`ltp -noff`: the longest path of gates between flip-flops).
# docs/rtl.md, "Synthesis", tabulates the output. Besides the units the table has
#   - tile_s4: fxr_tile at the subpixel bits and edge widths of coverage_s4 (S = 4), the second
#     tile configuration of the cost and logic-depth comparison (synthesis only, not verilated);
#   - fifo_*: fxr_fifo at the widths and depths of the FIFOs of the `frame` pipeline (fifo1_*:
#     of `frame_fifo1`), the widths from the pipeline's record layouts (fxr_raster_top.sv);
#   - <pipeline>_own: fxr_raster_top's own logic (the walk's tile sequencer, the quad issue, the
#     depth stage's hazard check and memory read-modify-write, the ROP, the counters), with the
#     units and FIFOs as black boxes (their ports end the paths) and the framebuffer memories
#     left as Yosys `$mem_v2` cells (storage, not logic; counted in neither column);
#   - with --pipelines (opt-in: about 90 s each), <pipeline>: the whole pipeline flattened, the
#     framebuffer memories again left as `$mem_v2` cells.
#
#   scripts/synth.sh [-o FILE.md] [-j N] [--pipelines] [CONFIGURATION ...]
#
# Yosys 0.23 (Debian `yosys`, scripts/install-deps.sh). The table goes to stdout, or to FILE.md
# (written to a temporary beside it and renamed). Naming a configuration (a whole pipeline too)
# synthesizes only those. Exit 1 when Yosys fails on a unit, 2 on a bad option or an unknown
# configuration.
set -euo pipefail
cd "$(dirname "$0")/.."
out="" jobs=2 pipelines=""
variants=()
while [ $# -gt 0 ]; do
  case "$1" in
    -o) [ $# -ge 2 ] || { echo "synth.sh: -o needs a file" >&2; exit 2; }; out="$2"; shift 2 ;;
    -j) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || { echo "synth.sh: -j needs a positive integer" >&2; exit 2; }
        jobs="$2"; shift 2 ;;
    --pipelines) pipelines=1; shift ;;
    -*) echo "synth.sh: unknown option $1" >&2; exit 2 ;;
    *) variants+=("$1"); shift ;;
  esac
done
command -v yosys > /dev/null || { echo "synth.sh: yosys not found (scripts/install-deps.sh)" >&2; exit 1; }

# "name|top|K=V,...|mode" lines: the units of FXR_RTL_VARIANTS (mode unit), then the extras.
mapfile -t cmake < <(sed -n '/^set(FXR_RTL_VARIANTS/,/)$/p' rtl_ref/CMakeLists.txt |
                     grep -o '"[a-z0-9_]*|fxr_[a-z_]*|[A-Z0-9_=,]*"' | tr -d '"')
[ ${#cmake[@]} -gt 0 ] || { echo "synth.sh: no variants found in rtl_ref/CMakeLists.txt" >&2; exit 1; }
all=() pipes=()
for v in "${cmake[@]}"; do
  case "$v" in
    *"|fxr_raster_top|"*) pipes+=("$v") ;;
    *) all+=("$v|unit") ;;
  esac
done
# The second tile configuration: coverage_s4's S, CW, EW.
all+=("tile_s4|fxr_tile|S=4,CW=21,EW=40,PW=12,LW=4|unit")
# The FIFOs of a pipeline's parameters: prefix params -> "name|fxr_fifo|W=..,D=..|unit" lines.
fifos() {
  local prefix=$1 params=$2 kv
  local -A P=()
  for kv in ${params//,/ }; do P[${kv%%=*}]=${kv#*=}; done
  local box=$((4 * (P[PW] + 1)))
  local plane=$((3 * P[ZW] + 2 * P[DW] + 2 * P[XW] + 64))
  local tri=$((6 * P[CW] + 3 * P[EW] + 3 + box + plane))
  if [ "$prefix" = fifo ]; then
    echo "fifo_tri|fxr_fifo|W=$tri,D=${P[F_TRI]}|unit"
    echo "fifo_walk_side|fxr_fifo|W=$((tri + 2 + 2 * P[PW])),D=4|unit"
    echo "fifo_tile|fxr_fifo|W=$((tri + 2 * P[PW] + 6)),D=${P[F_TILE]}|unit"
    echo "fifo_cov_side|fxr_fifo|W=$((plane + box + 2 + 2 * P[PW])),D=4|unit"
  else
    echo "${prefix}_tri|fxr_fifo|W=$tri,D=${P[F_TRI]}|unit"
  fi
  echo "${prefix}_quad|fxr_fifo|W=$((plane + 2 * P[PW] + 4)),D=${P[F_QUAD]}|unit"
  echo "${prefix}_rop|fxr_fifo|W=$((2 * P[PW] + 36)),D=${P[F_ROP]}|unit"
}
for v in "${pipes[@]}"; do
  IFS='|' read -r name top params <<< "$v"
  case "$name" in
    frame) mapfile -t -O ${#all[@]} all < <(fifos fifo "$params") ;;
    frame_fifo1) mapfile -t -O ${#all[@]} all < <(fifos fifo1 "$params") ;;
  esac
done
for v in "${pipes[@]}"; do
  IFS='|' read -r name top params <<< "$v"
  all+=("${name}_own|$top|$params|own")
done
opt_in=()
for v in "${pipes[@]}"; do opt_in+=("$v|pipe"); done
sel=()
if [ ${#variants[@]} -eq 0 ]; then
  sel=("${all[@]}")
  [ -z "$pipelines" ] || sel+=("${opt_in[@]}")
else
  for v in "${variants[@]}"; do
    hit=""
    for a in "${all[@]}" "${opt_in[@]}"; do [ "${a%%|*}" = "$v" ] && hit="$a"; done
    [ -n "$hit" ] || { echo "synth.sh: unknown configuration '$v' (known: $(printf '%s ' "${all[@]%%|*}" "${opt_in[@]%%|*}"))" >&2; exit 2; }
    sel+=("$hit")
  done
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rtl=rtl_ref/rtl
units="$rtl/fxr_fifo.sv $rtl/fxr_tile.sv $rtl/fxr_coverage.sv $rtl/fxr_depth.sv"
synth_one() {  # name top params mode -> $work/name.row
  local name=$1 top=$2 params=$3 mode=$4 cp="" script
  for kv in ${params//,/ }; do cp+=" -set ${kv%%=*} ${kv#*=}"; done
  # Yosys's synth with the fine section spelt out, to leave the framebuffer memories unmapped.
  local fine="setattr -set fxr_fb 1 $top/depth_mem $top/count_mem $top/color_mem; opt -fast -full;
        memory_map -attr !fxr_fb; opt -full; techmap; opt -fast; abc -fast; opt -fast;
        synth -top $top -run check:"
  case "$mode" in
    unit) script="read_verilog -sv $rtl/$top.sv $rtl/fxr_pipe_ctrl.sv; chparam$cp $top;
        hierarchy -top $top; synth -top $top -flatten; tee -o $work/$name.stat stat;
        tee -o $work/$name.ltp ltp -noff" ;;
    own) script="read_verilog -sv $rtl/$top.sv; read_verilog -sv -lib $units; chparam$cp $top;
        hierarchy -top $top; synth -top $top -run :fine; $fine; tee -o $work/$name.stat stat -top $top;
        delete $top/t:fxr_*; tee -o $work/$name.ltp ltp -noff $top" ;;
    pipe) script="read_verilog -sv $rtl/$top.sv $units $rtl/fxr_pipe_ctrl.sv; chparam$cp $top;
        hierarchy -top $top; synth -top $top -flatten -run :fine; $fine; tee -o $work/$name.stat stat;
        tee -o $work/$name.ltp ltp -noff" ;;
  esac
  local log="$work/$name.log" t0=$SECONDS
  if ! yosys -q -l "$log" -p "$script" > /dev/null 2>&1; then
    echo "synth.sh: yosys failed on $name (log: /tmp/synth-$name.log)" >&2
    cp "$log" "/tmp/synth-$name.log" 2> /dev/null || true
    return 1
  fi
  # Cells: the generic gates and flip-flops of the top module (flattened, or its own with
  # `own`), not the black boxes' instances nor the `$mem_v2` framebuffer memories.
  local cells ff levels mems
  cells=$(sed -n "/^=== $top ===/,/^===/p" "$work/$name.stat" | { grep -E '^\s+\$_' || true; } | awk '{s += $2} END {print s + 0}')
  ff=$(sed -n "/^=== $top ===/,/^===/p" "$work/$name.stat" |
       { grep -E '^\s+\$_(S?DFFE?|DFF|ALDFF|DFFSR|SDFFCE|SDFFE|DFFE)_' || true; } | awk '{s += $2} END {print s + 0}')
  mems=$(sed -n "/^=== $top ===/,/^===/p" "$work/$name.stat" | { grep -E '^\s+\$mem' || true; } | awk '{s += $2} END {print s + 0}')
  levels=$(grep -m1 'Longest topological path' "$work/$name.ltp" | sed 's/.*length=\([0-9]*\).*/\1/')
  local p=${params//,/, }
  [ "$mode" = unit ] || p="as \`${name%_own}\` (FXR_RTL_VARIANTS)"
  local what="\`$top\`"
  [ "$mode" != own ] || what+=" (own logic)"
  [ "$mems" -eq 0 ] || what+=", $mems \`\$mem_v2\`"
  echo "| \`$name\` | $what | $p | $cells | $ff | $((cells - ff)) | $levels |" > "$work/$name.row"
  echo "synth.sh: $name: $((SECONDS - t0)) s" >&2
}
export -f synth_one
export work rtl units
pids=() names=()
fail=0
t_start=$SECONDS
for v in "${sel[@]}"; do
  IFS='|' read -r name top params mode <<< "$v"
  synth_one "$name" "$top" "$params" "$mode" &
  pids+=($!) names+=("$name")
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || fail=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[ $fail -eq 0 ] || exit 1
echo "synth.sh: ${#names[@]} configurations in $((SECONDS - t_start)) s (-j $jobs)" >&2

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
