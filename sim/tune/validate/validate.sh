#!/usr/bin/env bash
# The full validation tables of docs/tuning.md: qsmf::tune against the truth on 12 recordings of
# every class (seeds 1-12; the ctest tune.validation checks seeds 1-3) with each objective (value:
# x1 against the x1 oracle; derivative: x2 against the x2 oracle; both: both, and against the best
# compromise), as markdown, and one CSV row per recording (every tuning's and oracle's settings
# and RMSEs, the old rule, the tuner's warnings and its time per objective). --estimators adds
# issue 23's table (qsmf's x2, the Kalman filter on the input and the velocity stage, each at its
# oracle and tuned without the truth), the gated stage tuned by the same score (not chosen) and
# issue 20's comparators at their own best for the value.
#   sim/tune/validate/validate.sh [BUILD_DIR] [OUT_DIR]     (defaults: build/default, tune-out)
set -euo pipefail
build=${1:-build/default}
out=${2:-tune-out}
mkdir -p "$out"
"$build/bin/qsmf-tune-validate" --seeds 12 --markdown --estimators --rows "$out/rows.csv" | tee "$out/table.md"
echo "wrote $out/table.md and $out/rows.csv" >&2
