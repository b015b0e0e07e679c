#!/usr/bin/env bash
# The CI budget check on deterministic figures: instructions per step under valgrind's callgrind.
# usage: callgrind_budget.sh QSMF_SIM_STEPS BUDGETS_FILE [STEPS]
# For every budget line (filter policy instr_max ...) and every input class of qsmf-sim-steps
# (stress: the mix of impulses, bursts, dropouts, saturation, NaN, +-Inf; and each kind alone:
# clean, impulse, extreme, invalid) it runs STEPS steps of that filter, collects only inside the
# noinline measured_step (--toggle-collect), divides the collected instructions by STEPS and
# compares with instr_max: no input class may have a slow path. Exit 1 naming every broken
# budget; 2 on a usage or tool error.
set -euo pipefail
steps_bin=${1:?usage: callgrind_budget.sh QSMF_SIM_STEPS BUDGETS_FILE [STEPS]}
budgets=${2:?usage: callgrind_budget.sh QSMF_SIM_STEPS BUDGETS_FILE [STEPS]}
steps=${3:-5000}
command -v valgrind >/dev/null || { echo "callgrind_budget.sh: valgrind not found (apt-get install valgrind)" >&2; exit 2; }
[[ -x $steps_bin ]] || { echo "callgrind_budget.sh: $steps_bin is not an executable" >&2; exit 2; }
[[ -r $budgets ]] || { echo "callgrind_budget.sh: cannot read $budgets" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
broken=0
checked=0
mapfile -t classes < <("$steps_bin" --inputs)
((${#classes[@]} > 0)) || { echo "callgrind_budget.sh: $steps_bin --inputs listed nothing" >&2; exit 2; }
printf '%-11s %-7s %-8s %12s %10s  %s\n' filter policy input instr/step budget verdict
lineno=0
while IFS= read -r line || [[ -n $line ]]; do
  lineno=$((lineno + 1))
  line=${line%%#*}
  read -r filter policy instr_max _rest <<<"$line" || true
  [[ -z ${filter:-} ]] && continue
  for cls in "${classes[@]}"; do
    out=$tmp/cg.$lineno.$cls
    if ! valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='*measured_step*' \
        "$steps_bin" "$filter" "$policy" "$steps" "$cls" >"$tmp/log" 2>&1; then
      echo "callgrind_budget.sh: $filter $policy $cls: valgrind or the driver failed:" >&2
      cat "$tmp/log" >&2
      exit 2
    fi
    total=$(awk '/^summary:/ {print $2}' "$out")
    [[ -n $total ]] || { echo "callgrind_budget.sh: no summary in $out" >&2; exit 2; }
    per=$(awk -v t="$total" -v n="$steps" 'BEGIN { printf "%.2f", t / n }')
    if awk -v p="$per" -v m="$instr_max" 'BEGIN { exit !(p > m) }'; then
      verdict="BROKEN ($budgets:$lineno)"
      broken=$((broken + 1))
    else
      verdict=ok
    fi
    checked=$((checked + 1))
    printf '%-11s %-7s %-8s %12s %10s  %s\n' "$filter" "$policy" "$cls" "$per" "$instr_max" "$verdict"
  done
done <"$budgets"
if ((checked == 0)); then echo "callgrind_budget.sh: no budget lines in $budgets" >&2; exit 2; fi
if ((broken > 0)); then echo "callgrind_budget.sh: $broken budget(s) broken" >&2; exit 1; fi
echo "all $checked instruction budgets hold (filter x policy x input class)"
