#!/usr/bin/env bash
# Builds and runs every qsmf test: the host build (warnings as errors) with its full ctest suite,
# which includes the vcan tests (inside user-mode Linux where the kernel has no CAN) and the
# firmware under qemu; then the same suite again under ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
run_preset() {
  local preset=$1
  echo "== $preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
}
run_preset ci
run_preset asan
