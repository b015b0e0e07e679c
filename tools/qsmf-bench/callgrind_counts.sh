#!/usr/bin/env bash
# Deterministic cost per step: instructions executed (callgrind's Ir) per filter step, counted
# only inside count_<filter> of qsmf-count-steps (the loop: load a sample, step, store the output),
# for qsmf and the Butterworth biquad in float, double and Q16.16, plus median-9 and 1-euro.
# Unlike qsmf-bench's timings this does not depend on machine load; it does not see cache misses,
# branch mispredictions or instruction latencies either, so it complements the timings rather
# than replacing them.
#   tools/qsmf-bench/callgrind_counts.sh [build/<dir>/bin/qsmf-count-steps] [N]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../../build/default/bin/qsmf-count-steps}
n=${2:-100000}
[[ -x $bin ]] || { echo "callgrind_counts: $bin not found; build the qsmf-count-steps target" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "callgrind_counts: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

declare -A ir
printf '%-20s %12s %14s\n' filter "Ir/step" "vs biquad"
for f in $("$bin" --list); do
  valgrind --tool=callgrind --callgrind-out-file="$tmp/$f.out" --toggle-collect="count_$f" \
    "$bin" "$f" "$n" >/dev/null 2>"$tmp/$f.log" || { cat "$tmp/$f.log" >&2; exit 1; }
  total=$(awk '/^(summary|totals):/ {print $2; exit}' "$tmp/$f.out")
  ir[$f]=$total
done
for f in $("$bin" --list); do
  type=${f#*_}
  ref=butterworth_$type
  [[ -n ${ir[$ref]:-} ]] || ref=butterworth_float
  awk -v f="$f" -v t="${ir[$f]}" -v r="${ir[$ref]}" -v n="$n" -v ref="$ref" \
    'BEGIN { printf "%-20s %12.1f %13.2fx  (%s)\n", f, t / n, t / r, ref }'
done
