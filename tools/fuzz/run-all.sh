#!/usr/bin/env bash
# Builds every qsmf fuzz target with clang 14's libFuzzer (+ ASan + UBSan, no recovery) in its own
# build directory and runs each for a bounded time, starting from its committed seed corpus.
# Fails (exit 1) on any crash, leak, timeout, sanitizer report or broken invariant; prints the
# executions per target (libFuzzer's stat::number_of_executed_units).
#
#   tools/fuzz/run-all.sh                    # 30 s per target (what CI runs)
#   FUZZ_SECONDS=600 tools/fuzz/run-all.sh   # longer
#   tools/fuzz/run-all.sh filter candump     # only these targets
# Environment: FUZZ_SECONDS (default 30), FUZZ_BUILD_DIR (default build/fuzz), FUZZ_JOBS (build
# parallelism, default nproc). New inputs go to <build>/corpus/<target>/ (never into the repo);
# a crashing input is saved as <build>/artifacts/<target>/crash-*: to keep it as a regression
# seed, copy it into tests/fuzz/corpus/<target>/ once fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
secs=${FUZZ_SECONDS:-30}
build=${FUZZ_BUILD_DIR:-$root/build/fuzz}
jobs=${FUZZ_JOBS:-$(nproc)}

if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found (Debian: apt-get install clang)" >&2
  exit 1
fi
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
mkdir -p "$build"
echo "== fuzz: configure $build (clang++, QSMF_FUZZ=ON)"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DQSMF_FUZZ=ON -DQSMF_WERROR=ON \
  -DCMAKE_CXX_FLAGS="$san" -DCMAKE_C_FLAGS="$san" >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  exit 1
}
echo "== fuzz: build"
cmake --build "$build" --target qsmf-fuzz-all -j "$jobs"

list=$build/qsmf-fuzz-targets.txt
[[ -s $list ]] || { echo "fuzz: no targets listed in $list" >&2; exit 1; }

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

declare -a names=() execs=() rates=() results=()
failed=0
while read -r name exe corpus; do
  [[ -n $name ]] || continue
  if (($# > 0)); then
    want=0
    for w in "$@"; do [[ $w == "$name" ]] && want=1; done
    ((want)) || continue
  fi
  work=$build/corpus/$name
  art=$build/artifacts/$name
  log=$build/logs/$name.log
  rm -rf "$art"
  mkdir -p "$work" "$art" "$(dirname "$log")"
  if [[ ! -d $corpus ]] || [[ -z $(ls -A "$corpus") ]]; then
    echo "fuzz: $name: seed corpus $corpus is missing or empty" >&2
    failed=1; names+=("$name"); execs+=(0); rates+=(0); results+=("NO SEEDS"); continue
  fi
  echo "== fuzz: $name for ${secs}s"
  set +e
  # -timeout: one input taking > 10 s is a hang; -rss_limit_mb: memory growth is a failure.
  "$exe" -max_total_time="$secs" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$art/" "$work" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  n=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -n1)
  n=${n:-0}
  rate=$(sed -n 's/^stat::average_exec_per_sec: *\([0-9]*\).*/\1/p' "$log" | tail -n1)
  verdict=ok
  if ((rc != 0)); then
    verdict="FAILED (exit $rc)"
  elif grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|invariant failed' "$log"; then
    verdict="FAILED (sanitizer report)"
  elif ((n == 0)); then
    verdict="FAILED (ran nothing)"
  fi
  if [[ $verdict != ok ]]; then
    failed=1
    echo "--- $name: $verdict; last lines of $log:" >&2
    tail -n 40 "$log" >&2
    ls "$art" >&2 || true
  fi
  names+=("$name"); execs+=("$n"); rates+=("${rate:-0}"); results+=("$verdict")
done <"$list"

((${#names[@]} > 0)) || { echo "fuzz: no target matched: $*" >&2; exit 1; }
echo
echo "== fuzz summary (${secs}s per target)"
printf '%-12s %14s %10s  %s\n' target executions exec/s result
for i in "${!names[@]}"; do
  printf '%-12s %14s %10s  %s\n' "${names[$i]}" "${execs[$i]}" "${rates[$i]}" "${results[$i]}"
done
exit "$failed"
