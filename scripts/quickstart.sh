#!/usr/bin/env bash
# One command from a fresh Debian machine: install the dependencies, build Release, and render
# the default scene into out/ (colour, depth, stats, the error against the float64 reference,
# and the frame's cycles from the timing model).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target fxraster
build/model/fxraster render scenes/default.json -o out --compare-reference --timing
