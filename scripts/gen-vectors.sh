#!/usr/bin/env bash
# Regenerate the golden vector set in vectors/ (vectors/README.md). Deterministic: the same
# commands give the same bytes (tests/vectors checks the files against their regeneration).
#
#   scripts/gen-vectors.sh [path/to/fxraster]     (default: build/model/fxraster)
set -euo pipefail
cd "$(dirname "$0")/.."
FXR="${1:-build/model/fxraster}"
[ -x "$FXR" ] || { echo "gen-vectors: $FXR is not an executable (build it first)" >&2; exit 2; }
gen() { "$FXR" vectors "$@"; }
mkdir -p vectors/setup vectors/coverage vectors/tile vectors/depth vectors/reciprocal

gen --unit setup --count 600 --seed 1 -o vectors/setup/setup_default.hex
gen --unit coverage --count 1500 --seed 1 -o vectors/coverage/coverage_default.hex
gen --unit coverage --count 800 --seed 2 --set precision.subpixel_bits=4 \
    -o vectors/coverage/coverage_s4.hex
gen --unit tile --count 600 --seed 1 -o vectors/tile/tile_default.hex
gen --unit depth --count 1500 --seed 1 -o vectors/depth/depth_d24.hex
gen --unit depth --count 700 --seed 2 --set precision.depth_format=d16 \
    -o vectors/depth/depth_d16.hex
gen --unit depth --count 700 --seed 3 --set precision.depth_format=d32f \
    -o vectors/depth/depth_d32f.hex
gen --unit reciprocal --count 2000 --seed 1 -o vectors/reciprocal/reciprocal_default.hex
gen --unit reciprocal --count 1000 --seed 2 --set precision.recip_input_bits=12 \
    --set precision.recip_table_bits=4 --set precision.recip_iterations=2 \
    --set precision.recip_output_bits=12 -o vectors/reciprocal/reciprocal_small.hex
du -sh vectors
