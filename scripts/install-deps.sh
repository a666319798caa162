#!/usr/bin/env bash
# Install fxraster's build dependencies from Debian packages. Idempotent: packages already
# installed are skipped, and nothing is done when all are present.
#
#   scripts/install-deps.sh [--cluster]
set -euo pipefail
# openimageio-tools: Debian's OpenImageIO CMake config imports its command-line tools as targets
# and fails the configure step when /usr/bin/iconvert and the others are missing.
pkgs=(build-essential cmake git pkg-config libglm-dev libopenimageio-dev openimageio-tools
      libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev
      libtinyobjloader-dev verilator zlib1g-dev
      yosys  # scripts/synth.sh and the rtl_yosys_* ctests (docs/rtl.md, "Synthesis")
      clang libclang-rt-dev clang-format  # clang, libclang-rt-dev: libFuzzer; clang-format: CI
      python3  # scripts/output-hashes.sh (the bit-identity check of a refactor)
      python3-matplotlib  # scripts/sweep-plots.py (docs/sweep.md)
      parallel procps)  # scripts/sweep-parallel.sh and its test; ps for slurm-single-node.sh
# --cluster: also Slurm and munge, for scripts/sweep-slurm.sh and the test that starts a one-node
# cluster (tests/sweep; skipped without them). Kept apart: munge's post-install script runs a
# shell as the munge user, which the fresh-root check's chroot refuses ("su: failed to execute
# /bin/sh: Permission denied"), so the README's first command would fail there; .ci/run installs
# them on the host, where the test then runs.
if [ "${1:-}" = "--cluster" ]; then
  pkgs+=(slurm-wlm munge)
elif [ $# -gt 0 ]; then
  echo "usage: $0 [--cluster]" >&2
  exit 2
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
