#!/usr/bin/env bash
# Fail when any tracked C++ file differs from what clang-format (root .clang-format) would write.
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.hpp' '*.cpp' '*.h' | xargs clang-format --dry-run --Werror
echo "check-format: $(git ls-files '*.hpp' '*.cpp' '*.h' | wc -l) files formatted"
