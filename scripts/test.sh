#!/usr/bin/env bash
# Build and run the whole test suite. `scripts/test.sh --sanitize` does the same in a separate
# ASan+UBSan build (build-asan/). `--require-cluster` (on a machine set up with
# `scripts/install-deps.sh --cluster`, as CI's is): the Slurm and GNU parallel tests fail instead
# of skipping when they cannot run (FXR_REQUIRE_SLURM, FXR_REQUIRE_PARALLEL: docs/sweep.md).
set -euo pipefail
cd "$(dirname "$0")/.."
build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
sanitize=""
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    --require-cluster) export FXR_REQUIRE_SLURM=1 FXR_REQUIRE_PARALLEL=1 ;;
    *) echo "test.sh: unknown argument '$arg' (--sanitize, --require-cluster)" >&2; exit 2 ;;
  esac
done
if [ -n "$sanitize" ]; then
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
