#!/usr/bin/env bash
# Build and run the whole test suite. `scripts/test.sh --sanitize` does the same in a separate
# ASan+UBSan build (build-asan/).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build=build-asan
  # -O1 -g1: less compile time than -O2 -g, the sanitizers' checks unchanged (the
  # tests run a little slower; docs/performance.md has both times).
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG"
         -DFXR_SANITIZE=ON -DFXR_BUILD_BENCH=OFF -DFXR_COSIM=OFF)
fi
cmake -S . -B "$build" "${flags[@]}" >/dev/null
cmake --build "$build" -j2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
# Leaks inside Debian's libraries, each traced (scripts/lsan.supp says where).
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
ctest --test-dir "$build" --output-on-failure -j2
