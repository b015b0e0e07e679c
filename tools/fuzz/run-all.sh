#!/usr/bin/env bash
# Builds every qsmf fuzz target with clang 14's libFuzzer (+ ASan + UBSan, no recovery) in its own
# build directory and runs each for a bounded time, starting from its committed seed corpus.
# Fails (exit 1) on any crash, leak, timeout, sanitizer report or broken invariant; prints the
# executions and the coverage per target.
#
#   tools/fuzz/run-all.sh                          # 30 s per target (what the test command runs)
#   tools/fuzz/run-all.sh --seconds 600 --merge    # a long run, kept: see below
#   tools/fuzz/run-all.sh filter candump           # only these targets
# Options:
#   --seconds N  time per target (default: FUZZ_SECONDS, else 30)
#   --jobs N     targets fuzzed at once, one process each (default: FUZZ_PARALLEL, else nproc);
#                libFuzzer's own -jobs is not used, so a target's result stays one log
#   --merge      after a clean run, merge each target's new coverage-increasing inputs into its
#                committed corpus tests/fuzz/corpus/<target>/ (libFuzzer -merge=1: only inputs
#                that add coverage are copied, named by their SHA-1) and report each corpus's
#                coverage (libFuzzer's cov: and ft:) and size before and after; commit what it
#                added, so that the 30-second runs start from what the long run reached
# Environment: FUZZ_BUILD_DIR (default build/fuzz), FUZZ_JOBS (build parallelism, default nproc).
# New inputs of a run go to <build>/corpus/<target>/ (never into the repo unless --merge); a
# crashing input is saved as <build>/artifacts/<target>/crash-*: to keep it as a regression seed,
# add it to make_seeds.py once fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
secs=${FUZZ_SECONDS:-30}
parallel=${FUZZ_PARALLEL:-$(nproc)}
merge=0
want=()
usage() { sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; }
while (($#)); do
  case $1 in
    --seconds) secs=${2:?--seconds needs a number}; shift 2 ;;
    --jobs) parallel=${2:?--jobs needs a number}; shift 2 ;;
    --merge) merge=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "fuzz: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) want+=("$1"); shift ;;
  esac
done
[[ $secs =~ ^[1-9][0-9]*$ ]] || { echo "fuzz: --seconds must be a positive integer, got '$secs'" >&2; exit 2; }
[[ $parallel =~ ^[1-9][0-9]*$ ]] || { echo "fuzz: --jobs must be a positive integer, got '$parallel'" >&2; exit 2; }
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

# The corpus's coverage as libFuzzer counts it when it loads a directory: "cov: N ft: M".
coverage() {  # exe dir log
  "$1" -runs=0 -timeout=10 -rss_limit_mb=2048 "$2" >"$3" 2>&1 || true
  sed -n 's/.*INITED cov: \([0-9]*\) ft: \([0-9]*\).*/\1 \2/p' "$3" | tail -n1
}

