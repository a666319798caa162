#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/, docs/fuzzing.md) with clang in build-fuzz/ and run each for
# a bounded time. Exits non-zero when a target crashes (the reproducer is written to
# build-fuzz/artifacts/), or when the build fails.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]    SECONDS per target (default 20, or $FXR_FUZZ_SECONDS);
#                                            TARGETs among scene, triangles, raster, obj,
#                                            vectors (default all)
#
# The seed corpora in fuzz/corpus/<target>/ are read, never written: new inputs go to
# build-fuzz/corpus/<target>/, which persists between runs. Needs clang++ and libFuzzer
# (Debian: clang, libclang-rt-dev; scripts/install-deps.sh installs them).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${FXR_FUZZ_SECONDS:-20}}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene triangles raster obj vectors)
cxx="${FXR_FUZZ_CXX:-clang++}"
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (Debian: clang, libclang-rt-dev)" >&2; exit 2; }

build=build-fuzz
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFXR_FUZZ=ON -DFXR_BUILD_TESTS=OFF -DFXR_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j"${FXR_JOBS:-2}" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p "$build/artifacts"
failed=()
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  mkdir -p "$work"
  echo "fuzz.sh: fuzz_$t for ${seconds}s"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a blow-up is a finding too.
  if ! "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "$work" "fuzz/corpus/$t" \
      >"$build/fuzz_$t.log" 2>&1; then
    failed+=("$t")
    tail -n 40 "$build/fuzz_$t.log" >&2
  fi
  grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units)' "$build/fuzz_$t.log" || true
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: FAILED: ${failed[*]} (reproducers in $build/artifacts/; rerun one with" \
       "$build/fuzz/fuzz_TARGET FILE)" >&2
  exit 1
fi
echo "fuzz.sh: all ${#targets[@]} targets ran ${seconds}s without a crash"
