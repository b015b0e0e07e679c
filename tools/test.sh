#!/usr/bin/env bash
# Builds and runs every qsmf test, stage by stage; any failure stops the run with a non-zero exit.
#
#   tools/test.sh                 every stage below (the README's test command; CI runs it)
#   tools/test.sh --quick         format, the ci build, and every ci test without the labels
#                                 vcan, qemu, package, arm64 and fuzz: the tier for a change
#   tools/test.sh --stage NAME    one stage (repeatable): format ci wasm arm64 asan clang fuzz
#   tools/test.sh --help
#
# Stages:
#   format: every C/C++ file as clang-format-14 makes it (tools/check-format.sh);
#   ci:     GCC 12, warnings as errors, the whole ctest suite: unit and golden tests, the vcan
#           tests (inside user-mode Linux where the kernel has no CAN), the Cortex-M firmware
#           under qemu, callgrind budgets, the packages;
#   wasm:   the browser playground (emscripten): the page in headless Chromium against the ci
#           build's qsmf-filter and qsmf-tune (tests/web/test_playground.py, label browser);
#   arm64:  the arm64 Linux build (aarch64-linux-gnu cross compiler): the node, the CLI tools and
#           their tests under qemu-aarch64-static, outputs byte-identical to the ci build's;
#   asan:   the suite again under ASan + UBSan, no recovery (no vcan tests, which ASan cannot run
#           inside user-mode Linux);
#   clang:  clang 14, warnings as errors, the suite without the vcan/qemu labels;
#   fuzz:   every libFuzzer target for FUZZ_SECONDS (default 30) from its committed corpus, as
#           many at once as there are cores (its build is counted in its time).
# Each stage's build and test times are printed at the end and written, with ctest's JUnit file
# per stage (build/<preset>/ctest-junit.xml), to build/test-times.tsv; tools/test-times.py turns
# them into docs/test-times.md. Every build compiles through ccache when it is installed.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
start=$SECONDS
all_stages=(format ci wasm arm64 asan clang fuzz)
stages=()
quick=0
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; }
while (($#)); do
  case $1 in
    --quick) quick=1; stages+=(format ci); shift ;;
    --stage)
      [[ ${2:-} ]] || { echo "test.sh: --stage needs a name: ${all_stages[*]}" >&2; exit 2; }
      [[ " ${all_stages[*]} " == *" $2 "* ]] ||
        { echo "test.sh: unknown stage '$2' (stages: ${all_stages[*]})" >&2; exit 2; }
      stages+=("$2"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "test.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
((${#stages[@]})) || stages=("${all_stages[@]}")

mkdir -p build
times=build/test-times.tsv
printf 'stage\tbuild_s\ttest_s\ttests\n' >"$times"
summary=()
record() {  # stage build_s test_s tests
  printf '%s\t%s\t%s\t%s\n' "$@" >>"$times"
  summary+=("$(printf '%-7s build %5s s   tests %5s s   %s' "$1" "$2" "$3" "$4")")
}
print_summary() {
  echo "== stage times (build/test-times.tsv)"
  printf '  %s\n' "${summary[@]}"
}
trap 'rc=$?; ((rc)) && ((${#summary[@]})) && print_summary; exit $rc' EXIT

stage() {  # preset [ctest arguments]
  local preset=$1; shift
  echo "== $preset: configure, build, test ($((SECONDS - start)) s so far)"
  local t0=$SECONDS
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  local t1=$SECONDS
  local junit=$PWD/build/$preset/ctest-junit.xml
  rm -f "$junit"
  # Each test's labels, for tools/test-times.py (ctest's JUnit file does not carry them).
  ctest --preset "$preset" --show-only=json-v1 >"build/$preset/ctest-tests.json"
  ctest --preset "$preset" -j "$jobs" --no-tests=error --output-junit "$junit" "$@" |
    tee "build/$preset/ctest.out"
  local n
  n=$(sed -n 's/.*tests passed, [0-9]* tests failed out of \([0-9]*\).*/\1/p' "build/$preset/ctest.out" | tail -n1)
  record "$preset" $((t1 - t0)) $((SECONDS - t1)) "${n:-?} tests"
}

for s in "${stages[@]}"; do
  case $s in
    format)
      echo "== format"
      t0=$SECONDS
      bash tools/check-format.sh
      record format - $((SECONDS - t0)) "clang-format"
      ;;
    ci)
      if ((quick)); then
        stage ci -LE 'vcan|qemu|package|arm64|fuzz'
      else
        stage ci
      fi
      ;;
    wasm) stage wasm ;;  # after ci: the browser test compares with build/ci/bin's tools
    arm64) stage arm64 ;;
    asan) stage asan ;;
    clang) stage clang -LE 'vcan|qemu' ;;
    fuzz)
      echo "== fuzz ($((SECONDS - start)) s so far)"
      t0=$SECONDS
      bash tools/fuzz/run-all.sh
      record fuzz - $((SECONDS - t0)) "$(wc -l <build/fuzz/qsmf-fuzz-targets.txt) targets"
      ;;
  esac
done
print_summary
echo "== all stages passed in $((SECONDS - start)) s"