# One target's run; its verdict and figures go to $build/results/<name> as one line.
fuzz_one() {  # name exe corpus
  local name=$1 exe=$2 corpus=$3
  local work=$build/corpus/$name art=$build/artifacts/$name log=$build/logs/$name.log
  local res=$build/results/$name
  rm -rf "$art"
  mkdir -p "$work" "$art" "$(dirname "$log")"
  if [[ ! -d $corpus ]] || [[ -z $(ls -A "$corpus") ]]; then
    echo "fuzz: $name: seed corpus $corpus is missing or empty" >&2
    echo "0 0 - - - - NO SEEDS" >"$res"
    return
  fi
  set +e
  # -timeout: one input taking > 10 s is a hang; -rss_limit_mb: memory growth is a failure.
  "$exe" -max_total_time="$secs" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$art/" "$work" "$corpus" >"$log" 2>&1
  local rc=$?
  set -e
  local n rate verdict=ok
  n=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -n1)
  n=${n:-0}
  rate=$(sed -n 's/^stat::average_exec_per_sec: *\([0-9]*\).*/\1/p' "$log" | tail -n1)
  if ((rc != 0)); then
    verdict="FAILED (exit $rc)"
  elif grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|invariant failed' "$log"; then
    verdict="FAILED (sanitizer report)"
  elif ((n == 0)); then
    verdict="FAILED (ran nothing)"
  fi
  if [[ $verdict != ok ]]; then
    {
      echo "--- $name: $verdict; last lines of $log:"
      tail -n 40 "$log"
      ls "$art" || true
    } >&2
    echo "$n ${rate:-0} - - - - $verdict" >"$res"
    return
  fi
  local before=- after=- files_before=- files_after=-
  if ((merge)); then
    files_before=$(ls "$corpus" | wc -l)
    before=$(coverage "$exe" "$corpus" "$build/logs/$name.cov-before.log" | tr ' ' /)
    # The named seeds (make_seeds.py) stay; the SHA-1-named inputs of earlier merges and this
    # run's new ones are merged afresh on top of them, so the corpus keeps only what adds
    # coverage and does not grow with every long run.
    local merged=$build/merged/$name old=$build/merged/$name.old
    rm -rf "$merged" "$old"
    mkdir -p "$merged" "$old"
    find "$corpus" -maxdepth 1 -type f ! -regex '.*/[0-9a-f]\{40\}' -exec cp {} "$merged/" \;
    find "$corpus" -maxdepth 1 -type f -regex '.*/[0-9a-f]\{40\}' -exec cp {} "$old/" \;
    if ! "$exe" -merge=1 -timeout=10 -rss_limit_mb=2048 "$merged" "$old" "$work" \
        >"$build/logs/$name.merge.log" 2>&1; then
      echo "--- $name: the merge failed; see $build/logs/$name.merge.log" >&2
      echo "$n ${rate:-0} - - - - FAILED (merge)" >"$res"
      return
    fi
    find "$corpus" -maxdepth 1 -type f -regex '.*/[0-9a-f]\{40\}' -delete
    find "$merged" -maxdepth 1 -type f -regex '.*/[0-9a-f]\{40\}' -exec cp {} "$corpus/" \;
    files_after=$(ls "$corpus" | wc -l)
    after=$(coverage "$exe" "$corpus" "$build/logs/$name.cov-after.log" | tr ' ' /)
  fi
  echo "$n ${rate:-0} ${before:--} ${after:--} $files_before $files_after ok" >"$res"
}

rm -rf "$build/results"
mkdir -p "$build/results"
names=()
running=0
while read -r name exe corpus; do
  [[ -n $name ]] || continue
  if ((${#want[@]})); then
    hit=0
    for w in "${want[@]}"; do [[ $w == "$name" ]] && hit=1; done
    ((hit)) || continue
  fi
  names+=("$name")
  if ((running >= parallel)); then
    wait -n || true
    running=$((running - 1))
  fi
  echo "== fuzz: $name for ${secs}s"
  fuzz_one "$name" "$exe" "$corpus" &
  running=$((running + 1))
done <"$list"
wait

((${#names[@]} > 0)) || { echo "fuzz: no target matched: ${want[*]}" >&2; exit 1; }
echo
echo "== fuzz summary (${secs}s per target, $parallel at once)"
if ((merge)); then
  printf '%-10s %12s %8s %13s %13s %7s %7s  %s\n' target executions exec/s 'cov/ft before' \
    'cov/ft after' 'files' 'after' result
else
  printf '%-10s %12s %8s  %s\n' target executions exec/s result
fi
failed=0
for name in "${names[@]}"; do
  if [[ ! -s $build/results/$name ]]; then
    echo "$name: no result (the run was stopped?)" >&2
    failed=1
    continue
  fi
  read -r n rate before after fb fa verdict <"$build/results/$name"
  [[ $verdict == ok ]] || failed=1
  if ((merge)); then
    printf '%-10s %12s %8s %13s %13s %7s %7s  %s\n' "$name" "$n" "$rate" "$before" "$after" \
      "$fb" "$fa" "$verdict"
  else
    printf '%-10s %12s %8s  %s\n' "$name" "$n" "$rate" "$verdict"
  fi
done
((merge)) && ((failed == 0)) && echo "fuzz: merged into $root/tests/fuzz/corpus/ (git status shows what was added)"
exit "$failed"
