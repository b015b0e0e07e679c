#!/usr/bin/env bash
# The self-tuning tables and figure of docs/tuning.md ("Self-tuning"): qsmf::AutoFilter against
# the truth on 24 recordings of each changing class (per regime, against each regime's own best
# fixed (F, alpha)) and of each stationary class (against the offline tuner, at a memory of a
# tenth of each recording), and its F over time on seed 1 of each changing class. (24: the
# medians of seeds 1-12 and 13-24 differed by up to 0.07; the derivative's tables keep 12.)
#   sim/tune/validate/auto_validate.sh [BUILD_DIR] [OUT_DIR] [derivative|ladder]
#   (defaults: build/default, auto-out; the search AutoParams default to, hill for the objective
#   value; `derivative`: the objective derivative's tables, x2 judged against the truth's
#   derivative, in OUT_DIR/changing-derivative.md and stationary-derivative.md; `ladder`: the
#   same tables for AutoParams::search = ladder, in OUT_DIR/changing-ladder.md and
#   stationary-ladder.md)
set -euo pipefail
build=${1:-build/default}
out=${2:-auto-out}
mkdir -p "$out"
seeds=24
# Both tables with these extra options, written to OUT_DIR/changing-NAME.md and stationary-NAME.md.
tables() {
  local name=$1
  shift
  "$build/bin/qsmf-auto-validate" --seeds $seeds --part changing "$@" --markdown |
    tee "$out/changing-$name.md"
  "$build/bin/qsmf-auto-validate" --seeds $seeds --part stationary --memory-fraction 0.1 "$@" \
    --markdown | tee "$out/stationary-$name.md"
  echo "wrote $out/changing-$name.md, $out/stationary-$name.md" >&2
}
case ${3:-} in
  derivative) seeds=12 && tables derivative --objective derivative && exit 0 ;;
  ladder) tables ladder --search ladder && exit 0 ;;
  "") ;;
  *) echo "auto_validate.sh: '${3}' is not derivative or ladder" >&2 && exit 2 ;;
esac
"$build/bin/qsmf-auto-validate" --seeds $seeds --part changing --markdown --trace "$out/trace.csv" |
  tee "$out/changing.md"
"$build/bin/qsmf-auto-validate" --seeds $seeds --part stationary --memory-fraction 0.1 --markdown |
  tee "$out/stationary.md"
/usr/bin/python3 "$(dirname "$0")/plot_auto.py" "$out/trace.csv" "$out/auto-F.png"
echo "wrote $out/changing.md, $out/stationary.md, $out/auto-F.png" >&2
