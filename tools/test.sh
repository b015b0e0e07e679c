#!/usr/bin/env bash
# Builds and runs every qsmf test:
#   0. format: every C/C++ file as clang-format-14 makes it (tools/check-format.sh);
#   1. ci:    GCC 12, warnings as errors, the whole ctest suite: unit and golden tests, the vcan tests
#             (inside user-mode Linux where the kernel has no CAN), the Cortex-M firmware under qemu,
#             callgrind budgets;
#      arm64: the arm64 Linux build (aarch64-linux-gnu cross compiler): the node, the CLI tools and
#             their tests under qemu-aarch64-static, outputs byte-identical to the ci build's;
#   2. asan:  the same suite again under ASan + UBSan, no recovery;
#   3. clang: clang 14, warnings as errors, the suite without the vcan/qemu labels (compiler coverage);
#   4. fuzz:  every libFuzzer target for FUZZ_SECONDS (default 30) from its committed corpus.
# Any failure stops the run with a non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
start=$SECONDS
stage() {
  local preset=$1; shift
  echo "== $preset: configure, build, test ($((SECONDS - start)) s so far)"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs" "$@"
}
echo "== format"
bash tools/check-format.sh
stage ci
stage arm64
stage asan
stage clang -LE 'vcan|qemu'
echo "== fuzz ($((SECONDS - start)) s so far)"
bash tools/fuzz/run-all.sh
echo "== all stages passed in $((SECONDS - start)) s"
