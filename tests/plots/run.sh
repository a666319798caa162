#!/usr/bin/env bash
# The plot scripts on committed CSVs (ctest -L plots): scripts/zfight-plots.py on the depth study's
# (docs/images/zfight, one set-up) and scripts/sweep-plots.py on the two committed sweeps; each must
# exit 0 and write non-empty PNGs. sweep-plots.py --host-table on the main study's host.csv must
# exit 0 and print a non-empty Markdown table. Exit 77 (ctest: skipped) without matplotlib.
#   tests/plots/run.sh PYTHON SOURCE_DIR WORK_DIR
set -euo pipefail
src="$2" work="$3"
# CMake's Python first, then Debian's (python3-matplotlib, scripts/install-deps.sh): a PATH python
# such as pyenv's may lack matplotlib where /usr/bin/python3 has it.
py=""
for c in "$1" /usr/bin/python3; do
  if [ -x "$c" ] && "$c" -c "import matplotlib" 2> /dev/null; then py="$c"; break; fi
done
[ -n "$py" ] || { echo "plots: no python3 with matplotlib ($1, /usr/bin/python3): skipped"; exit 77; }
echo "plots: $py"
rm -rf "$work"
mkdir -p "$work"
expect() {  # DIR FILE...: each a non-empty PNG
  local dir="$1"
  shift
  for f in "$@"; do
    [ -s "$dir/$f" ] && head -c 8 "$dir/$f" | od -An -tx1 | grep -q "89 50 4e 47" ||
      { echo "plots: $dir/$f missing, empty or not a PNG" >&2; exit 1; }
  done
}
"$py" "$src/scripts/zfight-plots.py" "$src/docs/images/zfight" -o "$work/zfight" --setup d24
expect "$work/zfight" heatmap_d24.png resolution_d24.png fightmask_d24.png
"$py" "$src/scripts/sweep-plots.py" "$src/docs/sweeps/accuracy-vs-cost" -o "$work/sweep"
expect "$work/sweep" error_vs_cycles.png error_vs_cost.png knobs.png
"$py" "$src/scripts/sweep-plots.py" "$src/docs/sweeps/accuracy-vs-cost" --host-table > "$work/host-table.md"
[ -s "$work/host-table.md" ] &&
  grep -q '^| knob | value | functional render | timing run |$' "$work/host-table.md" &&
  grep -q '^| `precision.subpixel_bits` | ' "$work/host-table.md" ||
  { echo "plots: --host-table printed no table ($work/host-table.md)" >&2; exit 1; }
"$py" "$src/scripts/sweep-plots.py" "$src/docs/sweeps/budgets/sweep.csv" -o "$work/budgets"
expect "$work/budgets" error_vs_cycles.png error_vs_cost.png
echo "plots: ok"
